//! The logic of `illum gl-libdir` and `illum gl-run`: find illum-gl's shared library, lay out
//! its GL, GLU and GLUT names in a folder, compile a C program against it and run it to get its
//! frame.
//!
//! It lives in the CLI, not in illum-gl, so that libGL carries no compiler driver. illum-gl's
//! own tests (`crates/gl/tests`), which compile and run C programs against the library, include
//! this file as a module of theirs (`#[path]`): one copy of the logic for both.

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::SystemTime;
use std::{fs, io};

/// The file cargo builds for the C ABI.
pub const LIBRARY_FILE: &str = "libillum_gl.so";

/// The names the library is installed under: Mesa's and freeglut's (Debian 12's freeglut is
/// `libglut.so.3.12`), GLVND's `libOpenGL.so.0`, EGL's and OSMesa's, and the unversioned names
/// a linker looks for. (The glvnd vendor names, `libGLX_illum.so.0` and `libEGL_illum.so.0`,
/// live in a folder of their own: see scripts/install-illum-gl.sh.)
pub const LIBRARY_NAMES: [&str; 12] = [
    "libGL.so.1",
    "libGL.so",
    "libOpenGL.so.0",
    "libEGL.so.1",
    "libEGL.so",
    "libOSMesa.so.8",
    "libOSMesa.so",
    "libGLU.so.1",
    "libGLU.so",
    "libglut.so.3",
    "libglut.so.3.12",
    "libglut.so",
];

/// The folder beside the library that holds its names.
const LINK_DIR: &str = "illum-gl-lib";

/// The subfolder of the library folder for libglvnd: the vendor names `libGLX_illum.so.0` and
/// `libEGL_illum.so.0`, and the EGL vendor file `illum.json` (kept apart, so that putting it on
/// LD_LIBRARY_PATH does not replace the system's libGL.so.1 and libEGL.so.1).
pub const GLVND_DIR: &str = "glvnd";
/// libglvnd's vendor names of the library.
pub const GLVND_NAMES: [&str; 2] = ["libGLX_illum.so.0", "libEGL_illum.so.0"];

/// What can go wrong in `gl-libdir` and `gl-run`.
#[derive(Debug, thiserror::Error)]
pub enum ToolError {
    /// No built `libillum_gl.so` was found.
    #[error("cannot find {LIBRARY_FILE} (looked in {looked}); build it with `cargo build -p illum-gl`")]
    LibraryNotFound {
        /// The folders searched, comma-separated.
        looked: String,
    },
    /// `ILLUM_GL_LIBDIR` names a folder without libGL.so.1.
    #[error("ILLUM_GL_LIBDIR={}: no libGL.so.1 there", .path.display())]
    BadLibDir {
        /// The folder.
        path: PathBuf,
    },
    /// The folder of library names could not be made.
    #[error("cannot make the library folder {}", .path.display())]
    LinkDir {
        /// The folder.
        path: PathBuf,
        /// The file system's error.
        #[source]
        source: io::Error,
    },
    /// The program to run does not exist.
    #[error("{}: no such file", .path.display())]
    NoProgram {
        /// The path given.
        path: PathBuf,
    },
    /// The C compiler could not be started.
    #[error("cannot run the C compiler `{cc}` (set CC to choose another)")]
    Compiler {
        /// The compiler command.
        cc: String,
        /// The error starting it.
        #[source]
        source: io::Error,
    },
    /// The program did not compile.
    #[error("compiling {} failed ({status}):\n{stderr}", .path.display())]
    CompileFailed {
        /// The source file.
        path: PathBuf,
        /// The compiler's exit status.
        status: ExitStatus,
        /// What the compiler printed.
        stderr: String,
    },
    /// A scratch folder or file could not be made or moved.
    #[error("cannot write {}", .path.display())]
    Scratch {
        /// The path.
        path: PathBuf,
        /// The file system's error.
        #[source]
        source: io::Error,
    },
    /// The program could not be started.
    #[error("cannot run {}", .path.display())]
    Run {
        /// The program.
        path: PathBuf,
        /// The error starting it.
        #[source]
        source: io::Error,
    },
    /// The program failed.
    #[error("{} exited with {status}{}", .path.display(), if .stderr.is_empty() { String::new() } else { format!(":\n{}", .stderr) })]
    ProgramFailed {
        /// The program.
        path: PathBuf,
        /// Its exit status.
        status: ExitStatus,
        /// The end of what it printed on stderr (when captured).
        stderr: String,
    },
    /// The program exited successfully without drawing a frame to write.
    #[error("{} finished without writing a frame (does it call glutMainLoop?)", .path.display())]
    NoFrame {
        /// The program.
        path: PathBuf,
    },
}

/// The options of `illum gl-run PROGRAM -o OUTPUT [--size WxH] [--frame N] [-- CC_ARGS...]`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct GlRun {
    /// A C source file (`.c`), compiled first, or a program already built.
    pub program: PathBuf,
    /// The PNG to write.
    pub output: PathBuf,
    /// The window size to force (`ILLUM_SIZE`), instead of the program's own.
    pub size: Option<(u32, u32)>,
    /// The frame to write (`ILLUM_FRAME`, 1-based; default 1).
    pub frame: Option<u32>,
    /// Extra compiler arguments, e.g. `-DLEVEL=4`.
    pub cc_args: Vec<String>,
    /// Arguments for the program itself.
    pub program_args: Vec<String>,
    /// Let the program print to this process's stdout and stderr as it runs instead of capturing
    /// them (what `illum gl-run` does: a program may print without end, and nothing of it is
    /// held in memory).
    pub inherit_stdio: bool,
}

/// What `gl_run` did.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GlRunOutcome {
    /// The PNG written.
    pub output: PathBuf,
    /// Whether the program was compiled from source.
    pub compiled: bool,
    /// The program's stdout (empty with `inherit_stdio`).
    pub stdout: String,
    /// The program's stderr (empty with `inherit_stdio`).
    pub stderr: String,
}

/// The folder holding libGL.so.1, libGLU.so.1 and libglut.so.3 (and the other [`LIBRARY_NAMES`]),
/// all symbolic links to the one `libillum_gl.so`: `ILLUM_GL_LIBDIR` if set, else a folder
/// `illum-gl-lib` made beside the newest `libillum_gl.so` found next to the running program
/// (or in its `deps/`) or in the cargo target folder this crate was built in. When that place
/// is read-only the library is copied to a folder in the system's temporary directory.
///
/// # Errors
/// No library found, or the folder cannot be made.
pub fn lib_dir() -> Result<PathBuf, ToolError> {
    if let Some(dir) = std::env::var_os("ILLUM_GL_LIBDIR").filter(|d| !d.is_empty()) {
        let dir = PathBuf::from(dir);
        return if dir.join("libGL.so.1").exists() { Ok(dir) } else { Err(ToolError::BadLibDir { path: dir }) };
    }
    let library = find_library()?;
    let folder = library.parent().map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    match link_names(&folder.join(LINK_DIR), Path::new("..").join(LIBRARY_FILE).as_path()) {
        Ok(dir) => Ok(dir),
        Err(_) => {
            // A read-only build folder: a private copy of the library with its names.
            let stamp = fs::metadata(&library)
                .and_then(|m| m.modified())
                .ok()
                .and_then(|t| t.duration_since(SystemTime::UNIX_EPOCH).ok())
                .map_or(0, |d| d.as_secs());
            let dir = std::env::temp_dir().join(format!("illum-gl-lib-{stamp}"));
            fs::create_dir_all(&dir).map_err(|source| ToolError::LinkDir { path: dir.clone(), source })?;
            let copy = dir.join(LIBRARY_FILE);
            if !copy.exists() {
                let temp = dir.join(format!(".{LIBRARY_FILE}.{}", std::process::id()));
                fs::copy(&library, &temp)
                    .and_then(|_| fs::rename(&temp, &copy))
                    .map_err(|source| ToolError::LinkDir { path: copy.clone(), source })?;
            }
            link_names(&dir, Path::new(LIBRARY_FILE))
        }
    }
}

/// The newest existing `libillum_gl.so` among the places a build puts it.
fn find_library() -> Result<PathBuf, ToolError> {
    let mut dirs: Vec<PathBuf> = Vec::new();
    if let Some(exe_dir) = std::env::current_exe().ok().and_then(|e| e.parent().map(Path::to_path_buf)) {
        dirs.push(exe_dir.join("deps"));
        if let Some(up) = exe_dir.parent() {
            dirs.push(up.to_path_buf());
        }
        dirs.push(exe_dir);
    }
    // OUT_DIR is <target>/<profile>/build/<package>-<hash>/out (the CLI's, or illum-gl's in its
    // tests): three levels up is the profile.
    if let Some(profile) = Path::new(env!("OUT_DIR")).ancestors().nth(3) {
        dirs.push(profile.join("deps"));
        dirs.push(profile.to_path_buf());
    }
    let newest = dirs
        .iter()
        .map(|d| d.join(LIBRARY_FILE))
        .filter_map(|p| fs::metadata(&p).and_then(|m| m.modified()).ok().map(|t| (t, p)))
        .max_by_key(|(t, _)| *t);
    match newest {
        Some((_, path)) => Ok(path),
        None => Err(ToolError::LibraryNotFound {
            looked: dirs.iter().map(|d| d.display().to_string()).collect::<Vec<_>>().join(", "),
        }),
    }
}

/// Makes `dir` hold every name of [`LIBRARY_NAMES`] as a symbolic link to `target`; links that
/// are already right are kept, others replaced atomically (concurrent callers agree).
fn link_names(dir: &Path, target: &Path) -> Result<PathBuf, ToolError> {
    let err = |source| ToolError::LinkDir { path: dir.to_path_buf(), source };
    fs::create_dir_all(dir).map_err(err)?;
    for name in LIBRARY_NAMES {
        link_atomically(dir, name, target).map_err(err)?;
    }
    // The glvnd folder: the same file under the vendor names, one level further down.
    let glvnd = dir.join(GLVND_DIR);
    let up = Path::new("..").join(target);
    let target_up = if target.is_absolute() { target.to_path_buf() } else { up };
    fs::create_dir_all(&glvnd).map_err(err)?;
    for name in GLVND_NAMES {
        link_atomically(&glvnd, name, &target_up).map_err(err)?;
    }
    let absolute = glvnd.canonicalize().unwrap_or_else(|_| glvnd.clone()).join(GLVND_NAMES[1]);
    let json = format!(
        "{{\n    \"file_format_version\": \"1.0.0\",\n    \"ICD\": {{ \"library_path\": \"{}\" }}\n}}\n",
        absolute.display()
    );
    let path = glvnd.join("illum.json");
    if fs::read_to_string(&path).ok().as_deref() != Some(json.as_str()) {
        let temp = glvnd.join(format!(".illum.json.{}.{}", std::process::id(), next_serial()));
        fs::write(&temp, json).and_then(|()| fs::rename(&temp, &path)).map_err(err)?;
    }
    Ok(dir.to_path_buf())
}

/// Makes `dir/name` a symbolic link to `target`, replacing another atomically (concurrent
/// callers agree); a link already right is kept.
fn link_atomically(dir: &Path, name: &str, target: &Path) -> io::Result<()> {
    let link = dir.join(name);
    if fs::read_link(&link).is_ok_and(|t| t == target) {
        return Ok(());
    }
    let temp = dir.join(format!(".{name}.{}.{}", std::process::id(), next_serial()));
    std::os::unix::fs::symlink(target, &temp)?;
    fs::rename(&temp, &link).inspect_err(|_| {
        // Best effort: the temporary link is useless once the rename failed.
        let _ = fs::remove_file(&temp);
    })
}

fn next_serial() -> u64 {
    static SERIAL: AtomicU64 = AtomicU64::new(0);
    SERIAL.fetch_add(1, Ordering::Relaxed)
}

/// Compiles the C program `source` to `binary` against the libraries in `lib_dir` (which the
/// binary also finds at run time through its RPATH) with the system headers:
/// `$CC [cc_args] source -o binary -L lib_dir -Wl,-rpath,lib_dir -lglut -lGLU -lGL -lm`
/// (`CC` defaults to `cc`).
///
/// # Errors
/// The compiler cannot be started or fails.
pub fn compile(source: &Path, binary: &Path, lib_dir: &Path, cc_args: &[String]) -> Result<(), ToolError> {
    let cc = std::env::var("CC").ok().filter(|c| !c.is_empty()).unwrap_or_else(|| "cc".to_owned());
    let mut rpath = OsString::from("-Wl,-rpath,");
    rpath.push(lib_dir);
    let out = Command::new(&cc)
        .args(cc_args)
        .arg(source)
        .arg("-o")
        .arg(binary)
        .arg("-L")
        .arg(lib_dir)
        .arg(rpath)
        .args(["-lglut", "-lGLU", "-lGL", "-lm"])
        .output()
        .map_err(|source| ToolError::Compiler { cc: cc.clone(), source })?;
    if !out.status.success() {
        return Err(ToolError::CompileFailed {
            path: source.to_path_buf(),
            status: out.status,
            stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        });
    }
    Ok(())
}

/// `illum gl-run`: compiles `opts.program` if it is a `.c` file, runs it with illum's libraries
/// on `LD_LIBRARY_PATH` and writes its frame to `opts.output` (through a temporary file beside
/// it, so that a failed run leaves an existing file alone).
///
/// # Errors
/// Compilation or the run fails, or the program wrote no frame.
pub fn gl_run(opts: &GlRun) -> Result<GlRunOutcome, ToolError> {
    if !opts.program.exists() {
        return Err(ToolError::NoProgram { path: opts.program.clone() });
    }
    let libs = lib_dir()?;
    let scratch = std::env::temp_dir().join(format!("illum-gl-run-{}-{}", std::process::id(), next_serial()));
    fs::create_dir_all(&scratch).map_err(|source| ToolError::Scratch { path: scratch.clone(), source })?;
    let result = run_in(opts, &libs, &scratch);
    // Best effort: a leftover scratch folder in the temporary directory does no harm.
    let _ = fs::remove_dir_all(&scratch);
    result
}

fn run_in(opts: &GlRun, libs: &Path, scratch: &Path) -> Result<GlRunOutcome, ToolError> {
    let compiled = opts.program.extension().is_some_and(|e| e == "c");
    let binary = if compiled {
        let b = scratch.join("program");
        compile(&opts.program, &b, libs, &opts.cc_args)?;
        b
    } else {
        opts.program.clone()
    };
    let out_dir = match opts.output.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let file_name = opts.output.file_name().map_or_else(|| "frame.png".into(), |n| n.to_string_lossy().into_owned());
    let temp = out_dir.join(format!(".{file_name}.illum-gl-{}-{}.png", std::process::id(), next_serial()));
    let mut ld_path = OsString::from(libs);
    if let Some(old) = std::env::var_os("LD_LIBRARY_PATH").filter(|p| !p.is_empty()) {
        ld_path.push(":");
        ld_path.push(old);
    }
    let mut cmd = Command::new(if binary.is_absolute() || binary.components().count() > 1 {
        binary.clone()
    } else {
        Path::new(".").join(&binary)
    });
    cmd.args(&opts.program_args).env("LD_LIBRARY_PATH", ld_path).env("ILLUM_OUTPUT", &temp).env_remove("ILLUM_SIZE");
    if let Some((w, h)) = opts.size {
        cmd.env("ILLUM_SIZE", format!("{w}x{h}"));
    }
    match opts.frame {
        Some(n) => cmd.env("ILLUM_FRAME", n.to_string()),
        None => cmd.env_remove("ILLUM_FRAME"),
    };
    let (status, stdout, stderr) = if opts.inherit_stdio {
        let status =
            cmd.stdin(Stdio::null()).status().map_err(|source| ToolError::Run { path: binary.clone(), source })?;
        (status, String::new(), String::new())
    } else {
        let out =
            cmd.stdin(Stdio::null()).output().map_err(|source| ToolError::Run { path: binary.clone(), source })?;
        (
            out.status,
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    if !status.success() {
        // Best effort: a failed run may have left its temporary frame.
        let _ = fs::remove_file(&temp);
        let tail: String =
            stderr.lines().rev().take(20).collect::<Vec<_>>().into_iter().rev().collect::<Vec<_>>().join("\n");
        return Err(ToolError::ProgramFailed { path: opts.program.clone(), status, stderr: tail });
    }
    if !temp.exists() {
        return Err(ToolError::NoFrame { path: opts.program.clone() });
    }
    fs::rename(&temp, &opts.output).map_err(|source| ToolError::Scratch { path: opts.output.clone(), source })?;
    Ok(GlRunOutcome { output: opts.output.clone(), compiled, stdout, stderr })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_link_to_one_file_and_relinking_is_idempotent() {
        let dir = std::env::temp_dir().join(format!("illum-gl-tools-test-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).expect("a scratch folder");
        fs::write(dir.join(LIBRARY_FILE), b"not really a library").expect("writable");
        let links = link_names(&dir.join(LINK_DIR), &Path::new("..").join(LIBRARY_FILE)).expect("links");
        link_names(&links, &Path::new("..").join(LIBRARY_FILE)).expect("again");
        for name in LIBRARY_NAMES {
            assert_eq!(fs::read(links.join(name)).expect("resolves"), b"not really a library");
        }
        for name in GLVND_NAMES {
            assert_eq!(fs::read(links.join(GLVND_DIR).join(name)).expect("resolves"), b"not really a library");
        }
        let json = fs::read_to_string(links.join(GLVND_DIR).join("illum.json")).expect("written");
        assert!(json.contains("\"library_path\"") && json.contains("/glvnd/libEGL_illum.so.0"), "{json}");
        assert_eq!(fs::read_dir(&links).expect("listable").count(), LIBRARY_NAMES.len() + 1, "the names and glvnd/");
        let _ = fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_missing_program_is_named() {
        let opts =
            GlRun { program: PathBuf::from("/nonexistent/x.c"), output: PathBuf::from("o.png"), ..GlRun::default() };
        let err = gl_run(&opts).expect_err("no such file");
        assert!(err.to_string().contains("/nonexistent/x.c"), "{err}");
    }
}
