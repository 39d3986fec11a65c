//! The objects contexts can share (GLX's share list, EGL's share_context, GL 2.1 §D.1): display
//! lists and the list names glGenLists reserved. Each [`Context`] holds its namespace behind an
//! `Arc<Mutex<…>>`; contexts made to share hold the same one. The lock is taken per list
//! command (glNewList, glCallList, glGenLists …), never per vertex: glCallList clones the list's
//! `Arc` out and replays it unlocked, so a list that calls another does not lock twice.

use std::collections::BTreeMap;
use std::sync::{Arc, Mutex, MutexGuard};

use super::Context;
use crate::lists::Command;

/// The objects shared between contexts.
#[derive(Debug, Default)]
pub(crate) struct Namespace {
    /// Defined display lists by name.
    pub(crate) lists: BTreeMap<u32, Arc<[Command]>>,
    /// Names glGenLists reserved, as disjoint inclusive ranges `first -> last`: each name is an
    /// empty list until glNewList defines it (then it is in `lists` too). Ranges, not one entry
    /// per name, so that glGenLists(INT_MAX) costs nothing (a fuzz finding).
    pub(crate) reserved: BTreeMap<u32, u32>,
}

/// A handle on a namespace that contexts share; cloning it shares it.
#[derive(Clone, Debug, Default)]
pub struct SharedObjects(pub(crate) Arc<Mutex<Namespace>>);

impl SharedObjects {
    /// Locks the namespace. A panic while it was held (none is expected: the code under the lock
    /// only edits maps) leaves maps that are still consistent, so a poisoned lock is used as is.
    pub(crate) fn lock(&self) -> MutexGuard<'_, Namespace> {
        self.0.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    /// Whether `self` and `other` are the same namespace.
    #[must_use]
    pub fn same(&self, other: &SharedObjects) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

impl Context {
    /// The context's shared objects (to give to a context that shares them).
    #[must_use]
    pub fn shared_objects(&self) -> SharedObjects {
        self.shared.clone()
    }

    /// A new context, as [`Context::new`], that shares `objects` (display lists) with the
    /// contexts that already hold them.
    #[must_use]
    pub fn new_sharing(width: u32, height: u32, objects: &SharedObjects) -> Context {
        let mut c = Context::new(width, height);
        c.shared = objects.clone();
        c
    }
}

#[cfg(test)]
mod tests {
    use crate::{Context, ListMode};

    #[test]
    fn contexts_sharing_objects_see_each_others_lists() {
        let mut a = Context::new(4, 4);
        let mut b = Context::new_sharing(4, 4, &a.shared_objects());
        let mut c = Context::new(4, 4);
        let name = a.gen_lists(1);
        a.new_list(name, ListMode::Compile);
        a.translate(2.0, 0.0, 0.0);
        a.end_list();
        assert!(b.is_list(name) && !c.is_list(name));
        b.call_list(name);
        assert_eq!(b.get(crate::consts::GL_MODELVIEW_MATRIX).expect("valid").values[12], 2.0);
        assert_eq!(b.gen_lists(1), name + 1, "names are allocated in the one namespace");
        b.delete_lists(name, 1);
        assert!(!a.is_list(name));
    }
}
