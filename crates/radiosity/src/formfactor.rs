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

use illum_accel::Bvh;
use rayon::prelude::*;

use crate::error::RadiosityError;
use crate::hemicube::{Hemicube, ItemGeometry};
use crate::mesh::RadiosityMesh;
use crate::raycast::{RayCast, point_to_polygon};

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

/// The patch system's rows from every element's row: F_pq = Σ_{e ∈ p} (A_e / A_p) F_eq, the
/// area average over the patch's elements of their point-to-area form factors (Cohen et al.
/// 1986, eq. 4).
#[must_use]
pub fn patch_rows(mesh: &RadiosityMesh, rows: &[Row]) -> Vec<Row> {
    let n_p = mesh.patches.len();
    let mut elements_of = vec![Vec::new(); n_p];
    for (e, el) in mesh.elements.iter().enumerate() {
        elements_of[el.patch as usize].push(e);
    }
    (0..n_p)
        .into_par_iter()
        .map_init(
            || vec![0f32; n_p],
            |dense, p| {
                let area = mesh.patches[p].area;
                for &e in &elements_of[p] {
                    let w = mesh.elements[e].area / area;
                    for &(q, f) in &rows[e] {
                        dense[q as usize] += w * f;
                    }
                }
                let mut row = Vec::new();
                for (q, f) in dense.iter_mut().enumerate() {
                    if *f > 0.0 {
                        row.push((q as u32, *f));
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
        Ok(FormFactors { engine, patches, bvh })
    }

    /// The method.
    #[must_use]
    pub fn method(&self) -> FormFactorMethod {
        match &self.engine {
            Engine::Hemicube(cube) => FormFactorMethod::Hemicube { resolution: cube.resolution() },
            Engine::RayCast(rc) => FormFactorMethod::RayCast(*rc),
        }
    }

    /// The BVH of the patches (for other visibility queries).
    #[must_use]
    pub fn bvh(&self) -> &Bvh {
        &self.bvh
    }

    /// Element `e`'s row: F from its centre to every patch it sees.
    #[must_use]
    pub fn row(&self, mesh: &RadiosityMesh, e: usize) -> Row {
        let el = &mesh.elements[e];
        match &self.engine {
            Engine::Hemicube(cube) => {
                let mut dense = vec![0f32; mesh.patches.len()];
                cube.accumulate(el.center, el.normal, &self.patches, &mut dense);
                dense.iter().enumerate().filter(|(_, f)| **f > 0.0).map(|(p, &f)| (p as u32, f)).collect()
            }
            Engine::RayCast(rc) => {
                let mut scratch = Vec::new();
                let mut row = Vec::new();
                for (p_idx, p) in mesh.patches.iter().enumerate() {
                    let emitter = mesh.surfaces[p.surface as usize].emission.max_component() > 0.0;
                    let cells = rc.cells_for(&p.shape, el.center, emitter);
                    let f = point_to_polygon(
                        Some(&self.bvh),
                        el.center,
                        el.normal,
                        &p.shape,
                        p.normal,
                        cells,
                        rc.estimator,
                        &mut scratch,
                    );
                    if f > 0.0 {
                        row.push((p_idx as u32, f));
                    }
                }
                row
            }
        }
    }

    /// The rows of `elements`, in parallel.
    #[must_use]
    pub fn rows(&self, mesh: &RadiosityMesh, elements: &[usize], progress: &dyn illum_scene::Progress) -> Vec<Row> {
        elements
            .par_iter()
            .map(|&e| {
                let r = self.row(mesh, e);
                progress.advance(1);
                r
            })
            .collect()
    }

    /// The column of shooting patch `s`: F from every element's centre to `s`.
    #[must_use]
    pub fn column(&self, mesh: &RadiosityMesh, s: usize) -> Vec<f32> {
        let shooter = &mesh.patches[s];
        match &self.engine {
            Engine::Hemicube(cube) => {
                let items = ItemGeometry::elements(mesh);
                let mut f_se = vec![0f32; mesh.elements.len()];
                cube.accumulate(shooter.center, shooter.normal, &items, &mut f_se);
                // Reciprocity, A_s F_se = A_e F_es.
                f_se.iter().zip(&mesh.elements).map(|(&f, e)| f * shooter.area / e.area).collect()
            }
            Engine::RayCast(rc) => {
                let emitter = mesh.surfaces[shooter.surface as usize].emission.max_component() > 0.0;
                mesh.elements
                    .par_iter()
                    .map_init(Vec::new, |scratch, el| {
                        let cells = rc.cells_for(&shooter.shape, el.center, emitter);
                        point_to_polygon(
                            Some(&self.bvh),
                            el.center,
                            el.normal,
                            &shooter.shape,
                            shooter.normal,
                            cells,
                            rc.estimator,
                            scratch,
                        )
                    })
                    .collect()
            }
        }
    }
}
