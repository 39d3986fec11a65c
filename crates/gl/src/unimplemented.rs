//! Warnings for what illum-gl does not implement yet (docs/conformance.md, "What is not
//! implemented"): polygon offset, stipple, smooth primitives, bitmaps and pixel drawing,
//! accumulation, textured points and lines. A call that only sets state such a feature uses is
//! accepted and [`warn`]s; a call or capability that would draw with it records GL's error and
//! [`refuse`]s. Either way the first use of each feature in a process says so on stderr, naming
//! it, rather than drawing something else in silence. `ILLUM_GL_QUIET=1` silences these lines.

use std::collections::BTreeSet;
use std::sync::Mutex;

static WARNED: Mutex<BTreeSet<&'static str>> = Mutex::new(BTreeSet::new());

/// The warning for `feature`, used first by `call`.
#[must_use]
pub fn message(feature: &str, call: &str) -> String {
    format!(
        "illum-gl: {feature} is not implemented yet: {call} changes nothing in the image (docs/conformance.md, \
         \"What is not implemented\"; ILLUM_GL_QUIET=1 silences this)"
    )
}

/// Says once per process, on stderr, that `feature` (first used by `call`) is not implemented.
pub fn warn(feature: &'static str, call: &str) {
    let first = WARNED.lock().map(|mut w| w.insert(feature)).unwrap_or(false);
    if first && quiet_unset() {
        eprintln!("{}", message(feature, call));
    }
}

/// The warning for `feature`, which `call` refuses by recording `error`.
#[must_use]
pub fn refusal_message(feature: &str, call: &str, error: &str) -> String {
    format!(
        "illum-gl: {feature} is not implemented yet: {call} records {error} and does nothing (docs/conformance.md, \
         \"What is not implemented\"; ILLUM_GL_QUIET=1 silences this)"
    )
}

/// Says once per process, on stderr, that `feature` is not implemented and that `call`
/// records `error` for it instead (the caller records it).
pub fn refuse(feature: &'static str, call: &str, error: &str) {
    let first = WARNED.lock().map(|mut w| w.insert(feature)).unwrap_or(false);
    if first && quiet_unset() {
        eprintln!("{}", refusal_message(feature, call, error));
    }
}

fn quiet_unset() -> bool {
    std::env::var_os("ILLUM_GL_QUIET").is_none_or(|v| v.is_empty() || v == "0")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_warning_names_the_feature_the_call_and_where_to_read_more() {
        assert_eq!(
            message("fog", "glFogf"),
            "illum-gl: fog is not implemented yet: glFogf changes nothing in the image \
             (docs/conformance.md, \"What is not implemented\"; ILLUM_GL_QUIET=1 silences this)"
        );
        assert_eq!(
            refusal_message("GL_BITMAP texture image data", "glTexImage2D", "GL_INVALID_ENUM"),
            "illum-gl: GL_BITMAP texture image data is not implemented yet: glTexImage2D records GL_INVALID_ENUM and \
             does nothing (docs/conformance.md, \"What is not implemented\"; ILLUM_GL_QUIET=1 silences this)"
        );
    }
}
