//! Ray traversal of a flattened BVH: iterative, with an explicit stack, nearest child first.

use std::mem::MaybeUninit;

use glam::{Vec3, Vec4};

use crate::node::{Link, ROBUST_EXIT_RCP, WideNode};
use crate::prefetch::prefetch_line;
use crate::ray::Ray;
use crate::sphere::intersect_sphere;
use crate::triangle::WatertightRay;

/// Marks a sphere packet in lane 0 of [`Packet::idx`].
pub(crate) const SPHERE_BIT: u32 = 1 << 31;
/// [`Packet::idx`] of an unused lane.
pub(crate) const NO_PRIM: u32 = u32::MAX;

/// Stack entries kept on the machine stack. A traversal pushes at most seven entries per level
/// of an 8-wide tree, and in practice far fewer; more (up to `7 · MAX_DEPTH`) spill into a heap
/// vector, allocated only then: initialising the whole worst case on every ray cost a quarter
/// of the traversal time of primary rays.
const INLINE_STACK: usize = 32;

/// The traversal stack: pending children with their entry distances, links and distances in
/// separate arrays (a pushed `(Link, f32)` pair was assembled in memory from three stores and
/// read back as one wider load, which the store buffer cannot forward: a stall on every push).
/// The length lives in a local of the traversal so that it stays in a register.
struct Stack {
    /// Entries below the length are written (by `push`); the others are never read.
    links: [MaybeUninit<Link>; INLINE_STACK],
    dists: [MaybeUninit<f32>; INLINE_STACK],
    spill: Vec<(Link, f32)>,
}

impl Stack {
    #[inline(always)]
    fn new() -> Stack {
        // Not initialised: zeroing the inline entries cost every query a memset.
        Stack {
            links: [MaybeUninit::uninit(); INLINE_STACK],
            dists: [MaybeUninit::uninit(); INLINE_STACK],
            spill: Vec::new(),
        }
    }

    #[inline(always)]
    fn push(&mut self, len: &mut usize, link: Link, t: f32) {
        debug_assert!(*len <= 7 * crate::build::MAX_DEPTH, "trees are at most MAX_DEPTH deep");
        if *len < INLINE_STACK {
            self.links[*len].write(link);
            self.dists[*len].write(t);
        } else {
            self.spill_push((link, t));
        }
        *len += 1;
    }

    #[inline(always)]
    fn pop(&mut self, len: &mut usize) -> Option<(Link, f32)> {
        if *len == 0 {
            return None;
        }
        *len -= 1;
        if *len < INLINE_STACK {
            // SAFETY: entry `len` lies below the length before this pop, so `push` wrote it
            // (the length only grows by `push`, which writes the entry it counts).
            #[allow(unsafe_code)]
            unsafe {
                Some((self.links[*len].assume_init(), self.dists[*len].assume_init()))
            }
        } else {
            self.spill_pop()
        }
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

/// Up to four triangles as traversal reads them, tested at once: lane `i` of `v[corner][axis]`
/// is a coordinate of triangle `i`; or one sphere, centre in lane 0 of `v[0]` and radius in
/// lane 0 of `v[1][0]`. `idx` holds the input index of each lane ([`NO_PRIM`] when unused),
/// with [`SPHERE_BIT`] set in lane 0 for a sphere. 160 bytes.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(32))]
pub(crate) struct Packet {
    pub(crate) v: [[Vec4; 3]; 3],
    pub(crate) idx: [u32; 4],
}

impl Packet {
    /// Up to four triangles with their input indices.
    pub(crate) fn triangles(tris: &[([Vec3; 3], u32)]) -> Packet {
        debug_assert!((1..=4).contains(&tris.len()));
        let mut p = Packet { v: [[Vec4::ZERO; 3]; 3], idx: [NO_PRIM; 4] };
        for (lane, (corners, idx)) in tris.iter().enumerate() {
            for (c, corner) in corners.iter().enumerate() {
                for axis in 0..3 {
                    p.v[c][axis][lane] = corner[axis];
                }
            }
            p.idx[lane] = *idx;
        }
        p
    }

    /// One sphere with its input index.
    pub(crate) fn sphere(center: Vec3, radius: f32, idx: u32) -> Packet {
        let mut p = Packet { v: [[Vec4::ZERO; 3]; 3], idx: [NO_PRIM; 4] };
        for axis in 0..3 {
            p.v[0][axis].x = center[axis];
        }
        p.v[1][0].x = radius;
        p.idx[0] = idx | SPHERE_BIT;
        p
    }

    pub(crate) fn is_sphere(&self) -> bool {
        self.idx[0] != NO_PRIM && self.idx[0] & SPHERE_BIT != 0
    }

    /// Lanes that hold a primitive.
    pub(crate) fn valid(&self) -> u32 {
        self.idx.iter().enumerate().map(|(lane, &i)| u32::from(i != NO_PRIM) << lane).sum()
    }

    /// A sphere packet's centre and radius.
    pub(crate) fn sphere_data(&self) -> (Vec3, f32) {
        (Vec3::new(self.v[0][0].x, self.v[0][1].x, self.v[0][2].x), self.v[1][0].x)
    }

    /// Corner `corner` of the triangle in `lane`.
    #[inline(always)]
    pub(crate) fn corner(&self, corner: usize, lane: usize) -> Vec3 {
        // By array index: glam's `Vec4` index is a match, which compiles to branches; through
        // `AsRef`, so that the lane is one load (`to_array` copies the vector first).
        let [x, y, z] = &self.v[corner];
        let (x, y, z): (&[f32; 4], &[f32; 4], &[f32; 4]) = (x.as_ref(), y.as_ref(), z.as_ref());
        Vec3::new(x[lane], y[lane], z[lane])
    }
}

/// Per-ray constants of traversal, splatted for the SIMD box tests.
pub(crate) struct RayData {
    pub(crate) origin: [Vec4; 3],
    pub(crate) inv_dir: [Vec4; 3],
    /// `inv_dir` times `ROBUST_EXIT_RCP`, for exit distances.
    pub(crate) inv_dir_exit: [Vec4; 3],
    /// Whether the ray goes down each axis: it then enters a box by the `hi` plane of that
    /// axis and leaves by `lo` (planes `[lo_x, lo_y, lo_z, hi_x, hi_y, hi_z]`). Kept as flags,
    /// so that the plane indices computed from them are provably in range (plane indices kept
    /// as numbers cost a bounds check per slab).
    pub(crate) down: [bool; 3],
    pub(crate) t_min: Vec4,
    watertight: WatertightRay,
}

impl RayData {
    #[inline(always)]
    pub(crate) fn new(ray: &Ray) -> RayData {
        // A zero component becomes the tiniest normal float of its sign: its reciprocal (and
        // that times the exit factor) is finite, so the slab test never meets 0·∞ (Ize 2013
        // instead relies on IEEE rules that SIMD min/max do not follow). Boxes the ray runs
        // parallel to may then pass the test at a huge distance; that costs time, never a
        // wrong hit.
        let safe = |d: f32| d.abs().max(f32::MIN_POSITIVE).copysign(d);
        let (dx, dy, dz) = (safe(ray.direction.x), safe(ray.direction.y), safe(ray.direction.z));
        let (ix, iy, iz) = (1.0 / dx, 1.0 / dy, 1.0 / dz);
        // Written out rather than with `array::map`, whose closures were not always inlined.
        RayData {
            origin: [Vec4::splat(ray.origin.x), Vec4::splat(ray.origin.y), Vec4::splat(ray.origin.z)],
            inv_dir: [Vec4::splat(ix), Vec4::splat(iy), Vec4::splat(iz)],
            inv_dir_exit: [
                Vec4::splat(ix * ROBUST_EXIT_RCP),
                Vec4::splat(iy * ROBUST_EXIT_RCP),
                Vec4::splat(iz * ROBUST_EXIT_RCP),
            ],
            down: [dx < 0.0, dy < 0.0, dz < 0.0],
            t_min: Vec4::splat(ray.t_min),
            watertight: WatertightRay::new(ray.origin, ray.direction),
        }
    }
}

/// The nearest hit so far: ray parameter, barycentrics, and the packet and lane hit.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Closest {
    pub(crate) t: f32,
    pub(crate) u: f32,
    pub(crate) v: f32,
    pub(crate) packet: u32,
    pub(crate) lane: u32,
}

/// Boxes are culled against the nearest hit so far widened by this factor, 1 + 2⁻¹⁰: a box
/// whose computed entry rounds a little past a hit inside it must still be entered, so that the
/// hit found does not depend on the order the boxes are visited in (the packet traversal of
/// [`crate::lanes`] visits them in another order and must find the same hit). A primitive's
/// computed `t` lies below its box's computed entry only by rounding, a few units in the last
/// place for well-conditioned hits and more for grazing ones; 2⁻¹⁰ leaves room for errors
/// about 16 000 times the unit roundoff, and costs the visit of a box just beyond the hit now
/// and then.
pub(crate) const CULL_SLACK: f32 = 1.0 + 1.0 / 1024.0;

/// The distance bound boxes are tested against: `t_far` widened by [`CULL_SLACK`], capped at
/// `f32::MAX` so that the empty slots of wide nodes (boxes at +∞) are never entered.
#[inline(always)]
pub(crate) fn cull_bound(t_far: f32) -> f32 {
    (t_far * CULL_SLACK).min(f32::MAX)
}

/// Whether a ray can hit anything: finite origin and direction, a non-zero direction, a finite
/// `t_min` below `t_max`.
#[inline(always)]
pub(crate) fn valid_ray(ray: &Ray) -> bool {
    ray.origin.is_finite()
        && ray.direction.is_finite()
        && ray.direction != Vec3::ZERO
        && ray.t_min.is_finite()
        && ray.t_min < ray.t_max
}

/// Traverses `nodes` (node 0 first). Each step tests the boxes of a node's children at once;
/// of those hit, the nearest is taken next and the others are pushed farthest first with their
/// entry distances, to be skipped on pop if a closer hit has been found since. A leaf's
/// primitives are tested when it is taken. With `ANY`, the first hit ends it.
#[inline(always)]
pub(crate) fn traverse<const ANY: bool, N: WideNode>(nodes: &[N], packets: &[Packet], ray: &Ray) -> Option<Closest> {
    if !valid_ray(ray) || nodes.is_empty() {
        return None;
    }
    let r = RayData::new(ray);
    // Capped so that the empty lanes of 4-wide nodes (boxes at +∞) are never entered.
    traverse_from::<ANY, N>(nodes, packets, ray, &r, 0, ray.t_max.min(f32::MAX), None)
}

/// [`traverse`] of the subtree under node `start` for a valid ray, resumed with the hit found so
/// far (`closest`, whose `t` is `t_far`, or `None` with `t_far` the capped `t_max`): the packet
/// traversal of [`crate::lanes`] hands lanes that are left alone in a subtree to this.
#[inline(always)]
pub(crate) fn traverse_from<const ANY: bool, N: WideNode>(
    nodes: &[N],
    packets: &[Packet],
    ray: &Ray,
    r: &RayData,
    start: usize,
    mut t_far: f32,
    mut closest: Option<Closest>,
) -> Option<Closest> {
    let mut t_cull = cull_bound(t_far);
    let mut stack = Stack::new();
    let mut sp = 0;
    let mut node = &nodes[start];
    let mut t = [0.0f32; 8];
    // Pops the nearest pending child that may still hold a closer hit; ends the traversal
    // when there is none.
    macro_rules! pop {
        () => {
            loop {
                let Some((link, t_enter)) = stack.pop(&mut sp) else { return closest };
                if t_enter <= t_cull {
                    break link;
                }
            }
        };
    }
    loop {
        let mask = node.entry(r, t_cull, &mut t);
        let mut link = if mask == 0 {
            pop!()
        } else {
            let first = mask.trailing_zeros() as usize;
            let rest = mask & (mask - 1);
            if rest == 0 {
                node.link(first)
            } else if ANY {
                // Any hit answers a shadow ray, wherever it lies: children in their order.
                let mut bits = rest;
                while bits != 0 {
                    let lane = bits.trailing_zeros() as usize % 8;
                    bits &= bits - 1;
                    let link = node.link(lane);
                    prefetch_link(nodes, packets, link);
                    stack.push(&mut sp, link, t[lane]);
                }
                node.link(first)
            } else if rest & (rest - 1) == 0 {
                // Two children, the common case.
                let second = rest.trailing_zeros() as usize;
                let (near, far) = if t[first % 8] <= t[second % 8] { (first, second) } else { (second, first) };
                let far_link = node.link(far);
                prefetch_link(nodes, packets, far_link);
                stack.push(&mut sp, far_link, t[far % 8]);
                node.link(near)
            } else {
                // More: insertion sort on (distance, lane).
                let mut hit = [(0.0f32, 0u32); 8];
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
                    hit[k] = (t[lane], lane as u32);
                    n += 1;
                }
                for &(t, lane) in hit[1..n].iter().rev() {
                    let link = node.link(lane as usize);
                    prefetch_link(nodes, packets, link);
                    stack.push(&mut sp, link, t);
                }
                node.link(hit[0].1 as usize)
            }
        };
        // Test leaves (and pop) until an interior node comes up.
        while link.is_leaf() {
            let found = leaf::<ANY>(packets, link.packets(), r, ray, &mut t_far, &mut closest);
            if ANY && found {
                return closest;
            }
            t_cull = cull_bound(t_far);
            link = pop!();
        }
        node = &nodes[link.offset as usize];
    }
}

/// Prefetches the lines of what `link` points to: a node, or a leaf's first packet (160
/// bytes, three lines, as packets are aligned to 32 bytes; nodes to 128). Without a branch:
/// the address and the last byte are chosen by conditional moves, and the lines past the end
/// of the shorter of the two repeat its last line, so that a leaf does not pull in lines it
/// will not read.
#[inline(always)]
fn prefetch_link<N>(nodes: &[N], packets: &[Packet], link: Link) {
    let (base, stride) = if link.is_leaf() {
        (packets.as_ptr().cast::<u8>(), size_of::<Packet>())
    } else {
        (nodes.as_ptr().cast::<u8>(), size_of::<N>())
    };
    let p = base.wrapping_add(link.offset as usize * stride);
    let last = stride - 1;
    let (short, long) = (size_of::<N>().min(size_of::<Packet>()), size_of::<N>().max(size_of::<Packet>()));
    for line in 0..short / 64 {
        prefetch_line(p.wrapping_add(line * 64));
    }
    for line in short / 64..long / 64 {
        prefetch_line(p.wrapping_add((line * 64).min(last)));
    }
    prefetch_line(p.wrapping_add(last));
}

/// Tests the packets of a leaf; true when an any-hit query is answered.
#[inline(always)]
pub(crate) fn leaf<const ANY: bool>(
    packets: &[Packet],
    range: std::ops::Range<usize>,
    r: &RayData,
    ray: &Ray,
    t_far: &mut f32,
    closest: &mut Option<Closest>,
) -> bool {
    let start = range.start;
    for (k, p) in packets[range].iter().enumerate() {
        let packet = (start + k) as u32;
        if p.is_sphere() {
            let (center, radius) = p.sphere_data();
            if let Some(t) = intersect_sphere(center, radius, ray.origin, ray.direction, ray.t_min, *t_far) {
                *t_far = t;
                *closest = Some(Closest { t, u: 0.0, v: 0.0, packet, lane: 0 });
                if ANY {
                    return true;
                }
            }
            continue;
        }
        let h = r.watertight.intersect4(&p.v, p.valid(), ray.t_min, *t_far);
        if h.mask == 0 {
            continue;
        }
        // The nearest lane; the lowest on ties, as testing the triangles in turn would pick.
        let t = h.t.to_array();
        let mut lane = h.mask.trailing_zeros() as usize;
        let mut bits = h.mask & (h.mask - 1);
        while bits != 0 {
            let l = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            if t[l % 4] < t[lane % 4] {
                lane = l;
            }
        }
        let lane = lane % 4;
        *t_far = t[lane];
        *closest =
            Some(Closest { t: t[lane], u: h.u.to_array()[lane], v: h.v.to_array()[lane], packet, lane: lane as u32 });
        if ANY {
            return true;
        }
    }
    false
}
