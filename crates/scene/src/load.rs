//! The loaders' entry points ([`load`], [`load_with_warnings`], [`load_str`], [`load_from`]) and
//! the validation that turns a parsed scene file into a [`Scene`].
//!
//! Loading has two steps (STYLE.md): [`crate::file`] mirrors the TOML with serde, then this
//! module checks every value (ranges, references, limits) and builds the scene, so that nothing
//! downstream re-checks it. An OBJ file given directly becomes a scene with the framing camera
//! and default light rig of [`Scene::framing_camera`] and [`Scene::default_lights`].

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use illum_core::mesh::Bounds;
use illum_core::shapes::{self, MAX_SPHERE_LEVEL};
use illum_core::{Color, Mat4, Mesh, Vec3};
use illum_lighting::{Attenuation, ColorMaterial, Light, LightingModel, Material, Specular, Spot};

use crate::error::{LineIndex, Location, SceneError, Warning};
use crate::file::{
    CameraFile, ColorFile, ColorMaterialName, FlatNormalName, LightFile, LightType, LightingFile, MaterialFile,
    ModelName, ObjectFile, RadiosityFile, RenderFile, RotateFile, S, ScaleFile, SceneFile, ShadingName, ShapeName,
    SpecularName,
};
use crate::obj::{self, NormalSource, ObjOptions};
use crate::ply;
use crate::{
    Analytic, Camera, FlatNormal, MAX_IMAGE_PIXELS, MAX_IMAGE_SIDE, NamedMaterial, Object, Projection, RenderSettings,
    Scene, ShadingMode, patches,
};

/// The most triangles a scene may hold, over all objects. Checked before a shape or mesh is
/// built. Peak memory, measured (docs/reliability.md, "Limits"): about 68 bytes a triangle for
/// the rasterizer and 325 for the ray-based backends (mesh, BVH and its build), so 3.4 GB and
/// 16 GB at this limit: the most that the ray backends fit in, with room, on a 24 GB machine.
pub const MAX_TRIANGLES: u64 = 50_000_000;
/// The largest input file (scene, OBJ or MTL) the loaders read from the file system: 1 GiB,
/// checked before the file is read. The largest real models are a few hundred MB of OBJ text.
pub const MAX_INPUT_BYTES: u64 = 1 << 30;
/// The largest shininess (specular exponent) accepted; (cos θ)^10⁴ is already a point.
pub const MAX_SHININESS: f32 = 1e4;
/// The largest spot exponent accepted, GL's limit (GL 2.1 §2.14.1: GL_SPOT_EXPONENT in [0, 128]).
pub const MAX_SPOT_EXPONENT: f32 = 128.0;
/// The largest coordinate accepted in a position (OBJ `v`, camera, light and translation), so that
/// squared distances stay finite in f32 (10³⁰ < 3.4·10³⁸).
pub const MAX_COORDINATE: f32 = 1e15;
/// Direction from which a closed model loaded without a scene file is seen (towards the eye): in
/// front, a little to the right and above. See [`default_view_from`] for open models.
pub const DEFAULT_VIEW_FROM: Vec3 = Vec3::new(0.4, 0.3, 1.0);

/// The direction (towards the eye) from which to frame `objects` when no camera is given.
///
/// A closed model's area-weighted face normals sum to zero, and it is seen from
/// [`DEFAULT_VIEW_FROM`]. A model that is open on one side, such as the Cornell box (walls facing
/// inwards, open at −z), has a clear sum S = Σ area · n: if |S| is over 5 % of the total area it
/// is seen from S's side, so that the camera looks at its front faces: a little to the right,
/// and level, so that it sees into the open side (the floor and the ceiling of a room).
#[must_use]
pub fn default_view_from(objects: &[Object]) -> Vec3 {
    let (mut sum, mut area) = (Vec3::ZERO, 0.0);
    for o in objects {
        for t in 0..o.mesh.n_triangles() {
            let c = o.mesh.corners(t).map(|p| o.transform.transform_point3(p));
            let n = (c[1] - c[0]).cross(c[2] - c[0]);
            if n.is_finite() {
                sum += n;
                area += n.length();
            }
        }
    }
    if sum.length() <= 0.05 * area || area == 0.0 {
        return DEFAULT_VIEW_FROM;
    }
    let front = sum.normalize();
    let right = Vec3::Y.cross(front).try_normalize().unwrap_or(Vec3::X);
    // Level, unless the open side faces up or down (a floor plane): then from above or below.
    let level = if front.y.abs() > 0.9 { front } else { Vec3::new(front.x, 0.0, front.z).normalize() };
    level + 0.3 * right
}

/// Where the loaders read files from: the file system ([`Fs`]), or memory ([`MemoryFiles`], for
/// tests and a browser front end).
pub trait FileSource {
    /// The bytes of the file at `path`.
    ///
    /// # Errors
    /// The reason the file cannot be read.
    fn read(&self, path: &Path) -> std::io::Result<Vec<u8>>;
}

/// The file system.
#[derive(Clone, Copy, Debug, Default)]
pub struct Fs;

impl FileSource for Fs {
    /// Reads the file, refusing one over [`MAX_INPUT_BYTES`] before taking any memory for it (by
    /// its length, then by reading at most one byte more, for files of no stated length such as
    /// pipes and devices).
    fn read(&self, path: &Path) -> std::io::Result<Vec<u8>> {
        use std::io::Read;
        let limit = format!(
            "over the limit of {MAX_INPUT_BYTES} bytes (1 GiB, illum_scene::MAX_INPUT_BYTES) for an input file"
        );
        let too_large = |message: String| std::io::Error::new(std::io::ErrorKind::FileTooLarge, message);
        let file = std::fs::File::open(path)?;
        let len = file.metadata()?.len();
        if len > MAX_INPUT_BYTES {
            return Err(too_large(format!("{len} bytes, {limit}")));
        }
        let mut bytes = Vec::with_capacity(len as usize);
        file.take(MAX_INPUT_BYTES + 1).read_to_end(&mut bytes)?;
        if bytes.len() as u64 > MAX_INPUT_BYTES {
            return Err(too_large(format!(
                "it states no length (a pipe or a device) and gave more than {MAX_INPUT_BYTES} bytes, {limit}"
            )));
        }
        Ok(bytes)
    }
}

/// Files held in memory, by path.
#[derive(Clone, Debug, Default)]
pub struct MemoryFiles {
    files: HashMap<PathBuf, Vec<u8>>,
}

impl MemoryFiles {
    /// No files.
    #[must_use]
    pub fn new() -> MemoryFiles {
        MemoryFiles::default()
    }

    /// Adds (or replaces) the file `path`.
    pub fn insert(&mut self, path: impl Into<PathBuf>, bytes: impl Into<Vec<u8>>) {
        self.files.insert(path.into(), bytes.into());
    }
}

impl FileSource for MemoryFiles {
    fn read(&self, path: &Path) -> std::io::Result<Vec<u8>> {
        self.files.get(path).cloned().ok_or_else(|| std::io::Error::from(std::io::ErrorKind::NotFound))
    }
}

/// Loads a scene file (`.toml`) or a Wavefront OBJ model (`.obj`, with its MTL files), choosing by
/// extension. Warnings are dropped; see [`load_with_warnings`].
///
/// # Errors
/// A [`SceneError`] naming the file and line of the first problem.
pub fn load(path: &Path) -> Result<Scene, SceneError> {
    load_with_warnings(path).map(|(scene, _)| scene)
}

/// As [`load`], also returning what was accepted but changed or ignored (a missing MTL file,
/// unsupported statements, dropped zero-area triangles), each naming its file and line.
///
/// # Errors
/// A [`SceneError`] naming the file and line of the first problem.
pub fn load_with_warnings(path: &Path) -> Result<(Scene, Vec<Warning>), SceneError> {
    load_from(path, &Fs)
}

/// As [`load_with_warnings`], reading `path` and every file it references from `files`.
///
/// ```
/// use std::path::Path;
/// use illum_scene::{load_from, MemoryFiles};
/// let mut files = MemoryFiles::new();
/// files.insert("m/tri.obj", "mtllib tri.mtl\nusemtl red\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
/// files.insert("m/tri.mtl", "newmtl red\nKd 1 0 0\n");
/// let (scene, warnings) = load_from(Path::new("m/tri.obj"), &files).unwrap();
/// assert_eq!(scene.n_triangles(), 1);
/// assert_eq!(scene.materials[0].name, "red");
/// assert!(warnings.is_empty());
/// ```
///
/// # Errors
/// A [`SceneError`] naming the file and line of the first problem.
pub fn load_from(path: &Path, files: &dyn FileSource) -> Result<(Scene, Vec<Warning>), SceneError> {
    load_from_with_sources(path, files).map(|(scene, warnings, _)| (scene, warnings))
}

/// As [`load_from`], also saying where each of the scene's materials came from (one
/// [`MaterialSource`] per entry of `Scene::materials`), so that a front end that edits the
/// materials can write them back to a scene file (an MTL material through `materials = {..}`).
///
/// ```
/// use std::path::Path;
/// use illum_scene::{load_from_with_sources, MaterialSource, MemoryFiles};
/// let mut files = MemoryFiles::new();
/// files.insert("s.toml", "[material.gold]\nk_d = [1, 0.8, 0]\n[[object]]\nshape = \"mesh\"\nfile = \"tri.obj\"\n");
/// files.insert("tri.obj", "mtllib tri.mtl\nusemtl red\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
/// files.insert("tri.mtl", "newmtl red\nKd 1 0 0\n");
/// let (scene, _, sources) = load_from_with_sources(Path::new("s.toml"), &files).unwrap();
/// assert_eq!(scene.materials[1].name, "red");
/// assert_eq!(sources, [MaterialSource::Scene, MaterialSource::Mtl { object: 0 }]);
/// ```
///
/// # Errors
/// As [`load_from`].
pub fn load_from_with_sources(
    path: &Path,
    files: &dyn FileSource,
) -> Result<(Scene, Vec<Warning>, Vec<MaterialSource>), SceneError> {
    let format = Format::of(path)?;
    let bytes = files.read(path).map_err(|source| SceneError::Io { at: None, path: path.to_owned(), source })?;
    let name = path.display().to_string();
    let base_dir = path.parent().unwrap_or(Path::new(""));
    let mut warnings = Vec::new();
    if format == Format::Ply {
        let scene = ply_scene(&bytes, &name, &mut warnings)?;
        return Ok((scene, warnings, vec![MaterialSource::Scene]));
    }
    let text = decode_text(&bytes, &name, format == Format::Obj, &mut warnings)?;
    let (scene, sources) = match format {
        Format::Toml => toml_scene(&text, &name, Some(base_dir), files, &mut warnings)?,
        Format::Obj => {
            let scene = obj_scene(&text, &name, Some(base_dir), files, &mut warnings)?;
            // A model alone is one mesh object: every material is its MTL's.
            let sources = vec![MaterialSource::Mtl { object: 0 }; scene.materials.len()];
            (scene, sources)
        }
        Format::Ply => unreachable!("read as bytes above"),
    };
    Ok((scene, warnings, sources))
}

/// Loads a scene from text: `name` is used in messages and its extension (`.toml` or `.obj`)
/// chooses the format; files the text references (meshes, MTL libraries) are read from the
/// file system relative to `base_dir`. With `base_dir` `None` no file is read: a scene of
/// built-in shapes loads, a `mesh` object is an error and an `mtllib` a warning.
///
/// ```
/// use illum_scene::load_str;
/// let text = "[[object]]\nshape = \"teapot\"\nresolution = 4\n";
/// let (scene, warnings) = load_str(text, "inline.toml", None).unwrap();
/// assert_eq!(scene.n_triangles(), 2 * 32 * 4 * 4 - 8 * 4);
/// assert!(warnings.is_empty());
/// let err = load_str("[render]\nwidth = 0\n", "bad.toml", None).unwrap_err();
/// assert_eq!(err.to_string(), "bad.toml:2:9: width must be between 1 and 16384 pixels, got 0");
/// ```
///
/// # Errors
/// A [`SceneError`] naming `name` and the line of the first problem.
pub fn load_str(text: &str, name: &str, base_dir: Option<&Path>) -> Result<(Scene, Vec<Warning>), SceneError> {
    let format = Format::of(Path::new(name))?;
    let mut warnings = Vec::new();
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let scene = match format {
        Format::Toml => toml_scene(text, name, base_dir, &Fs, &mut warnings)?.0,
        Format::Obj => obj_scene(text, name, base_dir, &Fs, &mut warnings)?,
        Format::Ply => ply_scene(text.as_bytes(), name, &mut warnings)?,
    };
    Ok((scene, warnings))
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Format {
    Toml,
    Obj,
    Ply,
}

impl Format {
    fn of(path: &Path) -> Result<Format, SceneError> {
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("toml") => Ok(Format::Toml),
            Some("obj") => Ok(Format::Obj),
            Some("ply") => Ok(Format::Ply),
            _ => Err(SceneError::UnknownFormat { path: path.to_owned() }),
        }
    }
}

/// Decodes a file's bytes: UTF-8 (a BOM is skipped), or UTF-16 with a BOM (as some Windows
/// exporters write). Invalid UTF-8 is an error, or with `lossy` (OBJ and MTL, whose comments and
/// names old exporters write in Latin-1) replaced by U+FFFD with a warning.
pub(crate) fn decode_text(
    bytes: &[u8],
    file: &str,
    lossy: bool,
    warnings: &mut Vec<Warning>,
) -> Result<String, SceneError> {
    let utf16 = match bytes {
        [0xFE, 0xFF, rest @ ..] => Some((rest, u16::from_be_bytes as fn([u8; 2]) -> u16)),
        [0xFF, 0xFE, rest @ ..] => Some((rest, u16::from_le_bytes as fn([u8; 2]) -> u16)),
        _ => None,
    };
    if let Some((rest, unit)) = utf16 {
        if rest.len() % 2 != 0 {
            return Err(SceneError::Encoding {
                at: Location::line(file, 1),
                message: "UTF-16 (by its byte-order mark) but of odd length".into(),
            });
        }
        let units = rest.chunks_exact(2).map(|c| unit([c[0], c[1]]));
        let mut text = String::with_capacity(rest.len() / 2);
        let mut line = 1;
        for c in char::decode_utf16(units) {
            match c {
                Ok(c) => {
                    line += u32::from(c == '\n');
                    text.push(c);
                }
                Err(_) => {
                    return Err(SceneError::Encoding {
                        at: Location::line(file, line),
                        message: "invalid UTF-16 (unpaired surrogate)".into(),
                    });
                }
            }
        }
        return Ok(text);
    }
    let bytes = bytes.strip_prefix(&[0xEF, 0xBB, 0xBF]).unwrap_or(bytes);
    match std::str::from_utf8(bytes) {
        Ok(s) => Ok(s.to_owned()),
        Err(e) => {
            let line = 1 + bytes[..e.valid_up_to()].iter().filter(|&&b| b == b'\n').count() as u32;
            let at = Location::line(file, line);
            if lossy {
                warnings.push(Warning { at, message: "not valid UTF-8; bad bytes replaced by U+FFFD".into() });
                Ok(String::from_utf8_lossy(bytes).into_owned())
            } else {
                Err(SceneError::Encoding {
                    at,
                    message: "not valid UTF-8 (save the file as UTF-8, or UTF-16 with a byte-order mark)".into(),
                })
            }
        }
    }
}

/// Reads the file `reference` names, relative to `base_dir`; `at` is the reference.
pub(crate) fn read_referenced(
    files: &dyn FileSource,
    base_dir: Option<&Path>,
    reference: &str,
    at: &Location,
) -> Result<(PathBuf, Vec<u8>), SceneError> {
    let Some(base) = base_dir else {
        return Err(SceneError::Io {
            at: Some(at.clone()),
            path: PathBuf::from(reference),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "no base directory to resolve it against"),
        });
    };
    let path = base.join(reference);
    match files.read(&path) {
        Ok(bytes) => Ok((path, bytes)),
        Err(source) => Err(SceneError::Io { at: Some(at.clone()), path, source }),
    }
}

/// An OBJ model as a scene: every part an object, the default camera and lights.
fn obj_scene(
    text: &str,
    name: &str,
    base_dir: Option<&Path>,
    files: &dyn FileSource,
    warnings: &mut Vec<Warning>,
) -> Result<Scene, SceneError> {
    let model = obj::read_obj(text, name, base_dir, files, &ObjOptions::default(), MAX_TRIANGLES, warnings)?;
    if model.parts.is_empty() {
        return Err(SceneError::Empty { at: Location::line(name, 1), message: "no faces to draw".into() });
    }
    let parts = model.parts.into_iter().map(|part| (part.name, part.mesh, part.material)).collect();
    Ok(model_scene(parts, model.materials))
}

/// A PLY mesh as a scene: one object of the default material, framed and lit as an OBJ model.
fn ply_scene(bytes: &[u8], name: &str, warnings: &mut Vec<Warning>) -> Result<Scene, SceneError> {
    let model = ply::read_ply(bytes, name, &ObjOptions::default(), MAX_TRIANGLES, warnings)?;
    let stem = Path::new(name).file_stem().and_then(|s| s.to_str()).unwrap_or("model").to_owned();
    let material = NamedMaterial { name: obj::DEFAULT_MATERIAL.into(), material: Material::default() };
    Ok(model_scene(vec![(stem, model.mesh, 0)], vec![material]))
}

/// A model file's meshes (name, mesh, material index) as a scene, with the framing camera and
/// default lights; vertex colours, where a mesh has them, are its ambient and diffuse colours.
fn model_scene(parts: Vec<(String, Mesh, usize)>, materials: Vec<NamedMaterial>) -> Scene {
    let objects = parts
        .into_iter()
        .map(|(name, mesh, material)| {
            let color_material = mesh.colors.as_ref().map(|_| ColorMaterial::AmbientAndDiffuse);
            Object {
                name,
                mesh: Arc::new(mesh),
                transform: Mat4::IDENTITY,
                material,
                back_material: None,
                shading: None,
                color_material,
                analytic: None,
            }
        })
        .collect();
    let render = RenderSettings::default();
    let mut scene = Scene {
        camera: Camera {
            eye: Vec3::Z,
            target: Vec3::ZERO,
            up: Vec3::Y,
            projection: Projection::Perspective { fov_y: 1.0 },
            near: 1.0,
            far: 2.0,
        },
        lights: Vec::new(),
        // MTL's illum 2 highlight is Blinn's (n·h)^Ns (mtl-illum.md).
        lighting: LightingModel::lecture_blinn(),
        materials,
        objects,
        render,
    };
    let from = default_view_from(&scene.objects);
    scene.camera = Scene::framing_camera(scene.bounds(), from, aspect(&render));
    scene.lights = Scene::default_lights(&scene.camera);
    scene
}

fn aspect(render: &RenderSettings) -> f32 {
    render.width as f32 / render.height as f32
}

/// Parses and validates a TOML scene; also where each material came from.
fn toml_scene(
    text: &str,
    name: &str,
    base_dir: Option<&Path>,
    files: &dyn FileSource,
    warnings: &mut Vec<Warning>,
) -> Result<(Scene, Vec<MaterialSource>), SceneError> {
    let lines = LineIndex::new(text);
    let file: SceneFile = toml::from_str(text).map_err(|e| {
        let at = lines.locate(name, text, e.span().map_or(0, |s| s.start));
        SceneError::Toml { at, message: e.message().trim().to_owned() }
    })?;
    let mut v = Validator { name, text, lines, base_dir, files, warnings, n_triangles: 0, mtl_owners: Vec::new() };
    let scene = v.scene(file)?;
    let mut sources = vec![MaterialSource::Scene; scene.materials.len()];
    for (material, object) in v.mtl_owners {
        sources[material] = MaterialSource::Mtl { object };
    }
    Ok((scene, sources))
}

struct Validator<'a> {
    name: &'a str,
    text: &'a str,
    lines: LineIndex,
    base_dir: Option<&'a Path>,
    files: &'a dyn FileSource,
    warnings: &'a mut Vec<Warning>,
    n_triangles: u64,
    /// (scene material, `[[object]]` index) for each material read from a mesh's MTL files.
    mtl_owners: Vec<(usize, usize)>,
}

type Result<T, E = SceneError> = std::result::Result<T, E>;

impl Validator<'_> {
    fn at<T>(&self, s: &S<T>) -> Location {
        self.lines.locate(self.name, self.text, s.span().start)
    }

    fn invalid<T>(&self, s: &S<T>, message: impl Into<String>) -> SceneError {
        SceneError::Invalid { at: self.at(s), message: message.into() }
    }

    fn warn<T>(&mut self, s: &S<T>, message: impl Into<String>) {
        let at = self.at(s);
        self.warnings.push(Warning { at, message: message.into() });
    }

    fn finite(&self, s: &S<f32>, what: &str) -> Result<f32> {
        let x = *s.get_ref();
        if x.is_finite() { Ok(x) } else { Err(self.invalid(s, format!("{what} must be a finite number, not {x}"))) }
    }

    fn vec3(&self, s: &S<[f32; 3]>, what: &str) -> Result<Vec3> {
        let v = Vec3::from_array(*s.get_ref());
        if !v.is_finite() {
            Err(self.invalid(s, format!("{what} must be finite, not {:?}", s.get_ref())))
        } else if v.abs().max_element() > MAX_COORDINATE {
            Err(self.invalid(s, format!("{what} must be within ±{MAX_COORDINATE:e}, got {:?}", s.get_ref())))
        } else {
            Ok(v)
        }
    }

    fn direction(&self, s: &S<[f32; 3]>, what: &str) -> Result<Vec3> {
        let v = self.vec3(s, what)?;
        v.try_normalize().ok_or_else(|| self.invalid(s, format!("{what} must not be the zero vector")))
    }

    /// A colour with every component finite and in `[0, max]` (`max` infinite: no upper bound).
    fn color(&self, s: &S<ColorFile>, what: &str, max: f32) -> Result<Color> {
        let c = s.get_ref().rgb();
        if c.iter().any(|x| !x.is_finite()) {
            return Err(self.invalid(s, format!("{what} must be finite, not {c:?}")));
        }
        if c.iter().any(|&x| x < 0.0) {
            return Err(self.invalid(s, format!("{what} must not be negative, got {c:?}")));
        }
        if c.iter().any(|&x| x > max) {
            return Err(self.invalid(s, format!("{what} must be in [0, {max}], got {c:?}")));
        }
        Ok(Color::from_array(c))
    }

    fn in_range(&self, s: &S<f32>, what: &str, lo: f32, hi: f32) -> Result<f32> {
        let x = self.finite(s, what)?;
        if (lo..=hi).contains(&x) {
            Ok(x)
        } else {
            Err(self.invalid(s, format!("{what} must be in [{lo}, {hi}], got {x}")))
        }
    }

    fn scene(&mut self, file: SceneFile) -> Result<Scene> {
        let stand_in = file.render.as_ref().and_then(|r| r.lights_stand_in_for_emitters.clone());
        let mut render = self.render(file.render)?;
        render.radiosity_tolerance = self.radiosity_tolerance(file.radiosity)?;
        let lighting = self.lighting(file.lighting)?;
        let mut materials = Vec::new();
        let mut by_name = HashMap::new();
        let mut declared: Vec<_> = file.material.into_iter().collect();
        declared.sort_by_key(|(name, _)| name.span().start);
        for (name, m) in declared {
            let material = self.material(&m)?;
            by_name.insert(name.get_ref().clone(), materials.len());
            materials.push(NamedMaterial { name: name.into_inner(), material });
        }
        let mut objects = Vec::new();
        for (idx, object) in file.object.iter().enumerate() {
            self.object(idx, object, &mut materials, &by_name, &mut objects)?;
        }
        let lights = file.light.iter().map(|l| self.light(l)).collect::<Result<Vec<_>>>()?;
        if let Some(s) = stand_in.filter(|s| *s.get_ref())
            && !materials.iter().any(|m| m.material.emission.max_component() > 0.0)
        {
            self.warn(
                &s,
                "lights_stand_in_for_emitters has no effect: no material emits, so every backend uses the lights",
            );
        }
        let bounds = objects.iter().fold(Bounds::EMPTY, |b, o: &Object| {
            o.mesh.positions.iter().fold(b, |b, &p| b.with_point(o.transform.transform_point3(p)))
        });
        let bounds = if bounds.is_empty() { Bounds { min: Vec3::splat(-1.0), max: Vec3::ONE } } else { bounds };
        let camera = match &file.camera {
            Some(c) => self.camera(c, bounds)?,
            None => Scene::framing_camera(bounds, default_view_from(&objects), aspect(&render)),
        };
        Ok(Scene { camera, lights, lighting, materials, objects, render })
    }

    fn camera(&self, s: &S<CameraFile>, bounds: Bounds) -> Result<Camera> {
        let c = s.get_ref();
        let eye = self.vec3(&c.eye, "camera eye")?;
        let target = self.vec3(&c.target, "camera target")?;
        let up = match &c.up {
            Some(u) => self.direction(u, "camera up")?,
            None => Vec3::Y,
        };
        let forward = target - eye;
        if forward == Vec3::ZERO {
            return Err(self.invalid(&c.target, "camera eye and target are the same point"));
        }
        if forward.normalize().cross(up).length() < 1e-6 {
            let at = c.up.as_ref().map_or_else(|| self.at(s), |u| self.at(u));
            return Err(SceneError::Invalid {
                at,
                message: "camera up is parallel to the view direction (target − eye)".into(),
            });
        }
        let given = [c.fov.is_some(), c.frustum.is_some(), c.ortho_height.is_some()].iter().filter(|&&g| g).count();
        if given > 1 {
            return Err(self.invalid(s, "give only one of fov, frustum and ortho_height"));
        }
        let projection = if let Some(f) = &c.frustum {
            let [left, right, bottom, top] = *f.get_ref();
            if f.get_ref().iter().any(|x| !x.is_finite()) || left >= right || bottom >= top {
                return Err(
                    self.invalid(f, "frustum = [left, right, bottom, top] needs finite left < right, bottom < top")
                );
            }
            Projection::Frustum { left, right, bottom, top }
        } else if let Some(h) = &c.ortho_height {
            let height = self.finite(h, "ortho_height")?;
            if height <= 0.0 {
                return Err(self.invalid(h, format!("ortho_height must be positive, got {height}")));
            }
            Projection::Orthographic { height }
        } else {
            let fov = match &c.fov {
                Some(f) => {
                    let fov = self.finite(f, "fov")?;
                    if !(fov > 0.0 && fov < 180.0) {
                        return Err(self.invalid(f, format!("fov must be between 0° and 180° (exclusive), got {fov}")));
                    }
                    fov
                }
                None => 45.0,
            };
            Projection::Perspective { fov_y: fov.to_radians() }
        };
        // Default clipping planes just enclose the scene's bounding sphere.
        let distance = (bounds.center() - eye).length();
        let radius = bounds.radius().max(1e-3);
        let auto_far = (distance + radius) * 1.01;
        let auto_near = (distance - radius).max(auto_far * 1e-4);
        let near = match &c.near {
            Some(n) => {
                let near = self.finite(n, "near")?;
                if near <= 0.0 {
                    return Err(self.invalid(n, format!("near must be positive, got {near}")));
                }
                near
            }
            None => auto_near,
        };
        let far = match &c.far {
            Some(f) => {
                let far = self.finite(f, "far")?;
                if far <= near {
                    return Err(self.invalid(f, format!("far must be greater than near ({near}), got {far}")));
                }
                far
            }
            // A given near beyond the scene still needs a far plane behind it.
            None => {
                if auto_far > near {
                    auto_far
                } else {
                    2.0 * near
                }
            }
        };
        Ok(Camera { eye, target, up, projection, near, far })
    }

    fn lighting(&self, file: Option<LightingFile>) -> Result<LightingModel> {
        let Some(f) = file else { return Ok(LightingModel::lecture_phong()) };
        let mut m = match f.model.unwrap_or(ModelName::Phong) {
            ModelName::Phong => LightingModel::lecture_phong(),
            ModelName::Blinn => LightingModel::lecture_blinn(),
            ModelName::Opengl => LightingModel::opengl(),
        };
        if let Some(s) = f.specular {
            m.specular = match s {
                SpecularName::Phong => Specular::Phong,
                SpecularName::Blinn => Specular::BlinnPhong,
            };
        }
        if let Some(a) = &f.ambient {
            m.ambient = self.color(a, "lighting ambient", f32::INFINITY)?;
        }
        let flags = [
            (f.local_viewer, &mut m.local_viewer),
            (f.two_sided, &mut m.two_sided),
            (f.attenuate_ambient, &mut m.attenuate_ambient),
            (f.specular_needs_lit, &mut m.specular_needs_lit),
            (f.clamp, &mut m.clamp),
            (f.separate_specular, &mut m.separate_specular),
        ];
        for (given, field) in flags {
            if let Some(v) = given {
                *field = v;
            }
        }
        Ok(m)
    }

    fn light(&mut self, s: &S<LightFile>) -> Result<Light> {
        let l = s.get_ref();
        let kind = *l.kind.get_ref();
        let kind_name = match kind {
            LightType::Point => "point",
            LightType::Spot => "spot",
            LightType::Distant => "distant",
        };
        let forbid = |present: bool, key: &str, hint: &str| -> Result<()> {
            if present {
                Err(self.invalid(s, format!("`{key}` does not apply to a {kind_name} light{hint}")))
            } else {
                Ok(())
            }
        };
        let require = |present: bool, key: &str| -> Result<()> {
            if present { Ok(()) } else { Err(self.invalid(s, format!("a {kind_name} light needs `{key}`"))) }
        };
        let position = match kind {
            LightType::Point | LightType::Spot => {
                require(l.position.is_some(), "position")?;
                forbid(l.spot_direction.is_some(), "spot_direction", " (a spot light's axis is `direction`)")?;
                l.position.as_ref().map(|p| self.vec3(p, "light position")).transpose()?.map(|p| p.extend(1.0))
            }
            LightType::Distant => {
                forbid(l.position.is_some(), "position", " (it is at infinity; give `direction`)")?;
                require(l.direction.is_some(), "direction")?;
                None
            }
        };
        if kind == LightType::Point {
            let hint = " (make it type = \"spot\")";
            forbid(l.direction.is_some(), "direction", hint)?;
            forbid(l.cutoff.is_some(), "cutoff", hint)?;
            forbid(l.exponent.is_some(), "exponent", hint)?;
        }
        if kind == LightType::Spot {
            require(l.direction.is_some(), "direction")?;
            require(l.cutoff.is_some(), "cutoff")?;
        }
        if kind == LightType::Distant && l.cutoff.is_some() != l.spot_direction.is_some() {
            return Err(self.invalid(s, "a distant light's cone needs both `spot_direction` and `cutoff`"));
        }
        if l.exponent.is_some() && l.cutoff.is_none() {
            return Err(self.invalid(s, "`exponent` needs a cone (`cutoff`)"));
        }
        let direction = l.direction.as_ref().map(|d| self.direction(d, "light direction")).transpose()?;
        let position = match position {
            Some(p) => p,
            // A distant light's homogeneous position points towards the light, against its travel.
            None => (-direction.unwrap_or(Vec3::NEG_Z)).extend(0.0),
        };
        let spot = match &l.cutoff {
            None => None,
            Some(c) => {
                let cutoff = self.finite(c, "cutoff")?;
                if !((0.0..=90.0).contains(&cutoff) || cutoff == 180.0) {
                    return Err(
                        self.invalid(c, format!("cutoff must be in [0°, 90°] or exactly 180° (no cone), got {cutoff}"))
                    );
                }
                let exponent = match &l.exponent {
                    Some(e) => self.in_range(e, "spot exponent", 0.0, MAX_SPOT_EXPONENT)?,
                    None => 0.0,
                };
                let axis = match (&l.spot_direction, direction) {
                    (Some(d), _) => self.direction(d, "spot_direction")?,
                    (None, Some(d)) => d,
                    (None, None) => Vec3::NEG_Z,
                };
                // GL: a cut-off of 180° is no cone at all (GL 2.1 §2.14.1).
                (cutoff != 180.0).then(|| Spot::new(axis, cutoff.to_radians(), exponent))
            }
        };
        let intensity =
            |c: &Option<S<ColorFile>>, what: &str| c.as_ref().map(|c| self.color(c, what, f32::INFINITY)).transpose();
        let color = intensity(&l.color, "light color")?;
        let ambient = intensity(&l.ambient, "light ambient")?.unwrap_or(Color::BLACK);
        let diffuse = intensity(&l.diffuse, "light diffuse")?.or(color).unwrap_or(Color::WHITE);
        let specular = intensity(&l.specular, "light specular")?.or(color).unwrap_or(Color::WHITE);
        let attenuation = match &l.attenuation {
            None => Attenuation::NONE,
            Some(a) => {
                let [constant, linear, quadratic] = *a.get_ref();
                if a.get_ref().iter().any(|x| !x.is_finite() || *x < 0.0) {
                    return Err(self.invalid(
                        a,
                        format!("attenuation [a, b, c] must be finite and non-negative, got {:?}", a.get_ref()),
                    ));
                }
                if constant == 0.0 && linear == 0.0 && quadratic == 0.0 {
                    return Err(self.invalid(
                        a,
                        "attenuation [0, 0, 0] divides by zero: 1 / (a + b·d + c·d²) needs one of a, b, c positive",
                    ));
                }
                if kind == LightType::Distant {
                    self.warn(a, "attenuation is ignored for a distant light (it is at infinity)");
                }
                Attenuation { constant, linear, quadratic }
            }
        };
        Ok(Light { position, ambient, diffuse, specular, attenuation, spot })
    }

    fn material(&self, s: &S<MaterialFile>) -> Result<Material> {
        let m = s.get_ref();
        let d = Material::default();
        let unit = |c: &Option<S<ColorFile>>, what: &str, default: Color| {
            c.as_ref().map_or(Ok(default), |c| self.color(c, what, 1.0))
        };
        Ok(Material {
            k_a: unit(&m.k_a, "k_a", d.k_a)?,
            k_d: unit(&m.k_d, "k_d", d.k_d)?,
            k_s: unit(&m.k_s, "k_s", d.k_s)?,
            shininess: m
                .shininess
                .as_ref()
                .map_or(Ok(d.shininess), |x| self.in_range(x, "shininess", 0.0, MAX_SHININESS))?,
            emission: m.emission.as_ref().map_or(Ok(d.emission), |c| self.color(c, "emission", f32::INFINITY))?,
            alpha: m.alpha.as_ref().map_or(Ok(d.alpha), |x| self.in_range(x, "alpha", 0.0, 1.0))?,
            mirror: unit(&m.mirror, "mirror", d.mirror)?,
            transmittance: unit(&m.transmittance, "transmittance", d.transmittance)?,
            ior: m.ior.as_ref().map_or(Ok(d.ior), |x| self.in_range(x, "ior", 1e-3, 10.0))?,
            fresnel: m.fresnel.unwrap_or(d.fresnel),
        })
    }

    fn material_ref(
        &self,
        s: &S<String>,
        by_name: &HashMap<String, usize>,
        materials: &[NamedMaterial],
    ) -> Result<usize> {
        by_name.get(s.get_ref()).copied().ok_or_else(|| SceneError::UnknownMaterial {
            at: self.at(s),
            name: s.get_ref().clone(),
            known: materials.iter().map(|m| m.name.clone()).collect(),
        })
    }

    /// The index of the material objects without one use: `[material.default]` if declared,
    /// else GL's default material (added once).
    fn default_material(materials: &mut Vec<NamedMaterial>, by_name: &HashMap<String, usize>) -> usize {
        if let Some(&i) = by_name.get("default") {
            return i;
        }
        if let Some(i) = materials.iter().position(|m| m.name == "default") {
            return i;
        }
        materials.push(NamedMaterial { name: "default".into(), material: Material::default() });
        materials.len() - 1
    }

    /// Counts `n` more triangles, an error if the total passes [`MAX_TRIANGLES`]. In u128, so
    /// that the products of counts up to u32::MAX (2 · 32 · n² for the teapot) cannot overflow.
    fn add_triangles<T>(&mut self, s: &S<T>, n: u128) -> Result<()> {
        let total = u128::from(self.n_triangles) + n;
        if total > u128::from(MAX_TRIANGLES) {
            return Err(
                self.invalid(s, format!("the scene would have {total} triangles, over the limit of {MAX_TRIANGLES}"))
            );
        }
        self.n_triangles = total as u64;
        Ok(())
    }

    fn object(
        &mut self,
        idx: usize,
        s: &S<ObjectFile>,
        materials: &mut Vec<NamedMaterial>,
        by_name: &HashMap<String, usize>,
        objects: &mut Vec<Object>,
    ) -> Result<()> {
        let o = s.get_ref();
        let shape = *o.shape.get_ref();
        let keys: [(&str, bool, &[ShapeName]); 11] = [
            ("level", o.level.is_some(), &[ShapeName::Sphere]),
            ("slices", o.slices.is_some(), &[ShapeName::UvSphere, ShapeName::Torus]),
            ("stacks", o.stacks.is_some(), &[ShapeName::UvSphere]),
            ("cells", o.cells.is_some(), &[ShapeName::Plane]),
            ("major", o.major.is_some(), &[ShapeName::Torus]),
            ("minor", o.minor.is_some(), &[ShapeName::Torus]),
            ("rings", o.rings.is_some(), &[ShapeName::Torus]),
            ("resolution", o.resolution.is_some(), &[ShapeName::Teapot]),
            ("file", o.file.is_some(), &[ShapeName::Mesh]),
            ("smooth", o.smooth.is_some() || o.crease_angle.is_some(), &[ShapeName::Mesh]),
            ("analytic", o.analytic.is_some(), &[ShapeName::Sphere, ShapeName::UvSphere]),
        ];
        for (key, present, shapes) in keys {
            if present && !shapes.contains(&shape) {
                let key = if key == "smooth" && o.smooth.is_none() { "crease_angle" } else { key };
                return Err(self.invalid(s, format!("`{key}` does not apply to shape `{}`", shape.name())));
            }
        }
        let name = o.name.clone().unwrap_or_else(|| format!("{} {idx}", shape.name()));
        let transform = self.transform(o)?;
        let analytic = self.analytic(o)?;
        let material = match &o.material {
            Some(m) => Some(self.material_ref(m, by_name, materials)?),
            None => None,
        };
        let back_material = o.back_material.as_ref().map(|m| self.material_ref(m, by_name, materials)).transpose()?;
        let shading = o.shading.map(shading_mode);
        let color_material = o.color_material.and_then(|c| match c {
            ColorMaterialName::None => None,
            ColorMaterialName::Ambient => Some(ColorMaterial::Ambient),
            ColorMaterialName::Diffuse => Some(ColorMaterial::Diffuse),
            ColorMaterialName::AmbientAndDiffuse => Some(ColorMaterial::AmbientAndDiffuse),
            ColorMaterialName::Specular => Some(ColorMaterial::Specular),
            ColorMaterialName::Emission => Some(ColorMaterial::Emission),
        });
        let mut parts: Vec<(String, Mesh, Option<usize>)> = Vec::new();
        match shape {
            ShapeName::Mesh => {
                let Some(file) = &o.file else { return Err(self.invalid(s, "shape `mesh` needs `file`")) };
                let at = self.at(file);
                let (path, bytes) = read_referenced(self.files, self.base_dir, file.get_ref(), &at)?;
                let mesh_name = path.display().to_string();
                // By extension: `.ply` is PLY, anything else is read as OBJ (as it always was).
                let kind = match Format::of(&path) {
                    Ok(Format::Ply) => Format::Ply,
                    _ => Format::Obj,
                };
                let normals = match o.smooth.as_ref().map(|b| *b.get_ref()) {
                    None => NormalSource::File,
                    Some(false) => NormalSource::Flat,
                    Some(true) => NormalSource::Smooth,
                };
                let crease_angle = match &o.crease_angle {
                    Some(c) => Some(self.in_range(c, "crease_angle", 0.0, 180.0)?.to_radians()),
                    // `smooth = true` asks for smooth normals everywhere.
                    None if normals == NormalSource::Smooth => None,
                    None => ObjOptions::default().crease_angle,
                };
                let options = ObjOptions { normals, crease_angle };
                let budget = MAX_TRIANGLES - self.n_triangles;
                if kind == Format::Ply {
                    if let Some(t) = &o.materials {
                        return Err(self.invalid(t, format!("{mesh_name} has no materials to replace; use `material`")));
                    }
                    let model = ply::read_ply(&bytes, &mesh_name, &options, budget, self.warnings)?;
                    self.add_triangles(s, model.mesh.n_triangles() as u128)?;
                    parts.push((name.clone(), model.mesh, material));
                } else {
                    let text = decode_text(&bytes, &mesh_name, true, self.warnings)?;
                    let base = path.parent().map(Path::to_owned);
                    let model =
                        obj::read_obj(&text, &mesh_name, base.as_deref(), self.files, &options, budget, self.warnings)?;
                    if model.parts.is_empty() {
                        return Err(SceneError::Empty { at, message: format!("{mesh_name} has no faces to draw") });
                    }
                    let mtl_index = self.mtl_materials(idx, s, &mesh_name, model.materials, materials, by_name)?;
                    let n_parts = model.parts.len();
                    for part in model.parts {
                        let part_name = if n_parts == 1 { name.clone() } else { format!("{name}/{}", part.name) };
                        let m = material.or_else(|| mtl_index.get(part.material).copied());
                        self.add_triangles(s, part.mesh.n_triangles() as u128)?;
                        parts.push((part_name, part.mesh, m));
                    }
                }
            }
            _ => {
                self.no_materials_table(s, shape)?;
                let mesh = self.builtin(s, shape)?;
                parts.push((name, mesh, material));
            }
        }
        if color_material.is_some() && parts.iter().all(|(_, m, _)| m.colors.is_none()) {
            self.warn(s, "color_material has no effect: the mesh has no vertex colours");
        }
        for (name, mesh, m) in parts {
            let auto_color = mesh.colors.as_ref().map(|_| ColorMaterial::AmbientAndDiffuse);
            let color_material = match o.color_material {
                Some(_) => color_material,
                None => auto_color,
            };
            let material = match m {
                Some(m) => m,
                None => Self::default_material(materials, by_name),
            };
            objects.push(Object {
                name,
                mesh: Arc::new(mesh),
                transform,
                material,
                back_material,
                shading,
                color_material,
                analytic,
            });
        }
        Ok(())
    }

    /// `analytic = true` on a sphere shape: the exact unit sphere for the ray-based backends,
    /// which needs a uniform scale (a sphere scaled unevenly is an ellipsoid).
    fn analytic(&self, o: &ObjectFile) -> Result<Option<Analytic>> {
        let Some(a) = &o.analytic else { return Ok(None) };
        if !*a.get_ref() {
            return Ok(None);
        }
        if let Some(sc) = &o.scale
            && let ScaleFile::Axes([x, y, z]) = *sc.get_ref()
            && !(x.abs() == y.abs() && y.abs() == z.abs())
        {
            return Err(self.invalid(
                sc,
                format!(
                    "an analytic sphere needs a uniform scale (one number, or three of equal magnitude), got \
                     [{x}, {y}, {z}]: scaled unevenly it would be an ellipsoid"
                ),
            ));
        }
        Ok(Some(Analytic::Sphere))
    }

    fn count<T: Copy>(&self, s: &Option<S<T>>, default: T) -> T {
        s.as_ref().map_or(default, |v| *v.get_ref())
    }

    fn at_least(&self, s: &Option<S<u32>>, what: &str, default: u32, min: u32) -> Result<u32> {
        let v = self.count(s, default);
        match s {
            Some(sv) if v < min => Err(self.invalid(sv, format!("{what} must be at least {min}, got {v}"))),
            _ => Ok(v),
        }
    }

    fn builtin(&mut self, s: &S<ObjectFile>, shape: ShapeName) -> Result<Mesh> {
        let o = s.get_ref();
        let mesh = match shape {
            ShapeName::Sphere => {
                let level = self.count(&o.level, 4);
                if level > MAX_SPHERE_LEVEL {
                    let at = o.level.as_ref().map_or_else(|| self.at(s), |l| self.at(l));
                    return Err(SceneError::Invalid {
                        at,
                        message: format!(
                            "sphere level {level} is over the limit {MAX_SPHERE_LEVEL} (each level multiplies the \
                             triangles by 4: level {MAX_SPHERE_LEVEL} has {})",
                            4u64 << (2 * MAX_SPHERE_LEVEL)
                        ),
                    });
                }
                self.add_triangles(s, 4u128 << (2 * level))?;
                shapes::tetra_sphere(level)
            }
            ShapeName::UvSphere => {
                let slices = self.at_least(&o.slices, "slices", 32, 3)?;
                let stacks = self.at_least(&o.stacks, "stacks", 16, 2)?;
                self.add_triangles(s, 2 * u128::from(slices) * u128::from(stacks))?;
                shapes::uv_sphere(slices, stacks)
            }
            ShapeName::Cube => {
                self.add_triangles(s, 12)?;
                shapes::cube()
            }
            ShapeName::Plane => {
                let cells = self.at_least(&o.cells, "cells", 8, 1)?;
                self.add_triangles(s, 2 * u128::from(cells) * u128::from(cells))?;
                shapes::plane(cells)
            }
            ShapeName::Torus => {
                let major = o.major.as_ref().map_or(Ok(1.0), |m| self.finite(m, "major"))?;
                let minor = o.minor.as_ref().map_or(Ok(0.25), |m| self.finite(m, "minor"))?;
                if major <= 0.0 || minor <= 0.0 || major.max(minor) > MAX_COORDINATE {
                    return Err(
                        self.invalid(s, format!("torus radii must be positive and at most {MAX_COORDINATE:e}, got major {major}, minor {minor}"))
                    );
                }
                let slices = self.at_least(&o.slices, "slices", 48, 3)?;
                let rings = self.at_least(&o.rings, "rings", 24, 3)?;
                self.add_triangles(s, 2 * u128::from(slices) * u128::from(rings))?;
                shapes::torus(major, minor, slices, rings)
            }
            ShapeName::Teapot => {
                let n = self.at_least(&o.resolution, "resolution", 8, 1)?;
                let n128 = u128::from(n);
                self.add_triangles(s, 2 * patches::TEAPOT_PATCHES as u128 * n128 * n128)?;
                patches::teapot(n)
            }
            ShapeName::Mesh => unreachable!("meshes are read by `object`"),
        };
        Ok(mesh)
    }

    /// world_from_object = T · R · S: scale first, then rotate, then translate.
    fn transform(&self, o: &ObjectFile) -> Result<Mat4> {
        let translate = o.translate.as_ref().map(|t| self.vec3(t, "translate")).transpose()?.unwrap_or(Vec3::ZERO);
        let rotate = match &o.rotate {
            None => Mat4::IDENTITY,
            Some(r) => match *r.get_ref() {
                RotateFile::AxisAngle(aa) => {
                    let axis = Vec3::from_array(aa.axis);
                    if !axis.is_finite() || !aa.angle.is_finite() {
                        return Err(self.invalid(r, "rotate axis and angle must be finite"));
                    }
                    let Some(axis) = axis.try_normalize() else {
                        return Err(self.invalid(r, "rotate axis must not be the zero vector"));
                    };
                    Mat4::from_axis_angle(axis, aa.angle.to_radians())
                }
                RotateFile::Euler([x, y, z]) => {
                    if ![x, y, z].iter().all(|a| a.is_finite()) {
                        return Err(self.invalid(r, "rotate angles must be finite"));
                    }
                    // About x first, then y, then z (each about the fixed world axes).
                    Mat4::from_rotation_z(z.to_radians())
                        * Mat4::from_rotation_y(y.to_radians())
                        * Mat4::from_rotation_x(x.to_radians())
                }
            },
        };
        let scale = match &o.scale {
            None => Vec3::ONE,
            Some(sc) => {
                let v = match *sc.get_ref() {
                    ScaleFile::Uniform(k) => Vec3::splat(k),
                    ScaleFile::Axes(a) => Vec3::from_array(a),
                };
                if !v.is_finite() || v.abs().min_element() == 0.0 || v.abs().max_element() > MAX_COORDINATE {
                    return Err(
                        self.invalid(sc, format!("scale must be non-zero and within ±{MAX_COORDINATE:e}, got {v}"))
                    );
                }
                v
            }
        };
        Ok(Mat4::from_translation(translate) * rotate * Mat4::from_scale(scale))
    }

    /// `[radiosity] tolerance`: a relative error bound, finite, in (0, 1).
    fn radiosity_tolerance(&self, file: Option<RadiosityFile>) -> Result<Option<f32>> {
        let Some(t) = file.and_then(|r| r.tolerance) else { return Ok(None) };
        let x = self.finite(&t, "radiosity tolerance")?;
        if x > 0.0 && x < 1.0 {
            Ok(Some(x))
        } else {
            Err(self.invalid(&t, format!("radiosity tolerance must be a relative error in (0, 1), got {x}")))
        }
    }

    fn render(&self, file: Option<RenderFile>) -> Result<RenderSettings> {
        let d = RenderSettings::default();
        let Some(r) = file else { return Ok(d) };
        let side = |s: &Option<S<u32>>, what: &str, default: u32| -> Result<u32> {
            let Some(v) = s else { return Ok(default) };
            let x = *v.get_ref();
            if x == 0 || x > MAX_IMAGE_SIDE {
                return Err(self.invalid(v, format!("{what} must be between 1 and {MAX_IMAGE_SIDE} pixels, got {x}")));
            }
            Ok(x)
        };
        let width = side(&r.width, "width", d.width)?;
        let height = side(&r.height, "height", d.height)?;
        if u64::from(width) * u64::from(height) > MAX_IMAGE_PIXELS {
            let at = r.height.as_ref().or(r.width.as_ref()).map(|h| self.at(h)).unwrap_or(Location::line(self.name, 1));
            return Err(SceneError::Invalid {
                at,
                message: format!(
                    "image of {width} × {height} = {} pixels is over the limit of {MAX_IMAGE_PIXELS} pixels",
                    u64::from(width) * u64::from(height)
                ),
            });
        }
        let background = r
            .background
            .as_ref()
            .map(|c| self.color(c, "background", f32::INFINITY))
            .transpose()?
            .unwrap_or(d.background);
        let wire_color = r.wire_color.as_ref().map(|c| self.color(c, "wire_color", f32::INFINITY)).transpose()?;
        Ok(RenderSettings {
            width,
            height,
            shading: r.shading.map_or(d.shading, shading_mode),
            flat_normal: match r.flat_normal {
                None => d.flat_normal,
                Some(FlatNormalName::Face) => FlatNormal::Face,
                Some(FlatNormalName::Provoking) => FlatNormal::ProvokingVertex,
            },
            cull_back_faces: r.cull.unwrap_or(d.cull_back_faces),
            background,
            wire_color,
            radiosity_tolerance: None,
            lights_stand_in_for_emitters: r
                .lights_stand_in_for_emitters
                .as_ref()
                .map_or(d.lights_stand_in_for_emitters, |b| *b.get_ref()),
        })
    }
}

/// Where a scene material came from (see [`load_from_with_sources`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MaterialSource {
    /// Declared in the scene file (`[material.NAME]`), or the default material.
    Scene,
    /// Read from the MTL files of the mesh of `[[object]]` number `object` (from 0; a model
    /// loaded alone is object 0), under its MTL name.
    Mtl {
        /// The object's index in the file.
        object: usize,
    },
}

// A mesh's MTL materials and the per-object table that replaces some of them,
// `materials = { MTL_NAME = "scene material" }` (docs/scene-format.md).
impl Validator<'_> {
    /// Adds the MTL materials `mtl` of mesh object `idx` (file `mesh_name`) to `materials`, except
    /// those its `materials` table replaces by declared ones, and returns the scene material of
    /// each MTL material in order. With `material` given, no MTL material is used (empty).
    fn mtl_materials(
        &mut self,
        idx: usize,
        s: &S<ObjectFile>,
        mesh_name: &str,
        mtl: Vec<NamedMaterial>,
        materials: &mut Vec<NamedMaterial>,
        by_name: &HashMap<String, usize>,
    ) -> Result<Vec<usize>> {
        let o = s.get_ref();
        let table = o.materials.as_ref();
        if o.material.is_some() {
            if let Some(t) = table {
                return Err(self.invalid(
                    t,
                    "give `material` (one material for the whole mesh) or `materials` (some of its MTL \
                     materials replaced), not both",
                ));
            }
            return Ok(Vec::new());
        }
        let mut replaced = HashMap::new();
        for (mtl_name, scene_name) in table.map(|t| t.get_ref().iter()).into_iter().flatten() {
            if !mtl.iter().any(|m| &m.name == mtl_name.get_ref()) {
                let known: Vec<String> = mtl.iter().map(|m| format!("`{}`", m.name)).collect();
                return Err(self.invalid(
                    mtl_name,
                    format!(
                        "`{}` is not a material of {mesh_name} (its faces use {})",
                        mtl_name.get_ref(),
                        known.join(", ")
                    ),
                ));
            }
            let target = self.material_ref(scene_name, by_name, materials)?;
            replaced.insert(mtl_name.get_ref().as_str(), target);
        }
        let mut index = Vec::with_capacity(mtl.len());
        for m in mtl {
            if let Some(&target) = replaced.get(m.name.as_str()) {
                index.push(target);
            } else {
                self.mtl_owners.push((materials.len(), idx));
                index.push(materials.len());
                materials.push(m);
            }
        }
        Ok(index)
    }

    /// `materials = {..}` replaces MTL materials, so it applies to meshes only.
    fn no_materials_table(&self, s: &S<ObjectFile>, shape: ShapeName) -> Result<()> {
        match &s.get_ref().materials {
            Some(t) => Err(self.invalid(
                t,
                format!(
                    "`materials` (MTL materials replaced) does not apply to shape `{}`; use `material`",
                    shape.name()
                ),
            )),
            None => Ok(()),
        }
    }
}

fn shading_mode(s: ShadingName) -> ShadingMode {
    match s {
        ShadingName::Wireframe => ShadingMode::Wireframe,
        ShadingName::Ambient => ShadingMode::Ambient,
        ShadingName::Flat => ShadingMode::Flat,
        ShadingName::Gouraud => ShadingMode::Gouraud,
        ShadingName::Phong => ShadingMode::Phong,
        ShadingName::Mixed => ShadingMode::Mixed,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A device of no stated length is read one byte past the limit, and the message says so
    /// in words (issue 28: it read "more than that, over the limit").
    #[test]
    fn a_file_of_no_stated_length_over_the_limit_is_refused_in_words() {
        let err = Fs.read(Path::new("/dev/zero")).unwrap_err();
        assert_eq!(err.kind(), std::io::ErrorKind::FileTooLarge);
        assert_eq!(
            err.to_string(),
            format!(
                "it states no length (a pipe or a device) and gave more than {MAX_INPUT_BYTES} bytes, over the limit \
                 of {MAX_INPUT_BYTES} bytes (1 GiB, illum_scene::MAX_INPUT_BYTES) for an input file"
            )
        );
    }
}
