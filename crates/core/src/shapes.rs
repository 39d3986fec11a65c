//! Shapes: the lecture's sphere by recursive subdivision of a tetrahedron (6.6), and the other
//! primitives scenes use (UV sphere, cube, plane, torus, bicubic Bézier patches).

use std::collections::HashMap;

use glam::Vec3;

use crate::Mesh;
use crate::normals::parametric_normal;

/// The highest subdivision level [`tetra_sphere`] accepts: 4·4^10 ≈ 4.2 M triangles.
pub const MAX_SPHERE_LEVEL: u32 = 10;

/// The four vertices of the regular tetrahedron inscribed in the unit sphere, as in the
/// lecture's sphere.c (Angel, *Interactive Computer Graphics*): (0, 0, 1) and three points at
/// z = −1/3.
pub const TETRAHEDRON: [Vec3; 4] = [
    Vec3::new(0.0, 0.0, 1.0),
    Vec3::new(0.0, 0.942_809, -0.333_333),
    Vec3::new(-0.816_497, -0.471_405, -0.333_333),
    Vec3::new(0.816_497, -0.471_405, -0.333_333),
];

/// The unit sphere as the lecture builds it (6.6): each face of the tetrahedron is split
/// recursively into four by the normalised edge midpoints, `level` times, exactly in the order
/// of the lecture's `triangle()`: (a, ab, ac), (ab, b, bc), (c, ac, bc), (ab, bc, ac).
///
/// Level k has 4·4^k triangles. The normal at each vertex is the vertex itself (the gradient of
/// f = x² + y² + z² − 1, normalised). Vertices shared by neighbouring triangles are shared in the
/// mesh (midpoints are computed bit-identically from both sides). Faces wind counter-clockwise
/// seen from outside. `level` is clamped to [`MAX_SPHERE_LEVEL`]; callers that take user input
/// check it first and report the limit.
#[must_use]
pub fn tetra_sphere(level: u32) -> Mesh {
    let level = level.min(MAX_SPHERE_LEVEL);
    let mut b = SphereBuilder::default();
    // sphere.c's tetrahedron(): its four faces in its order, each counter-clockwise from outside.
    let [v0, v1, v2, v3] = TETRAHEDRON.map(|v| v.normalize());
    b.triangle(v0, v1, v2, level);
    b.triangle(v3, v2, v1, level);
    b.triangle(v0, v3, v1, level);
    b.triangle(v0, v2, v3, level);
    let normals = b.mesh.positions.clone();
    Mesh { normals, ..b.mesh }
}

#[derive(Default)]
struct SphereBuilder {
    mesh: Mesh,
    index: HashMap<[u32; 3], u32, BuildBitsHasher>,
}

/// A hasher for keys that are already well-mixed float bit patterns: std's SipHash costs more
/// than the whole subdivision at level 8, and these keys come from our own geometry, not from
/// an adversary.
#[derive(Clone, Copy, Default)]
struct BuildBitsHasher;

impl std::hash::BuildHasher for BuildBitsHasher {
    type Hasher = BitsHasher;
    fn build_hasher(&self) -> BitsHasher {
        BitsHasher(0)
    }
}

/// Multiply-rotate mixing of 32-bit words (the constant is 2^64 / φ).
struct BitsHasher(u64);

impl std::hash::Hasher for BitsHasher {
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(4) {
            let mut w = [0u8; 4];
            w[..chunk.len()].copy_from_slice(chunk);
            self.write_u32(u32::from_le_bytes(w));
        }
    }
    fn write_u32(&mut self, v: u32) {
        self.0 = (self.0.rotate_left(23) ^ u64::from(v)).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    }
    fn finish(&self) -> u64 {
        self.0 ^ (self.0 >> 29)
    }
}

impl SphereBuilder {
    fn vertex(&mut self, p: Vec3) -> u32 {
        let key = p.to_array().map(f32::to_bits);
        *self.index.entry(key).or_insert_with(|| {
            self.mesh.positions.push(p);
            (self.mesh.positions.len() - 1) as u32
        })
    }

    /// The lecture's `triangle(a, b, c, level)`, counting levels down to zero.
    fn triangle(&mut self, a: Vec3, b: Vec3, c: Vec3, level: u32) {
        if level == 0 {
            let t = [self.vertex(a), self.vertex(b), self.vertex(c)];
            self.mesh.triangles.push(t);
            return;
        }
        let ab = ((a + b) / 2.0).normalize();
        let bc = ((b + c) / 2.0).normalize();
        let ac = ((a + c) / 2.0).normalize();
        self.triangle(a, ab, ac, level - 1);
        self.triangle(ab, b, bc, level - 1);
        self.triangle(c, ac, bc, level - 1);
        self.triangle(ab, bc, ac, level - 1);
    }
}

/// A unit UV sphere from the lecture's parametric form x = cos u sin v, y = cos u cos v,
/// z = sin u (6.4), with `stacks` bands of latitude u ∈ [−π/2, π/2] and `slices` of longitude
/// v ∈ [0, 2π]. Normals are ∂p/∂u × ∂p/∂v, normalised (radial away from the poles; the poles,
/// where the parametrisation degenerates, take the position).
#[must_use]
pub fn uv_sphere(slices: u32, stacks: u32) -> Mesh {
    let p = |u: f32, v: f32| Vec3::new(u.cos() * v.sin(), u.cos() * v.cos(), u.sin());
    // The grid winds counter-clockwise in (s, t) = (u, v), so its faces point along ∂p/∂u × ∂p/∂v.
    parametric_grid(stacks.max(2), slices.max(3), |s, t| {
        let u = -std::f32::consts::FRAC_PI_2 + std::f32::consts::PI * s;
        let v = std::f32::consts::TAU * t;
        // Snap the poles so that their collapsed triangles are exactly degenerate and dropped.
        let pos = if s == 0.0 || s == 1.0 { Vec3::new(0.0, 0.0, u.signum()) } else { p(u, v) };
        let n = parametric_normal(p, u, v, 1e-3);
        // ∂p/∂u × ∂p/∂v = cos u · p vanishes at the poles; use the limit, the position, there.
        let n = if n.length() > 1e-4 { n.normalize() } else { pos };
        (pos, n)
    })
}

/// A torus around the z axis with `major` radius of the tube's centre line and `minor` radius of
/// the tube; normals from the parametric form, ∂p/∂u × ∂p/∂v.
#[must_use]
pub fn torus(major: f32, minor: f32, slices: u32, rings: u32) -> Mesh {
    let p = move |u: f32, v: f32| {
        let r = major + minor * v.cos();
        Vec3::new(r * u.cos(), r * u.sin(), minor * v.sin())
    };
    parametric_grid(slices.max(3), rings.max(3), |i, j| {
        let (u, v) = (std::f32::consts::TAU * i, std::f32::consts::TAU * j);
        (p(u, v), parametric_normal(p, u, v, 1e-3).normalize_or_zero())
    })
}

/// Tessellates a grid of (nu + 1) × (nv + 1) samples of `sample(s, t)`, s, t ∈ [0, 1], into
/// 2·nu·nv triangles wound counter-clockwise in (s, t).
fn parametric_grid(nu: u32, nv: u32, sample: impl Fn(f32, f32) -> (Vec3, Vec3)) -> Mesh {
    let mut mesh = Mesh::default();
    for j in 0..=nv {
        for i in 0..=nu {
            let (p, n) = sample(i as f32 / nu as f32, j as f32 / nv as f32);
            mesh.positions.push(p);
            mesh.normals.push(n);
        }
    }
    let row = nu + 1;
    for j in 0..nv {
        for i in 0..nu {
            let a = j * row + i;
            let (b, c, d) = (a + 1, a + row + 1, a + row);
            mesh.triangles.push([a, b, c]);
            mesh.triangles.push([a, c, d]);
        }
    }
    drop_degenerate(&mut mesh);
    mesh
}

/// Removes triangles with zero area (two equal corners, as at a sphere's poles).
fn drop_degenerate(mesh: &mut Mesh) {
    let positions = &mesh.positions;
    mesh.triangles.retain(|t| {
        let [a, b, c] = t.map(|i| positions[i as usize]);
        (b - a).cross(c - a).length_squared() > 0.0
    });
}

/// An axis-aligned cube from −1 to 1 with a flat normal on each face (24 vertices, 12 triangles).
#[must_use]
pub fn cube() -> Mesh {
    let mut mesh = Mesh::default();
    for axis in 0..3 {
        for sign in [1.0f32, -1.0] {
            let n = Vec3::from_array(std::array::from_fn(|k| if k == axis { sign } else { 0.0 }));
            let u = Vec3::from_array(std::array::from_fn(|k| if k == (axis + 1) % 3 { 1.0 } else { 0.0 }));
            let v = n.cross(u);
            let base = mesh.positions.len() as u32;
            for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                mesh.positions.push(n + su * u + sv * v);
                mesh.normals.push(n);
            }
            mesh.triangles.push([base, base + 1, base + 2]);
            mesh.triangles.push([base, base + 2, base + 3]);
        }
    }
    mesh
}

/// The square −1 ≤ x, z ≤ 1 in the plane y = 0, facing +y, split into `n × n` cells (more cells
/// give Gouraud shading more vertices to light).
#[must_use]
pub fn plane(n: u32) -> Mesh {
    let mut mesh = parametric_grid(n.max(1), n.max(1), |s, t| (Vec3::new(2.0 * s - 1.0, 0.0, 1.0 - 2.0 * t), Vec3::Y));
    // parametric_grid winds counter-clockwise in (s, t) = (x, −z), which faces +y.
    drop_degenerate(&mut mesh);
    mesh
}

/// A bicubic Bézier patch: 16 control points, row-major, `points[4 * i + j]` = P_ij.
pub type BezierPatch = [Vec3; 16];

fn bernstein3(t: f32) -> [f32; 4] {
    let s = 1.0 - t;
    [s * s * s, 3.0 * t * s * s, 3.0 * t * t * s, t * t * t]
}

fn bernstein3_derivative(t: f32) -> [f32; 4] {
    let s = 1.0 - t;
    [-3.0 * s * s, 3.0 * s * s - 6.0 * t * s, 6.0 * t * s - 3.0 * t * t, 3.0 * t * t]
}

/// Evaluates patch `p` at (u, v): the point and the partial derivatives ∂p/∂u, ∂p/∂v.
#[must_use]
pub fn bezier_eval(p: &BezierPatch, u: f32, v: f32) -> (Vec3, Vec3, Vec3) {
    let (bu, bv) = (bernstein3(u), bernstein3(v));
    let (du, dv) = (bernstein3_derivative(u), bernstein3_derivative(v));
    let mut pos = Vec3::ZERO;
    let mut pu = Vec3::ZERO;
    let mut pv = Vec3::ZERO;
    for i in 0..4 {
        for j in 0..4 {
            let c = p[4 * i + j];
            pos += bu[i] * bv[j] * c;
            pu += du[i] * bv[j] * c;
            pv += bu[i] * dv[j] * c;
        }
    }
    (pos, pu, pv)
}

/// Tessellates Bézier patches into `resolution × resolution` quads each, with parametric normals
/// n = ∂p/∂u × ∂p/∂v (lecture 6.4), oriented by `flip` (the Utah data winds its patches so that
/// (∂p/∂u × ∂p/∂v) points inwards: pass `true` for it).
///
/// Where a row of control points collapses to one point (the teapot's lid top and bottom centre)
/// the cross product vanishes; there the normal is taken a small step inside the patch, which is
/// the limit of the normal as the pole is approached. Positions shared between patches are welded
/// so that seams do not show in Gouraud or Phong shading; the normals are not averaged across
/// patches, being exact on each side.
#[must_use]
pub fn bezier_patches(patches: &[BezierPatch], resolution: u32, flip: bool) -> Mesh {
    let n = resolution.max(1);
    let mut mesh = Mesh::default();
    for patch in patches {
        let base = mesh.positions.len() as u32;
        for i in 0..=n {
            for j in 0..=n {
                let (u, v) = (i as f32 / n as f32, j as f32 / n as f32);
                let (pos, pu, pv) = bezier_eval(patch, u, v);
                let mut normal = pu.cross(pv);
                if normal.length_squared() < 1e-12 {
                    // Step towards the patch centre to leave the degenerate edge.
                    let e = 1e-3;
                    let (_, pu, pv) = bezier_eval(patch, u + e * (0.5 - u).signum(), v + e * (0.5 - v).signum());
                    normal = pu.cross(pv);
                }
                let normal = if flip { -normal } else { normal };
                mesh.positions.push(pos);
                mesh.normals.push(normal.normalize_or_zero());
            }
        }
        let row = n + 1;
        for i in 0..n {
            for j in 0..n {
                let a = base + i * row + j;
                let (b, c, d) = (a + row, a + row + 1, a + 1);
                if flip {
                    mesh.triangles.push([a, c, b]);
                    mesh.triangles.push([a, d, c]);
                } else {
                    mesh.triangles.push([a, b, c]);
                    mesh.triangles.push([a, c, d]);
                }
            }
        }
    }
    drop_degenerate(&mut mesh);
    weld_keeping_normals(&mut mesh);
    mesh
}

/// Welds vertices equal in position *and* normal (patch seams of a smooth surface).
fn weld_keeping_normals(mesh: &mut Mesh) {
    let quant = |v: Vec3, s: f32| (v * s).round().to_array().map(|x| x as i64);
    let mut first: HashMap<([i64; 3], [i64; 3]), u32> = HashMap::new();
    let mut remap = Vec::with_capacity(mesh.positions.len());
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    for (p, n) in mesh.positions.iter().zip(&mesh.normals) {
        let key = (quant(*p, 1e5), quant(*n, 1e3));
        let idx = *first.entry(key).or_insert_with(|| {
            positions.push(*p);
            normals.push(*n);
            (positions.len() - 1) as u32
        });
        remap.push(idx);
    }
    for t in &mut mesh.triangles {
        for v in t.iter_mut() {
            *v = remap[*v as usize];
        }
    }
    mesh.positions = positions;
    mesh.normals = normals;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tetra_sphere_level_k_has_4_times_4_to_the_k_triangles() {
        for k in 0..=5 {
            let m = tetra_sphere(k);
            assert_eq!(m.n_triangles(), 4 * 4usize.pow(k), "level {k}");
            // Euler: V − E + F = 2 with E = 3F/2 for a closed triangulated sphere.
            assert_eq!(m.positions.len(), 2 + m.n_triangles() / 2, "shared vertices, level {k}");
        }
    }

    #[test]
    fn tetra_sphere_vertices_lie_on_the_unit_sphere_with_radial_normals() {
        let m = tetra_sphere(4);
        for (p, n) in m.positions.iter().zip(&m.normals) {
            assert!((p.length() - 1.0).abs() < 1e-6);
            assert_eq!(p, n);
        }
    }

    #[test]
    fn tetra_sphere_faces_wind_outwards() {
        let m = tetra_sphere(3);
        for t in 0..m.n_triangles() {
            let c = m.corners(t);
            let centroid = (c[0] + c[1] + c[2]) / 3.0;
            assert!(m.face_normal(t).dot(centroid) > 0.0, "triangle {t} faces inwards");
        }
    }

    #[test]
    fn tetra_sphere_follows_the_lecture_recursion_order() {
        // Level 1, first face (v0, v1, v2): its first child is (a, ab, ac) = (v0, mid(v0,v1), mid(v0,v2)).
        let m = tetra_sphere(1);
        let [a, b, c] = [TETRAHEDRON[0], TETRAHEDRON[1], TETRAHEDRON[2]].map(Vec3::normalize);
        let first = m.corners(0);
        assert_eq!(first[0], a);
        assert_eq!(first[1], ((a + b) / 2.0).normalize());
        assert_eq!(first[2], ((a + c) / 2.0).normalize());
        // The fourth child is the middle triangle (ab, bc, ac).
        let fourth = m.corners(3);
        assert_eq!(fourth[1], ((b + c) / 2.0).normalize());
    }

    #[test]
    fn level_zero_is_the_regular_tetrahedron() {
        let m = tetra_sphere(0);
        let d = |i: usize, j: usize| (m.positions[i] - m.positions[j]).length();
        let edge = d(0, 1);
        assert!((edge - (8.0f32 / 3.0).sqrt()).abs() < 1e-5);
        for (i, j) in [(0, 2), (0, 3), (1, 2), (1, 3), (2, 3)] {
            assert!((d(i, j) - edge).abs() < 1e-5);
        }
    }

    #[test]
    fn uv_sphere_and_torus_normals_point_outwards() {
        let s = uv_sphere(16, 8);
        for (p, n) in s.positions.iter().zip(&s.normals) {
            assert!(n.dot(*p) > 0.99);
        }
        for t in 0..s.n_triangles() {
            let c = s.corners(t);
            assert!(s.face_normal(t).dot(c[0] + c[1] + c[2]) > 0.0);
        }
        let t = torus(1.0, 0.25, 24, 12);
        for (p, n) in t.positions.iter().zip(&t.normals) {
            let centre = Vec3::new(p.x, p.y, 0.0).normalize();
            assert!(n.dot(*p - centre).abs() > 0.0);
            assert!(n.dot(*p - centre) > 0.0, "torus normal points out of the tube");
        }
    }

    #[test]
    fn cube_faces_wind_outwards_with_flat_normals() {
        let c = cube();
        assert_eq!(c.n_triangles(), 12);
        for t in 0..12 {
            let n = c.face_normal(t);
            assert_eq!(c.normals[c.triangles[t][0] as usize], n);
            assert!(n.dot(c.corners(t)[0]) > 0.0);
        }
    }

    #[test]
    fn plane_faces_up() {
        let p = plane(3);
        assert_eq!(p.n_triangles(), 18);
        for t in 0..p.n_triangles() {
            assert!(p.face_normal(t).abs_diff_eq(Vec3::Y, 1e-6));
        }
    }

    #[test]
    fn bezier_patch_reproduces_a_flat_bilinear_square() {
        // Control points on a regular grid in z = 0 describe the plane exactly.
        let patch: BezierPatch = std::array::from_fn(|k| Vec3::new((k / 4) as f32, (k % 4) as f32, 0.0));
        let (p, pu, pv) = bezier_eval(&patch, 0.5, 0.25);
        assert!(p.abs_diff_eq(Vec3::new(1.5, 0.75, 0.0), 1e-6));
        assert!(pu.abs_diff_eq(Vec3::new(3.0, 0.0, 0.0), 1e-5));
        assert!(pv.abs_diff_eq(Vec3::new(0.0, 3.0, 0.0), 1e-5));
        let m = bezier_patches(&[patch], 4, false);
        assert_eq!(m.n_triangles(), 32);
        assert!(m.normals.iter().all(|n| *n == Vec3::Z));
    }
}
