//! A Wavefront MTL reader and the mapping of its illumination models (`illum 0`–`10`) onto
//! illum's [`Material`] (docs/obj-mtl.md has the table and the reasons).

use std::collections::HashMap;

use illum_core::Color;
use illum_lighting::Material;

use crate::error::{Location, SceneError, Warning};
use crate::load::MAX_SHININESS;
use crate::obj::{logical_lines, number, split_statement};

/// One `newmtl` block, mapped onto a [`Material`].
#[derive(Clone, Debug, PartialEq)]
pub struct MtlMaterial {
    /// The name after `newmtl` (may be empty, as Blender writes for an unnamed material).
    pub name: String,
    /// The mapped material.
    pub material: Material,
    /// The line of its `newmtl`.
    pub line: u32,
    /// What the mapping changed (clamped values, `Ka` read as emission), for the caller to report
    /// if it uses the material: an MTL library often holds many materials a model never uses.
    pub notes: Vec<Warning>,
}

/// The statements of one `newmtl` block as written.
#[derive(Clone, Debug, Default)]
struct Raw {
    ka: Option<Color>,
    kd: Option<Color>,
    ks: Option<Color>,
    ke: Option<Color>,
    tf: Option<Color>,
    ns: Option<f32>,
    ni: Option<f32>,
    d: Option<f32>,
    tr: Option<f32>,
    illum: Option<u32>,
    /// Lines of the colour statements, for warnings.
    ka_line: u32,
}

/// Parses MTL `text` (named `file` in messages).
///
/// # Errors
/// A [`SceneError`] naming the file and line of a malformed statement (a bad number, a negative
/// colour, an `illum` outside 0–10).
pub fn parse_mtl(text: &str, file: &str, warnings: &mut Vec<Warning>) -> Result<Vec<MtlMaterial>, SceneError> {
    let at = |line: u32| Location::line(file, line);
    let syntax = |line: u32, message: String| SceneError::Syntax { at: at(line), message };
    let mut out: Vec<(String, u32, Raw)> = Vec::new();
    let mut textures: Option<(u32, Vec<String>)> = None;
    let mut ignored: HashMap<String, (u32, u32)> = HashMap::new();
    for (line, content) in logical_lines(text) {
        let Some((keyword, rest)) = split_statement(&content) else { continue };
        let key = keyword.to_ascii_lowercase();
        if key == "newmtl" {
            out.push((rest.to_owned(), line, Raw { ka_line: line, ..Raw::default() }));
            continue;
        }
        let is_texture = key.starts_with("map_") || matches!(key.as_str(), "bump" | "disp" | "decal" | "refl" | "norm");
        if is_texture {
            let t = textures.get_or_insert((line, Vec::new()));
            if !t.1.contains(&keyword.to_owned()) {
                t.1.push(keyword.to_owned());
            }
            continue;
        }
        let known =
            matches!(key.as_str(), "ka" | "kd" | "ks" | "ke" | "tf" | "kt" | "ns" | "ni" | "d" | "tr" | "illum");
        if !known {
            ignored.entry(keyword.to_owned()).or_insert((line, 0)).1 += 1;
            continue;
        }
        let Some((_, _, raw)) = out.last_mut() else {
            warnings.push(Warning { at: at(line), message: format!("`{keyword}` before any `newmtl` ignored") });
            continue;
        };
        let scalar = |rest: &str| -> Result<f32, SceneError> {
            let tokens: Vec<&str> =
                rest.split_whitespace().filter(|t| !t.starts_with('-') || t.parse::<f32>().is_ok()).collect();
            match tokens.as_slice() {
                [t] => number(t, || at(line)),
                _ => Err(syntax(line, format!("`{keyword}` needs one number, got `{rest}`"))),
            }
        };
        match key.as_str() {
            "ka" | "kd" | "ks" | "ke" | "tf" | "kt" => {
                let first = rest.split_whitespace().next().unwrap_or("");
                if first == "spectral" || first == "xyz" {
                    warnings.push(Warning {
                        at: at(line),
                        message: format!("`{keyword} {first}` is not supported; the statement is ignored"),
                    });
                    continue;
                }
                let n: Vec<f32> = rest.split_whitespace().map(|t| number(t, || at(line))).collect::<Result<_, _>>()?;
                let c = match n.as_slice() {
                    [g] => Color::splat(*g),
                    [r, g, b] => Color::new(*r, *g, *b),
                    _ => {
                        return Err(syntax(line, format!("`{keyword}` needs r g b (or one grey value), got `{rest}`")));
                    }
                };
                if c.r < 0.0 || c.g < 0.0 || c.b < 0.0 {
                    return Err(syntax(line, format!("`{keyword}` must not be negative, got `{rest}`")));
                }
                match key.as_str() {
                    "ka" => {
                        raw.ka = Some(c);
                        raw.ka_line = line;
                    }
                    "kd" => raw.kd = Some(c),
                    "ks" => raw.ks = Some(c),
                    "ke" => raw.ke = Some(c),
                    // `Kt` is what some exporters write for the transmission filter.
                    _ => raw.tf = Some(c),
                }
            }
            "ns" => {
                let ns = scalar(rest)?;
                if ns < 0.0 {
                    return Err(syntax(line, format!("`Ns` must not be negative, got {ns}")));
                }
                raw.ns = Some(ns);
            }
            "ni" => {
                let ni = scalar(rest)?;
                if ni <= 0.0 {
                    return Err(syntax(line, format!("`Ni` (index of refraction) must be positive, got {ni}")));
                }
                raw.ni = Some(ni);
            }
            "d" => raw.d = Some(scalar(rest)?),
            "tr" => raw.tr = Some(scalar(rest)?),
            _ => {
                let illum = rest.parse::<u32>().ok().filter(|i| *i <= 10);
                raw.illum =
                    Some(illum.ok_or_else(|| {
                        syntax(line, format!("`illum` must be an integer from 0 to 10, got `{rest}`"))
                    })?);
            }
        }
    }
    if let Some((line, keys)) = textures {
        warnings.push(Warning {
            at: at(line),
            message: format!("texture maps are not supported; ignored: {}", keys.join(", ")),
        });
    }
    let mut ignored: Vec<_> = ignored.into_iter().collect();
    ignored.sort_by_key(|(_, (line, _))| *line);
    for (keyword, (line, count)) in ignored {
        let times = if count > 1 { format!(" ({count} statements)") } else { String::new() };
        warnings.push(Warning { at: at(line), message: format!("unsupported statement `{keyword}` ignored{times}") });
    }
    Ok(out
        .into_iter()
        .map(|(name, line, raw)| {
            let mut notes = Vec::new();
            let material = to_material(&raw, &name, file, line, &mut notes);
            MtlMaterial { name, material, line, notes }
        })
        .collect())
}

/// Maps one MTL block onto a [`Material`] (docs/obj-mtl.md).
fn to_material(raw: &Raw, name: &str, file: &str, line: u32, warnings: &mut Vec<Warning>) -> Material {
    let mut notes: Vec<(u32, String)> = Vec::new();
    let clamp01 = |c: Color, what: &str, notes: &mut Vec<(u32, String)>| {
        let k = c.clamp01();
        if k != c {
            notes.push((line, format!("material `{name}`: {what} {:?} clamped to [0, 1]", c.to_array())));
        }
        k
    };
    let default = Material::default();
    let mut ka = raw.ka.unwrap_or(default.k_a);
    let mut emission = raw.ke.unwrap_or(Color::BLACK);
    // Embree's Cornell box (and tinyobjloader's copy) marks its lamp with `Ka 20 20 20`: an
    // ambient reflectance above 1 can only mean light given off, so read it as emission.
    if ka.max_component() > 1.0 && raw.ke.is_none() {
        notes.push((
            raw.ka_line,
            format!("material `{name}`: Ka {:?} is over 1; read as emission (Ke) with k_a = 0", ka.to_array()),
        ));
        emission = ka;
        ka = Color::BLACK;
    }
    let k_a = clamp01(ka, "Ka", &mut notes);
    let k_d = clamp01(raw.kd.unwrap_or(default.k_d), "Kd", &mut notes);
    let k_s = clamp01(raw.ks.unwrap_or(Color::BLACK), "Ks", &mut notes);
    let tf = clamp01(raw.tf.unwrap_or(Color::WHITE), "Tf", &mut notes);
    let mut warnings_local = Vec::new();
    let shininess = match raw.ns {
        Some(ns) if ns > MAX_SHININESS => {
            warnings_local.push(format!("material `{name}`: Ns {ns} clamped to {MAX_SHININESS}"));
            MAX_SHININESS
        }
        Some(ns) => ns,
        None => 0.0,
    };
    // `d` is the standard dissolve; `Tr` (= 1 − d) is an extension some exporters write with the
    // opposite meaning, so `d` wins when both are given.
    let alpha = match (raw.d, raw.tr) {
        (Some(d), Some(tr)) => {
            if (d - (1.0 - tr)).abs() > 1e-6 {
                warnings_local.push(format!("material `{name}`: both d {d} and Tr {tr} given; d wins"));
            }
            d
        }
        (Some(d), None) => d,
        (None, Some(tr)) => 1.0 - tr,
        (None, None) => 1.0,
    };
    let clamped_alpha = alpha.clamp(0.0, 1.0);
    if clamped_alpha != alpha {
        warnings_local.push(format!("material `{name}`: dissolve {alpha} clamped to [0, 1]"));
    }
    let alpha = clamped_alpha;
    let ior = raw.ni.map_or(1.0, |ni| {
        if ni > 10.0 {
            warnings_local.push(format!("material `{name}`: Ni {ni} clamped to 10"));
        }
        ni.clamp(1e-3, 10.0)
    });
    let illum = raw.illum.unwrap_or(2);
    if illum == 10 {
        warnings_local
            .push(format!("material `{name}`: illum 10 (shadow matte) is not supported; drawn as illum 1 (diffuse)"));
    }
    notes.extend(warnings_local.into_iter().map(|m| (line, m)));
    warnings.extend(notes.into_iter().map(|(line, message)| Warning { at: Location::line(file, line), message }));
    let lit = Material { k_a, k_d, k_s, shininess, emission, alpha, ..Material::default() };
    match illum {
        // Colour on, ambient off: the constant colour Kd, no lighting.
        0 => Material { k_a: Color::BLACK, k_d: Color::BLACK, k_s: Color::BLACK, emission: k_d, ..lit },
        // Lambert only.
        1 | 10 => Material { k_s: Color::BLACK, ..lit },
        2 => lit,
        // Reflection (ray traced or, for 8, a map that is not supported): mirror = Ks.
        3 | 8 => Material { mirror: k_s, ..lit },
        // Fake glass: straight-through transparency weighted by the dissolve, no refraction.
        4 | 9 => Material { mirror: k_s, transmittance: tf * (1.0 - alpha), ior: 1.0, ..lit },
        // Fresnel-weighted reflection.
        5 => Material { mirror: k_s, fresnel: true, ..lit },
        // Refraction by Ni; transmission (1 − Ks) Tf; 7 adds Fresnel.
        _ => {
            let one_minus_ks = Color::new(1.0 - k_s.r, 1.0 - k_s.g, 1.0 - k_s.b);
            Material { mirror: k_s, transmittance: one_minus_ks * tf, ior, fresnel: illum == 7, ..lit }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> (Vec<MtlMaterial>, Vec<String>) {
        let mut w = Vec::new();
        let m = parse_mtl(text, "m.mtl", &mut w).unwrap();
        w.extend(m.iter().flat_map(|m| m.notes.clone()));
        (m, w.iter().map(ToString::to_string).collect())
    }

    #[test]
    fn illum_2_maps_k_and_ns_directly() {
        let (m, w) = parse("newmtl a\nKa 0.1 0.2 0.3\nKd 0.5\nKs 0.4 0.4 0.4\nNs 32\nillum 2\n");
        assert!(w.is_empty(), "{w:?}");
        let a = &m[0].material;
        assert_eq!(a.k_a, Color::new(0.1, 0.2, 0.3));
        assert_eq!(a.k_d, Color::splat(0.5));
        assert_eq!(a.k_s, Color::splat(0.4));
        assert_eq!(a.shininess, 32.0);
        assert_eq!(a.mirror, Color::BLACK);
    }

    #[test]
    fn illum_0_is_the_unlit_diffuse_colour_and_1_has_no_highlight() {
        let (m, _) = parse("newmtl a\nKd 0.5 0.6 0.7\nKs 1 1 1\nillum 0\nnewmtl b\nKs 1 1 1\nillum 1\n");
        assert_eq!(m[0].material.emission, Color::new(0.5, 0.6, 0.7));
        assert_eq!(m[0].material.k_d, Color::BLACK);
        assert_eq!(m[0].material.k_s, Color::BLACK);
        assert_eq!(m[1].material.k_s, Color::BLACK);
    }

    #[test]
    fn glass_models_map_onto_mirror_transmittance_ior_and_fresnel() {
        let (m, _) = parse(
            "newmtl three\nKs 0.3\nillum 3\nnewmtl four\nKs 0.1\nd 0.25\nillum 4\nnewmtl five\nKs 0.2\nillum 5\n\
             newmtl six\nKs 0.25\nTf 1 0.5 1\nNi 1.5\nillum 6\nnewmtl seven\nKs 0.25\nNi 1.33\nillum 7\n",
        );
        assert_eq!(m[0].material.mirror, Color::splat(0.3));
        assert_eq!(m[1].material.transmittance, Color::splat(0.75));
        assert_eq!(m[1].material.ior, 1.0);
        assert!(m[2].material.fresnel && m[2].material.transmittance == Color::BLACK);
        assert_eq!(m[3].material.transmittance, Color::new(0.75, 0.375, 0.75));
        assert_eq!(m[3].material.ior, 1.5);
        assert!(!m[3].material.fresnel);
        assert!(m[4].material.fresnel);
        assert_eq!(m[4].material.transmittance, Color::splat(0.75));
    }

    #[test]
    fn ka_over_one_is_read_as_emission() {
        let (m, w) = parse("newmtl light\nKa 20 20 20\nKd 1 1 1\n");
        assert_eq!(m[0].material.emission, Color::splat(20.0));
        assert_eq!(m[0].material.k_a, Color::BLACK);
        assert!(w[0].starts_with("m.mtl:2: material `light`: Ka [20.0, 20.0, 20.0] is over 1"), "{w:?}");
    }

    #[test]
    fn d_wins_over_tr_and_textures_are_reported_once() {
        let (m, w) = parse("newmtl a\nTr 0.5\nd 0.8\nmap_Kd a b.png\nmap_Bump c.png\nbump x.png\n");
        assert_eq!(m[0].material.alpha, 0.8);
        assert!(
            w.iter().any(|w| w == "m.mtl:4: texture maps are not supported; ignored: map_Kd, map_Bump, bump"),
            "{w:?}"
        );
        assert!(w.iter().any(|w| w.contains("both d 0.8 and Tr 0.5 given; d wins")), "{w:?}");
        let (m, _) = parse("newmtl a\nTr 0.25\n");
        assert_eq!(m[0].material.alpha, 0.75);
    }

    #[test]
    fn malformed_statements_are_errors_with_lines() {
        for (text, want) in [
            ("newmtl a\nKd 1 2\n", "m.mtl:2: `Kd` needs r g b"),
            ("newmtl a\nKd -1 0 0\n", "m.mtl:2: `Kd` must not be negative"),
            ("newmtl a\n\nillum 11\n", "m.mtl:3: `illum` must be an integer from 0 to 10"),
            ("newmtl a\nNs x\n", "m.mtl:2: bad number `x`"),
            ("newmtl a\nNi 0\n", "m.mtl:2: `Ni` (index of refraction) must be positive"),
        ] {
            let err = parse_mtl(text, "m.mtl", &mut Vec::new()).unwrap_err().to_string();
            assert!(err.starts_with(want), "{err:?} vs {want:?}");
        }
    }
}
