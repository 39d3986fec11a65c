//! Mipmap generation (GL_GENERATE_MIPMAP, GL 1.4 §3.8.8): each level from the one above it.
//!
//! GL leaves the filter to the implementation ("a 2 × 2 box filter or equivalent"). Mesa on
//! llvmpipe blits each level from the one above with GL_LINEAR at the new level's texel
//! centres, clamped to the edge (`util_gen_mipmap`), so for even sizes every new texel is the
//! bilinear blend, at weights ½, of a 2 × 2 block (2 × 2 × 2 in 3D), rounded as llvmpipe's
//! sampler rounds. This does the same through this crate's sampler.

use std::sync::Arc;

use crate::format::Storage;
use crate::image::{Image, ImageError};
use crate::sampler::{Filter, MipFilter, Sampler, Wrap};
use crate::texture::{Target, Texture};

/// The level below `image`: half its size on each axis it has (rounded down, at least 1),
/// each texel the blend of the texels of `image` around its centre.
///
/// # Errors
/// None in practice (the new image is smaller); an [`ImageError`] is passed on.
pub fn next_level(image: &Image) -> Result<Image, ImageError> {
    let dims = image.dims();
    let half = |n: u32, axis: u8| if axis <= dims { (n / 2).max(1) } else { n };
    let (w, h, d) = (half(image.width(), 1), half(image.height(), 2), half(image.depth(), 3));
    let mut out = Image::new(image.format(), dims, w, h, d, image.border())?;
    let target = match dims {
        1 => Target::D1,
        2 => Target::D2,
        _ => Target::D3,
    };
    let sampler = Sampler::new(Filter::Linear, MipFilter::None, Filter::Linear, Wrap::ClampToEdge);
    let source = Texture::new(target, vec![vec![Arc::new(image.clone())]], sampler)
        .map_err(|_| ImageError::InvalidSize { width: w, height: h, depth: d, border: image.border() })?;
    let fixed = image.format().storage() == Storage::Unorm8;
    for k in 0..d {
        for j in 0..h {
            for i in 0..w {
                let st = [(i as f32 + 0.5) / w as f32, (j as f32 + 0.5) / h as f32, (k as f32 + 0.5) / d as f32];
                let c = source.sample(&[st; 4], 0);
                // Depth textures sample as (d, d, d, 1); 8-bit results are exact steps.
                let c = if fixed { c } else { c.map(|x| x.clamp(0.0, 1.0)) };
                out.set(i as i32, j as i32, k as i32, c);
            }
        }
    }
    Ok(out)
}

/// Every level below `base` down to 1 × 1 (× 1), in order.
///
/// # Errors
/// As [`next_level`].
pub fn generate(base: &Image) -> Result<Vec<Image>, ImageError> {
    let mut levels = Vec::new();
    let mut current = base.clone();
    while current.width() > 1 || current.height() > 1 || current.depth() > 1 {
        let next = next_level(&current)?;
        levels.push(next.clone());
        current = next;
    }
    Ok(levels)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::filter::lerp8;
    use crate::format::Format;

    #[test]
    fn even_levels_average_two_by_two_blocks_with_llvmpipes_rounding() {
        let mut im = Image::new(Format::Luminance8, 2, 4, 2, 1, 0).expect("valid");
        let v = [[0u8, 255, 10, 11], [255, 255, 20, 21]];
        for (j, row) in v.iter().enumerate() {
            for (i, &x) in row.iter().enumerate() {
                im.set(i as i32, j as i32, 0, [f32::from(x) / 255.0, 0.0, 0.0, 1.0]);
            }
        }
        let next = next_level(&im).expect("valid");
        assert_eq!((next.width(), next.height()), (2, 1));
        let want = |a: u8, b: u8, c: u8, d: u8| lerp8(128, lerp8(128, a, b), lerp8(128, c, d));
        assert_eq!(next.texel8(0)[0], want(0, 255, 255, 255));
        assert_eq!(next.texel8(1)[0], want(10, 11, 20, 21));
        assert_eq!(next.texel8(0)[0], 192, "128 and 255 blend to 191.5, rounded up");
        let all = generate(&im).expect("valid");
        assert_eq!(all.len(), 2);
        assert_eq!((all[1].width(), all[1].height()), (1, 1));
    }

    #[test]
    fn three_d_levels_halve_every_axis() {
        let im = Image::new(Format::Rgba16, 3, 4, 4, 2, 0).expect("valid");
        let all = generate(&im).expect("valid");
        let sizes: Vec<_> = all.iter().map(|l| (l.width(), l.height(), l.depth())).collect();
        assert_eq!(sizes, [(2, 2, 1), (1, 1, 1)]);
    }
}
