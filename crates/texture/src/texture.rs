//! A complete texture, ready to sample: its target, its mipmap levels (per cube face) and its
//! sampler state; and GL's completeness rules that decide whether a set of images is one
//! (OpenGL 1.5 §3.8.10).

use std::sync::Arc;

use crate::cube::{self, FACES};
use crate::filter::{self, Axes};
use crate::format::{BaseFormat, Storage};
use crate::image::Image;
use crate::lod::{self, Lod, Rho, TL};
use crate::sampler::{DepthMode, Filter, MipFilter, Sampler, Wrap};

mod run;
pub use run::{ROW_PIXELS, RowQuads};

/// What kind of texture (GL_TEXTURE_1D, _2D, _3D, _CUBE_MAP).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Target {
    /// One axis: s.
    D1,
    /// Two axes: s, t.
    D2,
    /// Three axes: s, t, r (GL 1.2).
    D3,
    /// Six square 2D faces addressed by a direction (s, t, r) (GL 1.3).
    Cube,
}

impl Target {
    /// The axes of one image of this target (a cube face is 2D).
    #[must_use]
    pub fn dims(self) -> usize {
        match self {
            Target::D1 => 1,
            Target::D2 | Target::Cube => 2,
            Target::D3 => 3,
        }
    }

    /// How many images a level has: six for cube maps, one otherwise.
    #[must_use]
    pub fn faces(self) -> usize {
        if self == Target::Cube { FACES } else { 1 }
    }
}

/// Why a set of images is not a complete texture (GL 1.5 §3.8.10).
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum Incomplete {
    /// The base level is missing or has no texels.
    #[error("the base level is missing or empty")]
    NoBaseLevel,
    /// A level a mipmapping filter needs is missing.
    #[error("mipmap level {0} is missing")]
    MissingLevel(usize),
    /// A level's size is not half the one before it (rounded down, at least 1).
    #[error("mipmap level {0} has the wrong size")]
    WrongSize(usize),
    /// Levels or faces of different formats or borders.
    #[error("mipmap level {0} differs in format or border")]
    Mismatch(usize),
    /// Cube faces that are not square or not all the same size.
    #[error("the cube map's faces are not square and equal")]
    CubeFaces,
}

/// A complete texture.
#[derive(Clone, Debug)]
pub struct Texture {
    target: Target,
    /// `levels[face][level]`, level 0 being the base level.
    levels: Vec<Vec<Arc<Image>>>,
    sampler: Sampler,
    base: BaseFormat,
    /// The base level's size in texels, as floats, for ρ.
    size0: [f32; 3],
    /// Whether linear filtering runs in llvmpipe's 8.8 fixed point (8-bit formats under simple
    /// wraps; cube maps always clamp to the edge).
    fixed: bool,
    wrap: [Wrap; 3],
    border_color: [f32; 4],
}

impl Texture {
    /// The complete texture made of `faces[face][level]`, sampled with `sampler`. Level 0 is
    /// the base level; with a mipmapping filter every level given is used, each half the size
    /// of the one before (rounded down, at least 1), so pass the levels GL's state selects:
    /// base ..= q, which is the whole pyramid down to 1 × 1 ([`level_count`]) unless
    /// GL_TEXTURE_MAX_LEVEL stops it earlier. Without mipmapping only the base level is used.
    ///
    /// # Errors
    /// [`Incomplete`] when the images do not make a complete texture of `target`.
    pub fn new(target: Target, faces: Vec<Vec<Arc<Image>>>, sampler: Sampler) -> Result<Texture, Incomplete> {
        let n_levels = check_complete(target, &faces, sampler.mip_filter != MipFilter::None)?;
        let levels: Vec<Vec<Arc<Image>>> = faces.into_iter().map(|f| f.into_iter().take(n_levels).collect()).collect();
        let base_image = &levels[0][0];
        let format = base_image.format();
        let dims = target.dims();
        // Cube maps wrap as CLAMP_TO_EDGE whatever the state says (Gallium ignores cube wraps,
        // and without seamless filtering that is what llvmpipe samples).
        let wrap = if target == Target::Cube { [Wrap::ClampToEdge; 3] } else { sampler.wrap };
        let fixed = format.storage() == Storage::Unorm8 && wrap[..dims].iter().all(|w| w.is_simple());
        let base = format.base();
        let border = sampler.border_color.map(|c| if c.is_nan() { 0.0 } else { c.clamp(0.0, 1.0) });
        let border_color = if base == BaseFormat::Depth { border } else { base.expand(border) };
        Ok(Texture {
            target,
            size0: [base_image.width() as f32, base_image.height() as f32, base_image.depth() as f32],
            levels,
            sampler,
            base,
            fixed,
            wrap,
            border_color,
        })
    }

    /// The target.
    #[must_use]
    pub fn target(&self) -> Target {
        self.target
    }

    /// The base internal format (what the texture environment reads beside the colour).
    #[must_use]
    pub fn base_format(&self) -> BaseFormat {
        self.base
    }

    /// The sampler state.
    #[must_use]
    pub fn sampler(&self) -> &Sampler {
        &self.sampler
    }

    /// Whether sampling needs the coordinates of the fragment's whole quad (for λ).
    #[must_use]
    pub fn needs_quad(&self) -> bool {
        self.sampler.needs_lod()
    }

    /// The texture at the coordinates of pixel `me` of a 2×2 quad: `quad[p]` = (s, t, r)
    /// (divided by q) at the quad's pixel p in llvmpipe's order (top left, top right, bottom
    /// left, bottom right of the quad in top-down framebuffer order; see [`crate::lod`]).
    /// When [`Texture::needs_quad`] is false only `quad[me]` is read. The result is RGBA in
    /// [0, 1], expanded by the base format (depth textures by GL_DEPTH_TEXTURE_MODE).
    #[must_use]
    pub fn sample(&self, quad: &[[f32; 3]; 4], me: usize) -> [f32; 4] {
        if self.target == Target::Cube {
            return self.sample_cube(quad, me);
        }
        let dims = self.target.dims();
        let lod = if self.sampler.needs_lod() {
            let rho = Rho::from_quad(dims, self.size0, quad);
            lod::select(rho, &self.sampler, self.levels[0].len() - 1)
        } else {
            Lod { level0: 0, level1: 0, weight: 0.0, minified: false }
        };
        self.filter_levels(0, quad[me], &lod)
    }

    /// The texture at `coord` = (s, t, r) with an explicit λ (after bias), for callers without
    /// screen-space quads (scene materials in the ray tracers): GL's sampling with the given
    /// level of detail, llvmpipe's arithmetic.
    #[must_use]
    pub fn sample_lod(&self, coord: [f32; 3], lambda: f32) -> [f32; 4] {
        let rho = Rho { value: (2.0 * lambda).exp2(), squared: true };
        let lod = lod::select(rho, &Sampler { lod_bias: 0.0, ..self.sampler }, self.levels[0].len() - 1);
        if self.target == Target::Cube {
            let f = cube::face_coords(coord);
            return self.filter_levels(f.face, [f.s, f.t, 0.0], &lod);
        }
        self.filter_levels(0, coord, &lod)
    }

    fn sample_cube(&self, quad: &[[f32; 3]; 4], me: usize) -> [f32; 4] {
        if !self.sampler.needs_lod() {
            let f = cube::face_coords(quad[me]);
            let lod = Lod { level0: 0, level1: 0, weight: 0.0, minified: false };
            return self.filter_levels(f.face, [f.s, f.t, 0.0], &lod);
        }
        // Per-pixel λ on each pixel's own face; llvmpipe's AoS path chooses minification or
        // magnification for the whole quad by its top-left pixel.
        let last = self.levels[0].len() - 1;
        let at = |p: usize| {
            let (f, dx, dy) = cube::face_coords_with_derivatives(quad, p);
            let rho = Rho::from_derivatives(2, self.size0, [dx[0], dx[1], 0.0], [dy[0], dy[1], 0.0]);
            (f, lod::select(rho, &self.sampler, last))
        };
        let (f, mut lod) = at(me);
        if me != TL && self.fixed && self.sampler.min_filter != self.sampler.mag_filter {
            lod.minified = at(TL).1.minified;
        }
        self.filter_levels(f.face, [f.s, f.t, 0.0], &lod)
    }

    /// The filter, the mipmap filter and the levels that `lod` chooses: the minification
    /// filter with mipmapping when minified (or when both filters are the same), otherwise the
    /// magnification filter on the base level.
    fn choose(&self, lod: &Lod) -> Choice {
        let (filter, mip) = if lod.minified || self.sampler.min_filter == self.sampler.mag_filter {
            (self.sampler.min_filter, self.sampler.mip_filter)
        } else {
            (self.sampler.mag_filter, MipFilter::None)
        };
        let (level0, level1, weight) = match mip {
            MipFilter::None => (0, 0, 0.0),
            _ => (lod.level0, lod.level1, lod.weight),
        };
        Choice { filter, mip, level0, level1, weight }
    }

    /// Filters face `face` at `st` on the levels `lod` chose.
    fn filter_levels(&self, face: usize, st: [f32; 3], lod: &Lod) -> [f32; 4] {
        let Choice { filter, mip, level0: l0, level1: l1, weight: w } = self.choose(lod);
        let levels = &self.levels[face];
        let color = if self.fixed && self.base != BaseFormat::Depth {
            let one = |l: usize| self.filter_fixed(&levels[l], filter, st);
            let c0 = one(l0);
            let c = if mip == MipFilter::Linear { filter::mip_lerp_fixed(w, c0, one(l1)) } else { c0 };
            filter::to_f32(c)
        } else {
            let one = |l: usize| self.filter_float(&levels[l], filter, st);
            let c0 = one(l0);
            if mip == MipFilter::Linear { filter::mip_lerp_float(w, c0, one(l1)) } else { c0 }
        };
        if self.base == BaseFormat::Depth { self.depth_color(color[0]) } else { color }
    }

    fn filter_fixed(&self, image: &Image, filter: Filter, st: [f32; 3]) -> [u8; 4] {
        let axes = Axes::of(image, self.target.dims(), self.wrap);
        match filter {
            Filter::Nearest => {
                let c = filter::nearest(image, &axes, st, &self.border_color);
                c.map(|x| crate::format::float_to_unorm(x, 255) as u8)
            }
            Filter::Linear => filter::linear_fixed(image, &axes, st),
        }
    }

    fn filter_float(&self, image: &Image, filter: Filter, st: [f32; 3]) -> [f32; 4] {
        let axes = Axes::of(image, self.target.dims(), self.wrap);
        if self.base == BaseFormat::Depth {
            return self.filter_depth(image, &axes, filter, st);
        }
        match filter {
            Filter::Nearest => filter::nearest(image, &axes, st, &self.border_color),
            Filter::Linear => filter::linear_float(image, &axes, st, &self.border_color),
        }
    }

    /// A depth texture: each texel's depth, or with GL_COMPARE_R_TO_TEXTURE the result 0 or 1
    /// of comparing r (clamped to [0, 1]) with it, filtered (GL 1.5 §3.8.14), in the red
    /// component.
    fn filter_depth(&self, image: &Image, axes: &Axes, filter: Filter, st: [f32; 3]) -> [f32; 4] {
        let r = st[2].clamp(0.0, 1.0);
        let compare = self.sampler.compare;
        // Filter a copy whose texels hold the values to blend; the comparison comes first.
        let value = |d: f32| compare.map_or(d, |f| if f.passes(r, d) { 1.0 } else { 0.0 });
        let border = value(self.border_color[0]);
        let probe = DepthProbe { image, value: &value };
        let v = match filter {
            Filter::Nearest => probe.nearest(axes, st, border),
            Filter::Linear => probe.linear(axes, st, border),
        };
        [v, v, v, 1.0]
    }

    /// A filtered depth (or comparison result) as a colour by GL_DEPTH_TEXTURE_MODE.
    fn depth_color(&self, d: f32) -> [f32; 4] {
        match self.sampler.depth_mode {
            DepthMode::Luminance => [d, d, d, 1.0],
            DepthMode::Intensity => [d; 4],
            DepthMode::Alpha => [0.0, 0.0, 0.0, d],
        }
    }

    /// The images, `[face][level]` from the base level.
    #[must_use]
    pub fn levels(&self) -> &[Vec<Arc<Image>>] {
        &self.levels
    }
}

/// What a fragment's λ chooses ([`Texture::choose`]).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Choice {
    filter: Filter,
    mip: MipFilter,
    level0: usize,
    level1: usize,
    /// The weight of `level1` (LINEAR mipmapping).
    weight: f32,
}

/// Filtering of depth values through a per-texel function (the comparison).
struct DepthProbe<'a> {
    image: &'a Image,
    value: &'a dyn Fn(f32) -> f32,
}

impl DepthProbe<'_> {
    fn at(&self, i: i32, j: i32, k: i32, border: f32) -> f32 {
        self.image.index(i, j, k).map_or(border, |at| (self.value)(self.image.depth_at(at)))
    }

    fn nearest(&self, axes: &Axes, st: [f32; 3], border: f32) -> f32 {
        // The index arithmetic of colour textures, on a one-component image.
        let probe = filter::nearest_indices(axes, st);
        self.at(probe[0], probe[1], probe[2], border)
    }

    fn linear(&self, axes: &Axes, st: [f32; 3], border: f32) -> f32 {
        let (i, w) = filter::linear_indices(axes, st);
        let lerp = |w: f32, a: f32, b: f32| w.mul_add(b - a, a);
        let row = |y: i32, z: i32| lerp(w[0], self.at(i[0].0, y, z, border), self.at(i[0].1, y, z, border));
        match axes.dims {
            1 => row(0, 0),
            2 => lerp(w[1], row(i[1].0, 0), row(i[1].1, 0)),
            _ => {
                let plane = |z: i32| lerp(w[1], row(i[1].0, z), row(i[1].1, z));
                lerp(w[2], plane(i[2].0), plane(i[2].1))
            }
        }
    }
}

/// Checks GL's completeness rules and returns how many levels the texture uses (1 without
/// mipmapping).
fn check_complete(target: Target, faces: &[Vec<Arc<Image>>], mipmapped: bool) -> Result<usize, Incomplete> {
    if faces.len() != target.faces() || faces.iter().any(Vec::is_empty) {
        return Err(Incomplete::NoBaseLevel);
    }
    let base = &faces[0][0];
    if base.is_empty() {
        return Err(Incomplete::NoBaseLevel);
    }
    if target == Target::Cube {
        for f in faces {
            let b = &f[0];
            if b.width() != b.height() || b.width() != base.width() {
                return Err(Incomplete::CubeFaces);
            }
            if b.format() != base.format() || b.border() != base.border() {
                return Err(Incomplete::Mismatch(0));
            }
        }
    }
    if !mipmapped {
        return Ok(1);
    }
    let n_levels = faces[0].len();
    let size = [base.width(), base.height(), base.depth()];
    let dims = target.dims();
    if n_levels > level_count(size, dims) {
        return Err(Incomplete::WrongSize(level_count(size, dims)));
    }
    for f in faces {
        if f.len() != n_levels {
            return Err(Incomplete::MissingLevel(f.len().min(n_levels)));
        }
        for (level, im) in f.iter().enumerate().skip(1) {
            let want: [u32; 3] = std::array::from_fn(|a| if a < dims { (size[a] >> level).max(1) } else { 1 });
            if [im.width(), im.height(), im.depth()] != want {
                return Err(Incomplete::WrongSize(level));
            }
            if im.format() != base.format() || im.border() != base.border() {
                return Err(Incomplete::Mismatch(level));
            }
        }
    }
    Ok(n_levels)
}

/// How many levels a full mipmap pyramid of a base level of `size` (on `dims` axes) has.
#[must_use]
pub fn level_count(size: [u32; 3], dims: usize) -> usize {
    1 + size[..dims].iter().map(|&n| 31 - n.max(1).leading_zeros()).max().unwrap_or(0) as usize
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::format::Format;

    fn checker(n: u32, levels: bool) -> Vec<Vec<Arc<Image>>> {
        let mut out = Vec::new();
        let mut size = n;
        loop {
            let mut im = Image::new(Format::Rgba8, 2, size, size, 1, 0).expect("valid");
            for j in 0..size {
                for i in 0..size {
                    let v = if (i + j) % 2 == 0 { 1.0 } else { 0.0 };
                    im.set(i as i32, j as i32, 0, [v, v, v, 1.0]);
                }
            }
            out.push(Arc::new(im));
            if !levels || size == 1 {
                break;
            }
            size /= 2;
        }
        vec![out]
    }

    fn flat(quad_coord: [f32; 3]) -> [[f32; 3]; 4] {
        [quad_coord; 4]
    }

    #[test]
    fn mipmapping_needs_every_level_down_to_one_texel() {
        let s = Sampler::new(Filter::Linear, MipFilter::Linear, Filter::Linear, Wrap::Repeat);
        assert!(Texture::new(Target::D2, checker(8, true), s).is_ok());
        let mut partial = checker(8, true);
        partial[0].truncate(3);
        assert!(Texture::new(Target::D2, partial, s).is_ok(), "levels 0-2 (GL_TEXTURE_MAX_LEVEL 2)");
        let mut gap = checker(8, true);
        gap[0].remove(1);
        assert_eq!(Texture::new(Target::D2, gap, s).err(), Some(Incomplete::WrongSize(1)));
        let plain = Sampler::new(Filter::Linear, MipFilter::None, Filter::Linear, Wrap::Repeat);
        assert!(Texture::new(Target::D2, checker(8, false), plain).is_ok(), "no mipmaps needed");
        let odd = vec![vec![
            Arc::new(Image::new(Format::Rgba8, 2, 5, 3, 1, 0).expect("valid")),
            Arc::new(Image::new(Format::Rgba8, 2, 2, 1, 1, 0).expect("valid")),
            Arc::new(Image::new(Format::Rgba8, 2, 1, 1, 1, 0).expect("valid")),
        ]];
        assert!(Texture::new(Target::D2, odd, s).is_ok(), "sizes halve, rounded down");
    }

    #[test]
    fn magnified_texel_centres_read_their_texel_and_minified_quads_read_smaller_levels() {
        let s = Sampler::new(Filter::Nearest, MipFilter::Nearest, Filter::Nearest, Wrap::Repeat);
        let t = Texture::new(Target::D2, checker(8, true), s).expect("complete");
        let c = t.sample(&flat([0.5 / 8.0, 0.5 / 8.0, 0.0]), 0);
        assert_eq!(c, [1.0; 4]);
        let c = t.sample(&flat([1.5 / 8.0, 0.5 / 8.0, 0.0]), 0);
        assert_eq!(c, [0.0, 0.0, 0.0, 1.0]);
        // A quad that steps 8 texels a pixel: level 3 (1 × 1), whose one texel is the base's
        // texel (0, 0) of the 8 × 8 checker after eight halvings: white here (all levels are
        // checkers of their own).
        let step = 1.0;
        let quad = [[0.01, 0.01, 0.0], [0.01 + step, 0.01, 0.0], [0.01, 0.01 + step, 0.0], [step, step, 0.0]];
        assert_eq!(t.sample(&quad, 0), [1.0; 4]);
    }

    #[test]
    fn explicit_lod_picks_levels_like_quads() {
        let s = Sampler::new(Filter::Linear, MipFilter::Linear, Filter::Linear, Wrap::Repeat);
        let t = Texture::new(Target::D2, checker(16, true), s).expect("complete");
        let coord = [0.3, 0.7, 0.0];
        let step = 4.0 / 16.0;
        let quad = [coord, [coord[0] + step, coord[1], 0.0], [coord[0], coord[1] + step, 0.0], coord];
        assert_eq!(t.sample(&quad, 0), t.sample_lod(coord, 2.0));
    }
}
