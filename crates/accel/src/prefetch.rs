//! Software prefetch: a hint that the cache lines of a node or packet will be read soon.
//!
//! Random rays spend most of their time waiting for memory: each node's children are known only
//! once the node has been read, so the loads of a traversal form a chain. When a node sends
//! children to the stack, asking for their lines right away lets those misses overlap with the
//! work on the nearest child instead of starting when they are popped.

/// Asks for the cache line holding `p` to be brought into all cache levels (`prefetcht0`). A
/// hint only: it never faults, whatever the address, and changes nothing visible, so results do
/// not depend on it. A no-op on targets other than x86-64 (wasm32 has no prefetch).
#[inline(always)]
pub(crate) fn prefetch_line(p: *const u8) {
    #[cfg(target_arch = "x86_64")]
    prefetch_t0(p);
    #[cfg(not(target_arch = "x86_64"))]
    let _ = p;
}

#[cfg(target_arch = "x86_64")]
#[allow(unsafe_code)]
#[inline(always)]
fn prefetch_t0(p: *const u8) {
    use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
    // SAFETY: `_mm_prefetch` needs SSE, which every x86-64 processor has (it is in the target's
    // baseline features), and it dereferences nothing: a prefetch of any address, mapped or
    // not, neither faults nor changes memory.
    unsafe { _mm_prefetch::<_MM_HINT_T0>(p.cast::<i8>()) }
}
