//! Adaptive subdivision of elements where radiosity changes fast (Cohen, Greenberg, Immel and
//! Brock 1986, §4): after a solution, an element whose radiosity differs from the average at
//! one of its corners by more than a threshold is split in four, and only the new elements'
//! form factors are computed. They gather from the patch radiosities already solved, which
//! substructuring leaves unchanged (the patch system does not see the split).
//!
//! The test compares each element's B_e with the area-weighted average B_v of the elements
//! around each of its corners (the value the display interpolates there), in the largest
//! channel, against `threshold` times the area-weighted mean reflected radiosity
//! |B − E| of the scene; emitters are not split (they are uniform). So the test picks out shadow
//! boundaries and the lit edges next to them, not the smooth gradients of a wall.

use std::sync::atomic::{AtomicBool, Ordering};

use illum_core::Color;
use illum_scene::Progress;

use crate::error::RadiosityError;
use crate::formfactor::FormFactors;
use crate::mesh::{MAX_ELEMENTS, RadiosityMesh};
use crate::solve::{ElementSolution, gather, near_field as near_field_gather};

/// When and how far to refine.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefineOptions {
    /// Split where |B_v − B_e| exceeds this times the mean reflected radiosity (> 0).
    pub threshold: f32,
    /// At most this many rounds of splitting (each element is split at most this often).
    pub max_levels: u8,
    /// Stop splitting before the mesh would hold more elements than this.
    pub max_elements: usize,
}

impl Default for RefineOptions {
    fn default() -> RefineOptions {
        RefineOptions { threshold: 0.5, max_levels: 2, max_elements: MAX_ELEMENTS }
    }
}

impl RefineOptions {
    pub(crate) fn check(&self) -> Result<(), RadiosityError> {
        if !(self.threshold.is_finite() && self.threshold > 0.0) {
            return Err(RadiosityError::BadOption {
                name: "refine_threshold",
                value: self.threshold.to_string(),
                expected: "a finite number > 0",
            });
        }
        Ok(())
    }
}

/// Per-vertex area-weighted averages of element values over the elements having the vertex as a
/// corner.
pub(crate) fn corner_averages(mesh: &RadiosityMesh, values: &[Color]) -> Vec<Color> {
    let mut sum = vec![[0f64; 3]; mesh.vertices.len()];
    let mut weight = vec![0f64; mesh.vertices.len()];
    for (e, el) in mesh.elements.iter().enumerate() {
        let c = values[e].to_array();
        let a = f64::from(el.area);
        for &v in el.corner_ids() {
            let s = &mut sum[v as usize];
            for k in 0..3 {
                s[k] += a * f64::from(c[k]);
            }
            weight[v as usize] += a;
        }
    }
    sum.iter()
        .zip(&weight)
        .map(
            |(s, &w)| {
                if w > 0.0 { Color::new((s[0] / w) as f32, (s[1] / w) as f32, (s[2] / w) as f32) } else { Color::BLACK }
            },
        )
        .collect()
}

/// Refines `mesh` and extends `solution` to the new elements (with the near-field gather of
/// [`mod@crate::solve`] if `near_field`); returns how many elements were split.
pub fn refine(
    mesh: &mut RadiosityMesh,
    ff: &FormFactors,
    solution: &mut ElementSolution,
    options: &RefineOptions,
    near_field: bool,
    progress: &dyn Progress,
) -> usize {
    refine_until(mesh, ff, solution, options, near_field, progress, &AtomicBool::new(false))
}

/// [`refine`], stopping promptly once `stop` is raised: no further level is started, and the
/// children of a level being computed keep their parent's radiosity (so the solution stays
/// whole, as refined as it got).
pub fn refine_until(
    mesh: &mut RadiosityMesh,
    ff: &FormFactors,
    solution: &mut ElementSolution,
    options: &RefineOptions,
    near_field: bool,
    progress: &dyn Progress,
    stop: &AtomicBool,
) -> usize {
    let mut n_split = 0;
    for level in 0..options.max_levels {
        if stop.load(Ordering::Relaxed) {
            break;
        }
        let values = &solution.element_radiosity;
        let at_vertex = corner_averages(mesh, values);
        let (mut reflected, mut area) = (0f64, 0f64);
        for (e, el) in mesh.elements.iter().enumerate() {
            let s = mesh.element_surface(e);
            if s.emission.max_component() <= 0.0 {
                reflected += f64::from(el.area) * f64::from((values[e] + s.emission * -1.0).mean().abs());
                area += f64::from(el.area);
            }
        }
        if area <= 0.0 || reflected <= 0.0 {
            break;
        }
        let limit = options.threshold * (reflected / area) as f32;
        let candidates: Vec<usize> = (0..mesh.elements.len())
            .filter(|&e| {
                let el = &mesh.elements[e];
                el.level <= level
                    && mesh.element_surface(e).emission.max_component() <= 0.0
                    && el.corner_ids().iter().any(|&v| {
                        let d = at_vertex[v as usize] + values[e] * -1.0;
                        d.r.abs().max(d.g.abs()).max(d.b.abs()) > limit
                    })
            })
            .collect();
        let room = options.max_elements.min(MAX_ELEMENTS).saturating_sub(mesh.elements.len()) / 3;
        let candidates = &candidates[..candidates.len().min(room)];
        if candidates.is_empty() {
            break;
        }
        let mut children = Vec::with_capacity(candidates.len() * 4);
        let mut parent_value = Vec::with_capacity(candidates.len() * 4);
        for &e in candidates {
            children.extend(mesh.split(e));
            parent_value.extend([solution.element_radiosity[e]; 4]);
        }
        n_split += candidates.len();
        progress.start(children.len() as u64, "refined element rows");
        solution.element_radiosity.resize(mesh.elements.len(), Color::BLACK);
        let Some(rows) = ff.rows_until(mesh, &children, progress, stop) else {
            for (&e, &v) in children.iter().zip(&parent_value) {
                solution.element_radiosity[e] = v;
            }
            break;
        };
        solution.form_factors += (children.len() * mesh.patches.len()) as u64;
        for (&e, row) in children.iter().zip(&rows) {
            solution.element_radiosity[e] = gather(mesh, e, row, &solution.patch_radiosity);
        }
        if near_field {
            let values = near_field_gather(
                mesh,
                ff,
                &children,
                &rows,
                &solution.element_radiosity,
                &solution.patch_radiosity,
                stop,
            );
            for (&e, v) in children.iter().zip(values) {
                solution.element_radiosity[e] = v;
            }
        }
    }
    n_split
}
