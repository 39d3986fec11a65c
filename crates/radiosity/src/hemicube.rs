//! The hemicube (Cohen and Greenberg 1985, "The Hemi-Cube: A Radiosity Solution for Complex
//! Environments"): the form factors from a differential area to every item of a scene at once,
//! by rendering item ids into the five faces of a half cube with illum's rasterizer.
//!
//! The cube has half-width 1 around the point, its top face in the tangent plane's normal
//! direction. A cell of area ΔA at (x, y) on the top face (z = 1) sees a solid angle whose
//! projected part, the delta form factor, is ΔF = ΔA / (π (x² + y² + 1)²); a cell at (x, z) on a
//! side face (y = 1, z ≥ 0 towards the normal) has ΔF = z ΔA / (π (x² + z² + 1)²) (Cohen and
//! Greenberg 1985, eqs. 9–10). The delta form factors of the discrete cube sum to 1 − O(1/res²);
//! they are scaled to sum to exactly 1, so that a closed environment's rows do too.
//!
//! Each face is one `illum_raster::pipeline::draw_triangles` call (GL fill rules, z-buffer),
//! whose shader writes `item + 1` into the red channel of the visible fragment (exact in f32 for
//! up to 2²⁴ items), −1 for a back face (an occluder that gives nothing: surfaces emit and
//! reflect from their front only), and leaves 0 where nothing is seen.

use illum_core::transforms::{frustum, look_at};
use illum_core::{Color, Vec3, Vec4};
use illum_raster::Framebuffer;
use illum_raster::pipeline::{Batch, DrawState, Shader, draw_triangles};

use crate::error::RadiosityError;
use crate::mesh::{Polygon, RadiosityMesh};

/// The largest hemicube resolution accepted (cells along the top face's side).
pub const MAX_HEMICUBE_RESOLUTION: u32 = 4096;

/// Triangles labelled with the item (patch or element) they belong to, in world space, as the
/// hemicube draws them.
#[derive(Clone, Debug)]
pub struct ItemGeometry {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Triangles, counter-clockwise from the front.
    pub triangles: Vec<[u32; 3]>,
    /// The item of each triangle.
    pub item_of_triangle: Vec<u32>,
    /// Number of items (ids are below this).
    pub n_items: usize,
    /// Distance to the near plane (a small fraction of the geometry's size).
    pub near: f32,
    /// Distance to the far plane (beyond the whole geometry from any point inside it).
    pub far: f32,
}

impl ItemGeometry {
    /// Items are the polygons given, in order.
    #[must_use]
    pub fn from_polygons(polygons: impl IntoIterator<Item = Polygon>) -> ItemGeometry {
        let mut g = ItemGeometry {
            positions: Vec::new(),
            triangles: Vec::new(),
            item_of_triangle: Vec::new(),
            n_items: 0,
            near: 1e-4,
            far: 1.0,
        };
        for (item, poly) in polygons.into_iter().enumerate() {
            let base = g.positions.len() as u32;
            g.positions.extend_from_slice(poly.corners());
            g.triangles.push([base, base + 1, base + 2]);
            g.item_of_triangle.push(item as u32);
            if poly.corners().len() == 4 {
                g.triangles.push([base, base + 2, base + 3]);
                g.item_of_triangle.push(item as u32);
            }
            g.n_items = item + 1;
        }
        let b = g.positions.iter().fold(illum_core::mesh::Bounds::EMPTY, |b, &p| b.with_point(p));
        let diagonal = if b.is_empty() { 1.0 } else { (b.max - b.min).length().max(1e-6) };
        // Depth is f32 window z: near/far = 10⁻⁴·d/2d keeps the depth step at the far plane
        // near 10⁻⁴ of the scene, and clips only geometry within 10⁻⁴ of the centre.
        g.near = 1e-4 * diagonal;
        g.far = 2.0 * diagonal;
        g
    }

    /// The patches of `mesh` as items.
    #[must_use]
    pub fn patches(mesh: &RadiosityMesh) -> ItemGeometry {
        ItemGeometry::from_polygons(mesh.patches.iter().map(|p| p.shape))
    }

    /// The elements of `mesh` as items.
    #[must_use]
    pub fn elements(mesh: &RadiosityMesh) -> ItemGeometry {
        ItemGeometry::from_polygons((0..mesh.elements.len()).map(|e| mesh.element_polygon(e)))
    }
}

/// A hemicube of a given resolution with its delta form factors.
#[derive(Clone, Debug)]
pub struct Hemicube {
    resolution: u32,
    /// Delta form factors of the top face, res × res, row-major from the bottom left.
    top: Vec<f32>,
    /// Of a side face, res × res/2, row 0 at the tangent plane.
    side: Vec<f32>,
}

struct ItemShader<'a> {
    item_of_triangle: &'a [u32],
}

impl Shader for ItemShader<'_> {
    fn shade(&self, tri_idx: u32, front_facing: bool, _varyings: &[f32]) -> Color {
        if front_facing {
            Color::new(self.item_of_triangle[tri_idx as usize] as f32 + 1.0, 0.0, 0.0)
        } else {
            Color::new(-1.0, 0.0, 0.0)
        }
    }
}

impl Hemicube {
    /// A hemicube with `resolution` cells along the top face's side (even, 2 ..=
    /// [`MAX_HEMICUBE_RESOLUTION`]); each side face has resolution × resolution/2 cells.
    ///
    /// # Errors
    /// [`RadiosityError::BadOption`] for an odd or out-of-range resolution.
    pub fn new(resolution: u32) -> Result<Hemicube, RadiosityError> {
        if !(2..=MAX_HEMICUBE_RESOLUTION).contains(&resolution) || !resolution.is_multiple_of(2) {
            return Err(RadiosityError::BadOption {
                name: "hemicube_resolution",
                value: resolution.to_string(),
                expected: "an even number of cells in 2..=4096",
            });
        }
        let r = resolution as usize;
        let cell = 2.0 / resolution as f64;
        let d_area = cell * cell;
        let coord = |i: usize| -1.0 + (i as f64 + 0.5) * cell;
        let mut top = Vec::with_capacity(r * r);
        for j in 0..r {
            for i in 0..r {
                let (x, y) = (coord(i), coord(j));
                top.push(d_area / (std::f64::consts::PI * (x * x + y * y + 1.0).powi(2)));
            }
        }
        let mut side = Vec::with_capacity(r * r / 2);
        for j in 0..r / 2 {
            for i in 0..r {
                let (x, z) = (coord(i), (j as f64 + 0.5) * cell);
                side.push(z * d_area / (std::f64::consts::PI * (x * x + z * z + 1.0).powi(2)));
            }
        }
        let total: f64 = top.iter().sum::<f64>() + 4.0 * side.iter().sum::<f64>();
        Ok(Hemicube {
            resolution,
            top: top.iter().map(|&v| (v / total) as f32).collect(),
            side: side.iter().map(|&v| (v / total) as f32).collect(),
        })
    }

    /// Cells along the top face's side.
    #[must_use]
    pub fn resolution(&self) -> u32 {
        self.resolution
    }

    /// Adds to `out[item]` the form factor from the differential area at `p` with unit normal
    /// `n` to each item of `geometry` whose front it sees (`out.len() ≥ geometry.n_items`).
    pub fn accumulate(&self, p: Vec3, n: Vec3, geometry: &ItemGeometry, out: &mut [f32]) {
        debug_assert!(out.len() >= geometry.n_items);
        let n = n.normalize();
        let (u, v) = n.any_orthonormal_pair();
        let r = self.resolution;
        let near = geometry.near;
        let shader = ItemShader { item_of_triangle: &geometry.item_of_triangle };
        let mut clip = vec![Vec4::ZERO; geometry.positions.len()];
        // The top face looks along n; each side face looks along ±u or ±v with n up and shows
        // only its upper half (the frustum's bottom is the tangent plane).
        let faces = [(n, u, true), (u, n, false), (-u, n, false), (v, n, false), (-v, n, false)];
        for (dir, up, is_top) in faces {
            let (height, bottom, deltas) = if is_top { (r, -near, &self.top) } else { (r / 2, 0.0, &self.side) };
            let clip_from_world = frustum(-near, near, bottom, near, near, geometry.far) * look_at(p, p + dir, up);
            for (c, &q) in clip.iter_mut().zip(&geometry.positions) {
                *c = clip_from_world * q.extend(1.0);
            }
            let mut fb = Framebuffer::new(r, height, Color::BLACK);
            let state = DrawState::new(r, height);
            let batch = Batch { clip: &clip, varyings: &[], stride: 0, triangles: &geometry.triangles };
            draw_triangles(&mut fb, &state, &batch, &shader);
            for (c, &df) in fb.color.iter().zip(deltas) {
                if c.r > 0.0 {
                    out[c.r as usize - 1] += df;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delta_form_factors_sum_to_one_and_weigh_the_zenith_most() {
        let h = Hemicube::new(32).unwrap();
        let sum: f64 =
            h.top.iter().map(|&v| f64::from(v)).sum::<f64>() + 4.0 * h.side.iter().map(|&v| f64::from(v)).sum::<f64>();
        assert!((sum - 1.0).abs() < 1e-5, "{sum}");
        // Unnormalised, the top face alone holds the form factor of a square of half-width 1 at
        // height 1 seen from its axis: 4·(1/2π)·(2 atan(1/√2)/√2) = 0.5541 (rectangle formula,
        // Howell's catalogue C-11); the normalised value is within 1 % of it.
        let top: f32 = h.top.iter().sum();
        assert!((top - 0.5541).abs() < 0.006, "{top}");
        let max = h.top.iter().copied().fold(0.0, f32::max);
        assert!(h.side.iter().all(|&s| s < max));
        assert!(Hemicube::new(31).is_err() && Hemicube::new(0).is_err() && Hemicube::new(8192).is_err());
    }

    #[test]
    fn an_enclosing_cube_is_seen_whole_from_its_centre() {
        // The inside of the cube −1..1, each face an item, seen from its centre: each face but
        // the one behind gets its share; the sum is 1.
        let faces = |s: f32| {
            let c = |x: f32, y: f32, z: f32| Vec3::new(x, y, z) * s;
            vec![
                // Faces wound to face the centre.
                Polygon::Quad([c(-1., -1., 1.), c(1., -1., 1.), c(1., 1., 1.), c(-1., 1., 1.)]).flip(),
                Polygon::Quad([c(-1., -1., -1.), c(1., -1., -1.), c(1., 1., -1.), c(-1., 1., -1.)]),
                Polygon::Quad([c(1., -1., -1.), c(1., 1., -1.), c(1., 1., 1.), c(1., -1., 1.)]).flip(),
                Polygon::Quad([c(-1., -1., -1.), c(-1., 1., -1.), c(-1., 1., 1.), c(-1., -1., 1.)]),
                Polygon::Quad([c(-1., 1., -1.), c(1., 1., -1.), c(1., 1., 1.), c(-1., 1., 1.)]),
                Polygon::Quad([c(-1., -1., -1.), c(1., -1., -1.), c(1., -1., 1.), c(-1., -1., 1.)]).flip(),
            ]
        };
        let g = ItemGeometry::from_polygons(faces(1.0));
        for (i, p) in faces(1.0).iter().enumerate() {
            assert!(p.normal().dot(-p.center()) > 0.0, "face {i} faces the centre");
        }
        let h = Hemicube::new(64).unwrap();
        let mut out = vec![0.0; 6];
        h.accumulate(Vec3::ZERO, Vec3::Z, &g, &mut out);
        let sum: f32 = out.iter().sum();
        assert!((sum - 1.0).abs() < 1e-5, "{out:?}");
        // The face ahead (z = 1) is the top face: 0.5541 before normalisation.
        assert!((out[0] - 0.5541).abs() < 0.006, "{out:?}");
        assert_eq!(out[1], 0.0, "the face behind is not in the hemisphere");
        for &side in &out[2..] {
            assert!((side - (1.0 - out[0]) / 4.0).abs() < 1e-4, "{out:?}");
        }
    }
}
