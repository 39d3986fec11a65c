//! illum-lab: the shading lab's engine, the code behind the browser page of `illum lab`.
//!
//! A [`Lab`] holds a loaded scene, the user's edits (shading mode, lighting model, lights,
//! materials, an orbit of the camera, a split view) and the frame. It renders with the same
//! `illum_raster::render_into` as `illum render`, so the page shows the command line's pixels;
//! [`Lab::readout`] evaluates the illumination equation at one pixel, term by term, exactly as
//! the rasterizer did there; [`Lab::export_scene`] writes the edited scene in illum's scene
//! format, which `illum render` renders to the same image. Compiled to WebAssembly (by the
//! `illum` binary's build script, which embeds the page), [`web::WebLab`] and [`web::WebJob`]
//! are what the page sees, exported to JavaScript by the small hand-written ABI of `abi`
//! (docs/lab.md); natively it is an ordinary library, which is how its tests run. Single-threaded in the browser: rayon, which the
//! rasterizer uses, runs on the calling thread where threads are unsupported.
//!
//! ```
//! use illum_lab::Lab;
//! use illum_scene::ShadingMode;
//! let mut lab = Lab::lecture_sphere();
//! lab.set_mode(Some(ShadingMode::Phong));
//! lab.render();
//! let readout = lab.readout(256, 256).expect("the sphere covers the centre");
//! assert_eq!(readout.displayed, readout.total_rgb8());
//! ```

pub mod abi;
mod export;
mod files;
pub mod progressive;
mod readout;
pub mod web;

use illum_core::color::to_unorm8;
use illum_core::{Color, Mat3, Vec3};
use illum_lighting::{Light, LightingModel, Material};
use illum_raster::Framebuffer;
use illum_scene::{MaterialSource, NoProgress, Scene, SceneError, ShadingMode};

pub use files::{LabFiles, MAX_FILE_BYTES, MAX_FILES};
pub use readout::{LightReadout, Readout};

/// The most triangles a lab scene may hold: 2 M, a few hundred MB of wasm memory at most, and
/// the level-9 sphere (1 M) still fits.
pub const MAX_TRIANGLES: usize = 2_000_000;
/// The most lights the page edits (GL's GL_MAX_LIGHTS).
pub const MAX_LIGHTS: usize = 8;
/// The largest sphere subdivision level the level control offers (4 · 4⁹ = 1 M triangles).
pub const MAX_LEVEL: u32 = 9;
/// The largest image side the lab renders.
pub const MAX_SIDE: u32 = 2048;

/// The lecture sphere scene (scenes/01_lecture_sphere.toml), the page's first scene.
pub const LECTURE_SPHERE: &str = include_str!("../../../scenes/01_lecture_sphere.toml");
/// Its name, as the page and the exports call it.
pub const LECTURE_SPHERE_NAME: &str = "scenes/01_lecture_sphere.toml";

/// Why the lab refused something. Scene errors are the loader's own, naming file and line.
#[derive(Debug, thiserror::Error)]
pub enum LabError {
    /// The scene or model did not load.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// A file over [`MAX_FILE_BYTES`].
    #[error("{name}: {bytes} bytes, over the lab's limit of {MAX_FILE_BYTES} bytes (64 MiB) per file")]
    FileTooLarge {
        /// The file.
        name: String,
        /// Its size.
        bytes: usize,
    },
    /// More than [`MAX_FILES`] files at once.
    #[error("more than {MAX_FILES} files at once")]
    TooManyFiles,
    /// A scene over [`MAX_TRIANGLES`].
    #[error("{name}: {n} triangles, over the lab's limit of {MAX_TRIANGLES} triangles")]
    TooManyTriangles {
        /// The file.
        name: String,
        /// Its triangle count.
        n: usize,
    },
    /// Neither a scene file nor a model among the files.
    #[error("no scene file (.toml) or Wavefront model (.obj) among the files: {names}")]
    NoMainFile {
        /// The names given.
        names: String,
    },
    /// A value out of range or an unknown name.
    #[error("{0}")]
    Invalid(String),
}

/// What the scene file said about its objects, kept to write them back on export.
#[derive(Clone, Debug)]
pub(crate) struct Source {
    /// The main file's name (its folder is where relative mesh paths start).
    name: String,
    /// The `[[object]]` tables as written, or one mesh object for a model loaded alone.
    objects: Vec<toml::Table>,
    /// The names of the materials the file declares (the rest come from MTL files).
    declared: Vec<String>,
    /// Where each of the scene's materials came from (the file, or a mesh object's MTL files).
    materials: Vec<MaterialSource>,
    /// The materials as loaded, to tell which MTL materials were edited.
    loaded: Vec<Material>,
    /// Every file read, for reloading.
    pub(crate) files: LabFiles,
}

/// The orbit of the camera about its target, in radians, and a zoom factor on the distance.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Orbit {
    yaw: f32,
    pitch: f32,
    zoom: f32,
}

const NO_ORBIT: Orbit = Orbit { yaw: 0.0, pitch: 0.0, zoom: 1.0 };

/// The shading lab: a scene, its edits and its frame.
#[derive(Clone, Debug)]
pub struct Lab {
    scene: Scene,
    pub(crate) source: Source,
    mode: Option<ShadingMode>,
    orbit: Orbit,
    split: Option<(ShadingMode, u32)>,
    left: Framebuffer,
    right: Framebuffer,
    rgba: Vec<u8>,
    /// The scene the last frame was rendered from (orbit and mode applied).
    shown: Option<Scene>,
}

impl Lab {
    /// The lab on the lecture sphere (scenes/01_lecture_sphere.toml).
    ///
    /// # Panics
    /// Never: the bundled scene is tested to load.
    #[must_use]
    pub fn lecture_sphere() -> Lab {
        let mut files = LabFiles::new();
        files.insert(LECTURE_SPHERE_NAME, LECTURE_SPHERE.as_bytes().to_vec()).expect("a small file");
        Lab::load(files, LECTURE_SPHERE_NAME).expect("the bundled lecture sphere loads")
    }

    /// Loads `main` (a scene file or an OBJ model) from `files`, with the warnings.
    ///
    /// # Errors
    /// The loader's error naming file and line, or a lab limit.
    pub fn load(files: LabFiles, main: &str) -> Result<Lab, LabError> {
        Lab::load_with_warnings(files, main).map(|(lab, _)| lab)
    }

    /// As [`Lab::load`], also returning the loader's warnings as text.
    ///
    /// # Errors
    /// The loader's error naming file and line, or a lab limit.
    pub fn load_with_warnings(files: LabFiles, main: &str) -> Result<(Lab, Vec<String>), LabError> {
        let (scene, warnings, materials) = illum_scene::load_from_with_sources(std::path::Path::new(main), &files)?;
        let n = scene.n_triangles();
        if n > MAX_TRIANGLES {
            return Err(LabError::TooManyTriangles { name: main.to_owned(), n });
        }
        let text = files.read_text(main);
        let (objects, declared) = export::source_objects(main, &text);
        let loaded = scene.materials.iter().map(|m| m.material).collect();
        let source = Source { name: main.to_owned(), objects, declared, materials, loaded, files };
        let (w, h) = (scene.render.width.min(MAX_SIDE), scene.render.height.min(MAX_SIDE));
        let mut lab = Lab {
            scene,
            source,
            mode: None,
            orbit: NO_ORBIT,
            split: None,
            left: Framebuffer::new(1, 1, Color::BLACK),
            right: Framebuffer::new(1, 1, Color::BLACK),
            rgba: Vec::new(),
            shown: None,
        };
        lab.set_size(w, h)?;
        Ok((lab, warnings.iter().map(ToString::to_string).collect()))
    }

    /// The scene as edited (the orbit not applied).
    #[must_use]
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The main file's name.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.source.name
    }

    /// Sets the shading mode for every object (as `illum render --shading`), or `None` for the
    /// scene's own modes.
    pub fn set_mode(&mut self, mode: Option<ShadingMode>) {
        self.mode = mode;
    }

    /// The mode set by [`Lab::set_mode`].
    #[must_use]
    pub fn mode(&self) -> Option<ShadingMode> {
        self.mode
    }

    /// Shows `right` to the right of column `divider` (from the left) and the main mode to its
    /// left; `None` shows one mode.
    pub fn set_split(&mut self, split: Option<(ShadingMode, u32)>) {
        self.split = split;
    }

    /// Sets the image size.
    ///
    /// # Errors
    /// A side of 0 or over [`MAX_SIDE`].
    pub fn set_size(&mut self, width: u32, height: u32) -> Result<(), LabError> {
        if !(1..=MAX_SIDE).contains(&width) || !(1..=MAX_SIDE).contains(&height) {
            return Err(LabError::Invalid(format!(
                "image size {width}×{height}: each side must be between 1 and {MAX_SIDE} pixels in the lab"
            )));
        }
        self.scene.render.width = width;
        self.scene.render.height = height;
        self.left = Framebuffer::new(width, height, Color::BLACK);
        self.right = Framebuffer::new(width, height, Color::BLACK);
        self.rgba = vec![255; width as usize * height as usize * 4];
        self.shown = None;
        Ok(())
    }

    /// Replaces the lighting model by a preset (`phong`, `blinn`, `opengl`), keeping the global
    /// ambient light.
    ///
    /// # Errors
    /// An unknown name.
    pub fn set_model(&mut self, name: &str) -> Result<(), LabError> {
        let model = match name {
            "phong" => LightingModel::lecture_phong(),
            "blinn" => LightingModel::lecture_blinn(),
            "opengl" => LightingModel::opengl(),
            _ => return Err(LabError::Invalid(format!("unknown lighting model `{name}` (phong, blinn, opengl)"))),
        };
        self.scene.lighting = LightingModel { ambient: self.scene.lighting.ambient, ..model };
        Ok(())
    }

    /// The preset the lighting model equals (`phong`, `blinn`, `opengl`), ambient aside, or
    /// `None` for a scene file's own mix of options.
    #[must_use]
    pub fn model(&self) -> Option<&'static str> {
        let m = LightingModel { ambient: Color::BLACK, ..self.scene.lighting };
        [
            ("phong", LightingModel::lecture_phong()),
            ("blinn", LightingModel::lecture_blinn()),
            ("opengl", LightingModel::opengl()),
        ]
        .into_iter()
        .find(|(_, preset)| LightingModel { ambient: Color::BLACK, ..*preset } == m)
        .map(|(name, _)| name)
    }

    /// Sets the global ambient light L_a.
    ///
    /// # Errors
    /// A negative or non-finite component.
    pub fn set_global_ambient(&mut self, ambient: Color) -> Result<(), LabError> {
        check_intensity(ambient, "global ambient")?;
        self.scene.lighting.ambient = ambient;
        Ok(())
    }

    /// Replaces light `idx` (or adds one at `idx == len`).
    ///
    /// # Errors
    /// An index past the end, a ninth light, or a value the scene format would refuse.
    pub fn set_light(&mut self, idx: usize, light: Light) -> Result<(), LabError> {
        check_light(&light)?;
        match idx.cmp(&self.scene.lights.len()) {
            std::cmp::Ordering::Less => self.scene.lights[idx] = light,
            std::cmp::Ordering::Equal if idx < MAX_LIGHTS => self.scene.lights.push(light),
            std::cmp::Ordering::Equal => {
                return Err(LabError::Invalid(format!("at most {MAX_LIGHTS} lights (GL_MAX_LIGHTS)")));
            }
            std::cmp::Ordering::Greater => return Err(LabError::Invalid(format!("no light {idx}"))),
        }
        Ok(())
    }

    /// Removes light `idx`.
    ///
    /// # Errors
    /// No such light.
    pub fn remove_light(&mut self, idx: usize) -> Result<(), LabError> {
        if idx >= self.scene.lights.len() {
            return Err(LabError::Invalid(format!("no light {idx}")));
        }
        self.scene.lights.remove(idx);
        Ok(())
    }

    /// Replaces material `idx`'s local-model coefficients (k_a, k_d, k_s, shininess, emission).
    ///
    /// # Errors
    /// No such material, or a value out of the scene format's ranges.
    pub fn set_material(&mut self, idx: usize, m: Material) -> Result<(), LabError> {
        let Some(named) = self.scene.materials.get_mut(idx) else {
            return Err(LabError::Invalid(format!("no material {idx}")));
        };
        for (c, what) in [(m.k_a, "k_a"), (m.k_d, "k_d"), (m.k_s, "k_s")] {
            if !c.to_array().iter().all(|x| (0.0..=1.0).contains(x)) {
                return Err(LabError::Invalid(format!("{what} must be in [0, 1], got {:?}", c.to_array())));
            }
        }
        if !(0.0..=illum_scene::MAX_SHININESS).contains(&m.shininess) {
            return Err(LabError::Invalid(format!(
                "shininess must be in [0, {}], got {}",
                illum_scene::MAX_SHININESS,
                m.shininess
            )));
        }
        check_intensity(m.emission, "emission")?;
        let old = &mut named.material;
        *old = Material { k_a: m.k_a, k_d: m.k_d, k_s: m.k_s, shininess: m.shininess, emission: m.emission, ..*old };
        Ok(())
    }

    /// Sets the subdivision level of every `shape = "sphere"` object and reloads the scene with
    /// the edits so far.
    ///
    /// # Errors
    /// A level over [`MAX_LEVEL`], or a scene without a sphere.
    pub fn set_level(&mut self, level: u32) -> Result<(), LabError> {
        if level > MAX_LEVEL {
            return Err(LabError::Invalid(format!(
                "sphere level {level} is over the lab's limit of {MAX_LEVEL} (4·4^{MAX_LEVEL} triangles)"
            )));
        }
        let mut objects = self.source.objects.clone();
        let mut any = false;
        for o in &mut objects {
            if o.get("shape").and_then(toml::Value::as_str) == Some("sphere") {
                o.insert("level".into(), toml::Value::Integer(level.into()));
                any = true;
            }
        }
        if !any {
            return Err(LabError::Invalid("this scene has no sphere (shape = \"sphere\") to subdivide".into()));
        }
        let text = export::scene_toml(&self.shown_scene(), &objects, &self.source);
        let mut files = self.source.files.clone();
        let name = export::toml_name(&self.source.name);
        files.insert(&name, text.into_bytes())?;
        let mut lab = Lab::load(files, &name)?;
        lab.mode = self.mode;
        lab.split = self.split;
        *self = lab;
        Ok(())
    }

    /// Turns the camera about its target: `yaw` about the up axis, `pitch` about the camera's
    /// right axis (radians, pitch kept within ±85°), the distance scaled by `zoom`.
    pub fn orbit(&mut self, yaw: f32, pitch: f32, zoom: f32) {
        let o = &mut self.orbit;
        o.yaw += yaw;
        o.pitch = (o.pitch + pitch).clamp(-85f32.to_radians(), 85f32.to_radians());
        o.zoom = (o.zoom * zoom).clamp(0.05, 20.0);
    }

    /// Back to the scene's own camera.
    pub fn reset_view(&mut self) {
        self.orbit = NO_ORBIT;
    }

    /// The scene as the next frame shows it: the orbit applied to the camera, and the mode (if
    /// set) replacing the scene's and every object's own, as `illum render --shading` does.
    #[must_use]
    pub fn shown_scene(&self) -> Scene {
        let mut s = self.scene.clone();
        if self.orbit != NO_ORBIT {
            let c = &mut s.camera;
            let offset = c.eye - c.target;
            let up = c.up.normalize_or(Vec3::Y);
            let right = offset.cross(up).try_normalize().unwrap_or(Vec3::X);
            let turn = Mat3::from_axis_angle(up, self.orbit.yaw) * Mat3::from_axis_angle(right, -self.orbit.pitch);
            let offset = turn * offset * self.orbit.zoom;
            let d0 = (c.eye - c.target).length();
            let d = offset.length();
            c.eye = c.target + offset;
            // Keep the near and far planes around the target as they were.
            c.near = (c.near + d - d0).max(d * 1e-3);
            c.far = (c.far + d - d0).max(c.near * 1.001);
        }
        if let Some(mode) = self.mode {
            s.render.shading = mode;
            for o in &mut s.objects {
                o.shading = None;
            }
        }
        s
    }

    /// Renders the frame into [`Lab::rgba`].
    pub fn render(&mut self) {
        let shown = self.shown_scene();
        illum_raster::render_into(&shown, &mut self.left, &NoProgress);
        let split = self.split.map(|(mode, divider)| {
            let mut right = shown.clone();
            right.render.shading = mode;
            for o in &mut right.objects {
                o.shading = None;
            }
            illum_raster::render_into(&right, &mut self.right, &NoProgress);
            divider
        });
        let (w, h) = (self.left.width as usize, self.left.height as usize);
        for row in 0..h {
            // The framebuffer's row 0 is the bottom one (GL's window coordinates).
            let fb_row = (h - 1 - row) * w;
            for x in 0..w {
                let from_right = split.is_some_and(|d| x as u32 >= d);
                let c = if from_right { self.right.color[fb_row + x] } else { self.left.color[fb_row + x] };
                let o = (row * w + x) * 4;
                self.rgba[o..o + 3].copy_from_slice(&c.to_array().map(to_unorm8));
            }
        }
        self.shown = Some(shown);
    }

    /// The last frame as 8-bit RGBA, top row first: the values `illum render` writes to its PNG.
    #[must_use]
    pub fn rgba(&self) -> &[u8] {
        &self.rgba
    }

    /// Width and height of the frame.
    #[must_use]
    pub fn size(&self) -> (u32, u32) {
        (self.scene.render.width, self.scene.render.height)
    }

    /// The illumination equation at pixel (`x`, `y`) of the last frame (from the top left),
    /// term by term, as the rasterizer evaluated it there; `None` on the background, on a
    /// wireframe, or before the first frame.
    #[must_use]
    pub fn readout(&self, x: u32, y: u32) -> Option<Readout> {
        let shown = self.shown.as_ref()?;
        let (w, h) = self.size();
        if x >= w || y >= h {
            return None;
        }
        let mut scene = shown.clone();
        if let Some((mode, divider)) = self.split
            && x >= divider
        {
            scene.render.shading = mode;
            for o in &mut scene.objects {
                o.shading = None;
            }
        }
        let o = ((y * w + x) * 4) as usize;
        let displayed = [self.rgba[o], self.rgba[o + 1], self.rgba[o + 2]];
        readout::at(&scene, x, h - 1 - y, displayed)
    }

    /// The edited scene (orbit and mode applied) in illum's scene format: `illum render` of it
    /// gives the frame the lab shows (without the split). Edited MTL materials are declared
    /// under new names and put on their meshes with `materials = {..}`.
    #[must_use]
    pub fn export_scene(&self) -> String {
        export::scene_toml(&self.shown_scene(), &self.source.objects, &self.source)
    }

    /// The MTL materials edited so far, by name, with the names the export declares them under.
    #[must_use]
    pub fn edited_mtl_materials(&self) -> Vec<(String, String)> {
        export::mtl_edits(&self.scene, &self.source.objects, &self.source)
            .0
            .into_iter()
            .map(|(mtl, named)| (mtl, named.name))
            .collect()
    }
}

impl LabFiles {
    /// The text of `name`, empty if absent or not UTF-8 (the loader has read it already).
    fn read_text(&self, name: &str) -> String {
        use illum_scene::FileSource;
        self.read(std::path::Path::new(name)).ok().and_then(|b| String::from_utf8(b).ok()).unwrap_or_default()
    }
}

fn check_intensity(c: Color, what: &str) -> Result<(), LabError> {
    if c.to_array().iter().all(|x| x.is_finite() && *x >= 0.0) {
        Ok(())
    } else {
        Err(LabError::Invalid(format!("{what} must be finite and non-negative, got {:?}", c.to_array())))
    }
}

/// The checks the scene loader makes on a light, so that an exported scene loads.
fn check_light(light: &Light) -> Result<(), LabError> {
    check_intensity(light.ambient, "light ambient")?;
    check_intensity(light.diffuse, "light diffuse")?;
    check_intensity(light.specular, "light specular")?;
    let p = light.position;
    if !p.is_finite() || p.truncate().abs().max_element() > illum_scene::MAX_COORDINATE {
        return Err(LabError::Invalid(format!("light position {:?} must be finite and within ±1e15", p.to_array())));
    }
    if p.w == 0.0 && p.truncate().length() == 0.0 {
        return Err(LabError::Invalid("a distant light's direction must not be the zero vector".into()));
    }
    let a = light.attenuation;
    let abc = [a.constant, a.linear, a.quadratic];
    if abc.iter().any(|x| !x.is_finite() || *x < 0.0) || abc == [0.0; 3] {
        return Err(LabError::Invalid(format!(
            "attenuation [a, b, c] must be finite, non-negative and not all zero, got {abc:?}"
        )));
    }
    if let Some(s) = light.spot {
        let cutoff = s.cutoff().to_degrees();
        if !(0.0..=90.0).contains(&cutoff) {
            return Err(LabError::Invalid(format!("spot cutoff must be in [0°, 90°] (or no cone), got {cutoff}°")));
        }
        if !(0.0..=illum_scene::MAX_SPOT_EXPONENT).contains(&s.exponent()) {
            return Err(LabError::Invalid(format!("spot exponent must be in [0, 128], got {}", s.exponent())));
        }
        if s.direction().length() == 0.0 || !s.direction().is_finite() {
            return Err(LabError::Invalid("the spot direction must not be the zero vector".into()));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;
