//! Homogeneous clipping of triangles (Sutherland and Hodgman 1974, in clip space as in
//! GL 2.1 §2.12): against the near and far planes always, and against the side planes only beyond
//! a guard band, so that edges shared by two on-screen triangles are never moved by clipping.

use illum_core::Vec4;

/// Side planes are clipped at |x|, |y| ≤ GUARD · w: far enough outside that no visible triangle
/// is touched, near enough that window coordinates stay well inside the fixed-point range.
pub const GUARD: f32 = 4.0;

/// A clip-space vertex with its varyings, as produced while clipping.
#[derive(Clone, Debug)]
pub struct ClipVertex {
    /// Clip-space position.
    pub clip: Vec4,
    /// Varyings, interpolated linearly in clip space (which is perspective-correct).
    pub varyings: Vec<f32>,
}

/// Bit set of the planes a clip position is outside of.
#[must_use]
pub fn outcode(p: Vec4) -> u8 {
    let g = GUARD * p.w;
    u8::from(p.z < -p.w)
        | u8::from(p.z > p.w) << 1
        | u8::from(p.x < -g) << 2
        | u8::from(p.x > g) << 3
        | u8::from(p.y < -g) << 4
        | u8::from(p.y > g) << 5
}

/// Signed distance-like value of `p` to plane `plane` (≥ 0 inside).
fn plane_distance(p: Vec4, plane: u8) -> f32 {
    let g = GUARD * p.w;
    match plane {
        0 => p.z + p.w,
        1 => p.w - p.z,
        2 => p.x + g,
        3 => g - p.x,
        4 => p.y + g,
        _ => g - p.y,
    }
}

/// Clips the polygon `poly` against every plane in `planes` (an outcode union), in place.
/// The intersection on an edge is always computed from its inside end towards its outside end,
/// so that two triangles sharing an edge get bit-identical new vertices.
pub fn clip_polygon(poly: &mut Vec<ClipVertex>, planes: u8) {
    let mut out = Vec::with_capacity(poly.len() + 2);
    for plane in 0..6u8 {
        if planes & (1 << plane) == 0 || poly.is_empty() {
            continue;
        }
        out.clear();
        for i in 0..poly.len() {
            let a = &poly[i];
            let b = &poly[(i + 1) % poly.len()];
            let (da, db) = (plane_distance(a.clip, plane), plane_distance(b.clip, plane));
            if da >= 0.0 {
                out.push(a.clone());
            }
            if (da >= 0.0) != (db >= 0.0) {
                let (inside, outside, di, do_) = if da >= 0.0 { (a, b, da, db) } else { (b, a, db, da) };
                let t = di / (di - do_);
                let lerp = |x: f32, y: f32| x + t * (y - x);
                out.push(ClipVertex {
                    clip: inside.clip + t * (outside.clip - inside.clip),
                    varyings: inside.varyings.iter().zip(&outside.varyings).map(|(&x, &y)| lerp(x, y)).collect(),
                });
            }
        }
        std::mem::swap(poly, &mut out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f32, y: f32, z: f32, w: f32, a: f32) -> ClipVertex {
        ClipVertex { clip: Vec4::new(x, y, z, w), varyings: vec![a] }
    }

    #[test]
    fn near_plane_cuts_a_triangle_into_a_quad_with_interpolated_varyings() {
        // One vertex behind the near plane (z < −w).
        let mut poly = vec![v(0.0, 0.0, 0.0, 1.0, 0.0), v(1.0, 0.0, 0.0, 1.0, 0.0), v(0.0, 0.0, -3.0, 1.0, 1.0)];
        clip_polygon(&mut poly, 1);
        assert_eq!(poly.len(), 4);
        for p in &poly {
            assert!(p.clip.z >= -p.clip.w - 1e-6);
        }
        // On the edge (0,0,0)→(0,0,−3) the plane z = −1 is a third of the way: varying 1/3.
        assert!(poly.iter().any(|p| (p.varyings[0] - 1.0 / 3.0).abs() < 1e-6 && p.clip.x == 0.0));
    }

    #[test]
    fn shared_edge_gets_bit_identical_intersections() {
        let a = v(0.3, 0.1, 0.5, 1.0, 0.0);
        let b = v(-0.2, 0.7, -2.5, 1.0, 1.0);
        let mut t1 = vec![a.clone(), b.clone(), v(0.9, 0.9, 0.0, 1.0, 0.0)];
        let mut t2 = vec![b.clone(), a.clone(), v(-0.9, -0.9, 0.0, 1.0, 0.0)];
        clip_polygon(&mut t1, 1);
        clip_polygon(&mut t2, 1);
        let on_plane = |p: &[ClipVertex]| {
            p.iter()
                .filter(|q| q.clip.z == -q.clip.w || (q.clip.z + q.clip.w).abs() < 1e-7)
                .map(|q| q.clip)
                .collect::<Vec<_>>()
        };
        let (p1, p2) = (on_plane(&t1), on_plane(&t2));
        assert!(p1.iter().any(|p| p2.contains(p)), "{p1:?} {p2:?}");
    }

    #[test]
    fn fully_outside_polygon_vanishes() {
        let mut poly = vec![v(0.0, 0.0, 2.0, 1.0, 0.0), v(1.0, 0.0, 3.0, 1.0, 0.0), v(0.0, 1.0, 2.0, 1.0, 0.0)];
        clip_polygon(&mut poly, 2);
        assert!(poly.is_empty());
    }
}
