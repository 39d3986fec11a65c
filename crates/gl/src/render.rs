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
use illum_raster::Rgba8Framebuffer;
use illum_raster::fragment::{Fog, to_unorm8};
use illum_raster::line::for_each_line_fragment;
use illum_raster::pipeline::{
    BLOCK, Batch, DrawState, Fragment, FragmentRun, FragmentShader, Shader, draw_triangles_forward,
    draw_triangles_rgba8, process_fragment,
};
use rayon::prelude::*;

use crate::texturing::stage::TextureStage;
use crate::texturing::stage_forward::TexturedFragments;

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
    /// The current secondary colour at the call (glSecondaryColor, GL 1.4).
    pub(crate) secondary: [f32; 3],
    /// The current fog coordinate at the call (glFogCoord, GL 1.4).
    pub(crate) fog: f32,
}

impl VertexIn {
    #[cfg(test)]
    /// A vertex with the given position, normal, colour and material, and GL's initial
    /// secondary colour (black) and fog coordinate (0).
    pub(crate) fn new(obj: Vec4, normal: Vec3, color: [f32; 4], material: u32) -> VertexIn {
        VertexIn { obj, normal, color, material, secondary: [0.0; 3], fog: 0.0 }
    }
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
    keys: Vec<[u32; KEY]>,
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

/// Words of a [`VertexCache`] key.
const KEY: usize = 16;

impl VertexCache {
    fn reset(&mut self, k: usize) {
        self.filled.clear();
        self.filled.resize(CACHE_SLOTS, false);
        self.keys.resize(CACHE_SLOTS, [0; KEY]);
        self.clip.resize(CACHE_SLOTS, Vec4::ZERO);
        self.colors.resize(CACHE_SLOTS * k, 0.0);
        self.index.resize(CACHE_SLOTS, 0);
    }

    #[inline]
    fn key(v: &VertexIn) -> [u32; KEY] {
        let o = v.obj.to_array().map(f32::to_bits);
        let n = v.normal.to_array().map(f32::to_bits);
        let c = v.color.map(f32::to_bits);
        let s = v.secondary.map(f32::to_bits);
        [
            o[0],
            o[1],
            o[2],
            o[3],
            n[0],
            n[1],
            n[2],
            c[0],
            c[1],
            c[2],
            c[3],
            v.material,
            s[0],
            s[1],
            s[2],
            v.fog.to_bits(),
        ]
    }

    /// The slot of a key: a hash of the position alone (the whole key is compared on a hit).
    #[inline]
    fn slot(key: &[u32; KEY]) -> usize {
        let h = key[..3].iter().fold(0x811c_9dc5u32, |h, &w| (h ^ w).wrapping_mul(0x9e37_79b1));
        (h >> (32 - CACHE_SLOTS.trailing_zeros())) as usize
    }

    /// Key equality without a call to memcmp.
    #[inline]
    fn same(a: &[u32; KEY], b: &[u32; KEY]) -> bool {
        a.iter().zip(b).fold(0, |acc, (x, y)| acc | (x ^ y)) == 0
    }
}

/// What a vertex's varyings hold, in this order: per side (front, then back with two-sided
/// lighting) the primary colour (RGB, or RGBA where `alpha`) and the secondary colour (RGB,
/// where `separate`); then the fog coordinate (where `fog`); then 4 texture coordinates
/// (s, t, r, q) per texture unit in use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) struct Layout {
    /// A secondary colour: the specular sum with GL_SEPARATE_SPECULAR_COLOR and lighting on,
    /// the current secondary colour with GL_COLOR_SUM and lighting off (GL 1.5 §3.9).
    pub(crate) separate: bool,
    /// Front and back colours (two-sided lighting on).
    pub(crate) two_sided: bool,
    /// The primary colour's alpha (the forward path's draws carry it).
    pub(crate) alpha: bool,
    /// The fog coordinate (GL_FOG on).
    pub(crate) fog: bool,
    /// Texture units whose coordinates are interpolated.
    pub(crate) tex_units: u8,
}

impl Layout {
    /// The colour layout of a deferred draw: RGB colours only.
    pub(crate) fn colors(separate: bool, two_sided: bool) -> Layout {
        Layout { separate, two_sided, alpha: false, fog: false, tex_units: 0 }
    }

    /// Floats of a side's primary colour.
    pub(crate) fn primary_floats(self) -> usize {
        if self.alpha { 4 } else { 3 }
    }

    /// Floats per side.
    pub(crate) fn side_floats(self) -> usize {
        self.primary_floats() + if self.separate { 3 } else { 0 }
    }

    /// Floats of the colours of both sides.
    pub(crate) fn color_floats(self) -> usize {
        self.side_floats() * if self.two_sided { 2 } else { 1 }
    }

    /// Where the fog coordinate is.
    pub(crate) fn fog_offset(self) -> usize {
        self.color_floats()
    }

    /// Where texture unit `unit`'s (s, t, r, q) are.
    pub(crate) fn tex_offset(self, unit: usize) -> usize {
        self.color_floats() + usize::from(self.fog) + 4 * unit
    }

    /// Floats per vertex.
    pub(crate) fn floats(self) -> usize {
        self.tex_offset(usize::from(self.tex_units))
    }

    /// The fragment colour from a vertex's (or an interpolated) varyings: the chosen side's
    /// primary colour plus its secondary colour, clamped (the colour sum, GL 2.1 §3.9), as an
    /// 8-bit colour buffer stores it (alpha 255: the deferred path's colour buffer keeps none).
    #[inline]
    pub(crate) fn color(self, front: bool, v: &[f32]) -> [u8; 4] {
        let c = self.color_sum(front, v);
        [to_unorm8(c.r), to_unorm8(c.g), to_unorm8(c.b), 255]
    }

    /// [`Layout::color`] before the colour buffer's rounding: what feedback mode reports.
    #[inline]
    pub(crate) fn color_sum(self, front: bool, v: &[f32]) -> Color {
        let o = if self.two_sided && !front { self.side_floats() } else { 0 };
        let c = Color::new(v[o], v[o + 1], v[o + 2]);
        if self.separate {
            let s = o + self.primary_floats();
            (c + Color::new(v[s], v[s + 1], v[s + 2])).clamp01()
        } else {
            c
        }
    }

    /// The chosen side's primary RGBA and secondary RGB (zero where there is none), as the
    /// forward path's fragment shader reads them (alpha 1 where the layout has none).
    #[inline]
    pub(crate) fn sides(self, front: bool, v: &[f32]) -> ([f32; 4], [f32; 3]) {
        let o = if self.two_sided && !front { self.side_floats() } else { 0 };
        let a = if self.alpha { v[o + 3] } else { 1.0 };
        let primary = [v[o], v[o + 1], v[o + 2], a];
        let s = o + self.primary_floats();
        let secondary = if self.separate { [v[s], v[s + 1], v[s + 2]] } else { [0.0; 3] };
        (primary, secondary)
    }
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
    /// With fog on: the fog coordinate is the eye-space distance |z_e| (GL_FRAGMENT_DEPTH, as
    /// Mesa approximates it) rather than the vertex's glFogCoord.
    pub(crate) fog_from_depth: bool,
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
                    self.unlit(&verts[i as usize], col);
                }
            }
            Some(lit) => self.light_many(lit, verts, firsts, &mut out.colors),
        }
        if self.layout.floats() > self.layout.color_floats() {
            for (&i, col) in firsts.iter().zip(out.colors.chunks_exact_mut(k)) {
                self.extras(&verts[i as usize], col);
            }
        }
    }

    /// An unlit vertex's colour varyings: the current colour (and secondary colour), clamped
    /// (GL 2.1 §2.14.6).
    #[inline]
    fn unlit(&self, v: &VertexIn, out: &mut [f32]) {
        let c = v.color;
        out[..3].copy_from_slice(&Color::new(c[0], c[1], c[2]).clamp01().to_array());
        if self.layout.alpha {
            out[3] = c[3].clamp(0.0, 1.0);
        }
        if self.layout.separate {
            let o = self.layout.primary_floats();
            out[o..o + 3].copy_from_slice(&Color::from_array(v.secondary).clamp01().to_array());
        }
    }

    /// The varyings after the colours: the fog coordinate and the texture coordinates.
    #[inline]
    fn extras(&self, v: &VertexIn, out: &mut [f32]) {
        if self.layout.fog {
            out[self.layout.fog_offset()] = if self.fog_from_depth {
                // Mesa's GL_EYE_PLANE_ABSOLUTE_NV, the specification's allowed approximation of
                // the eye distance (GL 1.5 §3.10): |z_e| of the eye-space position.
                (self.modelview * v.obj).z.abs()
            } else {
                v.fog
            };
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
                        let (base, spec, alpha) = self.light_side(lit, v, n, side);
                        self.store(&mut out[j * k + o..], base, spec, alpha);
                    }
                    continue;
                };
                // Batched only where colour material leaves the side's material alone.
                let alpha = lit.materials[material as usize][side].alpha;
                let (base, spec) = if side == 0 { fast.parts(&n) } else { fast.parts(&n.map(|n| -n)) };
                for j in 0..LANES {
                    self.store(&mut out[j * k + o..], base[j], spec[j], alpha);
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
                None => self.unlit(v, out),
                Some(lit) => self.light(lit, v, out),
            }
            self.extras(v, out);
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
    /// flipped for the back), and the side's alpha (its material's diffuse alpha, §2.14.1).
    #[inline]
    fn light_side(&self, lit: &Lighting<'_>, v: &VertexIn, n: Vec3, side: usize) -> (Color, Color, f32) {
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
        let (base, spec) = illuminate_parts_prepared(p, n, &m, lit.lights, &lit.model, &lit.viewer);
        (base, spec, m.alpha)
    }

    /// One side's clamped colour varyings at the start of `out`.
    #[inline]
    fn store(&self, out: &mut [f32], base: Color, spec: Color, alpha: f32) {
        if self.layout.separate {
            out[..3].copy_from_slice(&base.clamp01().to_array());
            let o = self.layout.primary_floats();
            out[o..o + 3].copy_from_slice(&spec.clamp01().to_array());
        } else {
            out[..3].copy_from_slice(&(base + spec).clamp01().to_array());
        }
        if self.layout.alpha {
            out[3] = alpha.clamp(0.0, 1.0);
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
            let (base, spec, alpha) = self.light_side(lit, v, n, side);
            self.store(&mut out[side * self.layout.side_floats()..], base, spec, alpha);
        }
    }
}

/// What the fragment shader does after interpolation, in GL 1.5's order (§3.8-3.10): texturing,
/// the colour sum (where the layout has a secondary colour), fog.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct FragmentStage {
    /// Fog, or `None` when GL_FOG is off.
    pub(crate) fog: Option<Fog>,
}

/// What must be equal for two primitives to share a batch.
#[derive(Clone, Debug, PartialEq)]
struct BatchKey {
    state: DrawState,
    layout: Layout,
    flat: bool,
    stage: FragmentStage,
    /// The forward path (every fragment shaded and taken through the per-fragment
    /// operations), not the deferred one.
    forward: bool,
    /// The epoch of the texturing state of a textured batch (textured batches take the forward
    /// path).
    texture_epoch: Option<u64>,
}

/// Triangles waiting to be drawn.
#[derive(Debug, Default)]
pub(crate) struct Pending {
    key: Option<BatchKey>,
    clip: Vec<Vec4>,
    colors: Vec<f32>,
    triangles: Vec<[u32; 3]>,
    /// Flat shading: the varyings of each triangle's provoking vertex.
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

impl Shader<[u8; 4]> for SmoothShader {
    #[inline]
    fn shade(&self, _tri_idx: u32, front_facing: bool, varyings: &[f32]) -> [u8; 4] {
        self.layout.color(front_facing, varyings)
    }
}

/// [`SmoothShader`] for the common layout, one colour per vertex: the interpolated colour as the
/// colour buffer stores it, with nothing to choose.
struct SingleColorShader;

impl Shader<[u8; 4]> for SingleColorShader {
    #[inline]
    fn shade(&self, _tri_idx: u32, _front_facing: bool, v: &[f32]) -> [u8; 4] {
        [to_unorm8(v[0]), to_unorm8(v[1]), to_unorm8(v[2]), 255]
    }
}

struct FlatShader<'a> {
    layout: Layout,
    table: &'a [f32],
}

impl Shader<[u8; 4]> for FlatShader<'_> {
    #[inline]
    fn shade(&self, tri_idx: u32, front_facing: bool, _varyings: &[f32]) -> [u8; 4] {
        let k = self.layout.floats();
        let o = tri_idx as usize * k;
        self.layout.color(front_facing, &self.table[o..o + k])
    }
}

/// The forward path's fragment shader: the chosen side's colours (interpolated, or the
/// provoking vertex's in flat shading), texturing, the colour sum, fog.
pub(crate) struct ForwardShader<'a> {
    pub(crate) layout: Layout,
    /// Flat shading: per primitive, the provoking vertex's varyings (whose colours are used).
    pub(crate) flat: Option<&'a [f32]>,
    pub(crate) stage: &'a FragmentStage,
    pub(crate) texture: Option<&'a TexturedFragments<'a>>,
}

impl FragmentShader for ForwardShader<'_> {
    #[inline]
    fn shade(&self, frag: &Fragment<'_>) -> [f32; 4] {
        let layout = self.layout;
        let colors = match self.flat {
            Some(table) => {
                let k = layout.floats();
                &table[frag.prim as usize * k..(frag.prim as usize + 1) * k]
            }
            None => frag.varyings,
        };
        let (mut c, secondary) = layout.sides(frag.front, colors);
        if let Some(texture) = self.texture {
            c = texture.apply(frag.prim, frag.x, frag.y, c);
        }
        if layout.separate {
            // The colour sum (§3.9): the secondary colour's RGB added, clamped.
            for ch in 0..3 {
                c[ch] = (c[ch] + secondary[ch]).clamp(0.0, 1.0);
            }
        }
        if let Some(fog) = &self.stage.fog {
            let [r, g, b] = fog.apply([c[0], c[1], c[2]], frag.varyings[layout.fog_offset()]);
            c = [r, g, b, c[3]];
        }
        c
    }

    const RUNS: bool = true;

    /// [`ForwardShader::shade`] of a run in lanes: the same steps in the same order, each over
    /// the run's pixels, so that the colours are the same bits (a test holds it to `shade`).
    /// Always inlined, into the forward band's copy for the processor's instructions.
    #[inline(always)]
    fn shade_run(&self, run: &FragmentRun<'_>, out: &mut [[f32; 4]]) {
        let layout = self.layout;
        let v = run.varyings;
        let mut secondary = [[0f32; 3]; BLOCK];
        let secondary = &mut secondary[..out.len()];
        match self.flat {
            // Flat shading: the provoking vertex's colours, the same for the whole run.
            Some(table) => {
                let k = layout.floats();
                let (c, s) = layout.sides(run.front, &table[run.prim as usize * k..(run.prim as usize + 1) * k]);
                out.fill(c);
                secondary.fill(s);
            }
            None => {
                let o = if layout.two_sided && !run.front { layout.side_floats() } else { 0 };
                for (j, c) in out.iter_mut().enumerate() {
                    let a = if layout.alpha { v[o + 3][j] } else { 1.0 };
                    *c = [v[o][j], v[o + 1][j], v[o + 2][j], a];
                }
                if layout.separate {
                    let s = o + layout.primary_floats();
                    for (j, sec) in secondary.iter_mut().enumerate() {
                        *sec = [v[s][j], v[s + 1][j], v[s + 2][j]];
                    }
                }
            }
        }
        if let Some(texture) = self.texture {
            texture.apply_run(run.prim, run.x0, run.y, run.alive, out);
        }
        if layout.separate {
            // The colour sum (§3.9): the secondary colour's RGB added, clamped.
            for (c, sec) in out.iter_mut().zip(secondary.iter()) {
                for ch in 0..3 {
                    c[ch] = (c[ch] + sec[ch]).clamp(0.0, 1.0);
                }
            }
        }
        if let Some(fog) = &self.stage.fog {
            let f = layout.fog_offset();
            for (j, c) in out.iter_mut().enumerate() {
                let [r, g, b] = fog.apply([c[0], c[1], c[2]], v[f][j]);
                *c = [r, g, b, c[3]];
            }
        }
    }
}

impl Pending {
    /// Makes room for a primitive drawn under `state`; draws what is pending first if it was
    /// collected under other state. `forward`: the draw takes the forward path; `texture`: the
    /// primitives are textured by it (their texture coordinates come beside the vertices:
    /// [`Pending::add_tex_coords`]), which needs the forward path.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn prepare(
        &mut self,
        fb: &mut Rgba8Framebuffer,
        state: DrawState,
        layout: Layout,
        flat: bool,
        stage: &FragmentStage,
        forward: bool,
        texture: Option<&TextureStage>,
    ) {
        debug_assert!(forward || texture.is_none(), "textures are drawn on the forward path");
        let texture_epoch = texture.map(TextureStage::epoch);
        let same = self.key.as_ref().is_some_and(|k| {
            k.state == state
                && k.layout == layout
                && k.flat == flat
                && k.forward == forward
                && k.texture_epoch == texture_epoch
                && k.stage == *stage
        });
        if !same {
            self.flush(fb);
            self.key = Some(BatchKey { state, layout, flat, stage: stage.clone(), forward, texture_epoch });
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
    /// `provoking` holds the varyings it takes its colours from.
    pub(crate) fn add_triangle(&mut self, tri: [u32; 3], provoking: &[f32]) {
        self.triangles.push(tri);
        if self.key.as_ref().is_some_and(|k| k.flat) {
            self.flat_colors.extend_from_slice(provoking);
        }
    }

    /// Appends a triangle whose flat colour is that of pending vertex `provoking`.
    pub(crate) fn add_triangle_provoked(&mut self, tri: [u32; 3], provoking: u32) {
        self.triangles.push(tri);
        if let Some(key) = self.key.as_ref().filter(|k| k.flat) {
            let k = key.layout.floats();
            let o = provoking as usize * k;
            self.flat_colors.extend_from_slice(&self.colors[o..o + k]);
        }
    }

    /// Draws everything pending.
    pub(crate) fn flush(&mut self, fb: &mut Rgba8Framebuffer) {
        if let Some(key) = &self.key
            && !self.triangles.is_empty()
        {
            if key.forward {
                // Every varying is interpolated, the colours too in flat shading (where the
                // shader takes them from the table instead).
                let batch = Batch {
                    clip: &self.clip,
                    varyings: &self.colors,
                    stride: key.layout.floats(),
                    triangles: &self.triangles,
                };
                let texture = self.texture.as_ref().map(|t| {
                    TexturedFragments::new(t, &key.state, &self.clip, &self.tex_coords, &self.triangles, fb.height)
                });
                let shader = ForwardShader {
                    layout: key.layout,
                    flat: key.flat.then_some(&self.flat_colors[..]),
                    stage: &key.stage,
                    texture: texture.as_ref(),
                };
                draw_triangles_forward(fb, &key.state, &batch, &shader);
            } else {
                let stride = if key.flat { 0 } else { key.layout.floats() };
                let batch = Batch {
                    clip: &self.clip,
                    varyings: if key.flat { &[] } else { &self.colors },
                    stride,
                    triangles: &self.triangles,
                };
                if key.flat {
                    let shader = FlatShader { layout: key.layout, table: &self.flat_colors };
                    draw_triangles_rgba8(fb, &key.state, &batch, &shader);
                } else if key.layout == Layout::colors(false, false) {
                    draw_triangles_rgba8(fb, &key.state, &batch, &SingleColorShader);
                } else {
                    draw_triangles_rgba8(fb, &key.state, &batch, &SmoothShader { layout: key.layout });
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

/// Draws one segment through the per-fragment operations: its ends' varyings (of `shader`'s
/// layout, front side) interpolated, or in flat shading the provoking vertex's colours.
pub(crate) fn line(
    fb: &mut Rgba8Framebuffer,
    state: &DrawState,
    shader: &ForwardShader<'_>,
    (a, va): (Vec4, &[f32]),
    (b, vb): (Vec4, &[f32]),
    prim: u32,
) {
    let Some(bounds) = state.bounds(fb.width, fb.height) else { return };
    let (w, h) = (fb.width, fb.height);
    for_each_line_fragment(w, h, state, (a, va), (b, vb), |x, y, z, vary| {
        process_fragment(fb, state, bounds, &Fragment::new(x, y, z, true, prim, vary), shader);
    });
}

/// Rasterizes a point of size 1: the fragment whose square contains the window position
/// (GL 2.1 §3.3), if the point lies in the view volume; taken through the per-fragment
/// operations like any fragment.
pub(crate) fn point(
    fb: &mut Rgba8Framebuffer,
    state: &DrawState,
    shader: &ForwardShader<'_>,
    clip: Vec4,
    v: &[f32],
    prim: u32,
) {
    if clip.w.is_nan() || clip.w <= 0.0 || clip.x.abs() > clip.w || clip.y.abs() > clip.w || clip.z.abs() > clip.w {
        return;
    }
    let vp = &state.viewport;
    let inv_w = 1.0 / clip.w;
    let x = ((clip.x * inv_w + 1.0) * 0.5 * vp.width as f32 + vp.x as f32).floor();
    let y = ((clip.y * inv_w + 1.0) * 0.5 * vp.height as f32 + vp.y as f32).floor();
    let (n, f) = state.depth_range;
    let z = ((clip.z * inv_w * (f - n) + (n + f)) * 0.5).clamp(0.0, 1.0);
    let Some(bounds) = state.bounds(fb.width, fb.height) else { return };
    let (x0, y0, x1, y1) = bounds;
    let inside_x = x >= x0 as f32 && x <= x1 as f32;
    let inside_y = y >= y0 as f32 && y <= y1 as f32;
    if !inside_x || !inside_y {
        return;
    }
    process_fragment(fb, state, bounds, &Fragment::new(x as i32, y as i32, z, true, prim, v), shader);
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
    use illum_raster::Buffers;

    fn stage(layout: Layout, lighting: Option<Lighting<'_>>) -> VertexStage<'_> {
        VertexStage {
            modelview: Mat4::IDENTITY,
            mvp: Mat4::IDENTITY,
            normal_matrix: Mat3::IDENTITY,
            rescale: None,
            normalize: false,
            lighting,
            layout,
            fog_from_depth: true,
        }
    }

    fn vertex(color: [f32; 4]) -> VertexIn {
        VertexIn::new(Vec4::new(0.0, 0.0, 0.0, 1.0), Vec3::Z, color, 0)
    }

    #[test]
    fn the_forward_shaders_runs_give_its_fragments_colours() {
        // ForwardShader::shade_run (lanes) against ForwardShader::shade one fragment at a time
        // (draw_triangles_reference), bit for bit, over every layout and fog mode, flat and
        // smooth, front and back faces.
        use illum_raster::fragment::{Blend, BlendEquation, BlendFactor, FogMode, FragmentOps};
        use illum_raster::pipeline::draw_triangles_reference;
        let (w, h) = (40u32, 33u32);
        let mut seed = 0x2545_f491_u64;
        let mut unit = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 40) as f32 / (1u64 << 24) as f32
        };
        let blend = Blend {
            src_rgb: BlendFactor::SrcAlpha,
            dst_rgb: BlendFactor::OneMinusSrcAlpha,
            src_alpha: BlendFactor::One,
            dst_alpha: BlendFactor::Zero,
            eq_rgb: BlendEquation::Add,
            eq_alpha: BlendEquation::Add,
            color: [0; 4],
        };
        let state =
            DrawState { ops: FragmentOps { blend: Some(blend), ..FragmentOps::default() }, ..DrawState::new(w, h) };
        let mut cases = 0;
        for bits in 0..16u32 {
            let layout = Layout {
                separate: bits & 1 != 0,
                two_sided: bits & 2 != 0,
                alpha: bits & 4 != 0,
                fog: bits & 8 != 0,
                tex_units: 0,
            };
            let k = layout.floats();
            let mut clip = Vec::new();
            let mut vary = Vec::new();
            let mut tris = Vec::new();
            for t in 0..24u32 {
                for _ in 0..3 {
                    let wc = 0.5 + 2.0 * unit();
                    clip.push(Vec4::new((unit() * 2.4 - 1.2) * wc, (unit() * 2.4 - 1.2) * wc, (unit() - 0.5) * wc, wc));
                    for f in 0..k {
                        vary.push(if layout.fog && f == layout.fog_offset() { 8.0 * unit() } else { unit() });
                    }
                }
                tris.push([3 * t, 3 * t + 1, 3 * t + 2]);
            }
            let batch = Batch { clip: &clip, varyings: &vary, stride: k, triangles: &tris };
            let flat_table: Vec<f32> =
                tris.iter().flat_map(|t| vary[t[2] as usize * k..(t[2] as usize + 1) * k].to_vec()).collect();
            for mode in [None, Some(FogMode::Linear), Some(FogMode::Exp), Some(FogMode::Exp2)] {
                let fog = mode.filter(|_| layout.fog).map(|mode| Fog {
                    mode,
                    density: 0.3,
                    start: 1.0,
                    end: 7.0,
                    color: [0.6, 0.5, 0.4],
                });
                let stage = FragmentStage { fog };
                for flat in [false, true] {
                    let shader =
                        ForwardShader { layout, flat: flat.then_some(&flat_table[..]), stage: &stage, texture: None };
                    let mut expect = illum_raster::Rgba8Framebuffer::new(w, h, Buffers { alpha: true, stencil: false });
                    draw_triangles_reference(&mut expect, &state, &batch, &shader);
                    let mut got = illum_raster::Rgba8Framebuffer::new(w, h, Buffers { alpha: true, stencil: false });
                    draw_triangles_forward(&mut got, &state, &batch, &shader);
                    assert!(got.color == expect.color, "layout {layout:?}, fog {mode:?}, flat {flat}");
                    assert!(expect.color.iter().filter(|c| **c != [0, 0, 0, 0]).count() > 400);
                    cases += 1;
                }
            }
        }
        assert_eq!(cases, 16 * 4 * 2);
    }

    #[test]
    fn textured_runs_give_each_fragment_its_colour() {
        // ForwardShader::shade_run with textures (TexturedFragments::apply_run, whole runs
        // sampled at once) against ForwardShader::shade (TexturedFragments::apply, one fragment
        // at a time), bit for bit: a mipmapped RGBA8 unit that takes the sampler's fast case
        // and needs quads, beside a unit outside it (luminance under CLAMP_TO_BORDER), under
        // several environments, on random perspective triangles.
        use crate::texturing::env::{EnvMode, TexEnv};
        use crate::texturing::stage::{StageUnit, TextureStage};
        use illum_raster::pipeline::draw_triangles_reference;
        use illum_texture::{Filter, Format, Image, MipFilter, Sampler, Target, Texture, Wrap};
        use std::sync::Arc;
        let (w, h) = (45u32, 38u32);
        let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
        let mut unit = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 40) as f32 / (1u64 << 24) as f32
        };
        let mut pyramid = |format: Format, size: u32| -> Vec<Arc<Image>> {
            let mut levels = Vec::new();
            let mut n = size;
            loop {
                let mut im = Image::new(format, 2, n, n, 1, 0).expect("valid size");
                for j in 0..n as i32 {
                    for i in 0..n as i32 {
                        im.set(i, j, 0, [unit(), unit(), unit(), unit()]);
                    }
                }
                levels.push(Arc::new(im));
                if n == 1 {
                    break;
                }
                n /= 2;
            }
            levels
        };
        let fast = Sampler::new(Filter::Linear, MipFilter::Linear, Filter::Linear, Wrap::Repeat);
        let t0 = Arc::new(Texture::new(Target::D2, vec![pyramid(Format::Rgba8, 16)], fast).expect("complete"));
        let slow = Sampler::new(Filter::Nearest, MipFilter::None, Filter::Nearest, Wrap::ClampToBorder);
        let t1 = Arc::new(Texture::new(Target::D2, vec![pyramid(Format::Luminance8, 8)], slow).expect("complete"));
        let layout = Layout { separate: false, two_sided: false, alpha: true, fog: false, tex_units: 0 };
        let k = layout.floats();
        let (mut clip, mut vary, mut coords, mut tris) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for t in 0..20u32 {
            for _ in 0..3 {
                let wc = 0.5 + 2.0 * unit();
                clip.push(Vec4::new((unit() * 2.4 - 1.2) * wc, (unit() * 2.4 - 1.2) * wc, (unit() - 0.5) * wc, wc));
                vary.extend((0..k).map(|_| unit()));
                for _ in 0..2 {
                    coords.extend([unit() * 6.0 - 3.0, unit() * 6.0 - 3.0, 0.0, 0.5 + unit()]);
                }
            }
            tris.push([3 * t, 3 * t + 1, 3 * t + 2]);
        }
        let batch = Batch { clip: &clip, varyings: &vary, stride: k, triangles: &tris };
        let state = DrawState::new(w, h);
        let fragment_stage = FragmentStage { fog: None };
        for (m0, m1) in
            [(EnvMode::Modulate, EnvMode::Decal), (EnvMode::Replace, EnvMode::Blend), (EnvMode::Add, EnvMode::Modulate)]
        {
            let unit_of = |unit, texture: &Arc<Texture>, mode| {
                let env = TexEnv { mode, color: [0.2, 0.4, 0.6, 0.8], ..TexEnv::default() };
                StageUnit {
                    unit,
                    texture: Arc::clone(texture),
                    combine: env.resolve(texture.base_format()),
                    constant: env.color,
                }
            };
            let stage = TextureStage::new(vec![unit_of(0, &t0, m0), unit_of(1, &t1, m1)], 0);
            let textured = TexturedFragments::new(&stage, &state, &clip, &coords, &tris, h);
            let shader = ForwardShader { layout, flat: None, stage: &fragment_stage, texture: Some(&textured) };
            let mut expect = illum_raster::Rgba8Framebuffer::new(w, h, Buffers { alpha: true, stencil: false });
            draw_triangles_reference(&mut expect, &state, &batch, &shader);
            for isa in illum_core::isa::Isa::available() {
                let mut got = illum_raster::Rgba8Framebuffer::new(w, h, Buffers { alpha: true, stencil: false });
                illum_raster::pipeline::draw_triangles_forward_with(isa, &mut got, &state, &batch, &shader);
                let differ = got.color.iter().zip(&expect.color).filter(|(a, b)| a != b).count();
                assert_eq!(differ, 0, "{m0:?} and {m1:?}, {isa:?}: {differ} pixels differ");
            }
            assert!(expect.color.iter().filter(|c| **c != [0, 0, 0, 0]).count() > 600);
        }
    }

    #[test]
    fn unlit_colours_are_clamped_per_vertex() {
        let s = stage(Layout::colors(false, false), None);
        let (mut clip, mut col) = (vec![Vec4::ZERO; 1], vec![0.0; 3]);
        s.run(&[vertex([1.5, -0.5, 0.25, 1.0])][..], &mut clip, &mut col);
        assert_eq!(col, [1.0, 0.0, 0.25]);
        assert_eq!(clip[0], Vec4::new(0.0, 0.0, 0.0, 1.0));
    }

    #[test]
    fn the_forward_layout_carries_alpha_the_secondary_colour_and_the_fog_coordinate() {
        let layout = Layout { separate: true, two_sided: false, alpha: true, fog: true, tex_units: 0 };
        assert_eq!((layout.side_floats(), layout.fog_offset(), layout.floats()), (7, 7, 8));
        assert_eq!(layout.tex_offset(1), 12);
        let mut s = stage(layout, None);
        s.modelview = Mat4::from_translation(Vec3::new(0.0, 0.0, -3.0));
        let mut v = VertexIn::new(Vec4::new(0.0, 0.0, 1.0, 1.0), Vec3::Z, [0.5, 0.5, 0.5, 2.0], 0);
        v.secondary = [0.25, 0.0, -1.0];
        v.fog = 9.0;
        let (mut clip, mut col) = (vec![Vec4::ZERO; 1], vec![0.0; 8]);
        s.run(&[v][..], &mut clip, &mut col);
        assert_eq!(col, [0.5, 0.5, 0.5, 1.0, 0.25, 0.0, 0.0, 2.0], "alpha clamped; fog |z_e| = 2");
        s.fog_from_depth = false;
        s.run(&[v][..], &mut clip, &mut col);
        assert_eq!(col[7], 9.0, "glFogCoord's value");
        let (primary, secondary) = layout.sides(true, &col);
        assert_eq!((primary, secondary), ([0.5, 0.5, 0.5, 1.0], [0.25, 0.0, 0.0]));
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
        let mut materials = [[Material::default(); 2]];
        materials[0][1].alpha = 0.25;
        let lit = Lighting {
            lights: &lights,
            model: LightingModel::opengl(),
            viewer,
            materials: &materials,
            color_material: None,
            batched: &[],
        };
        let layout = Layout::colors(false, true);
        let s = stage(layout, Some(lit));
        let (mut clip, mut col) = (vec![Vec4::ZERO; 1], vec![0.0; 6]);
        s.run(&[vertex([1.0; 4])][..], &mut clip, &mut col);
        assert!((col[0] - 0.84).abs() < 1e-6);
        // The back is lit with −n: only the ambient term 0.04 survives.
        assert!((col[3] - 0.04).abs() < 1e-6);
        assert_eq!(layout.color(false, &col)[0], to_unorm8(0.04));
        // With alpha: each side's material's diffuse alpha.
        let lit = Lighting {
            lights: &lights,
            model: LightingModel::opengl(),
            viewer,
            materials: &materials,
            color_material: None,
            batched: &[],
        };
        let s = stage(Layout { alpha: true, ..layout }, Some(lit));
        let mut col = vec![0.0; 8];
        s.run(&[vertex([1.0; 4])][..], &mut clip, &mut col);
        assert_eq!((col[3], col[7]), (1.0, 0.25));
    }

    #[test]
    fn separate_specular_sums_after_clamping_each_part() {
        let layout = Layout::colors(true, false);
        let v = [0.9, 0.5, 0.0, 0.4, 0.2, 0.1];
        assert_eq!(layout.color(true, &v), [255, to_unorm8(0.7), to_unorm8(0.1), 255]);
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
        let mut fb = Rgba8Framebuffer::new(4, 4, Buffers::default());
        let state = DrawState { depth_test: None, ..DrawState::new(4, 4) };
        let stage = FragmentStage::default();
        let layout = Layout { alpha: true, ..Layout::colors(false, false) };
        let shader = ForwardShader { layout, flat: None, stage: &stage, texture: None };
        let white = [1.0; 4];
        // Window (2.5, 1.25) → pixel (2, 1).
        point(&mut fb, &state, &shader, Vec4::new(0.25, -0.375, 0.0, 1.0), &white, 0);
        assert_eq!(fb.pixel(2, 1), [255; 4]);
        assert_eq!(fb.color.iter().filter(|c| **c == [255; 4]).count(), 1);
        point(&mut fb, &state, &shader, Vec4::new(2.0, 0.0, 0.0, 1.0), &white, 1);
        assert_eq!(fb.color.iter().filter(|c| **c == [255; 4]).count(), 1, "outside the view volume");
    }
}
