//! Conformance against Mesa: every program in tests/programs is compiled twice from the same
//! source, against Mesa (run headless under Xvfb with llvmpipe; tests/mesa_capture.c makes it
//! write its frame as illum-gl's GLUT does) and against illum-gl's libraries, and the two frames
//! are compared pixel by pixel with illum-testkit's statistics.
//!
//! The gate (docs/conformance.md, from measuring llvmpipe against softpipe on these programs):
//! RMSE ≤ 1.5 (8-bit steps), at least 99.9 % of pixels within 2 and 99.95 % within 4; for
//! programs that draw lines or points each pixel may match a neighbour within one pixel,
//! since line rasterizers differ by a pixel where a line passes exactly between two rows.
//!
//! The test needs a C compiler, GL/GLU/GLUT headers, Mesa's software drivers and Xvfb, and fails
//! with the list of Debian packages if any is missing. `ILLUM_GL_CONFORMANCE_REPORT=FILE` also
//! runs softpipe and writes the markdown table of docs/conformance.md to FILE;
//! `ILLUM_GL_CONFORMANCE_ONLY=PREFIX` runs only the programs whose names start with PREFIX.

use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Mutex, MutexGuard};
use std::time::{Duration, Instant};

use illum_core::{Color, Image};
use illum_testkit::DiffStats;

/// `illum gl-libdir`'s and `illum gl-run`'s logic, the CLI's own file (illum-gl's library does
/// not carry it).
#[allow(dead_code)]
#[path = "../../cli/src/gl_tools.rs"]
mod tools;

/// One conformance program: its source in tests/programs, compiler arguments, the frame to
/// take, and whether it draws lines or points (compared allowing a one-pixel shift).
struct Program {
    name: &'static str,
    source: &'static str,
    cc_args: &'static [&'static str],
    frame: u32,
    lines: bool,
}

const fn program(name: &'static str) -> Program {
    Program { name, source: name, cc_args: &[], frame: 1, lines: false }
}

const fn lines(name: &'static str) -> Program {
    Program { lines: true, ..program(name) }
}

const PROGRAMS: &[Program] = &[
    program("c01_defaults"),
    program("c02_lights_black"),
    program("c03_directional_attenuation"),
    program("c04_spot_cutoff"),
    program("c05_spot_directional"),
    program("c06_local_viewer"),
    program("c07_no_specular_backlit"),
    program("c08_shininess_zero"),
    program("c09_two_sided"),
    program("c10_separate_specular"),
    program("c11_color_material"),
    program("c12_emission_only"),
    program("c13_vertex_clamping"),
    program("c14_diffuse_alpha"),
    program("c15_normalize_rescale"),
    program("c16_light_captured"),
    program("c17_provoking_polygons"),
    lines("c17_provoking_lines"),
    program("c18_range_errors"),
    program("c19_client_state_errors"),
    Program { name: "sphere_flat", source: "sphere", cc_args: &["-DSHADE=GL_FLAT"], ..program("") },
    Program { name: "sphere_smooth", source: "sphere", cc_args: &["-DSHADE=GL_SMOOTH"], ..program("") },
    program("lit_sphere"),
    program("material_grid"),
    Program { frame: 4, ..program("moving_light") },
    program("colormat"),
    program("teapots"),
    program("solid_shapes"),
    lines("wire_shapes"),
    program("primitives_lit"),
    lines("vertex_arrays"),
    program("display_lists"),
    lines("polygon_modes"),
    program("depth_and_clear"),
    program("matrices"),
    program("f01_blend_factors"),
    program("f02_blend_equations"),
    program("f03_alpha_test"),
    program("f04_stencil_shadows"),
    program("f05_depth_funcs"),
    program("f06_fog"),
    program("f07_scissor_mask_logic"),
    program("f08_textured_blend"),
    program("t01_env_modes"),
    program("t02_wrap_magnify"),
    program("t03_minify_mipmaps"),
    program("t04_cube_map"),
    program("t05_texgen_sphere"),
    program("t06_multitexture"),
    program("t07_combine"),
    program("t08_texture3d"),
    program("t09_lod"),
    program("t10_copy_and_formats"),
    program("t11_depth_shadow"),
    program("t12_color_sum"),
];

/// The gate.
const MAX_RMSE: f64 = 1.5;
const MIN_WITHIN_2: f64 = 0.999;
const MIN_WITHIN_4: f64 = 0.9995;

/// Seconds a program may run before it counts as hung.
const RUN_TIMEOUT: Duration = Duration::from_secs(60);

fn programs_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/programs")
}

/// Fails loudly, naming the Debian packages, when something the test needs is missing.
fn check_prerequisites() {
    let mut missing = Vec::new();
    let have = |cmd: &str| {
        Command::new("sh").arg("-c").arg(format!("command -v {cmd}")).output().is_ok_and(|o| o.status.success())
    };
    if !have("cc") {
        missing.push("gcc");
    }
    if !have("Xvfb") {
        missing.push("xvfb");
    }
    for (header, package) in
        [("GL/gl.h", "libgl1-mesa-dev"), ("GL/glu.h", "libglu1-mesa-dev"), ("GL/glut.h", "freeglut3-dev")]
    {
        if !Path::new("/usr/include").join(header).exists() {
            missing.push(package);
        }
    }
    let dri = ["/usr/lib/x86_64-linux-gnu/dri/swrast_dri.so", "/usr/lib/aarch64-linux-gnu/dri/swrast_dri.so"];
    if !dri.iter().any(|p| Path::new(p).exists()) {
        missing.push("libgl1-mesa-dri");
    }
    assert!(
        missing.is_empty(),
        "the GL conformance test needs Mesa, Xvfb and a C compiler; install the Debian packages: {} \
         (all of them: gcc xvfb libgl1-mesa-dri libgl1-mesa-dev libglu1-mesa-dev freeglut3-dev)",
        missing.join(" ")
    );
}

/// An Xvfb server for the test, stopped when dropped.
struct Xvfb {
    child: Child,
    display: String,
    /// Held while the server runs: one server at a time in this test binary (not needed since
    /// `-noreset` fixed the flake below, but it keeps the two tests' servers from racing for a
    /// display number).
    _one_at_a_time: MutexGuard<'static, ()>,
}

/// Serialises the tests' X servers ([`Xvfb::_one_at_a_time`]).
static ONE_SERVER: Mutex<()> = Mutex::new(());

impl Xvfb {
    fn start() -> Xvfb {
        // A test that panicked while holding the lock leaves nothing behind that matters here.
        let one_at_a_time = ONE_SERVER.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        // -displayfd 1: Xvfb picks a free display and writes its number to stdout when ready.
        // -noreset: by default an X server resets when its last client disconnects, and a
        // client connecting during the reset fails with "failed to open display" (about one
        // connection in 300 with two clients at a time, measured; with -noreset none in 900).
        // The test's programs connect one after another, two at a time, so without it a
        // fresh-clone CI run failed now and then.
        let mut child = Command::new("Xvfb")
            .args(["-displayfd", "1", "-noreset", "-screen", "0", "320x240x24", "-nolisten", "tcp"])
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("Xvfb starts (the xvfb package is installed)");
        let mut line = String::new();
        let stdout = child.stdout.take().expect("stdout is piped");
        BufReader::new(stdout).read_line(&mut line).expect("Xvfb reports its display");
        let n = line.trim();
        assert!(!n.is_empty() && n.chars().all(|c| c.is_ascii_digit()), "Xvfb reported display {line:?}");
        Xvfb { child, display: format!(":{n}"), _one_at_a_time: one_at_a_time }
    }
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        // Best effort: the server is ours and of no use once the test is over.
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn scratch_dir() -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("gl-conformance");
    std::fs::create_dir_all(&dir).expect("the target folder is writable");
    dir
}

/// Runs `cmd`, killing it after [`RUN_TIMEOUT`]; panics with its stderr when it fails.
fn run(mut cmd: Command, what: &str) {
    cmd.stdout(Stdio::null());
    run_with_stdout(cmd, what);
}

/// [`run`] with the stdout `cmd` already has.
fn run_with_stdout(mut cmd: Command, what: &str) {
    let mut child = cmd.stdin(Stdio::null()).stderr(Stdio::piped()).spawn().unwrap_or_else(|e| panic!("{what}: {e}"));
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().expect("waitable") {
            if !status.success() {
                let mut err = String::new();
                if let Some(mut s) = child.stderr.take() {
                    // Best effort: the message is only for the panic below.
                    let _ = s.read_to_string(&mut err);
                }
                panic!("{what} failed ({status}):\n{err}");
            }
            return;
        }
        if start.elapsed() > RUN_TIMEOUT {
            // Best effort: a hung program is killed and reported.
            let _ = child.kill();
            let _ = child.wait();
            panic!("{what} did not finish in {RUN_TIMEOUT:?}");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// Runs `cmd` with its stdout in `file` (see [`run`]) and returns what it printed.
fn output(mut cmd: Command, file: &Path, what: &str) -> String {
    let out = std::fs::File::create(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    cmd.stdout(out);
    run_with_stdout(cmd, what);
    std::fs::read_to_string(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()))
}

fn compile(source: &Path, binary: &Path, cc_args: &[&str], link: &[&str]) {
    let mut cmd = Command::new("cc");
    cmd.args(["-O1", "-ffp-contract=off"]).args(cc_args).arg(source).arg("-o").arg(binary).args(link);
    run(cmd, &format!("compiling {}", source.display()));
}

/// Reads a binary PPM (P6, 8 bits) as mesa_capture.c writes it.
fn load_ppm(path: &Path) -> Image {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut fields = Vec::new();
    let mut at = 0;
    while fields.len() < 4 {
        while bytes[at].is_ascii_whitespace() {
            at += 1;
        }
        let start = at;
        while !bytes[at].is_ascii_whitespace() {
            at += 1;
        }
        fields.push(String::from_utf8_lossy(&bytes[start..at]).into_owned());
    }
    assert_eq!(fields[0], "P6", "{}", path.display());
    let (w, h): (u32, u32) = (fields[1].parse().expect("a width"), fields[2].parse().expect("a height"));
    let data = &bytes[at + 1..];
    let pixels = data
        .chunks_exact(3)
        .map(|c| Color::new(c[0] as f32 / 255.0, c[1] as f32 / 255.0, c[2] as f32 / 255.0))
        .collect();
    Image { width: w, height: h, pixels }
}

/// For each pixel of `a`, the pixel of `b` in its 3 × 3 neighbourhood closest to it.
fn nearest_neighbour(a: &Image, b: &Image) -> Image {
    let q = |c: Color| c.to_array().map(illum_core::color::to_unorm8);
    let mut pixels = Vec::with_capacity(a.pixels.len());
    for y in 0..a.height as i64 {
        for x in 0..a.width as i64 {
            let pa = q(a.get(x as u32, y as u32));
            let mut best = (u8::MAX, Color::BLACK);
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let (nx, ny) = (x + dx, y + dy);
                    if nx < 0 || ny < 0 || nx >= a.width as i64 || ny >= a.height as i64 {
                        continue;
                    }
                    let c = b.get(nx as u32, ny as u32);
                    let d = pa.iter().zip(q(c)).map(|(u, v)| u.abs_diff(v)).max().unwrap_or(0);
                    if d < best.0 {
                        best = (d, c);
                    }
                }
            }
            pixels.push(best.1);
        }
    }
    Image { width: a.width, height: a.height, pixels }
}

/// The statistics a program is gated on: plain, or for lines the worse of the two directions
/// of the one-pixel-shift comparison.
fn gated_stats(p: &Program, illum: &Image, mesa: &Image) -> DiffStats {
    let plain = DiffStats::between(illum, mesa).expect("same size");
    if !p.lines {
        return plain;
    }
    let ab = DiffStats::between(illum, &nearest_neighbour(illum, mesa)).expect("same size");
    let ba = DiffStats::between(mesa, &nearest_neighbour(mesa, illum)).expect("same size");
    if ab.rmse() >= ba.rmse() { ab } else { ba }
}

fn passes(s: &DiffStats) -> bool {
    s.rmse() <= MAX_RMSE && s.share_within(2) >= MIN_WITHIN_2 && s.share_within(4) >= MIN_WITHIN_4
}

/// Frames of one program.
struct Frames {
    illum: Image,
    llvmpipe: Image,
    softpipe: Option<Image>,
}

fn render(p: &Program, dir: &Path, shim: &Path, libs: &Path, display: &str, softpipe: bool) -> Frames {
    let source = programs_dir().join(format!("{}.c", p.source));
    let include = format!("-I{}", programs_dir().display());
    let mut cc_args = vec![include.as_str()];
    cc_args.extend(p.cc_args);
    let illum_bin = dir.join(format!("{}.illum", p.name));
    let mesa_bin = dir.join(format!("{}.mesa", p.name));
    let lib_arg = format!("-L{}", libs.display());
    let rpath = format!("-Wl,-rpath,{}", libs.display());
    compile(&source, &illum_bin, &cc_args, &[&lib_arg, &rpath, "-lglut", "-lGLU", "-lGL", "-lm"]);
    compile(&source, &mesa_bin, &cc_args, &["-lglut", "-lGLU", "-lGL", "-lm"]);
    let illum_png = dir.join(format!("{}.illum.png", p.name));
    let mut cmd = Command::new(&illum_bin);
    cmd.env("ILLUM_OUTPUT", &illum_png).env("ILLUM_FRAME", p.frame.to_string()).env_remove("ILLUM_SIZE");
    run(cmd, &format!("{} on illum", p.name));
    let mesa = |driver: &str| {
        let ppm = dir.join(format!("{}.{driver}.ppm", p.name));
        let mut cmd = Command::new(&mesa_bin);
        cmd.env("DISPLAY", display)
            .env("LIBGL_ALWAYS_SOFTWARE", "1")
            .env("GALLIUM_DRIVER", driver)
            .env("LP_NUM_THREADS", "1")
            .env("LD_PRELOAD", shim)
            .env("ILLUM_OUTPUT", &ppm)
            .env("ILLUM_FRAME", p.frame.to_string());
        run(cmd, &format!("{} on Mesa {driver}", p.name));
        load_ppm(&ppm)
    };
    let illum = illum_imageio::load_png(&illum_png, illum_imageio::Transfer::Identity).expect("illum wrote a PNG");
    let llvmpipe = mesa("llvmpipe");
    // softpipe hangs in feedback mode (c14); it is left out there.
    let softpipe = (softpipe && p.name != "c14_diffuse_alpha").then(|| mesa("softpipe"));
    Frames { illum, llvmpipe, softpipe }
}

/// What tests/programs/mesa_deviations.c prints on illum-gl: GL 2.1's values.
const SPEC_VALUES: &str = "\
cutoff_0_on_axis: 8 0.8600 0.8600 0.8600
cutoff_90_behind: 8 0.0600 0.0600 0.0600
color_material_enable_diffuse: 0.1000 0.2000 0.3000
color_material_enable_lit: 8 0.1243 0.2486 0.3728
texture_border: 10 6 1
color_sum_then_fog: 128 102 102
errors: 0x0
";

/// What it prints on Mesa 22.3 llvmpipe (docs/conformance.md, "Mesa's deviations").
const MESA_VALUES: &str = "\
cutoff_0_on_axis: 8 0.0400 0.0400 0.0400
cutoff_90_behind: 8 0.0400 0.0400 0.0400
color_material_enable_diffuse: 0.9000 0.9000 0.9000
color_material_enable_lit: 8 0.8785 0.9085 0.9385
texture_border: 8 4 0
color_sum_then_fog: 179 102 102
errors: 0x0
";

#[test]
fn illum_follows_the_specification_where_mesa_deviates() {
    check_prerequisites();
    let dir = scratch_dir().join("deviations");
    std::fs::create_dir_all(&dir).expect("the target folder is writable");
    let libs = tools::lib_dir().expect("illum-gl's shared library is built with the tests");
    let source = programs_dir().join("mesa_deviations.c");
    let include = format!("-I{}", programs_dir().display());
    let (lib_arg, rpath) = (format!("-L{}", libs.display()), format!("-Wl,-rpath,{}", libs.display()));
    let (illum_bin, mesa_bin) = (dir.join("illum"), dir.join("mesa"));
    compile(&source, &illum_bin, &[&include], &[&lib_arg, &rpath, "-lglut", "-lGLU", "-lGL", "-lm"]);
    compile(&source, &mesa_bin, &[&include], &["-lglut", "-lGLU", "-lGL", "-lm"]);
    let shim = dir.join("libmesa_capture.so");
    let mut cmd = Command::new("cc");
    cmd.args(["-shared", "-fPIC", "-O2", "-o"])
        .arg(&shim)
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/mesa_capture.c"))
        .arg("-ldl");
    run(cmd, "compiling mesa_capture.c");
    let mut cmd = Command::new(&illum_bin);
    cmd.env("ILLUM_OUTPUT", dir.join("frame.png"));
    assert_eq!(output(cmd, &dir.join("illum.txt"), "mesa_deviations on illum"), SPEC_VALUES);
    let xvfb = Xvfb::start();
    let mut cmd = Command::new(&mesa_bin);
    cmd.env("DISPLAY", &xvfb.display)
        .env("LIBGL_ALWAYS_SOFTWARE", "1")
        .env("GALLIUM_DRIVER", "llvmpipe")
        .env("LD_PRELOAD", &shim)
        .env("ILLUM_OUTPUT", dir.join("frame.ppm"));
    let mesa = output(cmd, &dir.join("mesa.txt"), "mesa_deviations on Mesa");
    assert_eq!(mesa, MESA_VALUES, "Mesa's behaviour changed: update docs/conformance.md");
}

/// The state-query programs: each prints what glGet returns after setting state (and the
/// errors of bad calls); illum must print what Mesa llvmpipe prints, line for line.
const QUERY_PROGRAMS: &[&str] = &["q01_fragment_state", "q02_texture_state"];

#[test]
fn state_queries_match_mesa() {
    check_prerequisites();
    let dir = scratch_dir().join("queries");
    std::fs::create_dir_all(&dir).expect("the target folder is writable");
    let libs = tools::lib_dir().expect("illum-gl's shared library is built with the tests");
    let (lib_arg, rpath) = (format!("-L{}", libs.display()), format!("-Wl,-rpath,{}", libs.display()));
    let include = format!("-I{}", programs_dir().display());
    let xvfb = Xvfb::start();
    for name in QUERY_PROGRAMS {
        let source = programs_dir().join(format!("{name}.c"));
        let (illum_bin, mesa_bin) = (dir.join(format!("{name}.illum")), dir.join(format!("{name}.mesa")));
        compile(&source, &illum_bin, &[&include], &[&lib_arg, &rpath, "-lglut", "-lGLU", "-lGL", "-lm"]);
        compile(&source, &mesa_bin, &[&include], &["-lglut", "-lGLU", "-lGL", "-lm"]);
        let illum =
            output(Command::new(&illum_bin), &dir.join(format!("{name}.illum.txt")), &format!("{name} on illum"));
        let mut cmd = Command::new(&mesa_bin);
        cmd.env("DISPLAY", &xvfb.display).env("LIBGL_ALWAYS_SOFTWARE", "1").env("GALLIUM_DRIVER", "llvmpipe");
        let mesa = output(cmd, &dir.join(format!("{name}.mesa.txt")), &format!("{name} on Mesa"));
        assert!(mesa.lines().count() > 50, "{name} printed too little on Mesa:\n{mesa}");
        let differ: Vec<String> = mesa
            .lines()
            .zip(illum.lines())
            .filter(|(m, i)| m != i)
            .map(|(m, i)| format!("  Mesa: {m}\n  illum: {i}"))
            .collect();
        assert!(
            differ.is_empty() && mesa.lines().count() == illum.lines().count(),
            "{name}: illum's answers differ from Mesa's ({} lines on Mesa, {} on illum):\n{}",
            mesa.lines().count(),
            illum.lines().count(),
            differ.join("\n")
        );
    }
}

fn row(s: &DiffStats) -> String {
    format!(
        "{:.3} | {} | {:.4} % | {:.4} %",
        s.rmse(),
        s.max_diff(),
        100.0 * s.share_within(1),
        100.0 * s.share_within(2)
    )
}

#[test]
fn programs_match_mesa_llvmpipe() {
    check_prerequisites();
    let report = std::env::var_os("ILLUM_GL_CONFORMANCE_REPORT");
    let only = std::env::var("ILLUM_GL_CONFORMANCE_ONLY").ok();
    let dir = scratch_dir();
    let shim = dir.join("libmesa_capture.so");
    let shim_src = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/mesa_capture.c");
    let mut cmd = Command::new("cc");
    cmd.args(["-shared", "-fPIC", "-O2", "-o"]).arg(&shim).arg(&shim_src).arg("-ldl");
    run(cmd, "compiling mesa_capture.c");
    let libs = tools::lib_dir().expect("illum-gl's shared library is built with the tests");
    let xvfb = Xvfb::start();

    let next = Mutex::new(0usize);
    let results: Mutex<Vec<(usize, Frames)>> = Mutex::new(Vec::new());
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get()).min(4);
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| {
                loop {
                    let i = {
                        let mut n = next.lock().expect("not poisoned");
                        let i = *n;
                        *n += 1;
                        i
                    };
                    let Some(p) = PROGRAMS.get(i) else { return };
                    if only.as_deref().is_some_and(|o| !p.name.starts_with(o)) {
                        continue;
                    }
                    let frames = render(p, &dir, &shim, &libs, &xvfb.display, report.is_some());
                    results.lock().expect("not poisoned").push((i, frames));
                }
            });
        }
    });
    let mut results = results.into_inner().expect("not poisoned");
    results.sort_by_key(|(i, _)| *i);

    let mut failures = Vec::new();
    let mut table = String::from(
        "| program | illum vs llvmpipe: RMSE | max | ≤ 1 | ≤ 2 | gated (lines: ±1 px) RMSE | ≤ 4 | llvmpipe vs softpipe: RMSE | max | ≤ 1 | ≤ 2 |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for (i, f) in &results {
        let p = &PROGRAMS[*i];
        let plain = DiffStats::between(&f.illum, &f.llvmpipe).expect("same size");
        let gated = gated_stats(p, &f.illum, &f.llvmpipe);
        let soft = f.softpipe.as_ref().map(|s| DiffStats::between(s, &f.llvmpipe).expect("same size"));
        println!(
            "{:<28} rmse {:.3} max {:3} within1 {:.5} within2 {:.5} | gated rmse {:.3} within4 {:.5}",
            p.name,
            plain.rmse(),
            plain.max_diff(),
            plain.share_within(1),
            plain.share_within(2),
            gated.rmse(),
            gated.share_within(4)
        );
        table.push_str(&format!(
            "| {} | {} | {:.3} | {:.4} % | {} |\n",
            p.name,
            row(&plain),
            gated.rmse(),
            100.0 * gated.share_within(4),
            soft.as_ref().map_or_else(|| "(hangs) | | |".to_owned(), row)
        ));
        if !passes(&gated) {
            let diff = dir.join(format!("{}.diff.png", p.name));
            let diff_image = Image {
                width: f.illum.width,
                height: f.illum.height,
                pixels: f
                    .illum
                    .pixels
                    .iter()
                    .zip(&f.llvmpipe.pixels)
                    .map(|(a, b)| {
                        let d = (a.r - b.r).abs().max((a.g - b.g).abs()).max((a.b - b.b).abs());
                        Color::splat((d * 16.0).min(1.0))
                    })
                    .collect(),
            };
            // Best effort: the picture only helps to read the failure.
            let _ = illum_imageio::save(&diff_image, &diff, illum_imageio::Transfer::Identity);
            failures.push(format!(
                "{}: RMSE {:.3}, within 2 {:.4} %, within 4 {:.4} % (frames and diff in {})",
                p.name,
                gated.rmse(),
                100.0 * gated.share_within(2),
                100.0 * gated.share_within(4),
                dir.display()
            ));
        }
    }
    if let Some(path) = report {
        std::fs::write(&path, &table).expect("the report file is writable");
    }
    assert!(failures.is_empty(), "illum-gl differs from Mesa llvmpipe beyond the gate:\n{}", failures.join("\n"));
}

/// The entry points of GL 1.5 §3.8-4.1 (and the buffer commands of §4.2-4.3 beside them), by
/// name: those the library exports whose names say they belong to these chapters.
fn fragment_chapter(name: &str) -> bool {
    const FAMILIES: &[&str] = &[
        "Tex",
        "MultiTex",
        "ActiveTexture",
        "ClientActiveTexture",
        "SecondaryColor",
        "Fog",
        "Hint",
        "Scissor",
        "SampleCoverage",
        "AlphaFunc",
        "Stencil",
        "Depth",
        "Blend",
        "LogicOp",
        "ColorMask",
        "IndexMask",
        "Clear",
        "DrawBuffer",
        "ReadBuffer",
        "ReadPixels",
        "PixelStore",
        "Bitmap",
        "DrawPixels",
        "PixelZoom",
        "RasterPos",
        "BindTexture",
        "GenTextures",
        "DeleteTextures",
        "IsTexture",
        "AreTexturesResident",
        "PrioritizeTextures",
        "CopyTex",
        "CompressedTex",
        "GetCompressedTex",
        "GetTex",
    ];
    let Some(rest) = name.strip_prefix("gl") else { return false };
    let base = rest.strip_suffix("ARB").or_else(|| rest.strip_suffix("EXT")).unwrap_or(rest);
    FAMILIES.iter().any(|f| base.starts_with(f)) && !base.starts_with("DepthBounds")
}

/// `glA{1,2}{f,d}[v]` → glA1f, glA1fv, glA1d, ... (the table's shorthand).
fn expand(pattern: &str) -> Vec<String> {
    if let Some(open) = pattern.find(['{', '[']) {
        let close_char = if pattern.as_bytes()[open] == b'{' { '}' } else { ']' };
        let close = open + pattern[open..].find(close_char).expect("balanced");
        let (head, tail) = (&pattern[..open], &pattern[close + 1..]);
        let inner = &pattern[open + 1..close];
        let options: Vec<&str> = if close_char == '}' { inner.split(',').collect() } else { vec!["", inner] };
        return options.iter().flat_map(|o| expand(&format!("{head}{o}{tail}"))).collect();
    }
    vec![pattern.to_string()]
}

#[test]
fn entry_points_of_the_fragment_chapters_are_listed() {
    let doc = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/conformance.md"))
        .expect("docs/conformance.md");
    let start = doc.find("## GL 1.5 §3.8-4.1").expect("the section of docs/conformance.md");
    let section = &doc[start..start + doc[start..].find("\n## What is not implemented").expect("its end")];
    let mut listed = std::collections::BTreeSet::new();
    for cell in section.split('`').skip(1).step_by(2) {
        listed.extend(expand(cell));
    }
    let library = tools::lib_dir().expect("illum-gl's shared library is built with the tests").join("libGL.so.1");
    let nm = Command::new("nm").args(["-D", "--defined-only"]).arg(&library).output().expect("nm (binutils) runs");
    assert!(nm.status.success(), "nm {}", library.display());
    let exported: Vec<String> = String::from_utf8_lossy(&nm.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().nth(2))
        .filter(|n| fragment_chapter(n))
        .map(|n| n.strip_suffix("ARB").or_else(|| n.strip_suffix("EXT")).unwrap_or(n).to_string())
        .collect();
    assert!(exported.len() > 150, "{} entry points found in {}", exported.len(), library.display());
    let missing: Vec<&String> = exported.iter().filter(|n| !listed.contains(*n)).collect();
    assert!(missing.is_empty(), "exported but not in docs/conformance.md's table: {missing:?}");
    let absent: Vec<&String> = listed.iter().filter(|n| n.starts_with("gl") && !exported.contains(n)).collect();
    assert!(absent.is_empty(), "in docs/conformance.md's table but not exported: {absent:?}");
}
