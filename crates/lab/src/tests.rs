//! The lab against the command line's renderer, its readout against its own pixels, and its
//! refusals.

use super::*;
use crate::web::{WebLab, light_from_numbers, light_numbers};
use illum_scene::MemoryFiles;

/// What `illum render` of `text` (a scene file) stores in its PNG, as RGBA top row first.
fn cli_pixels(text: &str, files: &LabFiles, name: &str) -> Vec<u8> {
    let mut all = MemoryFiles::new();
    for n in files.names() {
        use illum_scene::FileSource;
        all.insert(n.clone(), files.read(std::path::Path::new(&n)).unwrap());
    }
    all.insert(name, text.as_bytes().to_vec());
    let (scene, _) = illum_scene::load_from(std::path::Path::new(name), &all).expect("the export loads");
    let mut fb = Framebuffer::new(scene.render.width, scene.render.height, Color::BLACK);
    illum_raster::render_into(&scene, &mut fb, &NoProgress);
    fb.to_image().pixels.iter().flat_map(|c| [to_unorm8(c.r), to_unorm8(c.g), to_unorm8(c.b), 255]).collect()
}

fn edited_sphere() -> Lab {
    let mut lab = Lab::lecture_sphere();
    lab.set_size(96, 80).unwrap();
    let mut light = Light::point(Vec3::new(-2.0, 1.5, 2.5), Color::new(0.9, 0.8, 0.7));
    light.attenuation = illum_lighting::Attenuation { constant: 1.0, linear: 0.1, quadratic: 0.02 };
    lab.set_light(1, light).unwrap();
    let mut m = lab.scene().materials[0].material;
    m.k_s = Color::new(0.3, 0.5, 0.7);
    m.shininess = 17.5;
    lab.set_material(0, m).unwrap();
    lab.orbit(0.4, 0.25, 1.1);
    lab
}

#[test]
fn the_export_renders_on_the_command_line_to_the_labs_pixels_in_every_mode() {
    let mut lab = edited_sphere();
    for mode in ShadingMode::ALL {
        lab.set_mode(Some(mode));
        lab.render();
        let text = lab.export_scene();
        let cli = cli_pixels(&text, &lab.source.files, "export.toml");
        assert_eq!(cli.len(), lab.rgba().len());
        let worst = cli.iter().zip(lab.rgba()).map(|(a, b)| a.abs_diff(*b)).max().unwrap();
        assert_eq!(worst, 0, "{mode:?}: the export differs from the lab by {worst}/255\n{text}");
    }
}

#[test]
fn the_model_is_named_by_its_preset() {
    let mut lab = Lab::lecture_sphere();
    assert_eq!(lab.model(), Some("opengl"), "scenes/01_lecture_sphere.toml says model = \"opengl\"");
    lab.set_model("blinn").unwrap();
    assert_eq!(lab.model(), Some("blinn"));
    assert_eq!(lab.scene().lighting.ambient, Color::splat(0.2), "the ambient light stays");
}

#[test]
fn the_orbit_and_the_edits_change_the_image() {
    let mut plain = Lab::lecture_sphere();
    plain.set_size(96, 80).unwrap();
    plain.render();
    let mut lab = edited_sphere();
    lab.render();
    assert_ne!(plain.rgba(), lab.rgba());
}

#[test]
fn phong_readout_is_the_pixel_exactly_and_its_terms_add_up() {
    let mut lab = edited_sphere();
    lab.set_mode(Some(ShadingMode::Phong));
    lab.set_model("phong").unwrap(); // unclamped, so the terms sum to the total
    lab.render();
    let (w, h) = lab.size();
    let mut seen = 0;
    for y in (0..h).step_by(3) {
        for x in (0..w).step_by(3) {
            let Some(r) = lab.readout(x, y) else { continue };
            seen += 1;
            assert_eq!(r.total_rgb8(), r.displayed, "pixel ({x}, {y})");
            let sum =
                r.lights.iter().fold(r.emission + r.global_ambient, |s, l| s + l.ambient + l.diffuse + l.specular);
            let diff = sum.to_array().iter().zip(r.total.to_array()).map(|(a, b)| (a - b).abs()).fold(0f32, f32::max);
            assert!(diff < 1e-5, "({x}, {y}): {sum:?} vs {:?}", r.total);
            assert!((r.normal.length() - 1.0).abs() < 1e-4);
            assert_eq!(r.lights.len(), 2);
            assert_eq!(r.lights[1].kind, "point");
            let d = (Vec3::new(-2.0, 1.5, 2.5) - r.position).length();
            assert!((r.lights[1].attenuation - 1.0 / (1.0 + 0.1 * d + 0.02 * d * d)).abs() < 1e-5);
        }
    }
    assert!(seen > 100, "the sphere covers the middle of the frame ({seen} pixels read)");
    assert!(lab.readout(0, 0).is_none(), "the corner is background");
}

#[test]
fn flat_readout_is_exact_and_gouraud_within_one_step() {
    let mut lab = edited_sphere();
    lab.set_model("opengl").unwrap();
    for (mode, tolerance) in [(ShadingMode::Flat, 0), (ShadingMode::Gouraud, 1), (ShadingMode::Ambient, 1)] {
        lab.set_mode(Some(mode));
        lab.render();
        let (w, h) = lab.size();
        let mut seen = 0;
        for y in (0..h).step_by(4) {
            for x in (0..w).step_by(4) {
                let Some(r) = lab.readout(x, y) else { continue };
                seen += 1;
                let worst = r.total_rgb8().iter().zip(r.displayed).map(|(a, b)| a.abs_diff(b)).max().unwrap();
                assert!(worst <= tolerance, "{mode:?} ({x}, {y}): {:?} vs {:?}", r.total_rgb8(), r.displayed);
                if mode == ShadingMode::Ambient {
                    assert!(r.lights.iter().all(|l| l.diffuse == Color::BLACK && l.specular == Color::BLACK));
                }
                if let Some(wts) = r.weights {
                    assert!((wts.iter().sum::<f32>() - 1.0).abs() < 1e-4 && wts.iter().all(|x| *x > -1e-3));
                }
            }
        }
        assert!(seen > 50);
    }
}

#[test]
fn split_view_shows_each_mode_on_its_side_and_reads_out_the_right_one() {
    let mut lab = edited_sphere();
    lab.set_mode(Some(ShadingMode::Gouraud));
    lab.set_split(Some((ShadingMode::Flat, 48)));
    lab.render();
    let split = lab.rgba().to_vec();
    lab.set_split(None);
    lab.render();
    let gouraud = lab.rgba().to_vec();
    lab.set_mode(Some(ShadingMode::Flat));
    lab.render();
    let flat = lab.rgba().to_vec();
    for (i, px) in split.chunks(4).enumerate() {
        let x = i % 96;
        let want = if x < 48 { &gouraud[i * 4..i * 4 + 4] } else { &flat[i * 4..i * 4 + 4] };
        assert_eq!(px, want, "pixel {i}");
    }
    lab.set_mode(Some(ShadingMode::Gouraud));
    lab.set_split(Some((ShadingMode::Flat, 48)));
    lab.render();
    assert_eq!(lab.readout(40, 40).unwrap().mode, ShadingMode::Gouraud);
    assert_eq!(lab.readout(50, 40).unwrap().mode, ShadingMode::Flat);
}

#[test]
fn the_level_control_rebuilds_the_sphere_and_keeps_the_edits() {
    let mut lab = edited_sphere();
    lab.set_level(2).unwrap();
    assert_eq!(lab.scene().n_triangles(), 4 * 16);
    assert_eq!(lab.scene().lights.len(), 2);
    assert_eq!(lab.scene().materials[0].material.shininess, 17.5);
    let err = lab.set_level(MAX_LEVEL + 1).unwrap_err();
    assert_eq!(err.to_string(), "sphere level 10 is over the lab's limit of 9 (4·4^9 triangles)");
}

#[test]
fn a_malformed_file_gives_the_loaders_message_and_changes_nothing() {
    // WebLab::load keeps the current lab when Lab::load fails; its errors become JavaScript
    // errors in web/illum_lab.js (abi's tests check the message crosses; the browser suite,
    // crates/lab/browser/lab.test.mjs, drops a bad file on the page).
    let mut web = WebLab::new();
    let before = web.export_scene();
    web.stage("bad.toml", b"[camera]\n".to_vec()).unwrap();
    web.unstage();
    assert_eq!(web.export_scene(), before);
    let mut bad = LabFiles::new();
    bad.insert("bad.toml", b"[camera]\neye = [0, 0, 3]\ntarget = [0, 0, 0]\nfov = 400\n".to_vec()).unwrap();
    let err = Lab::load(bad, "bad.toml").unwrap_err();
    assert!(err.to_string().starts_with("bad.toml:4:"), "{err}");
    let mut obj = LabFiles::new();
    obj.insert("m.obj", b"v 0 0 0\nv 1 0 0\nf 1 2 7\n".to_vec()).unwrap();
    let err = Lab::load(obj, "m.obj").unwrap_err();
    assert!(err.to_string().starts_with("m.obj:3"), "{err}");
}

#[test]
fn a_dropped_model_with_its_mtl_loads_and_exports_a_mesh_object() {
    let mut files = LabFiles::new();
    files.insert("tri.obj", b"mtllib tri.mtl\nusemtl red\nv -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n".to_vec()).unwrap();
    files.insert("tri.mtl", b"newmtl red\nKd 1 0 0\n".to_vec()).unwrap();
    let main = files.main_file().unwrap();
    let mut lab = Lab::load(files, &main).unwrap();
    lab.set_size(32, 32).unwrap();
    lab.render();
    assert!(lab.edited_mtl_materials().is_empty());
    let text = lab.export_scene();
    assert!(text.contains("shape = \"mesh\"") && text.contains("file = \"tri.obj\""), "{text}");
    assert!(!text.contains("materials"), "nothing edited, nothing mapped:\n{text}");
    assert_eq!(cli_pixels(&text, &lab.source.files, "tri.toml"), lab.rgba());
    let before = lab.rgba().to_vec();
    let mut m = lab.scene().materials[0].material;
    m.k_d = Color::new(0.2, 0.4, 0.9);
    lab.set_material(0, m).unwrap();
    lab.render();
    assert_ne!(lab.rgba(), before, "the edit shows");
    let text = lab.export_scene();
    assert_eq!(lab.edited_mtl_materials(), [("red".to_string(), "red_lab".to_string())]);
    assert_eq!(cli_pixels(&text, &lab.source.files, "tri.toml"), lab.rgba(), "{text}");
}

/// The Cornell box as the page loads it (scenes/15_cornell_box.*), at `w`×`h`.
fn cornell_box(w: u32, h: u32) -> Lab {
    let mut files = LabFiles::new();
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/");
    for f in ["15_cornell_box.toml", "15_cornell_box.obj", "15_cornell_box.mtl"] {
        files.insert(&format!("scenes/{f}"), std::fs::read(format!("{dir}{f}")).unwrap()).unwrap();
    }
    let mut lab = Lab::load(files, "scenes/15_cornell_box.toml").unwrap();
    lab.set_size(w, h).unwrap();
    lab
}

#[test]
fn edited_mtl_materials_are_exported_and_render_to_the_labs_pixels() {
    let mut lab = cornell_box(64, 64);
    lab.render();
    let plain = lab.rgba().to_vec();
    let names: Vec<String> = lab.scene().materials.iter().map(|m| m.name.clone()).collect();
    let idx = |n: &str| names.iter().position(|m| m == n).unwrap();
    // The red wall turns blue and shiny; the white walls get a highlight.
    let red = idx("red");
    let mut m = lab.scene().materials[red].material;
    m.k_a = Color::new(0.05, 0.1, 0.6);
    m.k_d = Color::new(0.1, 0.2, 0.8);
    m.k_s = Color::splat(0.5);
    m.shininess = 30.0;
    lab.set_material(red, m).unwrap();
    let white = idx("white");
    let mut m = lab.scene().materials[white].material;
    m.k_s = Color::splat(0.25);
    m.shininess = 8.0;
    lab.set_material(white, m).unwrap();
    lab.orbit(0.1, 0.05, 1.0);
    for mode in [ShadingMode::Phong, ShadingMode::Gouraud, ShadingMode::Flat] {
        lab.set_mode(Some(mode));
        lab.render();
        let text = lab.export_scene();
        assert!(text.contains("[material.\"red_lab\"]") && text.contains("[material.\"white_lab\"]"), "{text}");
        let cli = cli_pixels(&text, &lab.source.files, "scenes/15_cornell_box.toml");
        assert_eq!(cli, lab.rgba(), "{mode:?}: the export does not render to the lab's pixels\n{text}");
    }
    lab.set_mode(Some(ShadingMode::Phong));
    lab.reset_view();
    lab.render();
    let differ = lab.rgba().chunks(4).zip(plain.chunks(4)).filter(|(a, b)| a != b).count();
    assert!(differ > 64 * 64 / 10, "the edits change the image ({differ} pixels)");
    // The export loads back into the lab with the edits as its own materials, and the MTL's
    // replaced ones gone.
    let mut files = lab.source.files.clone();
    files.insert("scenes/15_cornell_box-lab.toml", lab.export_scene().into_bytes()).unwrap();
    let mut back = Lab::load(files, "scenes/15_cornell_box-lab.toml").unwrap();
    let names: Vec<&str> = back.scene().materials.iter().map(|m| m.name.as_str()).collect();
    assert!(names.contains(&"red_lab") && !names.contains(&"red") && !names.contains(&"white"), "{names:?}");
    back.render();
    assert_eq!(back.rgba(), lab.rgba());
    assert!(back.edited_mtl_materials().is_empty());
}

#[test]
fn too_many_triangles_are_refused_with_the_limit() {
    let mut files = LabFiles::new();
    let text = LECTURE_SPHERE.replace("level = 4", "level = 10");
    files.insert("big.toml", text.into_bytes()).unwrap();
    let err = Lab::load(files, "big.toml").unwrap_err();
    assert_eq!(err.to_string(), "big.toml: 4194304 triangles, over the lab's limit of 2000000 triangles");
}

#[test]
fn lights_round_trip_through_their_numbers_and_bad_ones_are_refused() {
    let lights = [
        Light::point(Vec3::new(1.0, 2.0, 3.0), Color::WHITE),
        Light::spot(Vec3::new(0.0, 2.0, 0.0), Vec3::NEG_Y, 0.5, 8.0, Color::new(1.0, 0.5, 0.0)),
        Light::distant(Vec3::new(1.0, 1.0, 1.0), Color::splat(0.5)),
    ];
    for l in lights {
        let back = light_from_numbers(&light_numbers(&l)).unwrap();
        assert_eq!(back.kind(), l.kind());
        assert!((back.position - l.position).abs().max_element() < 1e-6);
    }
    let mut lab = Lab::lecture_sphere();
    let mut v = light_numbers(&lights[1]);
    v[19] = 95.0;
    assert!(light_from_numbers(&v).unwrap_err().to_string().contains("[0°, 90°]"));
    let mut l = lights[0];
    l.attenuation = illum_lighting::Attenuation { constant: 0.0, linear: 0.0, quadratic: 0.0 };
    assert!(lab.set_light(0, l).unwrap_err().to_string().contains("not all zero"));
    for i in 1..MAX_LIGHTS {
        lab.set_light(i, lights[0]).unwrap();
    }
    assert_eq!(lab.set_light(MAX_LIGHTS, lights[0]).unwrap_err().to_string(), "at most 8 lights (GL_MAX_LIGHTS)");
}
