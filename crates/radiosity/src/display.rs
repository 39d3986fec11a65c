//! The display mesh of a solution: triangles with a radiosity at each vertex, for Gouraud
//! interpolation (lecture 6.5; Cohen et al. 1986 display their elements the same way).
//!
//! A vertex takes the area-weighted average of the elements around it, B_v = Σ A_e B_e / Σ A_e,
//! counting every element that has it as a corner or on an edge, within its surface (so creases
//! and material boundaries stay sharp). Refinement and unequal grids leave **T-vertices**: a
//! vertex of the finer side lying on an edge of the coarser side. Drawn as they are, the two
//! sides' triangles do not share that edge, and the rasterizer's watertight fill rule no longer
//! applies: pixels along it can be missed (cracks) and the shading jumps. So each element's
//! outline is walked for the vertices lying on its edges: those of its own surface (found by
//! walking from one end of the edge along the neighbours' collinear edges) join its outline with
//! their averaged value; those of another surface meeting it at a crease (found in a grid of
//! boundary vertices) join it at the position of the other's vertex with the value interpolated
//! along this element's edge, which keeps the crease's shading as it was and closes the crack.
//! A triangular element without such points is drawn as itself; with them, it is fanned from a
//! corner whose two edges carry none, or else from its centre. A quadrilateral element is always
//! fanned from its centre, given the mean of its corners' values (the bilinear centre's): split
//! along one diagonal, its shading would lean that way wherever the corners' values are not
//! coplanar, a crease along the diagonal (the Cornell box's block faces, issue 21), and whether
//! it had points on its edges would change which diagonal, a ripple along a row of elements
//! that another surface's grid meets (the back wall under the ceiling's cells). With the centre
//! fan, a point interpolated along an edge changes nothing, and both halves of either diagonal
//! keep the bilinear means.

use std::collections::HashMap;

use illum_core::{Color, Vec3};

use crate::mesh::RadiosityMesh;

/// Triangles with per-vertex radiosity, ready to draw.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DisplayMesh {
    /// Vertex positions, world space.
    pub positions: Vec<Vec3>,
    /// Radiosity (radiance units) at each vertex.
    pub radiosity: Vec<Color>,
    /// Triangles, counter-clockwise from the front.
    pub triangles: Vec<[u32; 3]>,
    /// The scene object each triangle lies on.
    pub triangle_object: Vec<u32>,
}

/// A point of an element's outline: a mesh vertex, or a point of another surface on edge
/// `edge` at parameter `t`.
#[derive(Clone, Copy, Debug)]
enum Outline {
    Vertex(u32),
    Foreign { position: Vec3, edge: u8, t: f32 },
}

/// Relative tolerance for "lies on the edge".
const ON_EDGE: f32 = 1e-4;

/// Vertex → elements having it as a corner, as offsets into one list.
struct Incidence {
    start: Vec<u32>,
    elements: Vec<u32>,
}

impl Incidence {
    fn new(mesh: &RadiosityMesh) -> Incidence {
        let mut start = vec![0u32; mesh.vertices.len() + 1];
        for el in &mesh.elements {
            for &v in el.corner_ids() {
                start[v as usize + 1] += 1;
            }
        }
        for i in 1..start.len() {
            start[i] += start[i - 1];
        }
        let mut fill = start.clone();
        let mut elements = vec![0u32; *start.last().expect("one more than the vertices") as usize];
        for (e, el) in mesh.elements.iter().enumerate() {
            for &v in el.corner_ids() {
                elements[fill[v as usize] as usize] = e as u32;
                fill[v as usize] += 1;
            }
        }
        Incidence { start, elements }
    }

    fn of(&self, v: u32) -> &[u32] {
        &self.elements[self.start[v as usize] as usize..self.start[v as usize + 1] as usize]
    }
}

/// Parameter of `p` along a → b, if it lies on the open segment.
fn on_segment(a: Vec3, b: Vec3, p: Vec3) -> Option<f32> {
    let d = b - a;
    let len2 = d.length_squared();
    if len2 <= 0.0 {
        return None;
    }
    let t = (p - a).dot(d) / len2;
    if t <= ON_EDGE || t >= 1.0 - ON_EDGE {
        return None;
    }
    let off = (p - a - d * t).length_squared();
    (off <= ON_EDGE * ON_EDGE * len2).then_some(t)
}

/// The neighbours of `v` in element `e`'s corner cycle.
fn cycle_neighbours(corners: &[u32], v: u32) -> Option<(u32, u32)> {
    let n = corners.len();
    let k = corners.iter().position(|&c| c == v)?;
    Some((corners[(k + n - 1) % n], corners[(k + 1) % n]))
}

/// Same-surface vertices strictly inside edge a → b, in order, by walking along collinear
/// neighbour edges from a.
fn hanging(mesh: &RadiosityMesh, inc: &Incidence, a: u32, b: u32) -> Vec<u32> {
    let (pa, pb) = (mesh.vertices[a as usize], mesh.vertices[b as usize]);
    let mut out = Vec::new();
    let (mut cur, mut t_cur) = (a, 0.0f32);
    loop {
        let mut best: Option<(f32, u32)> = None;
        for &e in inc.of(cur) {
            let Some((prev, next)) = cycle_neighbours(mesh.elements[e as usize].corner_ids(), cur) else { continue };
            for w in [prev, next] {
                if let Some(t) = on_segment(pa, pb, mesh.vertices[w as usize])
                    && t > t_cur + ON_EDGE
                    && best.is_none_or(|(bt, _)| t < bt)
                {
                    best = Some((t, w));
                }
            }
        }
        match best {
            Some((t, w)) if !out.contains(&w) => {
                out.push(w);
                cur = w;
                t_cur = t;
            }
            _ => return out,
        }
    }
}

/// True if some element has the edge b → a (the twin of a → b).
fn has_twin(mesh: &RadiosityMesh, inc: &Incidence, a: u32, b: u32) -> bool {
    inc.of(a)
        .iter()
        .any(|&e| cycle_neighbours(mesh.elements[e as usize].corner_ids(), a).is_some_and(|(prev, _)| prev == b))
}

/// A uniform grid of boundary vertices, to find another surface's vertices on an edge.
struct BoundaryGrid {
    cell: f32,
    cells: HashMap<[i32; 3], Vec<u32>>,
}

impl BoundaryGrid {
    fn key(&self, p: Vec3) -> [i32; 3] {
        (p / self.cell).floor().to_array().map(|v| v as i32)
    }

    fn near_segment(&self, a: Vec3, b: Vec3, mut f: impl FnMut(u32)) {
        let slack = Vec3::splat((b - a).length() * ON_EDGE + self.cell * 1e-3);
        let (lo, hi) = (self.key(a.min(b) - slack), self.key(a.max(b) + slack));
        let n = (0..3).map(|k| i64::from(hi[k] - lo[k] + 1)).product::<i64>();
        if n > self.cells.len() as i64 {
            // A long diagonal edge spans more cells than are filled: visit the filled ones.
            for (k, vs) in &self.cells {
                if (0..3).all(|i| (lo[i]..=hi[i]).contains(&k[i])) {
                    vs.iter().for_each(|&v| f(v));
                }
            }
            return;
        }
        for x in lo[0]..=hi[0] {
            for y in lo[1]..=hi[1] {
                for z in lo[2]..=hi[2] {
                    if let Some(vs) = self.cells.get(&[x, y, z]) {
                        vs.iter().for_each(|&v| f(v));
                    }
                }
            }
        }
    }
}

/// Builds the display mesh of `mesh` with element radiosities `values`.
#[must_use]
pub fn display_mesh(mesh: &RadiosityMesh, values: &[Color]) -> DisplayMesh {
    let inc = Incidence::new(mesh);
    // Outlines with same-surface hanging vertices; edges with neither a twin nor hanging
    // vertices are boundary candidates for the cross-surface pass.
    let mut outlines: Vec<Vec<Outline>> = Vec::with_capacity(mesh.elements.len());
    let mut boundary: Vec<(usize, u8)> = Vec::new();
    for (e, el) in mesh.elements.iter().enumerate() {
        let c = el.corner_ids();
        let mut outline = Vec::with_capacity(c.len());
        for k in 0..c.len() {
            let (a, b) = (c[k], c[(k + 1) % c.len()]);
            outline.push(Outline::Vertex(a));
            let h = hanging(mesh, &inc, a, b);
            if h.is_empty() && !has_twin(mesh, &inc, a, b) {
                boundary.push((e, k as u8));
            }
            outline.extend(h.into_iter().map(Outline::Vertex));
        }
        outlines.push(outline);
    }
    insert_foreign(mesh, &boundary, &mut outlines);
    // Vertex values from the elements whose outline holds them.
    let mut sum = vec![[0f64; 3]; mesh.vertices.len()];
    let mut weight = vec![0f64; mesh.vertices.len()];
    for (e, outline) in outlines.iter().enumerate() {
        let c = values[e].to_array();
        let a = f64::from(mesh.elements[e].area);
        for o in outline {
            if let Outline::Vertex(v) = *o {
                for k in 0..3 {
                    sum[v as usize][k] += a * f64::from(c[k]);
                }
                weight[v as usize] += a;
            }
        }
    }
    let mut out = DisplayMesh {
        positions: mesh.vertices.clone(),
        radiosity: sum
            .iter()
            .zip(&weight)
            .map(|(s, &w)| {
                if w > 0.0 { Color::new((s[0] / w) as f32, (s[1] / w) as f32, (s[2] / w) as f32) } else { Color::BLACK }
            })
            .collect(),
        triangles: Vec::with_capacity(mesh.elements.len() * 2),
        triangle_object: Vec::with_capacity(mesh.elements.len() * 2),
    };
    for (e, outline) in outlines.iter().enumerate() {
        let object = mesh.element_surface(e).object;
        triangulate(mesh, e, outline, object, &mut out);
    }
    out
}

/// Adds to the outlines the vertices of other surfaces that lie on boundary edges.
fn insert_foreign(mesh: &RadiosityMesh, boundary: &[(usize, u8)], outlines: &mut [Vec<Outline>]) {
    if boundary.is_empty() {
        return;
    }
    let edge_of = |e: usize, k: u8| {
        let c = mesh.elements[e].corner_ids();
        (c[k as usize], c[(k as usize + 1) % c.len()])
    };
    let mut total = 0.0f64;
    let mut endpoints = Vec::with_capacity(boundary.len() * 2);
    for &(e, k) in boundary {
        let (a, b) = edge_of(e, k);
        total += f64::from((mesh.vertices[b as usize] - mesh.vertices[a as usize]).length());
        endpoints.push(a);
        endpoints.push(b);
    }
    endpoints.sort_unstable();
    endpoints.dedup();
    let cell = ((total / boundary.len() as f64) as f32).max(1e-30);
    let mut grid = BoundaryGrid { cell, cells: HashMap::new() };
    for &v in &endpoints {
        let key = grid.key(mesh.vertices[v as usize]);
        grid.cells.entry(key).or_default().push(v);
    }
    for &(e, k) in boundary {
        let (a, b) = edge_of(e, k);
        let (pa, pb) = (mesh.vertices[a as usize], mesh.vertices[b as usize]);
        let surface = mesh.vertex_surface[a as usize];
        let mut found: Vec<(f32, Vec3)> = Vec::new();
        grid.near_segment(pa, pb, |w| {
            if mesh.vertex_surface[w as usize] != surface {
                let p = mesh.vertices[w as usize];
                if let Some(t) = on_segment(pa, pb, p)
                    && !found.iter().any(|&(s, _)| (s - t).abs() <= ON_EDGE)
                {
                    found.push((t, p));
                }
            }
        });
        if found.is_empty() {
            continue;
        }
        found.sort_by(|x, y| x.0.total_cmp(&y.0));
        let outline = &mut outlines[e];
        let at =
            outline.iter().position(|o| matches!(*o, Outline::Vertex(v) if v == a)).expect("edge starts at a corner");
        let points = found.into_iter().map(|(t, position)| Outline::Foreign { position, edge: k, t });
        outline.splice(at + 1..at + 1, points);
    }
}

/// Appends element `e`'s triangles.
fn triangulate(mesh: &RadiosityMesh, e: usize, outline: &[Outline], object: u32, out: &mut DisplayMesh) {
    let corners = mesh.elements[e].corner_ids();
    let push = |t: [u32; 3], out: &mut DisplayMesh| {
        out.triangles.push(t);
        out.triangle_object.push(object);
    };
    if outline.len() == 3 {
        push([corners[0], corners[1], corners[2]], out);
        return;
    }
    let ids: Vec<u32> = outline
        .iter()
        .map(|o| match *o {
            Outline::Vertex(v) => v,
            Outline::Foreign { position, edge, t } => {
                let c = corners.len();
                let (a, b) = (corners[edge as usize], corners[(edge as usize + 1) % c]);
                let value = out.radiosity[a as usize].lerp(out.radiosity[b as usize], t);
                out.positions.push(position);
                out.radiosity.push(value);
                (out.positions.len() - 1) as u32
            }
        })
        .collect();
    let is_corner = |i: usize| matches!(outline[i], Outline::Vertex(v) if corners.contains(&v));
    let m = ids.len();
    // A quad is always fanned from its centre: split along a diagonal, its shading would lean
    // one way wherever the four corners' values are not coplanar (issue 21).
    let apex = (corners.len() == 3)
        .then(|| (0..m).find(|&i| is_corner(i) && is_corner((i + 1) % m) && is_corner((i + m - 1) % m)))
        .flatten();
    match apex {
        Some(i) => {
            for j in 1..m - 1 {
                push([ids[i], ids[(i + j) % m], ids[(i + j + 1) % m]], out);
            }
        }
        None => {
            let center = mesh.elements[e].center;
            let value =
                corners.iter().map(|&v| out.radiosity[v as usize]).sum::<Color>() * (1.0 / corners.len() as f32);
            out.positions.push(center);
            out.radiosity.push(value);
            let c = (out.positions.len() - 1) as u32;
            for j in 0..m {
                push([c, ids[j], ids[(j + 1) % m]], out);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::MeshOptions;
    use crate::testutil::{quad, scene_of};
    use crate::{Solution, SolutionInfo, SolutionRenderer, Solver};
    use illum_core::{Mat4, shapes};
    use illum_lighting::Material;
    use illum_scene::{Camera, NoProgress, Projection, Renderer};

    /// No vertex of the display mesh lies inside an edge of one of its triangles.
    fn assert_no_t_junctions(d: &DisplayMesh) {
        for (t_idx, t) in d.triangles.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (d.positions[t[k] as usize], d.positions[t[(k + 1) % 3] as usize]);
                for (v, &p) in d.positions.iter().enumerate() {
                    assert!(on_segment(a, b, p).is_none(), "vertex {v} at {p} lies inside an edge of triangle {t_idx}");
                }
            }
        }
    }

    /// Renders `d` from above, looking down at the plane y = 0, and checks that every pixel is
    /// covered (the plane fills the view).
    fn assert_no_cracks(d: &DisplayMesh, scene: &illum_scene::Scene) {
        let mut scene = scene.clone();
        scene.camera = Camera {
            eye: Vec3::new(0.0, 3.0, 0.0),
            target: Vec3::ZERO,
            up: Vec3::Z,
            projection: Projection::Perspective { fov_y: 30f32.to_radians() },
            near: 0.1,
            far: 10.0,
        };
        scene.render.width = 96;
        scene.render.height = 96;
        scene.render.background = Color::new(-1.0, -1.0, -1.0);
        let info = SolutionInfo {
            solver: Solver::GaussSeidel,
            n_patches: 0,
            n_elements: 0,
            iterations: 0,
            residual: 0.0,
            converged: true,
        };
        let solution = Solution { mesh: d.clone(), info };
        let image = SolutionRenderer::new(&solution).render(&scene, &NoProgress);
        let holes = image.pixels.iter().filter(|c| c.r < 0.0).count();
        assert_eq!(holes, 0, "{holes} pixels show the background through cracks");
    }

    /// The display's interpolated radiosity (red) at the point of the plane y = 0 above (x, z).
    fn shade_at(d: &DisplayMesh, x: f32, z: f32) -> Option<f32> {
        d.triangles.iter().find_map(|t| {
            let p = t.map(|i| d.positions[i as usize]);
            let det = (p[1].x - p[0].x) * (p[2].z - p[0].z) - (p[2].x - p[0].x) * (p[1].z - p[0].z);
            let b1 = ((x - p[0].x) * (p[2].z - p[0].z) - (p[2].x - p[0].x) * (z - p[0].z)) / det;
            let b2 = ((p[1].x - p[0].x) * (z - p[0].z) - (x - p[0].x) * (p[1].z - p[0].z)) / det;
            let b0 = 1.0 - b1 - b2;
            (b0 >= -1e-6 && b1 >= -1e-6 && b2 >= -1e-6).then(|| {
                let r = t.map(|i| d.radiosity[i as usize].r);
                b0 * r[0] + b1 * r[1] + b2 * r[2]
            })
        })
    }

    /// 2 × 2 unit elements on [−1, 1]² (plane y = 0), valued so that the vertex averages are
    /// (x + 1)(z + 1): 0 but 4 on the element at x, z > 0.
    fn bilinear_plane() -> DisplayMesh {
        let scene = scene_of(vec![(shapes::plane(1), Mat4::IDENTITY, Material::default())]);
        let o = MeshOptions { patch_size: 2.0, element_size: 1.0, ..MeshOptions::default() };
        let m = RadiosityMesh::from_scene(&scene, &o).unwrap();
        assert_eq!(m.elements.len(), 4);
        let values: Vec<Color> = m
            .elements
            .iter()
            .map(|e| Color::splat(if e.center.x > 0.0 && e.center.z > 0.0 { 4.0 } else { 0.0 }))
            .collect();
        display_mesh(&m, &values)
    }

    #[test]
    fn quads_are_shaded_without_a_crease_along_a_diagonal() {
        // Every element's corner values are bilinear with a twist (corners 1, 2, 4, 2 on the
        // bright one). Split along one diagonal, the half on one side of the other diagonal came
        // out 1/12 below the bilinear mean (issue 21: the Cornell box's block faces, halves at
        // −2.8 % and +5.1 %); fanned from the centre with the corners' mean, both halves of
        // either diagonal have the bilinear means.
        let d = bilinear_plane();
        let f = |x: f32, z: f32| (x + 1.0) * (z + 1.0);
        let n = 64;
        for (x0, z0) in [(-1.0, -1.0), (0.0, -1.0), (-1.0, 0.0), (0.0, 0.0)] {
            for diagonal in [0, 1] {
                let (mut shown, mut exact, mut count) = ([0f64; 2], [0f64; 2], [0u32; 2]);
                for i in 0..n {
                    for j in 0..n {
                        let (u, v) = ((i as f32 + 0.5) / n as f32, (j as f32 + 0.5) / n as f32);
                        let side = usize::from(if diagonal == 0 { u > v } else { u + v > 1.0 });
                        let (x, z) = (x0 + u, z0 + v);
                        shown[side] += f64::from(shade_at(&d, x, z).expect("the plane is covered"));
                        exact[side] += f64::from(f(x, z));
                        count[side] += 1;
                    }
                }
                for k in 0..2 {
                    let (s, e) = (shown[k] / f64::from(count[k]), exact[k] / f64::from(count[k]));
                    assert!(
                        (s - e).abs() < 1e-3,
                        "element at ({x0}, {z0}), diagonal {diagonal}, half {k}: {s} against {e}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_point_of_another_surface_on_an_edge_leaves_the_shading_as_it_was() {
        // The bilinear plane, then with a second square beside its edge x = 1 whose corner
        // (1, 0, 0.3) lies on that edge. The inserted point takes the value interpolated along
        // the edge, and the element is fanned from its centre like every quad, so its shading
        // does not change: elements with such points no longer differ in the diagonal they were
        // split along from those without (issue 21: a ±6 % ripple one element wide under the
        // Cornell box's back-wall/ceiling edge, where the ceiling's cells meet it).
        let alone = bilinear_plane();
        let v = Vec3::new;
        let beside = quad([v(1., 0., 0.3), v(1., 0., 1.), v(2., 0., 1.), v(2., 0., 0.3)]);
        let scene = scene_of(vec![
            (shapes::plane(1), Mat4::IDENTITY, Material::default()),
            (beside, Mat4::IDENTITY, Material::default()),
        ]);
        let o = MeshOptions { patch_size: 2.0, element_size: 1.0, ..MeshOptions::default() };
        let m = RadiosityMesh::from_scene(&scene, &o).unwrap();
        let values: Vec<Color> = (0..m.elements.len())
            .map(|e| {
                let c = m.elements[e].center;
                let bright = m.element_surface(e).object == 0 && c.x > 0.0 && c.z > 0.0;
                Color::splat(if bright { 4.0 } else { 0.0 })
            })
            .collect();
        let d = display_mesh(&m, &values);
        assert!(d.positions.iter().any(|p| p.abs_diff_eq(v(1., 0., 0.3), 1e-6)));
        let n = 40;
        for i in 0..n {
            for j in 0..n {
                let (x, z) = (-1.0 + 2.0 * (i as f32 + 0.5) / n as f32, -1.0 + 2.0 * (j as f32 + 0.5) / n as f32);
                let (a, b) = (shade_at(&alone, x, z).unwrap(), shade_at(&d, x, z).unwrap());
                assert!((a - b).abs() < 1e-5, "at ({x}, {z}): {b} with the point on the edge, {a} without");
            }
        }
    }

    #[test]
    fn refined_elements_are_triangulated_around_their_t_vertices() {
        let scene = scene_of(vec![(shapes::plane(1), Mat4::IDENTITY, Material::default())]);
        let o = MeshOptions { patch_size: 2.0, element_size: 0.5, ..MeshOptions::default() };
        let mut m = RadiosityMesh::from_scene(&scene, &o).unwrap();
        // Split irregularly: one element twice, a few once, leaving coarse neighbours all round.
        let kids = m.split(5);
        m.split(kids[2]);
        m.split(10);
        m.split(0);
        let values: Vec<Color> = m.elements.iter().map(|e| Color::splat(e.center.x + 2.0)).collect();
        let d = display_mesh(&m, &values);
        assert_no_t_junctions(&d);
        let area: f32 =
            d.triangles.iter().map(|t| crate::mesh::Polygon::area_of(&t.map(|i| d.positions[i as usize]))).sum();
        assert!((area - 4.0).abs() < 1e-4, "the triangles cover the plane once: {area}");
        assert_no_cracks(&d, &scene);
    }

    #[test]
    fn surfaces_meeting_with_unequal_grids_get_each_others_vertices() {
        // Two coplanar squares of different objects side by side on x = 0, the right one in
        // two parts, so that their grids along the shared edge disagree.
        let v = Vec3::new;
        let left = quad([v(-1., 0., -1.), v(-1., 0., 1.), v(0., 0., 1.), v(0., 0., -1.)]);
        let right_a = quad([v(0., 0., -1.), v(0., 0., 0.2), v(1., 0., 0.2), v(1., 0., -1.)]);
        let right_b = quad([v(0., 0., 0.2), v(0., 0., 1.), v(1., 0., 1.), v(1., 0., 0.2)]);
        let m0 = Material::default();
        let scene =
            scene_of(vec![(left, Mat4::IDENTITY, m0), (right_a, Mat4::IDENTITY, m0), (right_b, Mat4::IDENTITY, m0)]);
        let o = MeshOptions { patch_size: 2.0, element_size: 0.5, ..MeshOptions::default() };
        let m = RadiosityMesh::from_scene(&scene, &o).unwrap();
        let values: Vec<Color> =
            (0..m.elements.len()).map(|e| Color::splat(m.element_surface(e).object as f32 + 1.0)).collect();
        let d = display_mesh(&m, &values);
        assert_no_t_junctions(&d);
        assert_no_cracks(&d, &scene);
        // The inserted points keep each side's own shading: the left side stays 1 along x = 0.
        for (t, &o) in d.triangles.iter().zip(&d.triangle_object) {
            for &i in t {
                assert_eq!(d.radiosity[i as usize].r, o as f32 + 1.0);
            }
        }
    }

    #[test]
    fn vertex_radiosity_is_the_area_weighted_average_of_the_elements_around_it() {
        // A 2 × 1 strip of unit elements with values 1 and 4; then the left one split in four
        // with values 1, 1, 2, 2 (counter-clockwise from its first corner).
        let v = Vec3::new;
        let strip = quad([v(0., 0., 0.), v(0., 0., -1.), v(2., 0., -1.), v(2., 0., 0.)]);
        let scene = scene_of(vec![(strip, Mat4::IDENTITY, Material::default())]);
        let o = MeshOptions { patch_size: 2.0, element_size: 1.0, ..MeshOptions::default() };
        let mut m = RadiosityMesh::from_scene(&scene, &o).unwrap();
        assert_eq!(m.elements.len(), 2);
        let at = |d: &DisplayMesh, p: Vec3| {
            let i = d.positions.iter().position(|q| q.abs_diff_eq(p, 1e-6)).expect("a vertex there");
            d.radiosity[i].r
        };
        let left = (0..2).find(|&e| m.elements[e].center.z > -0.5 && m.elements[e].center.x < 1.0).unwrap_or(0);
        let left = if m.elements[left].center.x < 1.0 { left } else { 1 - left };
        let mut values = vec![Color::splat(4.0); 2];
        values[left] = Color::splat(1.0);
        let d = display_mesh(&m, &values);
        // The two shared corners average 1 and 4 with equal areas; the outer ones keep theirs.
        assert_eq!(at(&d, v(1., 0., 0.)), 2.5);
        assert_eq!(at(&d, v(0., 0., 0.)), 1.0);
        assert_eq!(at(&d, v(2., 0., -1.)), 4.0);
        let kids = m.split(left);
        let mut values = vec![Color::splat(4.0); m.elements.len()];
        for (k, &c) in kids.iter().zip(&[1.0, 1.0, 2.0, 2.0]) {
            values[*k] = Color::splat(c);
        }
        let d = display_mesh(&m, &values);
        // The T-vertex at (1, 0, −0.5) lies on the right element's edge: it averages two
        // children (area ¼ each) and the right element (area 1).
        let (a, b) = (m.elements[kids[1]].center, m.elements[kids[2]].center);
        let right_kids: Vec<f32> =
            kids.iter().filter(|&&k| m.elements[k].center.x > 0.5).map(|&k| values[k].r).collect();
        assert_eq!(right_kids.len(), 2, "{a} {b}");
        let expect = (0.25 * right_kids[0] + 0.25 * right_kids[1] + 4.0) / 1.5;
        assert!((at(&d, v(1., 0., -0.5)) - expect).abs() < 1e-6);
        assert_no_t_junctions(&d);
    }
}
