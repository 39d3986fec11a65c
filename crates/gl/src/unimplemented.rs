//! Warnings for what illum-gl accepts but does not implement yet (docs/conformance.md, "What is
//! not implemented"): blending, fog, the alpha, stencil and scissor tests, polygon
//! offset, stipple, smooth primitives, bitmaps and pixel drawing, accumulation. A program that
//! uses one links and runs, and its calls set GL's state, but the image is drawn without the
//! feature; so the first use of each feature in a process says so on stderr, naming it, rather
//! than drawing something else in silence. `ILLUM_GL_QUIET=1` silences these warnings.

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

/// The feature a capability belongs to, for those glEnable records without drawing them.
#[must_use]
pub fn feature_of(cap: crate::Capability) -> Option<&'static str> {
    use crate::Capability as C;
    Some(match cap {
        C::Blend => "blending",
        C::Fog => "fog",
        C::LineSmooth | C::PointSmooth | C::PolygonSmooth => "antialiased points, lines and polygons",
        C::PolygonOffsetFill | C::PolygonOffsetLine | C::PolygonOffsetPoint => "polygon offset",
        C::ScissorTest => "the scissor test",
        C::StencilTest => "the stencil test",
        C::AlphaTest => "the alpha test",
        C::LineStipple | C::PolygonStipple => "line and polygon stipple",
        C::AutoNormal => "evaluators (GL_AUTO_NORMAL)",
        C::ColorLogicOp => "logic operations",
        _ => return None,
    })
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
        assert_eq!(feature_of(crate::Capability::Fog), Some("fog"));
        assert_eq!(feature_of(crate::Capability::Texture2D), None, "texturing is implemented");
        assert_eq!(feature_of(crate::Capability::Lighting), None);
        assert_eq!(feature_of(crate::Capability::Dither), None, "no dithering is right for 8 bits");
    }
}
