//! The shading lab's page as built into the binary by build.rs: the wasm, the page's files, the
//! scenes and the model it offers, by the path the page asks for.

use std::path::Path;

use anyhow::{Context, Result, anyhow};

// `BUILT`: the files, or why the build could not make them.
include!(concat!(env!("OUT_DIR"), "/lab_site.rs"));

/// The built-in files, by path (`index.html`, `illum_lab.wasm`, `scenes/…`).
///
/// # Errors
/// This binary was built without the lab: the message says why and how to get it.
pub fn built_in() -> Result<&'static [(&'static str, &'static [u8])]> {
    BUILT.map_err(|why| {
        anyhow!("this illum was built without the lab: {why} (or serve a folder of built lab files with `illum lab --root DIR`)")
    })
}

/// Writes the built-in files into `dir` (made if missing), each atomically; their count and bytes.
///
/// # Errors
/// No built-in lab, or a file cannot be written.
pub fn save(dir: &Path) -> Result<(usize, usize)> {
    let files = built_in()?;
    let mut bytes = 0;
    for (name, data) in files {
        let path = dir.join(name);
        let parent = path.parent().unwrap_or(dir);
        std::fs::create_dir_all(parent).with_context(|| format!("cannot make the folder {}", parent.display()))?;
        illum_imageio::write_file(&path, data)?;
        bytes += data.len();
    }
    Ok((files.len(), bytes))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_page_and_its_wasm_are_built_in_or_the_reason_is_stated() {
        match BUILT {
            Ok(files) => {
                let names: Vec<&str> = files.iter().map(|f| f.0).collect();
                for name in ["index.html", "lab.js", "worker.js", "illum_lab.js", "lab.css", "illum_lab.wasm"] {
                    assert!(names.contains(&name), "{name} is missing from {names:?}");
                }
                for preset in ["scenes/01_lecture_sphere.toml", "scenes/15_cornell_box.obj", "assets/bunny/bunny.obj"] {
                    assert!(names.contains(&preset), "{preset} is missing from {names:?}");
                }
                let wasm = files.iter().find(|f| f.0 == "illum_lab.wasm").unwrap().1;
                assert_eq!(&wasm[..4], b"\0asm");
                let lab_js = files.iter().find(|f| f.0 == "lab.js").unwrap().1;
                assert_eq!(lab_js, std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/../lab/web/lab.js")).unwrap());
            }
            Err(why) => {
                let message = built_in().unwrap_err().to_string();
                assert!(
                    message.contains(why) && message.contains("rustup target add wasm32-unknown-unknown"),
                    "{message}"
                );
            }
        }
    }
}
