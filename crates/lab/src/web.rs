//! The lab as the page sees it: [`WebLab`] and [`WebJob`], whose methods take and return plain
//! numbers, strings and byte arrays, and fail with a [`LabError`] whose message names file and
//! line. The `abi` module exports them to JavaScript over handles and byte buffers;
//! web/illum_lab.js gives the page the same classes back, the errors as JavaScript `Error`s.
//!
//! Lights and materials cross as flat arrays of numbers, laid out as [`LIGHT_FIELDS`] and
//! [`MATERIAL_FIELDS`] say; web/lab.js names them once.

use illum_core::{Color, Vec3, Vec4};
use illum_lighting::{Attenuation, Light, Material, Spot};
use illum_scene::ShadingMode;

use crate::{Lab, LabError, LabFiles};

/// The layout of a light as numbers: kind (0 point, 1 spot, 2 distant), x, y, z (position, or
/// for a distant light the direction it travels in, as scene files write it), ambient r g b,
/// diffuse r g b, specular r g b, attenuation a b c, spot direction x y z, cutoff (degrees,
/// 180 for no cone), exponent.
pub const LIGHT_FIELDS: usize = 21;
/// The layout of a material as numbers: k_a r g b, k_d r g b, k_s r g b, shininess, emission
/// r g b.
pub const MATERIAL_FIELDS: usize = 13;

fn color(v: &[f32]) -> Color {
    Color::new(v[0], v[1], v[2])
}

/// A light from its numbers.
///
/// # Errors
/// The wrong count or an unknown kind.
pub fn light_from_numbers(v: &[f32]) -> Result<Light, LabError> {
    if v.len() != LIGHT_FIELDS {
        return Err(LabError::Invalid(format!("a light has {LIGHT_FIELDS} numbers, got {}", v.len())));
    }
    let xyz = Vec3::new(v[1], v[2], v[3]);
    let spot_dir = Vec3::new(v[16], v[17], v[18]);
    let (cutoff, exponent) = (v[19], v[20]);
    let position = match v[0] as u32 {
        0 | 1 => xyz.extend(1.0),
        2 => (-xyz.normalize_or_zero()).extend(0.0),
        k => return Err(LabError::Invalid(format!("unknown light kind {k} (0 point, 1 spot, 2 distant)"))),
    };
    let cone = match v[0] as u32 {
        0 => false,
        1 => true,
        _ => cutoff != 180.0,
    };
    if cone && !(0.0..=90.0).contains(&cutoff) {
        return Err(LabError::Invalid(format!("spot cutoff must be in [0°, 90°], got {cutoff}°")));
    }
    let spot = cone.then(|| Spot::new(spot_dir.normalize_or_zero(), cutoff.to_radians(), exponent));
    Ok(Light {
        position,
        ambient: color(&v[4..7]),
        diffuse: color(&v[7..10]),
        specular: color(&v[10..13]),
        attenuation: Attenuation { constant: v[13], linear: v[14], quadratic: v[15] },
        spot,
    })
}

/// A light's numbers.
#[must_use]
pub fn light_numbers(l: &Light) -> Vec<f32> {
    let p: Vec4 = l.position;
    let (kind, xyz) = match l.kind() {
        illum_lighting::LightKind::Point => (0.0, p.truncate() / p.w),
        illum_lighting::LightKind::Spot => (1.0, p.truncate() / p.w),
        illum_lighting::LightKind::Distant => (2.0, -p.truncate()),
    };
    let (dir, cutoff, exponent) =
        l.spot.map_or((Vec3::NEG_Z, 180.0, 0.0), |s| (s.direction(), s.cutoff().to_degrees(), s.exponent()));
    let mut v = vec![kind, xyz.x, xyz.y, xyz.z];
    for c in [l.ambient, l.diffuse, l.specular] {
        v.extend(c.to_array());
    }
    v.extend([
        l.attenuation.constant,
        l.attenuation.linear,
        l.attenuation.quadratic,
        dir.x,
        dir.y,
        dir.z,
        cutoff,
        exponent,
    ]);
    v
}

/// A material's numbers.
#[must_use]
pub fn material_numbers(m: &Material) -> Vec<f32> {
    let mut v = Vec::with_capacity(MATERIAL_FIELDS);
    for c in [m.k_a, m.k_d, m.k_s] {
        v.extend(c.to_array());
    }
    v.push(m.shininess);
    v.extend(m.emission.to_array());
    v
}

fn mode(name: &str) -> Result<Option<ShadingMode>, LabError> {
    if name == "scene" {
        return Ok(None);
    }
    ShadingMode::from_name(name).map(Some).ok_or_else(|| {
        LabError::Invalid(format!(
            "unknown shading mode `{name}` (scene, wireframe, ambient, flat, gouraud, phong, mixed)"
        ))
    })
}

/// The lab as the page sees it: the current lab, and files staged for the next load.
pub struct WebLab {
    lab: Lab,
    staged: LabFiles,
}

impl Default for WebLab {
    fn default() -> WebLab {
        WebLab::new()
    }
}

impl WebLab {
    /// The lab on the lecture sphere.
    #[must_use]
    pub fn new() -> WebLab {
        WebLab { lab: Lab::lecture_sphere(), staged: LabFiles::new() }
    }

    /// Stages a file for [`WebLab::load`].
    ///
    /// # Errors
    /// A file over the size limit.
    pub fn stage(&mut self, name: &str, bytes: Vec<u8>) -> Result<(), LabError> {
        self.staged.insert(name, bytes)
    }

    /// Forgets the staged files.
    pub fn unstage(&mut self) {
        self.staged = LabFiles::new();
    }

    /// Loads the staged files (`main`, or if empty the first scene file, else the first model)
    /// and returns the warnings, one a line. On an error nothing changes but the staging.
    ///
    /// # Errors
    /// The loader's message, naming file and line.
    pub fn load(&mut self, main: &str) -> Result<String, LabError> {
        let files = std::mem::take(&mut self.staged);
        let main = if main.is_empty() {
            files
                .main_file()
                .ok_or_else(|| LabError::NoMainFile { names: files.names().collect::<Vec<_>>().join(", ") })?
        } else {
            main.to_owned()
        };
        let (mut lab, warnings) = Lab::load_with_warnings(files, &main)?;
        lab.set_mode(self.lab.mode());
        self.lab = lab;
        Ok(warnings.join("\n"))
    }

    /// The main file's name.
    pub fn name(&self) -> String {
        self.lab.name().to_owned()
    }

    /// Triangles in the scene.
    pub fn n_triangles(&self) -> u32 {
        self.lab.scene().n_triangles() as u32
    }

    /// Sets the shading mode (`scene` for the scene's own).
    ///
    /// # Errors
    /// An unknown name.
    pub fn set_mode(&mut self, name: &str) -> Result<(), LabError> {
        self.lab.set_mode(mode(name)?);
        Ok(())
    }

    /// Splits the view: `right` (a mode, or empty for no split) right of column `divider`.
    ///
    /// # Errors
    /// An unknown mode.
    pub fn set_split(&mut self, right: &str, divider: u32) -> Result<(), LabError> {
        let split = if right.is_empty() { None } else { Some((mode(right)?.unwrap_or(ShadingMode::Phong), divider)) };
        self.lab.set_split(split);
        Ok(())
    }

    /// Sets the lighting model preset.
    ///
    /// # Errors
    /// An unknown name.
    pub fn set_model(&mut self, name: &str) -> Result<(), LabError> {
        self.lab.set_model(name)
    }

    /// The lighting model's preset name, or an empty string for a mix of its own.
    pub fn model(&self) -> String {
        self.lab.model().unwrap_or_default().to_owned()
    }

    /// The global ambient light.
    pub fn global_ambient(&self) -> Vec<f32> {
        self.lab.scene().lighting.ambient.to_array().to_vec()
    }

    /// Sets the global ambient light.
    ///
    /// # Errors
    /// A negative value.
    pub fn set_global_ambient(&mut self, r: f32, g: f32, b: f32) -> Result<(), LabError> {
        self.lab.set_global_ambient(Color::new(r, g, b))
    }

    /// The number of lights.
    pub fn n_lights(&self) -> u32 {
        self.lab.scene().lights.len() as u32
    }

    /// Light `idx` as numbers ([`LIGHT_FIELDS`]).
    pub fn light(&self, idx: u32) -> Vec<f32> {
        self.lab.scene().lights.get(idx as usize).map(light_numbers).unwrap_or_default()
    }

    /// Sets (or at the end, adds) light `idx`.
    ///
    /// # Errors
    /// A value out of range, or a ninth light.
    pub fn set_light(&mut self, idx: u32, numbers: &[f32]) -> Result<(), LabError> {
        let light = light_from_numbers(numbers)?;
        self.lab.set_light(idx as usize, light)
    }

    /// Removes light `idx`.
    ///
    /// # Errors
    /// No such light.
    pub fn remove_light(&mut self, idx: u32) -> Result<(), LabError> {
        self.lab.remove_light(idx as usize)
    }

    /// The material names, one a line.
    pub fn material_names(&self) -> String {
        self.lab.scene().materials.iter().map(|m| m.name.as_str()).collect::<Vec<_>>().join("\n")
    }

    /// Material `idx` as numbers ([`MATERIAL_FIELDS`]).
    pub fn material(&self, idx: u32) -> Vec<f32> {
        self.lab.scene().materials.get(idx as usize).map(|m| material_numbers(&m.material)).unwrap_or_default()
    }

    /// Sets material `idx`'s local-model coefficients.
    ///
    /// # Errors
    /// A value out of range.
    pub fn set_material(&mut self, idx: u32, v: &[f32]) -> Result<(), LabError> {
        if v.len() != MATERIAL_FIELDS {
            return Err(LabError::Invalid(format!("a material has {MATERIAL_FIELDS} numbers, got {}", v.len())));
        }
        let m = Material {
            k_a: color(&v[0..3]),
            k_d: color(&v[3..6]),
            k_s: color(&v[6..9]),
            shininess: v[9],
            emission: color(&v[10..13]),
            ..Material::default()
        };
        self.lab.set_material(idx as usize, m)
    }

    /// Sets the sphere subdivision level.
    ///
    /// # Errors
    /// A level over the limit, or no sphere.
    pub fn set_level(&mut self, level: u32) -> Result<(), LabError> {
        self.lab.set_level(level)
    }

    /// Sets the image size.
    ///
    /// # Errors
    /// A side over the limit.
    pub fn set_size(&mut self, width: u32, height: u32) -> Result<(), LabError> {
        self.lab.set_size(width, height)
    }

    /// Turns the camera (radians) and zooms.
    pub fn orbit(&mut self, yaw: f32, pitch: f32, zoom: f32) {
        self.lab.orbit(yaw, pitch, zoom);
    }

    /// Back to the scene's camera.
    pub fn reset_view(&mut self) {
        self.lab.reset_view();
    }

    /// Renders a frame.
    pub fn render(&mut self) {
        self.lab.render();
    }

    /// The frame's width.
    pub fn width(&self) -> u32 {
        self.lab.size().0
    }

    /// The frame's height.
    pub fn height(&self) -> u32 {
        self.lab.size().1
    }

    /// The frame as RGBA bytes, top row first.
    #[must_use]
    pub fn rgba(&self) -> &[u8] {
        self.lab.rgba()
    }

    /// The readout at pixel (`x`, `y`) from the top left, as JSON, or an empty string.
    pub fn readout(&self, x: u32, y: u32) -> String {
        self.lab.readout(x, y).map(|r| r.to_json()).unwrap_or_default()
    }

    /// The scene in illum's scene format.
    pub fn export_scene(&self) -> String {
        self.lab.export_scene()
    }

    /// The MTL materials edited so far, one a line: its MTL name, a tab, and the name the
    /// exported scene declares it under, for the page's note.
    pub fn edited_mtl_materials(&self) -> String {
        self.lab.edited_mtl_materials().iter().map(|(mtl, to)| format!("{mtl}\t{to}")).collect::<Vec<_>>().join("\n")
    }

    /// The exported scene's file name.
    pub fn export_name(&self) -> String {
        let name = crate::export::toml_name(self.lab.name());
        let stem = std::path::Path::new(&name).file_stem().map_or("scene".into(), |s| s.to_string_lossy().into_owned());
        format!("{stem}-lab.toml")
    }
    /// The name the exported scene takes among the source files (the main file's, or the
    /// model's with `.toml`), so that its relative paths resolve.
    pub fn export_path(&self) -> String {
        crate::export::toml_name(self.lab.name())
    }

    /// The files the scene was loaded from, one name a line.
    pub fn source_names(&self) -> String {
        self.lab.source.files.names().collect::<Vec<_>>().join("\n")
    }

    /// The bytes of source file `name` (empty if there is none).
    pub fn source_file(&self, name: &str) -> Vec<u8> {
        use illum_scene::FileSource;
        self.lab.source.files.read(std::path::Path::new(name)).unwrap_or_default()
    }
}

/// A global-method job for the lab's worker (web/worker.js): files staged, then started, then
/// stepped until done.
pub struct WebJob {
    files: LabFiles,
    job: Option<crate::progressive::Progressive>,
}

impl Default for WebJob {
    fn default() -> WebJob {
        WebJob::new()
    }
}

impl WebJob {
    /// No files, no job.
    #[must_use]
    pub fn new() -> WebJob {
        WebJob { files: LabFiles::new(), job: None }
    }

    /// Stages a file.
    ///
    /// # Errors
    /// A file over the size limit.
    pub fn stage(&mut self, name: &str, bytes: Vec<u8>) -> Result<(), LabError> {
        self.files.insert(name, bytes)
    }

    /// Loads `main` for `method` (`raytrace`, `path`, `radiosity`, `hybrid`) with `spp` path samples.
    ///
    /// # Errors
    /// The loader's error or a bad option.
    pub fn start(&mut self, main: &str, method: &str, spp: u32) -> Result<(), LabError> {
        let method = crate::progressive::Method::from_name(method)?;
        self.job = Some(crate::progressive::Progressive::new(&self.files, main, method, spp)?);
        Ok(())
    }

    /// One step; true when the image is final.
    ///
    /// # Errors
    /// Not started, or the method's error.
    pub fn step(&mut self) -> Result<bool, LabError> {
        let job = self.job.as_mut().ok_or_else(|| LabError::Invalid("no job started".into()))?;
        job.step()
    }

    /// The image so far, RGBA, sRGB-encoded (empty before [`WebJob::start`]).
    #[must_use]
    pub fn rgba(&self) -> &[u8] {
        self.job.as_ref().map_or(&[], |j| j.rgba())
    }

    /// Width of the image.
    pub fn width(&self) -> u32 {
        self.job.as_ref().map_or(0, |j| j.size().0)
    }

    /// Height of the image.
    pub fn height(&self) -> u32 {
        self.job.as_ref().map_or(0, |j| j.size().1)
    }

    /// Samples per pixel (path), rows (ray tracing) or shots (radiosity, hybrid) so far.
    pub fn samples(&self) -> u32 {
        self.job.as_ref().map_or(0, crate::progressive::Progressive::samples)
    }
}
