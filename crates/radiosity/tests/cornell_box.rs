//! The Cornell box scene (scenes/15_cornell_box.toml): its RGB materials are the band averages
//! of the measured spectra, it renders with the rasterizer, and radiosity lights it sensibly.

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use illum_core::Color;
use illum_radiosity::{RadiosityOptions, Solver, solve_elements};
use illum_scene::{NoProgress, Renderer, Scene};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn scene() -> Scene {
    illum_scene::load(&repo().join("scenes/15_cornell_box.toml")).expect("the scene loads")
}

/// Mean of a piecewise-linear spectrum over [lo, hi] nm by the trapezoidal rule on its samples.
fn band(samples: &[(f64, f64)], lo: f64, hi: f64) -> f64 {
    let inside: Vec<_> = samples.iter().copied().filter(|&(w, _)| (lo..=hi).contains(&w)).collect();
    let area: f64 = inside.windows(2).map(|p| (p[1].0 - p[0].0) * (p[0].1 + p[1].1) / 2.0).sum();
    area / (hi - lo)
}

/// The band-average RGB (600–700, 500–600, 400–500 nm) of column `col` of a section.
fn rgb(rows: &[Vec<f64>], col: usize) -> [f64; 3] {
    let s: Vec<(f64, f64)> = rows.iter().map(|r| (r[0], r[col])).collect();
    [band(&s, 600.0, 700.0), band(&s, 500.0, 600.0), band(&s, 400.0, 500.0)]
}

#[test]
fn materials_are_the_band_averages_of_the_measured_spectra() {
    let text = std::fs::read_to_string(repo().join("assets/cornell-box/cornell-box-measured.txt")).unwrap();
    let (mut section, mut reflectance, mut lamp) = (String::new(), Vec::new(), Vec::new());
    for line in text.lines() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.starts_with('[') {
            section = line.to_owned();
        } else if !line.is_empty() {
            let nums = || line.split_whitespace().map(|w| w.parse::<f64>().expect("a number")).collect::<Vec<_>>();
            if section.starts_with("[reflectance]") {
                reflectance.push(nums());
            } else if section.starts_with("[light_emission]") {
                lamp.push(nums());
            }
        }
    }
    assert_eq!((reflectance.len(), lamp.len()), (76, 4));
    let scene = scene();
    let material = |name: &str| &scene.materials.iter().find(|m| m.name == name).expect("material").material;
    let close = |c: Color, want: [f64; 3], what: &str| {
        for (got, want) in c.to_array().into_iter().zip(want) {
            assert!((f64::from(got) - want).abs() < 6e-5, "{what}: {c:?} against {want:?}");
        }
    };
    // Columns: wavelength, white, green, red.
    close(material("white").k_d, rgb(&reflectance, 1), "white");
    close(material("green").k_d, rgb(&reflectance, 2), "green");
    close(material("red").k_d, rgb(&reflectance, 3), "red");
    close(material("light").emission, rgb(&lamp, 1), "lamp");
}

#[test]
fn the_rasterizer_renders_it() {
    let mut scene = scene();
    scene.render.width = 48;
    scene.render.height = 48;
    let image = illum_raster::Rasterizer.render(&scene, &NoProgress);
    assert!(image.is_finite());
    // The lamp, near the top, shows its emission (17, 11.8, 4), more than any lit wall.
    let lamp = image.pixels[..48 * 10].iter().map(|c| c.r).fold(0.0, f32::max);
    assert!(lamp > 10.0, "{lamp}");
    let (left, right) = (image.get(4, 24), image.get(43, 24));
    assert!(left.r > 2.0 * left.g && right.g > 2.0 * right.r, "{left:?} {right:?}");
}

#[test]
fn radiosity_lights_the_box_from_its_lamp() {
    let scene = scene();
    let mut o = RadiosityOptions::for_scene(&scene, 300);
    o.solve.solver = Solver::Progressive;
    o.refine = None;
    let solved = solve_elements(&scene, &o, &NoProgress, &AtomicBool::new(false)).unwrap();
    assert!(solved.solution.converged);
    let m = &solved.mesh;
    // Area-weighted mean radiosity of each object.
    let mean = |name: &str| {
        let object = scene.objects.iter().position(|o| o.name.ends_with(name)).expect("object") as u32;
        let (mut sum, mut area) = (Color::BLACK, 0.0);
        for e in 0..m.elements.len() {
            if m.element_surface(e).object == object {
                sum += solved.solution.display_radiosity(m, e) * m.elements[e].area;
                area += m.elements[e].area;
            }
        }
        sum * (1.0 / area)
    };
    let (floor, ceiling, red, green) = (mean("floor"), mean("ceiling"), mean("left_wall"), mean("right_wall"));
    // The floor faces the lamp; the ceiling sees it only edge-on and is lit by the room.
    assert!(floor.g > 1.1 * ceiling.g, "{floor:?} {ceiling:?}");
    // (The green wall's green over red, 0.35·11.8 against 0.13·17 in direct light, is 1.86;
    // the red wall's light raises its red.)
    assert!(red.r > 3.0 * red.g && green.g > 1.5 * green.r, "{red:?} {green:?}");
    // Colour bleeding: the ceiling's red comes from the red wall, its green from the green one;
    // its blue is lowest, as the lamp's (4 against 17 and 11.8).
    assert!(ceiling.b < ceiling.g && ceiling.b < ceiling.r, "{ceiling:?}");
    assert!(m.elements.iter().enumerate().all(|(e, _)| solved.solution.element_radiosity[e].is_finite()));
}

/// Area-weighted mean of each object's displayed element radiosities (mean of the channels).
fn object_means(scene: &Scene, solved: &illum_radiosity::Solved, names: &[&str]) -> Vec<f32> {
    let m = &solved.mesh;
    names
        .iter()
        .map(|name| {
            let objects: Vec<u32> =
                (0..scene.objects.len() as u32).filter(|&o| scene.objects[o as usize].name.contains(name)).collect();
            assert!(!objects.is_empty(), "{name}");
            let (mut sum, mut area) = (0f64, 0f64);
            for e in 0..m.elements.len() {
                if objects.contains(&m.element_surface(e).object) {
                    sum += f64::from(solved.solution.display_radiosity(m, e).mean() * m.elements[e].area);
                    area += f64::from(m.elements[e].area);
                }
            }
            (sum / area) as f32
        })
        .collect()
}

#[test]
fn progressive_refinement_agrees_with_the_full_solution_on_the_dark_block_faces() {
    // The short block's faces see little of the lamp's light but by the floor next to them:
    // Cohen et al.'s ambient term, which spreads the missing light evenly, made its front face
    // (short_block_2, the darkest) 22 % too bright at a 1 % unshot power, and shooting each
    // patch's average to its neighbours without the near-field step left the side facing the
    // tall block (short_block_1) 10 % too dark (issue 21). Against Gauss–Seidel converged to
    // 10⁻⁶ at the same elements, measured: the block −1.2 %, its front −1.0 %, its side
    // −4.2 %, the floor and back wall −0.8 %.
    let scene = scene();
    let names = ["short_block", "short_block_1", "short_block_2", "short_block_3", "floor", "back_wall"];
    let solve = |solver, tolerance| {
        let mut o = RadiosityOptions::for_scene(&scene, 2000);
        o.solve.solver = solver;
        o.solve.tolerance = tolerance;
        let solved = solve_elements(&scene, &o, &NoProgress, &AtomicBool::new(false)).unwrap();
        assert!(solved.solution.converged);
        object_means(&scene, &solved, &names)
    };
    let reference = solve(Solver::GaussSeidel, 1e-6);
    let progressive = solve(Solver::Progressive, illum_radiosity::solve::DEFAULT_TOLERANCE);
    for ((name, r), p) in names.iter().zip(&reference).zip(&progressive) {
        let error = p / r - 1.0;
        let allowed = if *name == "short_block_1" { 0.06 } else { 0.03 };
        assert!(error.abs() < allowed, "{name}: progressive {p} against Gauss–Seidel {r} ({:+.1} %)", 100.0 * error);
    }
}
