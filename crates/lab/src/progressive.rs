//! The global methods for the lab's Web Worker: Whitted ray tracing, path tracing, radiosity and
//! the hybrid of radiosity and ray tracing of an exported scene, in steps, so that the worker can
//! post each result and stay responsive to a new job.
//!
//! Path tracing refines: each step adds [`SAMPLES_PER_STEP`] samples per pixel to a fixed-point
//! accumulator, and because `illum_pathtrace` keys its random numbers by (seed, pixel, sample)
//! and sums in fixed point, the image after N samples is bit for bit `illum render --shading path
//! --spp N`. Ray tracing traces [`RAYTRACE_ROWS_PER_STEP`] rows a step (each pixel depends only
//! on its own coordinates, so the bands make `illum render --shading raytrace`'s image); the rows
//! not yet traced show the background. Radiosity solves by progressive refinement (shooting,
//! `illum_radiosity::SolveSteps`): each step shoots for about [`RADIOSITY_STEP`] and shows the
//! partial solution with its ambient term, the step after convergence refines the elements; the
//! shots do not depend on how they are grouped, so the last image is `illum render --shading
//! radiosity --solver progressive`'s bit for bit. The hybrid shows the same steps of its
//! radiosity solution, then ray traces the specular part over the final one in one more step
//! (`--shading hybrid --solver progressive`).

use std::time::Duration;

use illum_core::Image;
use illum_core::color::{linear_to_srgb, to_unorm8};
use illum_pathtrace::{Accumulator, PathTracer, Region};
use illum_radiosity::{HybridRenderer, RadiosityOptions, SolutionRenderer, SolveSteps, Solver};
use illum_raytrace::Whitted;
use illum_scene::{NoProgress, Renderer, Scene};
use illum_trace::Geometry;

use crate::{LabError, LabFiles, MAX_TRIANGLES};

/// Path-tracing samples per pixel added by one step.
pub const SAMPLES_PER_STEP: u32 = 1;
/// Ray-tracing rows traced by one step.
pub const RAYTRACE_ROWS_PER_STEP: u32 = 16;
/// Radiosity elements before refinement (the CLI's default).
pub const RADIOSITY_ELEMENTS: usize = 2000;
/// About how long one radiosity step shoots (at least one shot) before the worker shows it.
pub const RADIOSITY_STEP: Duration = Duration::from_millis(40);

/// A global method.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Whitted ray tracing (`--shading raytrace`).
    Raytrace,
    /// Path tracing (`--shading path`).
    Path,
    /// Radiosity by progressive refinement (`--shading radiosity --solver progressive`).
    Radiosity,
    /// Radiosity, then ray tracing for the specular part (`--shading hybrid --solver progressive`).
    Hybrid,
}

impl Method {
    /// The method of that command-line name.
    ///
    /// # Errors
    /// An unknown name.
    pub fn from_name(name: &str) -> Result<Method, LabError> {
        match name {
            "raytrace" => Ok(Method::Raytrace),
            "path" => Ok(Method::Path),
            "radiosity" => Ok(Method::Radiosity),
            "hybrid" => Ok(Method::Hybrid),
            _ => Err(LabError::Invalid(format!("unknown global method `{name}` (raytrace, path, radiosity, hybrid)"))),
        }
    }
}

/// One job of the worker.
pub struct Progressive {
    scene: Scene,
    method: Method,
    spp: u32,
    geometry: Option<Geometry>,
    acc: Option<Accumulator>,
    /// Ray tracing: the image so far (rows below `samples` traced).
    traced: Option<Image>,
    /// Radiosity and hybrid: the solve so far.
    radiosity: Option<SolveSteps>,
    /// Path tracing: samples per pixel so far; ray tracing: rows so far.
    samples: u32,
    done: bool,
    rgba: Vec<u8>,
}

impl Progressive {
    /// Loads `main` from `files` for `method`; `spp` is the path tracer's target sample count.
    ///
    /// # Errors
    /// The loader's error, a lab limit, or an spp out of the path tracer's range.
    pub fn new(files: &LabFiles, main: &str, method: Method, spp: u32) -> Result<Progressive, LabError> {
        let (scene, _) = illum_scene::load_from(std::path::Path::new(main), files)?;
        let n = scene.n_triangles();
        if n > MAX_TRIANGLES {
            return Err(LabError::TooManyTriangles { name: main.to_owned(), n });
        }
        if method == Method::Path {
            PathTracer { spp, ..PathTracer::default() }.check().map_err(|e| LabError::Invalid(e.to_string()))?;
        }
        let radiosity = match method {
            Method::Radiosity | Method::Hybrid => {
                let options = radiosity_options(&scene);
                Some(SolveSteps::new(&scene, &options).map_err(|e| LabError::Invalid(e.to_string()))?)
            }
            Method::Raytrace | Method::Path => None,
        };
        let (w, h) = (scene.render.width as usize, scene.render.height as usize);
        Ok(Progressive {
            scene,
            method,
            spp,
            geometry: None,
            acc: None,
            traced: None,
            radiosity,
            samples: 0,
            done: false,
            rgba: vec![255; w * h * 4],
        })
    }

    /// Does one step; true once the image is final.
    ///
    /// # Errors
    /// Radiosity's error (a scene without emission, too many elements).
    pub fn step(&mut self) -> Result<bool, LabError> {
        if self.done {
            return Ok(true);
        }
        let image = match self.method {
            Method::Raytrace => {
                let geometry = self.geometry.get_or_insert_with(|| Geometry::new(&self.scene));
                let (w, h) = (self.scene.render.width, self.scene.render.height);
                let end = (self.samples + RAYTRACE_ROWS_PER_STEP).min(h);
                let (rows, _) = Whitted::default().render_rows(&self.scene, geometry, self.samples..end, &NoProgress);
                let background = self.scene.render.background;
                let image = self.traced.get_or_insert_with(|| Image::new(w, h, background));
                let (from, to) = (self.samples as usize * w as usize, end as usize * w as usize);
                image.pixels[from..to].copy_from_slice(&rows);
                self.samples = end;
                self.done = end >= h;
                image.clone()
            }
            Method::Radiosity | Method::Hybrid => {
                let steps = self.radiosity.as_mut().expect("made by new for these methods");
                let solved = steps.step(RADIOSITY_STEP).map_err(|e| LabError::Invalid(e.to_string()))?;
                let solution = steps.solution();
                self.done = solved;
                if solved && self.method == Method::Hybrid {
                    HybridRenderer::new(&solution).render(&self.scene, &NoProgress)
                } else {
                    SolutionRenderer::new(&solution).render(&self.scene, &NoProgress)
                }
            }
            Method::Path => {
                let geometry = self.geometry.get_or_insert_with(|| Geometry::new(&self.scene));
                let (w, h) = (self.scene.render.width, self.scene.render.height);
                let tracer = PathTracer { spp: self.spp, ..PathTracer::default() };
                let end = (self.samples + SAMPLES_PER_STEP).min(self.spp);
                let (pass, _) =
                    tracer.accumulate(&self.scene, geometry, Region::full(w, h), self.samples..end, &NoProgress);
                self.samples = end;
                let acc = self.acc.get_or_insert_with(|| Accumulator::new(w, h));
                acc.merge(&pass).map_err(|e| LabError::Invalid(e.to_string()))?;
                self.done = self.samples >= self.spp;
                acc.to_image(self.scene.render.background)
            }
        };
        self.encode(&image);
        Ok(self.done)
    }

    /// Samples per pixel so far (path tracing), rows so far (ray tracing), shots so far
    /// (radiosity and hybrid).
    #[must_use]
    pub fn samples(&self) -> u32 {
        match &self.radiosity {
            Some(steps) => steps.iterations(),
            None => self.samples,
        }
    }

    /// The image so far as RGBA, top row first, sRGB-encoded as `illum render --srgb` writes it
    /// (these methods compute radiance, which is meant to be seen through the sRGB curve).
    #[must_use]
    pub fn rgba(&self) -> &[u8] {
        &self.rgba
    }

    /// Width and height.
    #[must_use]
    pub fn size(&self) -> (u32, u32) {
        (self.scene.render.width, self.scene.render.height)
    }

    fn encode(&mut self, image: &Image) {
        for (px, c) in self.rgba.chunks_exact_mut(4).zip(&image.pixels) {
            let srgb = c.to_array().map(|x| to_unorm8(linear_to_srgb(if x.is_nan() { 0.0 } else { x })));
            px[..3].copy_from_slice(&srgb);
        }
    }
}

/// The radiosity options of the lab's worker: the CLI's defaults with the progressive solver,
/// to the scene's `[radiosity] tolerance` if it has one.
#[must_use]
pub fn radiosity_options(scene: &Scene) -> RadiosityOptions {
    let mut options = RadiosityOptions::for_scene(scene, RADIOSITY_ELEMENTS);
    options.solve.solver = Solver::Progressive;
    if let Some(t) = scene.render.radiosity_tolerance {
        options.solve.tolerance = t;
    }
    options
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Lab;

    fn small_sphere() -> (LabFiles, String) {
        let mut lab = Lab::lecture_sphere();
        lab.set_size(24, 20).unwrap();
        let mut files = LabFiles::new();
        files.insert("s.toml", lab.export_scene().into_bytes()).unwrap();
        (files, "s.toml".into())
    }

    #[test]
    fn path_tracing_in_steps_is_the_one_shot_render() {
        let (files, main) = small_sphere();
        let mut p = Progressive::new(&files, &main, Method::Path, 3).unwrap();
        assert!(!p.step().unwrap());
        assert_eq!(p.samples(), 1);
        assert!(!p.step().unwrap());
        assert!(p.step().unwrap());
        let (scene, _) = illum_scene::load_from(std::path::Path::new(&main), &files).unwrap();
        let once = PathTracer { spp: 3, ..PathTracer::default() }.render(&scene, &NoProgress);
        let want: Vec<u8> = once
            .pixels
            .iter()
            .flat_map(|c| c.to_array().map(|x| to_unorm8(linear_to_srgb(x))).into_iter().chain([255]))
            .collect();
        assert_eq!(p.rgba(), want);
    }

    #[test]
    fn ray_tracing_in_bands_is_the_one_shot_render_and_bad_options_are_refused() {
        let mut lab = Lab::lecture_sphere();
        lab.set_size(24, 40).unwrap();
        let mut files = LabFiles::new();
        files.insert("s.toml", lab.export_scene().into_bytes()).unwrap();
        let main = "s.toml".to_owned();
        let mut r = Progressive::new(&files, &main, Method::Raytrace, 1).unwrap();
        // 40 rows in bands of 16: two steps with rows still to trace, then the last.
        assert!(!r.step().unwrap());
        assert_eq!(r.samples(), 16);
        assert!(r.rgba()[24 * 16 * 4..].chunks(4).all(|p| p[..3] == r.rgba()[r.rgba().len() - 4..][..3]));
        assert!(!r.step().unwrap());
        assert!(r.step().unwrap());
        assert_eq!(r.samples(), 40);
        let (scene, _) = illum_scene::load_from(std::path::Path::new(&main), &files).unwrap();
        let once = Whitted::default().render(&scene, &NoProgress);
        let want: Vec<u8> = once
            .pixels
            .iter()
            .flat_map(|c| c.to_array().map(|x| to_unorm8(linear_to_srgb(x))).into_iter().chain([255]))
            .collect();
        assert_eq!(r.rgba(), want);
        assert!(r.rgba().chunks(4).any(|p| p[0] > 0));
        let (files, main) = small_sphere();
        assert!(Progressive::new(&files, &main, Method::Path, 0).is_err());
        assert!(Method::from_name("whitted").is_err());
    }

    /// A lamp over a floor and a shiny, slightly mirroring ball, with a point light for the
    /// hybrid's highlight.
    const LAMP_AND_BALL: &str = r#"
[camera]
eye = [0, 2, 4]
target = [0, 0.8, 0]
[[light]]
type = "point"
position = [1, 3, 2]
[material.floor]
k_d = 0.6
[material.lamp]
k_d = 0
emission = 5
[material.ball]
k_d = [0.5, 0.2, 0.2]
k_s = 0.5
shininess = 20
mirror = 0.3
[[object]]
shape = "plane"
cells = 2
material = "floor"
[[object]]
shape = "plane"
material = "lamp"
translate = [0, 2.5, 0]
scale = 0.3
rotate = { axis = [1, 0, 0], angle = 180 }
[[object]]
shape = "uv_sphere"
slices = 12
stacks = 6
material = "ball"
translate = [0, 0.8, 0]
scale = 0.8
[render]
width = 32
height = 24
"#;

    fn srgb8(image: &Image) -> Vec<u8> {
        image
            .pixels
            .iter()
            .flat_map(|c| c.to_array().map(|x| to_unorm8(linear_to_srgb(x))).into_iter().chain([255]))
            .collect()
    }

    #[test]
    fn radiosity_and_the_hybrid_in_steps_end_at_the_one_shot_renders() {
        let mut files = LabFiles::new();
        files.insert("r.toml", LAMP_AND_BALL.as_bytes().to_vec()).unwrap();
        let (scene, _) = illum_scene::load_from(std::path::Path::new("r.toml"), &files).unwrap();
        let once = illum_radiosity::solve(&scene, &radiosity_options(&scene), &NoProgress).unwrap();
        assert_eq!(once.info.solver, Solver::Progressive);
        let mut finals = Vec::new();
        for method in [Method::Radiosity, Method::Hybrid] {
            let mut p = Progressive::new(&files, "r.toml", method, 1).unwrap();
            let mut frames = Vec::new();
            while !p.step().unwrap() {
                frames.push(p.rgba().to_vec());
            }
            // At least one step of shots (shown with the ambient term), then the refining step.
            assert!(!frames.is_empty());
            assert_eq!(p.samples(), once.info.iterations, "{method:?}: every shot of the one-shot solve");
            let want = match method {
                Method::Hybrid => HybridRenderer::new(&once).render(&scene, &NoProgress),
                _ => SolutionRenderer::new(&once).render(&scene, &NoProgress),
            };
            assert_eq!(p.rgba(), srgb8(&want), "{method:?}: the last step is the one-shot render");
            assert_ne!(frames[0], p.rgba(), "{method:?}: the first step is a partial solution");
            finals.push(p.rgba().to_vec());
        }
        let differ = finals[0].chunks(4).zip(finals[1].chunks(4)).filter(|(a, b)| a != b).count();
        assert!(differ > 10, "the hybrid adds the ball's highlight and reflection ({differ} pixels)");
        // A scene with nothing emitting is refused with radiosity's message.
        let (files, main) = small_sphere();
        let err = Progressive::new(&files, &main, Method::Hybrid, 1).err().expect("no emitter");
        assert!(err.to_string().contains("emit"), "{err}");
    }
}
