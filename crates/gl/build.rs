//! Gives the cdylib the SONAME libGL.so.1, so that a program linked against any of the names
//! it is installed under (libGL, libGLU, libglut, libEGL, libOSMesa) records a need for the one
//! file, and binds the library's references to its own functions inside it.

fn main() {
    println!("cargo::rustc-cdylib-link-arg=-Wl,-soname,libGL.so.1");
    // The library's own references to its exported functions (glXGetProcAddress's answers,
    // GLUT's calls) bind inside it: loaded as a glvnd vendor beside the system's libGL, or
    // preloaded beside Mesa, it must never call another library's gl* by mistake.
    println!("cargo::rustc-cdylib-link-arg=-Wl,-Bsymbolic-functions");
    println!("cargo::rerun-if-changed=build.rs");
}
