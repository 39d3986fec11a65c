//! The `illum` binary run as a user would: help, rendering the lecture sphere's scene file, and
//! every kind of bad input, which must exit with status 2 and a message naming the file or value
//! without touching an existing output file.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use illum_core::Color;
use illum_imageio::{Transfer, load_png};

/// The scene the tests render: the lecture's sphere, level 3, 64×64.
const SPHERE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/sphere.toml");
/// A scene with a misspelt key on line 5.
const BROKEN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/broken.toml");
/// One triangle whose MTL file is missing (a warning, not an error).
const TRIANGLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/triangle.obj");

/// Runs `illum` with `args`.
fn illum(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_illum")).args(args).output().expect("the illum binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A fresh directory for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("cli-{name}"));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).expect("the target's temporary directory is writable");
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().expect("scratch paths are UTF-8")
}

/// Asserts exit status 2, an `error: ` message containing every one of `needles`, and nothing
/// on stdout.
fn assert_fails(o: &Output, needles: &[&str]) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "stderr: {err}");
    assert!(err.starts_with("error: "), "{err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` not in: {err}");
    }
    assert!(o.stdout.is_empty(), "stdout: {}", stdout(o));
}

#[test]
fn help_lists_the_commands_and_version_prints_the_version() {
    let o = illum(&["--help"]);
    assert!(o.status.success());
    let text = stdout(&o);
    for word in ["render", "sheet", "info", "--quiet"] {
        assert!(text.contains(word), "`{word}` not in: {text}");
    }
    let o = illum(&["render", "--help"]);
    let text = stdout(&o);
    for word in ["--output", "--size", "--threads", "--flat-normal", "--model", "wireframe, ambient, flat"] {
        assert!(text.contains(word), "`{word}` not in: {text}");
    }
    let o = illum(&["--version"]);
    assert_eq!(stdout(&o), format!("illum {}\n", env!("CARGO_PKG_VERSION")));
    // No command at all is a usage error.
    assert_eq!(illum(&[]).status.code(), Some(2));
}

#[test]
fn renders_the_lecture_sphere_and_summarises_on_stderr() {
    let dir = scratch("render");
    let out = dir.join("sphere.png");
    let o = illum(&["render", SPHERE, "-o", s(&out), "--threads", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let image = load_png(&out, Transfer::Identity).unwrap();
    assert_eq!((image.width, image.height), (64, 64));
    assert_eq!(image.get(0, 0), Color::BLACK);
    assert!(image.get(32, 32).r > 0.2, "the sphere covers the centre: {:?}", image.get(32, 32));
    let err = stderr(&o);
    assert!(err.starts_with("rendered 64x64 gouraud, 1 object, 256 triangles in "), "{err}");
    assert!(err.trim_end().ends_with(&format!(" s (2 threads) -> {}", out.display())), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(o.stdout.is_empty());
}

#[test]
fn options_override_the_scene_and_quiet_silences_the_summary() {
    let dir = scratch("override");
    let out = dir.join("wire.exr");
    let args = ["render", SPHERE, "-o", s(&out), "--shading", "wireframe", "--size", "40x24", "--threads", "1"];
    let o = illum(&[&args[..], &["--model", "opengl", "--flat-normal", "provoking", "--quiet"]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(o.stderr.is_empty(), "{}", stderr(&o));
    assert_eq!(&fs::read(&out).unwrap()[..4], [0x76, 0x2f, 0x31, 0x01], "an OpenEXR file");

    let out = dir.join("flat.png");
    let o = illum(&["render", SPHERE, "-o", s(&out), "--shading", "flat", "--size", "40x24", "--srgb"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).starts_with("rendered 40x24 flat,"), "{}", stderr(&o));
    assert_eq!(load_png(&out, Transfer::Srgb).unwrap().width, 40);
}

#[test]
fn sheet_puts_five_labelled_panels_under_a_title() {
    let dir = scratch("sheet");
    let out = dir.join("sheet.png");
    let o = illum(&["sheet", SPHERE, "-o", s(&out), "--size", "64x64"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // Five 64-pixel panels with 4-pixel margins: 5·64 + 6·4 by 16 + 64 + 16.
    let image = load_png(&out, Transfer::Identity).unwrap();
    assert_eq!((image.width, image.height), (344, 96));
    // The centre of each panel shows the sphere (the ambient one dimly: k_a · 0.2 = 0.04 red).
    for i in 0..5 {
        let c = image.get(4 + 32 + i * 68, 16 + 32);
        assert!(c.r > 0.0, "panel {i}: {c:?}");
    }
    assert!(stderr(&o).starts_with("rendered sheet 344x96 of 5 panels 64x64,"), "{}", stderr(&o));
}

#[test]
fn info_describes_the_scene() {
    let o = illum(&["info", SPHERE]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], format!("scene: {SPHERE}"));
    assert_eq!(lines[1], "triangles: 256");
    assert_eq!(lines[2], "image: 64x64, background (0, 0, 0)");
    assert!(lines.contains(&"  sphere: 256 triangles, material plastic, shading gouraud"), "{text}");
    assert!(lines.contains(&"lights: 1"), "{text}");
    assert!(lines.iter().any(|l| l.starts_with("  0: distant, towards the light (0.5774, 0.5774, 0.5774)")), "{text}");
    assert!(o.stderr.is_empty(), "{}", stderr(&o));
}

#[test]
fn loader_warnings_go_to_stderr() {
    let o = illum(&["info", TRIANGLE]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.starts_with("warning: ") && err.contains("triangle.obj:2") && err.contains("missing.mtl"), "{err}");
    assert!(stdout(&o).contains("triangles: 1\n"));
}

#[test]
fn a_missing_scene_file_is_named() {
    let dir = scratch("missing");
    let o = illum(&["render", "no/such/scene.toml", "-o", s(&dir.join("x.png"))]);
    assert_fails(&o, &["no/such/scene.toml"]);
    assert_fails(&illum(&["info", "nowhere.obj"]), &["nowhere.obj"]);
}

#[test]
fn a_broken_scene_file_names_file_and_line() {
    assert_fails(&illum(&["info", BROKEN]), &["broken.toml:5", "fvo"]);
}

#[test]
fn bad_sizes_name_the_value_and_the_limit() {
    let out = scratch("sizes").join("x.png");
    for (size, needle) in [("64by64", "expected WIDTHxHEIGHT"), ("0x64", "at least 1"), ("x", "expected WIDTHxHEIGHT")]
    {
        assert_fails(&illum(&["render", SPHERE, "-o", s(&out), "--size", size]), &[size, needle, "--size"]);
    }
    let o = illum(&["render", SPHERE, "-o", s(&out), "--size", "20000x10"]);
    assert_fails(&o, &["20000x10", "limit of 16384 pixels"]);
    let o = illum(&["render", SPHERE, "-o", s(&out), "--size", "16384x16384"]);
    assert_fails(&o, &["16384x16384", "limit of 67108864"]);
    // A sheet is five panels wide: 4000-pixel panels make it 20024 pixels wide.
    let o = illum(&["sheet", SPHERE, "-o", s(&out), "--size", "4000x100"]);
    assert_fails(&o, &["--size 4000x100", "20024x", "limit of 16384 pixels"]);
    assert!(!out.exists());
}

#[test]
fn a_bad_output_extension_fails_before_loading() {
    let dir = scratch("extension");
    let out = dir.join("x.jpg");
    fs::write(&out, b"keep").unwrap();
    // The scene does not exist either: the extension is reported first, before any loading.
    let o = illum(&["render", "missing.toml", "-o", s(&out)]);
    assert_fails(&o, &["x.jpg", ".png or .exr"]);
    assert_eq!(fs::read(&out).unwrap(), b"keep");
    let o = illum(&["render", SPHERE, "-o", s(&dir.join("no/dir/x.png"))]);
    assert_fails(&o, &["no/dir/x.png", "does not exist"]);
}

#[test]
fn an_unknown_shading_mode_is_named_with_the_choices() {
    let out = scratch("shading").join("x.png");
    let o = illum(&["render", SPHERE, "-o", s(&out), "--shading", "toon"]);
    assert_fails(&o, &["toon", "--shading", "wireframe, ambient, flat, gouraud, phong, mixed"]);
    let o = illum(&["render", SPHERE, "-o", s(&out), "--model", "cook-torrance"]);
    assert_fails(&o, &["cook-torrance", "--model"]);
}

#[test]
fn zero_or_absurd_thread_counts_are_errors() {
    let out = scratch("threads").join("x.png");
    for n in ["0", "5000", "-1", "two"] {
        let arg = format!("--threads={n}");
        assert_fails(&illum(&["render", SPHERE, "-o", s(&out), &arg]), &[&format!("'{n}'"), "--threads"]);
    }
    assert!(!out.exists());
}

#[test]
fn an_existing_output_survives_a_failed_render() {
    let dir = scratch("survive");
    let out = dir.join("keep.png");
    fs::write(&out, b"precious").unwrap();
    assert_fails(&illum(&["render", BROKEN, "-o", s(&out)]), &["broken.toml:5"]);
    assert_fails(&illum(&["sheet", "missing.toml", "-o", s(&out)]), &["missing.toml"]);
    assert_fails(&illum(&["render", SPHERE, "-o", s(&out), "--threads", "0"]), &["--threads"]);
    assert_eq!(fs::read(&out).unwrap(), b"precious");

    // The render succeeds but the file cannot replace the directory of that name: the write
    // fails, naming it, and the directory and its contents stay.
    let taken = dir.join("taken.png");
    fs::create_dir(&taken).unwrap();
    fs::write(taken.join("inside"), b"precious").unwrap();
    assert_fails(&illum(&["render", SPHERE, "-o", s(&taken)]), &["taken.png"]);
    assert_eq!(fs::read(taken.join("inside")).unwrap(), b"precious");
    let mut names: Vec<_> = fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    names.sort();
    assert_eq!(names, ["keep.png", "taken.png"], "no temporary file is left behind");
}

/// procfs refuses new files even to root, for whom permission bits would not make a directory
/// read-only: the render runs, the write fails, and the message names the output.
#[cfg(target_os = "linux")]
#[test]
fn a_read_only_directory_is_named() {
    let o = illum(&["render", SPHERE, "-o", "/proc/illum-test.png"]);
    assert_fails(&o, &["/proc/illum-test.png", "cannot create"]);
}

#[test]
fn gl_run_names_a_missing_program_and_refuses_non_png_output() {
    let dir = scratch("gl-run-bad");
    let out = dir.join("frame.png");
    let o = illum(&["gl-run", s(&dir.join("missing.c")), "-o", s(&out)]);
    assert_fails(&o, &["missing.c"]);
    let o = illum(&["gl-run", s(&dir.join("missing.c")), "-o", s(&dir.join("frame.exr"))]);
    assert_fails(&o, &["frame.exr", "PNG"]);
    assert!(!out.exists());
}

#[test]
fn gl_run_reports_a_program_that_does_not_compile_with_the_compilers_message() {
    let dir = scratch("gl-run-cc");
    let src = dir.join("broken.c");
    fs::write(&src, "#include <GL/glut.h>\nint main(void) { return undefined_thing; }\n").expect("scratch is writable");
    let o = illum(&["gl-run", s(&src), "-o", s(&dir.join("frame.png"))]);
    assert_fails(&o, &["broken.c"]);
    assert!(!dir.join("frame.png").exists());
}

/// gl-run passes the program's output on as it comes (issue 28: it held all of it in memory until
/// the program ended, 394 MB for 200 MB printed). The program prints a line, then waits for the
/// test to have read that line through illum before it draws.
#[test]
fn gl_run_streams_the_programs_output_as_it_runs() {
    use std::io::{BufRead, BufReader};
    let dir = scratch("gl-run-stream");
    let src = dir.join("chatty.c");
    let flag = dir.join("flag");
    fs::write(
        &src,
        r#"#include <GL/glut.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>
static void display(void) { glClear(GL_COLOR_BUFFER_BIT); glutSwapBuffers(); }
int main(int argc, char **argv) {
    printf("waiting for the flag\n");
    fflush(stdout);
    for (int i = 0; i < 600 && access(getenv("CHATTY_FLAG"), F_OK) != 0; i++) usleep(50000);
    printf(access(getenv("CHATTY_FLAG"), F_OK) == 0 ? "flag seen\n" : "no flag\n");
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGB | GLUT_DOUBLE);
    glutCreateWindow("chatty");
    glutDisplayFunc(display);
    glutMainLoop();
    return 0;
}
"#,
    )
    .expect("scratch is writable");
    let mut child = Command::new(env!("CARGO_BIN_EXE_illum"))
        .args(["gl-run", s(&src), "-o", s(&dir.join("frame.png"))])
        .env("CHATTY_FLAG", &flag)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("illum runs");
    let mut lines = BufReader::new(child.stdout.take().expect("piped"));
    let mut first = String::new();
    lines.read_line(&mut first).expect("a line");
    assert_eq!(first, "waiting for the flag\n");
    // Read while the program still runs: only now does it go on.
    fs::write(&flag, "").expect("scratch is writable");
    let mut rest = String::new();
    std::io::Read::read_to_string(&mut lines, &mut rest).expect("the rest");
    let status = child.wait().expect("illum ends");
    assert!(status.success(), "illum gl-run failed");
    assert_eq!(rest, "flag seen\n");
    assert!(dir.join("frame.png").exists());
}

#[test]
fn ray_and_path_tracing_render_the_sphere_and_check_their_options() {
    let dir = scratch("global");
    let rt = dir.join("rt.png");
    let o = illum(&["render", SPHERE, "--shading", "raytrace", "--depth", "2", "-o", s(&rt), "--size", "32x32"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let image = load_png(&rt, Transfer::Identity).expect("the ray-traced PNG");
    assert!(image.get(16, 16).r > 0.05, "the sphere is at the centre");
    let pt = dir.join("pt.png");
    let o =
        illum(&["render", SPHERE, "--shading", "path", "--spp", "4", "--seed", "7", "-o", s(&pt), "--size", "16x16"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_fails(&illum(&["render", SPHERE, "--seed", "3", "-o", s(&pt)]), &["--seed", "path", "gouraud"]);
    assert_fails(
        &illum(&["render", SPHERE, "--shading", "path", "--no-shadows", "-o", s(&pt)]),
        &["--no-shadows", "raytrace"],
    );
    assert_fails(&illum(&["render", SPHERE, "--shading", "path", "--spp", "0", "-o", s(&pt)]), &["--spp", "0"]);
}

#[test]
fn radiosity_solves_once_and_renders_the_saved_solution() {
    let dir = scratch("radiosity");
    // A floor under an emitting square: the smallest scene with an emitter.
    let scene = dir.join("lamp.toml");
    fs::write(
        &scene,
        "[camera]\neye = [0, 3, 3]\ntarget = [0, 0, 0]\n[material.floor]\nk_d = 0.5\n[material.lamp]\nk_d = 0\nemission = 1\n\
         [[object]]\nshape = \"plane\"\nmaterial = \"floor\"\n[[object]]\nshape = \"plane\"\nmaterial = \"lamp\"\n\
         translate = [0, 1, 0]\nrotate = { axis = [1, 0, 0], angle = 180 }\n",
    )
    .expect("scratch is writable");
    let solution = dir.join("lamp.rad");
    let o = illum(&["radiosity", s(&scene), "-o", s(&solution), "--elements", "200"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.join("lamp.png");
    let o = illum(&["render", s(&scene), "--radiosity-solution", s(&solution), "-o", s(&out), "--size", "32x32"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(load_png(&out, Transfer::Identity).expect("the PNG").pixels.iter().any(|c| c.r > 0.05));
    let hybrid = dir.join("hybrid.png");
    let o = illum(&[
        "render",
        s(&scene),
        "--radiosity-solution",
        s(&solution),
        "--shading",
        "hybrid",
        "-o",
        s(&hybrid),
        "--size",
        "16x16",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_fails(
        &illum(&["render", s(&scene), "--radiosity-solution", s(&solution), "--shading", "phong", "-o", s(&out)]),
        &["--radiosity-solution", "phong"],
    );
    assert_fails(&illum(&["render", s(&scene), "--radiosity-solution", s(&scene), "-o", s(&out)]), &["lamp.toml"]);
    // A saved solution is solved already: the solving options are refused, not ignored.
    for flag in [["--elements", "100"], ["--solver", "jacobi"]] {
        assert_fails(
            &illum(&[&["render", s(&scene), "--radiosity-solution", s(&solution), "-o", s(&out)][..], &flag].concat()),
            &[flag[0], "cannot be used with", "--radiosity-solution"],
        );
    }
    // A scene without an emitter is an error naming the problem.
    let o = illum(&["render", SPHERE, "--shading", "radiosity", "-o", s(&out)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    // --solver reaches both the saved solution and the render (the lab's worker shoots, as
    // `--solver progressive` does).
    let shot = dir.join("shot.rad");
    let o = illum(&["radiosity", s(&scene), "-o", s(&shot), "--elements", "200", "--solver", "progressive"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let render = |args: &[&str], png: &Path| {
        let mut all = vec!["render", s(&scene), "-o", s(png), "--size", "32x32"];
        all.extend_from_slice(args);
        let o = illum(&all);
        assert!(o.status.success(), "{}", stderr(&o));
        fs::read(png).expect("the PNG")
    };
    let saved = render(&["--radiosity-solution", s(&shot)], &dir.join("saved.png"));
    let direct =
        render(&["--shading", "radiosity", "--elements", "200", "--solver", "progressive"], &dir.join("d.png"));
    assert_eq!(saved, direct, "the same solver gives the same image");
    // Converged to 0.1 %, both solvers may give the same 8-bit image: the summary tells them
    // apart (a shot per patch and more, against a few sweeps).
    let iterations = |extra: &[&str]| {
        let png = dir.join("it.png");
        let o = illum(
            &[&["render", s(&scene), "-o", s(&png), "--size", "8x8", "--shading", "radiosity"][..], extra].concat(),
        );
        assert!(o.status.success(), "{}", stderr(&o));
        let text = stderr(&o);
        let n = text.split(" iterations").next().and_then(|t| t.rsplit(' ').next()).and_then(|n| n.parse::<u32>().ok());
        n.unwrap_or_else(|| panic!("no iteration count in {text}"))
    };
    let shots = iterations(&["--elements", "200", "--solver", "progressive"]);
    let sweeps = iterations(&["--elements", "200"]);
    assert!(shots > sweeps, "{shots} shots, {sweeps} Gauss-Seidel sweeps");
    // --tolerance reaches the solve too: a looser bound takes fewer sweeps.
    assert!(
        iterations(&["--elements", "200", "--tolerance", "0.5"])
            < iterations(&["--elements", "200", "--tolerance", "1e-6"])
    );
    assert_fails(
        &illum(&["render", s(&scene), "--shading", "phong", "--solver", "jacobi", "-o", s(&out)]),
        &["--solver applies to --shading radiosity or hybrid, not phong"],
    );
    assert_fails(&illum(&["radiosity", s(&scene), "-o", s(&shot), "--solver", "newton"]), &["newton", "progressive"]);
    // A bad --tolerance names itself; it is refused where nothing is solved.
    for (bad, says) in [("0", "got 0"), ("1", "got 1"), ("-0.1", "got -0.1"), ("NaN", "got NaN"), ("tight", "`tight`")]
    {
        assert_fails(
            &illum(&["radiosity", s(&scene), "-o", s(&shot), &format!("--tolerance={bad}")]),
            &["tolerance", "(0, 1)", says],
        );
    }
    assert_fails(
        &illum(&["render", s(&scene), "--shading", "phong", "--tolerance", "0.01", "-o", s(&out)]),
        &["--tolerance applies to --shading radiosity or hybrid, not phong"],
    );
}
