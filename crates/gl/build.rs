//! Gives the cdylib the SONAME libGL.so.1, so that a program linked against any of the names
//! it is installed under (libGL, libGLU, libglut) records a need for the one file.

fn main() {
    println!("cargo::rustc-cdylib-link-arg=-Wl,-soname,libGL.so.1");
    println!("cargo::rerun-if-changed=build.rs");
}
