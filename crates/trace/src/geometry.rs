//! The scene as ray-based backends see it: one BVH over every object's triangles in world space,
//! and what shading needs at a hit (normals, material, emission); plus the emissive triangles as
//! area lights, for sampling.

use std::sync::Arc;

use std::f32::consts::PI;

use illum_accel::{
    BuildOptions, BuildStats, Bvh, BvhBuilder, Hit, HitLanes, MemoryUsage, PrimKind, PrimOrigin, Ray, Sphere, lookup16,
    lookup32, offset_ray_origin, pack_lanes,
};
pub use illum_accel::{Isa, LANES, RayLanes};
use illum_core::{Color, Mat3, Mat4, Mesh, Vec3};
use illum_lighting::{ColorMaterial, Light, Material};
use illum_scene::{Analytic, FlatNormal, Scene, ShadingMode};

use crate::optics::reflects_or_transmits;

/// Moves point `p` of a surface off it along the unit normal `n` (on the side the new ray goes
/// into), for a point with no error bound of its own (a point sampled on an area light, a
/// radiosity patch's): `illum_accel::offset_ray_origin`, plus 2⁻¹⁶ · max_i |p_i| along `n`.
///
/// `offset_ray_origin` moves each coordinate by a few hundred ulps of itself, and a coordinate
/// within 1/32 of zero by a fixed 2⁻¹⁶ (Wächter and Binder 2019); the extra term, relative to
/// the point's largest coordinate, covers the error with which a ray meets a large surface it
/// starts on. Rays leaving a hit start at [`offset_by_error`] instead, by the hit's own bound,
/// which does not grow with the distance from the scene's origin.
#[inline]
#[must_use]
pub fn offset_origin(p: Vec3, n: Vec3) -> Vec3 {
    offset_ray_origin(p, n) + n * (p.abs().max_element() * (1.0 / 65536.0))
}

/// Moves hit point `p` off its surface along the unit normal `n` (on the side the new ray goes
/// into) by its error bound `error` ([`illum_accel::Hit::error`]), as pbrt-v4 spawns rays
/// (Pharr, Jakob and Humphreys, 4th ed., §6.8.6): p + error · n, each coordinate then rounded
/// one ulp further along n ([`offset_coordinate`]), so that the rounding of the sum cannot
/// bring it back. The offset depends on the hit's triangle (or sphere) and its coordinates, not
/// on the scene's extent: a scene moved by (1000, 0, 1000) keeps its contact shadows.
#[inline]
#[must_use]
pub fn offset_by_error(p: Vec3, n: Vec3, error: f32) -> Vec3 {
    Vec3::new(
        offset_coordinate(p.x, n.x, error),
        offset_coordinate(p.y, n.y, error),
        offset_coordinate(p.z, n.z, error),
    )
}

/// One coordinate of [`offset_by_error`]: `p + n · error`, then one ulp further in the direction
/// of `n` (unchanged where n = 0 or the sum is not finite). Selects, no branches, so that the
/// lane forms vectorise with the same bits.
#[inline(always)]
#[must_use]
pub fn offset_coordinate(p: f32, n: f32, error: f32) -> f32 {
    // + 0.0 turns −0 into +0, whose step up is the smallest subnormal.
    let x = (p + n * error) + 0.0;
    let larger = (x > 0.0) == (n > 0.0);
    let stepped = f32::from_bits((x.to_bits() as i32).wrapping_add(if larger { 1 } else { -1 }) as u32);
    let tiny = if n > 0.0 { f32::from_bits(1) } else { -f32::from_bits(1) };
    let r = if x == 0.0 { tiny } else { stepped };
    if n == 0.0 || !x.is_finite() { x } else { r }
}

/// The world-space sphere of analytic surface `a` placed by `transform`, or `None` when the
/// transform does not keep a sphere a sphere (its axes not of one length and at right angles,
/// within a relative 10⁻⁵; the scene loader refuses such scales, so this guards only scenes
/// built in code): such an object is traced as its mesh.
fn world_sphere(a: Analytic, transform: Mat4) -> Option<Sphere> {
    match a {
        Analytic::Sphere => {
            let m = Mat3::from_mat4(transform);
            let (x, y, z) = (m.x_axis, m.y_axis, m.z_axis);
            let r = x.length();
            let tol = 1e-5 * r;
            let uniform = (y.length() - r).abs() <= tol
                && (z.length() - r).abs() <= tol
                && x.dot(y).abs() <= tol * r
                && y.dot(z).abs() <= tol * r
                && z.dot(x).abs() <= tol * r;
            (uniform && r.is_finite() && r > 0.0)
                .then(|| Sphere { center: transform.transform_point3(Vec3::ZERO), radius: r })
        }
    }
}

/// The unit vector with z = 1 − 2u and azimuth 2πv: uniform on the sphere for uniform (u, v).
fn uniform_sphere(u: f32, v: f32) -> Vec3 {
    let z = 1.0 - 2.0 * u;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let (sin, cos) = (2.0 * PI * v).sin_cos();
    Vec3::new(r * cos, r * sin, z)
}

/// One object's shading data in world space.
#[derive(Clone, Debug)]
struct Surface {
    /// Exact spheres are marked so that their hits skip the vertex data.
    sphere: bool,
    mesh: Arc<Mesh>,
    /// World-space unit vertex normals; empty when the mesh has none for every vertex.
    normals: Vec<Vec3>,
    /// The materials of the front and the back side, as the scene has them: the one form of a
    /// material here, which the hits read (one ray: `surface_hit`; lanes: `intersect_lanes`,
    /// and in a small scene the tables that [`HitTables::of`] lays out from them).
    front: Material,
    back: Material,
    color_material: Option<ColorMaterial>,
    /// Lit with the face normal (the object's shading mode is flat).
    flat: bool,
    /// The object's placement, for a flat face's shading point ([`SurfaceHit::lit_point`]).
    transform: Mat4,
    /// Index of this object's first triangle in [`Emitters::list`], if it emits.
    emitter_base: Option<u32>,
}

impl Surface {
    /// True when a hit's shading normal is the face normal and no vertex colour applies (an
    /// exact sphere, or a flat or normal-less mesh without colours): what
    /// `Geometry::interpolated` returns without reading vertex data.
    fn flat_uncoloured(&self) -> bool {
        self.sphere || ((self.flat || self.normals.is_empty()) && self.mesh.colors.is_none())
    }

    /// How its packet hits get their shading normals and colours.
    fn shading_of(&self) -> Shading {
        if self.flat_uncoloured() {
            Shading::Face
        } else if self.mesh.colors.is_none() {
            Shading::Smooth
        } else {
            Shading::General
        }
    }

    /// The material of the side a hit meets: the back's for a back face under two-sided
    /// lighting (`back_side`), the front's otherwise.
    #[inline(always)]
    fn side(&self, back_side: bool) -> &Material {
        if back_side { &self.back } else { &self.front }
    }
}

/// The shape of an area light, in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EmitterShape {
    /// An emissive triangle: its corners, counter-clockwise seen from its front.
    Triangle([Vec3; 3]),
    /// An emissive analytic sphere; its front is the outside.
    Sphere {
        /// Centre.
        center: Vec3,
        /// Radius.
        radius: f32,
    },
}

/// An area light: an emissive triangle or analytic sphere.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Emitter {
    /// Where it is.
    pub shape: EmitterShape,
    /// Area (0 for a degenerate triangle or sphere, which is never chosen).
    pub area: f32,
    /// Radiance leaving the front side.
    pub front: Color,
    /// Radiance leaving the back side (zero unless the lighting is two-sided).
    pub back: Color,
}

/// A point chosen on the area lights.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EmitterSample {
    /// The point.
    pub point: Vec3,
    /// Unit front normal of the emitter at the point (the triangle's counter-clockwise normal,
    /// or the sphere's outward one).
    pub normal: Vec3,
    /// The emitter it lies on.
    pub emitter: Emitter,
    /// Probability density of having chosen it, per unit area: P(emitter) / area.
    pub pdf_area: f32,
}

impl EmitterSample {
    /// The radiance the emitter sends from the point along `to_receiver` (any length, from
    /// the point): its front radiance on the normal's side, its back radiance on the other.
    #[must_use]
    pub fn radiance_towards(&self, to_receiver: Vec3) -> Color {
        if to_receiver.dot(self.normal) > 0.0 { self.emitter.front } else { self.emitter.back }
    }
}

/// The emissive triangles, chosen with probability proportional to area × mean emission.
#[derive(Clone, Debug, Default)]
struct Emitters {
    list: Vec<Emitter>,
    /// cdf[i] = Σ_{j ≤ i} weight_j in f64, so that long lists keep their small entries.
    cdf: Vec<f64>,
    total: f64,
    /// Per emitter, filled by [`Emitters::finish`]: the probability of choosing it, and a
    /// triangle's unit front normal (zero for a sphere), so that sampling computes neither.
    prob: Vec<f32>,
    normal: Vec<Vec3>,
    /// With at most [`LANES`] emitters, filled by [`Emitters::finish`]: what a packet's sample
    /// reads of them, as tables that permutes look up.
    tables: Option<Box<EmitterTables>>,
}

/// The data [`Geometry::sample_emitter_lanes`] reads of each of up to [`LANES`] emitters, one
/// table per field, entry `k` for emitter `k` ([`lookup16`]): every lane's values at once,
/// with no copy lane by lane (whose scalar stores the vector code after it reads back).
///
/// Kept because a second scene shows the gain as well as the Cornell box (docs/performance.md,
/// "Cornell box"; machine B, 256x256, one thread, interleaved rounds, samples/s with / without
/// these tables): the Cornell box 1.07 and 1.06, `crates/pathtrace/benches/data/open_room.toml`
/// (30 triangles, 2 emitters, an open scene) 1.08 and 1.11.
#[derive(Clone, Debug, Default)]
// 64-byte aligned, as every lane array in it: one AVX-512 register, never split across cache lines.
#[repr(align(64))]
struct EmitterTables {
    /// A triangle's corners, `corners[corner][axis][k]` (zero for a sphere).
    corners: [[[f32; LANES]; 3]; 3],
    /// A triangle's unit front normal.
    normal: [[f32; LANES]; 3],
    /// Radiance of the front and the back side, by channel.
    front: [[f32; LANES]; 3],
    back: [[f32; LANES]; 3],
    /// A triangle's density per unit area: probability / area (as `sample_emitter` divides).
    pdf_area: [f32; LANES],
    /// 1 for a triangle that can be chosen, 2 for a sphere that can, 0 for an emitter never
    /// chosen (probability zero or NaN).
    kind: [f32; LANES],
}

impl Emitters {
    fn weight(e: &Emitter) -> f64 {
        let w = f64::from(e.area) * f64::from((e.front + e.back).mean());
        if w.is_finite() && w > 0.0 { w } else { 0.0 }
    }

    fn push(&mut self, e: Emitter) {
        self.total += Emitters::weight(&e);
        self.cdf.push(self.total);
        self.list.push(e);
    }

    /// Computes the per-emitter tables once every emitter is in.
    fn finish(&mut self) {
        let total = self.total;
        self.prob =
            self.list.iter().map(|e| if total > 0.0 { (Emitters::weight(e) / total) as f32 } else { 0.0 }).collect();
        self.normal = self
            .list
            .iter()
            .map(|e| match e.shape {
                EmitterShape::Triangle([a, b, c]) => illum_core::normals::unit_or_zero((b - a).cross(c - a)),
                EmitterShape::Sphere { .. } => Vec3::ZERO,
            })
            .collect();
        self.tables = (self.list.len() <= LANES).then(|| {
            let mut t = EmitterTables::default();
            for (k, e) in self.list.iter().enumerate() {
                let p = self.prob[k];
                if p.is_nan() || p <= 0.0 {
                    continue;
                }
                match e.shape {
                    EmitterShape::Triangle(tri) => {
                        for (corner, c) in t.corners.iter_mut().zip(tri) {
                            for axis in 0..3 {
                                corner[axis][k] = c[axis];
                            }
                        }
                        t.pdf_area[k] = p / e.area;
                        t.kind[k] = 1.0;
                    }
                    EmitterShape::Sphere { .. } => t.kind[k] = 2.0,
                }
                for c in 0..3 {
                    t.normal[c][k] = self.normal[k][c];
                    t.front[c][k] = e.front.to_array()[c];
                    t.back[c][k] = e.back.to_array()[c];
                }
            }
            Box::new(t)
        });
    }

    fn probability(&self, idx: usize) -> f32 {
        self.prob[idx]
    }
}

/// The lanes where `f` holds, packed by [`pack_lanes`].
#[inline(always)]
fn mask_lanes(f: impl Fn(usize) -> bool) -> u16 {
    let mut b = [false; LANES];
    for (i, b) in b.iter_mut().enumerate() {
        *b = f(i);
    }
    pack_lanes(&b)
}

/// The closest surfaces along the [`LANES`] rays of a packet, by lane, with what the path
/// tracer's shading reads ([`Geometry::intersect_lanes`]): the fields of [`SurfaceHit`] in
/// structure-of-arrays form, the material's colours (colour material applied) and an index for
/// the rest of it ([`Geometry::lane_material`]). Entries of lanes not in `hit` are stale.
#[derive(Clone, Debug, Default)]
// 64-byte aligned, as every lane array in it: one AVX-512 register, never split across cache lines.
#[repr(align(64))]
pub struct SurfaceLanes {
    /// Lanes whose ray hit something.
    pub hit: u16,
    /// Lanes that hit a front (counter-clockwise) face.
    pub front: u16,
    /// Lanes whose material reflects or transmits (k_r or k_t non-zero).
    pub specular: u16,
    /// Ray parameter of each hit.
    pub t: [f32; LANES],
    /// Hit points, `point[axis][lane]`.
    pub point: [[f32; LANES]; 3],
    /// Their error bounds along the normal ([`SurfaceHit::error`]).
    pub error: [f32; LANES],
    /// Unit geometric normals on the side the ray came from.
    pub geometric_normal: [[f32; LANES]; 3],
    /// Unit shading normals on the side the ray came from.
    pub shading_normal: [[f32; LANES]; 3],
    /// k_d of the side hit, colour material applied, `k_d[channel][lane]`.
    pub k_d: [[f32; LANES]; 3],
    /// k_s likewise.
    pub k_s: [[f32; LANES]; 3],
    /// The specular exponent.
    pub shininess: [f32; LANES],
    /// Radiance emitted back along the ray ([`SurfaceHit::emission`]).
    pub emission: [[f32; LANES]; 3],
    /// The material, for [`Geometry::lane_material`].
    pub material: [u32; LANES],
    /// Object index in the scene.
    pub object: [u32; LANES],
    /// Triangle index in the object's mesh (0 for an exact sphere).
    pub triangle: [u32; LANES],
}

/// Points chosen on the area lights for the [`LANES`] lanes of a packet
/// ([`Geometry::sample_emitter_lanes`]): the fields of [`EmitterSample`] by lane, in
/// structure-of-arrays form. Entries of lanes not in `sampled` are stale.
#[derive(Clone, Debug, Default)]
// 64-byte aligned, as every lane array in it: one AVX-512 register, never split across cache lines.
#[repr(align(64))]
pub struct EmitterLanes {
    /// Lanes that got a point.
    pub sampled: u16,
    /// The points, `point[axis][lane]`.
    pub point: [[f32; LANES]; 3],
    /// Unit front normals of the emitters at the points.
    pub normal: [[f32; LANES]; 3],
    /// Radiance leaving the emitter's front side, `front[channel][lane]`.
    pub front: [[f32; LANES]; 3],
    /// Radiance leaving its back side.
    pub back: [[f32; LANES]; 3],
    /// Density per unit area of having chosen the point.
    pub pdf_area: [f32; LANES],
}

/// What shading needs to know about the closest surface along a ray.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceHit {
    /// Ray parameter of the hit.
    pub t: f32,
    /// The hit point (from the barycentrics, accurate to a few ulps).
    pub point: Vec3,
    /// How far along the normal the surface may lie from the point, for rays leaving it
    /// ([`illum_accel::Hit::error`]).
    pub error: f32,
    /// Unit geometric normal on the side the ray came from.
    pub geometric_normal: Vec3,
    /// Unit shading normal on the side the ray came from: the interpolated vertex normal (the
    /// face normal for flat objects or meshes without normals).
    pub shading_normal: Vec3,
    /// The normal the local illumination model takes, exactly as the rasterizer lights the
    /// pixel: the interpolated normal, flipped on back faces only with two-sided lighting. On a
    /// flat object, the normal the rasterizer lights the whole face with: the face normal, or
    /// with `flat_normal = "provoking"` the last corner's vertex normal.
    pub lit_normal: Vec3,
    /// The point the local illumination model is evaluated at: the hit point, except on a flat
    /// object, where it is the face's shading point as the rasterizer's (the centroid, or with
    /// `flat_normal = "provoking"` the last corner, GL's provoking vertex), so that local
    /// lighting gives each face one colour, the rasterizer's. Shadow, reflected and
    /// transmitted rays still leave from [`SurfaceHit::point`].
    pub lit_point: Vec3,
    /// The ray hit the front (counter-clockwise) face.
    pub front: bool,
    /// The material of the side that was hit (the back material for back faces under
    /// two-sided lighting), with colour material applied.
    pub material: Material,
    /// Radiance emitted back along the ray: the material's emission on the front side, or on
    /// the back side too under two-sided lighting.
    pub emission: Color,
    /// Object index in the scene.
    pub object: u32,
    /// Triangle index in the object's mesh.
    pub triangle: u32,
}

/// A point on a surface that rays leave from: the point, the surface's unit geometric normal
/// there (either side) and the bound on the point's distance from the surface. Each ray starts
/// off the surface, at [`offset_by_error`] on the side it goes into, so that it cannot meet the
/// surface it leaves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// The point on the surface.
    pub point: Vec3,
    /// The unit geometric normal, on either side.
    pub normal: Vec3,
    /// How far along the normal the surface may lie from the point
    /// ([`illum_accel::Hit::error`]).
    pub error: f32,
}

impl SurfacePoint {
    /// A ray leaving the point along `direction` (reflected, transmitted, or towards a distant
    /// light).
    #[must_use]
    #[inline]
    pub fn spawn(&self, direction: Vec3) -> Ray {
        let n = self.normal;
        let n = if n.dot(direction) < 0.0 { -n } else { n };
        Ray::new(offset_by_error(self.point, n, self.error), direction)
    }

    /// A shadow ray from the point to `target`, `t ∈ [0, 1)` covering the segment. A target on
    /// a surface (a point sampled on an area light) must be offset first, with
    /// [`offset_origin`].
    #[must_use]
    #[inline]
    pub fn spawn_to(&self, target: Vec3) -> Ray {
        let n = self.normal;
        let n = if n.dot(target - self.point) < 0.0 { -n } else { n };
        let origin = offset_by_error(self.point, n, self.error);
        Ray { origin, direction: target - origin, t_min: 0.0, t_max: 1.0 }
    }

    /// The shadow ray from the point towards `light`: to a point or spot light's position
    /// ([`SurfacePoint::spawn_to`]), or along a distant light's direction
    /// ([`SurfacePoint::spawn`]).
    #[must_use]
    #[inline]
    pub fn shadow_ray(&self, light: &Light) -> Ray {
        match light.point_position() {
            Some(q) => self.spawn_to(q),
            None => self.spawn(light.position.truncate().normalize_or_zero()),
        }
    }
}

impl SurfaceHit {
    /// Where rays leave the hit from ([`SurfacePoint`]).
    #[must_use]
    #[inline]
    pub fn surface_point(&self) -> SurfacePoint {
        SurfacePoint { point: self.point, normal: self.geometric_normal, error: self.error }
    }

    /// [`SurfacePoint::spawn`] from the hit.
    #[must_use]
    pub fn spawn(&self, direction: Vec3) -> Ray {
        self.surface_point().spawn(direction)
    }

    /// [`SurfacePoint::spawn_to`] from the hit.
    #[must_use]
    pub fn spawn_to(&self, target: Vec3) -> Ray {
        self.surface_point().spawn_to(target)
    }

    /// [`SurfacePoint::shadow_ray`] from the hit.
    #[must_use]
    pub fn shadow_ray(&self, light: &Light) -> Ray {
        self.surface_point().shadow_ray(light)
    }
}

/// How a hit on an object gets its shading normal and colours (`Geometry::intersect_lanes`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Shading {
    /// The face normal, the material's colours ([`Surface::flat_uncoloured`]).
    Face,
    /// Vertex normals interpolated, the material's colours (a smooth mesh without colours).
    Smooth,
    /// Whatever `Geometry::interpolated` gives (vertex colours).
    General,
}

/// Lane `i` of the front table at `prim[i]`, or of the back table where `back[i]` (read only
/// with two-sided lighting). A function, not a closure: closures called this often were left
/// out of line, outside the caller's instruction set.
#[allow(clippy::needless_range_loop, reason = "lane loops index several arrays by lane, the form that vectorises")]
#[inline(always)]
fn side_lookup(
    isa: Isa,
    front: &[f32; 32],
    back_table: &[f32; 32],
    two_sided: bool,
    back: &[bool; LANES],
    prim: &[u32; LANES],
) -> [f32; LANES] {
    let f = lookup32(isa, front, prim);
    if !two_sided {
        return f;
    }
    let b = lookup32(isa, back_table, prim);
    let mut v = [0.0f32; LANES];
    for i in 0..LANES {
        v[i] = if back[i] { b[i] } else { f[i] };
    }
    v
}

/// What [`Geometry::intersect_lanes`] reads of each primitive of a scene of at most 32, one
/// table of 32 entries per field (entry `p` for input primitive `p`), looked up for all lanes
/// at once ([`lookup32`]) instead of lane by lane.
///
/// Kept because a second scene shows the gain as well as the Cornell box (docs/performance.md,
/// "Cornell box"; machine B, 256x256, one thread, interleaved rounds, samples/s with / without
/// these tables): the Cornell box 1.14 and 1.08, `crates/pathtrace/benches/data/open_room.toml`
/// 1.07 and 1.12.
#[derive(Clone, Debug)]
// 64-byte aligned, as every lane array in it: one AVX-512 register, never split across cache lines.
#[repr(align(64))]
struct HitTables {
    /// The object and its triangle, as `u32` bits.
    object: [f32; 32],
    triangle: [f32; 32],
    /// 0 for [`Shading::Face`], 1 for [`Shading::Smooth`], 2 for [`Shading::General`].
    shading: [f32; 32],
    /// A smooth triangle's vertex normals, `normals[corner][axis][p]`.
    normals: [[[f32; 32]; 3]; 3],
    /// Per side (front, back) of the object's material, by channel.
    k_d: [[[f32; 32]; 3]; 2],
    k_s: [[[f32; 32]; 3]; 2],
    emission: [[[f32; 32]; 3]; 2],
    shininess: [[f32; 32]; 2],
    /// 1 where the side's material reflects or transmits.
    specular: [[f32; 32]; 2],
}

impl HitTables {
    /// The tables of a scene of at most 32 primitives (`None` for a larger one), from its
    /// surfaces' materials and meshes: the one function that lays them out.
    fn of(surfaces: &[Surface], shading: &[Shading], object_of: &[u32], first_prim: &[u32]) -> Option<HitTables> {
        if object_of.len() > 32 {
            return None;
        }
        let mut t = HitTables {
            object: [0.0; 32],
            triangle: [0.0; 32],
            shading: [0.0; 32],
            normals: [[[0.0; 32]; 3]; 3],
            k_d: [[[0.0; 32]; 3]; 2],
            k_s: [[[0.0; 32]; 3]; 2],
            emission: [[[0.0; 32]; 3]; 2],
            shininess: [[0.0; 32]; 2],
            specular: [[0.0; 32]; 2],
        };
        for (p, &object) in object_of.iter().enumerate() {
            let index = p as u32 - first_prim[object as usize];
            let surface = &surfaces[object as usize];
            t.object[p] = f32::from_bits(object);
            t.triangle[p] = f32::from_bits(index);
            t.shading[p] = match shading[object as usize] {
                Shading::Face => 0.0,
                Shading::Smooth => 1.0,
                Shading::General => 2.0,
            };
            if shading[object as usize] == Shading::Smooth {
                let tri = surface.mesh.triangles[index as usize];
                for (corner, &v) in t.normals.iter_mut().zip(&tri) {
                    for (axis, table) in corner.iter_mut().enumerate() {
                        table[p] = surface.normals[v as usize][axis];
                    }
                }
            }
            for (side, m) in [&surface.front, &surface.back].into_iter().enumerate() {
                for c in 0..3 {
                    t.k_d[side][c][p] = m.k_d.to_array()[c];
                    t.k_s[side][c][p] = m.k_s.to_array()[c];
                    t.emission[side][c][p] = m.emission.to_array()[c];
                }
                t.shininess[side][p] = m.shininess;
                t.specular[side][p] = if reflects_or_transmits(m) { 1.0 } else { 0.0 };
            }
        }
        Some(t)
    }
}

/// The scene's triangles in one BVH with their shading data.
#[derive(Clone, Debug)]
pub struct Geometry {
    bvh: Bvh,
    surfaces: Vec<Surface>,
    emitters: Emitters,
    two_sided: bool,
    /// Where flat faces are lit ([`SurfaceHit::lit_point`]).
    flat_normal: FlatNormal,
    /// The object of each input primitive ([`Bvh::origin`]'s, without its search).
    object_of: Vec<u32>,
    /// Each object's first input primitive.
    first_prim: Vec<u32>,
    /// How each object's packet hits are shaded ([`Surface::shading_of`]).
    shading: Vec<Shading>,
    /// For scenes of at most 32 primitives.
    hit_tables: Option<Box<HitTables>>,
}

impl Geometry {
    /// Builds the BVH over every object of `scene` (each mesh placed by its transform, each
    /// analytic sphere as the exact sphere: [`illum_scene::Analytic`]) on the current rayon
    /// pool, and collects the emissive triangles and spheres.
    ///
    /// Object `i`'s triangles (or sphere) are BVH object `i`, so a hit names its scene object
    /// directly.
    #[must_use]
    pub fn new(scene: &Scene) -> Geometry {
        Geometry::build(scene, true)
    }

    /// [`Geometry::new`] with every object's mesh, analytic or not: for a pass that must meet
    /// the same polygons as the rasterizer or a radiosity mesh (the hybrid's).
    #[must_use]
    pub fn meshes_only(scene: &Scene) -> Geometry {
        Geometry::build(scene, false)
    }

    fn build(scene: &Scene, analytic: bool) -> Geometry {
        let two_sided = scene.lighting.two_sided;
        let mut builder = BvhBuilder::new();
        let mut surfaces = Vec::with_capacity(scene.objects.len());
        let mut emitters = Emitters::default();
        for (object_idx, object) in scene.objects.iter().enumerate() {
            let mesh = &object.mesh;
            let sphere = if analytic { object.analytic.and_then(|a| world_sphere(a, object.transform)) } else { None };
            match sphere {
                Some(s) => builder.add_spheres(&[s]),
                None => builder.add_mesh(&mesh.positions, &mesh.triangles, object.transform),
            };
            let normal_matrix = Mat3::from_mat4(object.transform).inverse().transpose();
            let normals = if sphere.is_none() && mesh.normals.len() == mesh.positions.len() {
                mesh.normals.iter().map(|&n| (normal_matrix * n).normalize_or_zero()).collect()
            } else {
                Vec::new()
            };
            let front = *scene.material_of(object_idx);
            let back = object.back_material.map_or(front, |i| scene.materials[i].material);
            let back_emission = if two_sided { back.emission } else { Color::BLACK };
            let emits = front.emission.max_component() > 0.0 || back_emission.max_component() > 0.0;
            let emitter_base = emits.then_some(emitters.list.len() as u32);
            if emits && let Some(s) = sphere {
                let area = 4.0 * PI * s.radius * s.radius;
                let ok = area.is_finite() && area > 0.0 && s.center.is_finite();
                emitters.push(Emitter {
                    shape: EmitterShape::Sphere { center: s.center, radius: s.radius },
                    area: if ok { area } else { 0.0 },
                    front: front.emission,
                    back: back_emission,
                });
            } else if emits {
                for t in 0..mesh.n_triangles() {
                    let corners = mesh.corners(t).map(|p| object.transform.transform_point3(p));
                    let cross = (corners[1] - corners[0]).cross(corners[2] - corners[0]);
                    let area = 0.5 * illum_core::normals::length_wide(cross);
                    let ok = area.is_finite() && area > 0.0 && corners.iter().all(|c| c.is_finite());
                    emitters.push(Emitter {
                        shape: EmitterShape::Triangle(corners),
                        area: if ok { area } else { 0.0 },
                        front: front.emission,
                        back: back_emission,
                    });
                }
            }
            surfaces.push(Surface {
                sphere: sphere.is_some(),
                mesh: Arc::clone(mesh),
                normals,
                front,
                back,
                // Colour material follows vertex colours, which an exact sphere has none of.
                color_material: if sphere.is_some() { None } else { object.color_material },
                flat: scene.shading_of(object_idx) == ShadingMode::Flat,
                transform: object.transform,
                emitter_base,
            });
        }
        emitters.finish();
        let bvh = builder.build(&BuildOptions::default());
        let (mut object_of, mut first_prim) = (Vec::new(), Vec::with_capacity(surfaces.len()));
        for (object, surface) in surfaces.iter().enumerate() {
            first_prim.push(object_of.len() as u32);
            let n = if surface.sphere { 1 } else { surface.mesh.n_triangles() };
            object_of.extend(std::iter::repeat_n(object as u32, n));
        }
        let shading: Vec<Shading> = surfaces.iter().map(Surface::shading_of).collect();
        let hit_tables = HitTables::of(&surfaces, &shading, &object_of, &first_prim).map(Box::new);
        let flat_normal = scene.render.flat_normal;
        Geometry { bvh, surfaces, emitters, two_sided, flat_normal, object_of, first_prim, shading, hit_tables }
    }

    /// The BVH's build counts (excluded degenerate and non-finite triangles among them).
    #[must_use]
    pub fn build_stats(&self) -> &BuildStats {
        self.bvh.stats()
    }

    /// Memory held by the BVH, with the primitive-to-object table of the packet hits in
    /// `other_bytes`.
    #[must_use]
    pub fn memory(&self) -> MemoryUsage {
        let mut m = self.bvh.memory();
        m.other_bytes += (self.object_of.len() + self.first_prim.len()) * size_of::<u32>()
            + self.shading.len() * size_of::<Shading>()
            + self.hit_tables.as_ref().map_or(0, |_| size_of::<HitTables>());
        m
    }

    /// Whether anything lies on `ray` within its interval (a shadow ray).
    #[must_use]
    pub fn occluded(&self, ray: &Ray) -> bool {
        self.bvh.occluded(ray)
    }

    /// The closest surface along `ray`, with its shading data.
    #[must_use]
    pub fn intersect(&self, ray: &Ray) -> Option<SurfaceHit> {
        self.surface_hit(ray, &self.bvh.intersect(ray)?)
    }

    /// The closest surfaces along the rays of `rays` whose bit is set in `active` (bit `i` for
    /// lane `i`), by one packet query of the BVH ([`Bvh::intersect_lanes`]), into `out`: per
    /// lane what [`Geometry::intersect`] finds (the same hit, bit for bit), in the
    /// structure-of-arrays form of [`SurfaceLanes`], without copying materials. A scene of at
    /// most 32 primitives has its per-primitive data looked up for all lanes at once, with the
    /// instructions of `isa` ([`lookup32`]; inlined into a copy of `illum_core::multiversion!`,
    /// that copy's own).
    #[allow(clippy::needless_range_loop, reason = "lane loops index several arrays by lane, the form that vectorises")]
    #[inline(always)]
    pub fn intersect_lanes(&self, isa: Isa, rays: &RayLanes, active: u16, out: &mut SurfaceLanes) {
        // Inlined, so that a caller compiled for wider SIMD (the path tracer's bounce loop)
        // runs the lane loops below with its instructions.
        let mut hits = HitLanes::default();
        self.bvh.intersect_lanes_soa(rays, active, &mut hits);
        let found = hits.hit & active;
        // Masks gathered in registers and stored once: or-ing each lane's bit into the struct
        // made every lane's read wait for the previous lane's store (a store-forwarding stall).
        let (mut hit_mask, mut front_mask, mut specular_mask) = (0u16, 0u16, 0u16);
        // Which side each ray meets: the geometric normal turned towards the ray.
        let mut front = [false; LANES];
        for i in 0..LANES {
            let (n, d) = (&hits.normal, &rays.direction);
            let facing = d[0][i] * n[0][i] + d[1][i] * n[1][i] + d[2][i] * n[2][i];
            front[i] = facing < 0.0;
            let k = if front[i] { 1.0 } else { -1.0 };
            for axis in 0..3 {
                out.point[axis][i] = hits.point[axis][i];
                out.geometric_normal[axis][i] = k * n[axis][i];
                out.shading_normal[axis][i] = k * n[axis][i];
            }
            out.t[i] = hits.t[i];
            out.error[i] = hits.error[i];
        }
        // The vertex normals of the lanes whose shading normal interpolates them (smooth
        // meshes without vertex colours), `corner_normals[corner][axis][lane]`, interpolated
        // below for all lanes at once.
        let mut interpolate = 0u16;
        let mut corner_normals = [[[0.0f32; LANES]; 3]; 3];
        if let Some(t) = self.hit_tables.as_deref() {
            (hit_mask, front_mask, specular_mask, interpolate) =
                self.table_hits(isa, t, &hits, found, &front, &mut corner_normals, out);
        }
        let mut bits = if self.hit_tables.is_some() { 0 } else { found };
        while bits != 0 {
            let i = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            let prim = hits.prim_idx[i];
            let Some(&object) = self.object_of.get(prim as usize) else { continue };
            let index = prim - self.first_prim[object as usize];
            let surface = &self.surfaces[object as usize];
            let back_side = self.two_sided && !front[i];
            let side = surface.side(back_side);
            let (mut k_d, mut k_s, mut emission) = (side.k_d, side.k_s, side.emission);
            match self.shading[object as usize] {
                Shading::Face => {}
                Shading::Smooth => {
                    // Smooth with vertex normals (`interpolated`), interpolated below.
                    let tri = surface.mesh.triangles[index as usize];
                    for (corner, &v) in corner_normals.iter_mut().zip(&tri) {
                        let n = surface.normals[v as usize];
                        for axis in 0..3 {
                            corner[axis][i] = n[axis];
                        }
                    }
                    interpolate |= 1 << i;
                }
                Shading::General => {
                    let hit = hits.get(i).expect("a hit lane");
                    let Some((normal, coloured)) = self.coloured_hit(object, prim, &hit, front[i]) else { continue };
                    for axis in 0..3 {
                        out.shading_normal[axis][i] = normal[axis];
                    }
                    if let Some(m) = coloured {
                        (k_d, k_s, emission) = (m.k_d, m.k_s, m.emission);
                    }
                }
            }
            let emission = if front[i] || self.two_sided { emission } else { Color::BLACK };
            for (c, (d, (s, e))) in
                k_d.to_array().into_iter().zip(k_s.to_array().into_iter().zip(emission.to_array())).enumerate()
            {
                out.k_d[c][i] = d;
                out.k_s[c][i] = s;
                out.emission[c][i] = e;
            }
            out.shininess[i] = side.shininess;
            out.material[i] = 2 * object + u32::from(back_side);
            out.object[i] = object;
            out.triangle[i] = index;
            hit_mask |= 1 << i;
            front_mask |= u16::from(front[i]) << i;
            specular_mask |= u16::from(reflects_or_transmits(side)) << i;
        }
        (out.hit, out.front, out.specular) = (hit_mask, front_mask, specular_mask);
        if interpolate != 0 {
            // `interpolated`'s arithmetic, (w0·a + w1·b + w2·c).try_normalize() or the face
            // normal, written out per lane: the same operations in the same order.
            let [a, b, c] = &corner_normals;
            for i in 0..LANES {
                let (w1, w2) = (hits.u[i], hits.v[i]);
                let w0 = 1.0 - w1 - w2;
                let mx = w0 * a[0][i] + w1 * b[0][i] + w2 * c[0][i];
                let my = w0 * a[1][i] + w1 * b[1][i] + w2 * c[1][i];
                let mz = w0 * a[2][i] + w1 * b[2][i] + w2 * c[2][i];
                let m = [mx, my, mz];
                let rcp = 1.0 / (m[0] * m[0] + m[1] * m[1] + m[2] * m[2]).sqrt();
                let ok = rcp.is_finite() && rcp > 0.0;
                let k = if front[i] { 1.0 } else { -1.0 };
                let lane = interpolate & (1 << i) != 0;
                for axis in 0..3 {
                    let n = if ok { m[axis] * rcp } else { hits.normal[axis][i] };
                    out.shading_normal[axis][i] = if lane { k * n } else { out.shading_normal[axis][i] };
                }
            }
        }
    }

    /// [`Geometry::intersect_lanes`]'s lanes read from the tables of a tiny scene: every lane's
    /// object, material data and vertex normals looked up at once, then the lanes with vertex
    /// colours one by one. Returns the hit, front, specular and interpolated-normal masks.
    #[allow(clippy::needless_range_loop, reason = "lane loops index several arrays by lane, the form that vectorises")]
    #[allow(clippy::too_many_arguments, reason = "the lane state of intersect_lanes, passed apart")]
    #[inline(always)]
    fn table_hits(
        &self,
        isa: Isa,
        t: &HitTables,
        hits: &HitLanes,
        found: u16,
        front: &[bool; LANES],
        corner_normals: &mut [[[f32; LANES]; 3]; 3],
        out: &mut SurfaceLanes,
    ) -> (u16, u16, u16, u16) {
        let mut prim = [0u32; LANES];
        for i in 0..LANES {
            prim[i] = if found & (1 << i) != 0 { hits.prim_idx[i] % 32 } else { 0 };
        }
        let object = lookup32(isa, &t.object, &prim).map(f32::to_bits);
        let triangle = lookup32(isa, &t.triangle, &prim).map(f32::to_bits);
        let shading = lookup32(isa, &t.shading, &prim);
        // The side met: the back material where two-sided lighting meets the back; the
        // emission seen, none from behind a one-sided emitter.
        let two_sided = self.two_sided;
        let mut back = [false; LANES];
        let mut dark = [false; LANES];
        for i in 0..LANES {
            back[i] = two_sided && !front[i];
            dark[i] = !front[i] && !two_sided;
        }
        for c in 0..3 {
            out.k_d[c] = side_lookup(isa, &t.k_d[0][c], &t.k_d[1][c], two_sided, &back, &prim);
            out.k_s[c] = side_lookup(isa, &t.k_s[0][c], &t.k_s[1][c], two_sided, &back, &prim);
            let e = side_lookup(isa, &t.emission[0][c], &t.emission[1][c], two_sided, &back, &prim);
            for i in 0..LANES {
                out.emission[c][i] = if dark[i] { 0.0 } else { e[i] };
            }
        }
        out.shininess = side_lookup(isa, &t.shininess[0], &t.shininess[1], two_sided, &back, &prim);
        let specular = side_lookup(isa, &t.specular[0], &t.specular[1], two_sided, &back, &prim);
        for i in 0..LANES {
            out.material[i] = 2 * object[i] + u32::from(back[i]);
        }
        out.object = object;
        out.triangle = triangle;
        let mut flags = [[false; LANES]; 3];
        for i in 0..LANES {
            flags[0][i] = shading[i] == 1.0;
            flags[1][i] = shading[i] == 2.0;
            flags[2][i] = specular[i] > 0.0;
        }
        let [smooth, general, specular] = flags.map(|f| pack_lanes(&f) & found);
        if smooth != 0 {
            for (corner, table) in corner_normals.iter_mut().zip(&t.normals) {
                for axis in 0..3 {
                    corner[axis] = lookup32(isa, &table[axis], &prim);
                }
            }
        }
        let mut hit_mask = found;
        for i in (0..LANES).filter(|&i| general & (1 << i) != 0) {
            let hit = hits.get(i).expect("a hit lane");
            let Some((normal, coloured)) = self.coloured_hit(object[i], hits.prim_idx[i], &hit, front[i]) else {
                hit_mask &= !(1 << i);
                continue;
            };
            for axis in 0..3 {
                out.shading_normal[axis][i] = normal[axis];
            }
            if let Some(m) = coloured {
                let emission = if dark[i] { Color::BLACK } else { m.emission };
                for (c, (d, (s, e))) in
                    m.k_d.to_array().into_iter().zip(m.k_s.to_array().into_iter().zip(emission.to_array())).enumerate()
                {
                    out.k_d[c][i] = d;
                    out.k_s[c][i] = s;
                    out.emission[c][i] = e;
                }
            }
        }
        (hit_mask, pack_lanes(front) & hit_mask, specular & hit_mask, smooth & hit_mask)
    }

    /// A packet hit on a vertex-coloured mesh ([`Shading::General`]) of `object`, primitive
    /// `prim`, met from the front or not: its shading normal on the ray's side and, with colour
    /// material, the material of the side met as [`Geometry::surface_hit`] makes them; `None`
    /// for a primitive the BVH does not know.
    fn coloured_hit(&self, object: u32, prim: u32, hit: &Hit, front: bool) -> Option<(Vec3, Option<Material>)> {
        let surface = &self.surfaces[object as usize];
        let material = surface.side(self.two_sided && !front);
        let origin = self.bvh.origin(prim)?;
        let (interpolated, colors) = self.interpolated(surface, origin, hit);
        let k = if front { 1.0 } else { -1.0 };
        let coloured = match (surface.color_material, colors) {
            (Some(cm), Some(color)) => Some(cm.apply(material, color)),
            _ => None,
        };
        Some((k * interpolated, coloured))
    }

    /// The material of a lane of [`SurfaceLanes`] (its `material` entry): the side hit, without
    /// colour material, which changes none of what reflection and refraction read (k_r, k_t,
    /// η, Fresnel).
    #[must_use]
    pub fn lane_material(&self, index: u32) -> &Material {
        self.surfaces[(index / 2) as usize].side(index % 2 == 1)
    }

    /// [`Geometry::occluded`] for each ray of `rays` whose bit is set in `active`, by one
    /// packet query: bit `i` of the answer is set when lane `i` is blocked.
    #[must_use]
    pub fn occluded_lanes(&self, rays: &RayLanes, active: u16) -> u16 {
        self.bvh.occluded_lanes(rays, active)
    }

    /// The shading data of `hit`, found along `ray`.
    fn surface_hit(&self, ray: &Ray, hit: &Hit) -> Option<SurfaceHit> {
        let origin = self.bvh.origin(hit.prim_idx)?;
        let surface = &self.surfaces[origin.object as usize];
        let face = hit.normal;
        let (interpolated, colors) = self.interpolated(surface, origin, hit);
        let front = ray.direction.dot(face) < 0.0;
        let facing = if front { 1.0 } else { -1.0 };
        let back_side = self.two_sided && !front;
        let mut material = *surface.side(back_side);
        if let (Some(cm), Some(color)) = (surface.color_material, colors) {
            material = cm.apply(&material, color);
        }
        let emission = if front || self.two_sided { material.emission } else { Color::BLACK };
        let (lit_point, lit) = self.flat_shading_point(surface, origin).unwrap_or((hit.point, interpolated));
        Some(SurfaceHit {
            t: hit.t,
            point: hit.point,
            error: hit.error,
            geometric_normal: facing * face,
            shading_normal: facing * interpolated,
            lit_normal: if back_side { -lit } else { lit },
            lit_point,
            front,
            material,
            emission,
            object: origin.object,
            triangle: origin.index,
        })
    }

    /// Where, and with which normal, the rasterizer lights a flat triangle (`illum_raster`'s
    /// flat shading, by `flat_normal`): the centroid of its world-space corners with the face
    /// normal, or its last corner with that vertex's normal; `None` for other surfaces.
    fn flat_shading_point(&self, surface: &Surface, origin: PrimOrigin) -> Option<(Vec3, Vec3)> {
        if !surface.flat || origin.kind == PrimKind::Sphere {
            return None;
        }
        let tri = surface.mesh.triangles[origin.index as usize];
        let [a, b, c] = tri.map(|i| surface.transform.transform_point3(surface.mesh.positions[i as usize]));
        let face = (b - a).cross(c - a).normalize_or_zero();
        Some(match self.flat_normal {
            FlatNormal::Face => ((a + b + c) / 3.0, face),
            FlatNormal::ProvokingVertex => (c, surface.normals.get(tri[2] as usize).copied().unwrap_or(face)),
        })
    }

    /// The interpolated unit normal of `hit` on `surface` (the face normal for flat objects,
    /// meshes without normals and exact spheres), and the interpolated vertex colour if the
    /// mesh has colours (on a flat object the face's one colour, as the rasterizer's: the
    /// corners' mean, or with `flat_normal = "provoking"` the last corner's).
    #[inline]
    fn interpolated(&self, surface: &Surface, origin: PrimOrigin, hit: &Hit) -> (Vec3, Option<Color>) {
        let face = hit.normal;
        let smooth = !surface.flat && !surface.normals.is_empty();
        if origin.kind == PrimKind::Sphere || (!smooth && surface.mesh.colors.is_none()) {
            // The exact sphere's normal is its shading normal too; a flat, uncoloured mesh
            // needs no vertex data.
            return (face, None);
        }
        let tri = surface.mesh.triangles[origin.index as usize];
        let (w0, w1, w2) = (1.0 - hit.u - hit.v, hit.u, hit.v);
        let interpolated = if !smooth {
            face
        } else {
            let [a, b, c] = tri.map(|i| surface.normals[i as usize]);
            (w0 * a + w1 * b + w2 * c).try_normalize().unwrap_or(face)
        };
        let colors = surface.mesh.colors.as_ref().map(|colors| {
            let [a, b, c] = tri.map(|i| colors[i as usize]);
            match (surface.flat, self.flat_normal) {
                // One colour per flat face, as the rasterizer's: the corners' mean, or the
                // provoking (last) vertex's.
                (true, FlatNormal::Face) => (a + b + c) * (1.0 / 3.0),
                (true, FlatNormal::ProvokingVertex) => c,
                (false, _) => a * w0 + b * w1 + c * w2,
            }
        });
        (interpolated, colors)
    }

    /// True when the scene has area lights (emissive triangles of positive area).
    #[must_use]
    pub fn has_emitters(&self) -> bool {
        self.emitters.total > 0.0
    }

    /// A point on the area lights for lighting the point `from`, from three uniforms in
    /// [0, 1): `u_pick` chooses an emitter with probability proportional to its area × mean
    /// emission (inverting the cumulative sums), `(u, v)` a point on it. On a triangle the point
    /// is uniform by the square-root map p = (1 − √u)·a + √u(1 − v)·b + √u·v·c (Shirley and Chiu
    /// 1997; PBRT 4, §A.5.5), whatever `from` is. On a sphere seen from outside, the direction
    /// from `from` is uniform in the cone the sphere subtends (cos θ = 1 − u(1 − cos θ_max),
    /// φ = 2πv), so that every sample lands on the visible cap; from inside (or on) the sphere
    /// the point is uniform over its surface (z = 1 − 2u, φ = 2πv). `pdf_area` is the density
    /// per unit area at the point either way.
    #[must_use]
    pub fn sample_emitter(&self, from: Vec3, u_pick: f32, u: f32, v: f32) -> Option<EmitterSample> {
        if self.emitters.total <= 0.0 {
            return None;
        }
        let target = f64::from(u_pick) * self.emitters.total;
        let idx = self.emitters.cdf.partition_point(|&c| c <= target).min(self.emitters.list.len() - 1);
        let emitter = self.emitters.list[idx];
        let p = self.emitters.probability(idx);
        if p.is_nan() || p <= 0.0 {
            return None;
        }
        match emitter.shape {
            EmitterShape::Triangle([a, b, c]) => {
                let su = u.sqrt();
                let point = (1.0 - su) * a + (su * (1.0 - v)) * b + (su * v) * c;
                let normal = self.emitters.normal[idx];
                Some(EmitterSample { point, normal, emitter, pdf_area: p / emitter.area })
            }
            EmitterShape::Sphere { center, radius } => {
                if let Some(cone) = Cone::towards(center, radius, from) {
                    let (point, normal) = cone.sample(u, v);
                    // The normal as emitter_pdf_area finds it from the point, so that both
                    // strategies of multiple importance sampling see one density.
                    let pdf_area = p * cone.pdf_area(point, (point - center).normalize_or_zero());
                    return (pdf_area.is_finite() && pdf_area > 0.0).then_some(EmitterSample {
                        point,
                        normal,
                        emitter,
                        pdf_area,
                    });
                }
                let n = uniform_sphere(u, v);
                Some(EmitterSample { point: center + radius * n, normal: n, emitter, pdf_area: p / emitter.area })
            }
        }
    }

    /// [`Geometry::sample_emitter`] for each lane of `mask`, from the lane's point `from` and
    /// uniforms, into `out`: per lane the same sample, bit for bit. The emitter choice (on
    /// lists of up to 64 emitters) and the point on a triangle are computed for all lanes at
    /// once, and with up to [`LANES`] emitters what the lanes read of theirs too, by table
    /// lookups with the instructions of `isa` ([`lookup16`]); spheres lane by lane.
    #[allow(clippy::needless_range_loop, reason = "lane loops index several arrays by lane, the form that vectorises")]
    #[allow(clippy::too_many_arguments, reason = "a packet's inputs, lane arrays each")]
    #[inline(always)]
    pub fn sample_emitter_lanes(
        &self,
        isa: Isa,
        from: &[[f32; LANES]; 3],
        u_pick: &[f32; LANES],
        u: &[f32; LANES],
        v: &[f32; LANES],
        mask: u16,
        out: &mut EmitterLanes,
    ) {
        out.sampled = 0;
        let list = &self.emitters.list;
        if self.emitters.total <= 0.0 || mask == 0 || list.is_empty() {
            return;
        }
        // The emitter of each lane: the first whose cumulative sum exceeds the target, as the
        // binary search finds it (the sums never decrease, so it is the count of those ≤ it).
        let mut target = [0.0f64; LANES];
        for i in 0..LANES {
            target[i] = f64::from(u_pick[i]) * self.emitters.total;
        }
        let mut idx = [0u32; LANES];
        if list.len() <= 64 {
            for &c in &self.emitters.cdf {
                for i in 0..LANES {
                    idx[i] += u32::from(c <= target[i]);
                }
            }
        } else {
            for i in 0..LANES {
                idx[i] = self.emitters.cdf.partition_point(|&c| c <= target[i]) as u32;
            }
        }
        let last = (list.len() - 1) as u32;
        // The corners, normals and probabilities of the chosen triangles: for every lane at
        // once from the tables, or lane by lane.
        let mut corners = [[[0.0f32; LANES]; 3]; 3];
        let mut prob = [0.0f32; LANES];
        let mut area = [1.0f32; LANES];
        let mut triangles = 0u16;
        let mut spheres = 0u16;
        let tables = self.emitters.tables.as_deref();
        if let Some(t) = tables {
            let idx = idx.map(|k| k.min(last));
            for (corner, table) in corners.iter_mut().zip(&t.corners) {
                for axis in 0..3 {
                    corner[axis] = lookup16(isa, &table[axis], &idx);
                }
            }
            for c in 0..3 {
                out.normal[c] = lookup16(isa, &t.normal[c], &idx);
                out.front[c] = lookup16(isa, &t.front[c], &idx);
                out.back[c] = lookup16(isa, &t.back[c], &idx);
            }
            out.pdf_area = lookup16(isa, &t.pdf_area, &idx);
            let kind = lookup16(isa, &t.kind, &idx);
            triangles = mask_lanes(|i| kind[i] == 1.0) & mask;
            spheres = mask_lanes(|i| kind[i] == 2.0) & mask;
        }
        for i in (0..LANES).filter(|&i| tables.is_none() && mask & (1 << i) != 0) {
            let k = idx[i].min(last) as usize;
            let p = self.emitters.probability(k);
            if p.is_nan() || p <= 0.0 {
                continue;
            }
            let e = &list[k];
            match e.shape {
                EmitterShape::Triangle(tri) => {
                    for (corner, c) in corners.iter_mut().zip(tri) {
                        for axis in 0..3 {
                            corner[axis][i] = c[axis];
                        }
                    }
                    let n = self.emitters.normal[k];
                    for (c, (f, b)) in e.front.to_array().into_iter().zip(e.back.to_array()).enumerate() {
                        out.front[c][i] = f;
                        out.back[c][i] = b;
                    }
                    for axis in 0..3 {
                        out.normal[axis][i] = n[axis];
                    }
                    prob[i] = p;
                    area[i] = e.area;
                    triangles |= 1 << i;
                }
                EmitterShape::Sphere { .. } => spheres |= 1 << i,
            }
        }
        // The square-root map of `sample_emitter`, its operations in its order.
        let [a, b, c] = &corners;
        for i in 0..LANES {
            let su = u[i].sqrt();
            let (wa, wb, wc) = (1.0 - su, su * (1.0 - v[i]), su * v[i]);
            for axis in 0..3 {
                let p = wa * a[axis][i] + wb * b[axis][i] + wc * c[axis][i];
                out.point[axis][i] = if triangles & (1 << i) != 0 { p } else { out.point[axis][i] };
            }
            if tables.is_none() {
                out.pdf_area[i] = prob[i] / area[i];
            }
        }
        out.sampled = triangles;
        for i in (0..LANES).filter(|&i| spheres & (1 << i) != 0) {
            let p = Vec3::new(from[0][i], from[1][i], from[2][i]);
            let Some(s) = self.sample_emitter(p, u_pick[i], u[i], v[i]) else { continue };
            for axis in 0..3 {
                out.point[axis][i] = s.point[axis];
                out.normal[axis][i] = s.normal[axis];
            }
            for (c, (f, b)) in s.emitter.front.to_array().into_iter().zip(s.emitter.back.to_array()).enumerate() {
                out.front[c][i] = f;
                out.back[c][i] = b;
            }
            out.pdf_area[i] = s.pdf_area;
            out.sampled |= 1 << i;
        }
    }

    /// The density per unit area with which [`Geometry::sample_emitter`] for the point `from`
    /// picks the point `point` on triangle `triangle` of object `object` (the triangle index is
    /// 0 for an analytic sphere); 0 for a surface that does not emit.
    #[must_use]
    pub fn emitter_pdf_area(&self, from: Vec3, object: u32, triangle: u32, point: Vec3) -> f32 {
        let Some(base) = self.surfaces.get(object as usize).and_then(|s| s.emitter_base) else {
            return 0.0;
        };
        let idx = (base + triangle) as usize;
        let e = &self.emitters.list[idx];
        if e.area <= 0.0 {
            return 0.0;
        }
        let p = self.emitters.probability(idx);
        match e.shape {
            EmitterShape::Sphere { center, radius } => match Cone::towards(center, radius, from) {
                Some(cone) => p * cone.pdf_area(point, (point - center).normalize_or_zero()),
                None => p / e.area,
            },
            EmitterShape::Triangle(_) => p / e.area,
        }
    }
}

/// The cone of directions in which a sphere is seen from a point outside it, for sampling the
/// sphere's visible cap uniformly in solid angle (PBRT 4, §6.2.4).
#[derive(Clone, Copy, Debug)]
struct Cone {
    center: Vec3,
    radius: f32,
    from: Vec3,
    /// Distance from `from` to the centre.
    dist: f32,
    /// sin² θ_max = r² / dist².
    sin2_max: f32,
    /// 1 − cos θ_max, from its Taylor series for narrow cones (where 1 − cos θ_max cancels).
    one_minus_cos_max: f32,
}

/// Below this sin² θ_max (θ_max about 1.5°) the cone's sampling uses sin² θ ≈ u sin² θ_max and
/// 1 − cos θ_max ≈ sin² θ_max / 2 (PBRT 4's threshold).
const NARROW_CONE_SIN2: f32 = 0.000_685_23;

impl Cone {
    /// The cone from `from`, or `None` when `from` is inside the sphere or within 10⁻⁴ of
    /// its radius from the surface (where the cone degenerates into a half-space).
    fn towards(center: Vec3, radius: f32, from: Vec3) -> Option<Cone> {
        let d2 = (center - from).length_squared();
        let r2 = radius * radius;
        if d2.is_nan() || d2 <= r2 * 1.0001 || !d2.is_finite() {
            return None;
        }
        let sin2_max = r2 / d2;
        let one_minus_cos_max =
            if sin2_max < NARROW_CONE_SIN2 { 0.5 * sin2_max } else { 1.0 - (1.0 - sin2_max).max(0.0).sqrt() };
        Some(Cone { center, radius, from, dist: d2.sqrt(), sin2_max, one_minus_cos_max })
    }

    /// A point of the visible cap and its outward normal, the direction from `from` uniform
    /// in the cone: θ from cos θ = 1 − u(1 − cos θ_max), φ = 2πv; the point is where that
    /// direction meets the sphere first, found from the angle α at the centre between `from`
    /// and the point: cos α = sin² θ / sin θ_max + cos θ √(1 − sin² θ / sin² θ_max).
    fn sample(&self, u: f32, v: f32) -> (Vec3, Vec3) {
        let (sin2, cos) = if self.sin2_max < NARROW_CONE_SIN2 {
            let s2 = self.sin2_max * u;
            (s2, (1.0 - s2).sqrt())
        } else {
            let c = 1.0 - u * self.one_minus_cos_max;
            ((1.0 - c * c).max(0.0), c)
        };
        let sin_max = self.sin2_max.sqrt();
        let cos_alpha = (sin2 / sin_max + cos * (1.0 - sin2 / self.sin2_max).max(0.0).sqrt()).min(1.0);
        let sin_alpha = (1.0 - cos_alpha * cos_alpha).max(0.0).sqrt();
        let w = (self.from - self.center) / self.dist;
        let (x, y) = w.any_orthonormal_pair();
        let (sin_phi, cos_phi) = (2.0 * PI * v).sin_cos();
        let normal = (cos_alpha * w + sin_alpha * (cos_phi * x + sin_phi * y)).normalize_or_zero();
        (self.center + self.radius * normal, normal)
    }

    /// The density per unit area at `point` (outward normal `normal`) of [`Cone::sample`]:
    /// 1 / (2π (1 − cos θ_max)) per steradian, times cos θ_e / d².
    fn pdf_area(&self, point: Vec3, normal: Vec3) -> f32 {
        let to_from = self.from - point;
        let d2 = to_from.length_squared();
        let cos_e = normal.dot(to_from).abs() / d2.sqrt();
        cos_e / (d2 * 2.0 * PI * self.one_minus_cos_max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use illum_core::{Mat4, shapes};
    use illum_scene::{NamedMaterial, Object};

    /// A unit square in z = 0 facing +z, scaled by 2 and lifted to z = 1, emitting 3 on its front.
    fn lamp_scene(two_sided: bool) -> Scene {
        let mut scene = Scene::lecture_sphere(1);
        scene.lighting.two_sided = two_sided;
        let quad = Mesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y],
            normals: vec![Vec3::Z; 4],
            colors: None,
            triangles: vec![[0, 1, 2], [0, 2, 3]],
        };
        scene.materials.push(NamedMaterial {
            name: "lamp".into(),
            material: Material { emission: Color::splat(3.0), ..Material::default() },
        });
        scene.objects = vec![Object {
            name: "lamp".into(),
            mesh: Arc::new(quad),
            transform: Mat4::from_translation(Vec3::Z) * Mat4::from_scale(Vec3::splat(2.0)),
            material: 1,
            back_material: None,
            shading: None,
            color_material: None,
            analytic: None,
        }];
        scene
    }

    #[test]
    fn a_hit_reports_its_side_normals_material_and_emission() {
        let geo = Geometry::new(&lamp_scene(false));
        let down = geo.intersect(&Ray::new(Vec3::new(0.5, 0.5, 5.0), -Vec3::Z)).expect("hits the lamp");
        assert!((down.t - 4.0).abs() < 1e-6 && down.front);
        assert_eq!((down.geometric_normal, down.shading_normal, down.lit_normal), (Vec3::Z, Vec3::Z, Vec3::Z));
        assert_eq!(down.emission, Color::splat(3.0));
        // From behind, one-sided: the normals face the ray, the lit normal stays the front's,
        // and nothing is emitted.
        let up = geo.intersect(&Ray::new(Vec3::new(0.5, 0.5, -5.0), Vec3::Z)).expect("hits the lamp");
        assert!(!up.front);
        assert_eq!((up.geometric_normal, up.shading_normal, up.lit_normal), (-Vec3::Z, -Vec3::Z, Vec3::Z));
        assert_eq!(up.emission, Color::BLACK);
        let two = Geometry::new(&lamp_scene(true));
        let up = two.intersect(&Ray::new(Vec3::new(0.5, 0.5, -5.0), Vec3::Z)).expect("hits the lamp");
        assert_eq!((up.lit_normal, up.emission), (-Vec3::Z, Color::splat(3.0)));
    }

    #[test]
    fn emitter_samples_lie_on_the_lamp_with_density_one_over_its_area() {
        let geo = Geometry::new(&lamp_scene(false));
        assert!(geo.has_emitters());
        let mut area_sum = 0.0;
        for i in 0..64 {
            let s = geo.sample_emitter(Vec3::ZERO, (i as f32 + 0.5) / 64.0, 0.3, 0.7).expect("an emitter");
            assert!((s.point.z - 1.0).abs() < 1e-6 && (0.0..=2.0).contains(&s.point.x));
            assert!((s.pdf_area - 0.25).abs() < 1e-6, "{}", s.pdf_area);
            area_sum += s.emitter.area;
        }
        assert!((area_sum / 64.0 - 2.0).abs() < 1e-5);
        assert_eq!(geo.emitter_pdf_area(Vec3::ZERO, 0, 1, Vec3::new(1.0, 1.0, 1.0)), 0.25);
        assert_eq!(geo.emitter_pdf_area(Vec3::ZERO, 7, 0, Vec3::ZERO), 0.0);
    }

    #[test]
    fn a_scene_without_emission_has_no_emitters() {
        let geo = Geometry::new(&Scene::lecture_sphere(2));
        assert!(!geo.has_emitters());
        assert_eq!(geo.sample_emitter(Vec3::ZERO, 0.5, 0.5, 0.5), None);
        assert_eq!(geo.emitter_pdf_area(Vec3::ZERO, 0, 3, Vec3::ZERO), 0.0);
        assert_eq!(geo.build_stats().n_triangles, shapes::tetra_sphere(2).n_triangles());
    }

    #[test]
    fn a_hit_offset_is_its_error_along_the_normal_then_one_ulp() {
        // On the floor y = 0 the error bound is the offset; one ulp beyond it in y, nothing
        // along x or z, whatever x and z are.
        let q = offset_by_error(Vec3::new(1000.0, 0.0, -1000.0), Vec3::Y, 3.0e-5);
        assert_eq!(q, Vec3::new(1000.0, f32::from_bits(3.0e-5f32.to_bits() + 1), -1000.0));
        // Along −n the step goes down; from zero with no error, to the smallest subnormal.
        assert_eq!(offset_coordinate(2.0, -1.0, 0.5), f32::from_bits(1.5f32.to_bits() - 1));
        assert_eq!(offset_coordinate(-2.0, -1.0, 0.5), f32::from_bits((-2.5f32).to_bits() + 1));
        assert_eq!(offset_coordinate(-0.0, 1.0, 0.0), f32::from_bits(1));
        assert_eq!(offset_coordinate(0.0, -1.0, 0.0), -f32::from_bits(1));
        assert_eq!(offset_coordinate(f32::INFINITY, 1.0, 0.0), f32::INFINITY);
    }

    #[test]
    fn the_offset_grows_with_the_points_largest_coordinate() {
        // A point of a wall in x = 0 with y, z in the hundreds moves off it by 2⁻¹⁶ · 221 in x,
        // not by offset_ray_origin's fixed 2⁻¹⁶ near zero; far from zero both agree closely.
        let p = Vec3::new(0.0, 221.5, 122.5);
        let q = offset_origin(p, Vec3::X);
        assert_eq!(q.x, 1.0 / 65536.0 + 221.5 / 65536.0);
        assert_eq!((q.y, q.z), (p.y, p.z));
        let far = Vec3::splat(300.0);
        let d = offset_origin(far, Vec3::Z) - offset_ray_origin(far, Vec3::Z);
        assert!(d.z > 0.0 && d.z < 300.0 * 2e-5);
    }

    #[test]
    fn interpolated_normals_follow_the_barycentrics() {
        let geo = Geometry::new(&Scene::lecture_sphere(4));
        let hit = geo.intersect(&Ray::new(Vec3::new(0.3, 0.2, 5.0), -Vec3::Z)).expect("hits the sphere");
        // A sphere's vertex normals are its positions: the interpolated normal is close to the
        // radial direction, closer than the face normal need be.
        assert!(hit.shading_normal.dot(hit.point.normalize()) > 0.9995);
        assert!((hit.shading_normal.length() - 1.0).abs() < 1e-5);
    }

    /// The lecture sphere's object made analytic, placed by `transform`.
    fn analytic_sphere_scene(level: u32, transform: Mat4) -> Scene {
        let mut scene = Scene::lecture_sphere(level);
        scene.objects[0].transform = transform;
        scene.objects[0].analytic = Some(Analytic::Sphere);
        scene
    }

    #[test]
    fn an_analytic_sphere_is_hit_on_the_exact_sphere_its_mesh_lies_inside() {
        let at = Mat4::from_translation(Vec3::new(1.0, 0.0, 0.0)) * Mat4::from_scale(Vec3::splat(2.0));
        let scene = analytic_sphere_scene(2, at);
        let exact = Geometry::new(&scene);
        assert_eq!((exact.build_stats().n_spheres, exact.build_stats().n_triangles), (1, 0));
        let ray = Ray::new(Vec3::new(1.6, 0.8, 10.0), -Vec3::Z);
        let hit = exact.intersect(&ray).expect("hits the sphere");
        // |(0.6, 0.8, z)| = 2: z = √(4 − 1) = √3, t = 10 − √3.
        let expect_t = 10.0 - 3f32.sqrt();
        assert!((hit.t - expect_t).abs() < 2e-6, "{} vs {expect_t}", hit.t);
        let n = Vec3::new(0.3, 0.4, 3f32.sqrt() / 2.0);
        assert!((hit.geometric_normal - n).length() < 1e-6 && hit.shading_normal == hit.geometric_normal);
        assert!(hit.front && hit.object == 0 && hit.triangle == 0);
        assert!(((hit.point - Vec3::X).length() - 2.0).abs() < 1e-6);
        // The mesh (level 2: 64 triangles) lies inside the sphere: its hit is farther.
        let mesh = Geometry::meshes_only(&scene);
        assert_eq!(mesh.build_stats().n_triangles, 64);
        let mesh_hit = mesh.intersect(&ray).expect("hits the mesh");
        assert!(mesh_hit.t > hit.t + 0.01, "{} vs {}", mesh_hit.t, hit.t);
        // From inside, the far side, its back face.
        let inside = exact.intersect(&Ray::new(Vec3::X, Vec3::Y)).expect("hits from inside");
        assert!((inside.t - 2.0).abs() < 1e-6 && !inside.front && inside.geometric_normal == -Vec3::Y);
    }

    #[test]
    fn an_uneven_scale_in_code_traces_the_mesh() {
        let scene = analytic_sphere_scene(2, Mat4::from_scale(Vec3::new(1.0, 2.0, 1.0)));
        let geo = Geometry::new(&scene);
        assert_eq!((geo.build_stats().n_spheres, geo.build_stats().n_triangles), (0, 64));
        // A rotation and a negative uniform scale keep a sphere a sphere.
        let turned = Mat4::from_rotation_y(0.7) * Mat4::from_scale(Vec3::splat(-1.5));
        assert_eq!(Geometry::new(&analytic_sphere_scene(2, turned)).build_stats().n_spheres, 1);
    }

    #[test]
    fn the_primitive_table_names_the_objects_the_bvh_does() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
        let mut scenes = vec![Scene::lecture_sphere(3), lamp_scene(true)];
        for file in ["12_teapot.toml", "14_mixed.toml", "16_whitted.toml"] {
            scenes.push(illum_scene::load(&root.join(file)).expect("the scene loads"));
        }
        for (k, scene) in scenes.iter().enumerate() {
            let geo = Geometry::new(scene);
            assert!(geo.object_of.len() > 1, "scene {k}");
            for prim in 0..geo.object_of.len() as u32 + 3 {
                let table =
                    geo.object_of.get(prim as usize).map(|&object| (object, prim - geo.first_prim[object as usize]));
                let bvh = geo.bvh.origin(prim).map(|o| (o.object, o.index));
                assert_eq!(table, bvh, "scene {k}, primitive {prim}");
            }
        }
    }

    #[test]
    fn packet_hits_are_those_of_one_ray_at_a_time_bit_for_bit() {
        // Smooth and flat meshes, one- and two-sided lighting, emission, vertex colours with
        // colour material (the teapot and mixed scenes), analytic spheres.
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
        let mut scenes = vec![Scene::lecture_sphere(3), lamp_scene(true), lamp_scene(false)];
        let mut flat = Scene::lecture_sphere(2);
        flat.objects[0].shading = Some(ShadingMode::Flat);
        scenes.push(flat);
        for file in ["10_two_sided.toml", "12_teapot.toml", "14_mixed.toml", "16_whitted.toml"] {
            scenes.push(illum_scene::load(&root.join(file)).expect("the scene loads"));
        }
        let mut seed = 7u32;
        let mut next = move || {
            seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (seed >> 8) as f32 / (1u32 << 24) as f32
        };
        let mut tables = [0, 0];
        for (k, scene) in scenes.iter().enumerate() {
            let geo = Geometry::new(scene);
            // Scenes of at most 32 primitives read their hits from tables, with every
            // instruction set; the others lane by lane.
            tables[usize::from(geo.hit_tables.is_some())] += 1;
            let (mut hits, mut smooth) = (0, 0);
            for (round, isa) in (0..300).zip(Isa::available().into_iter().cycle()) {
                let mut rays = RayLanes::default();
                for i in 0..LANES {
                    // From around the scene towards a point near its middle.
                    let o = Vec3::new(next(), next(), next()) * 10.0 - 5.0;
                    let target = Vec3::new(next(), next(), next()) * 2.0 - 1.0;
                    rays.set(i, &Ray::new(o, (target - o).normalize()));
                }
                let active = if round % 3 == 0 { (next() * 65_536.0) as u16 } else { u16::MAX };
                let mut lanes = SurfaceLanes::default();
                geo.intersect_lanes(isa, &rays, active, &mut lanes);
                for i in 0..LANES {
                    let one = if active & (1 << i) != 0 { geo.intersect(&rays.ray(i)) } else { None };
                    assert_eq!(lanes.hit & (1 << i) != 0, one.is_some(), "scene {k}, lane {i}");
                    let Some(h) = one else { continue };
                    hits += 1;
                    if lanes.t[i].to_bits() == h.t.to_bits() && lanes.triangle[i] != h.triangle {
                        continue; // an exact tie between two triangles, decided by visit order
                    }
                    let bits = |v: Vec3| v.to_array().map(f32::to_bits);
                    let lane = |x: &[[f32; LANES]; 3]| [x[0][i], x[1][i], x[2][i]].map(f32::to_bits);
                    let context = format!("scene {k}, lane {i}: {h:?}");
                    assert_eq!(lanes.t[i].to_bits(), h.t.to_bits(), "{context}");
                    assert_eq!(lane(&lanes.point), bits(h.point), "{context}");
                    assert_eq!(lane(&lanes.geometric_normal), bits(h.geometric_normal), "{context}");
                    assert_eq!(lane(&lanes.shading_normal), bits(h.shading_normal), "{context}");
                    assert_eq!(lanes.front & (1 << i) != 0, h.front, "{context}");
                    assert_eq!(lane(&lanes.k_d), h.material.k_d.to_array().map(f32::to_bits), "{context}");
                    assert_eq!(lane(&lanes.k_s), h.material.k_s.to_array().map(f32::to_bits), "{context}");
                    assert_eq!(lane(&lanes.emission), h.emission.to_array().map(f32::to_bits), "{context}");
                    assert_eq!(lanes.shininess[i].to_bits(), h.material.shininess.to_bits(), "{context}");
                    assert_eq!((lanes.object[i], lanes.triangle[i]), (h.object, h.triangle), "{context}");
                    smooth += usize::from(h.shading_normal != h.geometric_normal);
                }
            }
            assert!(hits > 500, "scene {k}: {hits} hits");
            if k == 0 {
                assert!(smooth > 500, "the lecture sphere's normals are interpolated: {smooth}");
            }
        }
        assert!(tables[0] > 0 && tables[1] > 0, "scenes with and without hit tables: {tables:?}");
    }

    #[test]
    fn emitter_samples_in_lanes_are_those_of_one_by_one_bit_for_bit() {
        // The two-triangle lamp (emitting 3) and an emissive analytic sphere (2), so that lanes
        // choose both kinds; points inside and outside the sphere.
        let mut scene = lamp_scene(true);
        let mut sphere = analytic_sphere_scene(1, Mat4::from_translation(Vec3::new(0.0, 3.0, 0.0)));
        sphere.materials[0].material.emission = Color::splat(2.0);
        let mut ball = sphere.objects[0].clone();
        ball.material = scene.materials.len();
        scene.materials.push(sphere.materials[0].clone());
        scene.objects.push(ball.clone());
        // Few emitters: the lanes read them from tables by permutes, with every instruction set.
        let geo = Geometry::new(&scene);
        assert!(geo.emitters.tables.is_some());
        for isa in Isa::available() {
            let (triangles, spheres) = emitter_lanes_match(&geo, isa);
            assert!(triangles > 100 && spheres > 100, "{isa:?}: {triangles} triangle and {spheres} sphere samples");
        }
        // The ball as its 256-triangle mesh as well: more emitters than the lanes count through,
        // so each lane searches the cumulative sums and reads its emitter lane by lane.
        ball.analytic = None;
        ball.mesh = Arc::new(shapes::tetra_sphere(3));
        scene.objects.push(ball);
        let geo = Geometry::new(&scene);
        assert!(geo.emitters.list.len() > 64 && geo.emitters.tables.is_none());
        let (triangles, spheres) = emitter_lanes_match(&geo, Isa::detect());
        assert!(triangles > 100 && spheres > 50, "{triangles} triangle and {spheres} sphere samples");
    }

    /// Checks [`Geometry::sample_emitter_lanes`] with `isa` against [`Geometry::sample_emitter`] lane by
    /// lane on random points and uniforms; the triangle and sphere samples it compared.
    fn emitter_lanes_match(geo: &Geometry, isa: Isa) -> (usize, usize) {
        let mut seed = 1u32;
        let mut next = move || {
            seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (seed >> 8) as f32 / (1u32 << 24) as f32
        };
        let (mut triangles, mut spheres) = (0, 0);
        for round in 0..200 {
            let mut from = [[0.0f32; LANES]; 3];
            let (mut u_pick, mut u, mut v) = ([0.0f32; LANES], [0.0f32; LANES], [0.0f32; LANES]);
            for i in 0..LANES {
                for axis in from.iter_mut() {
                    axis[i] = 8.0 * next() - 4.0;
                }
                (u_pick[i], u[i], v[i]) = (next(), next(), next());
            }
            let mask = if round % 2 == 0 { u16::MAX } else { (next() * 65_536.0) as u16 };
            let mut lanes = EmitterLanes::default();
            geo.sample_emitter_lanes(isa, &from, &u_pick, &u, &v, mask, &mut lanes);
            for i in 0..LANES {
                let p = Vec3::new(from[0][i], from[1][i], from[2][i]);
                let one = if mask & (1 << i) != 0 { geo.sample_emitter(p, u_pick[i], u[i], v[i]) } else { None };
                assert_eq!(lanes.sampled & (1 << i) != 0, one.is_some(), "lane {i}");
                let Some(s) = one else { continue };
                let bits = |a: [f32; 3]| a.map(f32::to_bits);
                let lane = |x: &[[f32; LANES]; 3]| bits([x[0][i], x[1][i], x[2][i]]);
                assert_eq!(lane(&lanes.point), bits(s.point.to_array()), "lane {i}");
                assert_eq!(lane(&lanes.normal), bits(s.normal.to_array()));
                assert_eq!(lane(&lanes.front), bits(s.emitter.front.to_array()));
                assert_eq!(lane(&lanes.back), bits(s.emitter.back.to_array()));
                assert_eq!(lanes.pdf_area[i].to_bits(), s.pdf_area.to_bits());
                match s.emitter.shape {
                    EmitterShape::Triangle(_) => triangles += 1,
                    EmitterShape::Sphere { .. } => spheres += 1,
                }
            }
        }
        (triangles, spheres)
    }

    #[test]
    fn an_emissive_analytic_sphere_is_sampled_uniformly_over_its_area_from_inside() {
        let at = Mat4::from_translation(Vec3::new(0.0, 3.0, 0.0)) * Mat4::from_scale(Vec3::splat(0.5));
        let mut scene = analytic_sphere_scene(1, at);
        scene.materials[0].material.emission = Color::splat(2.0);
        let geo = Geometry::new(&scene);
        assert!(geo.has_emitters());
        let area = 4.0 * PI * 0.25;
        let (n, mut mean_normal, mut mean_y) = (32, Vec3::ZERO, 0.0);
        for i in 0..n {
            for j in 0..n {
                let (u, v) = ((i as f32 + 0.5) / n as f32, (j as f32 + 0.5) / n as f32);
                let c = Vec3::new(0.0, 3.0, 0.0);
                let s = geo.sample_emitter(c + Vec3::new(0.1, 0.0, 0.2), 0.5, u, v).expect("a sample");
                assert!(((s.point - c).length() - 0.5).abs() < 1e-6);
                assert!((s.normal - (s.point - c) / 0.5).length() < 1e-5);
                assert!((s.pdf_area - 1.0 / area).abs() < 1e-6 * s.pdf_area);
                assert_eq!(s.radiance_towards(s.normal), Color::splat(2.0));
                assert_eq!(s.radiance_towards(-s.normal), Color::BLACK);
                mean_normal += s.normal;
                mean_y += s.point.y;
            }
        }
        // Stratified over the whole surface: the normals cancel, the points average to the centre.
        let count = (n * n) as f32;
        assert!((mean_normal / count).length() < 1e-3, "{mean_normal}");
        assert!((mean_y / count - 3.0).abs() < 1e-3);
        let inside = Vec3::new(0.0, 3.2, 0.0);
        assert!((geo.emitter_pdf_area(inside, 0, 0, Vec3::new(0.0, 3.5, 0.0)) - 1.0 / area).abs() < 1e-6 / area);
    }

    #[test]
    fn from_outside_an_analytic_sphere_is_sampled_in_the_cone_it_subtends() {
        // Radius 0.5 at distance D from the point sampled for: sin θ_max = 0.5 / D. At D = 1000
        // the cone is narrow (the Taylor branch). The direction to each sample makes the angle θ
        // with the axis that u asked for: cos θ = 1 − u (1 − cos θ_max), uniform in solid angle
        // (compared as sin² θ, relative to its value: f32 points 1000 units away hold sin θ to
        // about 10⁻³ of itself when it is 4·10⁻⁵).
        for (dist, sin2_tolerance) in [(3.0f32, 1e-4), (1000.0, 1e-2)] {
            let c = Vec3::new(0.0, dist, 0.0);
            let at = Mat4::from_translation(c) * Mat4::from_scale(Vec3::splat(0.5));
            let mut scene = analytic_sphere_scene(1, at);
            scene.materials[0].material.emission = Color::splat(2.0);
            let geo = Geometry::new(&scene);
            let from = Vec3::ZERO;
            let sin2_max = 0.25 / (dist * dist);
            let one_minus_cos = 1.0 - (1.0 - f64::from(sin2_max)).sqrt();
            let pdf_solid_angle = 1.0 / (2.0 * std::f64::consts::PI * one_minus_cos);
            let n = 64;
            for i in 0..n {
                for j in 0..n {
                    let (u, v) = ((i as f32 + 0.5) / n as f32, (j as f32 + 0.5) / n as f32);
                    let s = geo.sample_emitter(from, 0.5, u, v).expect("a sample");
                    assert!(((s.point - c).length() - 0.5).abs() < 1e-5 * dist, "on the sphere");
                    let to_from = from - s.point;
                    assert!(s.normal.dot(to_from) >= -1e-4 * dist, "on the visible cap: {s:?}");
                    // Per unit solid angle the density is 1 / (2π (1 − cos θ_max)) everywhere.
                    let d2 = to_from.length_squared();
                    let per_sr = f64::from(s.pdf_area * d2 / (s.normal.dot(to_from) / d2.sqrt()));
                    if s.normal.dot(to_from) > 1e-2 * d2.sqrt() {
                        assert!((per_sr / pdf_solid_angle - 1.0).abs() < 1e-3, "{per_sr} vs {pdf_solid_angle}");
                    }
                    let again = geo.emitter_pdf_area(from, 0, 0, s.point);
                    assert_eq!(again, s.pdf_area);
                    let dir = (s.point - from).normalize();
                    let sin2 = f64::from(dir.x).powi(2) + f64::from(dir.z).powi(2);
                    let cos = 1.0 - f64::from(u) * one_minus_cos;
                    let expect = 1.0 - cos * cos;
                    assert!((sin2 / expect - 1.0).abs() < sin2_tolerance, "D = {dist}, u = {u}: {sin2} vs {expect}");
                }
            }
        }
    }
}
