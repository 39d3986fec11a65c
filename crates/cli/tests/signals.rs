//! Crash safety, with real signals: `illum render` killed (SIGKILL) or interrupted (SIGINT,
//! SIGTERM) in the middle of a render leaves an existing output file exactly as it was and no
//! temporary file beside it; an interrupt ends the process promptly with status 130.

use std::fmt::Write as _;
use std::fs;
use std::os::unix::process::ExitStatusExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::thread::sleep;
use std::time::{Duration, Instant};

/// A fresh directory for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("signals-{name}"));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).expect("the target's temporary directory is writable");
    dir
}

/// The names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> =
        fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}

/// A scene that takes seconds to render on one thread: a sphere filling a 2048 × 2048 image,
/// Phong-shaded (lit at every pixel) under 64 point lights, about 2·10⁸ evaluations of the
/// illumination equation.
fn heavy_scene(dir: &Path) -> PathBuf {
    let mut text = String::from(
        "[camera]\neye = [0, 0, 2.2]\ntarget = [0, 0, 0]\nfov = 60\n\n\
         [[object]]\nshape = \"sphere\"\nlevel = 6\n\n\
         [render]\nwidth = 2048\nheight = 2048\nshading = \"phong\"\n",
    );
    for i in 0..64 {
        let a = i as f32 * 0.7;
        let _ = write!(
            text,
            "\n[[light]]\ntype = \"point\"\nposition = [{:.3}, {:.3}, 3]\ncolor = 0.02\n",
            3.0 * a.cos(),
            3.0 * a.sin()
        );
    }
    let path = dir.join("heavy.toml");
    fs::write(&path, text).unwrap();
    path
}

/// Starts `illum render scene -o output` on one worker thread.
fn start(scene: &Path, output: &Path) -> Child {
    Command::new(env!("CARGO_BIN_EXE_illum"))
        .args(["-q", "render", "--threads", "1", "-o"])
        .arg(output)
        .arg(scene)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the illum binary starts")
}

/// Waits until the process has loaded the scene and is rendering, and checks that it is.
fn wait_until_rendering(child: &mut Child) {
    sleep(Duration::from_millis(800));
    assert!(
        child.try_wait().unwrap().is_none(),
        "the render ended within 0.8 s: make heavy_scene heavier so that the signal lands mid-render"
    );
}

/// Sends `signal` (a name `kill` knows: INT, TERM, KILL) to `child`.
fn send(child: &Child, signal: &str) {
    let status = Command::new("kill").arg(format!("-{signal}")).arg(child.id().to_string()).status().unwrap();
    assert!(status.success(), "kill -{signal} failed");
}

/// Waits at most `limit` for `child` to end; kills it and fails if it does not.
fn wait_at_most(child: &mut Child, limit: Duration) -> std::process::ExitStatus {
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            return status;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!("illum did not end within {limit:?} of the signal");
        }
        sleep(Duration::from_millis(20));
    }
}

#[test]
fn sigkill_mid_render_leaves_the_existing_output_and_no_temporary_file() {
    let dir = scratch("kill");
    let scene = heavy_scene(&dir);
    let out = dir.join("out.png");
    fs::write(&out, b"precious").unwrap();
    let mut child = start(&scene, &out);
    wait_until_rendering(&mut child);
    child.kill().unwrap();
    let status = child.wait().unwrap();
    assert_eq!(status.signal(), Some(9), "{status}");
    assert_eq!(fs::read(&out).unwrap(), b"precious");
    assert_eq!(names(&dir), ["heavy.toml", "out.png"], "no temporary file is left");
}

#[test]
fn sigint_and_sigterm_stop_promptly_with_status_130_and_leave_the_output() {
    for signal in ["INT", "TERM"] {
        let dir = scratch(&format!("interrupt-{signal}"));
        let scene = heavy_scene(&dir);
        let out = dir.join("out.exr");
        fs::write(&out, b"precious").unwrap();
        let mut child = start(&scene, &out);
        wait_until_rendering(&mut child);
        send(&child, signal);
        // Promptly: the handler exits at once during a render (a write in progress would take
        // milliseconds); the limit allows for a loaded machine.
        let status = wait_at_most(&mut child, Duration::from_secs(5));
        let stderr = std::io::read_to_string(child.stderr.take().unwrap()).unwrap();
        assert_eq!(status.code(), Some(130), "SIG{signal}: {status}, stderr: {stderr}");
        assert!(stderr.contains("interrupted"), "SIG{signal}: {stderr}");
        assert_eq!(fs::read(&out).unwrap(), b"precious", "SIG{signal}");
        assert_eq!(names(&dir), ["heavy.toml", "out.exr"], "SIG{signal}: no temporary file is left");
    }
}

#[test]
fn a_temporary_file_left_by_a_killed_writer_does_not_block_the_next_render() {
    // A SIGKILL inside the write itself can leave `.NAME.PID.N.tmp`; names are unique per
    // process and counter, and created with O_EXCL, so a later run never reuses or trusts one.
    let dir = scratch("leftover");
    let scene = dir.join("small.toml");
    fs::write(&scene, "[[object]]\nshape = \"cube\"\n[render]\nwidth = 16\nheight = 16\n").unwrap();
    let out = dir.join("out.png");
    let leftover = dir.join(".out.png.1.0.tmp");
    fs::write(&leftover, b"half a png").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_illum")).arg("-q").arg("render").arg(&scene).arg("-o").arg(&out).output();
    let o = o.unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(&fs::read(&out).unwrap()[1..4], b"PNG");
    assert_eq!(fs::read(&leftover).unwrap(), b"half a png");
}

/// `illum radiosity` of the Cornell box with `elements`, on one thread, writing `out`.
fn start_radiosity(out: &Path, elements: &str) -> Child {
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/15_cornell_box.toml");
    Command::new(env!("CARGO_BIN_EXE_illum"))
        .args(["-q", "radiosity", "--threads", "1", "--elements", elements, "-o"])
        .arg(out)
        .arg(scene)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the illum binary starts")
}

#[test]
fn sigint_during_a_radiosity_solve_writes_the_solution_so_far() {
    // The solver has phases: form factors (no solution yet: an interrupt there writes nothing),
    // then sweeps, refinement and the final gather (an interrupt there stops at the next step
    // and the solution so far is written). Where a signal lands depends on the machine's speed,
    // so the run is timed once, uninterrupted, and signals are sent late in it, earlier each
    // time one arrives after the end; every outcome is checked, and one must be a partial save.
    let dir = scratch("radiosity");
    let elements = "12000";
    let full = dir.join("full.illumrad");
    let t0 = Instant::now();
    let o = start_radiosity(&full, elements).wait_with_output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let total = t0.elapsed();
    let mut saved = false;
    for fraction in [0.9, 0.8, 0.95, 0.7, 0.97, 0.6, 0.5] {
        let out = dir.join("partial.illumrad");
        fs::write(&out, b"precious").unwrap();
        let mut child = start_radiosity(&out, elements);
        sleep(total.mul_f64(fraction));
        if child.try_wait().unwrap().is_some() {
            continue; // finished before the signal: try earlier
        }
        send(&child, "INT");
        let status = wait_at_most(&mut child, Duration::from_secs(60));
        let stderr = std::io::read_to_string(child.stderr.take().unwrap()).unwrap();
        assert_eq!(status.code(), Some(130), "at {fraction} of the run: {status}, stderr: {stderr}");
        if stderr.contains("nothing was written") {
            assert_eq!(fs::read(&out).unwrap(), b"precious", "at {fraction}: {stderr}");
            continue;
        }
        assert!(stderr.contains("wrote the solution so far"), "at {fraction}: {stderr}");
        // The partial solution is a whole file that renders.
        let png = dir.join("partial.png");
        let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/15_cornell_box.toml");
        let o = Command::new(env!("CARGO_BIN_EXE_illum"))
            .args(["-q", "render", "--size", "32x32", "--radiosity-solution"])
            .arg(&out)
            .arg("-o")
            .arg(&png)
            .arg(&scene)
            .output()
            .unwrap();
        assert!(o.status.success(), "the partial solution renders: {}", String::from_utf8_lossy(&o.stderr));
        assert_eq!(names(&dir), ["full.illumrad", "partial.illumrad", "partial.png"], "no temporary file");
        saved = true;
        break;
    }
    assert!(saved, "no signal landed after the form factors (the whole run took {total:?})");
}
