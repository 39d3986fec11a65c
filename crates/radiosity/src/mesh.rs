//! The radiosity mesh: a scene's surfaces split into patches, the unknowns of the coarse system,
//! and elements, the receivers that are refined where radiosity changes fast (Cohen, Greenberg,
//! Immel and Brock 1986, "An Efficient Radiosity Approach for Realistic Image Synthesis").
//!
//! Every scene triangle becomes part of a *primitive*: two triangles that share their longest
//! edge, lie in one plane (within [`MeshOptions::quad_tolerance_deg`]) and form a convex
//! quadrilateral are merged into a quad; every other triangle stays a triangle. So a quad that a
//! file or a loader split in two is meshed as the quad it was, and a **non-planar quad is meshed
//! as its two triangles** (the documented treatment, counted in
//! [`MeshStats::n_nonplanar_pairs`]): each is planar, and they meet where the scene's
//! triangles meet.
//! Zero-area triangles are dropped and counted. A primitive is cut into a grid of patches no
//! longer than [`MeshOptions::patch_size`] (quads bilinearly, triangles into n² similar
//! triangles) and each patch into elements no longer than [`MeshOptions::element_size`].
//!
//! Vertices are shared within a *surface*: the triangles of one object that share vertex
//! indices in its mesh (so the loader's creases, which split vertices, keep surfaces apart).
//! Points on a primitive's edge are computed from the edge's endpoints in a canonical order, so
//! that two primitives that split a shared edge alike make bit-identical points, which are then
//! welded by position. Refinement ([`RadiosityMesh::split`]) splits an element into four at its
//! edge midpoints, which neighbours that split later share; the T-vertices this leaves on the
//! edges of coarser neighbours are found and triangulated around by [`crate::display`].

use std::collections::HashMap;

use illum_core::{Color, Vec3};
use illum_scene::Scene;

use crate::error::RadiosityError;

/// Marks the unused fourth corner of a triangular element.
pub const NO_VERTEX: u32 = u32::MAX;
/// The most elements a mesh may hold (before and after refinement): 4 M, about 0.5 GiB with the
/// form-factor rows of a coarse patch system.
pub const MAX_ELEMENTS: usize = 1 << 22;

/// How surfaces are cut into patches and elements.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshOptions {
    /// The longest patch edge, in world units (> 0).
    pub patch_size: f32,
    /// The longest element edge before refinement, in world units (> 0); at most `patch_size`
    /// is useful (each patch has at least one element).
    pub element_size: f32,
    /// Two triangles are merged into a quad only if their normals differ by less than this
    /// (degrees, in [0, 90)). The default 0.1° merges quads that are planar but for rounding,
    /// and keeps Cornell's measured left wall, 3.2 mm out of plane (0.47° between its
    /// triangles), as two triangles: elements of a merged quad lie on its bilinear surface,
    /// which leaves the plane of the two triangles that shadow rays and the hemicube see.
    pub quad_tolerance_deg: f32,
    /// Reflectances (k_d) of 1 or more are an error ([`RadiosityError::ReflectanceNotBelowOne`])
    /// unless this gives the value, in (0, 1), that such a channel takes instead (channels below
    /// 1 keep theirs).
    pub clamp_reflectance: Option<f32>,
}

impl Default for MeshOptions {
    fn default() -> MeshOptions {
        MeshOptions { patch_size: 1.0, element_size: 0.25, quad_tolerance_deg: 0.1, clamp_reflectance: None }
    }
}

impl MeshOptions {
    /// Options for `scene` that give about `n_elements` elements before refinement: patches of
    /// a twelfth of the scene's bounding-box diagonal, and the element size, found by bisection
    /// on the grids that meshing will make, whose element count is nearest `n_elements` from
    /// below (or the smallest count there is, one element per patch).
    #[must_use]
    pub fn for_scene(scene: &Scene, n_elements: usize) -> MeshOptions {
        MeshOptions::for_scene_counted(scene, n_elements).0
    }

    /// [`MeshOptions::for_scene`] and the number of elements those options will mesh `scene`
    /// into before refinement: at most `n_elements` where the scene allows it, more when its
    /// triangles alone make more (each becomes at least one element), which a front end should
    /// refuse rather than spend hours on (issue 28).
    #[must_use]
    pub fn for_scene_counted(scene: &Scene, n_elements: usize) -> (MeshOptions, u64) {
        let b = scene.bounds();
        let diagonal = if b.is_empty() { 1.0 } else { (b.max - b.min).length().max(1e-6) };
        let base = MeshOptions { patch_size: diagonal / 12.0, element_size: diagonal / 12.0, ..MeshOptions::default() };
        let mut stats = MeshStats::default();
        let cos_tol = base.quad_tolerance_deg.to_radians().cos();
        let primitives: Vec<Polygon> = scene
            .objects
            .iter()
            .flat_map(|o| {
                let (world, triangles) = world_triangles(o);
                primitives_of(&triangles, &world, cos_tol, &mut stats).0.into_iter().map(|(p, _)| p)
            })
            .collect();
        let count = |element_size: f32| -> u64 {
            let o = MeshOptions { element_size, ..base };
            primitives.iter().map(|p| element_count(p, &o)).sum()
        };
        // The count falls as the size grows: find the smallest size whose count is ≤ n.
        let (mut lo, mut hi) = ((diagonal * 1e-5).ln(), base.patch_size.ln());
        let coarsest = count(hi.exp());
        if coarsest > n_elements as u64 {
            return (base, coarsest);
        }
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            if count(mid.exp()) > n_elements as u64 { lo = mid } else { hi = mid }
        }
        let options = MeshOptions { element_size: hi.exp(), ..base };
        (options, count(options.element_size))
    }

    fn check(&self) -> Result<(), RadiosityError> {
        let positive = |name, v: f32| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(RadiosityError::BadOption { name, value: v.to_string(), expected: "a finite size > 0" })
            }
        };
        positive("patch_size", self.patch_size)?;
        positive("element_size", self.element_size)?;
        if !(0.0..90.0).contains(&self.quad_tolerance_deg) {
            return Err(RadiosityError::BadOption {
                name: "quad_tolerance_deg",
                value: self.quad_tolerance_deg.to_string(),
                expected: "degrees in [0, 90)",
            });
        }
        if let Some(c) = self.clamp_reflectance
            && !(c > 0.0 && c < 1.0)
        {
            return Err(RadiosityError::BadOption {
                name: "clamp_reflectance",
                value: c.to_string(),
                expected: "a reflectance in (0, 1)",
            });
        }
        Ok(())
    }
}

/// A planar (or nearly planar) convex polygon: a triangle or a quadrilateral, counter-clockwise
/// seen from its front.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Polygon {
    /// Three corners.
    Triangle([Vec3; 3]),
    /// Four corners; the interior is the bilinear patch through them.
    Quad([Vec3; 4]),
}

impl Polygon {
    /// The corners, counter-clockwise.
    #[must_use]
    pub fn corners(&self) -> &[Vec3] {
        match self {
            Polygon::Triangle(c) => c,
            Polygon::Quad(c) => c,
        }
    }

    /// Twice the vector area: (b − a) × (c − a) for a triangle, the cross product of the
    /// diagonals for a quad (exact for a planar quad, the projected area's vector for a
    /// non-planar one).
    #[must_use]
    pub fn area_vector2(&self) -> Vec3 {
        match *self {
            Polygon::Triangle([a, b, c]) => (b - a).cross(c - a),
            Polygon::Quad([a, b, c, d]) => (c - a).cross(d - b),
        }
    }

    /// Area.
    #[must_use]
    pub fn area(&self) -> f32 {
        0.5 * self.area_vector2().length()
    }

    /// Unit normal on the counter-clockwise side (zero if degenerate).
    #[must_use]
    pub fn normal(&self) -> Vec3 {
        self.area_vector2().normalize_or_zero()
    }

    /// The centroid of a triangle, the bilinear centre (mean of the corners) of a quad.
    #[must_use]
    pub fn center(&self) -> Vec3 {
        match *self {
            Polygon::Triangle([a, b, c]) => (a + b + c) / 3.0,
            Polygon::Quad([a, b, c, d]) => ((a + c) + (b + d)) * 0.25,
        }
    }

    /// Area of the planar polygon through `corners` (half the length of Newell's vector area,
    /// taken relative to the first corner to keep its precision far from the origin).
    #[must_use]
    pub fn area_of(corners: &[Vec3]) -> f32 {
        let Some(&o) = corners.first() else { return 0.0 };
        let mut s = Vec3::ZERO;
        for i in 1..corners.len().saturating_sub(1) {
            s += (corners[i] - o).cross(corners[i + 1] - o);
        }
        0.5 * s.length()
    }

    /// The same polygon wound the other way, facing the other side.
    #[must_use]
    pub fn flip(&self) -> Polygon {
        match *self {
            Polygon::Triangle([a, b, c]) => Polygon::Triangle([a, c, b]),
            Polygon::Quad([a, b, c, d]) => Polygon::Quad([a, d, c, b]),
        }
    }

    /// Radius of a sphere around [`Polygon::center`] holding every corner.
    #[must_use]
    pub fn radius(&self) -> f32 {
        let c = self.center();
        self.corners().iter().map(|p| (*p - c).length()).fold(0.0, f32::max)
    }

    /// Cuts the polygon into `s × s` cells, appended to `out`: a quad into the bilinear grid, a
    /// triangle into the s² similar triangles of its lattice. Their areas sum to the polygon's
    /// (exactly for a triangle or a parallelogram).
    pub fn cells(&self, s: u32, out: &mut Vec<Polygon>) {
        let s = s.max(1);
        let n = s as f32;
        match *self {
            Polygon::Triangle([a, b, c]) => {
                let at = |i: u32, j: u32| a + (b - a) * (i as f32 / n) + (c - a) * (j as f32 / n);
                for j in 0..s {
                    for i in 0..s - j {
                        out.push(Polygon::Triangle([at(i, j), at(i + 1, j), at(i, j + 1)]));
                        if i + j + 2 <= s {
                            out.push(Polygon::Triangle([at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)]));
                        }
                    }
                }
            }
            Polygon::Quad(q) => {
                let at = |i: u32, j: u32| bilinear(&q, i as f32 / n, j as f32 / n);
                for j in 0..s {
                    for i in 0..s {
                        out.push(Polygon::Quad([at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)]));
                    }
                }
            }
        }
    }
}

/// The bilinear interpolation of a quad's corners at (u, v) ∈ [0, 1]², u along q0 → q1.
#[must_use]
pub fn bilinear(q: &[Vec3; 4], u: f32, v: f32) -> Vec3 {
    let bottom = q[0] + (q[1] - q[0]) * u;
    let top = q[3] + (q[2] - q[3]) * u;
    bottom + (top - bottom) * v
}

/// One object's connected, vertex-sharing part, with its material as radiosity reads it.
#[derive(Clone, Debug, PartialEq)]
pub struct Surface {
    /// Index into the scene's objects.
    pub object: u32,
    /// Index into the scene's materials.
    pub material: u32,
    /// Reflectance ρ (the material's k_d, clamped if asked).
    pub rho: Color,
    /// Emitted radiance E (the material's `emission`).
    pub emission: Color,
}

/// A patch: a shooter and an unknown of the coarse system.
#[derive(Clone, Debug, PartialEq)]
pub struct Patch {
    /// Index into [`RadiosityMesh::surfaces`].
    pub surface: u32,
    /// Its outline.
    pub shape: Polygon,
    /// Area.
    pub area: f32,
    /// Centre (centroid or bilinear centre).
    pub center: Vec3,
    /// Unit normal, on the front.
    pub normal: Vec3,
    /// Radius of a sphere around `center` holding the patch.
    pub radius: f32,
}

/// An element: a receiver, and the unit the display interpolates.
#[derive(Clone, Debug, PartialEq)]
pub struct Element {
    /// Corner vertices, counter-clockwise; `corners[3] == NO_VERTEX` for a triangle.
    pub corners: [u32; 4],
    /// The patch it belongs to.
    pub patch: u32,
    /// Area.
    pub area: f32,
    /// Centre.
    pub center: Vec3,
    /// Unit normal.
    pub normal: Vec3,
    /// Times it was split by refinement (0 for the initial grid).
    pub level: u8,
}

impl Element {
    /// 3 or 4.
    #[must_use]
    pub fn n_corners(&self) -> usize {
        if self.corners[3] == NO_VERTEX { 3 } else { 4 }
    }

    /// The corner vertices.
    #[must_use]
    pub fn corner_ids(&self) -> &[u32] {
        &self.corners[..self.n_corners()]
    }
}

/// What meshing did with the scene's triangles.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MeshStats {
    /// Scene triangles read.
    pub n_triangles: usize,
    /// Zero-area triangles dropped.
    pub n_degenerate: usize,
    /// Pairs of triangles merged into quads.
    pub n_quads: usize,
    /// Pairs that would have formed a quad but were not planar within the tolerance, and were
    /// meshed as two triangles.
    pub n_nonplanar_pairs: usize,
}

/// Patches, elements and their shared vertices.
#[derive(Clone, Debug)]
pub struct RadiosityMesh {
    /// Vertex positions, world space.
    pub vertices: Vec<Vec3>,
    /// The surface each vertex belongs to.
    pub vertex_surface: Vec<u32>,
    /// Surfaces.
    pub surfaces: Vec<Surface>,
    /// Patches.
    pub patches: Vec<Patch>,
    /// Elements (the leaves: a split element is replaced by its children).
    pub elements: Vec<Element>,
    /// What meshing did.
    pub stats: MeshStats,
    weld: HashMap<(u32, [u32; 3]), u32>,
}

/// Bit key of a position, with −0 and +0 the same.
fn key(p: Vec3) -> [u32; 3] {
    p.to_array().map(|v| if v == 0.0 { 0 } else { v.to_bits() })
}

/// The point k/n of the way along edge p → q, computed from the endpoint with the smaller key,
/// so that both primitives sharing the edge get the same bits.
fn edge_point(p: Vec3, q: Vec3, k: u32, n: u32) -> Vec3 {
    if k == 0 {
        return p;
    }
    if k == n {
        return q;
    }
    if key(p) <= key(q) { p + (q - p) * (k as f32 / n as f32) } else { q + (p - q) * ((n - k) as f32 / n as f32) }
}

fn divisions(length: f32, size: f32) -> u32 {
    ((length / size).ceil() as u32).max(1)
}

/// Area, centre and normal of the polygon through `p`.
fn geometry(p: &[Vec3]) -> (f32, Vec3, Vec3) {
    let poly =
        if p.len() == 3 { Polygon::Triangle([p[0], p[1], p[2]]) } else { Polygon::Quad([p[0], p[1], p[2], p[3]]) };
    (poly.area(), poly.center(), poly.normal())
}

impl RadiosityMesh {
    /// Meshes every object of `scene`.
    ///
    /// # Errors
    /// A bad option, a reflectance ≥ 1 (unless clamped), no non-degenerate surface, or more
    /// than [`MAX_ELEMENTS`] elements. A scene without emitters meshes; the solvers reject it.
    pub fn from_scene(scene: &Scene, options: &MeshOptions) -> Result<RadiosityMesh, RadiosityError> {
        options.check()?;
        let mut mesh = RadiosityMesh {
            vertices: Vec::new(),
            vertex_surface: Vec::new(),
            surfaces: Vec::new(),
            patches: Vec::new(),
            elements: Vec::new(),
            stats: MeshStats::default(),
            weld: HashMap::new(),
        };
        let cos_tol = options.quad_tolerance_deg.to_radians().cos();
        let mut primitives = Vec::new();
        for (object_idx, object) in scene.objects.iter().enumerate() {
            let material = &scene.materials[object.material];
            let rho = reflectance(material.material.k_d, options.clamp_reflectance, || {
                (material.name.clone(), object.name.clone())
            })?;
            let (world, triangles) = world_triangles(object);
            let first_surface = mesh.surfaces.len() as u32;
            let (prims, n_components) = primitives_of(&triangles, &world, cos_tol, &mut mesh.stats);
            for _ in 0..n_components {
                mesh.surfaces.push(Surface {
                    object: object_idx as u32,
                    material: object.material as u32,
                    rho,
                    emission: material.material.emission,
                });
            }
            primitives.extend(prims.into_iter().map(|(p, c)| (p, first_surface + c)));
        }
        if primitives.is_empty() {
            return Err(RadiosityError::NoSurfaces { n_degenerate: mesh.stats.n_degenerate });
        }
        let n: u64 = primitives.iter().map(|(p, _)| element_count(p, options)).sum();
        if n > MAX_ELEMENTS as u64 {
            return Err(RadiosityError::TooManyElements { n, limit: MAX_ELEMENTS });
        }
        for (p, surface) in primitives {
            match p {
                Polygon::Quad(q) => mesh.add_quad(q, surface, options),
                Polygon::Triangle(t) => mesh.add_triangle(t, surface, options),
            }
        }
        Ok(mesh)
    }

    /// The vertex at `p` on `surface`, welded with an earlier one at the same position.
    fn vertex(&mut self, surface: u32, p: Vec3) -> u32 {
        let next = self.vertices.len() as u32;
        let idx = *self.weld.entry((surface, key(p))).or_insert(next);
        if idx == next {
            self.vertices.push(p);
            self.vertex_surface.push(surface);
        }
        idx
    }

    fn push_element(&mut self, corners: [u32; 4], patch: u32, level: u8) {
        let n = if corners[3] == NO_VERTEX { 3 } else { 4 };
        let p: Vec<Vec3> = corners[..n].iter().map(|&v| self.vertices[v as usize]).collect();
        let (area, center, normal) = geometry(&p);
        self.elements.push(Element { corners, patch, area, center, normal, level });
    }

    fn push_patch(&mut self, shape: Polygon, surface: u32) -> u32 {
        let idx = self.patches.len() as u32;
        self.patches.push(Patch {
            surface,
            shape,
            area: shape.area(),
            center: shape.center(),
            normal: shape.normal(),
            radius: shape.radius(),
        });
        idx
    }

    fn add_quad(&mut self, q: [Vec3; 4], surface: u32, o: &MeshOptions) {
        let len_u = (q[1] - q[0]).length().max((q[2] - q[3]).length());
        let len_v = (q[3] - q[0]).length().max((q[2] - q[1]).length());
        let (nu, nv) = (divisions(len_u, o.patch_size), divisions(len_v, o.patch_size));
        let (mu, mv) = (divisions(len_u / nu as f32, o.element_size), divisions(len_v / nv as f32, o.element_size));
        let (gu, gv) = (nu * mu, nv * mv);
        let point = |i: u32, j: u32| {
            if j == 0 {
                edge_point(q[0], q[1], i, gu)
            } else if j == gv {
                edge_point(q[3], q[2], i, gu)
            } else if i == 0 {
                edge_point(q[0], q[3], j, gv)
            } else if i == gu {
                edge_point(q[1], q[2], j, gv)
            } else {
                bilinear(&q, i as f32 / gu as f32, j as f32 / gv as f32)
            }
        };
        let mut grid = Vec::with_capacity(((gu + 1) * (gv + 1)) as usize);
        for j in 0..=gv {
            for i in 0..=gu {
                grid.push(self.vertex(surface, point(i, j)));
            }
        }
        let g = |i: u32, j: u32| grid[(j * (gu + 1) + i) as usize];
        let first_patch = self.patches.len() as u32;
        for pj in 0..nv {
            for pi in 0..nu {
                let c = |i: u32, j: u32| self.vertices[g(i * mu, j * mv) as usize];
                let shape = Polygon::Quad([c(pi, pj), c(pi + 1, pj), c(pi + 1, pj + 1), c(pi, pj + 1)]);
                self.push_patch(shape, surface);
            }
        }
        for j in 0..gv {
            for i in 0..gu {
                let patch = first_patch + (j / mv) * nu + i / mu;
                self.push_element([g(i, j), g(i + 1, j), g(i + 1, j + 1), g(i, j + 1)], patch, 0);
            }
        }
    }

    fn add_triangle(&mut self, t: [Vec3; 3], surface: u32, o: &MeshOptions) {
        let longest = (t[1] - t[0]).length().max((t[2] - t[1]).length()).max((t[0] - t[2]).length());
        let n = divisions(longest, o.patch_size);
        let m = divisions(longest / n as f32, o.element_size);
        let big_n = n * m;
        let point = |i: u32, j: u32| {
            if j == 0 {
                edge_point(t[0], t[1], i, big_n)
            } else if i == 0 {
                edge_point(t[0], t[2], j, big_n)
            } else if i + j == big_n {
                edge_point(t[1], t[2], j, big_n)
            } else {
                t[0] + (t[1] - t[0]) * (i as f32 / big_n as f32) + (t[2] - t[0]) * (j as f32 / big_n as f32)
            }
        };
        // Lattice points row by row: row j holds i = 0..=N−j.
        let mut row_start = Vec::with_capacity(big_n as usize + 2);
        let mut lattice = Vec::new();
        for j in 0..=big_n {
            row_start.push(lattice.len());
            for i in 0..=big_n - j {
                lattice.push(self.vertex(surface, point(i, j)));
            }
        }
        let l = |i: u32, j: u32| lattice[row_start[j as usize] + i as usize];
        // Coarse patches: "up" (I, J) for I + J ≤ n − 1, "down" for I + J ≤ n − 2.
        let mut coarse: HashMap<(u32, u32, bool), u32> = HashMap::new();
        for cj in 0..n {
            for ci in 0..n - cj {
                let v = |i: u32, j: u32| self.vertices[l(i * m, j * m) as usize];
                let up = Polygon::Triangle([v(ci, cj), v(ci + 1, cj), v(ci, cj + 1)]);
                let down =
                    (ci + cj + 2 <= n).then(|| Polygon::Triangle([v(ci + 1, cj), v(ci + 1, cj + 1), v(ci, cj + 1)]));
                let idx = self.push_patch(up, surface);
                coarse.insert((ci, cj, true), idx);
                if let Some(down) = down {
                    let idx = self.push_patch(down, surface);
                    coarse.insert((ci, cj, false), idx);
                }
            }
        }
        for j in 0..big_n {
            for i in 0..big_n - j {
                let (a, b) = (i % m, j % m);
                let up_patch = coarse[&(i / m, j / m, a + b < m)];
                self.push_element([l(i, j), l(i + 1, j), l(i, j + 1), NO_VERTEX], up_patch, 0);
                if i + j + 2 <= big_n {
                    let down_patch = coarse[&(i / m, j / m, a + b + 2 <= m)];
                    self.push_element([l(i + 1, j), l(i + 1, j + 1), l(i, j + 1), NO_VERTEX], down_patch, 0);
                }
            }
        }
    }

    /// Splits element `e` into four at its edge midpoints (and, for a quad, its centre): the
    /// first child takes index `e`, the others are appended. Returns the four indices.
    pub fn split(&mut self, e: usize) -> [usize; 4] {
        let el = self.elements[e].clone();
        let surface = self.patches[el.patch as usize].surface;
        let pos = |v: u32| self.vertices[v as usize];
        let level = el.level.saturating_add(1);
        let children: [[u32; 4]; 4] = if el.n_corners() == 3 {
            let [a, b, c, _] = el.corners;
            let (pa, pb, pc) = (pos(a), pos(b), pos(c));
            // (p + q)·½ is symmetric in p and q, so a neighbour splitting the same edge makes the
            // same point.
            let mab = self.vertex(surface, (pa + pb) * 0.5);
            let mbc = self.vertex(surface, (pb + pc) * 0.5);
            let mca = self.vertex(surface, (pc + pa) * 0.5);
            [[a, mab, mca, NO_VERTEX], [mab, b, mbc, NO_VERTEX], [mca, mbc, c, NO_VERTEX], [mab, mbc, mca, NO_VERTEX]]
        } else {
            let [a, b, c, d] = el.corners;
            let (pa, pb, pc, pd) = (pos(a), pos(b), pos(c), pos(d));
            let mab = self.vertex(surface, (pa + pb) * 0.5);
            let mbc = self.vertex(surface, (pb + pc) * 0.5);
            let mcd = self.vertex(surface, (pc + pd) * 0.5);
            let mda = self.vertex(surface, (pd + pa) * 0.5);
            let center = self.vertex(surface, ((pa + pc) + (pb + pd)) * 0.25);
            [[a, mab, center, mda], [mab, b, mbc, center], [center, mbc, c, mcd], [mda, center, mcd, d]]
        };
        let mut out = [e, 0, 0, 0];
        let first = self.elements.len();
        for (k, corners) in children.into_iter().enumerate() {
            self.push_element(corners, el.patch, level);
            if k == 0 {
                let child = self.elements.pop().expect("just pushed");
                self.elements[e] = child;
            } else {
                out[k] = first + k - 1;
            }
        }
        out
    }

    /// The outline of element `e`.
    #[must_use]
    pub fn element_polygon(&self, e: usize) -> Polygon {
        let el = &self.elements[e];
        let p = |k: usize| self.vertices[el.corners[k] as usize];
        if el.n_corners() == 3 {
            Polygon::Triangle([p(0), p(1), p(2)])
        } else {
            Polygon::Quad([p(0), p(1), p(2), p(3)])
        }
    }

    /// The surface of element `e`.
    #[must_use]
    pub fn element_surface(&self, e: usize) -> &Surface {
        &self.surfaces[self.patches[self.elements[e].patch as usize].surface as usize]
    }

    /// The surface of patch `p`.
    #[must_use]
    pub fn patch_surface(&self, p: usize) -> &Surface {
        &self.surfaces[self.patches[p].surface as usize]
    }

    /// Each patch's elements, in element order.
    #[must_use]
    pub fn elements_by_patch(&self) -> Vec<Vec<usize>> {
        let mut elements_of = vec![Vec::new(); self.patches.len()];
        for (e, el) in self.elements.iter().enumerate() {
            elements_of[el.patch as usize].push(e);
        }
        elements_of
    }

    /// True if some surface emits.
    #[must_use]
    pub fn has_emitter(&self) -> bool {
        self.surfaces.iter().any(|s| s.emission.max_component() > 0.0)
    }

    /// Total area of the elements.
    #[must_use]
    pub fn total_area(&self) -> f64 {
        self.elements.iter().map(|e| f64::from(e.area)).sum()
    }
}

/// The fewest elements any options can mesh `scene` into, found without meshing (no memory taken
/// beyond a few words): every triangle of non-zero area becomes part of a primitive of one or
/// two triangles, and every primitive at least one element, so it is the number of such
/// triangles halved, rounded up. A front end checks it before [`MeshOptions::for_scene`], whose
/// exact count takes time and memory in proportion to the triangles.
#[must_use]
pub fn min_elements(scene: &Scene) -> u64 {
    let mut good = 0u64;
    for object in &scene.objects {
        let at = |v: u32| object.transform.transform_point3(object.mesh.positions[v as usize]);
        good += object.mesh.triangles.iter().filter(|t| !degenerate(t.map(at))).count() as u64;
    }
    good.div_ceil(2)
}

/// An object's positions in world space and its triangles, wound so that a mirroring
/// transform keeps the front where it was (as illum_core's `Mesh::transform` does).
fn world_triangles(object: &illum_scene::Object) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let world = object.mesh.positions.iter().map(|&p| object.transform.transform_point3(p)).collect();
    let mirrored = illum_core::Mat3::from_mat4(object.transform).determinant() < 0.0;
    let triangles = object.mesh.triangles.iter().map(|&t| if mirrored { [t[0], t[2], t[1]] } else { t }).collect();
    (world, triangles)
}

fn reflectance(k_d: Color, clamp: Option<f32>, names: impl Fn() -> (String, String)) -> Result<Color, RadiosityError> {
    if let Some(c) = clamp {
        let at_most = |v: f32| if v >= 1.0 { c } else { v };
        return Ok(Color::new(at_most(k_d.r), at_most(k_d.g), at_most(k_d.b)));
    }
    for (channel, value) in [("red", k_d.r), ("green", k_d.g), ("blue", k_d.b)] {
        if value >= 1.0 {
            let (material, object) = names();
            return Err(RadiosityError::ReflectanceNotBelowOne { material, object, channel, value });
        }
    }
    Ok(k_d)
}

/// Elements `p` will be meshed into (for the size check before meshing).
fn element_count(p: &Polygon, o: &MeshOptions) -> u64 {
    match *p {
        Polygon::Quad(q) => {
            let len_u = (q[1] - q[0]).length().max((q[2] - q[3]).length());
            let len_v = (q[3] - q[0]).length().max((q[2] - q[1]).length());
            let (nu, nv) = (divisions(len_u, o.patch_size), divisions(len_v, o.patch_size));
            let (mu, mv) = (divisions(len_u / nu as f32, o.element_size), divisions(len_v / nv as f32, o.element_size));
            u64::from(nu * mu) * u64::from(nv * mv)
        }
        Polygon::Triangle(t) => {
            let longest = (t[1] - t[0]).length().max((t[2] - t[1]).length()).max((t[0] - t[2]).length());
            let n = divisions(longest, o.patch_size);
            let m = divisions(longest / n as f32, o.element_size);
            u64::from(n * m).pow(2)
        }
    }
}

/// True when twice the triangle's area is below 10⁻⁶ of its longest edge squared (the scene
/// loader's rule for zero-area triangles) or not finite.
fn degenerate(p: [Vec3; 3]) -> bool {
    let area2 = (p[1] - p[0]).cross(p[2] - p[0]).length();
    let longest2 =
        (p[1] - p[0]).length_squared().max((p[2] - p[1]).length_squared()).max((p[0] - p[2]).length_squared());
    !(area2.is_finite() && longest2.is_finite()) || area2 <= 1e-6 * longest2
}

fn find(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        parent[x as usize] = parent[parent[x as usize] as usize];
        x = parent[x as usize];
    }
    x
}

/// An object's triangles as primitives (quads where a pair merges), each with its surface
/// (connected component by shared vertex indices), and the number of surfaces.
fn primitives_of(
    triangles: &[[u32; 3]],
    world: &[Vec3],
    cos_tol: f32,
    stats: &mut MeshStats,
) -> (Vec<(Polygon, u32)>, u32) {
    stats.n_triangles += triangles.len();
    let corners = |t: usize| triangles[t].map(|v| world[v as usize]);
    let good: Vec<usize> = (0..triangles.len()).filter(|&t| !degenerate(corners(t))).collect();
    stats.n_degenerate += triangles.len() - good.len();
    // Surfaces: union of triangles through their vertex indices.
    let mut parent: Vec<u32> = (0..world.len() as u32).collect();
    for &t in &good {
        let [a, b, c] = triangles[t];
        for (x, y) in [(a, b), (b, c)] {
            let (rx, ry) = (find(&mut parent, x), find(&mut parent, y));
            if rx != ry {
                parent[rx.max(ry) as usize] = rx.min(ry);
            }
        }
    }
    let mut component_of_root: HashMap<u32, u32> = HashMap::new();
    let mut component = |parent: &mut Vec<u32>, v: u32| {
        let r = find(parent, v);
        let next = component_of_root.len() as u32;
        *component_of_root.entry(r).or_insert(next)
    };
    // Edges to the (at most two) triangles using them; a third makes the edge non-manifold.
    let mut edges: HashMap<(u32, u32), (usize, Option<usize>, bool)> = HashMap::new();
    for &t in &good {
        let tri = triangles[t];
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            edges
                .entry((a.min(b), a.max(b)))
                .and_modify(|e| {
                    if e.1.is_none() {
                        e.1 = Some(t);
                    } else {
                        e.2 = true;
                    }
                })
                .or_insert((t, None, false));
        }
    }
    let longest = |t: usize| {
        let p = corners(t);
        let len = |k: usize| (p[(k + 1) % 3] - p[k]).length_squared();
        (0..3).max_by(|&i, &j| len(i).total_cmp(&len(j))).expect("three edges")
    };
    let mut paired = vec![false; triangles.len()];
    let mut out = Vec::with_capacity(good.len());
    for &t in &good {
        if paired[t] {
            continue;
        }
        let tri = triangles[t];
        let c = component(&mut parent, tri[0]);
        let k = longest(t);
        let (a, b, third) = (tri[k], tri[(k + 1) % 3], tri[(k + 2) % 3]);
        let partner = edges.get(&(a.min(b), a.max(b))).and_then(|&(t1, t2, nonmanifold)| {
            let other = if t1 == t { t2? } else { t1 };
            (!nonmanifold && other != t && !paired[other]).then_some(other)
        });
        let quad = partner.and_then(|n| {
            let nt = triangles[n];
            // The partner must run the shared edge the other way (consistent winding) and have
            // it as its own longest edge too, so that the pair is a quad split on a diagonal.
            let pos_b = nt.iter().position(|&v| v == b)?;
            if nt[(pos_b + 1) % 3] != a || longest(n) != pos_b {
                return None;
            }
            let d = nt[(pos_b + 2) % 3];
            if d == third {
                return None;
            }
            let q = [a, d, b, third].map(|v| world[v as usize]);
            let (nt_n, nn_n) = (Polygon::Triangle(corners(t)).normal(), Polygon::Triangle(corners(n)).normal());
            if !convex(&q) {
                return None;
            }
            if nt_n.dot(nn_n) < cos_tol {
                // Counted once, from the first triangle of the pair.
                if t < n {
                    stats.n_nonplanar_pairs += 1;
                }
                return None;
            }
            Some((n, q))
        });
        match quad {
            Some((n, q)) => {
                paired[t] = true;
                paired[n] = true;
                stats.n_quads += 1;
                out.push((Polygon::Quad(q), c));
            }
            None => out.push((Polygon::Triangle(corners(t)), c)),
        }
    }
    (out, component_of_root.len() as u32)
}

/// True when every corner of `q` turns counter-clockwise about the quad's normal.
fn convex(q: &[Vec3; 4]) -> bool {
    let n = Polygon::Quad(*q).area_vector2();
    (0..4).all(|i| {
        let (a, b, c) = (q[i], q[(i + 1) % 4], q[(i + 2) % 4]);
        (b - a).cross(c - b).dot(n) > 0.0
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use illum_core::{Mat4, Mesh, shapes};
    use illum_lighting::Material;

    fn scene_of(meshes: Vec<(Mesh, Material)>) -> Scene {
        crate::testutil::scene_of(meshes.into_iter().map(|(m, mat)| (m, Mat4::IDENTITY, mat)).collect())
    }

    #[test]
    fn a_plane_of_cells_merges_into_quads_and_meshes_to_the_requested_sizes() {
        // The plane shape: 2 × 2 cells over −1..1, each cell two triangles.
        let scene = scene_of(vec![(shapes::plane(2), Material::default())]);
        let o = MeshOptions { patch_size: 0.5, element_size: 0.25, ..MeshOptions::default() };
        let m = RadiosityMesh::from_scene(&scene, &o).unwrap();
        assert_eq!(m.stats.n_quads, 4);
        assert_eq!(m.surfaces.len(), 1, "the cells share vertices");
        // Each unit cell: 2 × 2 patches of 2 × 2 elements.
        assert_eq!(m.patches.len(), 16);
        assert_eq!(m.elements.len(), 64);
        // Shared edges are welded: a 9 × 9 grid of vertices.
        assert_eq!(m.vertices.len(), 81);
        let area: f64 = m.total_area();
        assert!((area - 4.0).abs() < 1e-5, "{area}");
        for e in &m.elements {
            assert!((e.area - 0.0625).abs() < 1e-6);
            assert!(e.normal.abs_diff_eq(Vec3::Y, 1e-6));
        }
        for p in &m.patches {
            assert!((p.area - 0.25).abs() < 1e-6);
        }
    }

    #[test]
    fn triangles_split_into_similar_triangles_with_their_patches() {
        let tri = Mesh {
            positions: vec![Vec3::ZERO, Vec3::X * 2.0, Vec3::Y * 2.0],
            normals: vec![Vec3::Z; 3],
            colors: None,
            triangles: vec![[0, 1, 2]],
        };
        let scene = scene_of(vec![(tri, Material::default())]);
        // Longest edge 2√2: 3 patches along it (n = 3), 2 elements per patch edge (m = 2).
        let o = MeshOptions { patch_size: 1.0, element_size: 0.5, ..MeshOptions::default() };
        let m = RadiosityMesh::from_scene(&scene, &o).unwrap();
        assert_eq!(m.patches.len(), 9);
        assert_eq!(m.elements.len(), 36);
        // Lattice of N = 6: (N + 1)(N + 2)/2 points.
        assert_eq!(m.vertices.len(), 28);
        // Each patch holds m² = 4 elements of a quarter of its area, and areas add up.
        for (p_idx, p) in m.patches.iter().enumerate() {
            let els: Vec<&Element> = m.elements.iter().filter(|e| e.patch as usize == p_idx).collect();
            assert_eq!(els.len(), 4, "patch {p_idx}");
            let sum: f32 = els.iter().map(|e| e.area).sum();
            assert!((sum - p.area).abs() < 1e-5);
            for e in els {
                // The element's centre lies inside its patch.
                let c = e.center;
                let [a, b, d] = match p.shape {
                    Polygon::Triangle(t) => t,
                    Polygon::Quad(_) => unreachable!("a triangle's patches are triangles"),
                };
                let w = |p: Vec3, q: Vec3| (q - p).cross(c - p).z;
                assert!(w(a, b) > 0.0 && w(b, d) > 0.0 && w(d, a) > 0.0);
            }
        }
        assert!((m.total_area() - 2.0).abs() < 1e-5);
    }

    #[test]
    fn splitting_shares_midpoints_with_a_neighbour_that_splits_later() {
        let scene = scene_of(vec![(shapes::plane(1), Material::default())]);
        let o = MeshOptions { patch_size: 2.0, element_size: 1.0, ..MeshOptions::default() };
        let mut m = RadiosityMesh::from_scene(&scene, &o).unwrap();
        assert_eq!(m.elements.len(), 4);
        let before = m.vertices.len();
        let kids = m.split(0);
        assert_eq!(m.elements.len(), 7);
        assert_eq!(m.vertices.len(), before + 5);
        let area: f32 = kids.iter().map(|&k| m.elements[k].area).sum();
        assert!((area - 1.0).abs() < 1e-6);
        assert!(kids.iter().all(|&k| m.elements[k].level == 1));
        // Element 1 is a neighbour of element 0 (they share an edge): splitting it adds only
        // the midpoints it does not share, 4 instead of 5.
        let before = m.vertices.len();
        m.split(1);
        assert_eq!(m.vertices.len(), before + 4);
    }

    #[test]
    fn a_non_planar_quad_stays_two_triangles_and_degenerate_triangles_are_dropped() {
        let bent = Mesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.3), Vec3::Y, Vec3::X * 2.0],
            normals: vec![Vec3::Z; 5],
            colors: None,
            // Two triangles across the diagonal 0-2, and a sliver 0, 1, 4 of collinear points.
            triangles: vec![[0, 1, 2], [0, 2, 3], [0, 1, 4]],
        };
        let scene = scene_of(vec![(bent, Material::default())]);
        let big = MeshOptions { patch_size: 10.0, element_size: 10.0, ..MeshOptions::default() };
        let m = RadiosityMesh::from_scene(&scene, &big).unwrap();
        assert_eq!(m.stats.n_degenerate, 1);
        assert_eq!(m.stats.n_quads, 0);
        assert_eq!(m.stats.n_nonplanar_pairs, 1);
        assert_eq!(m.patches.len(), 2);
        // Within the tolerance the same pair merges.
        let o = MeshOptions { quad_tolerance_deg: 30.0, ..big };
        let m = RadiosityMesh::from_scene(&scene, &o).unwrap();
        assert_eq!(m.stats.n_quads, 1);
    }

    #[test]
    fn bad_options_and_reflectance_one_are_errors_naming_the_material() {
        let white = Material { k_d: Color::new(0.5, 1.0, 0.5), ..Material::default() };
        let scene = scene_of(vec![(shapes::plane(1), white)]);
        let err = RadiosityMesh::from_scene(&scene, &MeshOptions::default()).unwrap_err().to_string();
        assert!(err.contains("material `m0`") && err.contains("k_d green = 1"), "{err}");
        assert!(err.ends_with("lower k_d below 1 in the scene or in its MTL file (Kd)"), "{err}");
        let clamped = MeshOptions { clamp_reflectance: Some(0.4), ..MeshOptions::default() };
        let m = RadiosityMesh::from_scene(&scene, &clamped).unwrap();
        // Only the channel of 1 changes.
        assert_eq!(m.surfaces[0].rho, Color::new(0.5, 0.4, 0.5));
        for bad in [
            MeshOptions { patch_size: 0.0, ..MeshOptions::default() },
            MeshOptions { element_size: f32::NAN, ..MeshOptions::default() },
            MeshOptions { quad_tolerance_deg: 90.0, ..MeshOptions::default() },
            MeshOptions { clamp_reflectance: Some(1.0), ..MeshOptions::default() },
        ] {
            let err = RadiosityMesh::from_scene(&scene, &bad).unwrap_err();
            assert!(matches!(err, RadiosityError::BadOption { .. }), "{err}");
        }
        let tiny = MeshOptions { patch_size: 1e-4, element_size: 1e-4, ..MeshOptions::default() };
        let grey = scene_of(vec![(shapes::plane(1), Material::default())]);
        let err = RadiosityMesh::from_scene(&grey, &tiny).unwrap_err().to_string();
        assert_eq!(
            err,
            "meshing would make 400000000 elements, more than the limit of 4194304; \
             ask for fewer (larger) patches and elements, or use a model with fewer triangles"
        );
    }

    #[test]
    fn a_scene_of_only_degenerate_triangles_has_no_surfaces() {
        let flat = Mesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::X * 2.0],
            normals: vec![Vec3::Z; 3],
            colors: None,
            triangles: vec![[0, 1, 2]],
        };
        let scene = scene_of(vec![(flat, Material::default())]);
        let err = RadiosityMesh::from_scene(&scene, &MeshOptions::default()).unwrap_err();
        assert!(matches!(err, RadiosityError::NoSurfaces { n_degenerate: 1 }), "{err}");
    }

    #[test]
    fn cells_cover_the_polygon() {
        let q = Polygon::Quad([Vec3::ZERO, Vec3::X * 2.0, Vec3::new(2.0, 1.0, 0.0), Vec3::Y]);
        let t = Polygon::Triangle([Vec3::ZERO, Vec3::X, Vec3::Y]);
        for s in 1..5 {
            let mut cells = Vec::new();
            q.cells(s, &mut cells);
            assert_eq!(cells.len(), (s * s) as usize);
            assert!((cells.iter().map(Polygon::area).sum::<f32>() - 2.0).abs() < 1e-5);
            cells.clear();
            t.cells(s, &mut cells);
            assert_eq!(cells.len(), (s * s) as usize);
            assert!((cells.iter().map(Polygon::area).sum::<f32>() - 0.5).abs() < 1e-6);
            assert!(cells.iter().all(|c| c.normal().abs_diff_eq(Vec3::Z, 1e-6)));
        }
    }
}
