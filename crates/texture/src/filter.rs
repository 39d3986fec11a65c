//! Filtering one mipmap level: the wrap modes and GL_NEAREST / GL_LINEAR (OpenGL 1.5 §3.8.7-8,
//! equations 3.20-3.22), in the two precisions llvmpipe uses.
//!
//! - [`nearest`]: texel ⌊u⌋ with u = s·w (wrapped per mode), the same in both precisions.
//! - [`linear_fixed`]: for 8-bit formats under REPEAT and CLAMP_TO_EDGE, llvmpipe's AoS path:
//!   u − ½ in 8.8 fixed point (round(s·256w) − 128), the 8-bit fraction as the weight, and each
//!   lerp a + ((w·(b − a) + 128) >> 8) on 8-bit values (pmulhrsw's rounding). A 2D sample
//!   lerps the two rows in s, then those in t.
//! - [`linear_float`]: every other case, llvmpipe's SoA path: α = frac(u − ½) in single
//!   precision, texels as floats, each lerp a + α(b − a) as one fused multiply-add.
//!
//! A texel outside the image and its border is the border colour (GL_CLAMP with GL_LINEAR
//! and GL_CLAMP_TO_BORDER reach it).

use crate::image::{Image, unorm8_to_f32};
use crate::sampler::Wrap;

/// The largest float below 1 (llvmpipe's `clamp_fract`).
const BELOW_ONE: f32 = 1.0 - f32::EPSILON / 2.0;

/// Sizes and wraps of one level along the axes it has.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Axes {
    pub(crate) dims: usize,
    pub(crate) size: [i32; 3],
    pub(crate) wrap: [Wrap; 3],
    pub(crate) border: i32,
}

impl Axes {
    pub(crate) fn of(image: &Image, dims: usize, wrap: [Wrap; 3]) -> Axes {
        Axes {
            dims,
            size: [image.width() as i32, image.height() as i32, image.depth() as i32],
            wrap,
            border: image.border() as i32,
        }
    }
}

#[inline]
fn is_pot(n: i32) -> bool {
    n > 0 && n & (n - 1) == 0
}

/// x − ⌊x⌋.
#[inline]
fn fract(x: f32) -> f32 {
    x - x.floor()
}

/// llvmpipe's mirror: |2 (x/2 − round(x/2))|, in [0, 1].
#[inline]
fn mirror(x: f32) -> f32 {
    let h = x * 0.5;
    let f = h - h.round_ties_even();
    let m = (f + f).abs();
    if m.is_nan() { 0.0 } else { m.max(0.0) }
}

/// GL_CLAMP_TO_BORDER with a border texel clamps to [−1/2N, 1 + 1/2N] so that the filter
/// reaches the border texels and no further (GL 1.5 §3.8.7); without one the border colour
/// lies beyond, and the coordinate is left as it is.
#[inline]
fn border_clamp(s: f32, n: i32, border: i32) -> f32 {
    if border == 0 {
        s
    } else {
        let half = 0.5 / n as f32;
        s.clamp(-half, 1.0 + half)
    }
}

/// The texel index of GL_NEAREST along one axis (may be outside the image for modes that
/// reach the border).
#[inline]
pub(crate) fn nearest_index(s: f32, n: i32, wrap: Wrap, border: i32) -> i32 {
    let nf = n as f32;
    match wrap {
        Wrap::Repeat if is_pot(n) => ((s * nf).floor() as i32) & (n - 1),
        Wrap::Repeat => ((fract(s).min(BELOW_ONE)) * nf) as i32,
        Wrap::Clamp | Wrap::ClampToEdge => ((s * nf) as i32).clamp(0, n - 1),
        Wrap::ClampToBorder => (border_clamp(s, n, border) * nf).floor() as i32,
        Wrap::MirroredRepeat => ((mirror(s) * nf) as i32).min(n - 1),
    }
}

/// Texel `at` of `image` as floats, or the border colour outside it.
#[inline]
fn texel(image: &Image, at: Option<usize>, border: &[f32; 4]) -> [f32; 4] {
    at.map_or(*border, |i| image.texel_f32(i))
}

/// The texel indices of GL_NEAREST at `st` = (s, t, r) (unused axes 0).
pub(crate) fn nearest_indices(axes: &Axes, st: [f32; 3]) -> [i32; 3] {
    let mut ijk = [0i32; 3];
    for a in 0..axes.dims {
        ijk[a] = nearest_index(st[a], axes.size[a], axes.wrap[a], axes.border);
    }
    ijk
}

/// GL_NEAREST on one level; `border` is the border colour expanded to RGBA.
pub(crate) fn nearest(image: &Image, axes: &Axes, st: [f32; 3], border: &[f32; 4]) -> [f32; 4] {
    let ijk = nearest_indices(axes, st);
    texel(image, image.index(ijk[0], ijk[1], ijk[2]), border)
}

/// The two texels and the weight of GL_LINEAR along one axis in floating point
/// (`lp_build_sample_wrap_linear`).
#[inline]
fn linear_float_axis(s: f32, n: i32, wrap: Wrap, border: i32) -> (i32, i32, f32) {
    let nf = n as f32;
    match wrap {
        Wrap::Repeat if is_pot(n) => {
            let u = s * nf - 0.5;
            let i0 = u.floor();
            let (a, w) = (i0 as i32, u - i0);
            (a & (n - 1), (a + 1) & (n - 1), w)
        }
        Wrap::Repeat => {
            let u = fract(s) * nf - 0.5;
            let i0 = u.floor();
            let w = u - i0;
            let a = if u < 0.0 { n - 1 } else { i0 as i32 };
            (a, if a != n - 1 { a + 1 } else { 0 }, w)
        }
        Wrap::Clamp => {
            let u = (s * nf).clamp(0.0, nf) - 0.5;
            let i0 = u.floor();
            (i0 as i32, i0 as i32 + 1, u - i0)
        }
        Wrap::ClampToEdge => {
            let u = (s * nf).min(nf);
            let u = if u.is_nan() { nf } else { u };
            let u = (u - 0.5).max(0.0);
            let i0 = u.floor();
            (i0 as i32, (i0 as i32 + 1).min(n - 1), u - i0)
        }
        Wrap::ClampToBorder => {
            let u = border_clamp(s, n, border) * nf - 0.5;
            let i0 = u.floor();
            (i0 as i32, i0 as i32 + 1, u - i0)
        }
        Wrap::MirroredRepeat => {
            let u = mirror(s) * nf - 0.5;
            let i0 = u.floor();
            let w = u - i0;
            ((i0 as i32).max(0), (i0 as i32 + 1).min(n - 1), w)
        }
    }
}

/// a + w (b − a), fused, as llvmpipe's float lerp (`lp_build_mad`, LLVM's fmuladd).
#[inline]
fn lerp_f(w: f32, a: [f32; 4], b: [f32; 4]) -> [f32; 4] {
    std::array::from_fn(|c| w.mul_add(b[c] - a[c], a[c]))
}

/// The texel pairs and weights of GL_LINEAR at `st` in floating point (unused axes 0).
pub(crate) fn linear_indices(axes: &Axes, st: [f32; 3]) -> ([(i32, i32); 3], [f32; 3]) {
    let mut i = [(0i32, 0i32); 3];
    let mut w = [0f32; 3];
    for a in 0..axes.dims {
        let (i0, i1, wa) = linear_float_axis(st[a], axes.size[a], axes.wrap[a], axes.border);
        i[a] = (i0, i1);
        w[a] = wa;
    }
    (i, w)
}

/// GL_LINEAR on one level in floating point.
pub(crate) fn linear_float(image: &Image, axes: &Axes, st: [f32; 3], border: &[f32; 4]) -> [f32; 4] {
    let (i, w) = linear_indices(axes, st);
    let at = |x: i32, y: i32, z: i32| texel(image, image.index(x, y, z), border);
    let row = |y: i32, z: i32| lerp_f(w[0], at(i[0].0, y, z), at(i[0].1, y, z));
    match axes.dims {
        1 => row(0, 0),
        2 => lerp_f(w[1], row(i[1].0, 0), row(i[1].1, 0)),
        _ => {
            let plane = |z: i32| lerp_f(w[1], row(i[1].0, z), row(i[1].1, z));
            lerp_f(w[2], plane(i[2].0), plane(i[2].1))
        }
    }
}

/// The two texels and the 8-bit weight of GL_LINEAR along one axis in llvmpipe's 8.8 fixed
/// point (`lp_build_sample_image_linear` and `lp_build_sample_wrap_linear_int`, AoS).
#[inline]
pub(crate) fn linear_fixed_axis(s: f32, n: i32, wrap: Wrap) -> (i32, i32, u32) {
    if wrap == Wrap::Repeat && !is_pot(n) {
        // lp_build_coord_repeat_npot_linear_int: the fraction first, then the scaling.
        let u = ((fract(s) * n as f32) * 256.0).round_ties_even() as i32 - 128;
        let w = (u & 255) as u32;
        let mut a = u >> 8;
        if a < 0 {
            a = n - 1;
        }
        let a = a.min(n - 1);
        return (a, if a != n - 1 { a + 1 } else { 0 }, w);
    }
    let u = (s * ((n << 8) as f32)).round_ties_even() as i32 - 128;
    let (a, w) = (u >> 8, (u & 255) as u32);
    match wrap {
        Wrap::Repeat => (a & (n - 1), (a + 1) & (n - 1), w),
        _ => {
            // CLAMP_TO_EDGE: the second texel only while the first is inside and not last.
            let inside = a >= 0 && a < n - 1;
            let a0 = a.clamp(0, n - 1);
            (a0, if inside { a0 + 1 } else { a0 }, w)
        }
    }
}

/// llvmpipe's 8-bit lerp with an 8-bit weight: a + ((w (b − a) + 128) >> 8), the rounding of
/// SSSE3's pmulhrsw on (w, (b − a) · 128).
#[inline]
#[must_use]
pub fn lerp8(w: u32, a: u8, b: u8) -> u8 {
    let d = i32::from(b) - i32::from(a);
    (i32::from(a) + ((w as i32 * d + 128) >> 8)) as u8
}

#[inline]
pub(crate) fn lerp8x4(w: u32, a: [u8; 4], b: [u8; 4]) -> [u8; 4] {
    std::array::from_fn(|c| lerp8(w, a[c], b[c]))
}

/// GL_LINEAR on one level in 8.8 fixed point: only for 8-bit formats under REPEAT or
/// CLAMP_TO_EDGE on every axis, where every texel index is inside the image.
pub(crate) fn linear_fixed(image: &Image, axes: &Axes, st: [f32; 3]) -> [u8; 4] {
    let mut i = [(0i32, 0i32, 0u32); 3];
    for a in 0..axes.dims {
        i[a] = linear_fixed_axis(st[a], axes.size[a], axes.wrap[a]);
    }
    let at = |x: i32, y: i32, z: i32| image.index(x, y, z).map_or([0; 4], |k| image.texel8(k));
    let row = |y: i32, z: i32| lerp8x4(i[0].2, at(i[0].0, y, z), at(i[0].1, y, z));
    match axes.dims {
        1 => row(0, 0),
        2 => lerp8x4(i[1].2, row(i[1].0, 0), row(i[1].1, 0)),
        _ => {
            let plane = |z: i32| lerp8x4(i[1].2, row(i[1].0, z), row(i[1].1, z));
            lerp8x4(i[2].2, plane(i[2].0), plane(i[2].1))
        }
    }
}

/// The blend of two levels' fixed-point samples by the mipmap weight, as llvmpipe's AoS path:
/// the weight truncated to 8 bits, no blend when that is 0.
#[must_use]
pub(crate) fn mip_lerp_fixed(weight: f32, a: [u8; 4], b: [u8; 4]) -> [u8; 4] {
    let w = (weight * 256.0) as i32;
    if w > 0 { lerp8x4(w as u32 & 255, a, b) } else { a }
}

/// The blend of two levels' float samples by the mipmap weight.
#[must_use]
pub(crate) fn mip_lerp_float(weight: f32, a: [f32; 4], b: [f32; 4]) -> [f32; 4] {
    if weight > 0.0 { lerp_f(weight, a, b) } else { a }
}

/// 8-bit components as floats.
#[inline]
pub(crate) fn to_f32(c: [u8; 4]) -> [f32; 4] {
    c.map(unorm8_to_f32)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::format::Format;

    fn ramp(n: u32) -> Image {
        let mut im = Image::new(Format::Luminance8, 1, n, 1, 1, 0).expect("valid");
        for i in 0..n {
            im.set(i as i32, 0, 0, [i as f32 * 10.0 / 255.0, 0.0, 0.0, 1.0]);
        }
        im
    }

    #[test]
    fn the_fixed_point_lerp_rounds_like_pmulhrsw() {
        assert_eq!(lerp8(128, 0, 255), 128, "127.5 + 0.5 → 128");
        assert_eq!(lerp8(128, 255, 0), 128, "255 − 127.5 = 127.5 also rounds up");
        assert_eq!(lerp8(0, 17, 200), 17);
        assert_eq!(lerp8(255, 0, 255), 254, "the weight never reaches 1");
        assert_eq!(lerp8(64, 100, 101), 100, "0.25 rounds down");
        assert_eq!(lerp8(128, 100, 101), 101, "0.5 rounds up");
    }

    #[test]
    fn texel_centres_sample_exactly_that_texel() {
        let im = ramp(8);
        for wrap in [Wrap::Repeat, Wrap::ClampToEdge, Wrap::Clamp, Wrap::MirroredRepeat, Wrap::ClampToBorder] {
            let axes = Axes::of(&im, 1, [wrap; 3]);
            for i in 0..8 {
                let s = (i as f32 + 0.5) / 8.0;
                let f = linear_float(&im, &axes, [s, 0.0, 0.0], &[0.0; 4]);
                assert_eq!(f[0], unorm8_to_f32(10 * i as u8), "{wrap:?} texel {i}");
                assert_eq!(nearest(&im, &axes, [s, 0.0, 0.0], &[0.0; 4])[0], f[0]);
                if wrap.is_simple() {
                    assert_eq!(linear_fixed(&im, &axes, [s, 0.0, 0.0])[0], 10 * i as u8);
                }
            }
        }
    }

    #[test]
    fn wraps_outside_zero_to_one() {
        let im = ramp(4);
        let n = |wrap, s: f32| {
            let axes = Axes::of(&im, 1, [wrap; 3]);
            (nearest(&im, &axes, [s, 0.0, 0.0], &[1.0; 4])[0] * 255.0).round() as i32
        };
        assert_eq!(n(Wrap::Repeat, 1.125), 0);
        assert_eq!(n(Wrap::Repeat, -0.125), 30);
        assert_eq!(n(Wrap::ClampToEdge, 7.0), 30);
        assert_eq!(n(Wrap::ClampToEdge, -3.0), 0);
        assert_eq!(n(Wrap::MirroredRepeat, 1.125), 30, "mirrored: 1.125 reads 0.875");
        assert_eq!(n(Wrap::MirroredRepeat, -0.125), 0, "mirrored: −0.125 reads 0.125");
        assert_eq!(n(Wrap::ClampToBorder, 1.2), 255, "the border colour");
        assert_eq!(n(Wrap::ClampToBorder, 0.9), 30);
        // GL_CLAMP with GL_LINEAR blends the edge texel half with the border at s = 1.
        let axes = Axes::of(&im, 1, [Wrap::Clamp; 3]);
        let edge = linear_float(&im, &axes, [1.0, 0.0, 0.0], &[1.0; 4]);
        assert!((edge[0] - (30.0 / 255.0 + 1.0) / 2.0).abs() < 1e-6);
    }

    #[test]
    fn fixed_and_float_linear_agree_within_one_step() {
        let im = ramp(16);
        let axes = Axes::of(&im, 1, [Wrap::Repeat; 3]);
        for k in 0..1000 {
            let s = k as f32 / 997.0 * 3.0 - 1.0;
            let a = linear_fixed(&im, &axes, [s, 0.0, 0.0])[0] as f32;
            let b = linear_float(&im, &axes, [s, 0.0, 0.0], &[0.0; 4])[0] * 255.0;
            // Away from the wrap seam (texels 150 → 0), within a step.
            if (a - b).abs() > 1.0 {
                let u = (s * 16.0 - 0.5).rem_euclid(16.0);
                assert!(u > 15.0, "s = {s}: fixed {a}, float {b}");
            }
        }
    }
}
