//! Watertight ray/triangle intersection (Woop, Benthin and Wald 2013, "Watertight Ray/Triangle
//! Intersection", JCGT 2(1)).
//!
//! The ray is made the +z axis of a sheared frame: translate by the origin, permute the axes so
//! that the largest component of the direction becomes z (swapping x and y when it is negative,
//! to keep the winding), then shear x and y by `−d_x/d_z`, `−d_y/d_z` and scale z by `1/d_z`.
//! In that frame the ray hits the triangle where the 2D edge functions U, V, W of the projected
//! vertices all have one sign. Each vertex is transformed by the same operations whichever
//! triangle it belongs to, and an edge shared by two triangles gives edge functions of exactly
//! opposite value (`a·b − c·d` versus `c·d − a·b`), so a ray through that edge sees zero, or
//! opposite signs, from both: it is inside one triangle or both, never neither. Exact zeros are
//! recomputed in double precision, where the products of two floats are exact.
//!
//! The BVH tests four triangles at once ([`WatertightRay::intersect4`], one per SIMD lane) with
//! the same operations in the same order as the one-triangle test, so each lane's result is bit
//! for bit the scalar one and the argument above holds lane by lane.
//!
//! The edge functions are products of two coordinates (relative to the ray's origin), finite in
//! f32 for any scene the loaders accept (±10¹⁵); the scaled distance `t · det` is a product of
//! three, which overflows f32 once coordinates pass about 10¹². A lane where it is not finite
//! ends in double precision instead ([`finish_wide`]), in every form of the test alike.

use glam::{Vec3, Vec4};

/// The upper end of the range test on the scaled distance `t · det` is `t_max` widened by this
/// factor, 1 + 2⁻²⁰ (16 units of roundoff): that test only saves the division, and the exact
/// test `t < t_max` after it decides. Unwidened, rounding could reject a hit whose `t` is below
/// `t_max` by an ulp or two, so that of two primitives hit an ulp apart the one tested first
/// would win (`t_max` being the nearest hit so far): the hit found would depend on the order
/// the primitives are tested in. Widened, a primitive is accepted exactly when its `t` lies in
/// `[t_min, t_max)` (and the scaled test passes at `t_min`, which does not move).
pub(crate) const RANGE_SLACK: f32 = 1.0 + 1.0 / 1_048_576.0;

/// The per-ray constants of the watertight test: the permutation, the origin and the shear.
#[derive(Clone, Copy, Debug)]
pub(crate) struct WatertightRay {
    /// The axis permutation (kx, ky, kz).
    k: [usize; 3],
    /// The origin's coordinates in permuted order, splatted.
    origin: [Vec4; 3],
    /// (S_x, S_y, S_z) = (d_kx / d_kz, d_ky / d_kz, 1 / d_kz), splatted.
    shear: [Vec4; 3],
}

/// (kx, ky, kz) for kz = x, y, z, without and with the swap of kx and ky.
const PERMUTATIONS: [[usize; 3]; 6] = [[1, 2, 0], [2, 0, 1], [0, 1, 2], [2, 1, 0], [0, 2, 1], [1, 0, 2]];

/// Hits of a four-triangle test: which lanes hit (bits 0 to 3), with their ray parameters and
/// the weights of their second and third vertices.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Hits4 {
    pub(crate) mask: u32,
    pub(crate) t: Vec4,
    pub(crate) u: Vec4,
    pub(crate) v: Vec4,
}

/// A hit on a triangle: `t`, and the weights of its second and third vertex.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct TriangleHit {
    pub(crate) t: f32,
    pub(crate) u: f32,
    pub(crate) v: f32,
}

/// The end of the test for a triangle whose scaled distance `t · det` overflowed f32, in double
/// precision: the edge functions `u, v, w` (finite, zeros already redone), the corners' z in the
/// permuted frame (`z`, before scaling by `sz`), and the range `t_min ≤ t < t_max`. The same
/// decisions as the f32 test, on the same edge functions: signs, `det ≠ 0`, then `t` rounded to
/// f32 in range. Cold: only scenes beyond about 10¹² units get here.
#[cold]
#[inline(never)]
pub(crate) fn finish_wide(u: f32, v: f32, w: f32, sz: f32, z: [f32; 3], t_min: f32, t_max: f32) -> Option<TriangleHit> {
    if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
        return None;
    }
    let (u, v, w, sz) = (f64::from(u), f64::from(v), f64::from(w), f64::from(sz));
    let det = u + v + w;
    if det == 0.0 {
        return None;
    }
    let t_scaled = u * (sz * f64::from(z[0])) + v * (sz * f64::from(z[1])) + w * (sz * f64::from(z[2]));
    let t = (t_scaled / det) as f32;
    if !(t >= t_min && t < t_max) {
        return None;
    }
    Some(TriangleHit { t, u: (v / det) as f32, v: (w / det) as f32 })
}

impl WatertightRay {
    /// The constants for a ray; `direction` must be finite and non-zero.
    #[inline(always)]
    pub(crate) fn new(origin: Vec3, direction: Vec3) -> WatertightRay {
        let a = direction.abs();
        let kz = if a.x > a.y {
            if a.x > a.z { 0 } else { 2 }
        } else if a.y > a.z {
            1
        } else {
            2
        };
        let perm = if direction.to_array()[kz] < 0.0 { kz + 3 } else { kz };
        let k = PERMUTATIONS[perm];
        let (o, d) = (origin.to_array(), direction.to_array());
        let dz = d[k[2]];
        WatertightRay {
            k,
            origin: [Vec4::splat(o[k[0]]), Vec4::splat(o[k[1]]), Vec4::splat(o[k[2]])],
            shear: [Vec4::splat(d[k[0]] / dz), Vec4::splat(d[k[1]] / dz), Vec4::splat(1.0 / dz)],
        }
    }

    /// The constants of a ray from their parts, as [`WatertightRay::new`] computes them: the
    /// permutation, the origin in permuted order and the shear (the packet queries keep them
    /// per lane).
    #[inline(always)]
    pub(crate) fn from_parts(k: [usize; 3], origin: [f32; 3], shear: [f32; 3]) -> WatertightRay {
        WatertightRay { k, origin: origin.map(Vec4::splat), shear: shear.map(Vec4::splat) }
    }

    /// Intersects four triangles, lane `i` of `v[corner][axis]` being corner `corner` of
    /// triangle `i`, for `t_min ≤ t < t_max`; only the lanes set in `valid` count.
    #[inline(always)]
    pub(crate) fn intersect4(&self, v: &[[Vec4; 3]; 3], valid: u32, t_min: f32, t_max: f32) -> Hits4 {
        let [kx, ky, kz] = self.k;
        let [ox, oy, oz] = self.origin;
        let [sx, sy, sz] = self.shear;
        let zero = Vec4::ZERO;
        // Vertices relative to the origin, in the permuted frame, then sheared (equations 4, 5).
        let rel = |p: &[Vec4; 3]| [p[kx] - ox, p[ky] - oy, p[kz] - oz];
        let (a, b, c) = (rel(&v[0]), rel(&v[1]), rel(&v[2]));
        let (ax, ay) = (a[0] - sx * a[2], a[1] - sy * a[2]);
        let (bx, by) = (b[0] - sx * b[2], b[1] - sy * b[2]);
        let (cx, cy) = (c[0] - sx * c[2], c[1] - sy * c[2]);
        let mut u = cx * by - cy * bx;
        let mut w_v = ax * cy - ay * cx;
        let mut w = bx * ay - by * ax;
        let zeros = (u.cmpeq(zero) | w_v.cmpeq(zero) | w.cmpeq(zero)).bitmask() & valid;
        if zeros != 0 {
            // Rare: exactly on an edge (or a degenerate projection); redo those lanes in f64.
            let f = |p: Vec4, q: Vec4, r: Vec4, s: Vec4, lane: usize| {
                (f64::from(p[lane]) * f64::from(q[lane]) - f64::from(r[lane]) * f64::from(s[lane])) as f32
            };
            let (mut ua, mut va, mut wa) = (u.to_array(), w_v.to_array(), w.to_array());
            for lane in (0..4).filter(|l| zeros & (1 << l) != 0) {
                ua[lane] = f(cx, by, cy, bx, lane);
                va[lane] = f(ax, cy, ay, cx, lane);
                wa[lane] = f(bx, ay, by, ax, lane);
            }
            (u, w_v, w) = (Vec4::from_array(ua), Vec4::from_array(va), Vec4::from_array(wa));
        }
        let negative = u.cmplt(zero) | w_v.cmplt(zero) | w.cmplt(zero);
        let positive = u.cmpgt(zero) | w_v.cmpgt(zero) | w.cmpgt(zero);
        let det = u + w_v + w;
        let t_scaled = u * (sz * a[2]) + w_v * (sz * b[2]) + w * (sz * c[2]);
        let (lo, hi) = (Vec4::splat(t_min) * det, Vec4::splat(t_max * RANGE_SLACK) * det);
        let det_positive = det.cmpgt(zero);
        let in_up = t_scaled.cmpge(lo) & t_scaled.cmplt(hi);
        let in_down = t_scaled.cmple(lo) & t_scaled.cmpgt(hi);
        let in_range = (det_positive & in_up) | (!det_positive & in_down);
        // Not finite (overflowed, or ∞ − ∞): those lanes end in double precision.
        let wide = (!t_scaled.abs().cmplt(Vec4::INFINITY)).bitmask() & valid;
        let candidates = (!(negative & positive) & det.cmpne(zero) & in_range).bitmask() & valid & !wide;
        if candidates == 0 && wide == 0 {
            return Hits4 { mask: 0, t: zero, u: zero, v: zero };
        }
        let rcp = Vec4::ONE / det;
        let t = t_scaled * rcp;
        // The division may round t just outside the range.
        let exact = t.cmpge(Vec4::splat(t_min)) & t.cmplt(Vec4::splat(t_max));
        let hits = Hits4 { mask: candidates & exact.bitmask(), t, u: w_v * rcp, v: w * rcp };
        if wide == 0 { hits } else { self.finish_wide4(hits, wide, [u, w_v, w], [a[2], b[2], c[2]], t_min, t_max) }
    }

    /// [`finish_wide`] on the lanes set in `wide`, merged into `hits`.
    #[cold]
    #[inline(never)]
    fn finish_wide4(&self, mut hits: Hits4, wide: u32, e: [Vec4; 3], z: [Vec4; 3], t_min: f32, t_max: f32) -> Hits4 {
        let sz = self.shear[2].x;
        let (mut t, mut u, mut v) = (hits.t.to_array(), hits.u.to_array(), hits.v.to_array());
        for lane in (0..4).filter(|l| wide & (1 << l) != 0) {
            let hit =
                finish_wide(e[0][lane], e[1][lane], e[2][lane], sz, [z[0][lane], z[1][lane], z[2][lane]], t_min, t_max);
            if let Some(h) = hit {
                hits.mask |= 1 << lane;
                (t[lane], u[lane], v[lane]) = (h.t, h.u, h.v);
            }
        }
        Hits4 { mask: hits.mask, t: Vec4::from_array(t), u: Vec4::from_array(u), v: Vec4::from_array(v) }
    }

    /// The one-triangle test of the paper, written out plainly: the reference that
    /// [`WatertightRay::intersect4`] must agree with lane by lane.
    #[cfg(test)]
    pub(crate) fn intersect_one(&self, tri: &[[f32; 3]; 3], t_min: f32, t_max: f32) -> Option<TriangleHit> {
        let [kx, ky, kz] = self.k;
        let [sx, sy, sz] = self.shear.map(|s| s.x);
        let o = self.origin.map(|o| o.x);
        let rel = |p: &[f32; 3]| [p[kx] - o[0], p[ky] - o[1], p[kz] - o[2]];
        let (a, b, c) = (rel(&tri[0]), rel(&tri[1]), rel(&tri[2]));
        let (ax, ay) = (a[0] - sx * a[2], a[1] - sy * a[2]);
        let (bx, by) = (b[0] - sx * b[2], b[1] - sy * b[2]);
        let (cx, cy) = (c[0] - sx * c[2], c[1] - sy * c[2]);
        let mut u = cx * by - cy * bx;
        let mut v = ax * cy - ay * cx;
        let mut w = bx * ay - by * ax;
        if u == 0.0 || v == 0.0 || w == 0.0 {
            let f = |p: f32, q: f32, r: f32, s: f32| (f64::from(p) * f64::from(q) - f64::from(r) * f64::from(s)) as f32;
            u = f(cx, by, cy, bx);
            v = f(ax, cy, ay, cx);
            w = f(bx, ay, by, ax);
        }
        let t_scaled = u * (sz * a[2]) + v * (sz * b[2]) + w * (sz * c[2]);
        if !t_scaled.is_finite() {
            return finish_wide(u, v, w, sz, [a[2], b[2], c[2]], t_min, t_max);
        }
        if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
            return None;
        }
        let det = u + v + w;
        if det == 0.0 {
            return None;
        }
        let hi = t_max * RANGE_SLACK;
        let in_range = if det > 0.0 {
            t_scaled >= t_min * det && t_scaled < hi * det
        } else {
            t_scaled <= t_min * det && t_scaled > hi * det
        };
        if !in_range {
            return None;
        }
        let rcp = 1.0 / det;
        let t = t_scaled * rcp;
        if !(t >= t_min && t < t_max) {
            return None;
        }
        Some(TriangleHit { t, u: v * rcp, v: w * rcp })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn tri(p: [Vec3; 3]) -> [[f32; 3]; 3] {
        p.map(|v| v.to_array())
    }

    fn hit(o: Vec3, d: Vec3, t: &[[f32; 3]; 3]) -> Option<TriangleHit> {
        WatertightRay::new(o, d).intersect_one(t, 0.0, f32::INFINITY)
    }

    #[test]
    fn hits_a_triangle_at_the_analytic_point_with_its_barycentrics() {
        // Triangle in z = 2; the ray from the origin along +z meets it at (0.25, 0.5, 2).
        let t = tri([Vec3::new(0.0, 0.0, 2.0), Vec3::new(1.0, 0.0, 2.0), Vec3::new(0.0, 1.0, 2.0)]);
        let o = Vec3::new(0.25, 0.5, 0.0);
        let h = hit(o, Vec3::Z, &t).expect("inside");
        assert_eq!(h.t, 2.0);
        assert!((h.u - 0.25).abs() < 1e-6 && (h.v - 0.5).abs() < 1e-6);
        // Any direction, any length: t scales with 1/|d|.
        let d = Vec3::new(0.25, 0.5, 2.0) - Vec3::new(-1.0, 3.0, -4.0);
        let h = hit(Vec3::new(-1.0, 3.0, -4.0), 0.5 * d, &t).expect("inside");
        assert!((h.t - 2.0).abs() < 1e-5, "{h:?}");
        assert!((h.u - 0.25).abs() < 1e-5 && (h.v - 0.5).abs() < 1e-5);
        // Seen from behind (no culling), and both windings.
        assert!(hit(Vec3::new(0.25, 0.5, 4.0), -Vec3::Z, &t).is_some());
        let flipped = [t[0], t[2], t[1]];
        let h = hit(o, Vec3::Z, &flipped).expect("either winding");
        assert!((h.u - 0.5).abs() < 1e-6 && (h.v - 0.25).abs() < 1e-6);
    }

    #[test]
    fn misses_outside_behind_and_beyond_the_range() {
        let t = tri([Vec3::new(0.0, 0.0, 2.0), Vec3::new(1.0, 0.0, 2.0), Vec3::new(0.0, 1.0, 2.0)]);
        assert!(hit(Vec3::new(0.75, 0.75, 0.0), Vec3::Z, &t).is_none(), "outside the hypotenuse");
        assert!(hit(Vec3::new(0.25, 0.25, 0.0), -Vec3::Z, &t).is_none(), "behind the origin");
        let r = WatertightRay::new(Vec3::new(0.25, 0.25, 0.0), Vec3::Z);
        assert!(r.intersect_one(&t, 0.0, 2.0).is_none(), "t_max is exclusive");
        assert!(r.intersect_one(&t, 0.0, 2.0001).is_some());
        assert!(r.intersect_one(&t, 2.0, 3.0).is_some(), "t_min is inclusive");
        assert!(r.intersect_one(&t, 2.0001, 3.0).is_none());
        // A ray in the triangle's plane has det = 0.
        assert!(hit(Vec3::new(-1.0, 0.25, 2.0), Vec3::X, &t).is_none());
    }

    #[test]
    fn a_ray_through_a_shared_vertex_of_a_fan_hits_at_least_one_triangle() {
        // A fan of 7 triangles around c, slightly bent out of a plane, hit exactly at c from
        // many directions.
        let c = Vec3::new(0.3, -0.2, 0.7);
        let rim: Vec<Vec3> = (0..7)
            .map(|k| {
                let a = k as f32 * std::f32::consts::TAU / 7.0;
                c + Vec3::new(a.cos(), a.sin(), 0.1 * (3.0 * a).sin())
            })
            .collect();
        let fan: Vec<_> = (0..7).map(|k| tri([c, rim[k], rim[(k + 1) % 7]])).collect();
        for i in 0..40 {
            let a = i as f32 * 0.7;
            let origin = c + Vec3::new(0.9 * a.cos(), 0.4 * a.sin(), 2.0 + (i % 3) as f32);
            let d = c - origin;
            let n = fan.iter().filter(|t| hit(origin, d, t).is_some()).count();
            assert!(n >= 1, "ray {i} slipped through the vertex");
        }
    }

    /// Issue 28: beyond about 1e12 units `t · det` overflows f32; the hit is still found, at the
    /// analytic distance, by the one-triangle test and by the four-lane one alike.
    #[test]
    fn triangles_far_beyond_1e12_units_are_hit_where_they_are() {
        for scale in [1e-6f32, 1.0, 2.2e9, 1e12, 1e14, 1e15] {
            let tri = [[-scale, -scale, 0.0], [scale, -scale, 0.0], [0.0, scale, 0.0]];
            let origin = Vec3::new(0.0, 0.0, 3.0 * scale);
            let r = WatertightRay::new(origin, Vec3::new(0.0, 0.0, -1.0));
            let one = r.intersect_one(&tri, 0.0, f32::MAX).unwrap_or_else(|| panic!("missed at {scale}"));
            assert!((one.t / (3.0 * scale) - 1.0).abs() < 1e-6, "{scale}: t = {}", one.t);
            assert!((one.u - 0.25).abs() < 1e-6 && (one.v - 0.5).abs() < 1e-6, "{scale}: {one:?}");
            let v: [[Vec4; 3]; 3] = std::array::from_fn(|c| std::array::from_fn(|a| Vec4::splat(tri[c][a])));
            let h = r.intersect4(&v, 0b1111, 0.0, f32::MAX);
            assert_eq!(h.mask, 0b1111, "{scale}");
            assert_eq!((h.t[2].to_bits(), h.u[2].to_bits()), (one.t.to_bits(), one.u.to_bits()), "{scale}");
            // And a ray beside it still misses.
            let beside = WatertightRay::new(Vec3::new(2.0 * scale, 0.0, 3.0 * scale), Vec3::new(0.0, 0.0, -1.0));
            assert!(beside.intersect_one(&tri, 0.0, f32::MAX).is_none(), "{scale}");
        }
    }

    proptest! {
        #[test]
        fn four_lanes_agree_with_the_one_triangle_test_bit_for_bit(
            corners in proptest::collection::vec(-2.0f32..2.0, 36),
            o in proptest::array::uniform3(-3.0f32..3.0),
            d in proptest::array::uniform3(-1.0f32..1.0),
            snap in 0u32..16,
            scale in 0usize..4,
        ) {
            // Scenes of 1e12 and 1e14 units make the scaled distance overflow (the wide path),
            // in some lanes or all.
            let scale = [1.0f32, 1e6, 1e12, 1e14][scale];
            // Snapping some coordinates to a grid makes exact zeros (the f64 path) common.
            let c: Vec<f32> = corners.iter().map(|&x| scale * if snap & 1 == 0 { (x * 4.0).round() / 4.0 } else { x }).collect();
            let tris: Vec<[[f32; 3]; 3]> = c.chunks(9).map(|t| [[t[0], t[1], t[2]], [t[3], t[4], t[5]], [t[6], t[7], t[8]]]).collect();
            let origin = Vec3::from_array(o).round() * scale * if snap & 2 == 0 { 1.0 } else { 0.37 };
            let dir = Vec3::from_array(d);
            prop_assume!(dir.length() > 1e-3);
            let r = WatertightRay::new(origin, dir);
            let v: [[Vec4; 3]; 3] = std::array::from_fn(|corner| std::array::from_fn(|axis| {
                Vec4::from_array(std::array::from_fn(|lane| tris[lane][corner][axis]))
            }));
            let valid = snap >> 2 | 1;
            let h = r.intersect4(&v, valid, 0.0, 100.0 * scale);
            for (lane, tri) in tris.iter().enumerate() {
                let one = if valid & (1 << lane) != 0 { r.intersect_one(tri, 0.0, 100.0 * scale) } else { None };
                prop_assert_eq!(h.mask & (1 << lane) != 0, one.is_some(), "lane {}", lane);
                if let Some(one) = one {
                    prop_assert_eq!((h.t[lane].to_bits(), h.u[lane].to_bits(), h.v[lane].to_bits()),
                        (one.t.to_bits(), one.u.to_bits(), one.v.to_bits()));
                }
            }
        }

        #[test]
        fn rays_through_a_shared_edge_hit_one_or_both(s in 0.0f32..1.0, ox in -3.0f32..3.0, oy in -3.0f32..3.0) {
            // Two triangles sharing the edge p–q in a plane tilted against every axis.
            let (p, q) = (Vec3::new(0.1, 0.2, 0.3), Vec3::new(1.3, 0.9, 0.5));
            let (l, r) = (Vec3::new(0.2, 1.4, 0.8), Vec3::new(1.1, -0.4, 0.1));
            let left = tri([p, q, l]);
            let right = tri([q, p, r]);
            let target = p + s * (q - p);
            let origin = Vec3::new(ox, oy, 4.0);
            let d = target - origin;
            let n = [left, right].iter().filter(|t| hit(origin, d, t).is_some()).count();
            prop_assert!(n >= 1);
        }
    }
}
