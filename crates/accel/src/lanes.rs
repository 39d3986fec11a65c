//! Sixteen rays at once: [`Bvh::intersect_lanes`] and [`Bvh::occluded_lanes`], for a path tracer
//! that traces [`LANES`] independent paths in lockstep.
//!
//! **Traversal.** The 16 rays are stored by coordinate ([`RayLanes`]) and go down the 4- or
//! 8-wide tree together. Each child box of a node is slab-tested against every lane (the lanes
//! in SIMD lanes, the box broadcast) with the arithmetic of the single-ray test: the plane each
//! axis enters by chosen by the sign of the lane's direction, the clamped reciprocal, the exit
//! widened by Ize's factor. A child is entered by the lanes whose own test hit it; the nearest
//! one (by the smallest entry distance among its lanes) is taken next and the others are pushed
//! farthest first with their lane mask (not their entry distances: a lane that has found a
//! closer hit since only costs the popped box's tests, which its bound rejects, and the stack
//! stays small enough to set up on every query). A lane therefore tests a leaf's primitives only
//! if its own slab tests entered every box above that leaf.
//!
//! **Primitives.** Each triangle of a leaf packet is tested against all the leaf's lanes: the
//! triangle broadcast, each lane with its own axis permutation (one permute instruction per
//! coordinate with AVX-512 or AVX2, bitwise selects in the baseline), shear and range, and per
//! lane the operations of the single-ray watertight test in the same order (exact zeros
//! redone in f64 for the lanes that have them), so that every (ray, triangle)
//! result is bit for bit the scalar one. The four triangles of a packet are all tested with the
//! lane's distance bound from before the packet and the nearest kept (the lowest triangle on
//! ties), as the single-ray leaf does. Spheres are tested lane by lane with the single-ray
//! sphere test. The [`Hit`] of a lane is then built by the same code as [`Bvh::intersect`]'s.
//!
//! **Hybrid.** Incoherent rays soon split up: a subtree entered by few lanes is cheaper to
//! trace one ray at a time. A query with at most [`START_SCALAR`] valid active lanes runs the
//! single-ray query per lane; a subtree that at most [`SUBTREE_SCALAR`] lanes enter is handed to
//! the single-ray traversal of that subtree, lane by lane, resumed with the lane's hit so far.
//!
//! **Layouts.** The packet traversal serves [`Branching::Oct`](crate::Branching::Oct) (the
//! default, the one tuned) and [`Branching::Quad`](crate::Branching::Quad); a
//! [`Branching::Binary`](crate::Branching::Binary) tree is traced lane by lane with the
//! single-ray queries.
//!
//! **SIMD.** The lane code is portable: functions over `[f32; 16]` arrays with per-lane loops and
//! selects, never reassociated (Rust neither contracts nor reorders float operations, so every
//! instruction set computes the same IEEE results). It is compiled three times by
//! [`illum_core::multiversion!`], for AVX-512 (F, VL, BW, DQ), for AVX2 with FMA and for the
//! baseline target, and the widest the processor has is chosen once per process
//! ([`Isa::detect`]). Each copy is handed its [`Isa`], a constant there, by which the few
//! intrinsics (permutes, gathers, a masked minimum) are chosen. All three give the same bits.
//!
//! **Exactness.** Per lane, `occluded_lanes` answers exactly what [`Bvh::occluded`] answers: an
//! any-hit query keeps its bound, so the leaves it can reach do not depend on the order they are
//! visited in. `intersect_lanes` returns what [`Bvh::intersect`] returns, with one exception
//! that no test has met: the lanes visit the leaves in another order than a single ray does
//! (the child order follows the packet), and the nearest hit of a traversal depends on the
//! order when two primitives are hit at the same `t` (either may be returned) — and, in
//! principle, when they are hit within a few units in the last place of each other at a point
//! that also lies within rounding of a box face, where a bound found first can cull a box whose
//! computed entry rounds past a hit inside it. The same holds for a lane's independence from
//! the other lanes: its primitive tests and box tests are its own, only the order of the visits
//! depends on the packet.

#![allow(clippy::needless_range_loop, reason = "lane loops index several arrays by lane, the form that vectorises")]

use std::mem::MaybeUninit;

use glam::Vec3;
use illum_core::isa::{Isa, Level};

use crate::bvh::{Bvh, Nodes};
use crate::node::{Link, NodeWide, ROBUST_EXIT_RCP, WideNode};
use crate::ray::{Hit, Ray, hit_error};
use crate::sphere::intersect_sphere;
use crate::traverse::{Closest, NO_PRIM, Packet, RayData, SPHERE_BIT, cull_bound, traverse_from};
use crate::triangle::{RANGE_SLACK, WatertightRay};

/// Rays per packet query.
pub const LANES: usize = 16;

/// A query with at most this many valid active lanes is answered lane by lane by the single-ray
/// traversal.
pub const START_SCALAR: u32 = 2;

/// A subtree entered by at most this many lanes is traced lane by lane by the single-ray
/// traversal (resumed with each lane's nearest hit so far). One: since leaves that few lanes
/// reach test those lanes one ray at a time ([`SPARSE_LEAF`]), keeping two or more lanes in the
/// packet traversal is the faster (Cornell path tracer 1.04 over a threshold of 3, which was
/// 1.01 over 6; the 1M-triangle sphere's random packets 2-4 % slower).
pub const SUBTREE_SCALAR: u32 = 1;

type F = [f32; LANES];
type U = [u32; LANES];

/// Sixteen rays in structure-of-arrays form: lane `i` is the ray with origin
/// `(origin[0][i], origin[1][i], origin[2][i])`, direction likewise, and interval
/// `[t_min[i], t_max[i])`, as in [`Ray`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
// 64-byte aligned, as every lane array in it: one AVX-512 register, never split across cache lines.
#[repr(align(64))]
pub struct RayLanes {
    /// Origins by axis: `origin[axis][lane]`.
    pub origin: [[f32; LANES]; 3],
    /// Directions by axis: `direction[axis][lane]`.
    pub direction: [[f32; LANES]; 3],
    /// Smallest accepted ray parameter of each lane.
    pub t_min: [f32; LANES],
    /// Hits of each lane must lie before this parameter.
    pub t_max: [f32; LANES],
}

impl RayLanes {
    /// The ray in lane `lane` (`lane < LANES`).
    #[must_use]
    #[inline(always)]
    pub fn ray(&self, lane: usize) -> Ray {
        Ray {
            origin: Vec3::new(self.origin[0][lane], self.origin[1][lane], self.origin[2][lane]),
            direction: Vec3::new(self.direction[0][lane], self.direction[1][lane], self.direction[2][lane]),
            t_min: self.t_min[lane],
            t_max: self.t_max[lane],
        }
    }

    /// Stores `ray` in lane `lane` (`lane < LANES`).
    #[inline(always)]
    pub fn set(&mut self, lane: usize, ray: &Ray) {
        for axis in 0..3 {
            self.origin[axis][lane] = ray.origin[axis];
            self.direction[axis][lane] = ray.direction[axis];
        }
        self.t_min[lane] = ray.t_min;
        self.t_max[lane] = ray.t_max;
    }

    /// The first [`LANES`] rays of `rays` in lanes 0, 1, …; lanes past the end of `rays` hold
    /// the all-zero ray (invalid: it hits nothing).
    #[must_use]
    pub fn from_rays(rays: &[Ray]) -> RayLanes {
        let mut r = RayLanes::default();
        for (lane, ray) in rays.iter().take(LANES).enumerate() {
            r.set(lane, ray);
        }
        r
    }
}

/// The closest hits of a packet by lane ([`Bvh::intersect_lanes_soa`]): lane `i` holds the
/// fields of the [`Hit`] of ray `i` when bit `i` of `hit` is set; other lanes' entries are
/// stale.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
// 64-byte aligned, as every lane array in it: one AVX-512 register, never split across cache lines.
#[repr(align(64))]
pub struct HitLanes {
    /// Lanes with a hit.
    pub hit: u16,
    /// [`Hit::t`] by lane.
    pub t: [f32; LANES],
    /// [`Hit::u`] by lane.
    pub u: [f32; LANES],
    /// [`Hit::v`] by lane.
    pub v: [f32; LANES],
    /// [`Hit::prim_idx`] by lane.
    pub prim_idx: [u32; LANES],
    /// [`Hit::normal`], `normal[axis][lane]`.
    pub normal: [[f32; LANES]; 3],
    /// [`Hit::point`], `point[axis][lane]`.
    pub point: [[f32; LANES]; 3],
    /// [`Hit::error`] by lane.
    pub error: [f32; LANES],
}

impl HitLanes {
    /// The hit of lane `lane`, if any.
    #[must_use]
    pub fn get(&self, lane: usize) -> Option<Hit> {
        (self.hit & (1 << lane) != 0).then(|| Hit {
            t: self.t[lane],
            prim_idx: self.prim_idx[lane],
            u: self.u[lane],
            v: self.v[lane],
            normal: Vec3::new(self.normal[0][lane], self.normal[1][lane], self.normal[2][lane]),
            point: Vec3::new(self.point[0][lane], self.point[1][lane], self.point[2][lane]),
            error: self.error[lane],
        })
    }

    /// Stores `hit` in lane `lane` (none: clears its bit).
    pub fn set(&mut self, lane: usize, hit: Option<Hit>) {
        let Some(h) = hit else {
            self.hit &= !(1 << lane);
            return;
        };
        self.hit |= 1 << lane;
        (self.t[lane], self.u[lane], self.v[lane], self.prim_idx[lane]) = (h.t, h.u, h.v, h.prim_idx);
        self.error[lane] = h.error;
        for axis in 0..3 {
            self.normal[axis][lane] = h.normal[axis];
            self.point[axis][lane] = h.point[axis];
        }
    }
}

/// The [`HitLanes`] of what a query found, `st`, for the lanes of `active`: per lane the
/// arithmetic of `Bvh::hit` (the face normal from the packet's corners, the point from the
/// barycentrics), the corners gathered ([`gather_corners`]) and the rest computed for all
/// lanes at once; spheres lane by lane.
#[inline(always)]
fn finish(isa: Isa, bvh: &Bvh, rays: &RayLanes, st: &LaneState, active: u16, out: &mut HitLanes) {
    let found = st.hit & active;
    if found == 0 || bvh.packets.is_empty() {
        out.hit &= !active;
        return;
    }
    let (corners, idx) = gather_corners(isa, &bvh.packets, found, st);
    let mut sphere = [false; LANES];
    for i in 0..LANES {
        let hit = found & (1 << i) != 0;
        out.prim_idx[i] = if hit { idx[i] } else { out.prim_idx[i] };
        sphere[i] = idx[i] & SPHERE_BIT != 0;
    }
    let spheres = pack(&sphere) & found;
    let [a, b, d] = &corners;
    for i in 0..LANES {
        let (ax, ay, az) = (a[0][i], a[1][i], a[2][i]);
        let (e1x, e1y, e1z) = (b[0][i] - ax, b[1][i] - ay, b[2][i] - az);
        let (e2x, e2y, e2z) = (d[0][i] - ax, d[1][i] - ay, d[2][i] - az);
        // glam's cross and normalize_or_zero, written out.
        let nx = e1y * e2z - e2y * e1z;
        let ny = e1z * e2x - e2z * e1x;
        let nz = e1x * e2y - e2x * e1y;
        let rcp = 1.0 / (nx * nx + ny * ny + nz * nz).sqrt();
        let ok = rcp.is_finite() && rcp > 0.0;
        let mut n = [if ok { nx * rcp } else { 0.0 }, if ok { ny * rcp } else { 0.0 }, if ok { nz * rcp } else { 0.0 }];
        if !ok {
            // Overflowed or underflowed squares (a triangle of edges over about 4e9): as
            // `Bvh::hit` finishes it.
            n = illum_core::normals::unit_or_zero(Vec3::new(nx, ny, nz)).to_array();
        }
        let (u, v) = (st.u[i], st.v[i]);
        let w = 1.0 - u - v;
        // Lanes outside `found` keep what they held.
        let keep = found & (1 << i) == 0;
        for axis in 0..3 {
            let point = w * a[axis][i] + u * b[axis][i] + v * d[axis][i];
            out.normal[axis][i] = if keep { out.normal[axis][i] } else { n[axis] };
            out.point[axis][i] = if keep { out.point[axis][i] } else { point };
        }
        let corner = |c: &[[f32; LANES]; 3]| [c[0][i], c[1][i], c[2][i]];
        let error = hit_error(corner(a), corner(b), corner(d), (w, u, v), n);
        out.error[i] = if keep { out.error[i] } else { error };
        out.t[i] = if keep { out.t[i] } else { st.t_far[i] };
        out.u[i] = if keep { out.u[i] } else { u };
        out.v[i] = if keep { out.v[i] } else { v };
    }
    for i in (0..LANES).filter(|&i| spheres & (1 << i) != 0) {
        let c = st.closest(i).expect("a hit lane");
        out.set(i, Some(bvh.hit(&rays.ray(i), c)));
    }
    out.hit = (out.hit & !active) | found;
}

// The gathers' layout: a packet's coordinates first, vector `3 c + axis` of four floats for
// corner c's axis, 16 bytes each (`Packet` is `repr(C)`).
const _: () = assert!(std::mem::offset_of!(Packet, v) == 0 && std::mem::size_of::<glam::Vec4>() == 16);

/// The corners of the triangle each lane of `found` hit, `corners[corner][axis][lane]`, and
/// its packet's index word (input index, sphere bit); other lanes hold zeros. With AVX-512 by
/// ten masked gathers of 16 lanes (AVX2: twice ten of 8): read lane by lane, the scalar stores
/// stalled the vector loads of the arithmetic that follows. Moves only: the same bits.
#[inline(always)]
#[allow(unsafe_code)]
#[cfg_attr(not(target_arch = "x86_64"), allow(unused_variables, reason = "the baseline alone needs no `isa`"))]
fn gather_corners(isa: Isa, packets: &[Packet], found: u16, st: &LaneState) -> ([[F; 3]; 3], U) {
    let mut corners = [[[0.0f32; LANES]; 3]; 3];
    let mut idx = [0u32; LANES];
    #[cfg(target_arch = "x86_64")]
    {
        // The byte offset of each lane's first coordinate, within i32 (the gathers' offsets) for
        // trees of up to 13 million packets; larger ones read lane by lane.
        let size = std::mem::size_of::<Packet>();
        let fits = packets.len() <= i32::MAX as usize / size;
        if fits && (isa.level() == Level::Avx512 || isa.level() == Level::Avx2) {
            let mut offset = [0i32; LANES];
            for i in 0..LANES {
                let hit = found & (1 << i) != 0;
                let p = if hit { st.packet[i] as usize } else { 0 };
                offset[i] = (p * size + (st.tri[i] as usize % 4) * 4) as i32;
            }
            let base = packets.as_ptr().cast::<u8>();
            // Where the index words lie in a packet, past its nine coordinate vectors.
            let idx_at = std::mem::offset_of!(Packet, idx);
            if isa.level() == Level::Avx512 {
                use std::arch::x86_64::{
                    _mm512_loadu_si512, _mm512_mask_i32gather_ps, _mm512_setzero_ps, _mm512_storeu_ps,
                };
                // SAFETY: `isa` is AVX-512's, so the processor has AVX-512 F (an `Isa` is a
                // proof of its instructions, `illum_core::isa`). The gathers read only the lanes
                // of `found`, each at `offset` (the lane's packet, a valid index: the query found
                // it there, and its triangle slot below 4) plus a field's offset inside that
                // `Packet`, so every read lies inside `packets`; the stores cover the 16 lanes of
                // each output array.
                unsafe {
                    let off = _mm512_loadu_si512(offset.as_ptr().cast());
                    for (c, corner) in corners.iter_mut().enumerate() {
                        for (axis, out) in corner.iter_mut().enumerate() {
                            let at = base.add((c * 3 + axis) * 16).cast::<f32>();
                            let v = _mm512_mask_i32gather_ps::<1>(_mm512_setzero_ps(), found, off, at);
                            _mm512_storeu_ps(out.as_mut_ptr(), v);
                        }
                    }
                    let v =
                        _mm512_mask_i32gather_ps::<1>(_mm512_setzero_ps(), found, off, base.add(idx_at).cast::<f32>());
                    _mm512_storeu_ps(idx.as_mut_ptr().cast(), v);
                }
            } else {
                use std::arch::x86_64::{
                    _mm256_castsi256_ps, _mm256_loadu_si256, _mm256_mask_i32gather_ps, _mm256_setzero_ps,
                    _mm256_storeu_ps,
                };
                // The lanes of `found` as all-ones words, the AVX2 gathers' mask.
                let mut mask = [0u32; LANES];
                for i in 0..LANES {
                    mask[i] = if found & (1 << i) != 0 { u32::MAX } else { 0 };
                }
                // SAFETY: as above, for AVX2 (`isa`), eight lanes at a time (lanes 0 and
                // 8 of each array): only the lanes of `found` are read, inside `packets`.
                unsafe {
                    for half in [0, 8] {
                        let off = _mm256_loadu_si256(offset[half..].as_ptr().cast());
                        let m = _mm256_castsi256_ps(_mm256_loadu_si256(mask[half..].as_ptr().cast()));
                        for (c, corner) in corners.iter_mut().enumerate() {
                            for (axis, out) in corner.iter_mut().enumerate() {
                                let at = base.add((c * 3 + axis) * 16).cast::<f32>();
                                let v = _mm256_mask_i32gather_ps::<1>(_mm256_setzero_ps(), at, off, m);
                                _mm256_storeu_ps(out[half..].as_mut_ptr(), v);
                            }
                        }
                        let at = base.add(idx_at).cast::<f32>();
                        let v = _mm256_mask_i32gather_ps::<1>(_mm256_setzero_ps(), at, off, m);
                        _mm256_storeu_ps(idx[half..].as_mut_ptr().cast(), v);
                    }
                }
            }
            return (corners, idx);
        }
    }
    // Lane by lane, without branches (lanes without a hit read packet 0): per-lane branches
    // on the hit and glam's `Vec4` index (a match) mispredict on incoherent hits.
    let last = packets.len() - 1;
    for i in 0..LANES {
        let hit = found & (1 << i) != 0;
        let p = &packets[(if hit { st.packet[i] as usize } else { 0 }).min(last)];
        let lane = st.tri[i] as usize % 4;
        for (c, corner) in corners.iter_mut().enumerate() {
            for axis in 0..3 {
                // Through `AsRef`, one load from the packet (`to_array` copied the whole
                // vector to the stack and read the lane back).
                let coords: &[f32; 4] = p.v[c][axis].as_ref();
                corner[axis][i] = if hit { coords[lane] } else { 0.0 };
            }
        }
        idx[i] = if hit { p.idx[lane] } else { 0 };
    }
    (corners, idx)
}

/// Per-lane constants of a query.
// 64-byte aligned, as every lane array in it (in declaration order, `uniform` last): one
// AVX-512 register, never split across cache lines.
#[repr(C, align(64))]
struct LaneRays {
    origin: [F; 3],
    inv_dir: [F; 3],
    /// `inv_dir` times `ROBUST_EXIT_RCP`.
    inv_dir_exit: [F; 3],
    t_min: F,
    /// The watertight permutation (kx, ky, kz) of each lane.
    k: [U; 3],
    /// All ones where `k[j]` is 0 (`k_is[j][0]`) or 1 (`k_is[j][1]`), else zero.
    k_is: [[U; 2]; 3],
    /// The origin in each lane's permuted order.
    perm_origin: [F; 3],
    /// The watertight shear of each lane.
    shear: [F; 3],
    /// The permutation of every valid lane when they all share one (coherent rays), which
    /// lets the triangle test permute a triangle's corners once instead of in every lane.
    uniform: Option<[usize; 3]>,
}

/// What a query has found so far, per lane.
// 64-byte aligned, as every lane array in it: one AVX-512 register, never split across cache lines.
#[repr(align(64))]
struct LaneState {
    /// The nearest hit's `t` where `hit` has the lane, else the capped `t_max`.
    t_far: F,
    u: F,
    v: F,
    packet: U,
    tri: U,
    /// Lanes with a hit.
    hit: u16,
}

impl LaneState {
    /// Nothing found yet.
    fn new() -> LaneState {
        LaneState {
            t_far: [0.0; LANES],
            u: [0.0; LANES],
            v: [0.0; LANES],
            packet: [NO_PRIM; LANES],
            tri: [0; LANES],
            hit: 0,
        }
    }

    #[inline(always)]
    fn closest(&self, lane: usize) -> Option<Closest> {
        (self.hit & (1 << lane) != 0).then(|| Closest {
            t: self.t_far[lane],
            u: self.u[lane],
            v: self.v[lane],
            packet: self.packet[lane],
            lane: self.tri[lane],
        })
    }

    #[inline(always)]
    fn set(&mut self, lane: usize, c: Option<Closest>) {
        if let Some(c) = c {
            self.t_far[lane] = c.t;
            self.u[lane] = c.u;
            self.v[lane] = c.v;
            self.packet[lane] = c.packet;
            self.tri[lane] = c.lane;
            self.hit |= 1 << lane;
        }
    }
}

/// `a < b ? a : b`: one `minps` on x86 (the single-ray box test's `Vec4::min`); no NaN reaches
/// it.
#[inline(always)]
fn min(a: f32, b: f32) -> f32 {
    if a < b { a } else { b }
}

/// `a > b ? a : b`, the counterpart of [`min`].
#[inline(always)]
fn max(a: f32, b: f32) -> f32 {
    if a > b { a } else { b }
}

/// The least of `v` by a tree of [`min`]s: LANES/2, then LANES/4, ... independent ones.
#[inline(always)]
fn min_lanes(v: &F) -> f32 {
    let mut a = *v;
    let mut half = LANES / 2;
    while half > 0 {
        for i in 0..half {
            a[i] = min(a[i], a[i + half]);
        }
        half /= 2;
    }
    a[0]
}

/// The bits of the lanes where `f` holds.
#[inline(always)]
fn bits(f: impl Fn(usize) -> bool) -> u16 {
    let mut b = [false; LANES];
    for i in 0..LANES {
        b[i] = f(i);
    }
    pack(&b)
}

/// The lane mask of 16 flags, lane `i`'s flag as bit `i`. On x86-64 by SSE2 (part of the
/// baseline): the flags as 16 bytes, shifted into their sign bits and gathered by one
/// `pmovmskb`, which compilers turn into a mask-register move where AVX-512 made the flags (a
/// loop of shifts and ors compiles to a chain of shuffles, and the portable form below to byte
/// extractions). Elsewhere eight flags (bytes 0 or 1) at a time gathered into the top byte of a
/// product, (Σ b_i 2^{8i}) · Σ 2^{56−7i} = Σ b_i 2^{56+i} + terms above 2^63 or below 2^56
/// that never carry into it.
#[inline(always)]
#[must_use]
#[allow(unsafe_code)]
pub fn pack(b: &[bool; LANES]) -> u16 {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_loadu_si128, _mm_movemask_epi8, _mm_slli_epi16};
        // SAFETY: SSE2 is part of every x86-64 target; the load reads the 16 bytes of `b`
        // (a bool is one byte, 0 or 1) with no alignment asked.
        unsafe {
            let v = _mm_loadu_si128(b.as_ptr().cast());
            // Bit 0 of each byte to bit 7: 16-bit shifts by 7 move nothing across bytes, as
            // every byte is 0 or 1.
            _mm_movemask_epi8(_mm_slli_epi16::<7>(v)) as u16
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        const M: u64 = 0x0102_0408_1020_4080;
        let mut lo = [0u8; 8];
        let mut hi = [0u8; 8];
        for i in 0..8 {
            lo[i] = u8::from(b[i]);
            hi[i] = u8::from(b[i + 8]);
        }
        let lo = u64::from_le_bytes(lo).wrapping_mul(M) >> 56;
        let hi = u64::from_le_bytes(hi).wrapping_mul(M) >> 56;
        (lo | (hi << 8)) as u16
    }
}

/// `table[idx[i]]` in every lane `i`, for indices below 16 (higher ones are taken modulo 16):
/// a lookup in a table small enough for registers. With AVX-512 one permute instruction, with
/// AVX2 two and a blend, in the baseline lane by lane; the same values every way. In code
/// inlined into a copy that [`illum_core::multiversion!`] compiles for `isa` (as the path
/// tracer's bounce loop), the permutes are inlined.
#[inline(always)]
#[must_use]
pub fn lookup16(isa: Isa, table: &[f32; LANES], idx: &[u32; LANES]) -> [f32; LANES] {
    lookup(isa, table, idx)
}

/// `table[idx[i]]` in every lane `i` for a table of 32 entries (indices taken modulo 32), as
/// [`lookup16`]: with AVX-512 one two-table permute, with AVX2 four permutes and three blends.
#[inline(always)]
#[must_use]
pub fn lookup32(isa: Isa, table: &[f32; 32], idx: &[u32; LANES]) -> [f32; LANES] {
    lookup(isa, table, idx)
}

/// [`lookup16`] and [`lookup32`]: `N` is 16 or 32.
#[inline(always)]
#[allow(unsafe_code)]
fn lookup<const N: usize>(isa: Isa, table: &[f32; N], idx: &[u32; LANES]) -> [f32; LANES] {
    const { assert!(N == 16 || N == 32, "tables of 16 or 32 entries") };
    let mut out = [0.0f32; LANES];
    match isa.level() {
        #[cfg(target_arch = "x86_64")]
        Level::Avx512 => {
            use std::arch::x86_64::{
                _mm512_loadu_ps, _mm512_loadu_si512, _mm512_permutex2var_ps, _mm512_permutexvar_ps, _mm512_storeu_ps,
            };
            // SAFETY: the processor has AVX-512 F (`isa` is AVX-512's, a proof of it:
            // `illum_core::isa`); the loads cover the 16 or 32 entries of `table` and the 16
            // lanes of `idx`, the store the 16 of `out`.
            unsafe {
                let (k, lo) = (_mm512_loadu_si512(idx.as_ptr().cast()), _mm512_loadu_ps(table.as_ptr()));
                let v = if N == 32 {
                    _mm512_permutex2var_ps(lo, k, _mm512_loadu_ps(table[16..].as_ptr()))
                } else {
                    _mm512_permutexvar_ps(k, lo)
                };
                _mm512_storeu_ps(out.as_mut_ptr(), v);
            }
        }
        #[cfg(target_arch = "x86_64")]
        Level::Avx2 => {
            use std::arch::x86_64::{
                _mm256_blendv_ps, _mm256_castsi256_ps, _mm256_loadu_ps, _mm256_loadu_si256, _mm256_permutevar8x32_ps,
                _mm256_slli_epi32, _mm256_storeu_ps,
            };
            // SAFETY: the processor has AVX2 (as above); each load and store covers 8 entries
            // of `table` (at 0, 8, and for 32 entries 16, 24), `idx` or `out` (at 0 and 8).
            unsafe {
                let t = [
                    _mm256_loadu_ps(table.as_ptr()),
                    _mm256_loadu_ps(table[8..].as_ptr()),
                    _mm256_loadu_ps(table[16 % N..].as_ptr()),
                    _mm256_loadu_ps(table[24 % N..].as_ptr()),
                ];
                for half in [0, 8] {
                    let k = _mm256_loadu_si256(idx[half..].as_ptr().cast());
                    // Bits 3 and 4 of the index, each moved into the sign bit, pick the eighth.
                    let b3 = _mm256_castsi256_ps(_mm256_slli_epi32::<28>(k));
                    let p0 = _mm256_permutevar8x32_ps(t[0], k);
                    let p1 = _mm256_permutevar8x32_ps(t[1], k);
                    let mut v = _mm256_blendv_ps(p0, p1, b3);
                    if N == 32 {
                        let b4 = _mm256_castsi256_ps(_mm256_slli_epi32::<27>(k));
                        let p2 = _mm256_permutevar8x32_ps(t[2], k);
                        let p3 = _mm256_permutevar8x32_ps(t[3], k);
                        v = _mm256_blendv_ps(v, _mm256_blendv_ps(p2, p3, b3), b4);
                    }
                    _mm256_storeu_ps(out[half..].as_mut_ptr(), v);
                }
            }
        }
        Level::Base => {
            for i in 0..LANES {
                out[i] = table[idx[i] as usize % N];
            }
        }
    }
    out
}

/// The lanes of `rays` set in `active` that are valid rays, and their constants: per lane
/// the values of `RayData::new` and `WatertightRay::new`, computed with selects for all lanes
/// at once (the same operations, so the same bits).
#[inline(always)]
fn prepare<'a>(
    rays: &RayLanes,
    active: u16,
    st: &mut LaneState,
    slot: &'a mut MaybeUninit<LaneRays>,
) -> (&'a LaneRays, u16) {
    // Computed in registers and written once into the caller's `slot`, which is never
    // zeroed first (zeroing the 1.8 kB took 10 % of a shadow query; built and returned, the
    // struct was copied at the start of every query).
    let mut inv_dir = [[0.0f32; LANES]; 3];
    let mut inv_dir_exit = [[0.0f32; LANES]; 3];
    let mut ks = [[0u32; LANES]; 3];
    let mut k_is = [[[0u32; LANES]; 2]; 3];
    let mut perm_origin = [[0.0f32; LANES]; 3];
    let mut shear = [[0.0f32; LANES]; 3];
    let mut ok = [false; LANES];
    for i in 0..LANES {
        let o = [rays.origin[0][i], rays.origin[1][i], rays.origin[2][i]];
        let d = [rays.direction[0][i], rays.direction[1][i], rays.direction[2][i]];
        let (t_min, t_max) = (rays.t_min[i], rays.t_max[i]);
        // `valid_ray`, without branches.
        ok[i] = o[0].is_finite()
            & o[1].is_finite()
            & o[2].is_finite()
            & d[0].is_finite()
            & d[1].is_finite()
            & d[2].is_finite()
            & ((d[0] != 0.0) | (d[1] != 0.0) | (d[2] != 0.0))
            & t_min.is_finite()
            & (t_min < t_max);
        // As RayData::new: a zero component becomes the tiniest normal float of its sign.
        for axis in 0..3 {
            let safe = d[axis].abs().max(f32::MIN_POSITIVE).copysign(d[axis]);
            let inv = 1.0 / safe;
            inv_dir[axis][i] = inv;
            inv_dir_exit[axis][i] = inv * ROBUST_EXIT_RCP;
        }
        // As WatertightRay::new: z the largest |component|, x and y the next two in cyclic
        // order, swapped when d_z < 0.
        let (ax, ay, az) = (d[0].abs(), d[1].abs(), d[2].abs());
        let kz: u32 = if ax > ay {
            if ax > az { 0 } else { 2 }
        } else if ay > az {
            1
        } else {
            2
        };
        let pick = |v: &[f32; 3], k: u32| {
            if k == 0 {
                v[0]
            } else if k == 1 {
                v[1]
            } else {
                v[2]
            }
        };
        let dz = pick(&d, kz);
        let kx0 = if kz == 0 {
            1
        } else if kz == 1 {
            2
        } else {
            0
        };
        let ky0 = if kz == 0 {
            2
        } else if kz == 1 {
            0
        } else {
            1
        };
        let (kx, ky) = if dz < 0.0 { (ky0, kx0) } else { (kx0, ky0) };
        let k = [kx, ky, kz];
        for j in 0..3 {
            ks[j][i] = k[j];
            k_is[j][0][i] = if k[j] == 0 { u32::MAX } else { 0 };
            k_is[j][1][i] = if k[j] == 1 { u32::MAX } else { 0 };
            perm_origin[j][i] = pick(&o, k[j]);
        }
        shear[0][i] = pick(&d, kx) / dz;
        shear[1][i] = pick(&d, ky) / dz;
        shear[2][i] = 1.0 / dz;
        // Capped so that the empty slots of wide nodes (boxes at +∞) are never entered; a
        // select, not a branch (t_max is no NaN where it is taken: t_min < t_max).
        let capped = if t_max < f32::MAX { t_max } else { f32::MAX };
        st.t_far[i] = if ok[i] & (active & (1 << i) != 0) { capped } else { st.t_far[i] };
    }
    let valid = pack(&ok) & active;
    let uniform = if valid == 0 {
        None
    } else {
        let f = valid.trailing_zeros() as usize;
        // Lanes whose first two axes differ from lane f's, by compares of all lanes (a
        // short-circuiting `all` stayed a scalar loop of branches: 2.5 % of the query time).
        let (k0, k1) = (ks[0][f], ks[1][f]);
        let differ = bits(|i| (ks[0][i] != k0) | (ks[1][i] != k1)) & valid;
        (differ == 0).then(|| [k0 as usize, k1 as usize, ks[2][f] as usize])
    };
    let l = slot.write(LaneRays {
        uniform,
        origin: rays.origin,
        inv_dir,
        inv_dir_exit,
        t_min: rays.t_min,
        k: ks,
        k_is,
        perm_origin,
        shear,
    });
    (l, valid)
}

/// Each lane's bound for box tests, as the single-ray traversal computes it.
#[inline(always)]
fn culls(t_far: &F) -> F {
    let mut c = [0.0; LANES];
    for i in 0..LANES {
        c[i] = cull_bound(t_far[i]);
    }
    c
}

/// The lanes of `active` whose interval `[t_min, t_cull]` overlaps box `b` (`[lo, hi]` by
/// axis), with every lane's entry distance in `t`: per lane the arithmetic of
/// `NodeWide::entry`.
#[inline(always)]
fn enter(l: &LaneRays, t_cull: &F, b: &[f32; 6], active: u16, t: &mut F) -> u16 {
    let mut ok = [false; LANES];
    for i in 0..LANES {
        let mut near = [0.0; 3];
        let mut far = [0.0; 3];
        for a in 0..3 {
            let down = l.inv_dir[a][i] < 0.0;
            let (n, f) = if down { (b[a + 3], b[a]) } else { (b[a], b[a + 3]) };
            near[a] = (n - l.origin[a][i]) * l.inv_dir[a][i];
            far[a] = (f - l.origin[a][i]) * l.inv_dir_exit[a][i];
        }
        let t_enter = max(max(near[0], near[1]), max(near[2], l.t_min[i]));
        let t_exit = min(min(far[0], far[1]), min(far[2], t_cull[i]));
        t[i] = t_enter;
        ok[i] = t_enter <= t_exit;
    }
    bits(|i| ok[i]) & active
}

/// Hits of one triangle for every lane: which lanes of `active` hit it with
/// `t_min ≤ t < t_far`, and their `t` and weights of the second and third corner. Per lane the
/// operations of `WatertightRay::intersect_one`, in its order.
#[inline(always)]
fn triangle<const PERMUTED: bool>(
    isa: Isa,
    l: &LaneRays,
    tri: &[[f32; 3]; 3],
    t_far: &F,
    active: u16,
) -> (u16, F, F, F) {
    // The corners' coordinates in each lane's permuted order, `q[corner][j][lane]`; with
    // `PERMUTED`, `tri` is already in the order every lane shares.
    let q = if PERMUTED { [[[0.0; LANES]; 3]; 3] } else { permute(isa, l, tri) };
    // Corners relative to the origin in the lane's permuted frame, then sheared.
    let mut e = [[0.0f32; LANES]; 6];
    let mut zero = [false; LANES];
    for i in 0..LANES {
        let pick = |c: usize, j: usize| if PERMUTED { tri[c][j] } else { q[c][j][i] };
        let rel = |c: usize| {
            [pick(c, 0) - l.perm_origin[0][i], pick(c, 1) - l.perm_origin[1][i], pick(c, 2) - l.perm_origin[2][i]]
        };
        let (a, b, c) = (rel(0), rel(1), rel(2));
        let (sx, sy) = (l.shear[0][i], l.shear[1][i]);
        let (ax, ay) = (a[0] - sx * a[2], a[1] - sy * a[2]);
        let (bx, by) = (b[0] - sx * b[2], b[1] - sy * b[2]);
        let (cx, cy) = (c[0] - sx * c[2], c[1] - sy * c[2]);
        let u = cx * by - cy * bx;
        let v = ax * cy - ay * cx;
        let w = bx * ay - by * ax;
        e[0][i] = u;
        e[1][i] = v;
        e[2][i] = w;
        e[3][i] = a[2];
        e[4][i] = b[2];
        e[5][i] = c[2];
        zero[i] = u == 0.0 || v == 0.0 || w == 0.0;
    }
    let zeros = bits(|i| zero[i]) & active;
    if zeros != 0 {
        // Out of line and by value, so that `e` stays in registers on the common path.
        e = redo_zeros::<PERMUTED>(l, tri, zeros, e);
    }
    let mut ok = [false; LANES];
    let mut wide = [false; LANES];
    let mut ts = [0.0f32; LANES];
    let mut dets = [0.0f32; LANES];
    for i in 0..LANES {
        let (u, v, w) = (e[0][i], e[1][i], e[2][i]);
        let negative = u < 0.0 || v < 0.0 || w < 0.0;
        let positive = u > 0.0 || v > 0.0 || w > 0.0;
        let det = u + v + w;
        let sz = l.shear[2][i];
        let t_scaled = u * (sz * e[3][i]) + v * (sz * e[4][i]) + w * (sz * e[5][i]);
        let (lo, hi) = (l.t_min[i] * det, (t_far[i] * RANGE_SLACK) * det);
        let det_positive = det > 0.0;
        let in_up = t_scaled >= lo && t_scaled < hi;
        let in_down = t_scaled <= lo && t_scaled > hi;
        let in_range = if det_positive { in_up } else { in_down };
        // Overflowed (coordinates beyond about 1e12): ends in double precision, below.
        wide[i] = !t_scaled.is_finite();
        ok[i] = !(negative && positive) && det != 0.0 && in_range && !wide[i];
        ts[i] = t_scaled;
        dets[i] = det;
    }
    let candidates = bits(|i| ok[i]) & active;
    let wide = bits(|i| wide[i]) & active;
    if candidates == 0 && wide == 0 {
        return (0, [0.0; LANES], [0.0; LANES], [0.0; LANES]);
    }
    let (mut t, mut u, mut v) = ([0.0f32; LANES], [0.0f32; LANES], [0.0f32; LANES]);
    let mut exact = [false; LANES];
    for i in 0..LANES {
        let rcp = 1.0 / dets[i];
        t[i] = ts[i] * rcp;
        u[i] = e[1][i] * rcp;
        v[i] = e[2][i] * rcp;
        // The division may round t just outside the range.
        exact[i] = t[i] >= l.t_min[i] && t[i] < t_far[i];
    }
    let mut hits = (candidates & bits(|i| exact[i]), t, u, v);
    if wide != 0 {
        finish_wide(l, &e, t_far, wide, &mut hits);
    }
    hits
}

/// The lanes of [`triangle`] whose scaled distance overflowed, in double precision
/// ([`crate::triangle::finish_wide`], as the one-ray tests do), merged into `hits`.
#[cold]
#[inline(never)]
fn finish_wide(l: &LaneRays, e: &[[f32; LANES]; 6], t_far: &F, wide: u16, hits: &mut (u16, F, F, F)) {
    for i in (0..LANES).filter(|&i| wide & (1 << i) != 0) {
        let z = [e[3][i], e[4][i], e[5][i]];
        if let Some(h) = crate::triangle::finish_wide(e[0][i], e[1][i], e[2][i], l.shear[2][i], z, l.t_min[i], t_far[i])
        {
            hits.0 |= 1 << i;
            (hits.1[i], hits.2[i], hits.3[i]) = (h.t, h.u, h.v);
        }
    }
}

/// Coordinate `k[j][i]` of each corner of `tri` in lane `i`: `q[corner][j][i]`. With AVX-512
/// one permute per coordinate (the corner's x, y, z as a table, each lane's index into it),
/// with AVX2 two; in the baseline by bitwise selects (as `p[k]`, the compiler would gather).
/// Moves, no arithmetic: the same bits every way.
#[inline(always)]
#[allow(unsafe_code)]
#[cfg_attr(not(target_arch = "x86_64"), allow(unused_variables, reason = "the baseline alone needs no `isa`"))]
fn permute(isa: Isa, l: &LaneRays, tri: &[[f32; 3]; 3]) -> [[F; 3]; 3] {
    let mut q = [[[0.0f32; LANES]; 3]; 3];
    #[cfg(target_arch = "x86_64")]
    if isa.level() == Level::Avx512 {
        use std::arch::x86_64::{_mm512_loadu_si512, _mm512_permutexvar_ps, _mm512_set_ps, _mm512_storeu_ps};
        // SAFETY: `isa` is AVX-512's, so the processor has AVX-512 F (`illum_core::isa`); the loads and stores cover exactly
        // the 16 lanes of `l.k[j]` and `q[c][j]`.
        unsafe {
            let k = [0, 1, 2].map(|j| _mm512_loadu_si512(l.k[j].as_ptr().cast()));
            for (c, p) in tri.iter().enumerate() {
                let table =
                    _mm512_set_ps(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, p[2], p[1], p[0]);
                for j in 0..3 {
                    _mm512_storeu_ps(q[c][j].as_mut_ptr(), _mm512_permutexvar_ps(k[j], table));
                }
            }
        }
        return q;
    }
    #[cfg(target_arch = "x86_64")]
    if isa.level() == Level::Avx2 {
        use std::arch::x86_64::{_mm256_loadu_si256, _mm256_permutevar8x32_ps, _mm256_set_ps, _mm256_storeu_ps};
        // SAFETY: as above, for AVX2 (`isa`); each load and store covers 8 lanes of
        // `l.k[j]` or `q[c][j]`, at lanes 0 and 8.
        unsafe {
            for (c, p) in tri.iter().enumerate() {
                let table = _mm256_set_ps(0.0, 0.0, 0.0, 0.0, 0.0, p[2], p[1], p[0]);
                for j in 0..3 {
                    for half in [0, 8] {
                        let k = _mm256_loadu_si256(l.k[j][half..].as_ptr().cast());
                        _mm256_storeu_ps(q[c][j][half..].as_mut_ptr(), _mm256_permutevar8x32_ps(table, k));
                    }
                }
            }
        }
        return q;
    }
    for (c, p) in tri.iter().enumerate() {
        let (x, y, z) = (p[0].to_bits(), p[1].to_bits(), p[2].to_bits());
        for j in 0..3 {
            for i in 0..LANES {
                let (is0, is1) = (l.k_is[j][0][i], l.k_is[j][1][i]);
                q[c][j][i] = f32::from_bits((x & is0) | (y & is1) | (z & !(is0 | is1)));
            }
        }
    }
    q
}

/// The edge functions of the lanes in `zeros` (one of them exactly zero) redone in f64, where
/// the products of two floats are exact, from the sheared corners (recomputed for those lanes
/// with the same operations).
#[cold]
#[inline(never)]
fn redo_zeros<const PERMUTED: bool>(l: &LaneRays, tri: &[[f32; 3]; 3], zeros: u16, mut e: [F; 6]) -> [F; 6] {
    let mut bits = zeros;
    while bits != 0 {
        let i = bits.trailing_zeros() as usize;
        bits &= bits - 1;
        // A permuted `tri` is already in the lane's order.
        let k = if PERMUTED { [0, 1, 2] } else { [l.k[0][i] as usize, l.k[1][i] as usize, l.k[2][i] as usize] };
        let o = [l.perm_origin[0][i], l.perm_origin[1][i], l.perm_origin[2][i]];
        let rel = |p: &[f32; 3]| [p[k[0]] - o[0], p[k[1]] - o[1], p[k[2]] - o[2]];
        let (a, b, c) = (rel(&tri[0]), rel(&tri[1]), rel(&tri[2]));
        let (sx, sy) = (l.shear[0][i], l.shear[1][i]);
        let (ax, ay) = (a[0] - sx * a[2], a[1] - sy * a[2]);
        let (bx, by) = (b[0] - sx * b[2], b[1] - sy * b[2]);
        let (cx, cy) = (c[0] - sx * c[2], c[1] - sy * c[2]);
        let f = |p: f32, q: f32, r: f32, s: f32| (f64::from(p) * f64::from(q) - f64::from(r) * f64::from(s)) as f32;
        e[0][i] = f(cx, by, cy, bx);
        e[1][i] = f(ax, cy, ay, cx);
        e[2][i] = f(bx, ay, by, ax);
    }
    e
}

/// Tests the packets of a leaf for the lanes in `lanes`; with `ANY`, lanes with a hit join
/// `done`.
#[inline(always)]
#[allow(clippy::too_many_arguments, reason = "the query's state, passed apart as the kernel keeps it")]
fn leaf_lanes<const ANY: bool>(
    isa: Isa,
    packets: &[Packet],
    range: std::ops::Range<usize>,
    l: &LaneRays,
    rays: &RayLanes,
    mut lanes: u16,
    st: &mut LaneState,
    done: &mut u16,
) {
    let start = range.start;
    for (k, p) in packets[range].iter().enumerate() {
        if lanes == 0 {
            return;
        }
        let packet = (start + k) as u32;
        if p.is_sphere() {
            let (center, radius) = p.sphere_data();
            let mut bits = lanes;
            while bits != 0 {
                let i = bits.trailing_zeros() as usize;
                bits &= bits - 1;
                let ray = rays.ray(i);
                if let Some(t) = intersect_sphere(center, radius, ray.origin, ray.direction, ray.t_min, st.t_far[i]) {
                    st.set(i, Some(Closest { t, u: 0.0, v: 0.0, packet, lane: 0 }));
                    if ANY {
                        *done |= 1 << i;
                        lanes &= !(1 << i);
                    }
                }
            }
            continue;
        }
        if lanes.count_ones() <= SPARSE_LEAF {
            // Few lanes: each ray against the four triangles at once, the single-ray test
            // (the same operations per pair), cheaper than four tests of all sixteen lanes.
            let valid = p.valid();
            let mut any = 0u16;
            let mut bits = lanes;
            while bits != 0 {
                let i = bits.trailing_zeros() as usize;
                bits &= bits - 1;
                let w = WatertightRay::from_parts(
                    [l.k[0][i] as usize, l.k[1][i] as usize, l.k[2][i] as usize],
                    [l.perm_origin[0][i], l.perm_origin[1][i], l.perm_origin[2][i]],
                    [l.shear[0][i], l.shear[1][i], l.shear[2][i]],
                );
                let h = w.intersect4(&p.v, valid, l.t_min[i], st.t_far[i]);
                if h.mask == 0 {
                    continue;
                }
                // The nearest triangle, the lowest on ties (as the loop below picks).
                let t = h.t.to_array();
                let mut tri = h.mask.trailing_zeros() as usize % 4;
                let mut rest = h.mask & (h.mask - 1);
                while rest != 0 {
                    let j = rest.trailing_zeros() as usize % 4;
                    rest &= rest - 1;
                    if t[j] < t[tri] {
                        tri = j;
                    }
                }
                st.t_far[i] = t[tri];
                st.u[i] = h.u.to_array()[tri];
                st.v[i] = h.v.to_array()[tri];
                st.tri[i] = tri as u32;
                st.packet[i] = packet;
                any |= 1 << i;
            }
            st.hit |= any;
            if ANY {
                *done |= any;
                lanes &= !any;
            }
            continue;
        }
        // All four triangles against the bound from before the packet; the nearest kept, the
        // lowest triangle on ties (as the single-ray leaf picks among its four lanes).
        let (mut best_t, mut best_u, mut best_v) = ([f32::INFINITY; LANES], [0.0f32; LANES], [0.0f32; LANES]);
        let mut best_tri = [0u32; LANES];
        let mut any = 0u16;
        let valid = p.valid();
        for j in 0..4 {
            if valid & (1 << j) == 0 {
                continue;
            }
            let tri = [p.corner(0, j).to_array(), p.corner(1, j).to_array(), p.corner(2, j).to_array()];
            let (m, t, u, v) = match l.uniform {
                // Every lane shares the permutation: the corners permuted once.
                Some(k) => {
                    let perm = |c: &[f32; 3]| [c[k[0] % 3], c[k[1] % 3], c[k[2] % 3]];
                    triangle::<true>(isa, l, &[perm(&tri[0]), perm(&tri[1]), perm(&tri[2])], &st.t_far, lanes)
                }
                None => triangle::<false>(isa, l, &tri, &st.t_far, lanes),
            };
            if m == 0 {
                continue;
            }
            any |= m;
            for i in 0..LANES {
                let take = m & (1 << i) != 0 && t[i] < best_t[i];
                if take {
                    best_t[i] = t[i];
                    best_u[i] = u[i];
                    best_v[i] = v[i];
                    best_tri[i] = j as u32;
                }
            }
        }
        if any == 0 {
            continue;
        }
        for i in 0..LANES {
            if any & (1 << i) != 0 {
                st.t_far[i] = best_t[i];
                st.u[i] = best_u[i];
                st.v[i] = best_v[i];
                st.tri[i] = best_tri[i];
                st.packet[i] = packet;
            }
        }
        st.hit |= any;
        if ANY {
            *done |= any;
            lanes &= !any;
        }
    }
}

/// A leaf entered by at most this many lanes tests each of their rays against its triangles
/// four at a time (the single-ray test) instead of each triangle against all sixteen lanes.
const SPARSE_LEAF: u32 = 5;

/// Stack entries kept inline; deeper ones spill to the heap.
const INLINE_STACK: usize = 48;

/// The smallest of `t` over the lanes of `m` (+∞ for none): with AVX-512 one masked
/// reduction; otherwise by a tree of minima (a chain of sixteen dependent ones cost 7 % of the
/// closest-hit query), which LLVM compiled for AVX-512 into pairs of lanes, each with its own
/// mask moves (4.6 % of the Cornell render). Minima are exact, so every way gives the same key
/// (but for the sign of a zero, which only orders two children entered at 0).
#[inline(always)]
#[allow(unsafe_code)]
#[cfg_attr(not(target_arch = "x86_64"), allow(unused_variables, reason = "the baseline alone needs no `isa`"))]
fn entry_key(isa: Isa, t: &F, m: u16) -> f32 {
    #[cfg(target_arch = "x86_64")]
    if isa.level() == Level::Avx512 {
        use std::arch::x86_64::{_mm512_loadu_ps, _mm512_mask_reduce_min_ps};
        // SAFETY: `isa` is AVX-512's, so the processor has AVX-512 F (`illum_core::isa`); the load covers the 16 lanes of `t`.
        return unsafe { _mm512_mask_reduce_min_ps(m, _mm512_loadu_ps(t.as_ptr())) };
    }
    let mut k16 = [f32::INFINITY; LANES];
    for (i, (k, &ti)) in k16.iter_mut().zip(t).enumerate() {
        *k = if m & (1 << i) != 0 { ti } else { f32::INFINITY };
    }
    min_lanes(&k16)
}

/// Pending children: link and the lanes that entered it. No entry distances: a lane whose
/// nearest hit has moved in front of a popped box only costs that box's tests, whose `t_far`
/// bounds reject it, and the stack stays small enough to initialise on every query.
struct LaneStack {
    /// Entries below the length are written (by `push`); the others are never read, so the
    /// arrays are not zeroed at the start of every query.
    links: [MaybeUninit<Link>; INLINE_STACK],
    masks: [MaybeUninit<u16>; INLINE_STACK],
    spill: Vec<(Link, u16)>,
}

impl LaneStack {
    #[inline(always)]
    fn push(&mut self, len: &mut usize, link: Link, mask: u16) {
        if *len < INLINE_STACK {
            self.links[*len].write(link);
            self.masks[*len].write(mask);
        } else {
            self.spill_push((link, mask));
        }
        *len += 1;
    }

    /// Pops the next entry with the lanes that entered it.
    #[inline(always)]
    fn pop(&mut self, len: &mut usize) -> Option<(Link, u16)> {
        if *len == 0 {
            return None;
        }
        *len -= 1;
        if *len < INLINE_STACK {
            // SAFETY: entry `len` lies below the length before this pop, so `push` wrote it
            // (the length only grows by `push`, which writes the entry it counts).
            #[allow(unsafe_code)]
            unsafe {
                Some((self.links[*len].assume_init(), self.masks[*len].assume_init()))
            }
        } else {
            Some(self.spill_pop())
        }
    }

    #[cold]
    #[inline(never)]
    fn spill_push(&mut self, e: (Link, u16)) {
        self.spill.push(e);
    }

    #[cold]
    #[inline(never)]
    fn spill_pop(&mut self) -> (Link, u16) {
        self.spill.pop().expect("pushed before")
    }
}

/// The packet query over a 4·H-wide tree: fills `st` for the valid lanes of `active`.
#[inline(always)]
fn kernel<const ANY: bool, const H: usize>(
    isa: Isa,
    nodes: &[NodeWide<H>],
    packets: &[Packet],
    rays: &RayLanes,
    active: u16,
    st: &mut LaneState,
) {
    let mut slot = MaybeUninit::uninit();
    let (l, valid) = prepare(rays, active, st, &mut slot);
    if valid == 0 || nodes.is_empty() {
        return;
    }
    // Lanes left alone: the single-ray query.
    let scalar = |lanes: u16, start: usize, st: &mut LaneState| {
        let mut bits = lanes;
        while bits != 0 {
            let i = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            let ray = rays.ray(i);
            let r = RayData::new(&ray);
            let c = traverse_from::<ANY, NodeWide<H>>(nodes, packets, &ray, &r, start, st.t_far[i], st.closest(i));
            st.set(i, c);
        }
    };
    if valid.count_ones() <= START_SCALAR {
        scalar(valid, 0, st);
        return;
    }
    let mut done = 0u16;
    let mut stack = LaneStack {
        links: [MaybeUninit::uninit(); INLINE_STACK],
        masks: [MaybeUninit::uninit(); INLINE_STACK],
        spill: Vec::new(),
    };
    let mut sp = 0;
    let mut node = 0usize;
    let mut mask = valid;
    let mut t = [[0.0f32; LANES]; 8];
    loop {
        // Interior node `node`, entered by the lanes of `mask`.
        let n = &nodes[node];
        let cull = culls(&st.t_far);
        let mut masks = [0u16; 8];
        let mut keys = [f32::INFINITY; 8];
        let mut order = [0u8; 8];
        let mut count = 0;
        for c in 0..4 * H {
            let link = n.link(c);
            if link == Link::EMPTY {
                break;
            }
            let m = enter(l, &cull, &n.child_box(c), mask, &mut t[c % 8]);
            if m == 0 {
                continue;
            }
            masks[c % 8] = m;
            if ANY {
                // Any hit answers a shadow ray, wherever it lies: children in their order.
                order[count % 8] = c as u8;
                count += 1;
                continue;
            }
            // The nearest entry among the lanes that entered; the key only orders the
            // children, never decides a hit.
            let key = entry_key(isa, &t[c % 8], m);
            keys[c % 8] = key;
            // Insertion by key, the lower child first on ties.
            let mut k = count;
            while k > 0 && keys[order[k - 1] as usize % 8] > key {
                order[k] = order[k - 1];
                k -= 1;
            }
            order[k % 8] = c as u8;
            count += 1;
        }
        // The nearest next, the others pushed farthest first.
        let mut next = None;
        if count > 0 {
            for &c in order[1..count].iter().rev() {
                let c = c as usize % 8;
                stack.push(&mut sp, n.link(c), masks[c]);
            }
            let c = order[0] as usize % 8;
            next = Some((n.link(c), masks[c]));
        }
        // Leaves, and subtrees for few lanes, until an interior node for many comes up.
        loop {
            let (link, lanes) = match next.take() {
                Some(e) => e,
                None => match stack.pop(&mut sp) {
                    Some(e) => e,
                    None => return,
                },
            };
            let lanes = lanes & !done;
            if lanes == 0 {
                continue;
            }
            if link.is_leaf() {
                leaf_lanes::<ANY>(isa, packets, link.packets(), l, rays, lanes, st, &mut done);
                if ANY && done == valid {
                    return;
                }
            } else if lanes.count_ones() <= SUBTREE_SCALAR {
                scalar(lanes, link.offset as usize, st);
                if ANY {
                    done |= lanes & st.hit;
                    if done == valid {
                        return;
                    }
                }
            } else {
                node = link.offset as usize;
                mask = lanes;
                break;
            }
        }
    }
}

illum_core::multiversion! {
    #![inline(never)]
    /// The closest-hit packet query, compiled for each instruction set (each copy out of line, as
    /// big as it is: the baseline's is not inlined into the callers).
    fn closest<const H: usize>(
        isa: Isa,
        nodes: &[NodeWide<H>],
        packets: &[Packet],
        rays: &RayLanes,
        active: u16,
        st: &mut LaneState,
    ) {
        kernel::<false, H>(isa, nodes, packets, rays, active, st)
    }
}

illum_core::multiversion! {
    #![inline(never)]
    /// The any-hit packet query, compiled for each instruction set (each copy out of line, as
    /// big as it is: the baseline's is not inlined into the callers).
    fn any<const H: usize>(
        isa: Isa,
        nodes: &[NodeWide<H>],
        packets: &[Packet],
        rays: &RayLanes,
        active: u16,
        st: &mut LaneState,
    ) {
        kernel::<true, H>(isa, nodes, packets, rays, active, st)
    }
}

illum_core::multiversion! {
    /// [`finish`], compiled for each instruction set.
    fn finish_with(isa: Isa, bvh: &Bvh, rays: &RayLanes, st: &LaneState, active: u16, out: &mut HitLanes) {
        finish(isa, bvh, rays, st, active, out);
    }
}

/// Runs the packet kernel compiled for `isa`.
#[inline(always)]
fn dispatch<const ANY: bool, const H: usize>(
    isa: Isa,
    nodes: &[NodeWide<H>],
    packets: &[Packet],
    rays: &RayLanes,
    active: u16,
    st: &mut LaneState,
) {
    if ANY { any(isa, nodes, packets, rays, active, st) } else { closest(isa, nodes, packets, rays, active, st) }
}

impl Bvh {
    /// The closest hit of each ray of `rays` whose bit is set in `active`: `out[i]` becomes
    /// exactly what [`Bvh::intersect`]`(&rays.ray(i))` returns (see the [module
    /// documentation](crate::lanes) for the one exception, two primitives hit at the same
    /// `t`). Lanes not in `active` leave their `out` untouched.
    pub fn intersect_lanes(&self, rays: &RayLanes, active: u16, out: &mut [Option<Hit>; LANES]) {
        self.intersect_lanes_isa(Isa::detect(), rays, active, out);
    }

    /// Bit `i` is set iff [`Bvh::occluded`]`(&rays.ray(i))`, for the lanes set in `active`;
    /// the other bits are clear.
    #[must_use]
    pub fn occluded_lanes(&self, rays: &RayLanes, active: u16) -> u16 {
        self.occluded_lanes_isa(Isa::detect(), rays, active)
    }

    /// [`Bvh::intersect_lanes`] with the kernel compiled for `isa`.
    pub(crate) fn intersect_lanes_isa(&self, isa: Isa, rays: &RayLanes, active: u16, out: &mut [Option<Hit>; LANES]) {
        let mut hits = HitLanes::default();
        self.intersect_lanes_soa_isa(isa, rays, active, &mut hits);
        for (i, o) in out.iter_mut().enumerate() {
            if active & (1 << i) != 0 {
                *o = hits.get(i);
            }
        }
    }

    /// [`Bvh::intersect_lanes`] into structure-of-arrays hits: lane `i` of `out` becomes
    /// exactly what [`Bvh::intersect`]`(&rays.ray(i))` returns (the same exception), for the
    /// lanes of `active`; the others are left as they are.
    pub fn intersect_lanes_soa(&self, rays: &RayLanes, active: u16, out: &mut HitLanes) {
        self.intersect_lanes_soa_isa(Isa::detect(), rays, active, out);
    }

    /// [`Bvh::intersect_lanes_soa`] with the kernel compiled for `isa`.
    pub(crate) fn intersect_lanes_soa_isa(&self, isa: Isa, rays: &RayLanes, active: u16, out: &mut HitLanes) {
        let mut st = LaneState::new();
        match &self.nodes {
            Nodes::Binary(_) => {
                for i in (0..LANES).filter(|&i| active & (1 << i) != 0) {
                    out.set(i, self.intersect(&rays.ray(i)));
                }
                return;
            }
            Nodes::Quad(n) => dispatch::<false, 1>(isa, n, &self.packets, rays, active, &mut st),
            Nodes::Oct(n) => dispatch::<false, 2>(isa, n, &self.packets, rays, active, &mut st),
        }
        finish_with(isa, self, rays, &st, active, out);
    }

    /// [`Bvh::occluded_lanes`] with the kernel compiled for `isa`.
    pub(crate) fn occluded_lanes_isa(&self, isa: Isa, rays: &RayLanes, active: u16) -> u16 {
        let mut st = LaneState::new();
        match &self.nodes {
            Nodes::Binary(_) => {
                return bits(|i| active & (1 << i) != 0 && self.occluded(&rays.ray(i)));
            }
            Nodes::Quad(n) => dispatch::<true, 1>(isa, n, &self.packets, rays, active, &mut st),
            Nodes::Oct(n) => dispatch::<true, 2>(isa, n, &self.packets, rays, active, &mut st),
        }
        st.hit & active
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::traverse::valid_ray;
    use crate::triangle::WatertightRay;
    use crate::{Branching, BuildOptions, BvhBuilder, Sphere};
    use glam::Mat4;
    use illum_core::shapes::tetra_sphere;

    #[test]
    fn lookups_read_the_table_at_each_lane_s_index_with_every_instruction_set() {
        let table: [f32; 32] = std::array::from_fn(|k| (k as f32 + 0.25) * if k % 3 == 1 { -1.0 } else { 1.0 });
        let table16: &[f32; LANES] = table[..LANES].try_into().expect("16 entries");
        let mut rng = Rng(5);
        for isa in Isa::available() {
            for _ in 0..200 {
                // Indices up to 63: both take them modulo their table's size.
                let idx: [u32; LANES] = std::array::from_fn(|_| (rng.bits() % 64) as u32);
                let (got, got16) = (lookup32(isa, &table, &idx), lookup16(isa, table16, &idx));
                for i in 0..LANES {
                    let k = idx[i] as usize;
                    assert_eq!(got[i].to_bits(), table[k % 32].to_bits(), "lookup32, {isa:?}, lane {i}");
                    assert_eq!(got16[i].to_bits(), table[k % 16].to_bits(), "lookup16, {isa:?}, lane {i}");
                }
            }
        }
    }

    #[test]
    fn pack_puts_flag_i_in_bit_i_for_every_mask() {
        for m in 0..=u16::MAX {
            let flags: [bool; LANES] = std::array::from_fn(|i| m & (1 << i) != 0);
            assert_eq!(pack(&flags), m);
        }
    }

    /// splitmix64 (Steele, Lea and Flood 2014): a seeded generator for test rays.
    struct Rng(u64);

    impl Rng {
        fn bits(&mut self) -> u64 {
            self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^ (z >> 31)
        }

        fn next(&mut self) -> f32 {
            (self.bits() >> 40) as f32 / (1u64 << 24) as f32
        }

        fn vec(&mut self, lo: Vec3, hi: Vec3) -> Vec3 {
            Vec3::new(self.next(), self.next(), self.next()) * (hi - lo) + lo
        }
    }

    /// A scene with the geometry of each primitive index, to check ties.
    struct Scene {
        builder: BvhBuilder,
        prims: Vec<Prim>,
        lo: Vec3,
        hi: Vec3,
    }

    #[derive(Clone, Copy)]
    enum Prim {
        Triangle([Vec3; 3]),
        Sphere(Sphere),
    }

    impl Scene {
        fn new() -> Scene {
            Scene { builder: BvhBuilder::new(), prims: Vec::new(), lo: Vec3::INFINITY, hi: Vec3::NEG_INFINITY }
        }

        fn mesh(&mut self, positions: &[Vec3], triangles: &[[u32; 3]], m: Mat4) {
            self.builder.add_mesh(positions, triangles, m);
            for t in triangles {
                let p = t.map(|i| m.transform_point3(positions[i as usize]));
                for q in p {
                    (self.lo, self.hi) = (self.lo.min(q), self.hi.max(q));
                }
                self.prims.push(Prim::Triangle(p));
            }
        }

        fn spheres(&mut self, s: &[Sphere]) {
            self.builder.add_spheres(s);
            self.prims.extend(s.iter().map(|&s| Prim::Sphere(s)));
        }
    }

    /// Triangle meshes and spheres, like the BVH tests' mixed scene.
    fn mixed() -> Scene {
        let mut s = Scene::new();
        let m = tetra_sphere(3);
        s.mesh(&m.positions, &m.triangles, Mat4::IDENTITY);
        s.mesh(
            &m.positions,
            &m.triangles,
            Mat4::from_translation(Vec3::new(2.5, 0.0, 0.0)) * Mat4::from_scale(Vec3::splat(0.5)),
        );
        s.spheres(&[
            Sphere { center: Vec3::new(-2.0, 0.5, 0.0), radius: 0.7 },
            Sphere { center: Vec3::new(0.0, 0.0, 0.0), radius: 0.5 },
            Sphere { center: Vec3::new(0.0, 2.0, 1.0), radius: 0.25 },
        ]);
        s
    }

    /// The Cornell box of the path tracer's tests, its objects placed and merged.
    fn cornell() -> Scene {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../pathtrace/tests/data/cornell/cornell.obj");
        let box_scene =
            illum_scene::load(std::path::Path::new(path)).expect("the Cornell box of the path tracer's tests");
        let mut s = Scene::new();
        for o in &box_scene.objects {
            s.mesh(&o.mesh.positions, &o.mesh.triangles, o.transform);
        }
        assert_eq!(s.builder.build(&BuildOptions::default()).stats().n_triangles, 32);
        s
    }

    /// Random rays for `scene`: origins inside and around its bounds, directions anywhere (some
    /// along axes, some aimed at points on triangle edges, where two triangles tie), some with
    /// a finite `t_max`, and a few invalid ones.
    fn random_ray(rng: &mut Rng, scene: &Scene) -> Ray {
        let (lo, hi) = (scene.lo, scene.hi);
        let size = hi - lo;
        let origin = if rng.next() < 0.5 { rng.vec(lo, hi) } else { rng.vec(lo - 0.5 * size, hi + 0.5 * size) };
        let kind = rng.bits() % 16;
        let direction = match kind {
            0 => {
                // Along an axis.
                let mut d = Vec3::ZERO;
                d[(rng.bits() % 3) as usize] = if rng.next() < 0.5 { -1.0 } else { 1.0 };
                d
            }
            1..=4 => {
                // At a point of a triangle's edge or at a corner.
                let k = (rng.bits() % scene.prims.len() as u64) as usize;
                let target = match scene.prims[k] {
                    Prim::Triangle(p) => {
                        let e = (rng.bits() % 3) as usize;
                        let s = if kind == 4 { 0.0 } else { rng.next() };
                        p[e] + s * (p[(e + 1) % 3] - p[e])
                    }
                    Prim::Sphere(s) => s.center,
                };
                target - origin
            }
            _ => rng.vec(Vec3::splat(-1.0), Vec3::ONE),
        };
        let mut ray = Ray::new(origin, direction);
        if rng.next() < 0.25 {
            ray.t_max = rng.next() * 2.0;
        }
        if rng.next() < 0.1 {
            ray.t_min = rng.next() * 0.5;
        }
        match rng.bits() % 40 {
            0 => ray.origin.x = f32::NAN,
            1 => ray.direction = Vec3::ZERO,
            2 => ray.t_min = ray.t_max,
            3 => ray.direction.y = f32::INFINITY,
            4 => ray.t_max = f32::NAN,
            _ => {}
        }
        ray
    }

    fn bits_of(h: &Option<Hit>) -> Option<[u32; 11]> {
        h.map(|h| {
            [
                h.t.to_bits(),
                h.prim_idx,
                h.u.to_bits(),
                h.v.to_bits(),
                h.normal.x.to_bits(),
                h.normal.y.to_bits(),
                h.normal.z.to_bits(),
                h.point.x.to_bits(),
                h.point.y.to_bits(),
                h.point.z.to_bits(),
                h.error.to_bits(),
            ]
        })
    }

    /// Whether primitive `prim` is hit by `ray` at exactly `t`.
    fn hit_at(scene: &Scene, ray: &Ray, prim: u32, t: f32) -> bool {
        match scene.prims[prim as usize] {
            Prim::Triangle(p) => WatertightRay::new(ray.origin, ray.direction)
                .intersect_one(&p.map(|q| q.to_array()), ray.t_min, f32::INFINITY)
                .is_some_and(|h| h.t == t),
            Prim::Sphere(s) => {
                intersect_sphere(s.center, s.radius, ray.origin, ray.direction, ray.t_min, f32::INFINITY) == Some(t)
            }
        }
    }

    /// Asserts that `got` is the single-ray answer `expect` bit for bit, or a hit at the same
    /// `t` on another primitive that the ray also hits there. Returns whether it was such a tie.
    fn same(scene: &Scene, ray: &Ray, got: &Option<Hit>, expect: &Option<Hit>) -> bool {
        if bits_of(got) == bits_of(expect) {
            return false;
        }
        let (Some(g), Some(e)) = (got, expect) else { panic!("{ray:?}: {got:?} vs {expect:?}") };
        assert_eq!(g.t.to_bits(), e.t.to_bits(), "{ray:?}: {g:?} vs {e:?}");
        assert_ne!(g.prim_idx, e.prim_idx, "{ray:?}: {g:?} vs {e:?}");
        assert!(hit_at(scene, ray, g.prim_idx, g.t) && hit_at(scene, ray, e.prim_idx, e.t), "{ray:?}");
        true
    }

    /// The watertight permutation a ray gets (its largest |component| and that one's sign), as
    /// `prepare` chooses it.
    fn permutation(ray: &Ray) -> (u32, bool) {
        let d = ray.direction;
        let (ax, ay, az) = (d.x.abs(), d.y.abs(), d.z.abs());
        let kz = if ax > ay {
            if ax > az { 0 } else { 2 }
        } else if ay > az {
            1
        } else {
            2
        };
        (kz, d[kz as usize] < 0.0)
    }

    fn check_scene(scene: &Scene, name: &str, n_packets: usize, seed: u64) {
        check_packets(scene, name, n_packets, seed, false);
    }

    /// Packets of `random_ray`s, or with `shared` of random rays that all get the first's
    /// watertight permutation (invalid rays aside), as coherent rays do: the triangle test then
    /// permutes each triangle once for all lanes.
    fn check_packets(scene: &Scene, name: &str, n_packets: usize, seed: u64, shared: bool) {
        for branching in [Branching::Binary, Branching::Quad, Branching::Oct] {
            for max_leaf_size in [1, 4] {
                let bvh = scene.builder.build(&BuildOptions { branching, max_leaf_size, ..BuildOptions::default() });
                let mut rng = Rng(seed);
                let (mut n_hits, mut n_ties, mut n_occluded) = (0, 0, 0);
                for p in 0..n_packets {
                    let mut rays: Vec<Ray> = vec![random_ray(&mut rng, scene)];
                    while rays.len() < LANES {
                        let ray = random_ray(&mut rng, scene);
                        if !shared || !valid_ray(&ray) || permutation(&ray) == permutation(&rays[0]) {
                            rays.push(ray);
                        }
                    }
                    let lanes = RayLanes::from_rays(&rays);
                    // All lanes, then random masks (some with few lanes: the single-ray paths).
                    let active = match p % 4 {
                        0 => u16::MAX,
                        1 => (rng.bits() as u16) & (rng.bits() as u16),
                        _ => rng.bits() as u16,
                    };
                    let sentinel =
                        Some(Hit { t: -1.0, prim_idx: 7, u: 0.0, v: 0.0, normal: Vec3::X, point: Vec3::Y, error: 0.5 });
                    let mut out = [sentinel; LANES];
                    bvh.intersect_lanes(&lanes, active, &mut out);
                    let occluded = bvh.occluded_lanes(&lanes, active);
                    for (i, ray) in rays.iter().enumerate() {
                        assert_eq!(format!("{:?}", lanes.ray(i)), format!("{ray:?}"));
                        if active & (1 << i) == 0 {
                            assert_eq!(bits_of(&out[i]), bits_of(&sentinel), "inactive lanes are left alone");
                            assert_eq!(occluded & (1 << i), 0);
                            continue;
                        }
                        let expect = bvh.intersect(ray);
                        n_ties += usize::from(same(scene, ray, &out[i], &expect));
                        n_hits += usize::from(expect.is_some());
                        let occ = bvh.occluded(ray);
                        n_occluded += usize::from(occ);
                        assert_eq!(occluded & (1 << i) != 0, occ, "{name} {branching:?}: {ray:?}");
                    }
                }
                // Enough hits that the comparison means something (shared permutations
                // favour rays along one axis, fewer of which hit).
                let floor = n_packets * if shared { 1 } else { 3 };
                assert!(n_hits > floor && n_occluded > floor, "{name}: {n_hits} {n_occluded}");
                eprintln!(
                    "{name} {branching:?} leaf {max_leaf_size}: {n_hits} hits, {n_ties} ties on another primitive"
                );
            }
        }
    }

    #[test]
    fn lanes_match_single_rays_on_a_mixed_scene_for_every_layout() {
        check_scene(&mixed(), "mixed", 400, 1);
    }

    #[test]
    fn lanes_match_single_rays_when_every_lane_shares_its_permutation() {
        check_packets(&cornell(), "cornell", 300, 3, true);
        check_packets(&mixed(), "mixed", 300, 4, true);
    }

    #[test]
    fn lanes_match_single_rays_in_the_cornell_box_for_every_layout() {
        check_scene(&cornell(), "cornell", 400, 2);
    }

    /// Packets of random rays at a tetrahedron sphere of `level` scaled by `scale`: every lane's
    /// hit and occlusion are the single ray's, and more than `min_hits` rays hit.
    fn check_sphere_mesh(level: u32, scale: f32, seed: u64, packets: usize, min_hits: usize) {
        let mut s = Scene::new();
        let m = tetra_sphere(level);
        s.mesh(&m.positions, &m.triangles, Mat4::from_scale(Vec3::splat(scale)));
        let bvh = s.builder.build(&BuildOptions::default());
        assert_eq!(bvh.stats().n_excluded(), 0, "no triangle is taken for degenerate");
        let mut rng = Rng(seed);
        let mut n_hits = 0;
        for _ in 0..packets {
            let rays: Vec<Ray> = (0..LANES).map(|_| random_ray(&mut rng, &s)).collect();
            let lanes = RayLanes::from_rays(&rays);
            let mut out = [None; LANES];
            bvh.intersect_lanes(&lanes, u16::MAX, &mut out);
            let occluded = bvh.occluded_lanes(&lanes, u16::MAX);
            for (i, ray) in rays.iter().enumerate() {
                let expect = bvh.intersect(ray);
                n_hits += usize::from(expect.is_some());
                same(&s, ray, &out[i], &expect);
                assert_eq!(occluded & (1 << i) != 0, bvh.occluded(ray), "{ray:?}");
            }
        }
        assert!(n_hits > min_hits, "{n_hits}");
    }

    #[test]
    fn lanes_match_single_rays_on_a_fine_sphere_mesh() {
        // Deeper trees: the subtrees handed to the single-ray traversal.
        check_sphere_mesh(6, 1.0, 5, 300, 1000);
    }

    /// Scenes of 1e13 units, where the triangle test's scaled distance overflows f32 and ends
    /// in double precision (issue 28): the lanes still give the single rays' bits.
    #[test]
    fn lanes_match_single_rays_on_a_sphere_mesh_of_1e13_units() {
        check_sphere_mesh(3, 1e13, 9, 100, 300);
    }

    #[test]
    fn a_lane_gives_the_same_bits_whatever_the_other_lanes_hold() {
        for scene in [cornell(), mixed()] {
            let bvh = scene.builder.build(&BuildOptions::default());
            let mut rng = Rng(9);
            let mut n_ties = 0;
            for _ in 0..200 {
                let ray = random_ray(&mut rng, &scene);
                let lane = (rng.bits() % LANES as u64) as usize;
                let mut first: Option<(Option<Hit>, bool)> = None;
                for trial in 0..8 {
                    let mut lanes = RayLanes::default();
                    for i in 0..LANES {
                        lanes.set(i, &random_ray(&mut rng, &scene));
                    }
                    lanes.set(lane, &ray);
                    let active = match trial {
                        0 => 1 << lane,
                        1 => u16::MAX,
                        _ => rng.bits() as u16 | 1 << lane,
                    };
                    let mut out = [None; LANES];
                    bvh.intersect_lanes(&lanes, active, &mut out);
                    let occluded = bvh.occluded_lanes(&lanes, active) & (1 << lane) != 0;
                    let (h0, o0) = *first.get_or_insert((out[lane], occluded));
                    assert_eq!(o0, occluded, "lane {lane} trial {trial}: {ray:?}");
                    // The same bits, or the same t on another primitive also hit there.
                    n_ties += usize::from(same(&scene, &ray, &out[lane], &h0));
                }
            }
            eprintln!("{n_ties} exact ties resolved differently");
        }
    }

    #[test]
    fn every_instruction_set_gives_the_same_bits() {
        let isas = Isa::available();
        eprintln!("instruction sets here: {isas:?}");
        for scene in [cornell(), mixed()] {
            for branching in [Branching::Quad, Branching::Oct] {
                let bvh = scene.builder.build(&BuildOptions { branching, ..BuildOptions::default() });
                let mut rng = Rng(13);
                for p in 0..300 {
                    let rays: Vec<Ray> = (0..LANES).map(|_| random_ray(&mut rng, &scene)).collect();
                    let lanes = RayLanes::from_rays(&rays);
                    let active = if p % 2 == 0 { u16::MAX } else { rng.bits() as u16 };
                    let mut base = [None; LANES];
                    bvh.intersect_lanes_isa(Isa::BASE, &lanes, active, &mut base);
                    let base_occluded = bvh.occluded_lanes_isa(Isa::BASE, &lanes, active);
                    for &isa in &isas {
                        let mut out = [None; LANES];
                        bvh.intersect_lanes_isa(isa, &lanes, active, &mut out);
                        assert_eq!(out.map(|h| bits_of(&h)), base.map(|h| bits_of(&h)), "{isa:?}");
                        assert_eq!(bvh.occluded_lanes_isa(isa, &lanes, active), base_occluded, "{isa:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn ray_lanes_store_and_return_rays() {
        let mut r = RayLanes::default();
        assert_eq!(r.ray(3), Ray { origin: Vec3::ZERO, direction: Vec3::ZERO, t_min: 0.0, t_max: 0.0 });
        let ray =
            Ray { origin: Vec3::new(1.0, 2.0, 3.0), direction: Vec3::new(-1.0, 0.5, 0.25), t_min: 0.5, t_max: 9.0 };
        r.set(15, &ray);
        assert_eq!(r.ray(15), ray);
        assert_eq!((r.origin[1][15], r.direction[2][15], r.t_max[15]), (2.0, 0.25, 9.0));
        // The all-zero ray is invalid: nothing is hit, in any layout.
        let bvh = cornell().builder.build(&BuildOptions::default());
        let mut out = [None; LANES];
        bvh.intersect_lanes(&r, u16::MAX, &mut out);
        assert!(out[..15].iter().all(Option::is_none));
    }
}
