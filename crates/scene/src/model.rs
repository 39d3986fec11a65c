//! The scene model: camera, lights, materials, objects and render settings.

use std::sync::Arc;

use illum_core::mesh::Bounds;
use illum_core::{Color, Mat4, Mesh, Vec3, shapes};
use illum_lighting::{ColorMaterial, Light, LightingModel, Material};

use crate::{Camera, Projection};

/// The largest image side accepted, in pixels.
pub const MAX_IMAGE_SIDE: u32 = 16_384;
/// The largest image accepted, in pixels (width × height): 64 M pixels, 768 MiB of f32 RGB.
pub const MAX_IMAGE_PIXELS: u64 = 1 << 26;

/// How surfaces are shaded (lecture 6.5, "Rendering Options").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ShadingMode {
    /// Edges only.
    Wireframe,
    /// The ambient term only (emission + k_a times the ambient light): flat silhouettes.
    Ambient,
    /// One colour per face (see [`FlatNormal`] for which normal).
    Flat,
    /// Lit at the vertices, colours interpolated (Gouraud 1971).
    Gouraud,
    /// Normals interpolated, lit at every pixel (Phong 1975).
    Phong,
    /// The lecture's rule: Gouraud for non-specular objects (k_s = 0), Phong for specular ones;
    /// an object's own `shading` overrides it.
    Mixed,
}

impl ShadingMode {
    /// Every mode, in the lecture's order.
    pub const ALL: [ShadingMode; 6] = [
        ShadingMode::Wireframe,
        ShadingMode::Ambient,
        ShadingMode::Flat,
        ShadingMode::Gouraud,
        ShadingMode::Phong,
        ShadingMode::Mixed,
    ];

    /// The name used on the command line and in scene files.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            ShadingMode::Wireframe => "wireframe",
            ShadingMode::Ambient => "ambient",
            ShadingMode::Flat => "flat",
            ShadingMode::Gouraud => "gouraud",
            ShadingMode::Phong => "phong",
            ShadingMode::Mixed => "mixed",
        }
    }

    /// The mode of that name, if any.
    #[must_use]
    pub fn from_name(name: &str) -> Option<ShadingMode> {
        ShadingMode::ALL.into_iter().find(|m| m.name() == name)
    }
}

/// Which normal flat shading lights a face with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FlatNormal {
    /// The face normal by cross product, lit at the face's centroid (the lecture's flat shading).
    Face,
    /// The normal and position of the face's last vertex (GL's provoking vertex for triangles,
    /// GL 2.1 §2.14.7), which is what `glShadeModel(GL_FLAT)` shows.
    ProvokingVertex,
}

/// A mesh placed in the scene.
#[derive(Clone, Debug)]
pub struct Object {
    /// Name for messages and `illum info`.
    pub name: String,
    /// The mesh in object space (shared between instances).
    pub mesh: Arc<Mesh>,
    /// World from object.
    pub transform: Mat4,
    /// Index into [`Scene::materials`] of the front material.
    pub material: usize,
    /// Index of the back material for two-sided lighting; `None` uses the front one.
    pub back_material: Option<usize>,
    /// Overrides the scene's shading mode for this object.
    pub shading: Option<ShadingMode>,
    /// Per-vertex colours (if the mesh has them) replace these material parameters.
    pub color_material: Option<ColorMaterial>,
    /// The exact surface the mesh approximates, for the ray-based backends; `None` traces the
    /// mesh itself.
    pub analytic: Option<Analytic>,
}

/// An exact surface that ray-based backends (Whitted, path tracing) intersect instead of an
/// object's mesh; the rasterizer and radiosity, which need polygons, keep using the mesh.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Analytic {
    /// The unit sphere about the object-space origin, placed by the object's transform; which
    /// must then scale uniformly (a sphere stays a sphere): centre `transform · 0`, radius the
    /// scale's magnitude. A mesh sphere of the same object (`tetra_sphere`, `uv_sphere`) lies
    /// inside it, its vertices on it.
    Sphere,
}

/// A material with the name it was declared under.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedMaterial {
    /// The name in the scene or MTL file.
    pub name: String,
    /// The material.
    pub material: Material,
}

/// How to render: size, shading mode and rasterizer options.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderSettings {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// The shading mode.
    pub shading: ShadingMode,
    /// Which normal flat shading uses.
    pub flat_normal: FlatNormal,
    /// Skip triangles facing away from the camera.
    pub cull_back_faces: bool,
    /// Background colour.
    pub background: Color,
    /// Line colour for wireframe; `None` draws each object's edges, unlit, in its k_d.
    pub wire_color: Option<Color>,
    /// Radiosity: the bound on the relative error to solve to, in (0, 1) (`[radiosity]
    /// tolerance`); `None` leaves it to the front end (illum-radiosity's default).
    pub radiosity_tolerance: Option<f32>,
    /// The scene's lights stand in for its emissive surfaces (`lights_stand_in_for_emitters`):
    /// backends that light with the emitters themselves skip them
    /// ([`Scene::lights_beside_emitters`]).
    pub lights_stand_in_for_emitters: bool,
}

impl Default for RenderSettings {
    fn default() -> RenderSettings {
        RenderSettings {
            width: 512,
            height: 512,
            shading: ShadingMode::Gouraud,
            flat_normal: FlatNormal::Face,
            cull_back_faces: false,
            background: Color::BLACK,
            wire_color: None,
            radiosity_tolerance: None,
            lights_stand_in_for_emitters: false,
        }
    }
}

/// Everything a backend needs to make an image.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The camera.
    pub camera: Camera,
    /// The light sources (any number).
    pub lights: Vec<Light>,
    /// The illumination equation's options and the global ambient light.
    pub lighting: LightingModel,
    /// Materials, referenced by index from objects.
    pub materials: Vec<NamedMaterial>,
    /// The objects.
    pub objects: Vec<Object>,
    /// Render settings.
    pub render: RenderSettings,
}

impl Scene {
    /// Total triangle count over all objects.
    #[must_use]
    pub fn n_triangles(&self) -> usize {
        self.objects.iter().map(|o| o.mesh.n_triangles()).sum()
    }

    /// World-space bounds of all objects.
    #[must_use]
    pub fn bounds(&self) -> Bounds {
        self.objects.iter().fold(Bounds::EMPTY, |b, o| {
            o.mesh.positions.iter().fold(b, |b, &p| b.with_point(o.transform.transform_point3(p)))
        })
    }

    /// The lights a backend uses that also lights the scene by its emissive surfaces, sampled
    /// as area lights (the path tracer, and Whitted with area-light samples; `has_emitters`:
    /// the scene has some and the backend samples them): none when the scene says its lights
    /// stand in for the emitters ([`RenderSettings::lights_stand_in_for_emitters`]) and there
    /// are emitters, else all of them. Backends that see no emitter as a light (the rasterizer,
    /// GL, Whitted without area-light samples, the hybrid's highlights, radiosity, which ignores
    /// these lights anyway) use [`Scene::lights`].
    #[must_use]
    pub fn lights_beside_emitters(&self, has_emitters: bool) -> &[Light] {
        if has_emitters && self.render.lights_stand_in_for_emitters { &[] } else { &self.lights }
    }

    /// The front material of object `object_idx`.
    #[must_use]
    pub fn material_of(&self, object_idx: usize) -> &Material {
        &self.materials[self.objects[object_idx].material].material
    }

    /// The shading mode object `object_idx` is drawn with: its own, else the scene's, with
    /// [`ShadingMode::Mixed`] resolved by the lecture's rule (Phong if k_s ≠ 0, else Gouraud).
    #[must_use]
    pub fn shading_of(&self, object_idx: usize) -> ShadingMode {
        let mode = self.objects[object_idx].shading.unwrap_or(self.render.shading);
        if mode != ShadingMode::Mixed {
            return mode;
        }
        if self.material_of(object_idx).k_s.max_component() > 0.0 { ShadingMode::Phong } else { ShadingMode::Gouraud }
    }

    /// A camera framing `bounds` from direction `from` (towards the eye) with a 40° vertical
    /// field of view, the default for models loaded without a scene file.
    #[must_use]
    pub fn framing_camera(bounds: Bounds, from: Vec3, aspect: f32) -> Camera {
        let fov_y = 40f32.to_radians();
        let radius = bounds.radius().max(1e-3);
        // Fit the bounding sphere in the narrower of the two fields of view, with a margin.
        let half = (fov_y / 2.0).tan().min((fov_y / 2.0).tan() * aspect).atan();
        let distance = 1.1 * radius / half.sin();
        let target = bounds.center();
        let eye = target + from.normalize() * distance;
        Camera {
            eye,
            target,
            up: Vec3::Y,
            projection: Projection::Perspective { fov_y },
            near: (distance - 2.0 * radius).max(distance * 1e-3),
            far: distance + 2.0 * radius,
        }
    }

    /// The default light rig for models loaded without a scene file: a white key light from the
    /// upper left front, a dimmer fill from the right, both distant (so the model's scale does
    /// not matter), with global ambient 0.2. Documented in docs/scene-format.md.
    #[must_use]
    pub fn default_lights(camera: &Camera) -> Vec<Light> {
        let forward = (camera.target - camera.eye).normalize();
        let right = forward.cross(camera.up).normalize();
        let up = right.cross(forward);
        let key = Light::distant(-forward + up - 0.6 * right, Color::splat(0.8));
        let fill = Light::distant(-forward + 0.8 * right - 0.2 * up, Color::splat(0.3));
        let fill = Light { specular: Color::BLACK, ..fill };
        vec![key, fill]
    }

    /// The lecture's sphere (6.6, sphere.c) at subdivision `level`, red-ish plastic under one
    /// distant light, seen head-on: the main example.
    #[must_use]
    pub fn lecture_sphere(level: u32) -> Scene {
        let mesh = Arc::new(shapes::tetra_sphere(level));
        let camera = Camera {
            eye: Vec3::new(0.0, 0.0, 3.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            projection: Projection::Perspective { fov_y: 45f32.to_radians() },
            near: 1.0,
            far: 10.0,
        };
        let material = Material {
            k_a: Color::new(0.2, 0.05, 0.05),
            k_d: Color::new(0.8, 0.2, 0.2),
            k_s: Color::splat(0.6),
            shininess: 40.0,
            ..Material::default()
        };
        Scene {
            camera,
            lights: vec![Light::distant(Vec3::new(1.0, 1.0, 1.0), Color::WHITE)],
            lighting: LightingModel::lecture_phong(),
            materials: vec![NamedMaterial { name: "plastic".into(), material }],
            objects: vec![Object {
                name: format!("sphere level {level}"),
                mesh,
                transform: Mat4::IDENTITY,
                material: 0,
                back_material: None,
                shading: None,
                color_material: None,
                analytic: None,
            }],
            render: RenderSettings::default(),
        }
    }
}
