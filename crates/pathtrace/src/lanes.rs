//! Sixteen values at once: the structure-of-arrays types the path tracer's lanes compute with,
//! and the lane forms of the vector maths it needs.
//!
//! Every function here is a loop over the lanes of plain `f32` arithmetic, inlined into the
//! callers, so that the compiler turns the loops into SIMD instructions of whatever width the
//! caller was compiled for (the path tracer compiles its bounce loop for AVX-512, AVX2 with FMA
//! and the baseline by `illum_core::multiversion!`, and picks one at run time). Rust neither contracts `a * b + c` into a fused
//! multiply-add nor reorders float operations, so every width computes the same IEEE results,
//! bit for bit: the image does not depend on the machine.

#![allow(clippy::needless_range_loop, reason = "lane loops index several arrays by lane, the form that vectorises")]

use illum_trace::LANES;

/// One `f32` per lane.
pub(crate) type Lf = [f32; LANES];

/// A 3-vector (or a colour, r g b) per lane, by component: the one lane vector type,
/// `illum_core::lanes`, at sixteen lanes.
pub(crate) type V3 = illum_core::lanes::Vec3Lanes<LANES>;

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

/// `illum_trace::offset_by_error(p, n, error)` in every lane, by the same
/// `illum_trace::offset_coordinate`, so the same bits.
#[inline(always)]
pub(crate) fn offset_by_errors(p: &V3, n: &V3, error: &[f32; LANES]) -> V3 {
    let mut o = V3::ZERO;
    for i in 0..LANES {
        o.x[i] = illum_trace::offset_coordinate(p.x[i], n.x[i], error[i]);
        o.y[i] = illum_trace::offset_coordinate(p.y[i], n.y[i], error[i]);
        o.z[i] = illum_trace::offset_coordinate(p.z[i], n.z[i], error[i]);
    }
    o
}

/// `illum_trace::offset_origin(p, n)` in every lane, written without branches so that it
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

#[cfg(test)]
mod tests {
    use super::*;
    use illum_core::Color;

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
}
