//! `illum info`: a plain-text account of a scene, in a fixed order and format so that scripts
//! and tests may read it.

use std::fmt::Write;

use illum_core::{Color, Vec3};
use illum_lighting::{Light, LightKind, Material, Specular};
use illum_scene::{FlatNormal, Projection, Scene};

/// "1 object", "2 objects".
#[must_use]
pub fn plural(n: usize, word: &str) -> String {
    if n == 1 { format!("{n} {word}") } else { format!("{n} {word}s") }
}

/// A number in at most four decimals, trailing zeros dropped, no negative zero: `0.5774`, `3`.
fn num(x: f32) -> String {
    let s = format!("{x:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".to_owned() } else { s.to_owned() }
}

fn vec3(v: Vec3) -> String {
    format!("({}, {}, {})", num(v.x), num(v.y), num(v.z))
}

fn color(c: Color) -> String {
    format!("({}, {}, {})", num(c.r), num(c.g), num(c.b))
}

fn material(m: &Material) -> String {
    let mut s = format!(
        "k_a {}, k_d {}, k_s {}, shininess {}, emission {}",
        color(m.k_a),
        color(m.k_d),
        color(m.k_s),
        num(m.shininess),
        color(m.emission)
    );
    // The global methods' parameters only where they are set, to keep local scenes short.
    if m.alpha != 1.0 {
        let _ = write!(s, ", alpha {}", num(m.alpha));
    }
    if m.mirror != Color::BLACK {
        let _ = write!(s, ", mirror {}", color(m.mirror));
    }
    if m.transmittance != Color::BLACK {
        let _ = write!(s, ", transmittance {}, ior {}", color(m.transmittance), num(m.ior));
    }
    if m.fresnel {
        s.push_str(", fresnel");
    }
    s
}

fn light(l: &Light) -> String {
    let p = l.position;
    let place = match l.kind() {
        LightKind::Distant => format!("distant, towards the light {}", vec3(p.truncate())),
        LightKind::Point => format!("point at {}", vec3(p.truncate() / p.w)),
        LightKind::Spot => format!("spot at {}", vec3(p.truncate() / p.w)),
    };
    let mut s =
        format!("{place}, ambient {}, diffuse {}, specular {}", color(l.ambient), color(l.diffuse), color(l.specular));
    if let Some(spot) = l.spot {
        let _ = write!(
            s,
            ", direction {}, cutoff {} deg, exponent {}",
            vec3(spot.direction()),
            num(spot.cutoff().to_degrees()),
            num(spot.exponent())
        );
    }
    if l.kind() != LightKind::Distant {
        let a = l.attenuation;
        let _ = write!(s, ", attenuation 1/({} + {} d + {} d^2)", num(a.constant), num(a.linear), num(a.quadratic));
    }
    s
}

/// The report for `scene`, loaded from `source`.
#[must_use]
pub fn describe(scene: &Scene, source: &str) -> String {
    let mut out = String::new();
    let r = &scene.render;
    let c = &scene.camera;
    let lm = &scene.lighting;
    let projection = match c.projection {
        Projection::Perspective { fov_y } => format!("perspective, fov_y {} deg", num(fov_y.to_degrees())),
        Projection::Frustum { left, right, bottom, top } => {
            format!("frustum, left {}, right {}, bottom {}, top {}", num(left), num(right), num(bottom), num(top))
        }
        Projection::Orthographic { height } => format!("orthographic, height {}", num(height)),
    };
    let flat_normal = match r.flat_normal {
        FlatNormal::Face => "face",
        FlatNormal::ProvokingVertex => "provoking",
    };
    let specular = match lm.specular {
        Specular::Phong => "phong (r.v)",
        Specular::BlinnPhong => "blinn (n.h)",
    };
    let bounds = scene.bounds();
    // Writing to a String cannot fail.
    let _ = writeln!(out, "scene: {source}");
    let _ = writeln!(out, "triangles: {}", scene.n_triangles());
    let _ = writeln!(out, "image: {}x{}, background {}", r.width, r.height, color(r.background));
    let _ = writeln!(
        out,
        "shading: {}, flat normal {flat_normal}, back faces {}, wire colour {}",
        r.shading.name(),
        if r.cull_back_faces { "culled" } else { "drawn" },
        r.wire_color.map_or_else(|| "k_d".to_owned(), color)
    );
    let _ = writeln!(
        out,
        "camera: eye {}, target {}, up {}, {projection}, near {}, far {}",
        vec3(c.eye),
        vec3(c.target),
        vec3(c.up),
        num(c.near),
        num(c.far)
    );
    let _ = writeln!(
        out,
        "lighting: specular {specular}, global ambient {}, {} viewer, {}, {}{}{}",
        color(lm.ambient),
        if lm.local_viewer { "local" } else { "infinite" },
        if lm.two_sided { "two-sided" } else { "one-sided" },
        if lm.clamp { "clamped" } else { "unclamped" },
        if lm.attenuate_ambient { ", light ambient attenuated" } else { "" },
        if lm.separate_specular { ", separate specular" } else { "" },
    );
    if bounds.is_empty() {
        let _ = writeln!(out, "bounds: empty");
    } else {
        let _ = writeln!(out, "bounds: {} to {}", vec3(bounds.min), vec3(bounds.max));
    }
    let _ = writeln!(out, "materials: {}", scene.materials.len());
    for m in &scene.materials {
        let _ = writeln!(out, "  {}: {}", m.name, material(&m.material));
    }
    let _ = writeln!(out, "objects: {}", scene.objects.len());
    for (idx, o) in scene.objects.iter().enumerate() {
        let mut line = format!(
            "  {}: {}, material {}",
            o.name,
            plural(o.mesh.n_triangles(), "triangle"),
            scene.materials[o.material].name
        );
        if let Some(back) = o.back_material {
            let _ = write!(line, ", back material {}", scene.materials[back].name);
        }
        let own = if o.shading.is_some() { " (own)" } else { "" };
        let _ = write!(line, ", shading {}{own}", scene.shading_of(idx).name());
        if let Some(cm) = o.color_material {
            let _ = write!(line, ", colour material {cm:?}");
        }
        if o.analytic.is_some() {
            line.push_str(", analytic sphere for ray tracing");
        }
        let _ = writeln!(out, "{line}");
    }
    let _ = writeln!(out, "lights: {}", scene.lights.len());
    for (idx, l) in scene.lights.iter().enumerate() {
        let _ = writeln!(out, "  {idx}: {}", light(l));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short_and_stable() {
        assert_eq!(num(3.0), "3");
        assert_eq!(num(-0.0), "0");
        assert_eq!(num(-0.00001), "0");
        assert_eq!(num(0.577_350_26), "0.5774");
        assert_eq!(num(0.05), "0.05");
        assert_eq!(num(-2.5), "-2.5");
    }

    #[test]
    fn the_lecture_sphere_reads_as_expected() {
        let text = describe(&Scene::lecture_sphere(1), "builtin");
        let expected = "\
scene: builtin
triangles: 16
image: 512x512, background (0, 0, 0)
shading: gouraud, flat normal face, back faces drawn, wire colour k_d
camera: eye (0, 0, 3), target (0, 0, 0), up (0, 1, 0), perspective, fov_y 45 deg, near 1, far 10
lighting: specular phong (r.v), global ambient (0.2, 0.2, 0.2), infinite viewer, one-sided, unclamped
bounds: ";
        assert!(text.starts_with(expected), "{text}");
        let tail = "\
materials: 1
  plastic: k_a (0.2, 0.05, 0.05), k_d (0.8, 0.2, 0.2), k_s (0.6, 0.6, 0.6), shininess 40, emission (0, 0, 0)
objects: 1
  sphere level 1: 16 triangles, material plastic, shading gouraud
lights: 1
  0: distant, towards the light (0.5774, 0.5774, 0.5774), ambient (0, 0, 0), diffuse (1, 1, 1), specular (1, 1, 1)
";
        assert!(text.ends_with(tail), "{text}");
    }

    #[test]
    fn spot_and_point_lights_show_cone_and_attenuation() {
        let spot = Light::spot(Vec3::new(0.0, 2.0, 0.0), -Vec3::Y, 30f32.to_radians(), 2.0, Color::WHITE);
        assert_eq!(
            light(&spot),
            "spot at (0, 2, 0), ambient (0, 0, 0), diffuse (1, 1, 1), specular (1, 1, 1), direction (0, -1, 0), \
             cutoff 30 deg, exponent 2, attenuation 1/(1 + 0 d + 0 d^2)"
        );
        assert!(light(&Light::point(Vec3::ONE, Color::WHITE)).starts_with("point at (1, 1, 1),"));
    }
}
