//! Ray traversal of a flattened BVH: iterative, with an explicit stack, nearest child first.

use glam::{Vec3, Vec4};

use crate::node::{Link, ROBUST_EXIT_RCP, WideNode};
use crate::ray::Ray;
use crate::sphere::intersect_sphere;
use crate::triangle::WatertightRay;

/// Marks a sphere in [`Prim::idx`].
pub(crate) const SPHERE_BIT: u32 = 1 << 31;

/// Stack entries kept on the machine stack. A traversal pushes at most seven entries per level
/// of an 8-wide tree, and in practice far fewer; more (up to `7 · MAX_DEPTH`) spill into a heap
/// vector, allocated only then: initialising the whole worst case on every ray cost a quarter
/// of the traversal time of primary rays.
const INLINE_STACK: usize = 32;

/// The traversal stack: pending children with their entry distances. The length lives in a
/// local of the traversal so that it stays in a register.
struct Stack {
    inline: [(Link, f32); INLINE_STACK],
    spill: Vec<(Link, f32)>,
}

impl Stack {
    #[inline(always)]
    fn new() -> Stack {
        // All-zero entries, so that initialisation is a plain memset.
        Stack { inline: [(Link { offset: 0, meta: 0 }, 0.0); INLINE_STACK], spill: Vec::new() }
    }

    #[inline(always)]
    fn push(&mut self, len: &mut usize, e: (Link, f32)) {
        debug_assert!(*len <= 7 * crate::build::MAX_DEPTH, "trees are at most MAX_DEPTH deep");
        if *len < INLINE_STACK {
            self.inline[*len] = e;
        } else {
            self.spill_push(e);
        }
        *len += 1;
    }

    #[inline(always)]
    fn pop(&mut self, len: &mut usize) -> Option<(Link, f32)> {
        if *len == 0 {
            return None;
        }
        *len -= 1;
        if *len < INLINE_STACK { Some(self.inline[*len]) } else { self.spill_pop() }
    }

    #[cold]
    #[inline(never)]
    fn spill_push(&mut self, e: (Link, f32)) {
        self.spill.push(e);
    }

    #[cold]
    #[inline(never)]
    fn spill_pop(&mut self) -> Option<(Link, f32)> {
        self.spill.pop()
    }
}

/// A primitive as traversal reads it: a triangle's corners, or a sphere's centre in `v[0]` and
/// radius in `v[1][0]`; `idx` is the input index, with [`SPHERE_BIT`] set for spheres.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub(crate) struct Prim {
    pub(crate) v: [[f32; 3]; 3],
    pub(crate) idx: u32,
}

/// Per-ray constants of traversal, splatted for the SIMD box tests.
pub(crate) struct RayData {
    pub(crate) origin: [Vec4; 3],
    pub(crate) inv_dir: [Vec4; 3],
    /// `inv_dir` times `ROBUST_EXIT_RCP`, for exit distances.
    pub(crate) inv_dir_exit: [Vec4; 3],
    /// Index (into `[lo_x, lo_y, lo_z, hi_x, hi_y, hi_z]`) of the plane each axis is entered
    /// by: `lo` going up the axis, `hi` going down; `far_plane` the other.
    pub(crate) near_plane: [usize; 3],
    pub(crate) far_plane: [usize; 3],
    pub(crate) t_min: Vec4,
    watertight: WatertightRay,
}

impl RayData {
    fn new(ray: &Ray) -> RayData {
        // A zero component becomes the tiniest normal float of its sign: its reciprocal (and
        // that times the exit factor) is finite, so the slab test never meets 0·∞ (Ize 2013
        // instead relies on IEEE rules that SIMD min/max do not follow). Boxes the ray runs
        // parallel to may then pass the test at a huge distance; that costs time, never a
        // wrong hit.
        let safe = |d: f32| d.abs().max(f32::MIN_POSITIVE).copysign(d);
        let d = ray.direction.to_array().map(safe);
        let up = d.map(|d| d > 0.0);
        RayData {
            origin: ray.origin.to_array().map(Vec4::splat),
            inv_dir: d.map(|d| Vec4::splat(1.0 / d)),
            inv_dir_exit: d.map(|d| Vec4::splat(1.0 / d * ROBUST_EXIT_RCP)),
            near_plane: [0, 1, 2].map(|a| if up[a] { a } else { a + 3 }),
            far_plane: [0, 1, 2].map(|a| if up[a] { a + 3 } else { a }),
            t_min: Vec4::splat(ray.t_min),
            watertight: WatertightRay::new(ray.origin, ray.direction),
        }
    }
}

/// The nearest hit so far: ray parameter, barycentrics, and the primitive's slot.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Closest {
    pub(crate) t: f32,
    pub(crate) u: f32,
    pub(crate) v: f32,
    pub(crate) slot: u32,
}

/// Traverses `nodes` (node 0 first). Each step tests the boxes of a node's children at once;
/// of those hit, the nearest is taken next and the others are pushed farthest first with their
/// entry distances, to be skipped on pop if a closer hit has been found since. A leaf's
/// primitives are tested when it is taken. With `ANY`, the first hit ends it.
#[inline(always)]
pub(crate) fn traverse<const ANY: bool, N: WideNode>(nodes: &[N], prims: &[Prim], ray: &Ray) -> Option<Closest> {
    let valid = ray.origin.is_finite()
        && ray.direction.is_finite()
        && ray.direction != Vec3::ZERO
        && ray.t_min.is_finite()
        && ray.t_min < ray.t_max;
    if !valid || nodes.is_empty() {
        return None;
    }
    let r = RayData::new(ray);
    // Capped so that the empty lanes of 4-wide nodes (boxes at +∞) are never entered.
    let mut t_far = ray.t_max.min(f32::MAX);
    let mut closest = None;
    let mut stack = Stack::new();
    let mut sp = 0;
    let mut node = &nodes[0];
    let mut t = [0.0f32; 8];
    // Pops the nearest pending child that may still hold a closer hit; ends the traversal
    // when there is none.
    macro_rules! pop {
        () => {
            loop {
                let Some((link, t_enter)) = stack.pop(&mut sp) else { return closest };
                if t_enter <= t_far {
                    break link;
                }
            }
        };
    }
    loop {
        let mask = node.entry(&r, t_far, &mut t);
        let mut link = if mask == 0 {
            pop!()
        } else {
            let first = mask.trailing_zeros() as usize;
            let rest = mask & (mask - 1);
            if rest == 0 {
                node.link(first)
            } else if rest & (rest - 1) == 0 {
                // Two children, the common case.
                let second = rest.trailing_zeros() as usize;
                let (near, far) = if t[first % 8] <= t[second % 8] { (first, second) } else { (second, first) };
                stack.push(&mut sp, (node.link(far), t[far % 8]));
                node.link(near)
            } else {
                // More: insertion sort on (distance, lane).
                let mut hit = [(0.0f32, 0usize); 8];
                let mut n = 0;
                let mut bits = mask;
                while bits != 0 && n < 8 {
                    let lane = bits.trailing_zeros() as usize % 8;
                    bits &= bits - 1;
                    let mut k = n;
                    while k > 0 && hit[k - 1].0 > t[lane] {
                        hit[k] = hit[k - 1];
                        k -= 1;
                    }
                    hit[k] = (t[lane], lane);
                    n += 1;
                }
                for &(t, lane) in hit[1..n].iter().rev() {
                    stack.push(&mut sp, (node.link(lane), t));
                }
                node.link(hit[0].1)
            }
        };
        // Test leaves (and pop) until an interior node comes up.
        while link.is_leaf() {
            if leaf::<ANY>(prims, link.prims(), &r, ray, &mut t_far, &mut closest) {
                return closest;
            }
            link = pop!();
        }
        node = &nodes[link.offset as usize];
    }
}

/// Tests the primitives of a leaf; true when an any-hit query is answered. The axis
/// permutation of the watertight test is fixed per leaf, so that the triangle loop indexes
/// vertices with constants.
#[inline(always)]
fn leaf<const ANY: bool>(
    prims: &[Prim],
    range: std::ops::Range<usize>,
    r: &RayData,
    ray: &Ray,
    t_far: &mut f32,
    closest: &mut Option<Closest>,
) -> bool {
    match r.watertight.perm {
        0 => leaf_perm::<ANY, 1, 2, 0>(prims, range, r, ray, t_far, closest),
        1 => leaf_perm::<ANY, 2, 0, 1>(prims, range, r, ray, t_far, closest),
        2 => leaf_perm::<ANY, 0, 1, 2>(prims, range, r, ray, t_far, closest),
        3 => leaf_perm::<ANY, 2, 1, 0>(prims, range, r, ray, t_far, closest),
        4 => leaf_perm::<ANY, 0, 2, 1>(prims, range, r, ray, t_far, closest),
        _ => leaf_perm::<ANY, 1, 0, 2>(prims, range, r, ray, t_far, closest),
    }
}

fn leaf_perm<const ANY: bool, const X: usize, const Y: usize, const Z: usize>(
    prims: &[Prim],
    range: std::ops::Range<usize>,
    r: &RayData,
    ray: &Ray,
    t_far: &mut f32,
    closest: &mut Option<Closest>,
) -> bool {
    let start = range.start;
    for (k, p) in prims[range].iter().enumerate() {
        let found = if p.idx & SPHERE_BIT == 0 {
            r.watertight.intersect::<X, Y, Z>(&p.v, ray.t_min, *t_far).map(|h| (h.t, h.u, h.v))
        } else {
            intersect_sphere(Vec3::from_array(p.v[0]), p.v[1][0], ray.origin, ray.direction, ray.t_min, *t_far)
                .map(|t| (t, 0.0, 0.0))
        };
        if let Some((t, u, v)) = found {
            *t_far = t;
            *closest = Some(Closest { t, u, v, slot: (start + k) as u32 });
            if ANY {
                return true;
            }
        }
    }
    false
}
