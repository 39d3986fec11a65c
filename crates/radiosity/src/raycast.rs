//! Ray-cast form factors from a point to an area (Wallace, Elmquist and Haines 1989, "A Ray
//! Tracing Algorithm for Progressive Radiosity"), with visibility from shadow rays through
//! illum-accel's BVH.
//!
//! The source polygon is cut into s × s cells (more where it is large for its distance); each
//! cell's unoccluded form factor from the differential area dA at x is weighted by the
//! visibility of the cell's centre from x, one shadow ray per cell:
//! F(dA → A) ≈ Σ_k V(x, y_k) ΔF_k. The cell's ΔF comes from one of two estimators:
//!
//! - [`PointToArea::Disc`], Wallace et al.'s: the cell as a disc of the same area ΔA facing
//!   along the line, ΔF = ΔA cos θ_x cos θ_y / (π r² + ΔA), exact for a coaxial disc and
//!   bounded as r → 0;
//! - [`PointToArea::Polygon`], the exact unoccluded form factor of the cell by Lambert's contour
//!   integral, F = −(1/2π) Σ_i γ_i n·(R_i × R_{i+1})/|R_i × R_{i+1}|, where R_i runs from x to
//!   the cell's corners (counter-clockwise seen from its front) and γ_i is the angle between
//!   R_i and R_{i+1} (Baum, Rushmeier and Winget 1989, "Improving Radiosity Solutions Through
//!   the Use of Analytically Determined Form-Factors"). The cell is first clipped to the
//!   half-space above x's tangent plane, so that a cell partly below the horizon counts only
//!   its visible part. With it the cells only resolve visibility, not the 1/r² falloff, and a
//!   nearby patch needs no more cells than its shadows do.

use std::f32::consts::PI;

use illum_accel::{Bvh, Ray};
use illum_core::Vec3;
use illum_trace::offset_origin;

use crate::error::RadiosityError;
use crate::mesh::Polygon;

/// How one cell's unoccluded form factor is estimated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PointToArea {
    /// Wallace et al. 1989: ΔA cos θ_x cos θ_y / (π r² + ΔA).
    Disc,
    /// The exact polygon form factor (Lambert; Baum et al. 1989).
    Polygon,
}

/// Options of the ray-cast method: how many cells per side a source polygon is cut into.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayCast {
    /// The estimator of each cell's form factor.
    pub estimator: PointToArea,
    /// Cells per side grow as density · size / distance ([`RayCast::cells_for`]), clamped to
    /// `min_cells..=max_cells` (> 0).
    pub density: f32,
    /// At least this many cells per side (≥ 1).
    pub min_cells: u32,
    /// At least this many for emitting sources, whose shadows matter most (≥ 1).
    pub emitter_cells: u32,
    /// At most this many (≥ the two minimums, ≤ 64).
    pub max_cells: u32,
}

impl RayCast {
    /// The exact polygon estimator with 1 to 8 cells per side (at least 4 for emitters).
    pub const POLYGON: RayCast =
        RayCast { estimator: PointToArea::Polygon, density: 1.0, min_cells: 1, emitter_cells: 4, max_cells: 8 };
    /// Wallace's disc estimator, with enough cells that the disc's error ΔA / πr² stays near
    /// 1 % down to a tenth of a source's size from it.
    pub const DISC: RayCast =
        RayCast { estimator: PointToArea::Disc, density: 3.0, min_cells: 1, emitter_cells: 4, max_cells: 32 };

    pub(crate) fn check(&self) -> Result<(), RadiosityError> {
        let bad = |name, value: String, expected| Err(RadiosityError::BadOption { name, value, expected });
        if !(self.density.is_finite() && self.density > 0.0) {
            return bad("raycast_density", self.density.to_string(), "a finite number > 0");
        }
        if self.min_cells == 0 || self.emitter_cells == 0 {
            return bad("raycast_min_cells", self.min_cells.min(self.emitter_cells).to_string(), "at least 1");
        }
        if self.max_cells < self.min_cells.max(self.emitter_cells) || self.max_cells > 64 {
            return bad("raycast_max_cells", self.max_cells.to_string(), "at least the minimums and at most 64");
        }
        Ok(())
    }

    /// Cells per side for a source of centre `center` and radius `radius` (a sphere around
    /// the centre holding it) seen from `x`: ⌈density · 2r / d⌉, where d is the distance to
    /// the centre for the polygon estimator (the cells only resolve visibility) and the
    /// distance to its nearest possible point, |x − centre| − r, for the disc estimator (whose
    /// error ΔA / πr² grows near the source).
    #[must_use]
    pub fn cells_for(&self, center: Vec3, radius: f32, x: Vec3, emitter: bool) -> u32 {
        let lo = if emitter { self.min_cells.max(self.emitter_cells) } else { self.min_cells };
        let to_center = (x - center).length();
        let d = match self.estimator {
            PointToArea::Polygon => to_center,
            PointToArea::Disc => (to_center - radius).max(0.0),
        };
        let want = (self.density * 2.0 * radius / d.max(1e-30)).ceil();
        if want.is_finite() { (want as u32).clamp(lo, self.max_cells) } else { self.max_cells }
    }
}

/// Clips `poly` to the half-space n · (y − x) ≥ 0 (Sutherland and Hodgman 1974, one plane);
/// returns the number of corners written to `out`.
fn clip_above(x: Vec3, n: Vec3, poly: &[Vec3], out: &mut [Vec3; 8]) -> usize {
    let mut k = 0;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        let (da, db) = (n.dot(a - x), n.dot(b - x));
        if da >= 0.0 {
            out[k] = a;
            k += 1;
        }
        if (da >= 0.0) != (db >= 0.0) {
            out[k] = a + (b - a) * (da / (da - db));
            k += 1;
        }
    }
    k
}

/// The exact form factor from the differential area at `x` (unit normal `n`) to the planar
/// polygon `corners` (counter-clockwise seen from x, wholly above x's tangent plane), by
/// Lambert's contour integral.
#[must_use]
pub fn polygon_form_factor(x: Vec3, n: Vec3, corners: &[Vec3]) -> f32 {
    let mut sum = 0.0f32;
    for i in 0..corners.len() {
        let (a, b) = (corners[i] - x, corners[(i + 1) % corners.len()] - x);
        let c = a.cross(b);
        let len = c.length();
        if len > 0.0 {
            // atan2 of |a × b| and a · b is the angle between a and b, accurate for small ones.
            sum += len.atan2(a.dot(b)) * n.dot(c) / len;
        }
    }
    (-sum / (2.0 * PI)).max(0.0)
}

/// The form factor from the differential area at `x` with unit normal `n` to `source` (unit
/// normal `source_normal`), cut into `cells × cells` cells, each weighted by the visibility of
/// its centre through `bvh` (none: everything visible). `scratch` is reused between calls.
#[must_use]
#[allow(clippy::too_many_arguments)]
pub fn point_to_polygon(
    bvh: Option<&Bvh>,
    x: Vec3,
    n: Vec3,
    source: &Polygon,
    source_normal: Vec3,
    cells: u32,
    estimator: PointToArea,
    scratch: &mut Vec<Polygon>,
) -> f32 {
    // Nothing from a source that x is behind, or that lies wholly below x's horizon.
    let corners = source.corners();
    if corners.iter().all(|&c| source_normal.dot(x - c) <= 0.0) || corners.iter().all(|&c| n.dot(c - x) <= 0.0) {
        return 0.0;
    }
    scratch.clear();
    source.cells(cells, scratch);
    let mut total = 0.0;
    let mut clipped = [Vec3::ZERO; 8];
    for cell in scratch.iter() {
        let k = clip_above(x, n, cell.corners(), &mut clipped);
        if k < 3 {
            continue;
        }
        let part = &clipped[..k];
        let target = part.iter().copied().sum::<Vec3>() / k as f32;
        let df = match estimator {
            PointToArea::Polygon => polygon_form_factor(x, n, part),
            PointToArea::Disc => {
                let d = target - x;
                let r2 = d.length_squared();
                let cos_x = n.dot(d);
                let cos_y = -source_normal.dot(d);
                if r2 <= 0.0 || cos_x <= 0.0 || cos_y <= 0.0 {
                    0.0
                } else {
                    let area = Polygon::area_of(part);
                    // cos θ_x cos θ_y = (n·d)(−n_y·d)/r².
                    area * cos_x * cos_y / (r2 * (PI * r2 + area))
                }
            }
        };
        if df <= 0.0 {
            continue;
        }
        let visible = bvh.is_none_or(|bvh| {
            // Off the source by more than the error of a hit on it, relative to the point's
            // magnitude too (`offset_origin`): a segment ending a few ulps short of a large
            // wall in a coordinate plane must not be decided by rounding.
            let y = offset_origin(target, source_normal);
            !bvh.occluded(&Ray::spawn_to(x, n, y))
        });
        if visible {
            total += df;
        }
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lambert_gives_the_rectangle_formula_and_the_disc_limit() {
        // A differential area below the corner of a 1 × 1 square at height 1 (Howell C-11):
        // (1/2π)·2·(1/√2)·atan(1/√2) = 0.138533.
        let sq = [Vec3::new(0., 0., 1.), Vec3::new(0., 1., 1.), Vec3::new(1., 1., 1.), Vec3::new(1., 0., 1.)];
        let f = polygon_form_factor(Vec3::ZERO, Vec3::Z, &sq);
        assert!((f - 0.138_533).abs() < 1e-5, "{f}");
        let mut scratch = Vec::new();
        let poly = Polygon::Quad(sq);
        let f = point_to_polygon(None, Vec3::ZERO, Vec3::Z, &poly, -Vec3::Z, 3, PointToArea::Polygon, &mut scratch);
        assert!((f - 0.138_533).abs() < 1e-5, "cells add up: {f}");
        // Behind the source, or the source below the horizon: nothing.
        let f = point_to_polygon(
            None,
            Vec3::new(0., 0., 2.),
            Vec3::Z,
            &poly,
            -Vec3::Z,
            1,
            PointToArea::Polygon,
            &mut scratch,
        );
        assert_eq!(f, 0.0);
        let f = point_to_polygon(None, Vec3::ZERO, -Vec3::Z, &poly, -Vec3::Z, 1, PointToArea::Polygon, &mut scratch);
        assert_eq!(f, 0.0);
    }

    #[test]
    fn clipping_keeps_the_part_above_the_horizon() {
        // A unit square standing on the tangent plane, half of it pushed below.
        let sq = [Vec3::new(0., 1., -0.5), Vec3::new(1., 1., -0.5), Vec3::new(1., 1., 0.5), Vec3::new(0., 1., 0.5)];
        let mut out = [Vec3::ZERO; 8];
        let k = clip_above(Vec3::ZERO, Vec3::Z, &sq, &mut out);
        assert_eq!(k, 4);
        assert!((Polygon::area_of(&out[..k]) - 0.5).abs() < 1e-6);
        assert!(out[..k].iter().all(|p| p.z >= 0.0));
    }
}
