//! `illum gl-run`'s logic, `gl_tools::gl_run` (crates/cli/src/gl_tools.rs): compiling a GLUT
//! program against illum-gl, running it, and getting the frame asked for; also a prebuilt
//! binary. Needs a C compiler and the GL/GLU/GLUT headers (gcc libgl1-mesa-dev
//! libglu1-mesa-dev freeglut3-dev); not Mesa itself.

use std::path::{Path, PathBuf};

/// `illum gl-libdir`'s and `illum gl-run`'s logic, the CLI's own file (illum-gl's library does
/// not carry it).
#[allow(dead_code)]
#[path = "../../cli/src/gl_tools.rs"]
mod tools;

use tools::{GlRun, ToolError, gl_run, lib_dir};

fn programs() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/programs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("gl-run").join(name);
    std::fs::create_dir_all(&dir).expect("the target folder is writable");
    dir
}

fn run(program: &str, out: &Path, size: Option<(u32, u32)>, frame: Option<u32>) -> Result<(), ToolError> {
    let opts = GlRun {
        program: programs().join(program),
        output: out.to_path_buf(),
        size,
        frame,
        cc_args: vec![format!("-I{}", programs().display())],
        ..GlRun::default()
    };
    gl_run(&opts).map(|outcome| assert!(outcome.compiled))
}

#[test]
fn a_program_runs_at_the_size_and_frame_asked_for() {
    let dir = scratch("size_and_frame");
    let out = dir.join("defaults.png");
    run("c01_defaults.c", &out, Some((40, 24)), None).expect("compiles and runs");
    let image = illum_imageio::load_png(&out, illum_imageio::Transfer::Identity).expect("a PNG");
    assert_eq!((image.width, image.height), (40, 24));
    // Frames 1 and 2 of the moving light differ; frame 2 twice is the same frame.
    let (f1, f2, f2b) = (dir.join("f1.png"), dir.join("f2.png"), dir.join("f2b.png"));
    run("moving_light.c", &f1, None, Some(1)).expect("runs");
    run("moving_light.c", &f2, None, Some(2)).expect("runs");
    run("moving_light.c", &f2b, None, Some(2)).expect("runs");
    let load = |p: &Path| std::fs::read(p).expect("written");
    assert_ne!(load(&f1), load(&f2));
    assert_eq!(load(&f2), load(&f2b), "frames are reproducible: GLUT's time is virtual");
}

#[test]
fn a_prebuilt_binary_runs_against_illum_through_its_library_folder() {
    let dir = scratch("prebuilt");
    let libs = lib_dir().expect("the library is built with the tests");
    for name in ["libGL.so.1", "libGLU.so.1", "libglut.so.3", "libglut.so"] {
        assert!(libs.join(name).exists(), "{name} in {}", libs.display());
    }
    let binary = dir.join("sphere_flat");
    tools::compile(&programs().join("sphere.c"), &binary, &libs, &["-DSHADE=GL_FLAT".to_owned()]).expect("compiles");
    let out = dir.join("sphere.png");
    let opts = GlRun { program: binary, output: out.clone(), size: Some((64, 64)), ..GlRun::default() };
    let outcome = gl_run(&opts).expect("runs");
    assert!(!outcome.compiled);
    let image = illum_imageio::load_png(&out, illum_imageio::Transfer::Identity).expect("a PNG");
    // White background (the program's clear colour), a lit sphere in the middle.
    assert_eq!(image.get(0, 0), illum_core::Color::WHITE);
    assert_ne!(image.get(32, 32), illum_core::Color::WHITE);
}

#[test]
fn compile_errors_and_failing_programs_are_reported() {
    let dir = scratch("errors");
    let bad = dir.join("broken.c");
    std::fs::write(&bad, "#include <GL/glut.h>\nint main(void) { return glNoSuchCall(); }\n").expect("writable");
    let err = gl_run(&GlRun { program: bad.clone(), output: dir.join("x.png"), ..GlRun::default() })
        .expect_err("does not compile");
    assert!(matches!(err, ToolError::CompileFailed { .. }), "{err}");
    assert!(err.to_string().contains("broken.c"), "{err}");
    let exits = dir.join("exits.c");
    std::fs::write(&exits, "#include <stdlib.h>\nint main(void) { return 3; }\n").expect("writable");
    let out = dir.join("never.png");
    let err = gl_run(&GlRun { program: exits, output: out.clone(), ..GlRun::default() }).expect_err("exits with 3");
    assert!(matches!(err, ToolError::ProgramFailed { .. }), "{err}");
    assert!(!out.exists());
    let quiet = dir.join("quiet.c");
    std::fs::write(&quiet, "int main(void) { return 0; }\n").expect("writable");
    let err = gl_run(&GlRun { program: quiet, output: out.clone(), ..GlRun::default() }).expect_err("draws nothing");
    assert!(matches!(err, ToolError::NoFrame { .. }), "{err}");
}

#[test]
fn issue_28_window_sizes_over_the_limits_are_errors_that_name_them() {
    let dir = scratch("window_limits");
    let huge = dir.join("huge.c");
    std::fs::write(
        &huge,
        "#include <GL/glut.h>\nstatic void d(void) { glClear(GL_COLOR_BUFFER_BIT); glFlush(); }\n\
         int main(int c, char **v) { glutInit(&c, v); glutInitWindowSize(100000, 100000);\n\
         glutCreateWindow(\"huge\"); glutDisplayFunc(d); glutMainLoop(); return 0; }\n",
    )
    .expect("writable");
    let out = dir.join("huge.png");
    let err = gl_run(&GlRun { program: huge, output: out.clone(), ..GlRun::default() }).expect_err("too large");
    let msg = err.to_string();
    assert!(msg.contains("100000x100000") && msg.contains("GL_MAX_VIEWPORT_DIMS (16384x16384)"), "{msg}");
    assert!(!out.exists(), "no frame written");
    // ILLUM_SIZE (gl-run --size) over the pixel limit, and malformed, are errors too.
    let c01 = programs().join("c01_defaults.c");
    let err = run("c01_defaults.c", &out, Some((16384, 8192)), None).expect_err("too many pixels");
    assert!(err.to_string().contains("ILLUM_SIZE=16384x8192") && err.to_string().contains("67108864"), "{err}");
    let libs = lib_dir().expect("built");
    let binary = dir.join("c01");
    tools::compile(&c01, &binary, &libs, &[format!("-I{}", programs().display())]).expect("compiles");
    let o = std::process::Command::new(&binary)
        .env("ILLUM_SIZE", "640by480")
        .env("ILLUM_OUTPUT", dir.join("c01.png"))
        .output()
        .expect("runs");
    assert_eq!(o.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(stderr.contains("ILLUM_SIZE=\"640by480\" is not WIDTHxHEIGHT"), "{stderr}");
}
