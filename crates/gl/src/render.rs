//! The vertex stage and the hand-over to `illum_raster`: transform each vertex to clip space,
//! light it in eye space with `illum_lighting::illuminate_parts` (GL's per-vertex lighting), and
//! collect triangles into batches that the rasterizer draws with GL's fill rules.
//!
//! Colours travel as varyings: the primary colour, then (with GL_SEPARATE_SPECULAR_COLOR) the
//! secondary colour, for the front and (with two-sided lighting) the back, each clamped to
//! [0, 1] per vertex (GL 2.1 §2.14.6). The fragment shader picks the side by the triangle's
//! facing and adds the two colours (the colour sum of §3.9). In flat shading every triangle gets
//! the colours of its primitive's provoking vertex through a per-triangle table.
//!
//! Batches: consecutive primitives that share the raster state and colour layout are drawn in
//! one `draw_triangles` call. Within a call triangles are rasterized in submission order and the
//! last fragment that passes the depth test wins, so one call equals the sequence of calls.

use illum_core::{Color, Mat3, Mat4, Vec3, Vec4};
use illum_lighting::{
    ColorMaterial, DistantLighting, LANES, LightingModel, Material, PreparedLight, Viewer, illuminate_parts_prepared,
};
use illum_raster::Framebuffer;
use illum_raster::line::draw_line;
use illum_raster::pipeline::{Batch, DrawState, Shader, draw_triangles};
use rayon::prelude::*;

use crate::texturing::stage::TextureStage;
use crate::texturing::stage_deferred::{CLIP_VARYINGS, TexturedShader};

/// Vertices processed per parallel task.
const VERTEX_CHUNK: usize = 4096;

/// One vertex as glVertex (or an array element) specified it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct VertexIn {
    /// Object coordinates.
    pub(crate) obj: Vec4,
    /// The current normal at the call.
    pub(crate) normal: Vec3,
    /// The current colour at the call.
    pub(crate) color: [f32; 4],
    /// Index of the material snapshot current at the call.
    pub(crate) material: u32,
}

/// Where a draw's vertices come from: the vertices of a glBegin/glEnd, or array elements
/// decoded a chunk at a time (in parallel, without a copy of the whole draw).
pub(crate) trait VertexSource: Sync {
    /// The number of vertices.
    fn len(&self) -> usize;
    /// Vertices `range`, decoded into `scratch` if they are not stored as [`VertexIn`].
    fn chunk<'s>(&'s self, range: std::ops::Range<usize>, scratch: &'s mut Vec<VertexIn>) -> &'s [VertexIn];
}

impl VertexSource for [VertexIn] {
    fn len(&self) -> usize {
        <[VertexIn]>::len(self)
    }

    fn chunk<'s>(&'s self, range: std::ops::Range<usize>, _scratch: &'s mut Vec<VertexIn>) -> &'s [VertexIn] {
        &self[range]
    }
}

/// Per-task buffers of the vertex stage.
#[derive(Default)]
struct Scratch {
    verts: Vec<VertexIn>,
    cache: VertexCache,
}

/// A direct-mapped cache of processed vertices, keyed by the bits of a vertex's inputs.
#[derive(Default)]
struct VertexCache {
    filled: Vec<bool>,
    keys: Vec<[u32; 12]>,
    clip: Vec<Vec4>,
    colors: Vec<f32>,
    /// For [`VertexStage::run_unique`]: the vertex's index among the distinct ones.
    index: Vec<u32>,
    /// For [`VertexStage::run_unique`]: the indices of the distinct vertices in the chunk.
    firsts: Vec<u32>,
}

/// What [`VertexStage::run_unique`] gives.
#[derive(Debug, Default)]
pub(crate) struct Unique {
    pub(crate) clip: Vec<Vec4>,
    pub(crate) colors: Vec<f32>,
    pub(crate) remap: Vec<u32>,
}

/// Slots of [`VertexCache`] (a power of two).
const CACHE_SLOTS: usize = 1024;

impl VertexCache {
    fn reset(&mut self, k: usize) {
        self.filled.clear();
        self.filled.resize(CACHE_SLOTS, false);
        self.keys.resize(CACHE_SLOTS, [0; 12]);
        self.clip.resize(CACHE_SLOTS, Vec4::ZERO);
        self.colors.resize(CACHE_SLOTS * k, 0.0);
        self.index.resize(CACHE_SLOTS, 0);
    }

    #[inline]
    fn key(v: &VertexIn) -> [u32; 12] {
        let o = v.obj.to_array().map(f32::to_bits);
        let n = v.normal.to_array().map(f32::to_bits);
        let c = v.color.map(f32::to_bits);
        [o[0], o[1], o[2], o[3], n[0], n[1], n[2], c[0], c[1], c[2], c[3], v.material]
    }

    /// The slot of a key: a hash of the position alone (the whole key is compared on a hit).
    #[inline]
    fn slot(key: &[u32; 12]) -> usize {
        let h = key[..3].iter().fold(0x811c_9dc5u32, |h, &w| (h ^ w).wrapping_mul(0x9e37_79b1));
        (h >> (32 - CACHE_SLOTS.trailing_zeros())) as usize
    }

    /// Key equality without a call to memcmp.
    #[inline]
    fn same(a: &[u32; 12], b: &[u32; 12]) -> bool {
        a.iter().zip(b).fold(0, |acc, (x, y)| acc | (x ^ y)) == 0
    }
}

/// What a vertex's colour varyings hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Layout {
    /// Primary and secondary colour (GL_SEPARATE_SPECULAR_COLOR with lighting on).
    pub(crate) separate: bool,
    /// Front and back colours (two-sided lighting on).
    pub(crate) two_sided: bool,
}

impl Layout {
    /// Floats per side.
    pub(crate) fn side_floats(self) -> usize {
        if self.separate { 6 } else { 3 }
    }

    /// Floats per vertex.
    pub(crate) fn floats(self) -> usize {
        self.side_floats() * if self.two_sided { 2 } else { 1 }
    }

    /// The fragment colour from a vertex's (or an interpolated) varyings: the chosen side's
    /// primary colour plus its secondary colour, clamped (the colour sum, GL 2.1 §3.9), as an
    /// 8-bit colour buffer stores it ([`unorm8`]).
    #[inline]
    pub(crate) fn color(self, front: bool, v: &[f32]) -> Color {
        let c = self.color_sum(front, v);
        Color::new(unorm8(c.r), unorm8(c.g), unorm8(c.b))
    }

    /// [`Layout::color`] before the colour buffer's rounding: what feedback mode reports.
    #[inline]
    pub(crate) fn color_sum(self, front: bool, v: &[f32]) -> Color {
        let o = if self.two_sided && !front { self.side_floats() } else { 0 };
        let c = Color::new(v[o], v[o + 1], v[o + 2]);
        if self.separate { (c + Color::new(v[o + 3], v[o + 4], v[o + 5])).clamp01() } else { c }
    }
}

/// A colour component as an 8-bit UNORM colour buffer holds it: c·255 in single precision,
/// rounded to the nearest integer with ties to even, divided by 255 again. GL says only
/// "rounded to nearest" (GL 2.1 §2.14.9); ties to even in single precision is what llvmpipe does
/// (its clear colour 0.3 is stored as 76, not 77), so images agree with Mesa's at ties.
/// `illum_core::color::to_unorm8` turns the result back into exactly that integer.
#[inline]
pub(crate) fn unorm8(c: f32) -> f32 {
    // Adding and subtracting 2^23 rounds a value in [0, 2^23) to an integer, ties to even
    // (IEEE 754's default rounding), without a call to rintf on CPUs lacking SSE4.1's roundss.
    // Multiplying by 1/255 instead of dividing may move the result by an ulp, which
    // to_unorm8's x·255 + 0.5 does not notice.
    const SHIFT: f32 = 8_388_608.0;
    ((c.clamp(0.0, 1.0) * 255.0 + SHIFT) - SHIFT) * (1.0 / 255.0)
}

/// Everything lighting needs for one draw, in eye space.
pub(crate) struct Lighting<'a> {
    pub(crate) lights: &'a [PreparedLight],
    pub(crate) model: LightingModel,
    pub(crate) viewer: Viewer,
    /// Material snapshots (front, back) that vertices refer to.
    pub(crate) materials: &'a [[Material; 2]],
    /// GL_COLOR_MATERIAL: the faces and parameters that follow the vertex colour.
    pub(crate) color_material: Option<([bool; 2], ColorMaterial)>,
    /// Per material snapshot and side, the material ready for lighting many normals at once
    /// where the lights allow it (see [`DistantLighting`]) and colour material does not change
    /// it per vertex; empty where none is.
    pub(crate) batched: &'a [[Option<DistantLighting>; 2]],
}

impl Lighting<'_> {
    /// [`Lighting::batched`] for `materials` under `lights`.
    pub(crate) fn batch(
        materials: &[[Material; 2]],
        lights: &[PreparedLight],
        model: &LightingModel,
        color_material: Option<([bool; 2], ColorMaterial)>,
    ) -> Vec<[Option<DistantLighting>; 2]> {
        let tracked = color_material.map_or([false; 2], |(faces, _)| faces);
        if tracked == [true; 2] || materials.len() > 64 {
            return Vec::new();
        }
        let batched: Vec<[Option<DistantLighting>; 2]> = materials
            .iter()
            .map(|m| {
                std::array::from_fn(|side| {
                    (!tracked[side]).then(|| DistantLighting::new(&m[side], lights, model)).flatten()
                })
            })
            .collect();
        if batched.iter().all(|b| b.iter().all(Option::is_none)) { Vec::new() } else { batched }
    }
}

/// The vertex stage of one draw.
pub(crate) struct VertexStage<'a> {
    pub(crate) modelview: Mat4,
    pub(crate) mvp: Mat4,
    pub(crate) normal_matrix: Mat3,
    /// GL_RESCALE_NORMAL's factor when enabled.
    pub(crate) rescale: Option<f32>,
    pub(crate) normalize: bool,
    pub(crate) lighting: Option<Lighting<'a>>,
    pub(crate) layout: Layout,
}

impl VertexStage<'_> {
    /// Transforms and lights the vertices of `source`, writing clip positions and colour
    /// varyings; large draws are split into chunks processed in parallel.
    pub(crate) fn run<S: VertexSource + ?Sized>(&self, source: &S, clip: &mut [Vec4], colors: &mut [f32]) {
        let k = self.layout.floats();
        debug_assert!(clip.len() == source.len() && colors.len() == source.len() * k);
        if source.len() <= VERTEX_CHUNK {
            let mut scratch = Scratch::default();
            let verts = source.chunk(0..source.len(), &mut scratch.verts);
            self.run_serial(verts, &mut scratch.cache, clip, colors);
            return;
        }
        clip.par_chunks_mut(VERTEX_CHUNK).zip(colors.par_chunks_mut(VERTEX_CHUNK * k)).enumerate().for_each_init(
            Scratch::default,
            |scratch, (i, (c, col))| {
                let start = i * VERTEX_CHUNK;
                let verts = source.chunk(start..start + c.len(), &mut scratch.verts);
                self.run_serial(verts, &mut scratch.cache, c, col);
            },
        );
    }

    /// [`VertexStage::run`] that keeps each distinct vertex once: the distinct vertices' clip
    /// positions and colours, and for every vertex of `source` the index of its copy among them.
    /// Repeats are found within chunks (the vertex cache), which is where the shared corners of
    /// a mesh's consecutive triangles are; the rasterizer then projects each of them once.
    pub(crate) fn run_unique<S: VertexSource + ?Sized>(&self, source: &S) -> Unique {
        self.run_chunks(source, true)
    }

    fn run_chunks<S: VertexSource + ?Sized>(&self, source: &S, dedup: bool) -> Unique {
        let n = source.len();
        let k = self.layout.floats();
        let chunk = |scratch: &mut Scratch, start: usize| {
            let end = (start + VERTEX_CHUNK).min(n);
            let verts = source.chunk(start..end, &mut scratch.verts);
            let mut out = Unique::default();
            self.run_unique_serial(verts, &mut scratch.cache, &mut out, dedup);
            out
        };
        let parts: Vec<Unique> = if n <= VERTEX_CHUNK {
            vec![chunk(&mut Scratch::default(), 0)]
        } else {
            (0..n).into_par_iter().step_by(VERTEX_CHUNK).map_init(Scratch::default, chunk).collect()
        };
        let mut all = Unique {
            clip: Vec::with_capacity(parts.iter().map(|p| p.clip.len()).sum()),
            colors: Vec::with_capacity(parts.iter().map(|p| p.colors.len()).sum()),
            remap: Vec::with_capacity(n),
        };
        for part in parts {
            let base = all.clip.len() as u32;
            all.clip.extend_from_slice(&part.clip);
            all.colors.extend_from_slice(&part.colors);
            all.remap.extend(part.remap.iter().map(|&i| base + i));
        }
        debug_assert_eq!(all.colors.len(), all.clip.len() * k);
        all
    }

    /// [`VertexStage::run_unique`] of vertices known to be distinct: each one is processed, and
    /// the remap is left empty.
    pub(crate) fn run_each<S: VertexSource + ?Sized>(&self, source: &S) -> Unique {
        self.run_chunks(source, false)
    }

    fn run_unique_serial(&self, verts: &[VertexIn], cache: &mut VertexCache, out: &mut Unique, dedup: bool) {
        let k = self.layout.floats();
        cache.reset(k);
        // First the distinct vertices (their indices in `verts`), then their results.
        let firsts = &mut cache.firsts;
        firsts.clear();
        if !dedup {
            firsts.extend(0..verts.len() as u32);
        }
        out.remap.reserve(if dedup { verts.len() } else { 0 });
        for (i, v) in verts.iter().enumerate().filter(|_| dedup) {
            let key = VertexCache::key(v);
            let slot = VertexCache::slot(&key);
            if cache.filled[slot] && VertexCache::same(&cache.keys[slot], &key) {
                out.remap.push(cache.index[slot]);
                continue;
            }
            let index = firsts.len() as u32;
            firsts.push(i as u32);
            out.remap.push(index);
            cache.filled[slot] = true;
            cache.keys[slot] = key;
            cache.index[slot] = index;
        }
        out.clip.extend(firsts.iter().map(|&i| self.mvp * verts[i as usize].obj));
        out.colors.resize(firsts.len() * k, 0.0);
        match &self.lighting {
            None => {
                for (&i, col) in firsts.iter().zip(out.colors.chunks_exact_mut(k)) {
                    let c = verts[i as usize].color;
                    col[..3].copy_from_slice(&Color::new(c[0], c[1], c[2]).clamp01().to_array());
                }
            }
            Some(lit) => self.light_many(lit, verts, firsts, &mut out.colors),
        }
    }

    /// [`VertexStage::light`] of the vertices `verts[i]` for `i` in `which`, into consecutive
    /// slots of `out`: [`LANES`] at a time where [`Lighting::batched`] allows it.
    fn light_many(&self, lit: &Lighting<'_>, verts: &[VertexIn], which: &[u32], out: &mut [f32]) {
        let k = self.layout.floats();
        let mut groups = which.chunks_exact(LANES);
        let mut outs = out.chunks_exact_mut(LANES * k);
        for (group, out) in (&mut groups).zip(&mut outs) {
            let first = &verts[group[0] as usize];
            let material = first.material;
            let batched = lit.batched.get(material as usize);
            if batched.is_none() || group.iter().any(|&i| verts[i as usize].material != material) {
                for (&i, o) in group.iter().zip(out.chunks_exact_mut(k)) {
                    self.light(lit, &verts[i as usize], o);
                }
                continue;
            }
            let batched = batched.unwrap_or_else(|| unreachable!());
            let n: [Vec3; LANES] = std::array::from_fn(|j| self.eye_normal(&verts[group[j] as usize]));
            let sides = if self.layout.two_sided { 2 } else { 1 };
            for (side, fast) in batched.iter().enumerate().take(sides) {
                let o = side * self.layout.side_floats();
                let Some(fast) = fast else {
                    for (j, &i) in group.iter().enumerate() {
                        let v = &verts[i as usize];
                        let n = if side == 0 { n[j] } else { -n[j] };
                        let (base, spec) = self.light_side(lit, v, n, side);
                        self.store(&mut out[j * k + o..], base, spec);
                    }
                    continue;
                };
                let (base, spec) = if side == 0 { fast.parts(&n) } else { fast.parts(&n.map(|n| -n)) };
                for j in 0..LANES {
                    self.store(&mut out[j * k + o..], base[j], spec[j]);
                }
            }
        }
        for (&i, o) in groups.remainder().iter().zip(outs.into_remainder().chunks_exact_mut(k)) {
            self.light(lit, &verts[i as usize], o);
        }
    }

    /// One chunk of [`VertexStage::run`]. A vertex that repeats one already processed in the
    /// chunk (same position, normal, colour and material, bit for bit: a shared corner of
    /// non-indexed triangles) takes that vertex's results from `cache` instead of being lit
    /// again; the results are the same, since they depend on nothing else.
    fn run_serial(&self, verts: &[VertexIn], cache: &mut VertexCache, clip: &mut [Vec4], colors: &mut [f32]) {
        let k = self.layout.floats();
        cache.reset(k);
        for ((v, c), out) in verts.iter().zip(clip.iter_mut()).zip(colors.chunks_exact_mut(k)) {
            let key = VertexCache::key(v);
            let slot = VertexCache::slot(&key);
            if cache.filled[slot] && VertexCache::same(&cache.keys[slot], &key) {
                *c = cache.clip[slot];
                out.copy_from_slice(&cache.colors[slot * k..(slot + 1) * k]);
                continue;
            }
            *c = self.mvp * v.obj;
            match &self.lighting {
                None => {
                    let col = Color::new(v.color[0], v.color[1], v.color[2]).clamp01();
                    out[..3].copy_from_slice(&col.to_array());
                }
                Some(lit) => self.light(lit, v, out),
            }
            cache.filled[slot] = true;
            cache.keys[slot] = key;
            cache.clip[slot] = *c;
            cache.colors[slot * k..(slot + 1) * k].copy_from_slice(out);
        }
    }

    /// The alpha of a vertex's colour: the material's diffuse alpha when lit (the colour's when
    /// colour material tracks the diffuse colour), the current colour's when unlit; clamped.
    pub(crate) fn alpha(&self, v: &VertexIn) -> f32 {
        let a = match &self.lighting {
            None => v.color[3],
            Some(lit) => match lit.color_material {
                Some((faces, ColorMaterial::Diffuse | ColorMaterial::AmbientAndDiffuse)) if faces[0] => v.color[3],
                _ => lit.materials[v.material as usize][0].alpha,
            },
        };
        a.clamp(0.0, 1.0)
    }

    /// The eye-space normal of a vertex as lighting uses it (rescaled, normalised).
    #[inline]
    fn eye_normal(&self, v: &VertexIn) -> Vec3 {
        let mut n = self.normal_matrix * v.normal;
        if let Some(f) = self.rescale {
            n *= f;
        }
        if self.normalize {
            n = n.normalize_or_zero();
        }
        n
    }

    /// The primary and specular sums of one side of a vertex with eye-space normal `n` (already
    /// flipped for the back).
    #[inline]
    fn light_side(&self, lit: &Lighting<'_>, v: &VertexIn, n: Vec3, side: usize) -> (Color, Color) {
        let eye = self.modelview * v.obj;
        // VP_pli uses V/V.w (§2.14.1); w = 0 is undefined in GL and left unscaled here.
        let p = if eye.w != 0.0 && eye.w != 1.0 { eye.truncate() / eye.w } else { eye.truncate() };
        let color = Color::new(v.color[0], v.color[1], v.color[2]);
        let mut m = lit.materials[v.material as usize][side];
        if let Some((faces, tracking)) = lit.color_material
            && faces[side]
        {
            m = tracking.apply(&m, color);
            if matches!(tracking, ColorMaterial::Diffuse | ColorMaterial::AmbientAndDiffuse) {
                m.alpha = v.color[3];
            }
        }
        illuminate_parts_prepared(p, n, &m, lit.lights, &lit.model, &lit.viewer)
    }

    /// One side's clamped colour varyings at the start of `out`.
    #[inline]
    fn store(&self, out: &mut [f32], base: Color, spec: Color) {
        if self.layout.separate {
            out[..3].copy_from_slice(&base.clamp01().to_array());
            out[3..6].copy_from_slice(&spec.clamp01().to_array());
        } else {
            out[..3].copy_from_slice(&(base + spec).clamp01().to_array());
        }
    }

    /// GL's per-vertex lighting (GL 2.1 §2.14.1) of one vertex into `out`.
    #[inline]
    fn light(&self, lit: &Lighting<'_>, v: &VertexIn, out: &mut [f32]) {
        let n = self.eye_normal(v);
        let sides = if self.layout.two_sided { 2 } else { 1 };
        for side in 0..sides {
            // The back of a two-sided surface is lit with the flipped normal (§2.14.1).
            let n = if side == 0 { n } else { -n };
            let (base, spec) = self.light_side(lit, v, n, side);
            self.store(&mut out[side * self.layout.side_floats()..], base, spec);
        }
    }
}

/// What must be equal for two primitives to share a batch.
#[derive(Clone, Copy, Debug, PartialEq)]
struct BatchKey {
    state: DrawState,
    layout: Layout,
    flat: bool,
    /// Varyings after the colours (a textured vertex's clip position).
    extra: usize,
    /// The epoch of the texturing state of a textured batch.
    texture_epoch: Option<u64>,
}

impl BatchKey {
    /// Floats per vertex.
    fn stride(&self) -> usize {
        self.layout.floats() + self.extra
    }
}

/// Triangles waiting to be drawn.
#[derive(Debug, Default)]
pub(crate) struct Pending {
    key: Option<BatchKey>,
    clip: Vec<Vec4>,
    colors: Vec<f32>,
    triangles: Vec<[u32; 3]>,
    /// Flat shading: the colour varyings of each triangle's provoking vertex.
    flat_colors: Vec<f32>,
    /// A textured batch's texturing.
    texture: Option<TextureStage>,
    /// A textured batch's texture coordinates, [`TextureStage::coord_floats`] per vertex (not
    /// varyings: the shader evaluates them from its triangle's vertices).
    tex_coords: Vec<f32>,
}

struct SmoothShader {
    layout: Layout,
}

impl Shader for SmoothShader {
    #[inline]
    fn shade(&self, _tri_idx: u32, front_facing: bool, varyings: &[f32]) -> Color {
        self.layout.color(front_facing, varyings)
    }
}

/// [`SmoothShader`] for the common layout, one colour per vertex: the interpolated colour as the
/// colour buffer stores it, with nothing to choose.
struct SingleColorShader;

impl Shader for SingleColorShader {
    #[inline]
    fn shade(&self, _tri_idx: u32, _front_facing: bool, v: &[f32]) -> Color {
        Color::new(unorm8(v[0]), unorm8(v[1]), unorm8(v[2]))
    }
}

struct FlatShader<'a> {
    layout: Layout,
    table: &'a [f32],
}

impl Shader for FlatShader<'_> {
    #[inline]
    fn shade(&self, tri_idx: u32, front_facing: bool, _varyings: &[f32]) -> Color {
        let k = self.layout.floats();
        let o = tri_idx as usize * k;
        self.layout.color(front_facing, &self.table[o..o + k])
    }
}

impl Pending {
    /// Makes room for a primitive drawn under `state`; draws what is pending first if it was
    /// collected under other state.
    pub(crate) fn prepare(&mut self, fb: &mut Framebuffer, state: DrawState, layout: Layout, flat: bool) {
        self.prepare_textured(fb, state, layout, flat, None);
    }

    /// [`Pending::prepare`] for primitives textured by `texture`, whose vertices carry their
    /// clip position after the colours ([`CLIP_VARYINGS`]) and their texture coordinates beside
    /// ([`Pending::add_tex_coords`]).
    pub(crate) fn prepare_textured(
        &mut self,
        fb: &mut Framebuffer,
        state: DrawState,
        layout: Layout,
        flat: bool,
        texture: Option<&TextureStage>,
    ) {
        let key = BatchKey {
            state,
            layout,
            flat,
            extra: if texture.is_some() { CLIP_VARYINGS } else { 0 },
            texture_epoch: texture.map(TextureStage::epoch),
        };
        if self.key != Some(key) {
            self.flush(fb);
            self.key = Some(key);
            self.texture = texture.cloned();
        }
    }

    /// Appends processed vertices; returns the index of the first.
    pub(crate) fn add_vertices(&mut self, clip: &[Vec4], colors: &[f32]) -> u32 {
        let base = self.clip.len() as u32;
        self.clip.extend_from_slice(clip);
        self.colors.extend_from_slice(colors);
        base
    }

    /// Appends the texture coordinates of the vertices a textured batch's
    /// [`Pending::add_vertices`] appended.
    pub(crate) fn add_tex_coords(&mut self, coords: &[f32]) {
        self.tex_coords.extend_from_slice(coords);
    }

    /// Appends a triangle of vertices returned by [`Pending::add_vertices`]; in flat shading
    /// `provoking` holds the colour varyings it takes.
    pub(crate) fn add_triangle(&mut self, tri: [u32; 3], provoking: &[f32]) {
        self.triangles.push(tri);
        if self.key.is_some_and(|k| k.flat) {
            self.flat_colors.extend_from_slice(provoking);
        }
    }

    /// Appends a triangle whose flat colour is that of pending vertex `provoking`.
    pub(crate) fn add_triangle_provoked(&mut self, tri: [u32; 3], provoking: u32) {
        self.triangles.push(tri);
        if let Some(key) = self.key.filter(|k| k.flat) {
            let o = provoking as usize * key.stride();
            self.flat_colors.extend_from_slice(&self.colors[o..o + key.layout.floats()]);
        }
    }

    /// Draws everything pending.
    pub(crate) fn flush(&mut self, fb: &mut Framebuffer) {
        if let Some(key) = self.key
            && !self.triangles.is_empty()
            && let Some(texture) = &self.texture
        {
            let batch =
                Batch { clip: &self.clip, varyings: &self.colors, stride: key.stride(), triangles: &self.triangles };
            let flat = key.flat.then_some(&self.flat_colors[..]);
            let shader = TexturedShader::new(
                key.layout,
                flat,
                texture,
                &key.state,
                &self.clip,
                &self.tex_coords,
                &self.triangles,
                fb.height,
            );
            draw_triangles(fb, &key.state, &batch, &shader);
        } else if let Some(key) = self.key
            && !self.triangles.is_empty()
        {
            let stride = if key.flat { 0 } else { key.layout.floats() };
            let batch = Batch {
                clip: &self.clip,
                varyings: if key.flat { &[] } else { &self.colors },
                stride,
                triangles: &self.triangles,
            };
            if key.flat {
                draw_triangles(fb, &key.state, &batch, &FlatShader { layout: key.layout, table: &self.flat_colors });
            } else {
                if key.layout == (Layout { separate: false, two_sided: false }) {
                    draw_triangles(fb, &key.state, &batch, &SingleColorShader);
                } else {
                    draw_triangles(fb, &key.state, &batch, &SmoothShader { layout: key.layout });
                }
            }
        }
        self.clip.clear();
        self.colors.clear();
        self.triangles.clear();
        self.flat_colors.clear();
        self.tex_coords.clear();
    }
}

/// Draws one segment with colours `ca` and `cb` (varyings of `layout`, front side), or the
/// constant `flat` colour.
pub(crate) fn line(
    fb: &mut Framebuffer,
    state: &DrawState,
    layout: Layout,
    (a, ca): (Vec4, &[f32]),
    (b, cb): (Vec4, &[f32]),
    flat: Option<Color>,
) {
    match flat {
        Some(c) => draw_line(fb, state, (a, &[]), (b, &[]), &|_| c),
        None => draw_line(fb, state, (a, ca), (b, cb), &|v| layout.color(true, v)),
    }
}

/// Rasterizes a point of size 1: the fragment whose square contains the window position
/// (GL 2.1 §3.3), if the point lies in the view volume; depth-tested like any fragment.
pub(crate) fn point(fb: &mut Framebuffer, state: &DrawState, clip: Vec4, color: Color) {
    if clip.w.is_nan() || clip.w <= 0.0 || clip.x.abs() > clip.w || clip.y.abs() > clip.w || clip.z.abs() > clip.w {
        return;
    }
    let vp = &state.viewport;
    let inv_w = 1.0 / clip.w;
    let x = ((clip.x * inv_w + 1.0) * 0.5 * vp.width as f32 + vp.x as f32).floor();
    let y = ((clip.y * inv_w + 1.0) * 0.5 * vp.height as f32 + vp.y as f32).floor();
    let (n, f) = state.depth_range;
    let z = ((clip.z * inv_w * (f - n) + (n + f)) * 0.5).clamp(0.0, 1.0);
    let Some((x0, y0, x1, y1)) = vp.pixel_bounds(fb.width, fb.height) else { return };
    let inside_x = x >= x0 as f32 && x <= x1 as f32;
    let inside_y = y >= y0 as f32 && y <= y1 as f32;
    if !inside_x || !inside_y {
        return;
    }
    let idx = y as usize * fb.width as usize + x as usize;
    if let Some(func) = state.depth_test {
        if !depth_passes(func, z, fb.depth[idx]) {
            return;
        }
        if state.depth_write {
            fb.depth[idx] = z;
        }
    }
    fb.color[idx] = color;
}

fn depth_passes(func: illum_raster::pipeline::DepthFunc, z: f32, stored: f32) -> bool {
    use illum_raster::pipeline::DepthFunc as F;
    match func {
        F::Never => false,
        F::Less => z < stored,
        F::Equal => z == stored,
        F::LessEqual => z <= stored,
        F::Greater => z > stored,
        F::NotEqual => z != stored,
        F::GreaterEqual => z >= stored,
        F::Always => true,
    }
}

/// The signed area of a polygon in window coordinates (GL 2.1 §2.14.1, the facing test), from
/// clip positions; positive when counter-clockwise.
pub(crate) fn window_area(state: &DrawState, clip: &[Vec4]) -> f32 {
    let vp = &state.viewport;
    let win = |c: &Vec4| {
        let w = if c.w != 0.0 { c.w } else { f32::MIN_POSITIVE };
        ((c.x / w + 1.0) * 0.5 * vp.width as f32, (c.y / w + 1.0) * 0.5 * vp.height as f32)
    };
    let n = clip.len();
    let mut a = 0.0;
    for i in 0..n {
        let (x0, y0) = win(&clip[i]);
        let (x1, y1) = win(&clip[(i + 1) % n]);
        a += x0 * y1 - x1 * y0;
    }
    0.5 * a
}

#[cfg(test)]
mod tests {
    use super::*;
    use illum_lighting::LightingModel;

    fn stage(layout: Layout, lighting: Option<Lighting<'_>>) -> VertexStage<'_> {
        VertexStage {
            modelview: Mat4::IDENTITY,
            mvp: Mat4::IDENTITY,
            normal_matrix: Mat3::IDENTITY,
            rescale: None,
            normalize: false,
            lighting,
            layout,
        }
    }

    fn vertex(color: [f32; 4]) -> VertexIn {
        VertexIn { obj: Vec4::new(0.0, 0.0, 0.0, 1.0), normal: Vec3::Z, color, material: 0 }
    }

    #[test]
    fn unlit_colours_are_clamped_per_vertex() {
        let s = stage(Layout { separate: false, two_sided: false }, None);
        let (mut clip, mut col) = (vec![Vec4::ZERO; 1], vec![0.0; 3]);
        s.run(&[vertex([1.5, -0.5, 0.25, 1.0])][..], &mut clip, &mut col);
        assert_eq!(col, [1.0, 0.0, 0.25]);
        assert_eq!(clip[0], Vec4::new(0.0, 0.0, 0.0, 1.0));
    }

    #[test]
    fn default_light_and_material_by_hand() {
        // GL's defaults: light 0 white from +z, material 0.2/0.8, global ambient 0.2:
        // c = 0.2·0.2 + 0.8·1·(n·l = 1) = 0.84 everywhere the normal faces the viewer.
        let viewer = Viewer { position: Vec3::ZERO, direction: Vec3::Z };
        let lights = illum_lighting::prepare_lights(
            &[illum_lighting::Light::distant(Vec3::Z, Color::WHITE)],
            &LightingModel::opengl(),
            &viewer,
        );
        let materials = [[Material::default(); 2]];
        let lit = Lighting {
            lights: &lights,
            model: LightingModel::opengl(),
            viewer,
            materials: &materials,
            color_material: None,
            batched: &[],
        };
        let layout = Layout { separate: false, two_sided: true };
        let s = stage(layout, Some(lit));
        let (mut clip, mut col) = (vec![Vec4::ZERO; 1], vec![0.0; 6]);
        s.run(&[vertex([1.0; 4])][..], &mut clip, &mut col);
        assert!((col[0] - 0.84).abs() < 1e-6);
        // The back is lit with −n: only the ambient term 0.04 survives.
        assert!((col[3] - 0.04).abs() < 1e-6);
        assert_eq!(layout.color(false, &col).r, unorm8(0.04));
    }

    #[test]
    fn separate_specular_sums_after_clamping_each_part() {
        let layout = Layout { separate: true, two_sided: false };
        let v = [0.9, 0.5, 0.0, 0.4, 0.2, 0.1];
        assert_eq!(layout.color(true, &v), Color::new(1.0, unorm8(0.7), unorm8(0.1)));
    }

    #[test]
    fn the_colour_buffer_rounds_ties_to_even_like_llvmpipe() {
        use illum_core::color::to_unorm8;
        // 0.3·255 = 76.5 in single precision: llvmpipe stores 76.
        assert_eq!(to_unorm8(unorm8(0.3)), 76);
        assert_eq!(to_unorm8(unorm8(1.5 / 255.0)), 2);
        assert_eq!(to_unorm8(unorm8(0.25 / 255.0 + 0.5)), 128);
        for i in 0..=255u8 {
            assert_eq!(to_unorm8(unorm8(f32::from(i) / 255.0)), i);
        }
        assert_eq!(unorm8(-1.0), 0.0);
        assert_eq!(unorm8(7.0), 1.0);
    }

    #[test]
    fn facing_follows_the_winding_in_window_space() {
        let state = DrawState::new(10, 10);
        let ccw = [Vec4::new(-1.0, -1.0, 0.0, 1.0), Vec4::new(1.0, -1.0, 0.0, 1.0), Vec4::new(0.0, 1.0, 0.0, 1.0)];
        assert!((window_area(&state, &ccw) - 50.0).abs() < 1e-4);
        let cw = [ccw[0], ccw[2], ccw[1]];
        assert!(window_area(&state, &cw) < 0.0);
    }

    #[test]
    fn a_point_lands_in_the_pixel_containing_it() {
        let mut fb = Framebuffer::new(4, 4, Color::BLACK);
        let state = DrawState { depth_test: None, ..DrawState::new(4, 4) };
        // Window (2.5, 1.25) → pixel (2, 1).
        point(&mut fb, &state, Vec4::new(0.25, -0.375, 0.0, 1.0), Color::WHITE);
        assert_eq!(fb.pixel(2, 1), Color::WHITE);
        assert_eq!(fb.color.iter().filter(|c| **c == Color::WHITE).count(), 1);
        point(&mut fb, &state, Vec4::new(2.0, 0.0, 0.0, 1.0), Color::WHITE);
        assert_eq!(fb.color.iter().filter(|c| **c == Color::WHITE).count(), 1, "outside the view volume");
    }
}
