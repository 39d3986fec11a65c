//! The window systems end to end, each test under an Xvfb of its own: GLX, EGL and OSMesa
//! programs written here (tests/winsys/*.c) render the probe scene correctly and get the
//! specification's errors for bad use; two threads render with two contexts at once; glxinfo
//! prints illum's strings; Debian's glxgears, unmodified, shows in its window (captured with
//! xwd through the X server) what it shows on Mesa llvmpipe at the same frame; a Red Book GLUT
//! program in a real window equals gl-run's off-screen frame.
//!
//! Needs a C compiler, Xvfb, the GL, GLX, EGL and OSMesa headers, mesa-utils (glxgears,
//! glxinfo) and x11-apps (xwd): the test fails with the list of Debian packages if any is
//! missing (scripts/install-winsys.sh installs them).

use std::fs;
use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use illum_core::{Color, Image};
use illum_testkit::DiffStats;

/// `illum gl-libdir`'s and `illum gl-run`'s logic, the CLI's own file (illum-gl's library does
/// not carry it).
#[allow(dead_code)]
#[path = "../../cli/src/gl_tools.rs"]
mod tools;

/// Seconds a program may run.
const TIMEOUT: Duration = Duration::from_secs(60);

fn check_prerequisites() {
    let have = |cmd: &str| {
        Command::new("sh").arg("-c").arg(format!("command -v {cmd}")).output().is_ok_and(|o| o.status.success())
    };
    let mut missing = Vec::new();
    for (cmd, package) in [("cc", "gcc"), ("Xvfb", "xvfb"), ("glxgears", "mesa-utils"), ("xwd", "x11-apps")] {
        if !have(cmd) {
            missing.push(package);
        }
    }
    for (header, package) in [
        ("GL/glx.h", "libgl-dev"),
        ("EGL/egl.h", "libegl-dev"),
        ("GL/osmesa.h", "libosmesa6-dev"),
        ("GL/freeglut.h", "freeglut3-dev"),
        ("X11/Xlib.h", "libx11-dev"),
    ] {
        if !Path::new("/usr/include").join(header).exists() {
            missing.push(package);
        }
    }
    assert!(
        missing.is_empty(),
        "the window-system tests need these Debian packages (scripts/install-winsys.sh): {}",
        missing.join(" ")
    );
}

/// An Xvfb of this test's own, stopped when dropped.
struct Xvfb {
    child: Child,
    display: String,
}

impl Xvfb {
    fn start() -> Xvfb {
        // -displayfd 1: a free display, reported when ready; -noreset: no reset (and failed
        // connections) when the last client leaves (see tests/conformance.rs).
        let mut child = Command::new("Xvfb")
            .args(["-displayfd", "1", "-noreset", "-screen", "0", "640x480x24", "-nolisten", "tcp"])
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("Xvfb starts");
        let mut line = String::new();
        BufReader::new(child.stdout.take().expect("piped")).read_line(&mut line).expect("Xvfb reports its display");
        let n = line.trim();
        assert!(!n.is_empty() && n.chars().all(|c| c.is_ascii_digit()), "Xvfb reported {line:?}");
        Xvfb { child, display: format!(":{n}") }
    }
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        // Best effort: the server is ours.
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("gl-winsys").join(name);
    std::fs::create_dir_all(&dir).expect("the target folder is writable");
    dir
}

fn sources() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/winsys")
}

/// Runs `cmd` to completion within [`TIMEOUT`]: (status success, stdout, stderr).
fn run(mut cmd: Command, what: &str) -> (bool, String, String) {
    let mut child = cmd
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("{what}: {e}"));
    let (mut out, mut err) = (child.stdout.take().expect("piped"), child.stderr.take().expect("piped"));
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        // Best effort: the output only helps to read a failure.
        let _ = out.read_to_string(&mut s);
        s
    });
    let err_reader = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = err.read_to_string(&mut s);
        s
    });
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("waitable") {
            break s;
        }
        if start.elapsed() > TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{what} did not finish in {TIMEOUT:?}");
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    (status.success(), reader.join().expect("joined"), err_reader.join().expect("joined"))
}

/// Compiles `source` against illum's libraries.
fn compile(source: &Path, binary: &Path, libs: &Path, extra: &[&str]) {
    let mut cmd = Command::new("cc");
    cmd.arg("-O1")
        .arg(format!("-I{}", sources().display()))
        .arg(source)
        .arg("-o")
        .arg(binary)
        .arg(format!("-L{}", libs.display()))
        .arg(format!("-Wl,-rpath,{}", libs.display()))
        .args(extra);
    let (ok, _, err) = run(cmd, &format!("compiling {}", source.display()));
    assert!(ok, "compiling {} failed:\n{err}", source.display());
}

fn libs() -> PathBuf {
    tools::lib_dir().expect("illum-gl's shared library is built with the tests")
}

/// Runs one of the test programs and checks that it reports success.
fn program(binary: &Path, name: &str, args: &[&str], display: Option<&str>) {
    let mut cmd = Command::new(binary);
    cmd.args(args);
    match display {
        Some(d) => cmd.env("DISPLAY", d),
        None => cmd.env_remove("DISPLAY"),
    };
    let (ok, out, err) = run(cmd, name);
    assert!(ok && out.contains(&format!("{name}: ok")), "{name} failed:\n{out}\n{err}");
}

#[test]
fn glx_egl_and_osmesa_programs_render_the_probe_scene_and_refuse_bad_use() {
    check_prerequisites();
    let dir = scratch("programs");
    let libs = libs();
    let link = ["-lGL", "-lEGL", "-lOSMesa", "-lX11", "-lpthread", "-ldl"];
    let xvfb = Xvfb::start();
    for p in ["glx_window", "egl_pbuffer", "osmesa", "threads", "bad_use"] {
        compile(&sources().join(format!("{p}.c")), &dir.join(p), &libs, &link);
    }
    program(&dir.join("glx_window"), "glx_window", &[], Some(&xvfb.display));
    program(&dir.join("egl_pbuffer"), "egl_pbuffer", &[], Some(&xvfb.display));
    // Surfaceless: no X server at all.
    program(&dir.join("egl_pbuffer"), "egl_surfaceless", &["surfaceless"], None);
    program(&dir.join("osmesa"), "osmesa", &[], None);
    program(&dir.join("threads"), "threads", &[], None);
    program(&dir.join("bad_use"), "bad_use", &[], Some(&xvfb.display));
}

#[test]
fn glxinfo_prints_illums_strings() {
    check_prerequisites();
    let xvfb = Xvfb::start();
    let mut cmd = Command::new("glxinfo");
    cmd.env("DISPLAY", &xvfb.display).env("LD_LIBRARY_PATH", libs());
    let (ok, out, err) = run(cmd, "glxinfo");
    assert!(ok, "glxinfo failed:\n{err}");
    for expected in [
        "direct rendering: Yes",
        "server glx vendor string: illum",
        "client glx version string: 1.4",
        "GLX_ARB_create_context",
        "OpenGL vendor string: illum",
        "OpenGL renderer string: illum-gl",
        "OpenGL version string: 1.5 illum-gl",
    ] {
        assert!(out.contains(expected), "glxinfo does not print {expected:?}:\n{out}");
    }
}

/// Reads an XWD file (X Window Dump, as xwd writes it: a big-endian header, a colour map,
/// then 32-bit TrueColor pixels in the image's byte order).
fn load_xwd(path: &Path) -> Image {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let field = |i: usize| u32::from_be_bytes(bytes[4 * i..4 * i + 4].try_into().expect("4 bytes"));
    let (header_size, width, height, byte_order, bpp, bytes_per_line) =
        (field(0) as usize, field(4), field(5), field(7), field(11), field(12) as usize);
    let (red_mask, green_mask, blue_mask, ncolors) = (field(14), field(15), field(16), field(19) as usize);
    assert_eq!(bpp, 32, "{}: {bpp} bits per pixel", path.display());
    let data = &bytes[header_size + 12 * ncolors..];
    let channel = |v: u32, mask: u32| ((v & mask) >> mask.trailing_zeros()) as f32 / 255.0;
    let mut pixels = Vec::with_capacity((width * height) as usize);
    for y in 0..height as usize {
        for x in 0..width as usize {
            let p: [u8; 4] = data[y * bytes_per_line + 4 * x..][..4].try_into().expect("4 bytes");
            let v = if byte_order == 0 { u32::from_le_bytes(p) } else { u32::from_be_bytes(p) };
            pixels.push(Color::new(channel(v, red_mask), channel(v, green_mask), channel(v, blue_mask)));
        }
    }
    Image { width, height, pixels }
}

/// Runs an unmodified GLX program frozen after its first swap (tests/winsys/stop_after_swap.c)
/// and captures its window through the X server.
fn capture_first_frame(
    program: &str,
    args: &[&str],
    env: &[(&str, &str)],
    display: &str,
    dir: &Path,
    tag: &str,
) -> Image {
    let shim = dir.join("libstop_after_swap.so");
    let stop = dir.join(format!("{tag}.window"));
    let _ = std::fs::remove_file(&stop);
    let mut child = Command::new(program)
        .args(args)
        .envs(env.iter().copied())
        .env("DISPLAY", display)
        .env("LD_PRELOAD", &shim)
        .env("ILLUM_STOP_FILE", &stop)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap_or_else(|e| panic!("{program}: {e}"));
    let start = Instant::now();
    let window = loop {
        if let Ok(s) = std::fs::read_to_string(&stop) {
            break s.trim().to_owned();
        }
        if let Some(status) = child.try_wait().expect("waitable") {
            panic!("{program} ({tag}) exited with {status} before its first swap");
        }
        if start.elapsed() > TIMEOUT {
            let _ = child.kill();
            panic!("{program} ({tag}) did not swap in {TIMEOUT:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let xwd = dir.join(format!("{tag}.xwd"));
    let mut cmd = Command::new("xwd");
    cmd.args(["-silent", "-id", &window, "-out"]).arg(&xwd).env("DISPLAY", display);
    let (ok, _, err) = run(cmd, "xwd");
    // Best effort: the frozen program is ours and has served.
    let _ = child.kill();
    let _ = child.wait();
    assert!(ok, "xwd failed:\n{err}");
    load_xwd(&xwd)
}

/// The conformance gate of tests/conformance.rs (docs/conformance.md).
fn assert_matches(what: &str, illum: &Image, mesa: &Image) {
    let s = DiffStats::between(illum, mesa).expect("same size");
    assert!(
        s.rmse() <= 1.5 && s.share_within(2) >= 0.999 && s.share_within(4) >= 0.9995,
        "{what}: illum differs from Mesa llvmpipe: RMSE {:.3}, within 2 {:.4} %, within 4 {:.4} %",
        s.rmse(),
        100.0 * s.share_within(2),
        100.0 * s.share_within(4)
    );
}

#[test]
fn glxgears_shows_what_it_shows_on_mesa() {
    check_prerequisites();
    let dir = scratch("glxgears");
    let mut cmd = Command::new("cc");
    cmd.args(["-shared", "-fPIC", "-O1", "-o"])
        .arg(dir.join("libstop_after_swap.so"))
        .arg(sources().join("stop_after_swap.c"))
        .args(["-ldl", "-lX11"]);
    let (ok, _, err) = run(cmd, "compiling stop_after_swap.c");
    assert!(ok, "{err}");
    let xvfb = Xvfb::start();
    let libs = libs();
    let libs = libs.to_string_lossy();
    // glxgears' first frame has the gears at angle 0 (the rotation advances by the time between
    // frames, and there is none before the first).
    let args = ["-geometry", "200x160"];
    let illum = capture_first_frame("glxgears", &args, &[("LD_LIBRARY_PATH", &libs)], &xvfb.display, &dir, "illum");
    let mesa_env = [("LIBGL_ALWAYS_SOFTWARE", "1"), ("GALLIUM_DRIVER", "llvmpipe"), ("LP_NUM_THREADS", "1")];
    let mesa = capture_first_frame("glxgears", &args, &mesa_env, &xvfb.display, &dir, "mesa");
    assert_eq!((illum.width, illum.height), (200, 160));
    // Best effort: the captures help to read a failure.
    let _ = illum_imageio::save(&illum, &dir.join("illum.png"), illum_imageio::Transfer::Identity);
    let _ = illum_imageio::save(&mesa, &dir.join("mesa.png"), illum_imageio::Transfer::Identity);
    let red = illum.pixels.iter().filter(|c| c.r > 0.5 && c.g < 0.2).count();
    assert!(red > 1000, "the red gear is there ({red} pixels)");
    assert_matches("glxgears", &illum, &mesa);
}

/// Captures the window named `name` once its contents have settled (two captures alike, not
/// all black).
fn capture_settled(name: &str, display: &str, dir: &Path) -> Image {
    let xwd = dir.join(format!("{name}.xwd"));
    let start = Instant::now();
    let mut last: Option<Image> = None;
    loop {
        let mut cmd = Command::new("xwd");
        cmd.args(["-silent", "-name", name, "-out"]).arg(&xwd).env("DISPLAY", display);
        let (ok, _, _) = run(cmd, "xwd");
        if ok {
            let image = load_xwd(&xwd);
            let lit = image.pixels.iter().any(|c| c.r + c.g + c.b > 0.0);
            if lit && last.as_ref() == Some(&image) {
                return image;
            }
            last = Some(image);
        }
        assert!(start.elapsed() < TIMEOUT, "the window {name} did not show a settled frame in {TIMEOUT:?}");
        std::thread::sleep(Duration::from_millis(100));
    }
}

#[test]
fn a_red_book_program_in_a_real_window_shows_gl_runs_frame() {
    check_prerequisites();
    let dir = scratch("glut-window");
    let libs = libs();
    let programs = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/programs");
    let binary = dir.join("material_grid");
    compile(
        &programs.join("material_grid.c"),
        &binary,
        &libs,
        &[&format!("-I{}", programs.display()), "-lglut", "-lGLU", "-lGL", "-lm"],
    );
    // Off screen, as gl-run runs it.
    let png = dir.join("offscreen.png");
    let opts = tools::GlRun { program: binary.clone(), output: png.clone(), ..tools::GlRun::default() };
    tools::gl_run(&opts).expect("gl-run draws the frame");
    let offscreen = illum_imageio::load_png(&png, illum_imageio::Transfer::Identity).expect("a PNG");
    // On screen: DISPLAY set, ILLUM_OUTPUT not.
    let xvfb = Xvfb::start();
    let mut child = Command::new(&binary)
        .env("DISPLAY", &xvfb.display)
        .env_remove("ILLUM_OUTPUT")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("the program starts");
    let shown = capture_settled("material_grid", &xvfb.display, &dir);
    // Best effort: the program waits for events forever; it is ours.
    let _ = child.kill();
    let _ = child.wait();
    assert_eq!((shown.width, shown.height), (offscreen.width, offscreen.height));
    let s = DiffStats::between(&shown, &offscreen).expect("same size");
    assert_eq!(s.max_diff(), 0, "the window shows exactly the off-screen frame (RMSE {:.3})", s.rmse());
}

#[test]
fn the_glut_event_loop_calls_the_callbacks_as_freeglut_does() {
    check_prerequisites();
    let dir = scratch("glut-events");
    let libs = libs();
    compile(&sources().join("glut_events.c"), &dir.join("glut_events"), &libs, &["-lglut", "-lGL"]);
    let mut cmd = Command::new("cc");
    cmd.arg(sources().join("send_events.c")).arg("-o").arg(dir.join("send_events")).arg("-lX11");
    let (ok, _, err) = run(cmd, "compiling send_events.c");
    assert!(ok, "{err}");
    let xvfb = Xvfb::start();
    let mut child = Command::new(dir.join("glut_events"))
        .env("DISPLAY", &xvfb.display)
        .env_remove("ILLUM_OUTPUT")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("the program starts");
    let mut out = BufReader::new(child.stdout.take().expect("piped"));
    let mut lines = Vec::new();
    loop {
        let mut line = String::new();
        assert!(out.read_line(&mut line).expect("readable") > 0, "the program ended early: {lines:?}");
        let first_display = line.starts_with("display");
        lines.push(line.trim().to_owned());
        if first_display {
            break;
        }
    }
    let mut cmd = Command::new(dir.join("send_events"));
    cmd.arg("glut_events").env("DISPLAY", &xvfb.display);
    let (ok, _, err) = run(cmd, "send_events");
    assert!(ok, "send_events failed: {err}");
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("waitable") {
            break s;
        }
        if start.elapsed() > TIMEOUT {
            let _ = child.kill();
            panic!("glut_events did not end at 'q'");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let mut rest = String::new();
    out.read_to_string(&mut rest).expect("readable");
    lines.extend(rest.lines().map(str::to_owned));
    assert!(status.success(), "glut_events: {status}\n{lines:#?}");
    let has = |l: &str| lines.iter().any(|x| x == l);
    for expected in [
        "reshape 120 90 0 0",
        "display 120 90 0 0",
        "menu_created 1 0 0 0",
        "timer 7 1 0 0",
        "keyboard 65 5 6 1", // 'A' with GLUT_ACTIVE_SHIFT
        "keyboard_up 97 5 6 0",
        "special 1 5 6 0", // GLUT_KEY_F1
        "mouse 0 0 10 11", // left, GLUT_DOWN
        "motion 12 13 0 0",
        "mouse 0 1 12 13", // left, GLUT_UP
        "passive 14 15 0 0",
        "entry 1 0 0 0", // GLUT_ENTERED
        "menu 1 1 0 0",  // the right button's menu: its first entry, with the menu current
        "reshape 100 70 0 0",
        "display 100 70 0 0",
        "keyboard 113 5 6 0",
    ] {
        assert!(has(expected), "no {expected:?} among the callbacks:\n{lines:#?}");
    }
    assert!(!lines.iter().any(|l| l.starts_with("mouse 2")), "the right button opened the menu instead: {lines:#?}");
}

#[test]
fn glvnd_dispatches_glx_and_egl_programs_to_illum_beside_mesa() {
    check_prerequisites();
    let dir = scratch("glvnd");
    let vendor = libs().join(tools::GLVND_DIR);
    let xvfb = Xvfb::start();
    glvnd_glx_and_egl(&dir, &vendor, &vendor.join("illum.json"), &xvfb.display);
}

/// What scripts/install-illum-gl.sh installs serves both ways of picking illum: LD_LIBRARY_PATH
/// to its folder (illum alone), and glvnd's vendor names beside Mesa.
#[test]
fn the_install_script_lays_out_both_ways_to_run_on_illum() {
    check_prerequisites();
    let dir = scratch("install");
    let prefix = dir.join("prefix");
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/install-illum-gl.sh");
    let mut cmd = Command::new(&script);
    cmd.arg("--lib").arg(libs().join("libGL.so.1").canonicalize().expect("the library")).arg(&prefix);
    let (ok, out, err) = run(cmd, "install-illum-gl.sh");
    assert!(ok, "install-illum-gl.sh failed:\n{out}\n{err}");
    let installed = prefix.join("lib/illum-gl");
    // Copied, not linked: the install outlives the build.
    let meta = fs::symlink_metadata(installed.join("libillum_gl.so")).expect("the library was installed");
    assert!(meta.file_type().is_file(), "{meta:?}");
    for name in tools::LIBRARY_NAMES {
        let target = fs::canonicalize(installed.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(target, installed.join("libillum_gl.so").canonicalize().unwrap(), "{name}");
    }
    let xvfb = Xvfb::start();
    // illum alone: glxinfo, which links the system's libGL, loads illum's from the folder.
    let mut cmd = Command::new("glxinfo");
    cmd.arg("-B").env("DISPLAY", &xvfb.display).env("LD_LIBRARY_PATH", &installed);
    let (ok, out, err) = run(cmd, "glxinfo on the installed folder");
    assert!(ok && out.contains("OpenGL vendor string: illum"), "{out}\n{err}");
    let json = prefix.join("share/glvnd/egl_vendor.d/50_illum.json");
    glvnd_glx_and_egl(&dir, &installed.join("glvnd"), &json, &xvfb.display);
}

/// glvnd's libGL and libEGL (the system's) dispatch a GLX program (glxinfo) and an EGL program
/// to illum, picked by vendor name (`vendor` is the folder of libGLX_illum.so.0) and by the EGL
/// vendor file `json`.
fn glvnd_glx_and_egl(dir: &Path, vendor: &Path, json: &Path, display: &str) {
    // GLX: the system's glxinfo through glvnd's libGL, with illum picked as the vendor.
    let mut cmd = Command::new("glxinfo");
    cmd.env("DISPLAY", display).env("__GLX_VENDOR_LIBRARY_NAME", "illum").env("LD_LIBRARY_PATH", vendor);
    let (ok, out, err) = run(cmd, "glxinfo through glvnd");
    assert!(ok, "glxinfo through glvnd failed:\n{err}");
    assert!(out.contains("OpenGL vendor string: illum"), "glvnd did not dispatch to illum:\n{out}");
    assert!(out.contains("client glx vendor string: illum"), "{out}");
    // EGL: a program linked against the system's libEGL and libGL (glvnd), illum named by the
    // vendor file.
    let binary = dir.join("egl_pbuffer_glvnd");
    let mut cmd = Command::new("cc");
    cmd.arg(format!("-I{}", sources().display()))
        .arg(sources().join("egl_pbuffer.c"))
        .arg("-o")
        .arg(&binary)
        .args(["-lEGL", "-lGL"]);
    let (ok, _, err) = run(cmd, "compiling egl_pbuffer.c against the system's libEGL");
    assert!(ok, "{err}");
    let mut cmd = Command::new(&binary);
    cmd.args(["surfaceless", "glvnd"]).env_remove("DISPLAY").env("__EGL_VENDOR_LIBRARY_FILENAMES", json);
    let (ok, out, err) = run(cmd, "egl_pbuffer through glvnd");
    // The program checks that GL_VERSION is illum's 1.5.
    assert!(ok && out.contains("egl_surfaceless: ok"), "EGL through glvnd:\n{out}\n{err}");
}
