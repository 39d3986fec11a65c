//! The scene renderer: lights each object's vertices (Gouraud, ambient), faces (flat) or
//! pixels (Phong) with `illum_lighting::illuminate`, and draws it through the pipeline.

use illum_core::{Color, Mat3, Vec3, Vec4};
use illum_lighting::{
    LaneLighting, Light, LightingModel, Material, PreparedLight, Vec3Lanes, Viewer, illuminate_prepared, prepare_lights,
};
use illum_scene::{FlatNormal, Object, Progress, Scene, ShadingMode};
use rayon::prelude::*;

use crate::framebuffer::Framebuffer;
use crate::line::draw_line;
use crate::pipeline::{Batch, Cull, DrawState, LANES, Shader, draw_triangles};

// The pipeline's lanes of pixels are lit as the lighting crate's lanes of points.
const _: () = assert!(LANES == illum_lighting::LANES);

/// One object's vertices in world and clip space.
struct WorldMesh {
    clip: Vec<Vec4>,
    position: Vec<Vec3>,
    normal: Vec<Vec3>,
    color: Option<Vec<Color>>,
}

fn to_world(object: &Object, clip_from_world: illum_core::Mat4) -> WorldMesh {
    let m = &object.mesh;
    let normal_matrix = Mat3::from_mat4(object.transform).inverse().transpose();
    let position: Vec<Vec3> = m.positions.par_iter().map(|&p| object.transform.transform_point3(p)).collect();
    let normal: Vec<Vec3> = m.normals.par_iter().map(|&n| (normal_matrix * n).normalize_or_zero()).collect();
    let clip = position.par_iter().map(|&p| clip_from_world * p.extend(1.0)).collect();
    WorldMesh { clip, position, normal, color: m.colors.clone() }
}

/// Everything lighting needs for one object.
struct Lit<'a> {
    lights: &'a [PreparedLight],
    model: LightingModel,
    viewer: Viewer,
    front: Material,
    back: Material,
    color_material: Option<illum_lighting::ColorMaterial>,
}

impl Lit<'_> {
    fn material(&self, back: bool, vertex_color: Option<Color>) -> Material {
        let m = if back { &self.back } else { &self.front };
        match (self.color_material, vertex_color) {
            (Some(cm), Some(c)) => cm.apply(m, c),
            _ => *m,
        }
    }

    /// The colour at `p` with normal `n` on the front (or, flipped, the back).
    fn shade(&self, p: Vec3, n: Vec3, back: bool, vertex_color: Option<Color>) -> Color {
        let n = if back { -n } else { n };
        illuminate_prepared(p, n, &self.material(back, vertex_color), self.lights, &self.model, &self.viewer)
    }
}

/// Gouraud (and ambient-only): colours lit at the vertices, front then back, interpolated.
struct VertexColorShader {
    two_sided: bool,
}

impl Shader for VertexColorShader {
    fn shade(&self, _tri: u32, front: bool, v: &[f32]) -> Color {
        let o = if self.two_sided && !front { 3 } else { 0 };
        Color::new(v[o], v[o + 1], v[o + 2])
    }
}

/// Flat: one colour per triangle, front and back.
struct FlatShader {
    colors: Vec<[Color; 2]>,
    two_sided: bool,
}

impl Shader for FlatShader {
    fn shade(&self, tri: u32, front: bool, _v: &[f32]) -> Color {
        self.colors[tri as usize][usize::from(self.two_sided && !front)]
    }
}

/// Phong shading: position, normal (and colour) interpolated, lit per pixel.
struct PhongShader<'a> {
    lit: Lit<'a>,
    with_color: bool,
    /// The front and back materials under the lights, for lanes of pixels (without colour
    /// material, which changes the material from pixel to pixel).
    lanes: [LaneLighting; 2],
}

impl<'a> PhongShader<'a> {
    fn new(lit: Lit<'a>, with_color: bool) -> PhongShader<'a> {
        let lanes =
            [false, true].map(|back| LaneLighting::new(&lit.material(back, None), lit.lights, &lit.model, &lit.viewer));
        PhongShader { lit, with_color, lanes }
    }
}

impl Shader for PhongShader<'_> {
    fn shade(&self, _tri: u32, front: bool, v: &[f32]) -> Color {
        let p = Vec3::new(v[0], v[1], v[2]);
        let n = Vec3::new(v[3], v[4], v[5]).normalize_or_zero();
        let c = self.with_color.then(|| Color::new(v[6], v[7], v[8]));
        self.lit.shade(p, n, self.lit.model.two_sided && !front, c)
    }

    const LANES: bool = true;

    /// [`PhongShader::shade`]'s arithmetic in lanes (illum_lighting::LaneLighting gives
    /// `illuminate_prepared`'s colours bit for bit), so the image is the same.
    fn shade_lanes(&self, tri: &[u32; LANES], front: &[bool; LANES], v: &[[f32; LANES]], out: &mut [Color]) {
        let count = out.len();
        let two = self.lit.model.two_sided;
        let back = two && !front[0];
        if self.with_color || front[..count].iter().any(|&f| (two && !f) != back) {
            // Colour material changes the material from pixel to pixel, and a two-sided lane of
            // front and back pixels has two: one pixel at a time.
            for (j, out) in out.iter_mut().enumerate() {
                let mut vary = [0f32; 9];
                for (dst, lane) in vary.iter_mut().zip(v) {
                    *dst = lane[j];
                }
                *out = self.shade(tri[j], front[j], &vary[..v.len()]);
            }
            return;
        }
        let p = Vec3Lanes { x: v[0], y: v[1], z: v[2] };
        let n = Vec3Lanes { x: v[3], y: v[4], z: v[5] }.normalize_or_zero();
        let n = if back { n.neg() } else { n };
        let colors = self.lanes[usize::from(back)].illuminate(&p, &n);
        out.copy_from_slice(&colors[..count]);
    }
}

/// Renders `scene` into `fb` (which must be of the scene's size), clearing it first, as a GL
/// frame does with glClear.
pub fn render_into(scene: &Scene, fb: &mut Framebuffer, progress: &dyn Progress) {
    let (w, h) = (scene.render.width, scene.render.height);
    assert!(fb.width == w && fb.height == h, "framebuffer {}x{} for a {w}x{h} scene", fb.width, fb.height);
    fb.clear_color(scene.render.background);
    fb.clear_depth(1.0);
    let aspect = w as f32 / h as f32;
    let clip_from_world = scene.camera.clip_from_view(aspect) * scene.camera.view_from_world();
    let state =
        DrawState { cull: if scene.render.cull_back_faces { Cull::Back } else { Cull::None }, ..DrawState::new(w, h) };
    let viewer = Viewer { position: scene.camera.eye, direction: scene.camera.towards_eye() };
    let ambient_lights: Vec<Light> =
        scene.lights.iter().map(|l| Light { diffuse: Color::BLACK, specular: Color::BLACK, ..*l }).collect();
    let lights = prepare_lights(&scene.lights, &scene.lighting, &viewer);
    let ambient_lights = prepare_lights(&ambient_lights, &scene.lighting, &viewer);
    progress.start(scene.n_triangles() as u64, "triangles");
    for (object_idx, object) in scene.objects.iter().enumerate() {
        let mode = scene.shading_of(object_idx);
        let world = to_world(object, clip_from_world);
        let front = *scene.material_of(object_idx);
        let back = object.back_material.map_or(front, |i| scene.materials[i].material);
        let lit = Lit {
            lights: if mode == ShadingMode::Ambient { &ambient_lights } else { &lights },
            model: scene.lighting,
            viewer,
            front,
            back,
            color_material: object.color_material,
        };
        draw_object(fb, &state, scene, object, &world, lit, mode);
        progress.advance(object.mesh.n_triangles() as u64);
    }
}

/// Per-vertex colours, front and (when two-sided) back, as varyings of stride 3 or 6.
fn vertex_colors(world: &WorldMesh, lit: &Lit<'_>) -> (Vec<f32>, usize) {
    let two = lit.model.two_sided;
    let stride = if two { 6 } else { 3 };
    let mut varyings = vec![0f32; world.position.len() * stride];
    const CHUNK: usize = 1024;
    varyings.par_chunks_mut(CHUNK * stride).enumerate().for_each(|(k, out)| {
        for (j, v) in out.chunks_exact_mut(stride).enumerate() {
            let i = k * CHUNK + j;
            let c = world.color.as_ref().map(|c| c[i]);
            let f = lit.shade(world.position[i], world.normal[i], false, c);
            v[..3].copy_from_slice(&f.to_array());
            if two {
                let b = lit.shade(world.position[i], world.normal[i], true, c);
                v[3..].copy_from_slice(&b.to_array());
            }
        }
    });
    (varyings, stride)
}

/// Position, normal (and colour) per vertex, the varyings of [`PhongShader`].
fn phong_varyings(world: &WorldMesh, with_color: bool) -> (Vec<f32>, usize) {
    let stride = if with_color { 9 } else { 6 };
    let mut varyings = Vec::with_capacity(world.position.len() * stride);
    for i in 0..world.position.len() {
        let (p, n) = (world.position[i], world.normal[i]);
        varyings.extend([p.x, p.y, p.z, n.x, n.y, n.z]);
        if let (true, Some(c)) = (with_color, &world.color) {
            varyings.extend(c[i].to_array());
        }
    }
    (varyings, stride)
}

fn draw_object(
    fb: &mut Framebuffer,
    state: &DrawState,
    scene: &Scene,
    object: &Object,
    world: &WorldMesh,
    lit: Lit<'_>,
    mode: ShadingMode,
) {
    let triangles = &object.mesh.triangles;
    match mode {
        ShadingMode::Gouraud | ShadingMode::Ambient | ShadingMode::Mixed => {
            let (varyings, stride) = vertex_colors(world, &lit);
            let batch = Batch { clip: &world.clip, varyings: &varyings, stride, triangles };
            draw_triangles(fb, state, &batch, &VertexColorShader { two_sided: lit.model.two_sided });
        }
        ShadingMode::Flat => {
            let two = lit.model.two_sided;
            let colors: Vec<[Color; 2]> = match scene.render.flat_normal {
                FlatNormal::Face => triangles
                    .par_iter()
                    .map(|t| {
                        let [a, b, c] = t.map(|i| world.position[i as usize]);
                        let n = (b - a).cross(c - a).normalize_or_zero();
                        let centroid = (a + b + c) / 3.0;
                        let vc = world
                            .color
                            .as_ref()
                            .map(|cs| (cs[t[0] as usize] + cs[t[1] as usize] + cs[t[2] as usize]) * (1.0 / 3.0));
                        let front = lit.shade(centroid, n, false, vc);
                        [front, if two { lit.shade(centroid, n, true, vc) } else { front }]
                    })
                    .collect(),
                FlatNormal::ProvokingVertex => {
                    // GL lights each vertex once and a flat triangle takes the colour of its
                    // provoking vertex, the last (GL 2.1 Table 2.12).
                    let (vc, stride) = vertex_colors(world, &lit);
                    let at = |v: usize, o: usize| {
                        Color::new(vc[v * stride + o], vc[v * stride + o + 1], vc[v * stride + o + 2])
                    };
                    triangles
                        .iter()
                        .map(|t| {
                            let v = t[2] as usize;
                            [at(v, 0), if two { at(v, 3) } else { at(v, 0) }]
                        })
                        .collect()
                }
            };
            let batch = Batch { clip: &world.clip, varyings: &[], stride: 0, triangles };
            draw_triangles(fb, state, &batch, &FlatShader { colors, two_sided: lit.model.two_sided });
        }
        ShadingMode::Phong => {
            let with_color = lit.color_material.is_some() && world.color.is_some();
            let (varyings, stride) = phong_varyings(world, with_color);
            let batch = Batch { clip: &world.clip, varyings: &varyings, stride, triangles };
            draw_triangles(fb, state, &batch, &PhongShader::new(lit, with_color));
        }
        ShadingMode::Wireframe => {
            // Unlit lines in the wire colour, or the object's k_d (colour material applied).
            let base = lit.front.k_d.clamp01();
            let colors: Vec<f32> = (0..world.position.len())
                .flat_map(|i| {
                    let c = scene.render.wire_color.unwrap_or_else(|| match (lit.color_material, &world.color) {
                        (Some(_), Some(cs)) => cs[i],
                        _ => base,
                    });
                    c.to_array()
                })
                .collect();
            let line_state = DrawState { depth_test: Some(crate::pipeline::DepthFunc::LessEqual), ..*state };
            for t in triangles {
                for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                    let (a, b) = (a as usize, b as usize);
                    let (va, vb) = (&colors[a * 3..a * 3 + 3], &colors[b * 3..b * 3 + 3]);
                    draw_line(fb, &line_state, (world.clip[a], va), (world.clip[b], vb), &|v| {
                        Color::new(v[0], v[1], v[2])
                    });
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use illum_core::Vec4;
    use illum_lighting::{Attenuation, Spot};
    use illum_scene::NoProgress;

    use super::*;

    /// A Phong shader's fragments one by one (the pipeline's path for shaders without lanes).
    struct OneByOne<'a, 'b>(&'a PhongShader<'b>);

    impl Shader for OneByOne<'_, '_> {
        fn shade(&self, tri: u32, front: bool, v: &[f32]) -> Color {
            self.0.shade(tri, front, v)
        }
    }

    /// `scene`'s objects drawn in Phong shading, by lanes or one fragment at a time.
    fn draw_phong(scene: &Scene, by_lanes: bool) -> Framebuffer {
        let (w, h) = (scene.render.width, scene.render.height);
        let mut fb = Framebuffer::new(w, h, scene.render.background);
        let clip_from_world = scene.camera.clip_from_view(w as f32 / h as f32) * scene.camera.view_from_world();
        let state = DrawState::new(w, h);
        let viewer = Viewer { position: scene.camera.eye, direction: scene.camera.towards_eye() };
        let lights = prepare_lights(&scene.lights, &scene.lighting, &viewer);
        for (i, object) in scene.objects.iter().enumerate() {
            let world = to_world(object, clip_from_world);
            let front = *scene.material_of(i);
            let back = Material { k_d: Color::new(0.1, 0.7, 0.3), shininess: 7.0, ..front };
            let lit = Lit { lights: &lights, model: scene.lighting, viewer, front, back, color_material: None };
            let (varyings, stride) = phong_varyings(&world, false);
            let batch = Batch { clip: &world.clip, varyings: &varyings, stride, triangles: &object.mesh.triangles };
            let shader = PhongShader::new(lit, false);
            if by_lanes {
                draw_triangles(&mut fb, &state, &batch, &shader);
            } else {
                draw_triangles(&mut fb, &state, &batch, &OneByOne(&shader));
            }
        }
        fb
    }

    #[test]
    fn phong_lanes_draw_the_pixels_of_the_scalar_shader_bit_for_bit() {
        let lights = vec![
            Light::distant(Vec3::new(1.0, 1.0, 1.0), Color::WHITE),
            Light {
                ambient: Color::splat(0.1),
                attenuation: Attenuation { constant: 0.5, linear: 0.2, quadratic: 0.1 },
                ..Light::point(Vec3::new(-2.0, 2.0, 2.0), Color::new(0.9, 0.8, 0.6))
            },
            Light::spot(Vec3::new(0.0, -2.0, 2.5), Vec3::new(0.0, 0.8, -1.0), 0.4, 6.0, Color::new(0.3, 0.3, 1.0)),
            Light {
                position: Vec4::new(0.0, 0.0, 1.0, 0.0),
                spot: Some(Spot::new(Vec3::new(0.1, 0.0, -1.0), 1.2, 2.0)),
                ..Light::distant(Vec3::Z, Color::splat(0.4))
            },
        ];
        let mut compared = 0;
        for model in [LightingModel::lecture_phong(), LightingModel::lecture_blinn(), LightingModel::opengl()] {
            for (local_viewer, two_sided, inside) in [(false, false, false), (true, false, false), (true, true, true)] {
                let mut scene = Scene::lecture_sphere(4);
                scene.render.width = 96;
                scene.render.height = 80;
                scene.lights = lights.clone();
                scene.lighting = LightingModel { local_viewer, two_sided, ..model };
                scene.materials[0].material.shininess = if local_viewer { 12.5 } else { 40.0 };
                if inside {
                    // From inside the sphere every visible face is a back face.
                    scene.camera.eye = Vec3::new(0.0, 0.1, 0.3);
                    scene.camera.target = Vec3::new(0.0, 0.0, -1.0);
                    scene.camera.near = 0.05;
                }
                let lanes = draw_phong(&scene, true);
                let scalar = draw_phong(&scene, false);
                let bits =
                    |fb: &Framebuffer| fb.color.iter().map(|c| c.to_array().map(f32::to_bits)).collect::<Vec<_>>();
                assert_eq!(bits(&lanes), bits(&scalar), "{model:?}, local viewer {local_viewer}, inside {inside}");
                let drawn = lanes.color.iter().filter(|&&c| c != scene.render.background).count();
                assert!(drawn > 96 * 80 / 4, "only {drawn} pixels drawn");
                compared += drawn;
                if !two_sided {
                    // And render_into's Phong path is the lanes' (the back material aside).
                    scene.render.shading = ShadingMode::Phong;
                    let mut fb = Framebuffer::new(96, 80, scene.render.background);
                    render_into(&scene, &mut fb, &NoProgress);
                    assert_eq!(bits(&fb), bits(&lanes));
                }
            }
        }
        assert!(compared > 9 * 96 * 80 / 4);
    }
}
