//! The level of detail λ and the mipmap levels it selects (OpenGL 1.5 §3.8.8, equations
//! 3.16-3.19), computed as Mesa's llvmpipe computes it, so that a textured frame picks the same
//! levels and blends them with the same weights as Mesa's:
//!
//! - The scale factor ρ comes from differences over the fragment's 2×2 quad: with TL, TR and BL
//!   the quad's top-left, top-right and bottom-left pixels (in llvmpipe's top-down order),
//!   ∂u/∂x ≈ u(TR) − u(TL) and ∂u/∂y ≈ u(BL) − u(TL), where u = s·w, v = t·h, w' = r·d at the
//!   base level's size. For 2D and 3D textures ρ² = max((∂u/∂x)² + (∂v/∂x)² [+ (∂w'/∂x)²],
//!   the same in y), GL's exact ρ squared; for 1D ρ = max(|∂u/∂x|, |∂u/∂y|).
//! - λ = ½ log2(ρ²) with llvmpipe's piecewise-linear log2 (exact at powers of two:
//!   log2(m · 2^e) ≈ e − 1 + m for a mantissa m in [1, 2)), plus the bias, clamped to
//!   [MIN_LOD, MAX_LOD] (a MIN_LOD below 0 acts as 0, as in Gallium). With no bias, no
//!   clamp and no linear mipmapping, llvmpipe takes the exact nearest integer of log2 ρ from the
//!   float's exponent instead.
//! - Minification when λ > 0 (GL 3.1's c = 0, which Mesa uses for every filter pair; GL 1.5
//!   asks c = 0.5 for LINEAR magnification with NEAREST_MIPMAP_* minification, a deviation
//!   docs/conformance.md lists). NEAREST mipmapping takes the level round(λ) (ties to even),
//!   LINEAR the levels ⌊λ⌋ and ⌊λ⌋ + 1 weighted by the fraction, both clamped to the levels
//!   there are.

use crate::sampler::{MipFilter, Sampler};

/// The pixels of a 2×2 quad in llvmpipe's order.
pub const TL: usize = 0;
/// Top right.
pub const TR: usize = 1;
/// Bottom left.
pub const BL: usize = 2;
/// Bottom right.
pub const BR: usize = 3;

/// The largest LOD Gallium treats as "no MAX_LOD clamp" (PIPE_MAX_TEXTURE_LEVELS − 1).
const NO_MAX_LOD: f32 = 15.0;

/// ρ, or ρ² for 2D and 3D textures (as llvmpipe keeps it, to avoid a square root).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rho {
    /// The value.
    pub value: f32,
    /// Whether `value` is ρ².
    pub squared: bool,
}

impl Rho {
    /// ρ from the differences of a quad's coordinates (`quad[p]` = (s, t, r) at pixel p, in
    /// the order [`TL`], [`TR`], [`BL`], [`BR`]) for a texture of `dims` axes whose base level
    /// is `size` texels.
    #[must_use]
    pub fn from_quad(dims: usize, size: [f32; 3], quad: &[[f32; 3]; 4]) -> Rho {
        if dims == 1 {
            let dx = (quad[TR][0] - quad[TL][0]).abs();
            let dy = (quad[BL][0] - quad[TL][0]).abs();
            return Rho { value: dx.max(dy) * size[0], squared: false };
        }
        let mut rho_x = 0.0f32;
        let mut rho_y = 0.0f32;
        for (a, &n) in size.iter().enumerate().take(dims) {
            let dx = (quad[TR][a] - quad[TL][a]) * n;
            let dy = (quad[BL][a] - quad[TL][a]) * n;
            if a == 0 {
                (rho_x, rho_y) = (dx * dx, dy * dy);
            } else {
                rho_x += dx * dx;
                rho_y += dy * dy;
            }
        }
        Rho { value: rho_x.max(rho_y), squared: true }
    }

    /// ρ² from explicit derivatives ∂(s, t[, r])/∂x and ∂/∂y (llvmpipe's path for cube maps,
    /// whose derivatives are taken per pixel on the chosen face), with an infinite or NaN
    /// result taken as 0.
    #[must_use]
    pub fn from_derivatives(dims: usize, size: [f32; 3], ddx: [f32; 3], ddy: [f32; 3]) -> Rho {
        let mut rho_x = 0.0f32;
        let mut rho_y = 0.0f32;
        for a in 0..dims {
            let dx = size[a] * ddx[a];
            let dy = size[a] * ddy[a];
            if a == 0 {
                (rho_x, rho_y) = (dx * dx, dy * dy);
            } else {
                rho_x += dx * dx;
                rho_y += dy * dy;
            }
        }
        let value = rho_x.max(rho_y);
        Rho { value: if value.is_finite() { value } else { 0.0 }, squared: true }
    }
}

/// The levels a fragment samples and how.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lod {
    /// The first level, counted from the base level.
    pub level0: usize,
    /// The second level (LINEAR mipmapping; otherwise equal to `level0`).
    pub level1: usize,
    /// The weight of `level1`, in [0, 1) (0 unless LINEAR mipmapping between two levels).
    pub weight: f32,
    /// λ > 0: the minification filter applies, otherwise the magnification filter.
    pub minified: bool,
}

/// The IEEE exponent of `x`, ⌊log2 x⌋ for a normal positive `x` (llvmpipe's
/// `lp_build_extract_exponent`, which reads the bits: 0 gives −127).
#[inline]
fn exponent(x: f32) -> i32 {
    ((x.to_bits() >> 23) & 0xff) as i32 - 127
}

/// llvmpipe's `lp_build_fast_log2`: ⌊log2 x⌋ − 1 + x / 2^⌊log2 x⌋, exact at powers of two and
/// linear between them.
#[inline]
#[must_use]
pub fn fast_log2(x: f32) -> f32 {
    let ipart = (exponent(x) - 1) as f32;
    let mantissa = f32::from_bits((x.to_bits() & 0x007f_ffff) | 1.0f32.to_bits());
    ipart + mantissa
}

/// round(log2 √x) exactly, from the exponent of x (llvmpipe's `lp_build_ilog2_sqrt`).
#[inline]
fn ilog2_sqrt(x: f32) -> i32 {
    (exponent(x) + 1) >> 1
}

/// round(log2 x) exactly, from the exponent of x·√2 (llvmpipe's `lp_build_ilog2`).
#[inline]
fn ilog2(x: f32) -> i32 {
    exponent(x * std::f32::consts::SQRT_2)
}

/// The levels `rho` selects under `sampler` in a texture whose levels are 0..=`last`
/// (from the base level).
#[must_use]
pub fn select(rho: Rho, sampler: &Sampler, last: usize) -> Lod {
    let min_lod = sampler.min_lod.max(0.0);
    let max_lod = sampler.max_lod;
    let mip = sampler.mip_filter;
    let apply_min = min_lod > 0.0;
    let apply_max = max_lod < NO_MAX_LOD;
    let min_max_equal = min_lod == max_lod;
    let bias = sampler.lod_bias;
    let (ipart, fpart, minified);
    if !min_max_equal && bias == 0.0 && !apply_min && !apply_max && mip != MipFilter::Linear {
        ipart = if rho.squared { ilog2_sqrt(rho.value) } else { ilog2(rho.value) };
        fpart = 0.0;
        minified = rho.value > 1.0;
    } else {
        let lod = if min_max_equal {
            min_lod
        } else {
            let rho2 = if rho.squared { rho.value } else { rho.value * rho.value };
            let mut lod = fast_log2(rho2) * 0.5;
            if bias != 0.0 {
                lod += bias;
            }
            if apply_max {
                lod = lod.min(max_lod);
            }
            if apply_min {
                lod = lod.max(min_lod);
            }
            lod
        };
        minified = lod > 0.0;
        match mip {
            MipFilter::Linear => {
                let floor = lod.floor();
                ipart = floor as i32;
                fpart = lod - floor;
            }
            _ => {
                ipart = lod.round_ties_even() as i32;
                fpart = 0.0;
            }
        }
    }
    let last_i = last as i32;
    match mip {
        MipFilter::None => Lod { level0: 0, level1: 0, weight: 0.0, minified },
        MipFilter::Nearest => {
            let l = ipart.clamp(0, last_i) as usize;
            Lod { level0: l, level1: l, weight: 0.0, minified }
        }
        MipFilter::Linear => {
            if ipart < 0 {
                Lod { level0: 0, level1: 0, weight: 0.0, minified }
            } else if ipart >= last_i {
                Lod { level0: last, level1: last, weight: 0.0, minified }
            } else {
                let l = ipart as usize;
                Lod { level0: l, level1: l + 1, weight: fpart, minified }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::{Filter, Wrap};

    fn quad_scaled(ds_dx: f32, dt_dy: f32) -> [[f32; 3]; 4] {
        [[0.0, 0.0, 0.0], [ds_dx, 0.0, 0.0], [0.0, dt_dy, 0.0], [ds_dx, dt_dy, 0.0]]
    }

    #[test]
    fn fast_log2_is_exact_at_powers_of_two_and_linear_between() {
        assert_eq!(fast_log2(1.0), 0.0);
        assert_eq!(fast_log2(4.0), 2.0);
        assert_eq!(fast_log2(0.25), -2.0);
        assert_eq!(fast_log2(3.0), 1.5, "2^1 · 1.5: 1 − 1 + 1.5");
        assert_eq!(fast_log2(6.0), 2.5);
        assert!((fast_log2(3.0) - 3.0f32.log2()).abs() < 0.1);
        assert_eq!(fast_log2(0.0), -127.0);
    }

    #[test]
    fn the_nearest_integer_of_log2_rho_comes_from_the_exponent() {
        // ρ² = 8: log2 ρ = 1.5, a tie, which the exponent rounds up.
        assert_eq!(ilog2_sqrt(8.0), 2);
        assert_eq!(ilog2_sqrt(7.99), 1);
        assert_eq!(ilog2_sqrt(1.0), 0);
        assert_eq!(ilog2_sqrt(0.3), -1, "log2 √0.3 = −0.87");
        assert_eq!(ilog2(2.9), 2);
        assert_eq!(ilog2(2.8), 1);
    }

    #[test]
    fn rho_is_the_larger_screen_axis_in_texels() {
        // A 64 × 32 texture at one texel of s per 1/64 per pixel in x and two texels in y.
        let q = quad_scaled(1.0 / 64.0, 2.0 / 32.0);
        let rho = Rho::from_quad(2, [64.0, 32.0, 1.0], &q);
        assert_eq!(rho, Rho { value: 4.0, squared: true });
        let rho1 = Rho::from_quad(1, [64.0, 1.0, 1.0], &quad_scaled(-3.0 / 64.0, 0.0));
        assert_eq!(rho1, Rho { value: 3.0, squared: false });
    }

    #[test]
    fn levels_follow_lambda_with_nearest_and_linear_mipmapping() {
        let s = |mip| Sampler::new(Filter::Linear, mip, Filter::Linear, Wrap::Repeat);
        // ρ = 2 (λ = 1): level 1 exactly.
        let rho = Rho { value: 4.0, squared: true };
        assert_eq!(select(rho, &s(MipFilter::Nearest), 5), Lod { level0: 1, level1: 1, weight: 0.0, minified: true });
        assert_eq!(select(rho, &s(MipFilter::Linear), 5), Lod { level0: 1, level1: 2, weight: 0.0, minified: true });
        // ρ² = 24: log2 ≈ 4 − 1 + 1.5 = 4.5 → λ = 2.25.
        let lod = select(Rho { value: 24.0, squared: true }, &s(MipFilter::Linear), 5);
        assert_eq!((lod.level0, lod.level1, lod.weight), (2, 3, 0.25));
        // Past the last level and below the base.
        let far = select(Rho { value: 1e6, squared: true }, &s(MipFilter::Linear), 3);
        assert_eq!((far.level0, far.level1, far.weight), (3, 3, 0.0));
        let near = select(Rho { value: 0.25, squared: true }, &s(MipFilter::Linear), 3);
        assert_eq!((near.level0, near.weight, near.minified), (0, 0.0, false));
        // Bias and clamps.
        let biased = Sampler { lod_bias: 1.0, ..s(MipFilter::Nearest) };
        assert_eq!(select(rho, &biased, 5).level0, 2);
        let clamped = Sampler { max_lod: 0.5, ..s(MipFilter::Linear) };
        let c = select(Rho { value: 64.0, squared: true }, &clamped, 5);
        assert_eq!((c.level0, c.level1, c.weight), (0, 1, 0.5));
        let pinned = Sampler { min_lod: 2.0, max_lod: 2.0, ..s(MipFilter::Nearest) };
        assert_eq!(select(Rho { value: 0.0, squared: true }, &pinned, 5).level0, 2);
    }
}
