//! Sampling a run of fragments along one row at once ([`Texture::sample_row`]), for the GL
//! forward path, which shades whole runs. [`Texture::sample`] at each fragment is the
//! reference and `sample_row` returns the same bits (the tests compare them over every filter,
//! mipmap filter and wrap, on power-of-two and other sizes).
//!
//! The work a fragment shares with its neighbours is done once: λ and the filter choice once
//! per 2×2 quad (every pixel of a quad has the same ρ), and a level's addressing once per
//! stretch of quads that read the same levels. The fast case is the common one, 2D textures of
//! 8-bit texels without a border under REPEAT or CLAMP_TO_EDGE (llvmpipe's fixed-point filter,
//! [`crate::filter::linear_fixed`]): its pixels are filtered in lanes, the texel indices and
//! weights with the filter's own per-axis functions, the lerps on planes of components, so that
//! the arithmetic vectorises (compiled per instruction set, [`illum_core::multiversion!`]).
//! Every other texture goes through [`Texture::sample`] fragment by
//! fragment.

use std::ops::Range;

use illum_core::isa::Isa;

use super::{Choice, Texture};
use crate::filter;
use crate::format::BaseFormat;
use crate::image::{Image, Texels, unorm8_to_f32};
use crate::lod::{self, Lod, Rho};
use crate::sampler::{Filter, MipFilter, Wrap};
use crate::texture::Target;

/// Most pixels a row run may have.
pub const ROW_PIXELS: usize = 64;

/// The texture coordinates of a run of fragments on one row, in their 2×2 quads, by column:
/// column `c` is the `c`-th pixel from the left of the run's first quad, and the run's pixel
/// `j` is column `first + j` of the quads' top row, or of their bottom row when `on_bottom`.
#[derive(Clone, Copy, Debug)]
pub struct RowQuads<'a> {
    /// s, t and r (divided by q) on the quads' top row: `top[a][c]`.
    pub top: [&'a [f32]; 3],
    /// The same on their bottom row. Without [`Texture::needs_quad`] only the run's own row
    /// is read (the other may be given as the same slices).
    pub bottom: [&'a [f32]; 3],
    /// The column of the run's first pixel: 0 (a quad's left) or 1 (its right).
    pub first: usize,
    /// Whether the run lies on the quads' bottom row.
    pub on_bottom: bool,
}

impl RowQuads<'_> {
    /// The coordinates of quad `q` in the order of [`crate::lod`] (TL, TR, BL, BR).
    #[inline]
    #[must_use]
    pub fn quad(&self, q: usize) -> [[f32; 3]; 4] {
        let at = |row: &[&[f32]; 3], c: usize| [row[0][c], row[1][c], row[2][c]];
        [at(&self.top, 2 * q), at(&self.top, 2 * q + 1), at(&self.bottom, 2 * q), at(&self.bottom, 2 * q + 1)]
    }

    /// The quad of the run's pixel `j` and the pixel's place in it (TL, TR, BL or BR).
    #[inline]
    #[must_use]
    pub fn pixel(&self, j: usize) -> (usize, usize) {
        let c = self.first + j;
        (c / 2, (c & 1) + if self.on_bottom { 2 } else { 0 })
    }

    /// The run's own row.
    fn own(&self) -> &[&[f32]; 3] {
        if self.on_bottom { &self.bottom } else { &self.top }
    }
}

/// One level of a fast-case texture: its 8-bit texels, row after row, and its size.
struct Level<'a> {
    texels: &'a [[u8; 4]],
    width: i32,
    height: i32,
}

impl Level<'_> {
    /// The level `image` (of the fast case: 8-bit texels, at least one; another image reads as
    /// one black texel).
    fn of(image: &Image) -> Level<'_> {
        let texels = match image.texels() {
            Texels::Unorm8(t) if !t.is_empty() => &t[..],
            _ => &[[0; 4]],
        };
        Level { texels, width: image.width() as i32, height: image.height() as i32 }
    }

    /// The storage index of the texel at row-major offset `k`, which the wraps of the fast case
    /// keep inside the level (clamped all the same, so that no index is out of bounds).
    #[inline(always)]
    fn index(&self, k: i32) -> usize {
        (k.max(0) as usize).min(self.texels.len() - 1)
    }

    /// [`Level::index`] as 32 bits (the offset is an i32), which halves the lanes' width.
    #[inline(always)]
    fn index32(&self, k: i32) -> u32 {
        (k.max(0) as u32).min(u32::try_from(self.texels.len() - 1).unwrap_or(u32::MAX))
    }

    /// Texel (i, j).
    #[inline(always)]
    fn at(&self, i: i32, j: i32) -> [u8; 4] {
        self.texels[self.index(j * self.width + i)]
    }

    /// GL_NEAREST or GL_LINEAR at the pixels `r` of `s` and `t` into those of the planes of
    /// components `out` (`out[channel][pixel]`): [`filter::nearest`] and
    /// [`filter::linear_fixed`] in lanes.
    #[inline(always)]
    fn filter(&self, filter: Filter, wrap: [Wrap; 2], s: &[f32], t: &[f32], r: Range<usize>, out: &mut Planes) {
        // Bounds the compiler can see, so that the loops run in lanes without checks.
        let end = r.end.min(ROW_PIXELS).min(s.len()).min(t.len());
        let (r, s, t) = (r.start.min(end)..end, &s[..end], &t[..end]);
        match filter {
            Filter::Nearest => {
                let mut i = [0i32; ROW_PIXELS];
                let mut j = [0i32; ROW_PIXELS];
                for k in r.clone() {
                    i[k] = filter::nearest_index(s[k], self.width, wrap[0], 0);
                    j[k] = filter::nearest_index(t[k], self.height, wrap[1], 0);
                }
                for k in r.clone() {
                    let c = self.at(i[k], j[k]);
                    for ch in 0..4 {
                        out[ch][k] = i32::from(c[ch]);
                    }
                }
            }
            Filter::Linear => {
                // The four texels' storage indices, then the texels as packed words, then
                // each component's two lerps in s and the one in t.
                let mut at = [[0u32; ROW_PIXELS]; 4];
                let [mut i0, mut i1, mut ws, mut j0, mut j1, mut wt] = [[0i32; ROW_PIXELS]; 6];
                axis_run(s, self.width, wrap[0], r.clone(), [&mut i0, &mut i1, &mut ws]);
                axis_run(t, self.height, wrap[1], r.clone(), [&mut j0, &mut j1, &mut wt]);
                for k in r.clone() {
                    let (row0, row1) = (j0[k] * self.width, j1[k] * self.width);
                    at[0][k] = self.index32(row0 + i0[k]);
                    at[1][k] = self.index32(row0 + i1[k]);
                    at[2][k] = self.index32(row1 + i0[k]);
                    at[3][k] = self.index32(row1 + i1[k]);
                }
                let mut words = [[0u32; ROW_PIXELS]; 4];
                for (w, a) in words.iter_mut().zip(&at) {
                    for k in r.clone() {
                        w[k] = u32::from_le_bytes(self.texels[a[k] as usize]);
                    }
                }
                let [c00, c10, c01, c11] = &words;
                for (ch, plane) in out.iter_mut().enumerate() {
                    let part = |w: u32| ((w >> (8 * ch)) & 255) as i32;
                    for k in r.clone() {
                        let lo = lerp_i(ws[k], part(c00[k]), part(c10[k]));
                        let hi = lerp_i(ws[k], part(c01[k]), part(c11[k]));
                        plane[k] = lerp_i(wt[k], lo, hi);
                    }
                }
            }
        }
    }
}

/// [`filter::linear_fixed_axis`] at the pixels `r` of `s` along an axis of `n` texels: the
/// first texel, the second and the weight, each in its own lanes. The wrap's case is chosen
/// once, outside the loop.
#[inline(always)]
fn axis_run(s: &[f32], n: i32, wrap: Wrap, r: Range<usize>, out: [&mut [i32; ROW_PIXELS]; 3]) {
    let [a, b, w] = out;
    let mut each = |wrap: Wrap| {
        for k in r.clone() {
            let (x, y, z) = filter::linear_fixed_axis(s[k], n, wrap);
            (a[k], b[k], w[k]) = (x, y, z as i32);
        }
    };
    match wrap {
        Wrap::Repeat => each(Wrap::Repeat),
        Wrap::ClampToEdge => each(Wrap::ClampToEdge),
        other => each(other),
    }
}

/// Components of a run's pixels as planes: `[channel][pixel]`, 8-bit values.
type Planes = [[i32; ROW_PIXELS]; 4];

/// [`filter::lerp8`] on values widened to i32 (the same integers: `a + ((w (b − a) + 128) >> 8)` with
/// an arithmetic shift).
#[inline(always)]
fn lerp_i(w: i32, a: i32, b: i32) -> i32 {
    a + ((w * (b - a) + 128) >> 8)
}

impl Texture {
    /// The texture at each fragment of a row run: `out[j]` is [`Texture::sample`] at the run's
    /// pixel `j` ([`RowQuads::pixel`]), bit for bit. At most [`ROW_PIXELS`] pixels.
    pub fn sample_row(&self, row: &RowQuads<'_>, out: &mut [[f32; 4]]) {
        self.sample_row_with(Isa::detect(), row, out);
    }

    /// [`Texture::sample_row`] with the instructions of `isa` (the same bits on each).
    pub fn sample_row_with(&self, isa: Isa, row: &RowQuads<'_>, out: &mut [[f32; 4]]) {
        assert!(out.len() <= ROW_PIXELS, "a row run has at most {ROW_PIXELS} pixels");
        if !self.is_fast_2d() {
            for (j, o) in out.iter_mut().enumerate() {
                let (q, me) = row.pixel(j);
                *o = self.sample(&row.quad(q), me);
            }
            return;
        }
        sample_fast(isa, self, row, out);
    }

    /// [`Texture::sample_row`]'s fast case.
    #[inline(always)]
    fn sample_fast(&self, row: &RowQuads<'_>, out: &mut [[f32; 4]]) {
        let n = out.len();
        let images = &self.levels[0];
        let last = images.len() - 1;
        // The choice of each of the run's quads.
        let quads = (row.first + n).div_ceil(2);
        let fixed = self.choose(&Lod { level0: 0, level1: 0, weight: 0.0, minified: false });
        let mut choices = [fixed; ROW_PIXELS / 2 + 1];
        if self.sampler.needs_lod() {
            for (q, c) in choices.iter_mut().enumerate().take(quads) {
                let rho = Rho::from_quad(2, self.size0, &row.quad(q));
                *c = self.choose(&lod::select(rho, &self.sampler, last));
            }
        }
        let own = row.own();
        let (s, t) = (&own[0][row.first..row.first + n], &own[1][row.first..row.first + n]);
        debug_assert!(s.len() == n && t.len() == n);
        let wrap = [self.wrap[0], self.wrap[1]];
        let mut c0: Planes = [[0; ROW_PIXELS]; 4];
        let mut c1: Planes = [[0; ROW_PIXELS]; 4];
        let mut weight = [0i32; ROW_PIXELS];
        // Stretches of pixels whose quads read the same levels with the same filters.
        let mut j = 0;
        while j < n {
            let c = choices[row.pixel(j).0];
            let mut end = j + 1;
            while end < n && same_levels(&choices[row.pixel(end).0], &c) {
                end += 1;
            }
            let r = j..end.min(ROW_PIXELS);
            Level::of(&images[c.level0]).filter(c.filter, wrap, s, t, r.clone(), &mut c0);
            if c.mip == MipFilter::Linear {
                Level::of(&images[c.level1]).filter(c.filter, wrap, s, t, r.clone(), &mut c1);
                for k in r.clone() {
                    // filter::mip_lerp_fixed: the weight truncated to 8 bits, no blend at 0.
                    weight[k] = (choices[row.pixel(k).0].weight * 256.0) as i32;
                }
                for ch in 0..4 {
                    for k in r.clone() {
                        let w = weight[k];
                        if w > 0 {
                            c0[ch][k] = lerp_i(w & 255, c0[ch][k], c1[ch][k]);
                        }
                    }
                }
            }
            j = end;
        }
        for (k, o) in out.iter_mut().enumerate() {
            *o = std::array::from_fn(|ch| unorm8_to_f32(c0[ch][k] as u8));
        }
    }

    /// Whether [`Texture::sample_row`] takes the fast case: a 2D colour texture filtered in 8.8
    /// fixed point whose levels have no border.
    fn is_fast_2d(&self) -> bool {
        self.target == Target::D2
            && self.fixed
            && self.base != BaseFormat::Depth
            && self.levels[0].iter().all(|l| l.border() == 0 && matches!(l.texels(), Texels::Unorm8(_)))
    }
}

illum_core::multiversion! {
    /// [`Texture::sample_fast`] compiled for `isa`.
    fn sample_fast(isa: Isa, texture: &Texture, row: &RowQuads<'_>, out: &mut [[f32; 4]]) {
        texture.sample_fast(row, out);
    }
}

/// Whether two quads' choices read the same levels with the same filters (their mipmap
/// weights may differ).
fn same_levels(a: &Choice, b: &Choice) -> bool {
    a.filter == b.filter && a.mip == b.mip && a.level0 == b.level0 && a.level1 == b.level1
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;
    use crate::format::Format;
    use crate::lod::{BL, BR, TL, TR};
    use crate::sampler::Sampler;

    /// A pseudo-random texture of `w` × `h` texels with its whole mipmap pyramid.
    fn texture(w: u32, h: u32, sampler: Sampler, format: Format) -> Texture {
        let mut levels = Vec::new();
        let (mut lw, mut lh, mut seed) = (w, h, 0x9e37_79b9u32);
        loop {
            let mut im = Image::new(format, 2, lw, lh, 1, 0).expect("valid size");
            for j in 0..lh as i32 {
                for i in 0..lw as i32 {
                    let mut c = [0.0; 4];
                    for x in &mut c {
                        seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
                        *x = (seed >> 24) as f32 / 255.0;
                    }
                    im.set(i, j, 0, c);
                }
            }
            levels.push(Arc::new(im));
            if lw == 1 && lh == 1 {
                break;
            }
            (lw, lh) = ((lw / 2).max(1), (lh / 2).max(1));
        }
        Texture::new(Target::D2, vec![levels], sampler).expect("complete")
    }

    /// Coordinates on the two rows of `cols` columns under a map whose scale grows along the
    /// row (so that λ crosses several levels), offset by `o`: `[row][axis][column]`.
    fn rows(cols: usize, scale: f32, o: [f32; 2]) -> [[Vec<f32>; 3]; 2] {
        let at = |x: f32, y: f32| {
            let k = scale * (1.0 + x * 0.18);
            [o[0] + x * k * 0.013, o[1] + y * k * 0.011 + x * 0.002, 0.0]
        };
        std::array::from_fn(|y| std::array::from_fn(|a| (0..cols).map(|c| at(c as f32, y as f32)[a]).collect()))
    }

    fn check(t: &Texture, what: &str) {
        for (scale, o) in [(0.3, [0.1, 0.2]), (1.0, [-3.7, 2.05]), (4.0, [0.5, -0.25]), (40.0, [7.3, 1.1])] {
            let coords = rows(ROW_PIXELS + 2, scale, o);
            let slices = |y: usize| [&coords[y][0][..], &coords[y][1][..], &coords[y][2][..]];
            for (first, on_bottom, n) in [(0, false, 64), (1, false, 64), (0, true, 7), (1, true, 30)] {
                let row = RowQuads { top: slices(0), bottom: slices(1), first, on_bottom };
                for isa in Isa::available() {
                    let mut out = vec![[0.0; 4]; n];
                    t.sample_row_with(isa, &row, &mut out);
                    for (j, got) in out.iter().enumerate() {
                        let (q, me) = row.pixel(j);
                        let want = t.sample(&row.quad(q), me);
                        let at = format!("{what}: {isa:?}, scale {scale}, pixel {j}");
                        assert_eq!(got.map(f32::to_bits), want.map(f32::to_bits), "{at}");
                    }
                }
            }
        }
    }

    #[test]
    fn rows_sample_what_each_fragment_samples_bit_for_bit() {
        let filters = [Filter::Nearest, Filter::Linear];
        let mips = [MipFilter::None, MipFilter::Nearest, MipFilter::Linear];
        for (w, h) in [(16, 16), (8, 32), (12, 5)] {
            for wrap in [Wrap::Repeat, Wrap::ClampToEdge, Wrap::MirroredRepeat, Wrap::ClampToBorder] {
                for min in filters {
                    for mag in filters {
                        for mip in mips {
                            let s = Sampler::new(min, mip, mag, wrap);
                            let t = texture(w, h, s, Format::Rgba8);
                            check(&t, &format!("{w}x{h} {wrap:?} min {min:?} mag {mag:?} mip {mip:?}"));
                        }
                    }
                }
            }
        }
        // Outside the fast case: wider texels go fragment by fragment.
        let s = Sampler::new(Filter::Linear, MipFilter::Linear, Filter::Linear, Wrap::Repeat);
        check(&texture(16, 8, s, Format::Rgba16), "rgba16");
    }

    #[test]
    fn the_fast_case_is_2d_8_bit_textures_under_simple_wraps() {
        let s = |wrap| Sampler::new(Filter::Linear, MipFilter::None, Filter::Linear, wrap);
        assert!(texture(4, 4, s(Wrap::Repeat), Format::Rgba8).is_fast_2d());
        assert!(texture(4, 4, s(Wrap::ClampToEdge), Format::Rgba8).is_fast_2d());
        assert!(!texture(4, 4, s(Wrap::ClampToBorder), Format::Rgba8).is_fast_2d());
        assert!(!texture(4, 4, s(Wrap::Repeat), Format::Rgba16).is_fast_2d());
    }

    #[test]
    fn pixels_of_a_row_fall_in_quads_two_by_two() {
        let c: Vec<f32> = (0..6).map(|c| c as f32).collect();
        let d: Vec<f32> = (0..6).map(|c| 10.0 + c as f32).collect();
        let top = RowQuads { top: [&c, &c, &c], bottom: [&d, &d, &d], first: 1, on_bottom: false };
        assert_eq!([top.pixel(0), top.pixel(1), top.pixel(2)], [(0, TR), (1, TL), (1, TR)]);
        assert_eq!(top.quad(1).map(|p| p[0]), [2.0, 3.0, 12.0, 13.0]);
        let bottom = RowQuads { on_bottom: true, first: 0, ..top };
        assert_eq!([bottom.pixel(0), bottom.pixel(1), bottom.pixel(2)], [(0, BL), (0, BR), (1, BL)]);
    }
}
