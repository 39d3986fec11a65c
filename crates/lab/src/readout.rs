//! The illumination equation at one pixel, term by term, as the rasterizer evaluated it there.
//!
//! The visible surface point is found by drawing the scene again through the same pipeline
//! (`illum_raster::pipeline`, same clipping, fill rule, depth test and perspective-correct
//! interpolation) with the position and the normal as varyings, so the point and normal are
//! those the Phong shader received. Where the mode lit it decides what is shown: Phong at the
//! pixel; flat at the face's centroid with the face normal (or at the provoking vertex);
//! Gouraud and ambient at the three vertices, each term then weighted by the pixel's
//! barycentric coordinates, which is what interpolating the vertex colours does to a sum.

use std::fmt::Write as _;

use illum_core::color::to_unorm8;
use illum_core::{Color, Mat3, Vec3, Vec4};
use illum_lighting::{Light, LightKind, Terms, Viewer, illuminate_terms};
use illum_raster::Framebuffer;
use illum_raster::pipeline::{Batch, Cull, DrawState, Shader, draw_triangles};
use illum_scene::{FlatNormal, Scene, ShadingMode};

/// One light's share at the pixel.
#[derive(Clone, Debug, PartialEq)]
pub struct LightReadout {
    /// `point`, `spot` or `distant`.
    pub kind: &'static str,
    /// k_a L_a,i.
    pub ambient: Color,
    /// k_d L_d,i (l·n) · attenuation · spot.
    pub diffuse: Color,
    /// k_s L_s,i (r·v)^α or (n·h)^α' · attenuation · spot.
    pub specular: Color,
    /// 1 / (a + b d + c d²).
    pub attenuation: f32,
    /// The spot factor.
    pub spot: f32,
    /// l·n before clamping.
    pub l_dot_n: f32,
}

/// The equation at one pixel.
#[derive(Clone, Debug, PartialEq)]
pub struct Readout {
    /// The shading mode of the object there.
    pub mode: ShadingMode,
    /// Where the equation was evaluated, in words.
    pub lit_at: &'static str,
    /// The object's name.
    pub object: String,
    /// The material's name.
    pub material: String,
    /// True when the back face is seen (two-sided lighting flips the normal and takes the
    /// back material).
    pub back: bool,
    /// The surface point (world space) under the pixel.
    pub position: Vec3,
    /// The unit normal used there (on the lit side).
    pub normal: Vec3,
    /// Barycentric weights of the triangle's vertices at the pixel (Gouraud and ambient).
    pub weights: Option<[f32; 3]>,
    /// The material's emission.
    pub emission: Color,
    /// k_a times the global ambient light.
    pub global_ambient: Color,
    /// Each light's terms, in scene order.
    pub lights: Vec<LightReadout>,
    /// The specular form: `(r·v)^α` (Phong) or `(n·h)^α` (Blinn).
    pub specular_form: &'static str,
    /// Shininess α.
    pub shininess: f32,
    /// Whether the model clamps each evaluation to [0, 1] (GL).
    pub clamped: bool,
    /// The sum as the lighting model finishes it (clamped if the model clamps).
    pub total: Color,
    /// The 8-bit value on the canvas.
    pub displayed: [u8; 3],
}

impl Readout {
    /// [`Readout::total`] as 8-bit values, as the framebuffer stores it.
    #[must_use]
    pub fn total_rgb8(&self) -> [u8; 3] {
        self.total.to_array().map(to_unorm8)
    }

    /// As JSON, for the page.
    #[must_use]
    pub fn to_json(&self) -> String {
        let c = |c: Color| format!("[{},{},{}]", c.r, c.g, c.b);
        let v = |v: Vec3| format!("[{},{},{}]", v.x, v.y, v.z);
        let s = |s: &str| format!("{:?}", s); // Rust's string escapes are JSON's for these names.
        let mut out = String::new();
        let _ = write!(
            out,
            "{{\"mode\":{},\"lit_at\":{},\"object\":{},\"material\":{},\"back\":{},\"position\":{},\"normal\":{},",
            s(self.mode.name()),
            s(self.lit_at),
            json_string(&self.object),
            json_string(&self.material),
            self.back,
            v(self.position),
            v(self.normal)
        );
        match self.weights {
            Some(w) => _ = write!(out, "\"weights\":[{},{},{}],", w[0], w[1], w[2]),
            None => out.push_str("\"weights\":null,"),
        }
        let _ =
            write!(out, "\"emission\":{},\"global_ambient\":{},\"lights\":[", c(self.emission), c(self.global_ambient));
        for (i, l) in self.lights.iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            let _ = write!(
                out,
                "{{\"kind\":{},\"ambient\":{},\"diffuse\":{},\"specular\":{},\"attenuation\":{},\"spot\":{},\"l_dot_n\":{}}}",
                s(l.kind),
                c(l.ambient),
                c(l.diffuse),
                c(l.specular),
                finite(l.attenuation),
                finite(l.spot),
                finite(l.l_dot_n)
            );
        }
        let t = self.total_rgb8();
        let d = self.displayed;
        let _ = write!(
            out,
            "],\"specular_form\":{},\"shininess\":{},\"clamped\":{},\"total\":{},\"total_rgb8\":[{},{},{}],\"displayed\":[{},{},{}]}}",
            s(self.specular_form),
            self.shininess,
            self.clamped,
            c(self.total),
            t[0],
            t[1],
            t[2],
            d[0],
            d[1],
            d[2]
        );
        out
    }
}

fn finite(x: f32) -> String {
    if x.is_finite() { x.to_string() } else { "null".into() }
}

fn json_string(s: &str) -> String {
    let mut out = String::from("\"");
    for ch in s.chars() {
        match ch {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => _ = write!(out, "\\u{:04x}", c as u32),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// Writes one number per visible pixel: the object, triangle and side, or the interpolated
/// position or normal.
struct PickShader {
    what: Pass,
    object: f32,
}

#[derive(Clone, Copy)]
enum Pass {
    Ids,
    Position,
    Normal,
}

impl Shader for PickShader {
    fn shade(&self, tri: u32, front: bool, v: &[f32]) -> Color {
        match self.what {
            // Exact in f32 up to 2²⁴ triangles, above the lab's limit.
            Pass::Ids => Color::new(self.object, tri as f32, if front { 1.0 } else { 0.0 }),
            Pass::Position => Color::new(v[0], v[1], v[2]),
            Pass::Normal => Color::new(v[3], v[4], v[5]),
        }
    }
}

/// What is visible at one pixel.
struct Picked {
    object_idx: usize,
    tri: usize,
    front: bool,
    /// The interpolated position.
    p: Vec3,
    /// The interpolated normal, not renormalised.
    n: Vec3,
    /// The object's vertices and normals in world space.
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
}

/// What is visible at window pixel (`x`, `y`), y from the bottom.
fn pick(scene: &Scene, x: u32, y: u32) -> Option<Picked> {
    let (w, h) = (scene.render.width, scene.render.height);
    let clip_from_world = scene.camera.clip_from_view(w as f32 / h as f32) * scene.camera.view_from_world();
    let state =
        DrawState { cull: if scene.render.cull_back_faces { Cull::Back } else { Cull::None }, ..DrawState::new(w, h) };
    let worlds: Vec<_> = scene
        .objects
        .iter()
        .map(|o| {
            // As illum_raster's renderer places vertices (render.rs, to_world).
            let normal_matrix = Mat3::from_mat4(o.transform).inverse().transpose();
            let position: Vec<Vec3> = o.mesh.positions.iter().map(|&p| o.transform.transform_point3(p)).collect();
            let normal: Vec<Vec3> = o.mesh.normals.iter().map(|&n| (normal_matrix * n).normalize_or_zero()).collect();
            let clip: Vec<Vec4> = position.iter().map(|&p| clip_from_world * p.extend(1.0)).collect();
            let varyings: Vec<f32> =
                position.iter().zip(&normal).flat_map(|(p, n)| [p.x, p.y, p.z, n.x, n.y, n.z]).collect();
            (position, normal, clip, varyings)
        })
        .collect();
    let run = |what: Pass| {
        let mut fb = Framebuffer::new(w, h, Color::splat(-1.0));
        for (object_idx, (o, (_, _, clip, varyings))) in scene.objects.iter().zip(&worlds).enumerate() {
            if scene.shading_of(object_idx) == ShadingMode::Wireframe {
                continue;
            }
            let batch = Batch { clip, varyings, stride: 6, triangles: &o.mesh.triangles };
            draw_triangles(&mut fb, &state, &batch, &PickShader { what, object: object_idx as f32 });
        }
        fb.pixel(x, y)
    };
    let ids = run(Pass::Ids);
    if ids.r < 0.0 {
        return None;
    }
    let (object_idx, tri, front) = (ids.r as usize, ids.g as usize, ids.b > 0.5);
    let p = run(Pass::Position);
    let n = run(Pass::Normal);
    let (position, normal, _, _) = worlds.into_iter().nth(object_idx)?;
    Some(Picked {
        object_idx,
        tri,
        front,
        p: Vec3::new(p.r, p.g, p.b),
        n: Vec3::new(n.r, n.g, n.b),
        positions: position,
        normals: normal,
    })
}

/// Barycentric weights of `p` in triangle `c`, from the areas of the sub-triangles.
fn barycentric(p: Vec3, c: [Vec3; 3]) -> [f32; 3] {
    let n = (c[1] - c[0]).cross(c[2] - c[0]);
    let area = |a: Vec3, b: Vec3| (b - a).cross(p - a).dot(n);
    let total = n.dot(n);
    if total == 0.0 {
        return [1.0 / 3.0; 3];
    }
    [area(c[1], c[2]) / total, area(c[2], c[0]) / total, area(c[0], c[1]) / total]
}

/// The readout at window pixel (`x`, `y`), y from the bottom; `displayed` is the canvas value.
pub(crate) fn at(scene: &Scene, x: u32, y: u32, displayed: [u8; 3]) -> Option<Readout> {
    let Picked { object_idx, tri, front, p, n: n_interp, positions, normals } = pick(scene, x, y)?;
    let object = &scene.objects[object_idx];
    let mode = scene.shading_of(object_idx);
    let lighting = scene.lighting;
    let back = lighting.two_sided && !front;
    let front_material = *scene.material_of(object_idx);
    let material = match (back, object.back_material) {
        (true, Some(i)) => scene.materials[i].material,
        _ => front_material,
    };
    let material_name = match (back, object.back_material) {
        (true, Some(i)) => &scene.materials[i].name,
        _ => &scene.materials[object.material].name,
    };
    let viewer = Viewer { position: scene.camera.eye, direction: scene.camera.towards_eye() };
    let lights: Vec<Light> = if mode == ShadingMode::Ambient {
        scene.lights.iter().map(|l| Light { diffuse: Color::BLACK, specular: Color::BLACK, ..*l }).collect()
    } else {
        scene.lights.clone()
    };
    let colors = object.mesh.colors.as_ref();
    let material_at = |c: Option<Color>| match (object.color_material, c) {
        (Some(cm), Some(c)) => cm.apply(&material, c),
        _ => material,
    };
    let side = |n: Vec3| if back { -n } else { n };
    let eval =
        |p: Vec3, n: Vec3, c: Option<Color>| illuminate_terms(p, side(n), &material_at(c), &lights, &lighting, &viewer);
    let t = object.mesh.triangles[tri].map(|i| i as usize);
    let corner_p = t.map(|i| positions[i]);
    let (lit_at, position, normal, weights, terms) = match mode {
        ShadingMode::Phong => {
            // As PhongShader: the interpolated normal renormalised; colour interpolated likewise.
            let n = n_interp.normalize_or_zero();
            let c = colors.filter(|_| object.color_material.is_some()).map(|cs| {
                let w = barycentric(p, corner_p);
                cs[t[0]] * w[0] + cs[t[1]] * w[1] + cs[t[2]] * w[2]
            });
            ("the pixel (Phong shading: normal interpolated, then lit)", p, side(n), None, eval(p, n, c))
        }
        ShadingMode::Flat if scene.render.flat_normal == FlatNormal::Face => {
            let [a, b, c] = corner_p;
            let n = (b - a).cross(c - a).normalize_or_zero();
            let centroid = (a + b + c) / 3.0;
            let vc = colors.map(|cs| (cs[t[0]] + cs[t[1]] + cs[t[2]]) * (1.0 / 3.0));
            ("the face's centroid with the face normal (flat shading)", centroid, side(n), None, eval(centroid, n, vc))
        }
        ShadingMode::Flat => {
            let v = t[2];
            let c = colors.map(|cs| cs[v]);
            (
                "the provoking (last) vertex (GL's flat shading)",
                positions[v],
                side(normals[v]),
                None,
                eval(positions[v], normals[v], c),
            )
        }
        _ => {
            // Gouraud, ambient (and mixed resolved to Gouraud): lit per vertex, interpolated.
            let w = barycentric(p, corner_p);
            let at_vertex = t.map(|v| eval(positions[v], normals[v], colors.map(|cs| cs[v])));
            let n = (normals[t[0]] * w[0] + normals[t[1]] * w[1] + normals[t[2]] * w[2]).normalize_or_zero();
            let lit_at = if mode == ShadingMode::Ambient {
                "the three vertices, interpolated (ambient only: no diffuse or specular)"
            } else {
                "the three vertices, interpolated (Gouraud shading)"
            };
            (lit_at, p, side(n), Some(w), blend(&at_vertex, w))
        }
    };
    Some(Readout {
        mode,
        lit_at,
        object: object.name.clone(),
        material: material_name.clone(),
        back,
        position,
        normal,
        weights,
        emission: terms.emission,
        global_ambient: terms.global_ambient,
        lights: terms
            .lights
            .iter()
            .zip(&lights)
            .map(|(l, light)| LightReadout {
                kind: match light.kind() {
                    LightKind::Point => "point",
                    LightKind::Spot => "spot",
                    LightKind::Distant => "distant",
                },
                ambient: l.ambient,
                diffuse: l.diffuse,
                specular: l.specular,
                attenuation: l.attenuation,
                spot: l.spot,
                l_dot_n: l.l_dot_n,
            })
            .collect(),
        specular_form: match lighting.specular {
            illum_lighting::Specular::Phong => "(r·v)^α",
            illum_lighting::Specular::BlinnPhong => "(n·h)^α",
        },
        shininess: material.shininess,
        clamped: lighting.clamp,
        total: terms.total,
        displayed,
    })
}

/// Σ w_i · terms_i, term by term: what interpolating the vertex colours gives.
fn blend(t: &[Terms; 3], w: [f32; 3]) -> Terms {
    let mix = |f: &dyn Fn(&Terms) -> Color| f(&t[0]) * w[0] + f(&t[1]) * w[1] + f(&t[2]) * w[2];
    let mixf = |f: &dyn Fn(&Terms) -> f32| f(&t[0]) * w[0] + f(&t[1]) * w[1] + f(&t[2]) * w[2];
    let lights = (0..t[0].lights.len())
        .map(|i| illum_lighting::LightTerms {
            ambient: mix(&|x| x.lights[i].ambient),
            diffuse: mix(&|x| x.lights[i].diffuse),
            specular: mix(&|x| x.lights[i].specular),
            attenuation: mixf(&|x| x.lights[i].attenuation),
            spot: mixf(&|x| x.lights[i].spot),
            l_dot_n: mixf(&|x| x.lights[i].l_dot_n),
        })
        .collect();
    Terms {
        emission: mix(&|x| x.emission),
        global_ambient: mix(&|x| x.global_ambient),
        lights,
        total: mix(&|x| x.total),
    }
}
