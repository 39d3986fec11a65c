//! Outputs: every command checks that its output files can be written before it does any work,
//! and writes them atomically, so that a failed write (a full disk) leaves an existing file as it
//! was and no temporary file beside it.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs `illum -q` with `args`.
fn illum(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_illum")).arg("-q").args(args).output().expect("the illum binary runs")
}

/// A fresh directory for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("outputs-{name}"));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).expect("the target's temporary directory is writable");
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().expect("scratch paths are UTF-8")
}

/// The names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> =
        fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}

/// A floor under an emitting square: the smallest scene radiosity solves.
const LAMP: &str = "[camera]\neye = [0, 3, 3]\ntarget = [0, 0, 0]\n[material.floor]\nk_d = 0.5\n\
                    [material.lamp]\nk_d = 0\nemission = 1\n[[object]]\nshape = \"plane\"\nmaterial = \"floor\"\n\
                    [[object]]\nshape = \"plane\"\nmaterial = \"lamp\"\ntranslate = [0, 1, 0]\n\
                    rotate = { axis = [1, 0, 0], angle = 180 }\n";

#[test]
fn issue_28_every_command_checks_its_output_before_any_work() {
    let dir = scratch("checked-first");
    let taken = dir.join("taken.png");
    fs::create_dir(&taken).unwrap();
    let taken_part = dir.join("taken.illumpart");
    fs::create_dir(&taken_part).unwrap();
    let (missing_dir, d) = ("/nonexistent/x", "the directory /nonexistent does not exist");
    let is_dir = "is a directory, not a file";
    // The scene (or program, or part) does not exist either: the output is named first, so it
    // was checked before anything was loaded, meshed, compiled or rendered.
    let cases: Vec<(Vec<String>, String)> = vec![
        (vec!["render".into(), "missing.toml".into(), "-o".into(), format!("{missing_dir}.png")], d.into()),
        (vec!["render".into(), "missing.toml".into(), "-o".into(), s(&taken).into()], is_dir.into()),
        (vec!["sheet".into(), "missing.toml".into(), "-o".into(), s(&taken).into()], is_dir.into()),
        (vec!["stats".into(), "missing.toml".into(), "-o".into(), format!("{missing_dir}.exr")], d.into()),
        (vec!["radiosity".into(), "missing.toml".into(), "-o".into(), format!("{missing_dir}.rad")], d.into()),
        (vec!["radiosity".into(), "missing.toml".into(), "-o".into(), ".".into()], format!(".: {is_dir}")),
        (vec!["merge".into(), "missing.illumpart".into(), "-o".into(), s(&taken).into()], is_dir.into()),
        (vec!["merge".into(), "missing.illumpart".into(), "-o".into(), s(&taken_part).into()], is_dir.into()),
        (vec!["gl-run".into(), "missing.c".into(), "-o".into(), format!("{missing_dir}.png")], d.into()),
        (
            vec![
                "render".into(),
                "missing.toml".into(),
                "--shading".into(),
                "path".into(),
                "-o".into(),
                s(&dir.join("ok.png")).into(),
                "--checkpoint".into(),
                format!("{missing_dir}.illumpart"),
            ],
            d.into(),
        ),
        (
            vec![
                "render".into(),
                "missing.toml".into(),
                "--shading".into(),
                "path".into(),
                "-o".into(),
                s(&dir.join("ok.png")).into(),
                "--preview".into(),
                s(&taken).into(),
            ],
            is_dir.into(),
        ),
    ];
    for (args, needle) in cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = illum(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.starts_with("error: ") && err.contains(&needle), "{args:?}: `{needle}` not in: {err}");
        assert!(!err.contains("missing."), "{args:?}: the input was read before the output was checked: {err}");
    }
    assert_eq!(names(&dir), ["taken.illumpart", "taken.png"], "nothing written, no probe file left");
}

/// Runs `script` under `sh` in a mount namespace of its own (`unshare`), where it may mount a
/// small tmpfs that disappears with it; returns its output.
fn in_mount_namespace(script: &str) -> Output {
    let unshare = |flags: &str| Command::new("unshare").arg(flags).args(["sh", "-c", script]).output();
    // As root a mount namespace alone is enough; elsewhere a user namespace makes us root in it.
    let o = unshare("-m").expect("unshare (util-linux) runs");
    if o.status.success() { o } else { unshare("-Urm").expect("unshare (util-linux) runs") }
}

#[test]
fn issue_28_radiosity_output_is_atomic() {
    // On a full disk (a 1 MiB tmpfs) the new solution does not fit: the write fails, naming the
    // file and the reason, and the old solution stays whole, with no temporary file beside it.
    // Before the fix the target was opened with O_TRUNC and became a prefix of the new one.
    let dir = scratch("radiosity-atomic");
    let scene = dir.join("lamp.toml");
    fs::write(&scene, LAMP).unwrap();
    let old = dir.join("old.illumrad");
    let o = illum(&["radiosity", s(&scene), "--elements", "200", "-o", s(&old)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let disk = dir.join("disk");
    fs::create_dir(&disk).unwrap();
    let script = format!(
        "set -e; mount -t tmpfs -o size=1m tmpfs '{disk}'; cp '{old}' '{disk}/old.illumrad'; \
         dd if=/dev/zero of='{disk}/fill' bs=4096 2>/dev/null || true; truncate -s -16K '{disk}/fill'; \
         set +e; '{illum}' -q radiosity '{scene}' --elements 4000 -o '{disk}/old.illumrad'; echo \"status $?\"; \
         cmp '{old}' '{disk}/old.illumrad' && echo unchanged; ls -A '{disk}'",
        disk = s(&disk),
        old = s(&old),
        illum = env!("CARGO_BIN_EXE_illum"),
        scene = s(&scene),
    );
    let o = in_mount_namespace(&script);
    let (out, err) = (String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    assert!(out.contains("status 2\n"), "stdout: {out}\nstderr: {err}");
    assert!(err.contains(&format!("error: cannot write {}/old.illumrad: No space left on device", s(&disk))), "{err}");
    assert!(out.contains("unchanged\nfill\nold.illumrad\n"), "the old solution and no temporary file: {out}");
}

/// Issue 28, item 19: an EXR that does not fit names the file and the cause once (it repeated
/// the cause), and leaves nothing behind.
#[test]
fn issue_28_a_failed_exr_write_says_its_cause_once() {
    let dir = scratch("exr-full");
    let disk = dir.join("disk");
    fs::create_dir(&disk).unwrap();
    let sphere = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/01_lecture_sphere.toml");
    let script = format!(
        "set -e; mount -t tmpfs -o size=64k tmpfs '{disk}'; set +e; \
         '{illum}' -q render '{sphere}' --size 256x256 -o '{disk}/x.exr'; echo \"status $?\"; ls -A '{disk}'",
        disk = s(&disk),
        illum = env!("CARGO_BIN_EXE_illum"),
    );
    let o = in_mount_namespace(&script);
    let (out, err) = (String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    assert_eq!(out, "status 2\n", "no file is left: {out}\nstderr: {err}");
    assert_eq!(
        err.trim_end(),
        format!("error: cannot write {}/x.exr: No space left on device (os error 28)", s(&disk)),
        "the cause once"
    );
}
