//! Builds the shading lab's page into the `illum` binary, so that `illum lab` works after a plain
//! `cargo build` (docs/lab.md, "How it is built").
//!
//! Design. The lab is illum-lab compiled to `wasm32-unknown-unknown` (release, with WebAssembly
//! SIMD) plus static files: the page (crates/lab/web, whose illum_lab.js is the hand-written
//! JavaScript half of illum-lab's ABI, so no wasm-bindgen-cli is needed), the scenes and the
//! model it offers. This script compiles the wasm with a nested cargo and writes
//! `$OUT_DIR/lab_site.rs`, which `include_bytes!`s every file; `src/lab_site.rs` includes it.
//! - The nested cargo builds into its own target folder, `lab-wasm` beside the profile folders
//!   of the outer target folder (`target/lab-wasm`): no lock is shared with the outer cargo, and
//!   the dev, test and release builds of the CLI share one wasm build. It shares the outer
//!   cargo's jobserver (`CARGO_MAKEFLAGS`), so the two together use the cores `-j` allows.
//! - Its environment is the user's minus what belongs to the outer build: `RUSTFLAGS` and
//!   `CARGO_ENCODED_RUSTFLAGS` (the wasm gets its own flags), `CARGO_TARGET_DIR`, the outer
//!   build script's variables, the `CARGO_BUILD_*`/`CARGO_PROFILE_*`/`CARGO_TARGET_*` overrides
//!   and the rustc wrappers (`cargo clippy`'s would lint the wasm build). It keeps `RUSTC` and
//!   `RUSTUP_TOOLCHAIN` (the same compiler) and cargo's home, network and registry settings.
//! - Where the wasm32 target's standard library is not installed (`rustup target add
//!   wasm32-unknown-unknown`, which README.md's first command and scripts/install-lab.sh run),
//!   the build does not fail: it warns, and the binary's `illum lab` says how to get
//!   the lab instead of serving it. The script runs again once rustup's list of installed
//!   components changes. A failed wasm build otherwise fails the build: it is a bug.
//! - `rerun-if-changed` covers every input: the page, scenes and model, the workspace's manifest,
//!   lock and toolchain files, and every source file and manifest of the workspace crates the
//!   wasm was built from (read from the nested build's dep-info file).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

const WASM_TARGET: &str = "wasm32-unknown-unknown";

fn main() {
    let manifest = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    let workspace = manifest.join("../..").canonicalize().expect("the workspace root exists");
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    // (A path that does not exist would make cargo run this script on every build.)
    for input in ["crates/lab/web", "scenes", "assets/bunny/bunny.obj", "Cargo.toml", "Cargo.lock"] {
        if workspace.join(input).exists() {
            println!("cargo:rerun-if-changed={}", workspace.join(input).display());
        }
    }
    let site = match build_wasm(&workspace, &out) {
        Ok(wasm) => Ok(files(&workspace, wasm)),
        Err(Missing(why)) => {
            println!("cargo:warning=illum lab is not built into this binary: {why}");
            Err(why)
        }
    };
    std::fs::write(out.join("lab_site.rs"), source(&site)).expect("OUT_DIR is writable");
}

/// Why the wasm could not be built, in words for the user.
struct Missing(String);

/// Compiles illum-lab to wasm32 with a nested cargo; the wasm's copy in `out`.
fn build_wasm(workspace: &Path, out: &Path) -> Result<PathBuf, Missing> {
    let rustc = std::env::var_os("RUSTC").unwrap_or_else(|| "rustc".into());
    let sysroot = print(&rustc, &["--print", "sysroot"]).map_err(Missing)?;
    // rustup rewrites this file whenever it adds or removes a target or component.
    let components = Path::new(&sysroot).join("lib/rustlib/components");
    if components.is_file() {
        println!("cargo:rerun-if-changed={}", components.display());
    }
    let libdir = print(&rustc, &["--print", "target-libdir", "--target", WASM_TARGET]).map_err(Missing)?;
    let has_core = std::fs::read_dir(&libdir).into_iter().flatten().flatten().any(|e| {
        let name = e.file_name();
        let name = name.to_string_lossy();
        name.starts_with("libcore-") && name.ends_with(".rlib")
    });
    if !has_core {
        return Err(Missing(format!(
            "the {WASM_TARGET} target was not installed (no standard library in {libdir}): \
             add it with `rustup target add {WASM_TARGET}`, then build illum again"
        )));
    }

    let outer_target = out.ancestors().nth(4).expect("OUT_DIR is TARGET/PROFILE/build/PKG/out");
    let target_dir = outer_target.join("lab-wasm");
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.current_dir(workspace)
        .args(["rustc", "--manifest-path"])
        .arg(workspace.join("Cargo.toml"))
        .args(["-p", "illum-lab", "--lib", "--crate-type", "cdylib", "--release", "--locked", "--target", WASM_TARGET])
        .arg("--target-dir")
        .arg(&target_dir)
        // WebAssembly SIMD (every current browser has it) lets glam use 128-bit vectors: Phong
        // shading is about 1.3-1.6 times as fast (docs/performance.md). No debug information
        // (the name section stays, for the names in a trap's stack).
        .args(["--config", &format!("target.{WASM_TARGET}.rustflags = [\"-C\", \"target-feature=+simd128\"]")])
        .args(["--config", "profile.release.debug = false", "--config", "profile.release.strip = \"debuginfo\""])
        // Cargo's messages go to stderr; nothing may reach this script's stdout but its own
        // directives.
        .stdout(std::process::Stdio::null());
    for (key, _) in std::env::vars_os() {
        let key = key.to_string_lossy();
        if must_not_inherit(&key) {
            cmd.env_remove(&*key);
        }
    }
    let status = cmd.status().expect("cargo runs");
    assert!(
        status.success(),
        "the nested cargo build of illum-lab for {WASM_TARGET} failed ({status}); its errors are above"
    );

    let built = target_dir.join(WASM_TARGET).join("release");
    track_sources(workspace, &built.join("illum_lab.d"));
    let wasm = out.join("illum_lab.wasm");
    std::fs::copy(built.join("illum_lab.wasm"), &wasm).expect("the wasm was built");
    Ok(wasm)
}

/// Whether the nested cargo must not see the variable `key` (see the design comment).
fn must_not_inherit(key: &str) -> bool {
    const KEEP: [&str; 6] =
        ["CARGO_HOME", "CARGO_MAKEFLAGS", "CARGO_NET_", "CARGO_HTTP_", "CARGO_REGISTRIES_", "CARGO_TERM_"];
    const OUTER: [&str; 13] = [
        "RUSTFLAGS",
        "RUSTDOCFLAGS",
        "RUSTC_WRAPPER",
        "RUSTC_WORKSPACE_WRAPPER",
        "RUSTC_LINKER",
        "RUSTDOC",
        "TARGET",
        "HOST",
        "OUT_DIR",
        "OPT_LEVEL",
        "PROFILE",
        "DEBUG",
        "NUM_JOBS",
    ];
    if key.starts_with("CARGO") {
        return !KEEP.iter().any(|k| key == *k || (k.ends_with('_') && key.starts_with(k)));
    }
    key.starts_with("__CARGO") || key.starts_with("DEP_") || OUTER.contains(&key)
}

/// rustc's answer to `args`, trimmed.
fn print(rustc: &std::ffi::OsStr, args: &[&str]) -> Result<String, String> {
    let output = Command::new(rustc).args(args).output().map_err(|e| format!("cannot run {}: {e}", rustc.display()))?;
    if !output.status.success() {
        return Err(format!(
            "`{} {}` failed: {}",
            rustc.display(),
            args.join(" "),
            String::from_utf8_lossy(&output.stderr).trim()
        ));
    }
    Ok(String::from_utf8_lossy(&output.stdout).trim().to_owned())
}

/// `rerun-if-changed` for every workspace file in the nested build's dep-info, and the
/// manifest of each crate they belong to.
fn track_sources(workspace: &Path, dep_info: &Path) {
    let text = std::fs::read_to_string(dep_info).expect("cargo writes the dep-info file");
    let mut crates = std::collections::BTreeSet::new();
    for line in text.lines() {
        let Some((_, deps)) = line.split_once(": ") else { continue };
        // Make escapes a space in a path as `\ `.
        for dep in deps.replace("\\ ", "\0").split_whitespace() {
            let path = PathBuf::from(dep.replace('\0', " "));
            if let Ok(rel) = path.strip_prefix(workspace) {
                println!("cargo:rerun-if-changed={}", path.display());
                if let Some(krate) = rel.components().take(2).collect::<PathBuf>().to_str()
                    && krate.starts_with("crates/")
                {
                    crates.insert(krate.to_owned());
                }
            }
        }
    }
    for krate in crates {
        println!("cargo:rerun-if-changed={}", workspace.join(krate).join("Cargo.toml").display());
    }
}

/// The files the page serves, by the path it asks for, and where they are now.
fn files(workspace: &Path, wasm: PathBuf) -> Vec<(String, PathBuf)> {
    let mut files = vec![("illum_lab.wasm".to_owned(), wasm)];
    let mut add_dir = |dir: &str, prefix: &str, keep: &dyn Fn(&str) -> bool| {
        let mut names: Vec<String> = std::fs::read_dir(workspace.join(dir))
            .expect("the folder exists")
            .flatten()
            .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| !n.starts_with('.') && keep(n))
            .collect();
        names.sort();
        for name in names {
            files.push((format!("{prefix}{name}"), workspace.join(dir).join(&name)));
        }
    };
    add_dir("crates/lab/web", "", &|_| true);
    add_dir("scenes", "scenes/", &|n| [".toml", ".obj", ".mtl"].iter().any(|ext| n.ends_with(ext)));
    files.push(("assets/bunny/bunny.obj".to_owned(), workspace.join("assets/bunny/bunny.obj")));
    files
}

/// The Rust source of `lab_site.rs`.
fn source(site: &Result<Vec<(String, PathBuf)>, String>) -> String {
    let mut s = String::from("// Written by crates/cli/build.rs.\n");
    match site {
        Ok(files) => {
            s.push_str("pub const BUILT: Result<&[(&str, &[u8])], &str> = Ok(&[\n");
            for (name, path) in files {
                writeln!(s, "    ({name:?}, include_bytes!({:?})),", path.display().to_string()).unwrap();
            }
            s.push_str("]);\n");
        }
        Err(why) => writeln!(s, "pub const BUILT: Result<&[(&str, &[u8])], &str> = Err({why:?});").unwrap(),
    }
    s
}
