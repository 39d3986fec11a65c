//! The lab's scene in illum's scene format (docs/scene-format.md), so that `illum render`
//! reproduces what the page shows.
//!
//! Camera, lighting, lights, the materials the scene file declares and the render settings are
//! written from the edited [`Scene`]; the objects are the scene file's own `[[object]]` tables
//! (meshes stay in their files), or one mesh object for a model loaded alone. A material read
//! from a mesh's MTL file and edited in the lab is declared as `[material."NAME_lab"]` and
//! mapped onto its mesh with the object's `materials = { NAME = "NAME_lab" }`, so the file
//! carries every edit; unedited MTL materials are read from the MTL again. Numbers are written
//! as the shortest decimal that reads back as the same f32.

use std::fmt::Write as _;
use std::path::Path;

use illum_core::{Color, Vec3};
use illum_lighting::{LightKind, Material, Specular};
use illum_scene::{FlatNormal, MaterialSource, NamedMaterial, Projection, Scene};

use crate::Source;

/// The object tables and declared material names of the main file `name` with text `text`.
pub(crate) fn source_objects(name: &str, text: &str) -> (Vec<toml::Table>, Vec<String>) {
    if is_obj(name) {
        let file = Path::new(name).file_name().map_or(name.into(), |f| f.to_string_lossy().into_owned());
        let mut object = toml::Table::new();
        object.insert("shape".into(), "mesh".into());
        object.insert("file".into(), file.into());
        return (vec![object], Vec::new());
    }
    // The loader has parsed this text already, so it parses here too.
    let table: toml::Table = text.parse().unwrap_or_default();
    let objects = table
        .get("object")
        .and_then(toml::Value::as_array)
        .map(|a| a.iter().filter_map(|o| o.as_table().cloned()).collect())
        .unwrap_or_default();
    let declared =
        table.get("material").and_then(toml::Value::as_table).map(|m| m.keys().cloned().collect()).unwrap_or_default();
    (objects, declared)
}

fn is_obj(name: &str) -> bool {
    Path::new(name).extension().is_some_and(|e| e.eq_ignore_ascii_case("obj"))
}

/// The scene file's name for an export of main file `name`: itself for a scene file, the
/// model's name with `.toml` beside it for a model.
pub(crate) fn toml_name(name: &str) -> String {
    if is_obj(name) { Path::new(name).with_extension("toml").display().to_string() } else { name.to_owned() }
}

fn num(x: f32) -> String {
    // Debug is the shortest representation that reads back as the same f32, always with a
    // decimal point or an exponent, which TOML reads as a float.
    format!("{x:?}")
}

fn vec3(v: Vec3) -> String {
    format!("[{}, {}, {}]", num(v.x), num(v.y), num(v.z))
}

fn color(c: Color) -> String {
    format!("[{}, {}, {}]", num(c.r), num(c.g), num(c.b))
}

fn quoted(s: &str) -> String {
    toml::Value::String(s.to_owned()).to_string()
}

/// The MTL materials of `scene` edited since `source` was loaded, each as (its MTL name, the
/// scene material to declare for it), and `objects` with the `materials` tables that map them.
/// The new names are `NAME_lab`, numbered `NAME_lab2`, ... where taken.
pub(crate) fn mtl_edits(
    scene: &Scene,
    objects: &[toml::Table],
    source: &Source,
) -> (Vec<(String, NamedMaterial)>, Vec<toml::Table>) {
    let mut objects = objects.to_vec();
    let mut edits = Vec::new();
    let mut taken: Vec<String> =
        scene.materials.iter().map(|m| m.name.clone()).chain(source.declared.clone()).collect();
    for ((named, from), loaded) in scene.materials.iter().zip(&source.materials).zip(&source.loaded) {
        let MaterialSource::Mtl { object } = *from else { continue };
        let Some(table) = objects.get_mut(object) else { continue };
        if named.material == *loaded {
            continue;
        }
        let mut name = format!("{}_lab", named.name);
        for k in 2.. {
            if !taken.contains(&name) {
                break;
            }
            name = format!("{}_lab{k}", named.name);
        }
        taken.push(name.clone());
        let map = table.entry("materials").or_insert_with(|| toml::Value::Table(toml::Table::new()));
        if let Some(map) = map.as_table_mut() {
            map.insert(named.name.clone(), toml::Value::String(name.clone()));
        }
        edits.push((named.name.clone(), NamedMaterial { name, material: named.material }));
    }
    (edits, objects)
}

/// `[material.NAME]` with every field.
fn material_toml(out: &mut String, name: &str, m: &Material) {
    let _ = writeln!(
        out,
        "[material.{}]\nk_a = {}\nk_d = {}\nk_s = {}\nshininess = {}\nemission = {}\nalpha = {}\n\
         mirror = {}\ntransmittance = {}\nior = {}\nfresnel = {}\n",
        quoted(name),
        color(m.k_a),
        color(m.k_d),
        color(m.k_s),
        num(m.shininess),
        color(m.emission),
        num(m.alpha),
        color(m.mirror),
        color(m.transmittance),
        num(m.ior),
        m.fresnel
    );
}

/// `scene` in the scene format, with `objects` as its `[[object]]` tables, the materials
/// `source` declares (and an edited `default`) as its `[material.*]` tables, and the edited MTL
/// materials as further ones mapped onto their meshes ([`mtl_edits`]).
pub(crate) fn scene_toml(scene: &Scene, objects: &[toml::Table], source: &Source) -> String {
    let declared = &source.declared;
    let (edits, objects) = mtl_edits(scene, objects, source);
    let mut out =
        String::from("# Exported by illum lab: `illum render THIS.toml -o out.png` draws the lab's view.\n\n");
    let c = &scene.camera;
    let _ = writeln!(out, "[camera]\neye = {}\ntarget = {}\nup = {}", vec3(c.eye), vec3(c.target), vec3(c.up));
    match c.projection {
        Projection::Perspective { fov_y } => _ = writeln!(out, "fov = {}", num(fov_y.to_degrees())),
        Projection::Frustum { left, right, bottom, top } => {
            _ = writeln!(out, "frustum = [{}, {}, {}, {}]", num(left), num(right), num(bottom), num(top));
        }
        Projection::Orthographic { height } => _ = writeln!(out, "ortho_height = {}", num(height)),
    }
    let _ = writeln!(out, "near = {}\nfar = {}\n", num(c.near), num(c.far));

    let m = &scene.lighting;
    let specular = match m.specular {
        Specular::Phong => "phong",
        Specular::BlinnPhong => "blinn",
    };
    let _ = writeln!(
        out,
        "[lighting]\nspecular = \"{specular}\"\nambient = {}\nlocal_viewer = {}\ntwo_sided = {}\n\
         attenuate_ambient = {}\nspecular_needs_lit = {}\nclamp = {}\nseparate_specular = {}\n",
        color(m.ambient),
        m.local_viewer,
        m.two_sided,
        m.attenuate_ambient,
        m.specular_needs_lit,
        m.clamp,
        m.separate_specular
    );

    for l in &scene.lights {
        let p = l.position;
        match l.kind() {
            LightKind::Distant => {
                // The file's direction is the one the light travels in, against w = 0's xyz.
                let _ = writeln!(out, "[[light]]\ntype = \"distant\"\ndirection = {}", vec3(-p.truncate()));
                if let Some(s) = l.spot {
                    let _ = writeln!(out, "spot_direction = {}", vec3(s.direction()));
                }
            }
            LightKind::Point => {
                _ = writeln!(out, "[[light]]\ntype = \"point\"\nposition = {}", vec3(p.truncate() / p.w))
            }
            LightKind::Spot => {
                let s = l.spot.expect("a spot light has a cone");
                let _ = writeln!(
                    out,
                    "[[light]]\ntype = \"spot\"\nposition = {}\ndirection = {}",
                    vec3(p.truncate() / p.w),
                    vec3(s.direction())
                );
            }
        }
        if let Some(s) = l.spot {
            let _ = writeln!(out, "cutoff = {}\nexponent = {}", num(s.cutoff().to_degrees()), num(s.exponent()));
        }
        let _ = writeln!(
            out,
            "ambient = {}\ndiffuse = {}\nspecular = {}",
            color(l.ambient),
            color(l.diffuse),
            color(l.specular)
        );
        if l.kind() != LightKind::Distant {
            let a = l.attenuation;
            let _ = writeln!(out, "attenuation = [{}, {}, {}]", num(a.constant), num(a.linear), num(a.quadratic));
        }
        out.push('\n');
    }

    let mut written = Vec::new();
    for (named, from) in scene.materials.iter().zip(&source.materials) {
        if *from != MaterialSource::Scene {
            continue;
        }
        let edited_default = named.name == "default" && named.material != Material::default();
        if !(declared.contains(&named.name) || edited_default) || written.contains(&&named.name) {
            continue;
        }
        written.push(&named.name);
        material_toml(&mut out, &named.name, &named.material);
    }
    for (_, named) in &edits {
        material_toml(&mut out, &named.name, &named.material);
    }

    let r = &scene.render;
    let _ = writeln!(
        out,
        "[render]\nwidth = {}\nheight = {}\nshading = \"{}\"\nflat_normal = \"{}\"\ncull = {}\nbackground = {}",
        r.width,
        r.height,
        r.shading.name(),
        match r.flat_normal {
            FlatNormal::Face => "face",
            FlatNormal::ProvokingVertex => "provoking",
        },
        r.cull_back_faces,
        color(r.background)
    );
    if let Some(w) = r.wire_color {
        let _ = writeln!(out, "wire_color = {}", color(w));
    }
    if r.lights_stand_in_for_emitters {
        let _ = writeln!(out, "lights_stand_in_for_emitters = true");
    }
    out.push('\n');
    if let Some(t) = r.radiosity_tolerance {
        let _ = writeln!(out, "[radiosity]\ntolerance = {t:?}\n");
    }

    // With a mode chosen for all (every object's own cleared), the objects' own go too.
    let strip = scene.objects.iter().all(|o| o.shading.is_none());
    let objects: Vec<toml::Value> = objects
        .into_iter()
        .map(|mut o| {
            if strip {
                o.remove("shading");
            }
            toml::Value::Table(o)
        })
        .collect();
    let mut doc = toml::Table::new();
    doc.insert("object".into(), toml::Value::Array(objects));
    out.push_str(&toml::to_string(&doc).expect("tables of plain values serialise"));
    out
}
