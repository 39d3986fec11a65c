//! Texture coordinates per vertex (OpenGL 1.5 §2.10.4, §2.11.2): generation by glTexGen, then
//! each unit's texture matrix.
//!
//! - OBJECT_LINEAR: g = p · (x_o, y_o, z_o, w_o) with the plane as given.
//! - EYE_LINEAR: g = p' · (x_e, y_e, z_e, w_e) with p' = p M⁻¹, M the modelview when the plane
//!   was given (kept transformed).
//! - SPHERE_MAP: with u the unit vector from the eye to the vertex and n' the eye-space normal
//!   (normalized or rescaled as for lighting), r = u − 2 n' (n'·u), m = 2 √(r_x² + r_y² +
//!   (r_z + 1)²), s = r_x/m + ½, t = r_y/m + ½ (Mesa's form: 1/m = ½ / √(…)).
//! - REFLECTION_MAP: (s, t, r) = r. NORMAL_MAP: (s, t, r) = n'.
//!
//! A unit's texture matrix multiplies the result unless it is the identity (as Mesa skips it).

use illum_core::{Mat3, Mat4, Vec3, Vec4};

use crate::consts::*;

/// GL_TEXTURE_GEN_MODE.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GenMode {
    /// GL_OBJECT_LINEAR.
    ObjectLinear,
    /// GL_EYE_LINEAR (GL's default).
    EyeLinear,
    /// GL_SPHERE_MAP (s and t only).
    SphereMap,
    /// GL_NORMAL_MAP (GL 1.3; s, t and r).
    NormalMap,
    /// GL_REFLECTION_MAP (GL 1.3; s, t and r).
    ReflectionMap,
}

impl GenMode {
    /// The mode of an enumerant for coordinate `coord` (0..4: s, t, r, q): sphere maps only for
    /// s and t, the cube-map modes not for q (GL 1.5 §2.10.4's errors).
    #[must_use]
    pub fn from_gl(v: u32, coord: usize) -> Option<GenMode> {
        Some(match v {
            GL_OBJECT_LINEAR => GenMode::ObjectLinear,
            GL_EYE_LINEAR => GenMode::EyeLinear,
            GL_SPHERE_MAP if coord < 2 => GenMode::SphereMap,
            GL_NORMAL_MAP if coord < 3 => GenMode::NormalMap,
            GL_REFLECTION_MAP if coord < 3 => GenMode::ReflectionMap,
            _ => return None,
        })
    }

    /// The enumerant.
    #[must_use]
    pub fn to_gl(self) -> u32 {
        match self {
            GenMode::ObjectLinear => GL_OBJECT_LINEAR,
            GenMode::EyeLinear => GL_EYE_LINEAR,
            GenMode::SphereMap => GL_SPHERE_MAP,
            GenMode::NormalMap => GL_NORMAL_MAP,
            GenMode::ReflectionMap => GL_REFLECTION_MAP,
        }
    }
}

/// The generation of one coordinate of one unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TexGen {
    /// GL_TEXTURE_GEN_S (… _Q) enabled.
    pub enabled: bool,
    /// GL_TEXTURE_GEN_MODE.
    pub mode: GenMode,
    /// GL_OBJECT_PLANE.
    pub object_plane: [f32; 4],
    /// GL_EYE_PLANE, already multiplied by the inverse modelview of its glTexGen call.
    pub eye_plane: [f32; 4],
}

impl TexGen {
    /// GL's initial state for s, t, r, q: EYE_LINEAR, planes (1, 0, 0, 0) for s, (0, 1, 0, 0)
    /// for t and zero for r and q, disabled.
    #[must_use]
    pub fn defaults() -> [TexGen; 4] {
        std::array::from_fn(|i| {
            let mut plane = [0.0; 4];
            if i < 2 {
                plane[i] = 1.0;
            }
            TexGen { enabled: false, mode: GenMode::EyeLinear, object_plane: plane, eye_plane: plane }
        })
    }
}

/// One textured unit's vertex work in a draw.
#[derive(Clone, Debug)]
pub(crate) struct UnitCoords {
    /// Which unit (for the current coordinates and arrays).
    pub(crate) unit: usize,
    /// The generation of s, t, r, q where enabled.
    pub(crate) texgen: [Option<TexGen>; 4],
    /// The texture matrix, `None` for the identity.
    pub(crate) matrix: Option<Mat4>,
}

/// What texture coordinates need beyond the vertex's own: the eye-space position and normal.
#[derive(Clone, Copy, Debug)]
pub(crate) struct EyeSpace {
    pub(crate) modelview: Mat4,
    pub(crate) normal_matrix: Mat3,
    pub(crate) rescale: Option<f32>,
    pub(crate) normalize: bool,
}

/// The texture coordinates of the units of one draw.
#[derive(Clone, Debug)]
pub(crate) struct CoordStage {
    pub(crate) units: Vec<UnitCoords>,
    pub(crate) eye: EyeSpace,
    /// Whether any unit generates from eye-space data.
    needs_eye: bool,
}

impl CoordStage {
    pub(crate) fn new(units: Vec<UnitCoords>, eye: EyeSpace) -> CoordStage {
        let needs_eye = units.iter().flat_map(|u| u.texgen.iter().flatten()).any(|g| g.mode != GenMode::ObjectLinear);
        CoordStage { units, eye, needs_eye }
    }

    /// The coordinates of one vertex with object position `obj`, normal `normal` and the units'
    /// current (or array) coordinates `given[i]` for unit `self.units[i]`, into `out`
    /// (4 per unit).
    pub(crate) fn coords(&self, obj: Vec4, normal: Vec3, given: &[[f32; 4]], out: &mut [f32]) {
        let (eye, n) = if self.needs_eye {
            let e = &self.eye;
            let mut n = e.normal_matrix * normal;
            if let Some(f) = e.rescale {
                n *= f;
            }
            if e.normalize {
                n = n.normalize_or_zero();
            }
            (e.modelview * obj, n)
        } else {
            (Vec4::ZERO, Vec3::ZERO)
        };
        for ((u, g), o) in self.units.iter().zip(given).zip(out.chunks_exact_mut(4)) {
            let mut c = *g;
            let mut reflect = None;
            for (k, texgen) in u.texgen.iter().enumerate() {
                let Some(texgen) = texgen else { continue };
                let dot = |p: [f32; 4], v: Vec4| p[0] * v.x + p[1] * v.y + p[2] * v.z + p[3] * v.w;
                c[k] = match texgen.mode {
                    GenMode::ObjectLinear => dot(texgen.object_plane, obj),
                    GenMode::EyeLinear => dot(texgen.eye_plane, eye),
                    GenMode::NormalMap => n[k],
                    GenMode::SphereMap | GenMode::ReflectionMap => {
                        let r = *reflect.get_or_insert_with(|| reflection(eye, n));
                        if texgen.mode == GenMode::ReflectionMap {
                            r[k]
                        } else {
                            let t = r + Vec3::Z;
                            let inv_m = 0.5 / t.dot(t).sqrt();
                            r[k].mul_add(inv_m, 0.5)
                        }
                    }
                };
            }
            let c = match u.matrix {
                Some(m) => (m * Vec4::from_array(c)).to_array(),
                None => c,
            };
            o.copy_from_slice(&c);
        }
    }
}

/// The reflection of the eye-to-vertex direction about the normal: r = u − 2 n (n·u), with u
/// the vertex's eye-space position normalized.
fn reflection(eye: Vec4, n: Vec3) -> Vec3 {
    let e = eye.truncate();
    let len2 = e.dot(e);
    let u = if len2 > 0.0 { e * (1.0 / len2.sqrt()) } else { e };
    let nu = n.dot(u);
    let minus_2nu = -(nu + nu);
    // Mesa's MAD, fused on the CPUs llvmpipe runs on.
    Vec3::new(minus_2nu.mul_add(n.x, u.x), minus_2nu.mul_add(n.y, u.y), minus_2nu.mul_add(n.z, u.z))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stage(mode: GenMode, coords: usize) -> CoordStage {
        let mut texgen = [None; 4];
        for g in texgen.iter_mut().take(coords) {
            *g = Some(TexGen { enabled: true, mode, ..TexGen::defaults()[0] });
        }
        let eye =
            EyeSpace { modelview: Mat4::IDENTITY, normal_matrix: Mat3::IDENTITY, rescale: None, normalize: false };
        CoordStage::new(vec![UnitCoords { unit: 0, texgen, matrix: None }], eye)
    }

    #[test]
    fn a_sphere_map_faces_the_viewer_at_its_centre() {
        // A normal towards the viewer at a point straight ahead: r = (0, 0, 1), m = 4,
        // (s, t) = (½, ½).
        let s = stage(GenMode::SphereMap, 2);
        let mut out = [0.0; 4];
        s.coords(Vec4::new(0.0, 0.0, -5.0, 1.0), Vec3::Z, &[[9.0, 9.0, 0.0, 1.0]], &mut out);
        assert_eq!(out, [0.5, 0.5, 0.0, 1.0]);
        // A normal tilted 45° to +x: r = u − 2n(n·u) = (1, 0, 0) for u = (0, 0, −1):
        // m = 2√2, s = 1/(2√2) + ½.
        let n = Vec3::new(1.0, 0.0, 1.0).normalize();
        s.coords(Vec4::new(0.0, 0.0, -5.0, 1.0), n, &[[0.0; 4]], &mut out);
        assert!((out[0] - (0.5 + 1.0 / (2.0 * 2f32.sqrt()))).abs() < 1e-6, "{out:?}");
        assert!((out[1] - 0.5).abs() < 1e-6);
    }

    #[test]
    fn linear_modes_and_the_texture_matrix() {
        let mut s = stage(GenMode::ObjectLinear, 1);
        s.units[0].texgen[0] =
            Some(TexGen { object_plane: [1.0, 2.0, 0.0, 0.5], ..s.units[0].texgen[0].expect("set") });
        s.units[0].matrix = Some(Mat4::from_scale(Vec3::new(2.0, 1.0, 1.0)));
        let mut out = [0.0; 4];
        s.coords(Vec4::new(1.0, 1.0, 0.0, 1.0), Vec3::Z, &[[0.0, 0.25, 0.0, 1.0]], &mut out);
        assert_eq!(out, [7.0, 0.25, 0.0, 1.0], "(1 + 2 + 0.5) · 2, t as given");
        let n = stage(GenMode::NormalMap, 3);
        n.coords(Vec4::new(0.0, 0.0, 0.0, 1.0), Vec3::new(0.0, 1.0, 0.0), &[[0.0; 4]], &mut out);
        assert_eq!(out[..3], [0.0, 1.0, 0.0]);
        let r = stage(GenMode::ReflectionMap, 3);
        r.coords(Vec4::new(0.0, 0.0, -2.0, 1.0), Vec3::Z, &[[0.0; 4]], &mut out);
        assert_eq!(out[..3], [0.0, 0.0, 1.0]);
    }

    #[test]
    fn modes_are_checked_per_coordinate() {
        assert_eq!(GenMode::from_gl(GL_SPHERE_MAP, 2), None);
        assert_eq!(GenMode::from_gl(GL_REFLECTION_MAP, 3), None);
        assert_eq!(GenMode::from_gl(GL_EYE_LINEAR, 3), Some(GenMode::EyeLinear));
    }
}
