//! Sixteen values at once: the structure-of-arrays types the path tracer's lanes compute with,
//! and the lane forms of the vector maths it needs.
//!
//! Every function here is a loop over the lanes of plain `f32` arithmetic, inlined into the
//! callers, so that the compiler turns the loops into SIMD instructions of whatever width the
//! caller was compiled for (the path tracer compiles its bounce loop for AVX-512, AVX2 and the
//! baseline, and picks one at run time). Rust neither contracts `a * b + c` into a fused
//! multiply-add nor reorders float operations, so every width computes the same IEEE results,
//! bit for bit: the image does not depend on the machine.

#![allow(clippy::needless_range_loop, reason = "lane loops index several arrays by lane, the form that vectorises")]

use std::f32::consts::TAU;

use illum_core::{Color, Vec3};
use illum_raytrace::LANES;

/// One `f32` per lane.
pub(crate) type Lf = [f32; LANES];

/// A 3-vector (or a colour, r g b) per lane, by component.
#[derive(Clone, Copy, Debug, PartialEq)]
// 64-byte aligned, as every lane array in it: one AVX-512 register, never split across cache lines.
#[repr(align(64))]
pub(crate) struct V3 {
    pub(crate) x: Lf,
    pub(crate) y: Lf,
    pub(crate) z: Lf,
}

impl Default for V3 {
    fn default() -> V3 {
        V3::ZERO
    }
}

impl V3 {
    /// Zero in every lane.
    pub(crate) const ZERO: V3 = V3 { x: [0.0; LANES], y: [0.0; LANES], z: [0.0; LANES] };

    /// Lane `i` as a vector.
    #[inline(always)]
    pub(crate) fn get(&self, i: usize) -> Vec3 {
        Vec3::new(self.x[i], self.y[i], self.z[i])
    }

    /// Sets lane `i`.
    #[inline(always)]
    pub(crate) fn set(&mut self, i: usize, v: Vec3) {
        self.x[i] = v.x;
        self.y[i] = v.y;
        self.z[i] = v.z;
    }

    /// Lane `i` as a colour.
    #[inline(always)]
    pub(crate) fn color(&self, i: usize) -> Color {
        Color::new(self.x[i], self.y[i], self.z[i])
    }

    /// Sets lane `i` to a colour.
    #[inline(always)]
    pub(crate) fn set_color(&mut self, i: usize, c: Color) {
        self.x[i] = c.r;
        self.y[i] = c.g;
        self.z[i] = c.b;
    }
}

/// Whether lane `i` of `mask` is set.
#[inline(always)]
pub(crate) fn on(mask: u16, i: usize) -> bool {
    mask & (1 << i) != 0
}

/// The lanes set in `mask`, in increasing order, by their bits (a test of every lane's bit
/// mispredicts on the random masks of incoherent paths).
#[inline(always)]
pub(crate) fn lanes_of(mask: u16) -> impl Iterator<Item = usize> {
    let mut bits = mask;
    std::iter::from_fn(move || {
        if bits == 0 {
            return None;
        }
        let i = bits.trailing_zeros() as usize;
        bits &= bits - 1;
        Some(i)
    })
}

/// `if take { a } else { b }` by bit masks: LLVM turned some select chains of lane loops
/// into branches or address selects, which kept the loops scalar; the bit form vectorises.
#[inline(always)]
pub(crate) fn select(take: bool, a: f32, b: f32) -> f32 {
    let m = u32::from(take).wrapping_neg();
    f32::from_bits((a.to_bits() & m) | (b.to_bits() & !m))
}

/// The mask of the lanes for which `f(i)` holds (flags first, then packed by
/// [`illum_accel::pack_lanes`]: a loop of shifts and ors compiles to a chain of shuffles).
#[inline(always)]
pub(crate) fn mask_of(f: impl Fn(usize) -> bool) -> u16 {
    let mut b = [false; LANES];
    for i in 0..LANES {
        b[i] = f(i);
    }
    illum_accel::pack_lanes(&b)
}

/// Per lane, `a · b` (x·x + y·y + z·z, in that order, as glam's `dot`).
#[inline(always)]
pub(crate) fn dot(a: &V3, b: &V3) -> Lf {
    let mut r = [0.0; LANES];
    for i in 0..LANES {
        r[i] = a.x[i] * b.x[i] + a.y[i] * b.y[i] + a.z[i] * b.z[i];
    }
    r
}

/// `x.max(0.0)` as a select: NaN gives 0, as for `f32::max`, and −0 stays −0 (where
/// `f32::max` may give either zero: compiled code returned its first argument, constant
/// folding +0). `f32::max`'s NaN rule kept the lane loops that called it from vectorising:
/// sixteen scalar compares and branches instead of one instruction.
#[inline(always)]
pub(crate) fn max0(x: f32) -> f32 {
    if x >= 0.0 { x } else { 0.0 }
}

/// Lane `i` of `v` has a component above zero: `v.color(i).max_component() > 0.0` (NaN
/// components never count), written as compares so that the lane loops vectorise.
#[inline(always)]
pub(crate) fn positive(v: &V3, i: usize) -> bool {
    v.x[i] > 0.0 || v.y[i] > 0.0 || v.z[i] > 0.0
}

/// (sin 2πu, cos 2πu) for u in [0, 1), without a library call: u is reduced exactly to
/// f ∈ [−1/8, 1/8] around the nearest quarter turn q/4, the sine and cosine of θ = 2πf come
/// from their Taylor series to θ⁹ and θ¹⁰ (truncation below 2·10⁻⁹ for |θ| ≤ π/4), and the
/// quarter turn swaps and negates them.
#[inline(always)]
pub(crate) fn sin_cos_turns(u: f32) -> (f32, f32) {
    let q = (u * 4.0 + 0.5).floor();
    // Exact: q/4 has few bits and u − q/4 is a difference of nearby floats (Sterbenz).
    let f = u - q * 0.25;
    let t = f * TAU;
    let t2 = t * t;
    let s = t * (1.0 + t2 * (-1.0 / 6.0 + t2 * (1.0 / 120.0 + t2 * (-1.0 / 5040.0 + t2 * (1.0 / 362_880.0)))));
    let c =
        1.0 + t2 * (-0.5 + t2 * (1.0 / 24.0 + t2 * (-1.0 / 720.0 + t2 * (1.0 / 40_320.0 + t2 * (-1.0 / 3_628_800.0)))));
    // q ∈ {0, 1, 2, 3, 4} for u ∈ [0, 1); 4 is a whole turn, as 0. Quarter turn q maps
    // (s, c) to (s, c), (c, −s), (−s, −c), (−c, s): written as selects and exact sign flips,
    // which vectorise where a `match` would not.
    // q as an integer by the bits of 1.5 · 2²³ + q (exact for |q| < 2²²), a conversion that
    // vectorises where `as i32`'s saturation did not.
    let quarter = ((q + 12_582_912.0).to_bits() as i32).wrapping_sub(0x4b40_0000) & 3;
    let swap = quarter & 1 != 0;
    let sin_sign = if quarter & 2 != 0 { -1.0 } else { 1.0 };
    let cos_sign = if (quarter + 1) & 2 != 0 { -1.0 } else { 1.0 };
    let (a, b) = if swap { (c, s) } else { (s, c) };
    (a * sin_sign, b * cos_sign)
}

/// An orthonormal basis (t, b) around unit `n` (Duff et al. 2017; `sampling::frame`).
#[inline(always)]
pub(crate) fn frame(n: Vec3) -> (Vec3, Vec3) {
    crate::sampling::frame(n)
}

/// `illum_raytrace::offset_origin(p, n)` in every lane, written without branches so that it
/// vectorises: each coordinate stepped 256·n_i ulps away from its surface (a fixed n_i/65536
/// within 1/32 of zero), plus n · 2⁻¹⁶ max_i |p_i|. The same operations, so the same bits.
#[inline(always)]
pub(crate) fn offset_origins(p: &V3, n: &V3) -> V3 {
    #[inline(always)]
    fn step(p: f32, n: f32) -> f32 {
        // (256 n) as i32 for |n| ≤ 4096, by the bits of 1.5 · 2²³ + trunc(256 n), whose last
        // bits are the integer: a conversion that vectorises (`as` saturates lane by lane).
        let t = (256.0 * n).trunc().clamp(-1_048_576.0, 1_048_576.0);
        let ulps = ((t + 12_582_912.0).to_bits() as i32).wrapping_sub(0x4b40_0000);
        let ulps = if p < 0.0 { -ulps } else { ulps };
        let stepped = f32::from_bits((p.to_bits() as i32).wrapping_add(ulps) as u32);
        if p.abs() < 1.0 / 32.0 { p + (1.0 / 65536.0) * n } else { stepped }
    }
    let mut o = V3::ZERO;
    for i in 0..LANES {
        let (px, py, pz) = (p.x[i], p.y[i], p.z[i]);
        let (nx, ny, nz) = (n.x[i], n.y[i], n.z[i]);
        let max = |a: f32, b: f32| if a > b { a } else { b };
        let extra = max(max(px.abs(), py.abs()), pz.abs()) * (1.0 / 65536.0);
        o.x[i] = step(px, nx) + nx * extra;
        o.y[i] = step(py, ny) + ny * extra;
        o.z[i] = step(pz, nz) + nz * extra;
    }
    o
}

/// The direction with cos θ = `cos_theta` about unit `axis` and azimuth 2πu, normalised (the
/// axis itself if rounding left it unnormalisable).
#[inline(always)]
pub(crate) fn around(axis: Vec3, cos_theta: f32, u: f32) -> Vec3 {
    let (t, b) = frame(axis);
    let sin_theta = max0(1.0 - cos_theta * cos_theta).sqrt();
    let (s, c) = sin_cos_turns(u);
    let v = t * (sin_theta * c) + b * (sin_theta * s) + axis * cos_theta;
    let rcp = 1.0 / v.length();
    if rcp.is_finite() && rcp > 0.0 { v * rcp } else { axis }
}

/// `sampling::cosine_hemisphere` with [`sin_cos_turns`].
#[inline(always)]
pub(crate) fn cosine_hemisphere(n: Vec3, u1: f32, u2: f32) -> Vec3 {
    around(n, max0(1.0 - u1).sqrt(), u2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_select_forms_are_the_library_maxima() {
        let specials = [
            f32::NAN,
            -f32::NAN,
            0.0,
            -0.0,
            f32::INFINITY,
            f32::NEG_INFINITY,
            1.0e-40,
            -1.0e-40,
            0.25,
            -3.5,
            f32::MAX,
            f32::MIN,
        ];
        for &x in &specials {
            let (ours, lib) = (max0(x), std::hint::black_box(x).max(0.0));
            // The sign of a zero maximum is unspecified for f32::max.
            assert!(ours.to_bits() == lib.to_bits() || (x == 0.0 && ours == 0.0 && lib == 0.0), "max0({x})");
            assert_eq!(ours.to_bits(), if x >= 0.0 { x.to_bits() } else { 0 }, "max0({x})");
        }
        let mut v = V3::ZERO;
        let mut i = 0;
        for &r in &specials {
            for &g in &specials[..6] {
                for &b in &specials[4..10] {
                    v.set_color(i % LANES, Color::new(r, g, b));
                    let expect = Color::new(r, g, b).max_component() > 0.0;
                    assert_eq!(positive(&v, i % LANES), expect, "({r}, {g}, {b})");
                    i += 1;
                }
            }
        }
    }

    #[test]
    fn sine_and_cosine_of_turns_match_the_library_to_a_few_ulps() {
        let mut worst = 0.0f64;
        for k in 0..(1 << 16) {
            let u = k as f32 / 65536.0;
            let (s, c) = sin_cos_turns(u);
            let (es, ec) = (f64::from(u) * std::f64::consts::TAU).sin_cos();
            worst = worst.max((f64::from(s) - es).abs()).max((f64::from(c) - ec).abs());
        }
        assert!(worst < 4e-7, "worst error {worst}");
        assert_eq!(sin_cos_turns(0.0), (0.0, 1.0));
        let (s, c) = sin_cos_turns(0.25);
        assert!((s - 1.0).abs() < 1e-7 && c.abs() < 1e-7);
    }
}
