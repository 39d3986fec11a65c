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

use glam::Vec3;

/// The per-ray constants of the watertight test: the permutation, the origin and the shear.
#[derive(Clone, Copy, Debug)]
pub(crate) struct WatertightRay {
    /// The axis permutation as an index 0..6 into [`PERMUTATIONS`].
    pub(crate) perm: u8,
    origin: [f32; 3],
    /// (S_x, S_y, S_z) = (d_kx / d_kz, d_ky / d_kz, 1 / d_kz).
    shear: [f32; 3],
}

/// (kx, ky, kz) for kz = x, y, z, without and with the swap of kx and ky.
pub(crate) const PERMUTATIONS: [[usize; 3]; 6] = [[1, 2, 0], [2, 0, 1], [0, 1, 2], [2, 1, 0], [0, 2, 1], [1, 0, 2]];

/// A hit on a triangle: `t`, and the weights of its second and third vertex.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct TriangleHit {
    pub(crate) t: f32,
    pub(crate) u: f32,
    pub(crate) v: f32,
}

impl WatertightRay {
    /// The constants for a ray; `direction` must be finite and non-zero.
    pub(crate) fn new(origin: Vec3, direction: Vec3) -> WatertightRay {
        let a = direction.abs();
        let kz = if a.x > a.y {
            if a.x > a.z { 0 } else { 2 }
        } else if a.y > a.z {
            1
        } else {
            2
        };
        let perm = if direction[kz] < 0.0 { kz + 3 } else { kz };
        let [kx, ky, kz] = PERMUTATIONS[perm];
        let dz = direction[kz];
        WatertightRay {
            perm: perm as u8,
            origin: origin.to_array(),
            shear: [direction[kx] / dz, direction[ky] / dz, 1.0 / dz],
        }
    }

    /// Intersects triangle `(p0, p1, p2)` with the ray for `t_min ≤ t < t_max`, with the axis
    /// permutation `(X, Y, Z) = PERMUTATIONS[self.perm]` fixed at compile time.
    #[inline(always)]
    pub(crate) fn intersect<const X: usize, const Y: usize, const Z: usize>(
        &self,
        tri: &[[f32; 3]; 3],
        t_min: f32,
        t_max: f32,
    ) -> Option<TriangleHit> {
        let [sx, sy, sz] = self.shear;
        let o = self.origin;
        // Vertices relative to the origin, in the permuted frame.
        let rel = |p: &[f32; 3]| [p[X] - o[X], p[Y] - o[Y], p[Z] - o[Z]];
        let (a, b, c) = (rel(&tri[0]), rel(&tri[1]), rel(&tri[2]));
        // Shear x and y (paper §3, equations 4 and 5).
        let (ax, ay) = (a[0] - sx * a[2], a[1] - sy * a[2]);
        let (bx, by) = (b[0] - sx * b[2], b[1] - sy * b[2]);
        let (cx, cy) = (c[0] - sx * c[2], c[1] - sy * c[2]);
        // Scaled barycentrics: 2D edge functions of the edges opposite each vertex.
        let mut u = cx * by - cy * bx;
        let mut v = ax * cy - ay * cx;
        let mut w = bx * ay - by * ax;
        if u == 0.0 || v == 0.0 || w == 0.0 {
            let f = |p: f32, q: f32, r: f32, s: f32| (f64::from(p) * f64::from(q) - f64::from(r) * f64::from(s)) as f32;
            u = f(cx, by, cy, bx);
            v = f(ax, cy, ay, cx);
            w = f(bx, ay, by, ax);
        }
        // Inside when all three have one sign (either winding: no back-face culling).
        if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
            return None;
        }
        let det = u + v + w;
        if det == 0.0 {
            return None;
        }
        let t_scaled = u * (sz * a[2]) + v * (sz * b[2]) + w * (sz * c[2]);
        // Range test on t·det before dividing; written so that NaN fails.
        let in_range = if det > 0.0 {
            t_scaled >= t_min * det && t_scaled < t_max * det
        } else {
            t_scaled <= t_min * det && t_scaled > t_max * det
        };
        if !in_range {
            return None;
        }
        let rcp = 1.0 / det;
        let t = t_scaled * rcp;
        // The division may round t just outside the range.
        if !(t >= t_min && t < t_max) {
            return None;
        }
        Some(TriangleHit { t, u: v * rcp, v: w * rcp })
    }

    /// [`WatertightRay::intersect`] with the permutation chosen at run time (the BVH's leaf loop
    /// makes this choice once per leaf instead).
    #[cfg(test)]
    pub(crate) fn intersect_any_perm(&self, tri: &[[f32; 3]; 3], t_min: f32, t_max: f32) -> Option<TriangleHit> {
        match self.perm {
            0 => self.intersect::<1, 2, 0>(tri, t_min, t_max),
            1 => self.intersect::<2, 0, 1>(tri, t_min, t_max),
            2 => self.intersect::<0, 1, 2>(tri, t_min, t_max),
            3 => self.intersect::<2, 1, 0>(tri, t_min, t_max),
            4 => self.intersect::<0, 2, 1>(tri, t_min, t_max),
            _ => self.intersect::<1, 0, 2>(tri, t_min, t_max),
        }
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
        WatertightRay::new(o, d).intersect_any_perm(t, 0.0, f32::INFINITY)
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
        assert!(r.intersect_any_perm(&t, 0.0, 2.0).is_none(), "t_max is exclusive");
        assert!(r.intersect_any_perm(&t, 0.0, 2.0001).is_some());
        assert!(r.intersect_any_perm(&t, 2.0, 3.0).is_some(), "t_min is inclusive");
        assert!(r.intersect_any_perm(&t, 2.0001, 3.0).is_none());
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

    proptest! {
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
