//! The TOML scene format: the examples of docs/scene-format.md load into the values they say,
//! and every bad input is an error naming the file and line.

use std::path::{Path, PathBuf};

use illum_core::{Color, Vec3, Vec4};
use illum_lighting::{Attenuation, LightKind, Specular};
use illum_scene::{
    FlatNormal, MAX_IMAGE_PIXELS, MAX_IMAGE_SIDE, MaterialSource, MemoryFiles, Projection, Scene, SceneError,
    ShadingMode, Warning, load, load_from, load_from_with_sources, load_str,
};

fn docs() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs")
}

/// The ```toml blocks of docs/scene-format.md, in order.
fn doc_examples() -> Vec<String> {
    let text = std::fs::read_to_string(docs().join("scene-format.md")).unwrap();
    let mut blocks = Vec::new();
    let mut current: Option<String> = None;
    for line in text.lines() {
        match (&mut current, line) {
            (None, "```toml") => current = Some(String::new()),
            (Some(_), "```") => blocks.push(current.take().unwrap()),
            (Some(b), l) => {
                b.push_str(l);
                b.push('\n');
            }
            (None, _) => {}
        }
    }
    blocks
}

fn scene(text: &str) -> (Scene, Vec<Warning>) {
    load_str(text, "s.toml", None).unwrap_or_else(|e| panic!("{e}"))
}

fn error(text: &str) -> String {
    match load_str(text, "s.toml", None) {
        Ok(_) => panic!("loaded, but should not have:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn every_documented_example_loads_without_warnings() {
    let examples = doc_examples();
    assert_eq!(examples.len(), 3);
    for (i, text) in examples.iter().enumerate() {
        let (_, warnings) =
            load_str(text, &format!("example-{i}.toml"), Some(&docs())).unwrap_or_else(|e| panic!("{e}"));
        let expected_warnings = usize::from(i >= 1); // the Cornell box's `Ka 20` lamp
        assert_eq!(warnings.len(), expected_warnings, "example {i}: {warnings:?}");
    }
}

#[test]
fn the_complete_example_gives_the_scene_it_describes() {
    let (s, _) = scene(&doc_examples()[0]);
    // [camera]
    assert_eq!(s.camera.eye, Vec3::new(0.0, 2.0, 8.0));
    assert_eq!(s.camera.target, Vec3::new(0.0, 1.0, 0.0));
    assert_eq!(s.camera.up, Vec3::Y);
    assert_eq!(s.camera.projection, Projection::Perspective { fov_y: 40f32.to_radians() });
    assert_eq!((s.camera.near, s.camera.far), (1.0, 50.0));
    // [lighting]: the GL preset with two overrides.
    assert_eq!(s.lighting.specular, Specular::BlinnPhong);
    assert!(s.lighting.clamp && s.lighting.attenuate_ambient && s.lighting.local_viewer && !s.lighting.two_sided);
    assert_eq!(s.lighting.ambient, Color::splat(0.1));
    // [[light]]
    assert_eq!(s.lights.len(), 2);
    let spot = &s.lights[0];
    assert_eq!(spot.kind(), LightKind::Spot);
    assert_eq!(spot.position, Vec4::new(3.0, 6.0, 4.0, 1.0));
    let cone = spot.spot.unwrap();
    assert!(cone.direction().abs_diff_eq(-Vec3::new(3.0, 6.0, 4.0).normalize(), 1e-6));
    assert!((cone.cutoff() - 35f32.to_radians()).abs() < 1e-7);
    assert_eq!(cone.exponent(), 8.0);
    assert_eq!(spot.diffuse, Color::new(1.0, 0.95, 0.9));
    assert_eq!(spot.specular, spot.diffuse, "`color` sets both");
    assert_eq!(spot.ambient, Color::BLACK);
    assert_eq!(spot.attenuation, Attenuation { constant: 1.0, linear: 0.02, quadratic: 0.001 });
    let sun = &s.lights[1];
    assert_eq!(sun.kind(), LightKind::Distant);
    // Travelling along (1, −1, −1): the homogeneous position points back towards the light.
    assert!(sun.position.abs_diff_eq(Vec3::new(-1.0, 1.0, 1.0).normalize().extend(0.0), 1e-6));
    assert_eq!((sun.diffuse, sun.specular), (Color::splat(0.4), Color::splat(0.2)));
    // [material.*], in file order.
    let names: Vec<&str> = s.materials.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["red_plastic", "chrome", "floor"]);
    let red = &s.materials[0].material;
    assert_eq!(
        (red.k_a, red.k_d, red.k_s),
        (Color::new(0.2, 0.05, 0.05), Color::new(0.8, 0.2, 0.2), Color::splat(0.6))
    );
    assert_eq!(red.shininess, 40.0);
    assert_eq!(s.materials[1].material.mirror, Color::splat(0.7));
    let floor = &s.materials[2].material;
    assert_eq!((floor.k_a, floor.k_d, floor.k_s), (Color::splat(0.2), Color::splat(0.7), Color::BLACK), "GL defaults");
    // [[object]]
    let names: Vec<&str> = s.objects.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names, ["ball", "teapot", "floor"]);
    let tris: Vec<usize> = s.objects.iter().map(|o| o.mesh.n_triangles()).collect();
    assert_eq!(tris, [4 * 4usize.pow(4), 2 * 32 * 36 - 8 * 6, 2 * 10 * 10]);
    assert_eq!(s.objects.iter().map(|o| o.material).collect::<Vec<_>>(), [0, 1, 2]);
    assert_eq!(s.objects[0].shading, Some(ShadingMode::Phong));
    assert!(s.objects[0].transform.transform_point3(Vec3::ZERO).abs_diff_eq(Vec3::new(-2.0, 1.0, 0.0), 1e-6));
    // Teapot: T · R · S, so (1, 0, 0) is scaled to 0.6, turned 30° about y, then moved.
    let p = s.objects[1].transform.transform_point3(Vec3::X);
    let turned = 0.6 * Vec3::new(30f32.to_radians().cos(), 0.0, -30f32.to_radians().sin());
    assert!(p.abs_diff_eq(Vec3::new(1.5, 0.0, 0.0) + turned, 1e-6), "{p}");
    assert!(s.objects[2].transform.transform_point3(Vec3::ONE).abs_diff_eq(Vec3::new(5.0, 1.0, 5.0), 1e-6));
    // [render]
    assert_eq!((s.render.width, s.render.height), (640, 480));
    assert_eq!(s.render.shading, ShadingMode::Mixed);
    assert_eq!(s.render.flat_normal, FlatNormal::Face);
    assert!(s.render.cull_back_faces);
    assert_eq!(s.render.background, Color::new(0.05, 0.05, 0.1));
    assert_eq!(s.render.wire_color, None);
    // The lecture's rule: the specular ball in Phong (its own), the matte floor in Gouraud.
    assert_eq!(s.shading_of(2), ShadingMode::Gouraud);
}

#[test]
fn a_mesh_object_brings_its_mtl_materials_unless_one_is_given() {
    let (s, _) = load_str(&doc_examples()[1], "cornell.toml", Some(&docs())).unwrap();
    assert_eq!(s.objects.len(), 8);
    assert_eq!(s.objects[1].name, "mesh 0/light");
    assert_eq!(s.materials[s.objects[1].material].material.emission, Color::splat(20.0));
    let text = "[material.grey]\nk_d = 0.5\n[[object]]\nname = \"box\"\nshape = \"mesh\"\n\
                file = \"../assets/cornell-box/cornell_box.obj\"\nmaterial = \"grey\"\nsmooth = false\n";
    let (s, _) = load_str(text, "grey.toml", Some(&docs())).unwrap();
    assert_eq!(s.materials.len(), 1, "the MTL's materials are not added");
    assert!(s.objects.iter().all(|o| o.material == 0));
    assert_eq!(s.n_triangles(), 36);
}

#[test]
fn analytic_marks_a_sphere_for_the_ray_tracers_and_keeps_its_mesh() {
    let (scene, warnings) = scene(
        "[[object]]\nshape = \"sphere\"\nlevel = 2\nanalytic = true\nscale = [-2, 2, 2]\n\
         [[object]]\nshape = \"uv_sphere\"\nanalytic = false\n[[object]]\nshape = \"sphere\"\n",
    );
    assert!(warnings.is_empty(), "{warnings:?}");
    let analytic: Vec<_> = scene.objects.iter().map(|o| o.analytic).collect();
    assert_eq!(analytic, [Some(illum_scene::Analytic::Sphere), None, None]);
    assert_eq!(scene.objects[0].mesh.n_triangles(), 64);
}

#[test]
fn materials_replaces_the_mtl_materials_it_names_and_keeps_the_others() {
    let (s, _, sources) = load_from_with_sources(Path::new("example-2.toml"), &{
        let mut files = MemoryFiles::new();
        files.insert("example-2.toml", doc_examples()[2].clone());
        files.insert(
            "../assets/cornell-box/cornell_box.obj",
            std::fs::read(docs().join("../assets/cornell-box/cornell_box.obj")).unwrap(),
        );
        files.insert(
            "../assets/cornell-box/cornell_box.mtl",
            std::fs::read(docs().join("../assets/cornell-box/cornell_box.mtl")).unwrap(),
        );
        files
    })
    .unwrap();
    let names: Vec<&str> = s.materials.iter().map(|m| m.name.as_str()).collect();
    // The declared material first, then the MTL's in order of first use (`blue` is only
    // named: the front wall's face is commented out), less `red`.
    assert_eq!(names, ["red_edited", "white", "light", "green"]);
    assert_eq!(sources[0], MaterialSource::Scene);
    assert!(sources[1..].iter().all(|s| *s == MaterialSource::Mtl { object: 0 }), "{sources:?}");
    let red_wall = s.objects.iter().find(|o| o.name.ends_with("/red_wall")).expect("the OBJ has a red wall");
    assert_eq!(red_wall.material, 0);
    assert_eq!(s.materials[0].material.k_d, Color::new(0.9, 0.1, 0.1));
    let green_wall = s.objects.iter().find(|o| o.name.ends_with("/green_wall")).unwrap();
    assert_eq!(s.materials[green_wall.material].material.k_d, Color::new(0.0, 1.0, 0.0), "unchanged");
    // Declared materials are Scene, MTL ones say which object's mesh they came from.
    let text = "[[object]]\nshape = \"cube\"\n[[object]]\nshape = \"mesh\"\nfile = \"../assets/cornell-box/cornell_box.obj\"\n";
    let mut files = MemoryFiles::new();
    files.insert("two.toml", text);
    for f in ["cornell_box.obj", "cornell_box.mtl"] {
        let path = format!("../assets/cornell-box/{f}");
        files.insert(path.clone(), std::fs::read(docs().join(&path)).unwrap());
    }
    let (s, _, sources) = load_from_with_sources(Path::new("two.toml"), &files).unwrap();
    assert_eq!(s.materials[0].name, "default", "the cube's");
    assert_eq!(sources[0], MaterialSource::Scene);
    assert_eq!(sources[1..], [MaterialSource::Mtl { object: 1 }; 4]);
}

#[test]
fn defaults_fill_an_almost_empty_file() {
    let (s, warnings) = scene("[[object]]\nshape = \"cube\"\n");
    assert!(warnings.is_empty());
    assert!(s.lights.is_empty());
    assert_eq!(s.materials[0].name, "default");
    assert_eq!(s.materials[0].material, illum_lighting::Material::default());
    assert_eq!(s.render, illum_scene::RenderSettings::default());
    // No [camera]: the framing camera, 40°, looking at the cube's centre.
    assert_eq!(s.camera.target, Vec3::ZERO);
    assert_eq!(s.camera.projection, Projection::Perspective { fov_y: 40f32.to_radians() });
    // A camera without near/far gets planes around the scene.
    let (s, _) = scene("[camera]\neye = [0, 0, 10]\ntarget = [0, 0, 0]\n[[object]]\nshape = \"cube\"\n");
    assert_eq!(s.camera.projection, Projection::Perspective { fov_y: 45f32.to_radians() });
    let r = 3f32.sqrt();
    assert!((s.camera.far - 1.01 * (10.0 + r)).abs() < 1e-4, "{:?}", s.camera);
    assert!((s.camera.near - (10.0 - r)).abs() < 1e-4);
    // `[material.default]` replaces GL's default for objects without a material.
    let (s, _) = scene("[material.default]\nk_d = 0.3\n[[object]]\nshape = \"cube\"\n");
    assert_eq!(s.materials.len(), 1);
    assert_eq!(s.materials[0].material.k_d, Color::splat(0.3));
}

#[test]
fn a_radiosity_section_sets_the_tolerance() {
    let (s, warnings) = scene("[radiosity]\ntolerance = 1e-4\n[[object]]\nshape = \"cube\"\n");
    assert!(warnings.is_empty());
    assert_eq!(s.render.radiosity_tolerance, Some(1e-4));
    let (s, _) = scene("[radiosity]\n[[object]]\nshape = \"cube\"\n");
    assert_eq!(s.render.radiosity_tolerance, None);
}

#[test]
fn other_projections_and_light_forms() {
    let (s, _) = scene(
        "[camera]\neye = [0, 0, 5]\ntarget = [0, 0, 0]\nfrustum = [-1, 1, -0.5, 0.5]\nnear = 1\nfar = 9\n\
         [[light]]\ntype = \"distant\"\ndirection = [0, -1, 0]\nspot_direction = [0, -1, 0]\ncutoff = 20\n\
         [[light]]\ntype = \"spot\"\nposition = [0, 1, 0]\ndirection = [0, -1, 0]\ncutoff = 180\n\
         [[light]]\ntype = \"point\"\nposition = [1, 1, 1]\nambient = 0.1\ndiffuse = [2, 2, 2]\n",
    );
    assert_eq!(s.camera.projection, Projection::Frustum { left: -1.0, right: 1.0, bottom: -0.5, top: 0.5 });
    assert_eq!(s.lights[0].kind(), LightKind::Distant);
    assert!(s.lights[0].spot.is_some(), "GL lets a directional light have a cone");
    assert_eq!(s.lights[1].kind(), LightKind::Point, "cutoff 180 is no cone");
    assert_eq!(s.lights[2].diffuse, Color::splat(2.0), "intensities may exceed 1");
    assert_eq!(s.lights[2].specular, Color::WHITE);
    let (s, _) = scene("[camera]\neye = [0, 0, 5]\ntarget = [0, 0, 0]\northo_height = 3\n");
    assert_eq!(s.camera.projection, Projection::Orthographic { height: 3.0 });
    let (s, _) = scene("[[object]]\nshape = \"torus\"\nrotate = [90, 0, 0]\nscale = 2\n");
    // Euler x = 90°: +y turns to +z.
    assert!(s.objects[0].transform.transform_vector3(Vec3::Y).abs_diff_eq(2.0 * Vec3::Z, 1e-6));
}

#[test]
fn warnings_name_their_line() {
    let (_, w) = scene("[[light]]\ntype = \"distant\"\ndirection = [0, 0, -1]\nattenuation = [1, 1, 0]\n");
    assert_eq!(w[0].to_string(), "s.toml:4:15: attenuation is ignored for a distant light (it is at infinity)");
    let (_, w) = scene("[[object]]\nshape = \"cube\"\ncolor_material = \"diffuse\"\n");
    assert_eq!(w[0].to_string(), "s.toml:1:1: color_material has no effect: the mesh has no vertex colours");
}

/// Each bad input and the start of its message (after `s.toml:`).
const BAD: &[(&str, &str)] = &[
    // Malformed TOML, unknown keys, wrong types.
    ("[camera\n", "1:8: unclosed table"),
    ("[camera]\neye = [0, 0, 1]\ntarget = [0, 0, 0]\nfvo = 30\n", "4:1: unknown field `fvo`"),
    ("[rendr]\n", "1:2: unknown field `rendr`"),
    ("[[object]]\nshape = \"cube\"\ncolour = 1\n", "3:1: unknown field `colour`"),
    ("[[object]]\nshape = \"cone\"\n", "2:9: unknown variant `cone`"),
    ("[[light]]\ntype = \"area\"\n", "2:8: unknown variant `area`"),
    ("[render]\nwidth = \"big\"\n", "2:9: invalid type: string \"big\""),
    ("[render]\nwidth = -4\n", "2:9: invalid value: integer `-4`"),
    ("[material.m]\nk_d = [1, 0]\n", "2:7: a colour: [r, g, b] or a single number for a grey"),
    ("[[object]]\nshape = \"cube\"\nrotate = { axis = [0, 1, 0] }\n", "3:10: a rotation"),
    ("[[object]]\nshape = \"cube\"\nscale = \"x\"\n", "3:9: a scale"),
    ("[lighting]\nmodel = \"gouraud\"\n", "2:9: unknown variant `gouraud`, expected one of `phong`, `blinn`, `opengl`"),
    // Numbers out of range.
    ("[material.m]\nk_d = [0.5, nan, 0.5]\n", "2:7: k_d must be finite"),
    ("[material.m]\nk_s = inf\n", "2:7: k_s must be finite"),
    ("[material.m]\nk_a = 1.5\n", "2:7: k_a must be in [0, 1], got [1.5, 1.5, 1.5]"),
    ("[material.m]\nk_d = [-0.1, 0, 0]\n", "2:7: k_d must not be negative"),
    ("[material.m]\nmirror = 2\n", "2:10: mirror must be in [0, 1]"),
    ("[material.m]\nshininess = -1\n", "2:13: shininess must be in [0, 10000], got -1"),
    ("[material.m]\nshininess = 20000\n", "2:13: shininess must be in [0, 10000], got 20000"),
    ("[material.m]\nalpha = 1.1\n", "2:9: alpha must be in [0, 1]"),
    ("[material.m]\nior = 0\n", "2:7: ior must be in [0.001, 10]"),
    ("[material.m]\nemission = -1\n", "2:12: emission must not be negative"),
    ("[lighting]\nambient = -0.2\n", "2:11: lighting ambient must not be negative"),
    (
        "[[light]]\ntype = \"point\"\nposition = [0, 0, 1]\ncolor = [1, -1, 1]\n",
        "4:9: light color must not be negative",
    ),
    ("[[light]]\ntype = \"point\"\nposition = [0, nan, 1]\n", "3:12: light position must be finite"),
    // Spot lights and attenuation.
    (
        "[[light]]\ntype = \"spot\"\nposition = [0, 0, 1]\ndirection = [0, 0, -1]\ncutoff = 95\n",
        "5:10: cutoff must be in [0°, 90°] or exactly 180°",
    ),
    (
        "[[light]]\ntype = \"spot\"\nposition = [0, 0, 1]\ndirection = [0, 0, -1]\ncutoff = -5\n",
        "5:10: cutoff must be in [0°, 90°]",
    ),
    (
        "[[light]]\ntype = \"spot\"\nposition = [0, 0, 1]\ndirection = [0, 0, -1]\ncutoff = 30\nexponent = 200\n",
        "6:12: spot exponent must be in [0, 128]",
    ),
    (
        "[[light]]\ntype = \"spot\"\nposition = [0, 0, 1]\ndirection = [0, 0, 0]\ncutoff = 30\n",
        "4:13: light direction must not be the zero vector",
    ),
    ("[[light]]\ntype = \"spot\"\nposition = [0, 0, 1]\ncutoff = 30\n", "1:1: a spot light needs `direction`"),
    ("[[light]]\ntype = \"spot\"\nposition = [0, 0, 1]\ndirection = [0, 0, -1]\n", "1:1: a spot light needs `cutoff`"),
    ("[[light]]\ntype = \"point\"\n", "1:1: a point light needs `position`"),
    (
        "[[light]]\ntype = \"point\"\nposition = [0, 0, 1]\ncutoff = 30\n",
        "1:1: `cutoff` does not apply to a point light (make it type = \"spot\")",
    ),
    (
        "[[light]]\ntype = \"distant\"\nposition = [0, 0, 1]\n",
        "1:1: `position` does not apply to a distant light (it is at infinity; give `direction`)",
    ),
    (
        "[[light]]\ntype = \"distant\"\ndirection = [0, 0, -1]\ncutoff = 30\n",
        "1:1: a distant light's cone needs both `spot_direction` and `cutoff`",
    ),
    (
        "[[light]]\ntype = \"point\"\nposition = [0, 0, 1]\nattenuation = [0, 0, 0]\n",
        "4:15: attenuation [0, 0, 0] divides by zero",
    ),
    (
        "[[light]]\ntype = \"point\"\nposition = [0, 0, 1]\nattenuation = [1, -1, 0]\n",
        "4:15: attenuation [a, b, c] must be finite and non-negative",
    ),
    // The camera.
    ("[camera]\neye = [1, 2, 3]\ntarget = [1, 2, 3]\n", "3:10: camera eye and target are the same point"),
    ("[camera]\neye = [0, 0, 1]\ntarget = [0, 0, 0]\nup = [0, 0, 0]\n", "4:6: camera up must not be the zero vector"),
    ("[camera]\neye = [0, 5, 0]\ntarget = [0, 0, 0]\n", "1:1: camera up is parallel to the view direction"),
    ("[camera]\neye = [0, 0, 1]\ntarget = [0, 0, 0]\nnear = 0\n", "4:8: near must be positive, got 0"),
    (
        "[camera]\neye = [0, 0, 1]\ntarget = [0, 0, 0]\nnear = 2\nfar = 2\n",
        "5:7: far must be greater than near (2), got 2",
    ),
    ("[camera]\neye = [0, 0, 1]\ntarget = [0, 0, 0]\nfov = 0\n", "4:7: fov must be between 0° and 180°"),
    (
        "[camera]\neye = [0, 0, 1]\ntarget = [0, 0, 0]\nfov = 30\northo_height = 2\n",
        "1:1: give only one of fov, frustum and ortho_height",
    ),
    (
        "[camera]\neye = [0, 0, 1]\ntarget = [0, 0, 0]\nfrustum = [1, -1, -1, 1]\n",
        "4:11: frustum = [left, right, bottom, top] needs",
    ),
    ("[camera]\neye = [0, 0, 1]\ntarget = [0, 0, 0]\northo_height = -2\n", "4:16: ortho_height must be positive"),
    ("[camera]\ntarget = [0, 0, 0]\n", "1:1: missing field `eye`"),
    // The image.
    ("[render]\nwidth = 0\n", "2:9: width must be between 1 and 16384 pixels, got 0"),
    ("[render]\nheight = 20000\n", "2:10: height must be between 1 and 16384 pixels, got 20000"),
    // Radiosity.
    ("[radiosity]\ntolerance = 0\n", "2:13: radiosity tolerance must be a relative error in (0, 1), got 0"),
    ("[radiosity]\ntolerance = 1\n", "2:13: radiosity tolerance must be a relative error in (0, 1), got 1"),
    ("[radiosity]\ntolerance = -1e-3\n", "2:13: radiosity tolerance must be a relative error in (0, 1), got -0.001"),
    ("[radiosity]\ntolerance = nan\n", "2:13: radiosity tolerance must be a finite number, not NaN"),
    ("[radiosity]\ntolerance = inf\n", "2:13: radiosity tolerance must be a finite number, not inf"),
    ("[radiosity]\ntolerances = 0.1\n", "2:1: unknown field `tolerances`, expected `tolerance`"),
    (
        "[render]\nwidth = 16384\nheight = 16384\n",
        "3:10: image of 16384 × 16384 = 268435456 pixels is over the limit of 67108864 pixels",
    ),
    // Objects.
    (
        "[[object]]\nshape = \"sphere\"\nlevel = 11\n",
        "3:9: sphere level 11 is over the limit 10 (each level multiplies the triangles by 4: level 10 has 4194304)",
    ),
    (
        "[[object]]\nshape = \"plane\"\ncells = 5001\n",
        "1:1: the scene would have 50020002 triangles, over the limit of 50000000",
    ),
    ("[[object]]\nshape = \"cube\"\nlevel = 2\n", "1:1: `level` does not apply to shape `cube`"),
    ("[[object]]\nshape = \"teapot\"\nanalytic = true\n", "1:1: `analytic` does not apply to shape `teapot`"),
    (
        "[[object]]\nshape = \"sphere\"\nanalytic = true\nscale = [1, 2, 1]\n",
        "4:9: an analytic sphere needs a uniform scale (one number, or three of equal magnitude), got [1, 2, 1]",
    ),
    ("[[object]]\nshape = \"sphere\"\ncrease_angle = 30\n", "1:1: `crease_angle` does not apply to shape `sphere`"),
    ("[[object]]\nshape = \"uv_sphere\"\nslices = 2\n", "3:10: slices must be at least 3, got 2"),
    ("[[object]]\nshape = \"teapot\"\nresolution = 0\n", "3:14: resolution must be at least 1, got 0"),
    ("[[object]]\nshape = \"torus\"\nminor = 0\n", "1:1: torus radii must be positive"),
    ("[[object]]\nshape = \"mesh\"\n", "1:1: shape `mesh` needs `file`"),
    ("[[object]]\nshape = \"mesh\"\nfile = \"x.obj\"\n", "3:8: cannot read x.obj"),
    ("[[object]]\nshape = \"cube\"\nmaterial = \"gold\"\n", "3:12: unknown material `gold` (no materials are defined)"),
    (
        "[material.red]\n[[object]]\nshape = \"cube\"\nback_material = \"blue\"\n",
        "4:17: unknown material `blue` (defined: `red`)",
    ),
    (
        "[[object]]\nshape = \"cube\"\nrotate = { axis = [0, 0, 0], angle = 30 }\n",
        "3:10: rotate axis must not be the zero vector",
    ),
    ("[[object]]\nshape = \"cube\"\nscale = [1, 0, 1]\n", "3:9: scale must be non-zero and within ±1e15"),
    ("[[object]]\nshape = \"cube\"\nscale = [-1, 0, 1]\n", "3:9: scale must be non-zero"),
    ("[[object]]\nshape = \"cube\"\nscale = 1e16\n", "3:9: scale must be non-zero and within ±1e15"),
    ("[[object]]\nshape = \"cube\"\ntranslate = [0, inf, 0]\n", "3:13: translate must be finite"),
    ("[camera]\neye = [0, 0, 1e20]\ntarget = [0, 0, 0]\n", "2:7: camera eye must be within ±1e15"),
];

#[test]
fn every_bad_input_is_an_error_naming_file_line_and_column() {
    for (text, want) in BAD {
        let got = error(text);
        let want = format!("s.toml:{want}");
        assert!(got.starts_with(&want), "for\n{text}\ngot  {got}\nwant {want}");
    }
}

#[test]
fn limits_are_the_documented_constants() {
    assert_eq!(MAX_IMAGE_SIDE, 16_384);
    assert_eq!(MAX_IMAGE_PIXELS, 67_108_864);
    assert_eq!(illum_scene::MAX_TRIANGLES, 50_000_000);
    assert_eq!(illum_core::shapes::MAX_SPHERE_LEVEL, 10);
}

#[test]
fn file_level_errors() {
    let err = load(Path::new("/nonexistent/scene.toml")).unwrap_err();
    assert!(matches!(err, SceneError::Io { .. }));
    assert_eq!(err.to_string(), "cannot read /nonexistent/scene.toml");
    let err = load(Path::new("scene.yaml")).unwrap_err();
    assert_eq!(err.to_string(), "scene.yaml: unknown scene format (expected .toml, .obj or .ply)");
    // Errors in a referenced mesh name the mesh file and its line.
    let mut files = MemoryFiles::new();
    files.insert("s/scene.toml", "[[object]]\nshape = \"mesh\"\nfile = \"m/bad.obj\"\n");
    files.insert("s/m/bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\n");
    let err = load_from(Path::new("s/scene.toml"), &files).unwrap_err();
    assert_eq!(err.to_string(), "s/m/bad.obj:3: vertex index 3 is out of range: the file has 2 vertices");
    // A mesh file that is missing names where it was referenced.
    files.insert("s/scene.toml", "\n[[object]]\nshape = \"mesh\"\nfile = \"gone.obj\"\n");
    let err = load_from(Path::new("s/scene.toml"), &files).unwrap_err();
    assert_eq!(err.to_string(), "s/scene.toml:4:8: cannot read s/gone.obj");
}

#[test]
fn a_bad_materials_table_names_its_line() {
    let mut files = MemoryFiles::new();
    files.insert("m/tri.obj", "mtllib tri.mtl\nusemtl red\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    files.insert("m/tri.mtl", "newmtl red\nKd 1 0 0\nnewmtl unused\nKd 0 1 0\n");
    let cases = [
        (
            "[material.blue]\nk_d = [0, 0, 1]\n[[object]]\nshape = \"mesh\"\nfile = \"tri.obj\"\nmaterials = { rde = \"blue\" }\n",
            "m/s.toml:6:15: `rde` is not a material of m/tri.obj (its faces use `red`)",
        ),
        (
            "[material.blue]\nk_d = [0, 0, 1]\n[[object]]\nshape = \"mesh\"\nfile = \"tri.obj\"\nmaterials = { unused = \"blue\" }\n",
            "m/s.toml:6:15: `unused` is not a material of m/tri.obj (its faces use `red`)",
        ),
        (
            "[material.blue]\nk_d = [0, 0, 1]\n[[object]]\nshape = \"mesh\"\nfile = \"tri.obj\"\nmaterials = { red = \"bleu\" }\n",
            "m/s.toml:6:21: unknown material `bleu` (defined: `blue`)",
        ),
        (
            "[material.blue]\n[[object]]\nshape = \"mesh\"\nfile = \"tri.obj\"\nmaterial = \"blue\"\nmaterials = { red = \"blue\" }\n",
            "m/s.toml:6:13: give `material` (one material for the whole mesh) or `materials`",
        ),
        (
            "[material.blue]\n[[object]]\nshape = \"cube\"\nmaterials = { red = \"blue\" }\n",
            "m/s.toml:4:13: `materials` (MTL materials replaced) does not apply to shape `cube`; use `material`",
        ),
        ("[[object]]\nshape = \"mesh\"\nfile = \"tri.obj\"\nmaterials = { red = 3 }\n", "m/s.toml:4:"),
    ];
    for (text, want) in cases {
        files.insert("m/s.toml", text);
        let err = load_from(Path::new("m/s.toml"), &files).unwrap_err().to_string();
        assert!(err.starts_with(want), "for\n{text}\ngot  {err}\nwant {want}");
    }
    // And a good one: the replaced MTL material is gone, the face uses `blue`.
    files.insert("m/s.toml", "[material.blue]\nk_d = [0, 0, 1]\n[[object]]\nshape = \"mesh\"\nfile = \"tri.obj\"\nmaterials = { red = \"blue\" }\n");
    let (s, warnings) = load_from(Path::new("m/s.toml"), &files).unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(s.materials.len(), 1);
    assert_eq!(s.objects[0].material, 0);
}

#[test]
fn encodings() {
    let mut files = MemoryFiles::new();
    // UTF-16 LE with a BOM decodes; so does UTF-8 with a BOM.
    let utf16: Vec<u8> =
        [0xFF, 0xFE].into_iter().chain("[render]\nwidth = 64\n".encode_utf16().flat_map(u16::to_le_bytes)).collect();
    files.insert("a.toml", utf16);
    files.insert("b.toml", b"\xEF\xBB\xBF[render]\nheight = 32\n".to_vec());
    files.insert("c.toml", b"[render]\n# caf\xe9\nwidth = 1\n".to_vec());
    assert_eq!(load_from(Path::new("a.toml"), &files).unwrap().0.render.width, 64);
    assert_eq!(load_from(Path::new("b.toml"), &files).unwrap().0.render.height, 32);
    // A scene file must be text: invalid UTF-8 is an error at its line.
    let err = load_from(Path::new("c.toml"), &files).unwrap_err().to_string();
    assert!(err.starts_with("c.toml:2: not valid UTF-8"), "{err}");
}
