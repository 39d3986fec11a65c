//! Texturing (GL 1.5 §3.8 and §2.10.4, §2.11.2 for texture coordinates and matrices): texture
//! objects, images from memory and the framebuffer, parameters, environments, coordinate
//! generation, multitexture, and the queries of all of it.
//!
//! The Rust API takes GL's enumerants for targets and parameter names (as glGet does), so that
//! every value the C ABI accepts has one path and one set of errors. Image data comes as bytes
//! laid out by the unpack state; what GL compiles into display lists is recorded as
//! [`TexCommand`]s, images already unpacked (GL 1.5 §5.4).

use std::sync::Arc;

use illum_texture::{BaseFormat, Filter, Format, Image, Sampler, mipmap};

use super::*;
use crate::texturing::env::{CombineFn, EnvMode, Operand, Source};
use crate::texturing::stage::{StageUnit, TextureStage};
use crate::texturing::texgen::{CoordStage, EyeSpace, GenMode, UnitCoords};
use crate::texturing::unpack::{self, PixelFormat, PixelStore};
use crate::texturing::{
    ImageTarget, Level, MAX_TEXTURE_LOD_BIAS, MAX_TEXTURE_UNITS, MinFilter, TexTarget, TextureObject, compare_from_gl,
    compare_to_gl, depth_mode_from_gl, depth_mode_to_gl, filter_to_gl, wrap_from_gl, wrap_to_gl,
};

/// A texturing command as a display list keeps it (GL 1.5 §5.4: glTexImage's data unpacked
/// at compile time).
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum TexCommand {
    TexCoord(usize, [f32; 4]),
    Bind(TexTarget, u32),
    Image(Arc<ImageSpec>),
    SubImage(Arc<SubImageSpec>),
    CopyImage { target: ImageTarget, level: i32, internal_format: i32, rect: [i32; 4], border: i32, dims: usize },
    CopySubImage { target: ImageTarget, level: i32, offset: [i32; 3], rect: [i32; 4], dims: usize },
    Parameter(u32, u32, [f32; 4]),
    Env(u32, u32, [f32; 4]),
    Gen(u32, u32, [f32; 4]),
    Active(u32),
    Prioritize(Vec<(u32, f32)>),
}

/// A glTexImage*: everything but the unpacking, done already.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ImageSpec {
    target: ImageTarget,
    level: i32,
    internal_format: i32,
    /// Width, height, depth, border included.
    size: [i32; 3],
    border: i32,
    /// Whether the data was DEPTH_COMPONENT (which must match a depth internal format).
    depth_data: bool,
    /// The texels (RGBA, depth in R), or `None` for a NULL pointer.
    texels: Option<Vec<[f32; 4]>>,
}

/// A glTexSubImage*.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct SubImageSpec {
    target: ImageTarget,
    level: i32,
    offset: [i32; 3],
    size: [i32; 3],
    depth_data: bool,
    texels: Vec<[f32; 4]>,
}

impl TexCommand {
    pub(crate) fn execute(&self, ctx: &mut Context) {
        match self {
            TexCommand::TexCoord(unit, c) => ctx.multi_tex_coord(GL_TEXTURE0 + *unit as u32, c[0], c[1], c[2], c[3]),
            TexCommand::Bind(t, name) => ctx.bind_texture(t.to_gl(), *name),
            TexCommand::Image(spec) => {
                if !ctx.inside_begin() {
                    let r = ctx.define_image(spec);
                    ctx.check(r);
                }
            }
            TexCommand::SubImage(spec) => {
                if !ctx.inside_begin() {
                    let r = ctx.define_sub_image(spec);
                    ctx.check(r);
                }
            }
            &TexCommand::CopyImage { target, level, internal_format, rect, border, dims } => {
                ctx.copy_tex_image(target.to_gl(), dims, level, internal_format as u32, rect, border)
            }
            &TexCommand::CopySubImage { target, level, offset, rect, dims } => {
                ctx.copy_tex_sub_image(target.to_gl(), dims, level, offset, rect)
            }
            TexCommand::Parameter(t, p, v) => ctx.tex_parameter(*t, *p, v),
            TexCommand::Env(t, p, v) => ctx.tex_env(*t, *p, v),
            TexCommand::Gen(c, p, v) => ctx.tex_gen(*c, *p, v),
            TexCommand::Active(u) => ctx.active_texture(*u),
            TexCommand::Prioritize(v) => {
                let (names, priorities): (Vec<u32>, Vec<f32>) = v.iter().copied().unzip();
                ctx.prioritize_textures(&names, &priorities);
            }
        }
    }
}

/// The four components of a texture parameter or environment value given as integers:
/// colours mapped linearly from [−2^31, 2^31 − 1] to [−1, 1] (GL 1.5 §6.1.2), others as is.
#[must_use]
pub fn int_params(pname: u32, v: &[i32]) -> [f32; 4] {
    let color = matches!(pname, GL_TEXTURE_BORDER_COLOR | GL_TEXTURE_ENV_COLOR);
    std::array::from_fn(|i| {
        let x = v.get(i).copied().unwrap_or(0);
        if color { ((2.0 * f64::from(x) + 1.0) / 4_294_967_295.0) as f32 } else { x as f32 }
    })
}

impl Context {
    // --- Texture objects (§3.8.12) ---

    /// glGenTextures: `n` unused names (GL_INVALID_VALUE for a negative `n`).
    pub fn gen_textures(&mut self, n: i32) -> Vec<u32> {
        if self.inside_begin() {
            return Vec::new();
        }
        if n < 0 {
            self.record_error(GlError::InvalidValue);
            return Vec::new();
        }
        let mut names = Vec::with_capacity(n.min(1 << 16) as usize);
        let mut next = 1u32;
        while names.len() < n as usize {
            if let std::collections::hash_map::Entry::Vacant(e) = self.tex.objects.entry(next) {
                e.insert(TextureObject::new(None));
                names.push(next);
            }
            next = match next.checked_add(1) {
                Some(v) => v,
                None => break,
            };
        }
        names
    }

    /// glDeleteTextures: bindings of a deleted texture on any unit revert to the default
    /// texture; unused names and 0 are ignored.
    pub fn delete_textures(&mut self, names: &[u32]) {
        if self.inside_begin() {
            return;
        }
        for &name in names.iter().filter(|&&n| n != 0) {
            if self.tex.objects.remove(&name).is_some() {
                self.tex.epoch += 1;
                for unit in &mut self.tex.units {
                    for b in &mut unit.bound {
                        if *b == name {
                            *b = 0;
                        }
                    }
                }
            }
        }
    }

    /// glIsTexture: whether `name` names a texture object (one that has been bound).
    pub fn is_texture(&mut self, name: u32) -> bool {
        if self.inside_begin() {
            return false;
        }
        name != 0 && self.tex.objects.get(&name).is_some_and(|o| o.target.is_some())
    }

    /// glBindTexture: binds `name` to `target` on the active unit, making the object on first
    /// bind; GL_INVALID_OPERATION when the object has another target.
    pub fn bind_texture(&mut self, target: u32, name: u32) {
        let Some(t) = TexTarget::from_gl(target) else {
            if !self.inside_begin() {
                self.record_error(GlError::InvalidEnum);
            }
            return;
        };
        if !self.state_command(|| Command::Texture(TexCommand::Bind(t, name))) {
            return;
        }
        if name != 0 {
            let obj = self.tex.objects.entry(name).or_insert_with(|| TextureObject::new(None));
            match obj.target {
                None => *obj = TextureObject::new(Some(t)),
                Some(existing) if existing != t => return self.record_error(GlError::InvalidOperation),
                Some(_) => {}
            }
        }
        self.tex.unit_mut().bound[t.index()] = name;
    }

    /// glAreTexturesResident: every texture is resident here (one memory), so the answer is
    /// true and `residences` is not written; GL_INVALID_VALUE for 0 or a name that is no
    /// texture.
    pub fn are_textures_resident(&mut self, names: &[u32]) -> bool {
        if self.inside_begin() {
            return false;
        }
        if names.iter().any(|&n| n == 0 || self.tex.objects.get(&n).is_none_or(|o| o.target.is_none())) {
            self.record_error(GlError::InvalidValue);
            return false;
        }
        true
    }

    /// glPrioritizeTextures: each priority clamped to [0, 1]; 0 and unused names are ignored.
    pub fn prioritize_textures(&mut self, names: &[u32], priorities: &[f32]) {
        let pairs: Vec<(u32, f32)> = names.iter().copied().zip(priorities.iter().copied()).collect();
        if !self.state_command(|| Command::Texture(TexCommand::Prioritize(pairs.clone()))) {
            return;
        }
        for (name, p) in pairs {
            if let Some(obj) = self.tex.objects.get_mut(&name).filter(|o| o.target.is_some()) {
                obj.params.priority = p.clamp(0.0, 1.0);
            }
        }
    }

    // --- Multitexture (§2.7, §3.8.16) ---

    /// glActiveTexture: GL_TEXTUREi for i below GL_MAX_TEXTURE_UNITS.
    pub fn active_texture(&mut self, texture: u32) {
        if !self.state_command(|| Command::Texture(TexCommand::Active(texture))) {
            return;
        }
        match unit_of(texture) {
            Some(u) => self.tex.active = u,
            None => self.record_error(GlError::InvalidEnum),
        }
    }

    /// glClientActiveTexture: the unit whose texture coordinate array glTexCoordPointer and
    /// the client-state calls name.
    pub fn client_active_texture(&mut self, texture: u32) {
        if self.inside_begin() {
            return;
        }
        match unit_of(texture) {
            Some(u) => self.tex.client_active = u,
            None => self.record_error(GlError::InvalidEnum),
        }
    }

    /// glMultiTexCoord4f: the current texture coordinates of unit `target` (GL_TEXTUREi).
    #[inline]
    pub fn multi_tex_coord(&mut self, target: u32, s: f32, t: f32, r: f32, q: f32) {
        let Some(unit) = unit_of(target) else {
            return self.record_error(GlError::InvalidEnum);
        };
        let c = [s, t, r, q];
        if !self.capture(|| Command::Texture(TexCommand::TexCoord(unit, c))) {
            self.tex.units[unit].current = c;
        }
    }

    /// glTexCoord4f: unit 0's current texture coordinates.
    #[inline]
    pub fn tex_coord(&mut self, s: f32, t: f32, r: f32, q: f32) {
        self.multi_tex_coord(GL_TEXTURE0, s, t, r, q);
    }

    /// glTexCoordPointer for the client-active unit: size 1 to 4, types short, int, float,
    /// double.
    pub fn tex_coord_pointer(&mut self, size: i32, ty: DataType, stride: i32, pointer: usize) {
        if self.inside_begin() {
            return;
        }
        let r = if !(1..=4).contains(&size) {
            Err(GlError::InvalidValue)
        } else if matches!(
            ty,
            DataType::Byte | DataType::UnsignedByte | DataType::UnsignedShort | DataType::UnsignedInt
        ) {
            Err(GlError::InvalidEnum)
        } else if stride < 0 {
            Err(GlError::InvalidValue)
        } else {
            let unit = self.tex.client_active;
            let spec = &mut self.tex.units[unit].array;
            *spec = ArraySpec {
                size: size as usize,
                ty,
                stride: stride as usize,
                pointer,
                buffer: self.array_buffer,
                enabled: spec.enabled,
            };
            Ok(())
        };
        self.check(r);
    }

    // --- Images (§3.8.1-3.8.3) ---

    /// The bytes an image of `size` groups in `format` and `ty` occupies in memory under the
    /// unpack state (what glTexImage reads); `None` for a format or type that is not valid.
    #[must_use]
    pub fn unpack_len(&self, format: u32, ty: u32, size: [usize; 3]) -> Option<usize> {
        let f = unpack::pixel_format(format, ty).ok()?;
        unpack::layout(&self.unpack, &f, size[0], size[1], size[2]).map(|l| l.extent)
    }

    /// glTexImage1D/2D/3D (`dims` 1, 2, 3): `size` is width, height, depth with the border
    /// (use 1 for the axes the image lacks); `data` laid out by the unpack state, `None` for
    /// a NULL pointer (the texels are then undefined: zero here).
    #[allow(clippy::too_many_arguments)]
    pub fn tex_image(
        &mut self,
        target: u32,
        dims: usize,
        level: i32,
        internal_format: i32,
        size: [i32; 3],
        border: i32,
        format: u32,
        ty: u32,
        data: Option<&[u8]>,
    ) {
        let Some(t) = ImageTarget::from_gl(target, dims) else {
            if !self.inside_begin() {
                self.record_error(GlError::InvalidEnum);
            }
            return;
        };
        let proxy = matches!(t, ImageTarget::Proxy(_));
        if (proxy || self.compiling.is_none() || self.list_depth > 0) && self.inside_begin() {
            return;
        }
        let Some(f) = self.pixel_format(format, ty) else { return };
        let texels = match data {
            Some(bytes) if size.iter().all(|&n| n > 0) => {
                let dims3 = (size[0] as usize, size[1] as usize, size[2] as usize);
                if dims3.0.saturating_mul(dims3.1).saturating_mul(dims3.2) > illum_texture::image::MAX_TEXELS as usize {
                    return self.record_error(GlError::InvalidValue);
                }
                match unpack::unpack(&self.unpack, &f, dims3, bytes) {
                    Ok(t) => Some(t),
                    Err(e) => return self.record_error(e),
                }
            }
            _ => None,
        };
        let spec = Arc::new(ImageSpec { target: t, level, internal_format, size, border, depth_data: f.depth, texels });
        // Proxy images are never compiled (§5.4).
        if !proxy && self.capture(|| Command::Texture(TexCommand::Image(Arc::clone(&spec)))) {
            return;
        }
        if !proxy && self.inside_begin() {
            return;
        }
        let r = self.define_image(&spec);
        self.check(r);
    }

    /// Validates `format` and `ty` for image data, recording the error (and saying on stderr
    /// what is not built).
    fn pixel_format(&mut self, format: u32, ty: u32) -> Option<PixelFormat> {
        match unpack::pixel_format(format, ty) {
            Ok(f) => Some(f),
            Err(Ok(e)) => {
                self.record_error(e);
                None
            }
            Err(Err(unpack::Refused(what))) => {
                crate::unimplemented::refuse(what, "a texture image call", "GL_INVALID_ENUM");
                self.record_error(GlError::InvalidEnum);
                None
            }
        }
    }

    /// The checks of glTexImage (§3.8.1) and the image's inner size.
    fn check_image(
        &self,
        target: ImageTarget,
        level: i32,
        internal_format: i32,
        size: [i32; 3],
        border: i32,
        depth_data: bool,
    ) -> GlResult<(Format, [u32; 3])> {
        let tt = target.tex_target();
        if level < 0 || level as usize >= tt.max_levels() {
            return Err(GlError::InvalidValue);
        }
        let format = u32::try_from(internal_format).ok().and_then(unpack::format_of).ok_or(GlError::InvalidValue)?;
        if !(0..=1).contains(&border) {
            return Err(GlError::InvalidValue);
        }
        let dims = tt.dims();
        let max = tt.max_size() as i32;
        let mut inner = [1u32; 3];
        for a in 0..dims {
            let n = size[a];
            if n < 2 * border || n > max + 2 * border {
                return Err(GlError::InvalidValue);
            }
            inner[a] = (n - 2 * border) as u32;
        }
        if tt == TexTarget::Cube && inner[0] != inner[1] {
            return Err(GlError::InvalidValue);
        }
        if depth_data != (format.base() == BaseFormat::Depth) {
            return Err(GlError::InvalidOperation);
        }
        if format.base() == BaseFormat::Depth && matches!(tt, TexTarget::D3 | TexTarget::Cube) {
            // ARB_depth_texture: depth images are 1D and 2D only.
            return Err(GlError::InvalidOperation);
        }
        Ok((format, inner))
    }

    /// Stores the image of a glTexImage (or its proxy state).
    fn define_image(&mut self, spec: &ImageSpec) -> GlResult {
        if let ImageTarget::Proxy(t) = spec.target {
            // A proxy image of a size beyond the limits (or negative) is no error: the proxy
            // level's state becomes zero (§3.8.11; Mesa's texture_error_check does the same).
            let level_ok = spec.level >= 0 && (spec.level as usize) < t.max_levels();
            let max = t.max_size() as i32;
            let b = spec.border;
            let bad_size = (0..t.dims()).any(|a| spec.size[a] < 2 * b || spec.size[a] > max + 2 * b);
            if level_ok && (0..=1).contains(&b) && bad_size {
                self.tex.proxies[t.index()].set(spec.level as usize, None);
                return Ok(());
            }
        }
        let (format, inner) =
            self.check_image(spec.target, spec.level, spec.internal_format, spec.size, spec.border, spec.depth_data)?;
        let tt = spec.target.tex_target();
        let level = spec.level as usize;
        let border = spec.border as u32;
        if let ImageTarget::Proxy(t) = spec.target {
            // The request fits if the level's size is within the limit at that level.
            let limit = t.max_size() >> level;
            let fits = inner[..t.dims()].iter().all(|&n| n <= limit.max(1));
            let proxy = &mut self.tex.proxies[t.index()];
            let entry = fits.then_some(crate::texturing::ProxyLevel {
                size: inner,
                border,
                format,
                internal_format: spec.internal_format as u32,
            });
            proxy.set(level, entry);
            return Ok(());
        }
        let mut image = Image::new(format, tt.dims() as u8, inner[0], inner[1], inner[2], border)
            .map_err(|_| GlError::OutOfMemory)?;
        if let Some(texels) = &spec.texels {
            fill(&mut image, tt.dims(), [0, 0, 0], spec.size, border as i32, texels);
        }
        self.pending.flush(&mut self.fb);
        let face = spec.target.face();
        let obj = self.tex.bound_mut(tt);
        obj.set_level(
            face,
            level,
            Some(Level { image: Arc::new(image), internal_format: spec.internal_format as u32 }),
        );
        self.after_image_change(tt, face, level);
        Ok(())
    }

    /// GL_GENERATE_MIPMAP (GL 1.4): a change to the base level of such a texture derives the
    /// levels below it, down to 1 × 1 or GL_TEXTURE_MAX_LEVEL.
    fn after_image_change(&mut self, tt: TexTarget, face: usize, level: usize) {
        let obj = self.tex.bound_mut(tt);
        let base = obj.params.base_level.max(0) as usize;
        if !obj.params.generate_mipmap || level != base {
            return;
        }
        let Some(base_level) = obj.level(face, base).cloned() else { return };
        let max_level = obj.params.max_level.max(0) as usize;
        let mut current = (*base_level.image).clone();
        let mut l = base;
        while (current.width() > 1 || current.height() > 1 || current.depth() > 1) && l < max_level {
            let Ok(next) = mipmap::next_level(&current) else { break };
            l += 1;
            obj.set_level(
                face,
                l,
                Some(Level { image: Arc::new(next.clone()), internal_format: base_level.internal_format }),
            );
            current = next;
        }
    }

    /// glTexSubImage1D/2D/3D: replaces the texels of `size` at `offset` of an image.
    #[allow(clippy::too_many_arguments)]
    pub fn tex_sub_image(
        &mut self,
        target: u32,
        dims: usize,
        level: i32,
        offset: [i32; 3],
        size: [i32; 3],
        format: u32,
        ty: u32,
        data: &[u8],
    ) {
        let t = ImageTarget::from_gl(target, dims).filter(|t| !matches!(t, ImageTarget::Proxy(_)));
        let Some(t) = t else {
            if !self.inside_begin() {
                self.record_error(GlError::InvalidEnum);
            }
            return;
        };
        if (self.compiling.is_none() || self.list_depth > 0) && self.inside_begin() {
            return;
        }
        let Some(f) = self.pixel_format(format, ty) else { return };
        if size.iter().any(|&n| n < 0) {
            return self.record_error(GlError::InvalidValue);
        }
        let n = size.map(|n| n as usize);
        if n[0].saturating_mul(n[1]).saturating_mul(n[2]) > illum_texture::image::MAX_TEXELS as usize {
            return self.record_error(GlError::InvalidValue);
        }
        let texels = match unpack::unpack(&self.unpack, &f, (n[0], n[1], n[2]), data) {
            Ok(t) => t,
            Err(e) => return self.record_error(e),
        };
        let spec = Arc::new(SubImageSpec { target: t, level, offset, size, depth_data: f.depth, texels });
        if self.capture(|| Command::Texture(TexCommand::SubImage(Arc::clone(&spec)))) {
            return;
        }
        if self.inside_begin() {
            return;
        }
        let r = self.define_sub_image(&spec);
        self.check(r);
    }

    /// The image at `level` of `target`'s bound texture and its border, checked for a
    /// sub-image of `size` at `offset` (§3.8.2's errors).
    fn sub_image_target(
        &self,
        target: ImageTarget,
        level: i32,
        offset: [i32; 3],
        size: [i32; 3],
    ) -> GlResult<Arc<Image>> {
        let tt = target.tex_target();
        if level < 0 || level as usize >= tt.max_levels() {
            return Err(GlError::InvalidValue);
        }
        let obj = self.tex.bound(self.tex.active, tt);
        let image = obj.level(target.face(), level as usize).ok_or(GlError::InvalidOperation)?;
        let im = &image.image;
        let b = im.border() as i32;
        let extent = [im.width() as i32, im.height() as i32, im.depth() as i32];
        for a in 0..tt.dims() {
            if size[a] < 0 || offset[a] < -b || offset[a] + size[a] > extent[a] + b {
                return Err(GlError::InvalidValue);
            }
        }
        Ok(Arc::clone(im))
    }

    fn define_sub_image(&mut self, spec: &SubImageSpec) -> GlResult {
        let im = self.sub_image_target(spec.target, spec.level, spec.offset, spec.size)?;
        if spec.depth_data != (im.format().base() == BaseFormat::Depth) {
            return Err(GlError::InvalidOperation);
        }
        let tt = spec.target.tex_target();
        let mut image = (*im).clone();
        fill(&mut image, tt.dims(), spec.offset, spec.size, 0, &spec.texels);
        self.replace_level(spec.target, spec.level as usize, image);
        Ok(())
    }

    /// Puts `image` in place of the bound texture's image at `level` (keeping its internal
    /// format) and derives mipmaps where GL_GENERATE_MIPMAP asks.
    fn replace_level(&mut self, target: ImageTarget, level: usize, image: Image) {
        self.pending.flush(&mut self.fb);
        let tt = target.tex_target();
        let face = target.face();
        let obj = self.tex.bound_mut(tt);
        let internal_format = obj.level(face, level).map_or(GL_RGBA, |l| l.internal_format);
        obj.set_level(face, level, Some(Level { image: Arc::new(image), internal_format }));
        self.after_image_change(tt, face, level);
    }

    /// The read buffer's colours (RGBA; alpha 1 without an alpha buffer) or the depths (in R)
    /// in the rectangle (x, y, w, h), bottom row first; pixels outside the window read as 0.
    fn read_framebuffer(&mut self, rect: [i32; 4], depth: bool) -> Vec<[f32; 4]> {
        let [x, y, w, h] = rect;
        let (fb_w, fb_h) = (self.fb.width as i32, self.fb.height as i32);
        let (colour, depths, _) = self.read_planes();
        let mut out = Vec::with_capacity((w.max(0) as usize) * (h.max(0) as usize));
        for j in 0..h.max(0) {
            for i in 0..w.max(0) {
                let (px, py) = (x + i, y + j);
                if px < 0 || py < 0 || px >= fb_w || py >= fb_h {
                    out.push([0.0; 4]);
                    continue;
                }
                let idx = (py * fb_w + px) as usize;
                if depth {
                    out.push([depths[idx], 0.0, 0.0, 1.0]);
                } else {
                    out.push(colour[idx].map(illum_texture::image::unorm8_to_f32));
                }
            }
        }
        out
    }

    /// glCopyTexImage1D/2D: a new image of the framebuffer's rectangle `rect` = (x, y, w, h)
    /// (h = 1 for 1D), border included.
    pub fn copy_tex_image(
        &mut self,
        target: u32,
        dims: usize,
        level: i32,
        internal_format: u32,
        rect: [i32; 4],
        border: i32,
    ) {
        let t = ImageTarget::from_gl(target, dims).filter(|t| !matches!(t, ImageTarget::Proxy(_)) && dims < 3);
        let Some(t) = t else {
            if !self.inside_begin() {
                self.record_error(GlError::InvalidEnum);
            }
            return;
        };
        let internal = internal_format as i32;
        let make = || {
            Command::Texture(TexCommand::CopyImage { target: t, level, internal_format: internal, rect, border, dims })
        };
        if !self.state_command(make) {
            return;
        }
        let depth_data =
            u32::try_from(internal).ok().and_then(unpack::format_of).is_some_and(|f| f.base() == BaseFormat::Depth);
        let size = [rect[2], if dims >= 2 { rect[3] } else { 1 }, 1];
        if let Err(e) = self.check_image(t, level, internal, size, border, depth_data) {
            return self.record_error(e);
        }
        let rect = [rect[0], rect[1], size[0], size[1]];
        let texels = self.read_framebuffer(rect, depth_data);
        let spec =
            ImageSpec { target: t, level, internal_format: internal, size, border, depth_data, texels: Some(texels) };
        let r = self.define_image(&spec);
        self.check(r);
    }

    /// glCopyTexSubImage1D/2D/3D: the framebuffer's rectangle `rect` = (x, y, w, h) into the
    /// image at `offset` (for 3D the slice offset[2]).
    pub fn copy_tex_sub_image(&mut self, target: u32, dims: usize, level: i32, offset: [i32; 3], rect: [i32; 4]) {
        let t = ImageTarget::from_gl(target, dims).filter(|t| !matches!(t, ImageTarget::Proxy(_)));
        let Some(t) = t else {
            if !self.inside_begin() {
                self.record_error(GlError::InvalidEnum);
            }
            return;
        };
        if !self.state_command(|| Command::Texture(TexCommand::CopySubImage { target: t, level, offset, rect, dims })) {
            return;
        }
        let size = [rect[2], if dims >= 2 { rect[3] } else { 1 }, 1];
        let im = match self.sub_image_target(t, level, offset, size) {
            Ok(im) => im,
            Err(e) => return self.record_error(e),
        };
        let depth = im.format().base() == BaseFormat::Depth;
        let texels = self.read_framebuffer([rect[0], rect[1], size[0], size[1]], depth);
        let mut image = (*im).clone();
        fill(&mut image, t.tex_target().dims(), offset, size, 0, &texels);
        self.replace_level(t, level as usize, image);
    }

    /// glCompressedTexImage*/glCompressedTexSubImage*: no specific compressed format is
    /// supported (GL_NUM_COMPRESSED_TEXTURE_FORMATS is 0), so every internal format is
    /// GL_INVALID_ENUM, as GL 1.5 §3.8.3 specifies.
    pub fn compressed_tex_image(&mut self) {
        if !self.inside_begin() {
            self.record_error(GlError::InvalidEnum);
        }
    }

    /// glGetCompressedTexImage: no image is compressed, so GL_INVALID_OPERATION (§6.1.4).
    pub fn get_compressed_tex_image(&mut self) {
        if !self.inside_begin() {
            self.record_error(GlError::InvalidOperation);
        }
    }

    /// The bytes glGetTexImage writes for the image at `level` of `target` in `format` and
    /// `ty` under the pack state, or `None` after recording the error.
    pub fn get_tex_image_len(&mut self, target: u32, level: i32, format: u32, ty: u32) -> Option<usize> {
        let (im, f) = self.get_tex_image_source(target, level, format, ty)?;
        let n = (im.width() as usize, im.height() as usize, im.depth() as usize);
        unpack::layout(&self.pack, &f, n.0, n.1, n.2).map(|l| l.extent)
    }

    fn get_tex_image_source(
        &mut self,
        target: u32,
        level: i32,
        format: u32,
        ty: u32,
    ) -> Option<(Arc<Image>, PixelFormat)> {
        if self.inside_begin() {
            return None;
        }
        let t = [1, 2, 3]
            .iter()
            .find_map(|&d| ImageTarget::from_gl(target, d))
            .filter(|t| !matches!(t, ImageTarget::Proxy(_)));
        let Some(t) = t else {
            self.record_error(GlError::InvalidEnum);
            return None;
        };
        if level < 0 || level as usize >= t.tex_target().max_levels() {
            self.record_error(GlError::InvalidValue);
            return None;
        }
        let f = self.pixel_format(format, ty)?;
        let obj = self.tex.bound(self.tex.active, t.tex_target());
        let im = obj.level(t.face(), level as usize).map(|l| Arc::clone(&l.image));
        let Some(im) = im else {
            // No image: nothing is written.
            return Some((Arc::new(Image::new(Format::Rgba8, 1, 0, 1, 1, 0).expect("an empty image is valid")), f));
        };
        if f.depth != (im.format().base() == BaseFormat::Depth) {
            self.record_error(GlError::InvalidOperation);
            return None;
        }
        Some((im, f))
    }

    /// glGetTexImage into `out` (at least [`Context::get_tex_image_len`] bytes): the image's
    /// texels without the border, as R, G, B, A with luminance in R and intensity in R and A
    /// (GL 1.5 §6.1.4, Table 6.1), packed by the pack state.
    pub fn get_tex_image(&mut self, target: u32, level: i32, format: u32, ty: u32, out: &mut [u8]) {
        let Some((im, f)) = self.get_tex_image_source(target, level, format, ty) else { return };
        let (w, h, d) = (im.width(), im.height(), im.depth());
        let base = im.format().base();
        let mut texels = Vec::with_capacity((w * h * d) as usize);
        for k in 0..d {
            for j in 0..h {
                for i in 0..w {
                    let c = im.get(i as i32, j as i32, k as i32).unwrap_or([0.0; 4]);
                    texels.push(match base {
                        BaseFormat::Luminance | BaseFormat::Depth => [c[0], 0.0, 0.0, 1.0],
                        BaseFormat::LuminanceAlpha => [c[0], 0.0, 0.0, c[3]],
                        BaseFormat::Intensity => [c[0], 0.0, 0.0, c[0]],
                        _ => c,
                    });
                }
            }
        }
        unpack::pack(&self.pack, &f, (w as usize, h as usize, d as usize), &texels, out);
    }

    // --- Parameters (§3.8.4) ---

    /// glTexParameterf/fv (integer forms converted by [`int_params`]).
    pub fn tex_parameter(&mut self, target: u32, pname: u32, v: &[f32]) {
        let Some(t) = TexTarget::from_gl(target) else {
            if !self.inside_begin() {
                self.record_error(GlError::InvalidEnum);
            }
            return;
        };
        let mut vals = [0.0f32; 4];
        for (d, s) in vals.iter_mut().zip(v) {
            *d = *s;
        }
        if !self.state_command(|| Command::Texture(TexCommand::Parameter(target, pname, vals))) {
            return;
        }
        let e = |x: f32| x as u32;
        let r: GlResult = (|| {
            let p = &mut self.tex.bound_mut(t).params;
            match pname {
                GL_TEXTURE_MIN_FILTER => p.min_filter = MinFilter::from_gl(e(vals[0])).ok_or(GlError::InvalidEnum)?,
                GL_TEXTURE_MAG_FILTER => {
                    p.mag_filter = match e(vals[0]) {
                        GL_NEAREST => Filter::Nearest,
                        GL_LINEAR => Filter::Linear,
                        _ => return Err(GlError::InvalidEnum),
                    }
                }
                GL_TEXTURE_WRAP_S => p.wrap[0] = wrap_from_gl(e(vals[0])).ok_or(GlError::InvalidEnum)?,
                GL_TEXTURE_WRAP_T => p.wrap[1] = wrap_from_gl(e(vals[0])).ok_or(GlError::InvalidEnum)?,
                GL_TEXTURE_WRAP_R => p.wrap[2] = wrap_from_gl(e(vals[0])).ok_or(GlError::InvalidEnum)?,
                GL_TEXTURE_BORDER_COLOR => p.border_color = vals.map(|c| c.clamp(0.0, 1.0)),
                GL_TEXTURE_MIN_LOD => p.min_lod = vals[0],
                GL_TEXTURE_MAX_LOD => p.max_lod = vals[0],
                GL_TEXTURE_BASE_LEVEL | GL_TEXTURE_MAX_LEVEL => {
                    if vals[0] < 0.0 {
                        return Err(GlError::InvalidValue);
                    }
                    let level = vals[0].min(i32::MAX as f32) as i32;
                    if pname == GL_TEXTURE_BASE_LEVEL { p.base_level = level } else { p.max_level = level }
                }
                GL_TEXTURE_PRIORITY => p.priority = vals[0].clamp(0.0, 1.0),
                GL_TEXTURE_LOD_BIAS => p.lod_bias = vals[0],
                GL_GENERATE_MIPMAP => p.generate_mipmap = vals[0] != 0.0,
                GL_DEPTH_TEXTURE_MODE => p.depth_mode = depth_mode_from_gl(e(vals[0])).ok_or(GlError::InvalidEnum)?,
                GL_TEXTURE_COMPARE_MODE => {
                    p.compare = match e(vals[0]) {
                        GL_NONE => false,
                        GL_COMPARE_R_TO_TEXTURE => true,
                        _ => return Err(GlError::InvalidEnum),
                    }
                }
                GL_TEXTURE_COMPARE_FUNC => p.compare_func = compare_from_gl(e(vals[0])).ok_or(GlError::InvalidEnum)?,
                _ => return Err(GlError::InvalidEnum),
            }
            Ok(())
        })();
        self.pending.flush(&mut self.fb);
        self.tex.bound_mut(t).complete = None;
        self.check(r);
    }

    /// glGetTexParameter: the bound texture's parameter `pname`, and GL_TEXTURE_RESIDENT.
    pub fn get_tex_parameter(&mut self, target: u32, pname: u32) -> Result<StateValue, GlError> {
        if self.begin.is_some() {
            self.record_error(GlError::InvalidOperation);
            return Err(GlError::InvalidOperation);
        }
        use ValueKind as K;
        let Some(t) = TexTarget::from_gl(target) else {
            self.record_error(GlError::InvalidEnum);
            return Err(GlError::InvalidEnum);
        };
        let p = self.tex.bound(self.tex.active, t).params;
        let en = |v: u32| StateValue::new(K::Enum, [f64::from(v)]);
        let fl = |v: f32| StateValue::new(K::Float, [f64::from(v)]);
        Ok(match pname {
            GL_TEXTURE_MIN_FILTER => en(p.min_filter.to_gl()),
            GL_TEXTURE_MAG_FILTER => en(filter_to_gl(p.mag_filter)),
            GL_TEXTURE_WRAP_S => en(wrap_to_gl(p.wrap[0])),
            GL_TEXTURE_WRAP_T => en(wrap_to_gl(p.wrap[1])),
            GL_TEXTURE_WRAP_R => en(wrap_to_gl(p.wrap[2])),
            GL_TEXTURE_BORDER_COLOR => StateValue::new(K::Normalized, p.border_color.map(f64::from)),
            GL_TEXTURE_MIN_LOD => fl(p.min_lod),
            GL_TEXTURE_MAX_LOD => fl(p.max_lod),
            GL_TEXTURE_BASE_LEVEL => StateValue::new(K::Integer, [f64::from(p.base_level)]),
            GL_TEXTURE_MAX_LEVEL => StateValue::new(K::Integer, [f64::from(p.max_level)]),
            GL_TEXTURE_PRIORITY => StateValue::new(K::Normalized, [f64::from(p.priority)]),
            GL_TEXTURE_RESIDENT => StateValue::new(K::Boolean, [1.0]),
            GL_TEXTURE_LOD_BIAS => fl(p.lod_bias),
            GL_GENERATE_MIPMAP => StateValue::new(K::Boolean, [f64::from(u8::from(p.generate_mipmap))]),
            GL_DEPTH_TEXTURE_MODE => en(depth_mode_to_gl(p.depth_mode)),
            GL_TEXTURE_COMPARE_MODE => en(if p.compare { GL_COMPARE_R_TO_TEXTURE } else { GL_NONE }),
            GL_TEXTURE_COMPARE_FUNC => en(compare_to_gl(p.compare_func)),
            _ => {
                self.record_error(GlError::InvalidEnum);
                return Err(GlError::InvalidEnum);
            }
        })
    }

    /// glGetTexLevelParameter: the size, format and component bits of the image at `level` of
    /// `target` (a texture, a cube face or a proxy); an image that does not exist reports zeros
    /// and internal format 1 (GL 1.5 Table 6.17).
    pub fn get_tex_level_parameter(&mut self, target: u32, level: i32, pname: u32) -> Result<StateValue, GlError> {
        if self.begin.is_some() {
            self.record_error(GlError::InvalidOperation);
            return Err(GlError::InvalidOperation);
        }
        let t = [1, 2, 3].iter().find_map(|&d| ImageTarget::from_gl(target, d));
        let Some(t) = t.filter(|t| *t != ImageTarget::Texture(TexTarget::Cube)) else {
            self.record_error(GlError::InvalidEnum);
            return Err(GlError::InvalidEnum);
        };
        if level < 0 || level as usize >= t.tex_target().max_levels() {
            self.record_error(GlError::InvalidValue);
            return Err(GlError::InvalidValue);
        }
        let level = level as usize;
        // (inner size, border, format, internal format) of the image, if there is one.
        let info: Option<([u32; 3], u32, Format, u32)> = match t {
            ImageTarget::Proxy(p) => {
                self.tex.proxies[p.index()].get(level).map(|l| (l.size, l.border, l.format, l.internal_format))
            }
            _ => self.tex.bound(self.tex.active, t.tex_target()).level(t.face(), level).map(|l| {
                let im = &l.image;
                ([im.width(), im.height(), im.depth()], im.border(), im.format(), l.internal_format)
            }),
        };
        let int = |v: u32| StateValue::new(ValueKind::Integer, [f64::from(v)]);
        let bits = |which: usize| -> u32 {
            let Some((_, _, f, _)) = info else { return 0 };
            let b = f.bits();
            let base = f.base();
            let v = match (which, base) {
                (0..=2, BaseFormat::Rgb | BaseFormat::Rgba) => b[which],
                (3, BaseFormat::Alpha | BaseFormat::LuminanceAlpha | BaseFormat::Rgba) => b[3],
                (4, BaseFormat::Luminance | BaseFormat::LuminanceAlpha) => b[0],
                (5, BaseFormat::Intensity) => b[0],
                (6, BaseFormat::Depth) => b[0],
                _ => 0,
            };
            u32::from(v)
        };
        let (size, border) = info.map_or(([0; 3], 0), |i| (i.0, i.1));
        Ok(match pname {
            GL_TEXTURE_WIDTH => int(if info.is_some() { size[0] + 2 * border } else { 0 }),
            GL_TEXTURE_HEIGHT => int(if info.is_some() && t.tex_target().dims() >= 2 {
                size[1] + 2 * border
            } else {
                u32::from(info.is_some())
            }),
            GL_TEXTURE_DEPTH => int(if info.is_some() && t.tex_target().dims() >= 3 {
                size[2] + 2 * border
            } else {
                u32::from(info.is_some())
            }),
            GL_TEXTURE_BORDER => int(border),
            GL_TEXTURE_INTERNAL_FORMAT => int(info.map_or(1, |i| i.3)),
            GL_TEXTURE_RED_SIZE => int(bits(0)),
            GL_TEXTURE_GREEN_SIZE => int(bits(1)),
            GL_TEXTURE_BLUE_SIZE => int(bits(2)),
            GL_TEXTURE_ALPHA_SIZE => int(bits(3)),
            GL_TEXTURE_LUMINANCE_SIZE => int(bits(4)),
            GL_TEXTURE_INTENSITY_SIZE => int(bits(5)),
            GL_TEXTURE_DEPTH_SIZE => int(bits(6)),
            GL_TEXTURE_COMPRESSED => StateValue::new(ValueKind::Boolean, [0.0]),
            GL_TEXTURE_COMPRESSED_IMAGE_SIZE => {
                self.record_error(GlError::InvalidOperation);
                return Err(GlError::InvalidOperation);
            }
            _ => {
                self.record_error(GlError::InvalidEnum);
                return Err(GlError::InvalidEnum);
            }
        })
    }

    // --- Environments (§3.8.13) ---

    /// glTexEnvf/fv for GL_TEXTURE_ENV (mode, colour and every GL_COMBINE parameter) and
    /// GL_TEXTURE_FILTER_CONTROL (GL_TEXTURE_LOD_BIAS) of the active unit.
    pub fn tex_env(&mut self, target: u32, pname: u32, v: &[f32]) {
        let mut vals = [0.0f32; 4];
        for (d, s) in vals.iter_mut().zip(v) {
            *d = *s;
        }
        if !self.state_command(|| Command::Texture(TexCommand::Env(target, pname, vals))) {
            return;
        }
        let e = vals[0] as u32;
        let units = MAX_TEXTURE_UNITS;
        let r: GlResult = (|| {
            let env = &mut self.tex.units[self.tex.active].env;
            let c = &mut env.combine;
            match (target, pname) {
                (GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE) => env.mode = EnvMode::from_gl(e).ok_or(GlError::InvalidEnum)?,
                (GL_TEXTURE_ENV, GL_TEXTURE_ENV_COLOR) => env.color = vals.map(|x| x.clamp(0.0, 1.0)),
                (GL_TEXTURE_ENV, GL_COMBINE_RGB) => c.rgb = CombineFn::from_gl(e, true).ok_or(GlError::InvalidEnum)?,
                (GL_TEXTURE_ENV, GL_COMBINE_ALPHA) => {
                    c.alpha = CombineFn::from_gl(e, false).ok_or(GlError::InvalidEnum)?
                }
                (GL_TEXTURE_ENV, p) if (GL_SOURCE0_RGB..=GL_SOURCE2_RGB).contains(&p) => {
                    c.source_rgb[(p - GL_SOURCE0_RGB) as usize] =
                        Source::from_gl(e, units).ok_or(GlError::InvalidEnum)?;
                }
                (GL_TEXTURE_ENV, p) if (GL_SOURCE0_ALPHA..=GL_SOURCE2_ALPHA).contains(&p) => {
                    c.source_alpha[(p - GL_SOURCE0_ALPHA) as usize] =
                        Source::from_gl(e, units).ok_or(GlError::InvalidEnum)?;
                }
                (GL_TEXTURE_ENV, p) if (GL_OPERAND0_RGB..=GL_OPERAND2_RGB).contains(&p) => {
                    c.operand_rgb[(p - GL_OPERAND0_RGB) as usize] =
                        Operand::from_gl(e, true).ok_or(GlError::InvalidEnum)?;
                }
                (GL_TEXTURE_ENV, p) if (GL_OPERAND0_ALPHA..=GL_OPERAND2_ALPHA).contains(&p) => {
                    c.operand_alpha[(p - GL_OPERAND0_ALPHA) as usize] =
                        Operand::from_gl(e, false).ok_or(GlError::InvalidEnum)?;
                }
                (GL_TEXTURE_ENV, GL_RGB_SCALE | GL_ALPHA_SCALE) => {
                    let s = vals[0];
                    if ![1.0, 2.0, 4.0].contains(&s) {
                        return Err(GlError::InvalidValue);
                    }
                    if pname == GL_RGB_SCALE { c.rgb_scale = s } else { c.alpha_scale = s }
                }
                (GL_TEXTURE_FILTER_CONTROL, GL_TEXTURE_LOD_BIAS) => env.lod_bias = vals[0],
                _ => return Err(GlError::InvalidEnum),
            }
            Ok(())
        })();
        self.pending.flush(&mut self.fb);
        self.tex.epoch += 1;
        self.check(r);
    }

    /// glGetTexEnv of the active unit.
    pub fn get_tex_env(&mut self, target: u32, pname: u32) -> Result<StateValue, GlError> {
        if self.begin.is_some() {
            self.record_error(GlError::InvalidOperation);
            return Err(GlError::InvalidOperation);
        }
        use ValueKind as K;
        let env = self.tex.unit().env;
        let c = env.combine;
        let en = |v: u32| StateValue::new(K::Enum, [f64::from(v)]);
        let v = match (target, pname) {
            (GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE) => en(env.mode.to_gl()),
            (GL_TEXTURE_ENV, GL_TEXTURE_ENV_COLOR) => StateValue::new(K::Normalized, env.color.map(f64::from)),
            (GL_TEXTURE_ENV, GL_COMBINE_RGB) => en(c.rgb.to_gl()),
            (GL_TEXTURE_ENV, GL_COMBINE_ALPHA) => en(c.alpha.to_gl()),
            (GL_TEXTURE_ENV, p) if (GL_SOURCE0_RGB..=GL_SOURCE2_RGB).contains(&p) => {
                en(c.source_rgb[(p - GL_SOURCE0_RGB) as usize].to_gl())
            }
            (GL_TEXTURE_ENV, p) if (GL_SOURCE0_ALPHA..=GL_SOURCE2_ALPHA).contains(&p) => {
                en(c.source_alpha[(p - GL_SOURCE0_ALPHA) as usize].to_gl())
            }
            (GL_TEXTURE_ENV, p) if (GL_OPERAND0_RGB..=GL_OPERAND2_RGB).contains(&p) => {
                en(c.operand_rgb[(p - GL_OPERAND0_RGB) as usize].to_gl())
            }
            (GL_TEXTURE_ENV, p) if (GL_OPERAND0_ALPHA..=GL_OPERAND2_ALPHA).contains(&p) => {
                en(c.operand_alpha[(p - GL_OPERAND0_ALPHA) as usize].to_gl())
            }
            (GL_TEXTURE_ENV, GL_RGB_SCALE) => StateValue::new(K::Float, [f64::from(c.rgb_scale)]),
            (GL_TEXTURE_ENV, GL_ALPHA_SCALE) => StateValue::new(K::Float, [f64::from(c.alpha_scale)]),
            (GL_TEXTURE_FILTER_CONTROL, GL_TEXTURE_LOD_BIAS) => StateValue::new(K::Float, [f64::from(env.lod_bias)]),
            _ => {
                self.record_error(GlError::InvalidEnum);
                return Err(GlError::InvalidEnum);
            }
        };
        Ok(v)
    }

    // --- Coordinate generation (§2.10.4) ---

    /// glTexGenf/fv of the active unit: GL_TEXTURE_GEN_MODE, GL_OBJECT_PLANE, GL_EYE_PLANE
    /// (taken through the inverse of the current modelview). A plane through the scalar entry
    /// points ([`Context::tex_gen_scalar`]) is GL_INVALID_ENUM.
    pub fn tex_gen(&mut self, coord: u32, pname: u32, v: &[f32]) {
        let mut vals = [0.0f32; 4];
        for (d, s) in vals.iter_mut().zip(v) {
            *d = *s;
        }
        if !self.state_command(|| Command::Texture(TexCommand::Gen(coord, pname, vals))) {
            return;
        }
        let Some(k) = coord_of(coord) else {
            return self.record_error(GlError::InvalidEnum);
        };
        let inverse = self.modelview.top().inverse();
        let r: GlResult = (|| {
            let g = &mut self.tex.units[self.tex.active].texgen[k];
            match pname {
                GL_TEXTURE_GEN_MODE => g.mode = GenMode::from_gl(vals[0] as u32, k).ok_or(GlError::InvalidEnum)?,
                GL_OBJECT_PLANE => g.object_plane = vals,
                GL_EYE_PLANE => {
                    // p' = p M⁻¹: the plane as a row vector times the inverse.
                    let p = Vec4::from_array(vals);
                    g.eye_plane =
                        [p.dot(inverse.x_axis), p.dot(inverse.y_axis), p.dot(inverse.z_axis), p.dot(inverse.w_axis)];
                }
                _ => return Err(GlError::InvalidEnum),
            }
            Ok(())
        })();
        self.pending.flush(&mut self.fb);
        self.tex.epoch += 1;
        self.check(r);
    }

    /// glTexGeni/f/d: only GL_TEXTURE_GEN_MODE has one value.
    pub fn tex_gen_scalar(&mut self, coord: u32, pname: u32, value: f32) {
        if pname != GL_TEXTURE_GEN_MODE {
            if !self.inside_begin() {
                self.record_error(GlError::InvalidEnum);
            }
            return;
        }
        self.tex_gen(coord, pname, &[value]);
    }

    /// glGetTexGen of the active unit.
    pub fn get_tex_gen(&mut self, coord: u32, pname: u32) -> Result<StateValue, GlError> {
        if self.begin.is_some() {
            self.record_error(GlError::InvalidOperation);
            return Err(GlError::InvalidOperation);
        }
        let Some(k) = coord_of(coord) else {
            self.record_error(GlError::InvalidEnum);
            return Err(GlError::InvalidEnum);
        };
        let g = self.tex.unit().texgen[k];
        Ok(match pname {
            GL_TEXTURE_GEN_MODE => StateValue::new(ValueKind::Enum, [f64::from(g.mode.to_gl())]),
            GL_OBJECT_PLANE => StateValue::new(ValueKind::Float, g.object_plane.map(f64::from)),
            GL_EYE_PLANE => StateValue::new(ValueKind::Float, g.eye_plane.map(f64::from)),
            _ => {
                self.record_error(GlError::InvalidEnum);
                return Err(GlError::InvalidEnum);
            }
        })
    }

    // --- Enables (glEnable of the texture targets and GL_TEXTURE_GEN_x, per unit) ---

    /// Whether `cap` is a per-unit texturing enable, and its state on the active unit.
    pub(super) fn texture_enable(&self, cap: Capability) -> Option<bool> {
        let u = self.tex.unit();
        Some(match cap {
            Capability::Texture1D => u.enabled[TexTarget::D1.index()],
            Capability::Texture2D => u.enabled[TexTarget::D2.index()],
            Capability::Texture3D => u.enabled[TexTarget::D3.index()],
            Capability::TextureCubeMap => u.enabled[TexTarget::Cube.index()],
            Capability::TextureGenS => u.texgen[0].enabled,
            Capability::TextureGenT => u.texgen[1].enabled,
            Capability::TextureGenR => u.texgen[2].enabled,
            Capability::TextureGenQ => u.texgen[3].enabled,
            _ => return None,
        })
    }

    /// Sets a per-unit texturing enable on the active unit; false if `cap` is none.
    pub(super) fn set_texture_enable(&mut self, cap: Capability, on: bool) -> bool {
        if self.texture_enable(cap).is_none() {
            return false;
        }
        self.pending.flush(&mut self.fb);
        let u = self.tex.unit_mut();
        match cap {
            Capability::Texture1D => u.enabled[TexTarget::D1.index()] = on,
            Capability::Texture2D => u.enabled[TexTarget::D2.index()] = on,
            Capability::Texture3D => u.enabled[TexTarget::D3.index()] = on,
            Capability::TextureCubeMap => u.enabled[TexTarget::Cube.index()] = on,
            Capability::TextureGenS => u.texgen[0].enabled = on,
            Capability::TextureGenT => u.texgen[1].enabled = on,
            Capability::TextureGenR => u.texgen[2].enabled = on,
            _ => u.texgen[3].enabled = on,
        }
        true
    }

    // --- The draw's texturing ---

    /// The units that texture a draw: each with an enabled target whose texture is complete,
    /// as the fragment stage samples them, and their vertex work. `None` when no unit
    /// textures.
    pub(crate) fn texture_stages(&mut self) -> Option<(TextureStage, CoordStage)> {
        if !self.tex.any_enabled() {
            return None;
        }
        let mut units = Vec::new();
        let mut coords = Vec::new();
        for unit in 0..MAX_TEXTURE_UNITS {
            let Some(target) = self.tex.units[unit].active_target() else { continue };
            let env = self.tex.units[unit].env;
            let name = self.tex.units[unit].bound[target.index()];
            let obj = if name == 0 {
                &mut self.tex.defaults[target.index()]
            } else {
                match self.tex.objects.get_mut(&name) {
                    Some(o) => o,
                    None => &mut self.tex.defaults[target.index()],
                }
            };
            let sampler = obj.sampler(env.lod_bias);
            let texture = complete_cached(obj, sampler);
            let Some(texture) = texture else { continue };
            let base = match texture.base_format() {
                BaseFormat::Depth => match sampler.depth_mode {
                    illum_texture::DepthMode::Luminance => BaseFormat::Luminance,
                    illum_texture::DepthMode::Intensity => BaseFormat::Intensity,
                    illum_texture::DepthMode::Alpha => BaseFormat::Alpha,
                },
                b => b,
            };
            units.push(StageUnit { unit, combine: env.resolve(base), constant: env.color, texture });
            let u = &self.tex.units[unit];
            let top = u.matrix.top();
            coords.push(UnitCoords {
                unit,
                texgen: std::array::from_fn(|k| u.texgen[k].enabled.then_some(u.texgen[k])),
                matrix: (top != Mat4::IDENTITY).then_some(top),
            });
        }
        if units.is_empty() {
            return None;
        }
        let modelview = self.modelview.top();
        let (normal_matrix, rescale) = matrix::normal_matrix(&modelview);
        let eye = EyeSpace {
            modelview,
            normal_matrix,
            rescale: self.enabled.contains(&Capability::RescaleNormal).then_some(rescale),
            normalize: self.enabled.contains(&Capability::Normalize),
        };
        Some((TextureStage::new(units, self.tex.epoch), CoordStage::new(coords, eye)))
    }

    /// The texturing state's part of glGet (GL 1.5 Tables 6.16-6.22 and the limits of 6.26);
    /// `None` for names that are not texturing's.
    pub(super) fn get_texture_state(&self, pname: u32) -> Option<StateValue> {
        use ValueKind as K;
        let ints = |v: &[i64]| StateValue::new(K::Integer, v.iter().map(|&x| x as f64));
        let u = self.tex.unit();
        let cu = &self.tex.units[self.tex.client_active];
        let b = |v: bool| f64::from(u8::from(v));
        let store = |s: &PixelStore, pname: u32, base: u32| -> Option<StateValue> {
            let v = match pname - base {
                0 => return Some(StateValue::new(K::Boolean, [b(s.swap_bytes)])),
                1 => return Some(StateValue::new(K::Boolean, [b(s.lsb_first)])),
                2 => s.row_length,
                3 => s.skip_rows,
                4 => s.skip_pixels,
                5 => s.alignment,
                _ => return None,
            };
            Some(ints(&[v as i64]))
        };
        Some(match pname {
            GL_TEXTURE_BINDING_1D => ints(&[u.bound[0].into()]),
            GL_TEXTURE_BINDING_2D => ints(&[u.bound[1].into()]),
            GL_TEXTURE_BINDING_3D => ints(&[u.bound[2].into()]),
            GL_TEXTURE_BINDING_CUBE_MAP => ints(&[u.bound[3].into()]),
            GL_ACTIVE_TEXTURE => StateValue::new(K::Enum, [f64::from(GL_TEXTURE0 + self.tex.active as u32)]),
            GL_CLIENT_ACTIVE_TEXTURE => {
                StateValue::new(K::Enum, [f64::from(GL_TEXTURE0 + self.tex.client_active as u32)])
            }
            GL_MAX_TEXTURE_UNITS => ints(&[MAX_TEXTURE_UNITS as i64]),
            GL_MAX_TEXTURE_SIZE => ints(&[crate::texturing::MAX_TEXTURE_SIZE.into()]),
            GL_MAX_3D_TEXTURE_SIZE => ints(&[crate::texturing::MAX_3D_TEXTURE_SIZE.into()]),
            GL_MAX_CUBE_MAP_TEXTURE_SIZE => ints(&[crate::texturing::MAX_CUBE_MAP_TEXTURE_SIZE.into()]),
            GL_MAX_TEXTURE_LOD_BIAS => StateValue::new(K::Float, [f64::from(MAX_TEXTURE_LOD_BIAS)]),
            GL_NUM_COMPRESSED_TEXTURE_FORMATS => ints(&[0]),
            GL_COMPRESSED_TEXTURE_FORMATS => StateValue::new(K::Enum, []),
            GL_CURRENT_TEXTURE_COORDS => StateValue::new(K::Float, u.current.map(f64::from)),
            GL_TEXTURE_MATRIX => StateValue::new(K::Float, u.matrix.top().to_cols_array().map(f64::from)),
            GL_TEXTURE_STACK_DEPTH => ints(&[u.matrix.depth() as i64]),
            GL_MAX_TEXTURE_STACK_DEPTH => ints(&[u.matrix.max_depth() as i64]),
            GL_TEXTURE_COORD_ARRAY => StateValue::new(K::Boolean, [b(cu.array.enabled)]),
            GL_TEXTURE_COORD_ARRAY_SIZE => ints(&[cu.array.size as i64]),
            GL_TEXTURE_COORD_ARRAY_TYPE => StateValue::new(K::Enum, [f64::from(cu.array.ty.to_gl())]),
            GL_TEXTURE_COORD_ARRAY_STRIDE => ints(&[cu.array.stride as i64]),
            GL_TEXTURE_COORD_ARRAY_BUFFER_BINDING => ints(&[cu.array.buffer.into()]),
            GL_UNPACK_IMAGE_HEIGHT => ints(&[self.unpack.image_height as i64]),
            GL_UNPACK_SKIP_IMAGES => ints(&[self.unpack.skip_images as i64]),
            GL_PACK_IMAGE_HEIGHT => ints(&[self.pack.image_height as i64]),
            GL_PACK_SKIP_IMAGES => ints(&[self.pack.skip_images as i64]),
            p if (GL_UNPACK_SWAP_BYTES..=GL_UNPACK_ALIGNMENT).contains(&p) => {
                store(&self.unpack, p, GL_UNPACK_SWAP_BYTES)?
            }
            p if (GL_PACK_SWAP_BYTES..=GL_PACK_ALIGNMENT).contains(&p) => store(&self.pack, p, GL_PACK_SWAP_BYTES)?,
            _ => return None,
        })
    }

    /// glPixelStore for every unpack and pack parameter (GL 1.5 Table 3.1): alignment 1, 2, 4
    /// or 8, counts not negative (GL_INVALID_VALUE), booleans any value.
    pub fn pixel_store(&mut self, pname: u32, value: i32) {
        if self.inside_begin() {
            return;
        }
        let (store, base) = match pname {
            GL_UNPACK_SWAP_BYTES..=GL_UNPACK_ALIGNMENT | GL_UNPACK_SKIP_IMAGES | GL_UNPACK_IMAGE_HEIGHT => {
                (&mut self.unpack, GL_UNPACK_SWAP_BYTES)
            }
            GL_PACK_SWAP_BYTES..=GL_PACK_ALIGNMENT | GL_PACK_SKIP_IMAGES | GL_PACK_IMAGE_HEIGHT => {
                (&mut self.pack, GL_PACK_SWAP_BYTES)
            }
            _ => return self.record_error(GlError::InvalidEnum),
        };
        let count = usize::try_from(value);
        let r = match pname {
            GL_UNPACK_IMAGE_HEIGHT | GL_PACK_IMAGE_HEIGHT => count.map(|c| store.image_height = c),
            GL_UNPACK_SKIP_IMAGES | GL_PACK_SKIP_IMAGES => count.map(|c| store.skip_images = c),
            p => match p - base {
                0 => {
                    store.swap_bytes = value != 0;
                    Ok(())
                }
                1 => {
                    store.lsb_first = value != 0;
                    Ok(())
                }
                2 => count.map(|c| store.row_length = c),
                3 => count.map(|c| store.skip_rows = c),
                4 => count.map(|c| store.skip_pixels = c),
                _ => {
                    if [1, 2, 4, 8].contains(&value) {
                        store.alignment = value as usize;
                        Ok(())
                    } else {
                        return self.record_error(GlError::InvalidValue);
                    }
                }
            },
        };
        if r.is_err() {
            self.record_error(GlError::InvalidValue);
        }
    }
}

/// The complete texture of `obj` under `sampler`, made once per change.
fn complete_cached(obj: &mut TextureObject, sampler: Sampler) -> Option<Arc<illum_texture::Texture>> {
    if let Some((s, t)) = &obj.complete
        && *s == sampler
    {
        return t.clone();
    }
    let t = obj.complete(sampler).map(Arc::new);
    obj.complete = Some((sampler, t.clone()));
    t
}

/// The unit of GL_TEXTUREi.
fn unit_of(texture: u32) -> Option<usize> {
    let u = texture.checked_sub(GL_TEXTURE0)? as usize;
    (u < MAX_TEXTURE_UNITS).then_some(u)
}

/// The coordinate (0..4) of GL_S, GL_T, GL_R, GL_Q.
fn coord_of(coord: u32) -> Option<usize> {
    match coord {
        GL_S => Some(0),
        GL_T => Some(1),
        GL_R => Some(2),
        GL_Q => Some(3),
        _ => None,
    }
}

/// Writes `texels` (`size` groups, row by row) into `image` at `offset` (texel coordinates
/// with the border at −b), for the axes the image has; for a whole image `offset` is −b and
/// passed as 0 with `border` b.
fn fill(image: &mut Image, dims: usize, offset: [i32; 3], size: [i32; 3], border: i32, texels: &[[f32; 4]]) {
    let n = [size[0].max(0), if dims >= 2 { size[1].max(0) } else { 1 }, if dims >= 3 { size[2].max(0) } else { 1 }];
    let start: [i32; 3] = std::array::from_fn(|a| if a < dims { offset[a] - border } else { 0 });
    let mut it = texels.iter();
    for k in 0..n[2] {
        for j in 0..n[1] {
            for i in 0..n[0] {
                let Some(c) = it.next() else { return };
                image.set(start[0] + i, start[1] + j, start[2] + k, *c);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad(gl: &mut Context, colors: [[f32; 4]; 4]) {
        gl.begin(Primitive::Quads);
        for (c, (x, y)) in colors.iter().zip([(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]) {
            gl.color(c[0], c[1], c[2], c[3]);
            gl.tex_coord((x + 1.0) / 2.0, (y + 1.0) / 2.0, 0.0, 1.0);
            gl.vertex(x, y, 0.0, 1.0);
        }
        gl.end();
    }

    fn white_texture(gl: &mut Context) {
        let name = gl.gen_textures(1)[0];
        gl.bind_texture(GL_TEXTURE_2D, name);
        gl.tex_parameter(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, &[GL_NEAREST as f32]);
        gl.tex_image(GL_TEXTURE_2D, 2, 0, GL_RGBA as i32, [1, 1, 1], 0, GL_RGBA, GL_UNSIGNED_BYTE, Some(&[255; 4]));
        assert_eq!(gl.get_error(), None);
    }

    #[test]
    fn modulating_by_white_is_the_untextured_image() {
        let colors = [[1.0, 0.2, 0.2, 1.0], [0.2, 1.0, 0.2, 0.5], [0.2, 0.2, 1.0, 0.25], [1.0, 1.0, 1.0, 0.75]];
        let mut plain = Context::new(32, 32);
        plain.rotate(10.0, 0.0, 0.0, 1.0);
        quad(&mut plain, colors);
        let mut textured = Context::new(32, 32);
        textured.rotate(10.0, 0.0, 0.0, 1.0);
        white_texture(&mut textured);
        textured.enable(Capability::Texture2D);
        quad(&mut textured, colors);
        assert_eq!(textured.get_error(), None);
        assert_eq!(textured.image(), plain.image());
    }
}
