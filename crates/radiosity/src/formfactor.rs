//! Form factors between the mesh's elements and its patches, by the hemicube or by ray casting:
//! a *row* is one element gathering from every patch (F_ep for all p, what the full-matrix
//! solvers and refinement need), a *column* is every element receiving from one shooting patch
//! (F_es for all e, what progressive refinement needs).
//!
//! The hemicube computes a row with one hemicube at the element's centre over the patches as
//! items (Cohen et al. 1986), and a column with one hemicube at the shooter's centre over the
//! elements as items, turned around by reciprocity F_es = F_se A_s / A_e (Cohen et al. 1988).
//! Ray casting computes each entry from the element's centre to the patch
//! ([`crate::raycast::point_to_polygon`]), with shadow rays through a BVH of the patches.
//!
//! Most pairs of patches cannot occlude each other's view at all (any two walls of a room), and
//! their rays are wasted. A simplified shaft culling (Haines and Wallace 1991, "Shaft Culling
//! for Efficient Ray-Traced Radiosity") finds them once per mesh: a surface can block a segment
//! between patches q and p only if its bounding box meets the box around q and p (which holds
//! every such segment) and, when it is planar, if its plane separates some point of q from some
//! point of p (a half-space is convex). A pair with no such surface is *clear*: its elements
//! take the unoccluded form factor, with no rays and, for the exact polygon estimator, no cells.

use std::sync::atomic::{AtomicBool, Ordering};

use illum_accel::Bvh;
use illum_core::Vec3;
use illum_core::mesh::Bounds;
use rayon::prelude::*;

use crate::error::RadiosityError;
use crate::hemicube::{Hemicube, ItemGeometry};
use crate::mesh::{Polygon, RadiosityMesh};
use crate::raycast::{PointToArea, RayCast, point_to_polygon};

/// How form factors are computed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FormFactorMethod {
    /// Cohen and Greenberg's hemicube with `resolution` cells along the top face (even).
    Hemicube {
        /// Cells along the top face's side.
        resolution: u32,
    },
    /// Ray-cast point-to-area form factors (Wallace et al. 1989) through the BVH.
    RayCast(RayCast),
}

impl Default for FormFactorMethod {
    fn default() -> FormFactorMethod {
        FormFactorMethod::RayCast(RayCast::POLYGON)
    }
}

/// A sparse row: (patch, F) for the patches with F > 0, by increasing patch.
pub type Row = Vec<(u32, f32)>;

/// The patch system's rows from every element's row: F_pq = Σ_{e ∈ p} w_e F_eq / Σ_{e ∈ p} w_e,
/// an average over the patch's elements of their point-to-area form factors (Cohen et al.
/// 1986, eq. 4), weighted by w_e = A_e s_e, the element's area times its *openness*
/// s_e = Σ_q F_eq, the share of its hemisphere that sees any surface.
///
/// With plain area weights (s_e = 1) a patch that is partly hidden, such as a floor patch under
/// a block, averages its hidden elements' darkness into the radiosity that its visible part
/// then radiates with, and is also averaged into seeing less: its power to the room is
/// counted short twice, and the room comes out too dark (by 2-3 % on the Cornell box at the
/// default patch size). By reciprocity, a hidden element is one that sees nothing, s_e = 0;
/// weighting by s_e leaves it out, and the patch radiates at the radiosity of its open part.
/// In a closed scene every s_e is 1 and this is the area average. A patch none of whose
/// elements sees anything keeps the area average.
#[must_use]
pub fn patch_rows(mesh: &RadiosityMesh, rows: &[Row]) -> Vec<Row> {
    let n_p = mesh.patches.len();
    let elements_of = mesh.elements_by_patch();
    (0..n_p)
        .into_par_iter()
        .map_init(
            || vec![0f64; n_p],
            |dense, p| {
                let openness = |e: usize| rows[e].iter().map(|&(_, f)| f64::from(f)).sum::<f64>();
                let mut weights: Vec<f64> =
                    elements_of[p].iter().map(|&e| f64::from(mesh.elements[e].area) * openness(e)).collect();
                if weights.iter().sum::<f64>() <= 0.0 {
                    weights = elements_of[p].iter().map(|&e| f64::from(mesh.elements[e].area)).collect();
                }
                let total: f64 = weights.iter().sum();
                for (&e, &w) in elements_of[p].iter().zip(&weights) {
                    for &(q, f) in &rows[e] {
                        dense[q as usize] += w / total * f64::from(f);
                    }
                }
                let mut row = Vec::new();
                for (q, f) in dense.iter_mut().enumerate() {
                    if *f > 0.0 {
                        row.push((q as u32, *f as f32));
                        *f = 0.0;
                    }
                }
                row
            },
        )
        .collect()
}

/// What computing form factors needs, built once per mesh of patches.
#[derive(Debug)]
pub struct FormFactors {
    engine: Engine,
    patches: ItemGeometry,
    bvh: Bvh,
    /// Pairs of patches that nothing can occlude, a bit per (q, p): bit q·P + p. Empty when
    /// the test would cost too much (or for the hemicube).
    clear: Vec<u64>,
}

/// How many form factors a worker computes between two looks at the stop flag.
const STOP_CHECK_PATCHES: usize = 256;

/// The most (patch pairs × surfaces) the shaft test is run for (about a second).
const MAX_SHAFT_TESTS: u64 = 400_000_000;

/// A surface as an occluder: its bounding box, and its plane if it is planar.
struct Occluder {
    bounds: Bounds,
    plane: Option<(Vec3, f32)>,
}

/// The bit set of clear patch pairs (see the module documentation).
fn clear_pairs(mesh: &RadiosityMesh) -> Vec<u64> {
    let n_p = mesh.patches.len();
    let n_s = mesh.surfaces.len();
    if (n_p as u64).pow(2) * n_s as u64 > MAX_SHAFT_TESTS {
        return Vec::new();
    }
    let bounds_of = |p: &crate::mesh::Patch| p.shape.corners().iter().fold(Bounds::EMPTY, |b, &c| b.with_point(c));
    let scene = mesh.patches.iter().fold(Bounds::EMPTY, |b, p| b.union(bounds_of(p)));
    let eps = 1e-5 * (scene.max - scene.min).length().max(1e-30);
    let mut occluders: Vec<Occluder> = (0..n_s).map(|_| Occluder { bounds: Bounds::EMPTY, plane: None }).collect();
    let mut first_normal: Vec<Option<(Vec3, Vec3)>> = vec![None; n_s];
    let mut planar = vec![true; n_s];
    for p in &mesh.patches {
        let s = p.surface as usize;
        occluders[s].bounds = occluders[s].bounds.union(bounds_of(p));
        match first_normal[s] {
            None => first_normal[s] = Some((p.normal, p.center)),
            Some((n, o)) => {
                if n.dot(p.normal) < 1.0 - 1e-6 || p.shape.corners().iter().any(|&c| n.dot(c - o).abs() > eps) {
                    planar[s] = false;
                }
            }
        }
    }
    for (s, occ) in occluders.iter_mut().enumerate() {
        if let (true, Some((n, o))) = (planar[s], first_normal[s]) {
            occ.plane = Some((n, n.dot(o)));
        }
    }
    // Each patch's side of each planar occluder: bit 0 "some corner in front", bit 1 "some
    // corner behind" (beyond eps).
    let sides: Vec<Vec<u8>> = mesh
        .patches
        .par_iter()
        .map(|p| {
            occluders
                .iter()
                .map(|o| match o.plane {
                    Some((n, d)) => p.shape.corners().iter().fold(0u8, |acc, &c| {
                        let h = n.dot(c) - d;
                        acc | u8::from(h > eps) | (u8::from(h < -eps) << 1)
                    }),
                    None => 3,
                })
                .collect()
        })
        .collect();
    let boxes: Vec<Bounds> = mesh.patches.iter().map(bounds_of).collect();
    let words_per_row = n_p.div_ceil(64);
    let rows: Vec<Vec<u64>> = (0..n_p)
        .into_par_iter()
        .map(|q| {
            let mut row = vec![0u64; words_per_row];
            for p in 0..n_p {
                let shaft = boxes[q].union(boxes[p]);
                let blocked = occluders.iter().enumerate().any(|(s, o)| {
                    let overlaps =
                        (0..3).all(|k| o.bounds.min[k] <= shaft.max[k] + eps && o.bounds.max[k] >= shaft.min[k] - eps);
                    // Separated unless both lie wholly on one side.
                    let (a, b) = (sides[q][s], sides[p][s]);
                    overlaps && (a | b) == 3
                });
                if !blocked {
                    row[p / 64] |= 1 << (p % 64);
                }
            }
            row
        })
        .collect();
    let mut bits = Vec::with_capacity(n_p * words_per_row);
    for r in rows {
        bits.extend(r);
    }
    bits
}

#[derive(Debug)]
enum Engine {
    Hemicube(Hemicube),
    RayCast(RayCast),
}

impl FormFactors {
    /// Prepares `method` for `mesh`'s patches (they do not change under refinement, so neither
    /// does this).
    ///
    /// # Errors
    /// A bad hemicube resolution or ray-casting option.
    pub fn new(mesh: &RadiosityMesh, method: FormFactorMethod) -> Result<FormFactors, RadiosityError> {
        let engine = match method {
            FormFactorMethod::Hemicube { resolution } => Engine::Hemicube(Hemicube::new(resolution)?),
            FormFactorMethod::RayCast(rc) => {
                rc.check()?;
                Engine::RayCast(rc)
            }
        };
        let patches = ItemGeometry::patches(mesh);
        let bvh = Bvh::from_triangles(&patches.positions, &patches.triangles);
        let clear = if matches!(engine, Engine::RayCast(_)) { clear_pairs(mesh) } else { Vec::new() };
        Ok(FormFactors { engine, patches, bvh, clear })
    }

    /// The method.
    #[must_use]
    pub fn method(&self) -> FormFactorMethod {
        match &self.engine {
            Engine::Hemicube(cube) => FormFactorMethod::Hemicube { resolution: cube.resolution() },
            Engine::RayCast(rc) => FormFactorMethod::RayCast(*rc),
        }
    }

    /// True when nothing can occlude a segment from patch `q` to patch `p`.
    #[must_use]
    pub fn is_clear(&self, n_patches: usize, q: usize, p: usize) -> bool {
        let words_per_row = n_patches.div_ceil(64);
        self.clear.get(q * words_per_row + p / 64).is_some_and(|w| w >> (p % 64) & 1 == 1)
    }

    /// The share of patch pairs found clear (0 for the hemicube or when not tested).
    #[must_use]
    pub fn clear_share(&self, n_patches: usize) -> f64 {
        let ones: u64 = self.clear.iter().map(|w| u64::from(w.count_ones())).sum();
        ones as f64 / (n_patches as f64).powi(2).max(1.0)
    }

    /// Element `e`'s form factor to patch `p_idx` by ray casting.
    fn ray_cast(&self, mesh: &RadiosityMesh, rc: &RayCast, e: usize, p_idx: usize, scratch: &mut Vec<Polygon>) -> f32 {
        let (el, p) = (&mesh.elements[e], &mesh.patches[p_idx]);
        let clear = self.is_clear(mesh.patches.len(), el.patch as usize, p_idx);
        let bvh = (!clear).then_some(&self.bvh);
        let cells = if clear && rc.estimator == PointToArea::Polygon {
            1
        } else {
            let emitter = mesh.surfaces[p.surface as usize].emission.max_component() > 0.0;
            rc.cells_for(p.center, p.radius, el.center, emitter)
        };
        point_to_polygon(bvh, el.center, el.normal, &p.shape, p.normal, cells, rc.estimator, scratch)
    }

    /// Element `e`'s form factors to each of `targets`, elements of patch `q`, by ray casting
    /// (the near-field links of [`mod@crate::solve`]); `None` for the hemicube, whose item buffer
    /// holds patches.
    #[must_use]
    pub fn element_links(&self, mesh: &RadiosityMesh, e: usize, q: usize, targets: &[usize]) -> Option<Vec<f32>> {
        let Engine::RayCast(rc) = &self.engine else { return None };
        let el = &mesh.elements[e];
        let clear = self.is_clear(mesh.patches.len(), el.patch as usize, q);
        let bvh = (!clear).then_some(&self.bvh);
        let mut scratch = Vec::new();
        Some(
            targets
                .iter()
                .map(|&t| {
                    let target = &mesh.elements[t];
                    let shape = mesh.element_polygon(t);
                    let cells = if clear && rc.estimator == PointToArea::Polygon {
                        1
                    } else {
                        rc.cells_for(target.center, shape.radius(), el.center, false)
                    };
                    point_to_polygon(
                        bvh,
                        el.center,
                        el.normal,
                        &shape,
                        target.normal,
                        cells,
                        rc.estimator,
                        &mut scratch,
                    )
                })
                .collect(),
        )
    }

    /// The BVH of the patches (for other visibility queries).
    #[must_use]
    pub fn bvh(&self) -> &Bvh {
        &self.bvh
    }

    /// Element `e`'s row: F from its centre to every patch it sees.
    #[must_use]
    pub fn row(&self, mesh: &RadiosityMesh, e: usize) -> Row {
        self.row_until(mesh, e, &AtomicBool::new(false)).expect("never stopped")
    }

    /// [`FormFactors::row`], given up (`None`) once `stop` is raised: it is looked at every
    /// [`STOP_CHECK_PATCHES`] patches, so that even a row over a huge mesh ends promptly.
    fn row_until(&self, mesh: &RadiosityMesh, e: usize, stop: &AtomicBool) -> Option<Row> {
        let el = &mesh.elements[e];
        match &self.engine {
            Engine::Hemicube(cube) => {
                let mut dense = vec![0f32; mesh.patches.len()];
                cube.accumulate(el.center, el.normal, &self.patches, &mut dense);
                Some(dense.iter().enumerate().filter(|(_, f)| **f > 0.0).map(|(p, &f)| (p as u32, f)).collect())
            }
            Engine::RayCast(rc) => {
                let mut scratch = Vec::new();
                let mut row = Vec::new();
                for p_idx in 0..mesh.patches.len() {
                    if p_idx % STOP_CHECK_PATCHES == 0 && stop.load(Ordering::Relaxed) {
                        return None;
                    }
                    let f = self.ray_cast(mesh, rc, e, p_idx, &mut scratch);
                    if f > 0.0 {
                        row.push((p_idx as u32, f));
                    }
                }
                Some(row)
            }
        }
    }

    /// The rows of `elements`, in parallel.
    #[must_use]
    pub fn rows(&self, mesh: &RadiosityMesh, elements: &[usize], progress: &dyn illum_scene::Progress) -> Vec<Row> {
        self.rows_until(mesh, elements, progress, &AtomicBool::new(false)).expect("never stopped")
    }

    /// [`FormFactors::rows`], or `None` as soon as `stop` is raised (each worker looks at it
    /// before every row and within rows, so that an interrupt ends the form factors within a
    /// fraction of a second, whatever the mesh: issue 28).
    #[must_use]
    pub fn rows_until(
        &self,
        mesh: &RadiosityMesh,
        elements: &[usize],
        progress: &dyn illum_scene::Progress,
        stop: &AtomicBool,
    ) -> Option<Vec<Row>> {
        elements
            .par_iter()
            .map(|&e| {
                if stop.load(Ordering::Relaxed) {
                    return None;
                }
                let r = self.row_until(mesh, e, stop);
                progress.advance(1);
                r
            })
            .collect()
    }

    /// The column of shooting patch `s`: F from every element's centre to `s`.
    #[must_use]
    pub fn column(&self, mesh: &RadiosityMesh, s: usize) -> Vec<f32> {
        self.column_until(mesh, s, &AtomicBool::new(false)).expect("never stopped")
    }

    /// [`FormFactors::column`], or `None` as soon as `stop` is raised.
    #[must_use]
    pub fn column_until(&self, mesh: &RadiosityMesh, s: usize, stop: &AtomicBool) -> Option<Vec<f32>> {
        let shooter = &mesh.patches[s];
        match &self.engine {
            Engine::Hemicube(cube) => {
                let items = ItemGeometry::elements(mesh);
                let mut f_se = vec![0f32; mesh.elements.len()];
                cube.accumulate(shooter.center, shooter.normal, &items, &mut f_se);
                // Reciprocity, A_s F_se = A_e F_es.
                Some(f_se.iter().zip(&mesh.elements).map(|(&f, e)| f * shooter.area / e.area).collect())
            }
            Engine::RayCast(rc) => (0..mesh.elements.len())
                .into_par_iter()
                .map_init(Vec::new, |scratch, e| {
                    if e % STOP_CHECK_PATCHES == 0 && stop.load(Ordering::Relaxed) {
                        return None;
                    }
                    Some(self.ray_cast(mesh, rc, e, s, scratch))
                })
                .collect(),
        }
    }
}
