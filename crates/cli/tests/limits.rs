//! Resource limits through the command line: each input just over its limit is refused before
//! memory is taken for it, with status 2 and a message that states the limit.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use illum_scene::{MAX_IMAGE_PIXELS, MAX_IMAGE_SIDE, MAX_INPUT_BYTES, MAX_TRIANGLES};

/// A fresh directory for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("limits-{name}"));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).expect("the target's temporary directory is writable");
    dir
}

/// Runs `illum render scene -o dir/out.png` with `extra` arguments.
fn render(dir: &Path, scene: &Path, extra: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_illum"))
        .arg("render")
        .arg(scene)
        .arg("-o")
        .arg(dir.join("out.png"))
        .args(extra)
        .output()
        .expect("the illum binary runs")
}

/// Writes `text` as `dir/name` and renders it; the render must fail quickly (well before any
/// over-limit allocation could have been made and filled), naming every one of `needles`.
fn assert_refused(dir: &Path, name: &str, text: &str, extra: &[&str], needles: &[&str]) {
    let scene = dir.join(name);
    fs::write(&scene, text).unwrap();
    let start = Instant::now();
    let o = render(dir, &scene, extra);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{name}: {err}");
    assert!(start.elapsed() < Duration::from_secs(20), "{name}: refused only after {:?}", start.elapsed());
    for n in needles {
        assert!(err.contains(n), "{name}: `{n}` not in: {err}");
    }
    assert!(!dir.join("out.png").exists(), "{name}: nothing is written");
}

#[test]
fn image_size_just_over_each_limit() {
    let dir = scratch("image");
    let side = MAX_IMAGE_SIDE + 1;
    let limit_s = MAX_IMAGE_SIDE.to_string();
    assert_refused(&dir, "wide.toml", &format!("[render]\nwidth = {side}\n"), &[], &["wide.toml:2", &limit_s]);
    assert_refused(&dir, "tall.toml", &format!("[render]\nheight = {side}\n"), &[], &["tall.toml:2", &limit_s]);
    // 8192 × 8192 is exactly MAX_IMAGE_PIXELS; one more row is over it.
    let rows = (MAX_IMAGE_PIXELS / 8192 + 1).to_string();
    let pixels = MAX_IMAGE_PIXELS.to_string();
    let text = format!("[render]\nwidth = 8192\nheight = {rows}\n");
    assert_refused(&dir, "pixels.toml", &text, &[], &["pixels.toml:3", &pixels]);
    let cube = "[[object]]\nshape = \"cube\"\n";
    assert_refused(&dir, "cube.toml", cube, &["--size", &format!("{side}x1")], &["--size", &limit_s]);
    assert_refused(&dir, "cube.toml", cube, &["--size", &format!("8192x{rows}")], &["--size", &pixels]);
}

#[test]
fn subdivision_level_just_over_its_limit() {
    let dir = scratch("level");
    let text = "[[object]]\nshape = \"sphere\"\nlevel = 11\n";
    assert_refused(&dir, "level.toml", text, &[], &["level.toml:3", "sphere level 11 is over the limit 10"]);
}

#[test]
fn triangle_count_just_over_its_limit() {
    let dir = scratch("triangles");
    let limit = MAX_TRIANGLES.to_string();
    // A 5000 × 5000 plane is exactly MAX_TRIANGLES (2 per cell); the cube before it takes the
    // total 12 over, and the plane is refused before it is built.
    const { assert!(2 * 5000 * 5000 == MAX_TRIANGLES) };
    let text = "[[object]]\nshape = \"cube\"\n\n[[object]]\nshape = \"plane\"\ncells = 5000\n";
    assert_refused(&dir, "plane.toml", text, &[], &["plane.toml:4", "50000012 triangles", &limit]);
    // The teapot has 2 · 32 · n² triangles before welding: n = 884 is the first over the limit.
    const { assert!(64 * 883 * 883 <= MAX_TRIANGLES && 64 * 884 * 884 > MAX_TRIANGLES) };
    let text = "[[object]]\nshape = \"teapot\"\nresolution = 884\n";
    assert_refused(&dir, "teapot.toml", text, &[], &["teapot.toml:1", "50013184 triangles", &limit]);
    let text = "[[object]]\nshape = \"torus\"\nslices = 5000\nrings = 5001\n";
    assert_refused(&dir, "torus.toml", text, &[], &["torus.toml:1", "50010000 triangles", &limit]);
}

#[test]
fn an_input_file_just_over_1_gib_is_refused_before_it_is_read() {
    let dir = scratch("file-size");
    // A sparse file: no disk space is used, and reading it would take a second or more and a GiB.
    let big = dir.join("big.obj");
    fs::File::create(&big).unwrap().set_len(MAX_INPUT_BYTES + 1).unwrap();
    let start = Instant::now();
    let o = render(&dir, &big, &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(start.elapsed() < Duration::from_secs(5), "refused after {:?}", start.elapsed());
    for n in ["big.obj", &format!("{} bytes", MAX_INPUT_BYTES + 1), &format!("limit of {MAX_INPUT_BYTES} bytes")] {
        assert!(err.contains(n), "`{n}` not in: {err}");
    }
    // The same through a scene file's `file =` reference names the line that refers to it.
    let scene = dir.join("scene.toml");
    fs::write(&scene, "[[object]]\nshape = \"mesh\"\nfile = \"big.obj\"\n").unwrap();
    let o = render(&dir, &scene, &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("scene.toml:3") && err.contains(&format!("limit of {MAX_INPUT_BYTES} bytes")), "{err}");
    fs::remove_file(&big).unwrap();
}

#[test]
fn thread_count_just_over_its_limit() {
    let dir = scratch("threads");
    let text = "[[object]]\nshape = \"cube\"\n";
    assert_refused(&dir, "cube.toml", text, &["--threads", "1025"], &["--threads", "1025"]);
}

#[test]
fn depth_samples_and_elements_just_over_their_limits() {
    use illum_pathtrace::{MAX_DEPTH as PATH_DEPTH, MAX_SPP};
    use illum_raytrace::{MAX_DEPTH as RAY_DEPTH, MAX_SAMPLES_PER_SIDE};
    let dir = scratch("depth");
    let sphere = "[[object]]\nshape = \"sphere\"\nlevel = 1\n";
    let side = MAX_SAMPLES_PER_SIDE + 1;
    let (ray_depth, ray_spp) = ((RAY_DEPTH + 1).to_string(), (side * side).to_string());
    let ray_needles = [format!("ray depth {ray_depth} is out of range 0 ..= {RAY_DEPTH}")];
    let raytrace = ["--shading", "raytrace"];
    assert_refused(&dir, "s.toml", sphere, &[&raytrace[..], &["--depth", &ray_depth]].concat(), &[&ray_needles[0]]);
    let spp_needle = format!("{side} samples per pixel side is out of range 1 ..= {MAX_SAMPLES_PER_SIDE}");
    assert_refused(&dir, "s.toml", sphere, &[&raytrace[..], &["--spp", &ray_spp]].concat(), &[&spp_needle]);
    let path = ["--shading", "path"];
    let path_depth = (PATH_DEPTH + 1).to_string();
    let needle = format!("path depth {path_depth} is out of range 0 ..= {PATH_DEPTH}");
    assert_refused(&dir, "s.toml", sphere, &[&path[..], &["--depth", &path_depth]].concat(), &[&needle]);
    let spp = (MAX_SPP + 1).to_string();
    let needle = format!("{spp} samples per pixel is out of range 1 ..= {MAX_SPP}");
    assert_refused(&dir, "s.toml", sphere, &[&path[..], &["--spp", &spp]].concat(), &[&needle]);
    // The hybrid is refused before it solves (a lit, emissive box would take a while to solve).
    let emitter = "[material.lamp]\nemission = 1\n\n[[object]]\nshape = \"cube\"\nmaterial = \"lamp\"\n";
    let hybrid = ["--shading", "hybrid", "--elements", "4000000"];
    assert_refused(&dir, "e.toml", emitter, &[&hybrid[..], &["--depth", &ray_depth]].concat(), &[&ray_needles[0]]);
    assert_refused(&dir, "e.toml", emitter, &[&hybrid[..], &["--spp", &ray_spp]].concat(), &[&spp_needle]);
    let elements = (illum_radiosity::MAX_ELEMENTS + 1).to_string();
    let needle = format!("{elements} is not in 1..={}", illum_radiosity::MAX_ELEMENTS);
    for shading in ["radiosity", "hybrid"] {
        let args = ["--shading", shading, "--elements", &elements];
        assert_refused(&dir, "e.toml", emitter, &args, &["--elements", &needle]);
    }
}

/// Runs `illum args` under a cap on its address space (`ulimit -v`, in KiB): an input that made
/// illum allocate what it merely announces aborts under the cap instead of failing cleanly.
fn capped(kib: u64, args: &[&str]) -> Output {
    Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {kib} && exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_illum"))
        .args(args)
        .output()
        .expect("sh runs")
}

/// 1 GiB of address space: far more than these commands need, less than the 1.88 GB a header
/// can announce.
const CAP_KIB: u64 = 1 << 20;

#[test]
fn issue_28_a_short_part_claiming_a_huge_region_is_refused_without_taking_its_memory() {
    // 250 bytes whose header says 8192 × 8192 pixels (1.88 GB of payload): it allocated that much
    // before reading, and aborted under a memory cap.
    let dir = scratch("short-part");
    let part =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/illumpart/issue-28-short-part-huge-region");
    assert_eq!(fs::metadata(&part).unwrap().len(), 250);
    let out = dir.join("out.exr");
    let o = capped(CAP_KIB, &["merge", part.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("not a valid part file: the data ends after 138 of its 1879048208 bytes"), "{err}");
    assert!(!out.exists());
}

#[test]
fn issue_28_a_radiosity_solution_is_read_only_as_far_as_its_header_allows() {
    // /dev/zero never ends: it was read until memory ran out.
    let dir = scratch("solution-dev-zero");
    let scene = dir.join("cube.toml");
    fs::write(&scene, "[[object]]\nshape = \"cube\"\n").unwrap();
    let out = dir.join("out.png");
    let run = |solution: &str| {
        capped(
            CAP_KIB,
            &["render", scene.to_str().unwrap(), "--radiosity-solution", solution, "-o", out.to_str().unwrap()],
        )
    };
    let o = run("/dev/zero");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("/dev/zero: byte 0: not an illum radiosity solution"), "{err}");
    // A 44-byte header announcing 2²⁸ vertices (10 GB): refused by the file's length.
    let header = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fuzz/corpus/radiosity_solution/issue-28-header-announcing-the-most-vertices");
    let o = run(header.to_str().unwrap());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("announces 268435456 vertices") && err.ends_with("but the file has 44\n"), "{err}");
    assert!(!out.exists());
}

/// Issue 28: the ray tracers rendered black once a scene passed about 2.15e9 units (a triangle's
/// squared cross product overflowed f32 and the BVH dropped it as degenerate), though the loader
/// accepts coordinates to 1e15. An emitting cube seen from 5 times its size covers the same
/// pixels in the rasterizer, the ray tracer and the path tracer at every scale from 1e-6 to 1e12.
#[test]
fn the_ray_tracers_see_a_scene_at_every_scale_from_1e_minus_6_to_1e12() {
    let dir = scratch("scales");
    for scale in [1e-6f64, 1.0, 1e3, 2.1e9, 2.2e9, 1e11, 1e12] {
        let scene = dir.join("cube.toml");
        fs::write(
            &scene,
            format!(
                "[camera]\neye = [{:e}, {:e}, {:e}]\ntarget = [0, 0, 0]\nfov = 40\nnear = {:e}\nfar = {:e}\n\n\
                 [material.glow]\nk_a = 0\nk_d = 0\nemission = [1, 1, 1]\n\n\
                 [[object]]\nshape = \"cube\"\nmaterial = \"glow\"\nscale = {:e}\n",
                2.0 * scale,
                3.0 * scale,
                4.0 * scale,
                scale,
                20.0 * scale,
                scale
            ),
        )
        .unwrap();
        let mut lit = Vec::new();
        for (method, extra) in [("gouraud", &[][..]), ("raytrace", &[][..]), ("path", &["--spp", "16"][..])] {
            let out = dir.join(format!("{method}.png"));
            let o = Command::new(env!("CARGO_BIN_EXE_illum"))
                .args(["render", scene.to_str().unwrap(), "--shading", method, "--size", "24x24", "-q", "-o"])
                .arg(&out)
                .args(extra)
                .output()
                .unwrap();
            assert!(o.status.success(), "{scale} {method}: {}", String::from_utf8_lossy(&o.stderr));
            let image = illum_imageio::load_png(&out, illum_imageio::Transfer::Identity).unwrap();
            let n =
                (0..24).flat_map(|y| (0..24).map(move |x| (x, y))).filter(|&(x, y)| image.get(x, y).g > 0.5).count();
            lit.push(n);
        }
        assert!(lit[0] > 50, "{scale}: the rasterizer sees {} pixels", lit[0]);
        // The same pixel centres are inside the cube's silhouette, up to a few edge pixels; the
        // path tracer's 16 jittered samples a pixel put an edge pixel over half by coverage.
        assert!(lit[1].abs_diff(lit[0]) <= 4, "{scale}: raytrace sees {} pixels, the rasterizer {}", lit[1], lit[0]);
        assert!(
            lit[2].abs_diff(lit[0]) <= lit[0] / 10,
            "{scale}: path sees {} pixels, the rasterizer {}",
            lit[2],
            lit[0]
        );
    }
}
