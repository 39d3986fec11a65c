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

/// `illum radiosity` of the Cornell box with `elements`, on one thread, writing `out`, with a
/// line on stderr as each stage starts (`ILLUM_PROGRESS=lines`).
fn start_radiosity(out: &Path, elements: &str) -> Child {
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/15_cornell_box.toml");
    Command::new(env!("CARGO_BIN_EXE_illum"))
        .args(["radiosity", "--threads", "1", "--elements", elements, "-o"])
        .arg(out)
        .arg(scene)
        .env("ILLUM_PROGRESS", "lines")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the illum binary starts")
}

#[test]
fn sigint_during_a_radiosity_solve_writes_the_solution_so_far() {
    // The solver's stages: form factors (`element rows`; no solution exists yet), the sweeps,
    // then refinement (`refined element rows`). A SIGINT once refinement has started stops the
    // solve at its next step and writes the solution so far, with status 130.
    let dir = scratch("radiosity");
    let out = dir.join("partial.illumrad");
    fs::write(&out, b"precious").unwrap();
    let mut child = start_radiosity(&out, "20000");
    let mut stderr = std::io::BufReader::new(child.stderr.take().unwrap());
    let mut seen = String::new();
    loop {
        let mut line = String::new();
        let n = std::io::BufRead::read_line(&mut stderr, &mut line).unwrap();
        assert!(n > 0, "the solve ended before refinement started: {seen}");
        seen.push_str(&line);
        if line.starts_with("illum: refined element rows") {
            break;
        }
    }
    assert!(seen.starts_with("illum: element rows"), "{seen}");
    send(&child, "INT");
    // Refinement's form factors stop within a fraction of a second too (issue 28); the limit
    // allows for a loaded machine.
    let status = wait_at_most(&mut child, Duration::from_secs(10));
    let rest = std::io::read_to_string(stderr).unwrap();
    assert_eq!(status.code(), Some(130), "{status}, stderr: {seen}{rest}");
    assert!(rest.contains("wrote the solution so far"), "{rest}");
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
    assert_eq!(names(&dir), ["partial.illumrad", "partial.png"], "no temporary file");
}

#[test]
fn issue_28_radiosity_form_factors_stop_within_a_second_of_an_interrupt() {
    // The Cornell box at 20,000 elements on one thread: its form factors alone take tens of
    // seconds. SIGINT, SIGTERM and SIGHUP a second into them must end the process promptly,
    // with status 130, writing nothing (no solution exists yet) and leaving the output as it was.
    for signal in ["INT", "TERM", "HUP"] {
        let dir = scratch(&format!("radiosity-form-factors-{signal}"));
        let out = dir.join("solution.illumrad");
        fs::write(&out, b"precious").unwrap();
        let mut child = start_radiosity(&out, "20000");
        let mut stderr = std::io::BufReader::new(child.stderr.take().unwrap());
        let mut line = String::new();
        std::io::BufRead::read_line(&mut stderr, &mut line).unwrap();
        assert!(line.starts_with("illum: element rows"), "SIG{signal}: {line}");
        sleep(Duration::from_secs(1));
        assert!(child.try_wait().unwrap().is_none(), "SIG{signal}: the form factors ended within a second");
        let sent = Instant::now();
        send(&child, signal);
        let status = wait_at_most(&mut child, Duration::from_secs(20));
        let latency = sent.elapsed();
        let rest = std::io::read_to_string(stderr).unwrap();
        assert_eq!(status.code(), Some(130), "SIG{signal}: {status}, stderr: {line}{rest}");
        assert!(rest.contains("before a solution existed (computing form factors); nothing was written"), "{rest}");
        // A second, as the issue asks, with room for a loaded two-core machine: before the fix
        // the process went on for the whole stage (31.7 s on a level-6 sphere).
        assert!(latency < Duration::from_secs(3), "SIG{signal}: ended {latency:?} after the signal");
        assert_eq!(fs::read(&out).unwrap(), b"precious", "SIG{signal}");
        assert_eq!(names(&dir), ["solution.illumrad"], "SIG{signal}: no temporary file");
    }
}

#[test]
fn issue_28_a_stale_temporary_file_of_a_killed_writer_is_removed_by_the_next_render() {
    // A SIGKILL inside the write window leaves `.NAME.PID.N.tmp`; once its process is gone and
    // the file has not been written for illum_imageio::STALE_AFTER, the next write of the same
    // output removes it. A process id past the kernel's largest (pid_max ≤ 2²²) never runs.
    let dir = scratch("stale");
    let scene = dir.join("small.toml");
    fs::write(&scene, "[[object]]\nshape = \"cube\"\n[render]\nwidth = 16\nheight = 16\n").unwrap();
    let out = dir.join("out.png");
    let stale = dir.join(".out.png.4194305.0.tmp");
    fs::write(&stale, b"half a png").unwrap();
    let old = std::time::SystemTime::now() - illum_imageio::STALE_AFTER - Duration::from_secs(1);
    fs::File::options().write(true).open(&stale).unwrap().set_modified(old).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_illum")).arg("-q").arg("render").arg(&scene).arg("-o").arg(&out).output();
    let o = o.unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(names(&dir), ["out.png", "small.toml"]);
}
