//! Analytic tests of the Whitted ray tracer: each image is predicted by geometry alone. A mirror
//! shows the reflected object where the law of reflection puts it; a slab shifts what is seen
//! through it by the closed-form amount; total internal reflection sets in at the critical
//! angle; a distant light's shadow is the occluder's silhouette, pixel for pixel; an analytic
//! sphere is the exact sphere, silhouette and normals.

mod common;

use common::{add, clear, emitter, ortho_scene, quad};
use illum_core::{Color, Mat4, Vec3, shapes};
use illum_lighting::{Light, Material};
use illum_raytrace::Whitted;
use illum_scene::{Analytic, NoProgress, Renderer};
use illum_trace::{CameraRays, Fresnel};

fn tracer(max_depth: u32) -> Whitted {
    Whitted { max_depth, fresnel: Fresnel::Never, ..Whitted::default() }
}

#[test]
fn a_45_degree_mirror_shows_the_object_above_it_where_reflection_puts_it() {
    // Eye rays go down −z and meet the mirror plane y + z = 0, whose normal (0, 1, 1)/√2 sends
    // them straight up (+y). A ray at image height y hits the mirror at z = −y and then the lamp
    // plane y = 3 at (x, 3, −y): the lamp x ∈ [−0.45, 0.35], z ∈ [−0.9, 0.2] appears at
    // x ∈ [−0.45, 0.35], y ∈ [−0.2, 0.9]. Seen directly, the lamp is edge-on and out of view.
    let mut scene = ortho_scene(Vec3::new(0.0, 0.0, 10.0), Vec3::ZERO, Vec3::Y, 2.0, 64, 64);
    let s = 4.0;
    let mirror = quad(Vec3::new(-s, -s, s), Vec3::new(s, -s, s), Vec3::new(s, s, -s), Vec3::new(-s, s, -s));
    add(&mut scene, "mirror", mirror, Mat4::IDENTITY, clear(1.0, 0.0, 1.0));
    let (x0, x1, z0, z1) = (-0.45, 0.35, -0.9, 0.2);
    let lamp = quad(Vec3::new(x0, 3.0, z0), Vec3::new(x1, 3.0, z0), Vec3::new(x1, 3.0, z1), Vec3::new(x0, 3.0, z1));
    let e = Color::new(0.9, 0.5, 0.25);
    add(&mut scene, "lamp", lamp, Mat4::IDENTITY, emitter(e));
    let image = tracer(1).render(&scene, &NoProgress);
    let rays = CameraRays::new(&scene.camera, 64, 64);
    let mut lit = 0;
    for j in 0..64 {
        for i in 0..64 {
            let o = rays.origin(i as f32 + 0.5, j as f32 + 0.5);
            let inside = (x0..x1).contains(&o.x) && (-z1..-z0).contains(&o.y);
            let expect = if inside { e } else { Color::BLACK };
            assert_eq!(image.get(i, j), expect, "pixel ({i}, {j}) at {o}");
            lit += usize::from(inside);
        }
    }
    assert!(lit > 500, "the reflection covers {lit} pixels");
    // At depth 0 the mirror reflects nothing.
    let flat = tracer(0).render(&scene, &NoProgress);
    assert!(flat.pixels.iter().all(|&c| c == Color::BLACK));
}

#[test]
fn a_tilted_glass_slab_shifts_the_view_by_d_sin_of_theta_minus_theta_t_over_cos_theta_t() {
    // One row of 400 pixels, 0.01 units each, looking down −z at a lamp edge x = 0.3 behind a
    // slab of thickness d = 1 and η = 1.5 turned by θ = 45° about y. A ray is displaced
    // sideways by s = d sin(θ − θ_t)/cos θ_t, with sin θ_t = sin θ / η, and leaves parallel to
    // itself; the edge seen through the slab moves by s along x.
    let (theta, eta, d, edge) = (45f32.to_radians(), 1.5f32, 1.0f32, 0.3f32);
    let mut scene = ortho_scene(Vec3::new(0.0, 0.0, 10.0), Vec3::ZERO, Vec3::Y, 0.01, 400, 1);
    let e = Color::splat(0.75);
    let lamp = quad(
        Vec3::new(edge, -5.0, -8.0),
        Vec3::new(20.0, -5.0, -8.0),
        Vec3::new(20.0, 5.0, -8.0),
        Vec3::new(edge, 5.0, -8.0),
    );
    add(&mut scene, "lamp", lamp, Mat4::IDENTITY, emitter(e));
    let edge_column =
        |image: &illum_core::Image| (0..400).find(|&i| image.get(i, 0) != Color::BLACK).expect("the lamp shows");
    let plain = tracer(4).render(&scene, &NoProgress);
    // Pixel i's centre is at x = −2 + (i + ½)·0.01: the first lit one lies just past the edge.
    assert_eq!(edge_column(&plain), 230);
    let slab = Mat4::from_rotation_y(theta) * Mat4::from_scale(Vec3::new(6.0, 6.0, d / 2.0));
    add(&mut scene, "slab", shapes::cube(), slab, clear(0.0, 1.0, eta));
    let image = tracer(4).render(&scene, &NoProgress);
    let theta_t = (theta.sin() / eta).asin();
    let s = d * (theta - theta_t).sin() / theta_t.cos();
    // Turned by +45° about y, the slab's normal is (sin θ, 0, cos θ): a ray going down −z is bent
    // towards −x inside and comes out shifted by s towards −x, so the lamp edge appears at +s.
    let expect = edge + s;
    let column = edge_column(&image);
    let x = -2.0 + (column as f32 + 0.5) * 0.01;
    assert!(x >= expect && x - expect < 0.01, "edge seen at {x}, closed form {expect} (s = {s})");
    assert!(image.pixels[column as usize..].iter().all(|&c| (c.r - 0.75).abs() < 1e-6), "k_t = 1 twice");
}

#[test]
fn total_internal_reflection_sets_in_at_the_critical_angle() {
    // A ray inside glass (η = 1.5) meets the glass–air interface at angle α. Transmitted, it goes
    // on to a red lamp behind; totally reflected, to a green lamp at the side. The critical
    // angle is asin(1/1.5) = 41.81°.
    let critical = (1.0f32 / 1.5).asin().to_degrees();
    assert!((critical - 41.81).abs() < 0.01);
    let seen = |alpha_deg: f32| {
        let a = alpha_deg.to_radians();
        let mut scene = ortho_scene(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y, 0.01, 1, 1);
        // The interface's front faces the air, away from the eye: the eye ray hits its back and
        // so starts inside the glass.
        let n = Vec3::new(a.sin(), 0.0, -a.cos());
        let t = n.cross(Vec3::Y).normalize();
        let (u, v) = (3.0 * t, 3.0 * Vec3::Y);
        add(&mut scene, "interface", quad(-u - v, -u + v, u + v, u - v), Mat4::IDENTITY, clear(0.0, 1.0, 1.5));
        let red = quad(
            Vec3::new(-60.0, -60.0, -20.0),
            Vec3::new(60.0, -60.0, -20.0),
            Vec3::new(60.0, 60.0, -20.0),
            Vec3::new(-60.0, 60.0, -20.0),
        );
        add(&mut scene, "behind", red, Mat4::IDENTITY, emitter(Color::new(1.0, 0.0, 0.0)));
        let green = quad(
            Vec3::new(-20.0, -60.0, -15.0),
            Vec3::new(-20.0, 60.0, -15.0),
            Vec3::new(-20.0, 60.0, 30.0),
            Vec3::new(-20.0, -60.0, 30.0),
        );
        add(&mut scene, "side", green, Mat4::IDENTITY, emitter(Color::new(0.0, 1.0, 0.0)));
        assert!(scene.objects[0].mesh.face_normal(0).abs_diff_eq(n, 1e-5));
        tracer(2).render(&scene, &NoProgress).get(0, 0)
    };
    for alpha in [10.0, 30.0, 40.0, 41.5, 41.7] {
        assert_eq!(seen(alpha), Color::new(1.0, 0.0, 0.0), "transmitted at {alpha}°");
    }
    for alpha in [41.9, 42.2, 45.0, 60.0] {
        assert_eq!(seen(alpha), Color::new(0.0, 1.0, 0.0), "totally reflected at {alpha}°");
    }
}

#[test]
fn a_distant_lights_shadow_is_exactly_the_occluders_silhouette() {
    // Seen from straight above: a floor y = 0 (k_d 1) lit by a distant light from
    // l = (1, 2, 0)/√5, and a square lamp (emission only) at height 1 over x ∈ [0.1, 0.6],
    // z ∈ [−0.35, 0.4]. Its shadow is the square moved by −0.5 in x (height 1 · l_x / l_y); the
    // lit floor shows k_d (l·n) = 2/√5; nothing else is lit (no ambient light).
    let mut scene = ortho_scene(Vec3::new(0.0, 5.0, 0.0), Vec3::ZERO, Vec3::NEG_Z, 2.0, 64, 64);
    let floor = quad(
        Vec3::new(-3.0, 0.0, 3.0),
        Vec3::new(3.0, 0.0, 3.0),
        Vec3::new(3.0, 0.0, -3.0),
        Vec3::new(-3.0, 0.0, -3.0),
    );
    let white = Material { k_a: Color::BLACK, k_d: Color::WHITE, ..Material::default() };
    add(&mut scene, "floor", floor, Mat4::IDENTITY, white);
    let (x0, x1, z0, z1) = (0.1, 0.6, -0.35, 0.4);
    let square = quad(Vec3::new(x0, 1.0, z1), Vec3::new(x1, 1.0, z1), Vec3::new(x1, 1.0, z0), Vec3::new(x0, 1.0, z0));
    let e = Color::new(0.2, 0.3, 0.9);
    add(&mut scene, "occluder", square, Mat4::IDENTITY, emitter(e));
    scene.lights.push(Light::distant(Vec3::new(1.0, 2.0, 0.0), Color::WHITE));
    let w = Whitted { area_light_samples: 0, ..tracer(0) };
    let image = w.render(&scene, &NoProgress);
    let rays = CameraRays::new(&scene.camera, 64, 64);
    let lit = 2.0 / 5f32.sqrt();
    let (mut shadowed, mut occluder) = (0, 0);
    for j in 0..64 {
        for i in 0..64 {
            let o = rays.origin(i as f32 + 0.5, j as f32 + 0.5);
            let over = |dx: f32| (x0 + dx..x1 + dx).contains(&o.x) && (z0..z1).contains(&o.z);
            let expect = if over(0.0) {
                occluder += 1;
                e
            } else if over(-0.5) {
                shadowed += 1;
                Color::BLACK
            } else {
                Color::splat(lit)
            };
            let got = image.get(i, j);
            assert!((got.r - expect.r).abs() < 1e-6 && (got.b - expect.b).abs() < 1e-6, "({i}, {j}) at {o}: {got:?}");
        }
    }
    // Both regions are 0.5 × 0.75 units: 16 × 24 pixels of 1/32.
    assert_eq!((occluder, shadowed), (16 * 24, 16 * 24));
    // Without shadow rays the floor is lit everywhere but under the occluder.
    let unshadowed = Whitted { shadows: false, ..w }.render(&scene, &NoProgress);
    let n_lit = unshadowed.pixels.iter().filter(|c| (c.r - lit).abs() < 1e-6).count();
    assert_eq!(n_lit, 64 * 64 - 16 * 24);
}

#[test]
fn transparent_panes_pass_the_product_of_their_transmittances_into_the_shadow() {
    // A floor under a distant light from straight above, seen from above at an angle, with two
    // clear panes (k_t = 0.5 and 0.6) stacked over x ∈ [−0.5, 0.5]: their shadow gets 0.3 of the
    // light; with opaque shadows none.
    let mut scene = ortho_scene(Vec3::new(0.0, 5.0, 0.5), Vec3::ZERO, Vec3::NEG_Z, 2.4, 48, 48);
    let floor = quad(
        Vec3::new(-3.0, 0.0, 3.0),
        Vec3::new(3.0, 0.0, 3.0),
        Vec3::new(3.0, 0.0, -3.0),
        Vec3::new(-3.0, 0.0, -3.0),
    );
    let white = Material { k_a: Color::BLACK, k_d: Color::WHITE, ..Material::default() };
    add(&mut scene, "floor", floor, Mat4::IDENTITY, white);
    for (y, k_t) in [(0.5, 0.5), (0.8, 0.6)] {
        let pane =
            quad(Vec3::new(-0.5, y, 3.0), Vec3::new(0.5, y, 3.0), Vec3::new(0.5, y, -3.0), Vec3::new(-0.5, y, -3.0));
        add(&mut scene, "pane", pane, Mat4::IDENTITY, clear(0.0, k_t, 1.0));
    }
    scene.lights.push(Light::distant(Vec3::Y, Color::WHITE));
    // Depth 0: the panes show nothing themselves (no local terms), only the shadow differs.
    let w = Whitted { area_light_samples: 0, ..tracer(0) };
    let rays = CameraRays::new(&scene.camera, 48, 48);
    // Seen through both panes (0.3 of the floor's light comes back up) the shadow shows 0.3².
    for (transparent, inside) in [(true, 0.09), (false, 0.0)] {
        let image = Whitted { transparent_shadows: transparent, ..w }.render(&scene, &NoProgress);
        for j in 0..48 {
            for i in 0..48 {
                let x = rays.origin(i as f32 + 0.5, j as f32 + 0.5).x;
                // Depth 0: a pixel over the panes shows the top pane (black); the floor around.
                if x.abs() > 0.5 {
                    assert!((image.get(i, j).r - 1.0).abs() < 1e-6, "({i}, {j})");
                }
            }
        }
        let deeper = Whitted { transparent_shadows: transparent, ..tracer(4) }.render(&scene, &NoProgress);
        let centre = deeper.get(24, 24).r;
        assert!((centre - inside).abs() < 1e-5, "transparent shadows {transparent}: {centre}");
    }
}

#[test]
fn an_obj_with_mtl_mirror_and_glass_materials_ray_traces_with_no_other_input() {
    // MTL illum 3 (mirror: k_r = Ks) and illum 7 (glass: k_t = (1 − Ks)·Tf, η = Ni, Fresnel)
    // are read by illum-scene; the 45° mirror of the first test, built from an OBJ, shows the
    // lamp above it at k_r times its emission.
    let mut files = illum_scene::MemoryFiles::new();
    files.insert(
        "m/scene.toml",
        "[camera]\neye = [0, 0, 10]\ntarget = [0, 0, 0]\northo_height = 2\nnear = 0.1\nfar = 100\n\
         [lighting]\nambient = 0\n[[object]]\nshape = \"mesh\"\nfile = \"parts.obj\"\n\
         [render]\nwidth = 32\nheight = 32\n",
    );
    files.insert(
        "m/parts.obj",
        "mtllib parts.mtl\no mirror\nusemtl chrome\nv -4 -4 4\nv 4 -4 4\nv 4 4 -4\nv -4 4 -4\nf 1 2 3\nf 1 3 4\n\
         o lamp\nusemtl lamp\nv -0.45 3 -0.9\nv 0.35 3 -0.9\nv 0.35 3 0.2\nv -0.45 3 0.2\nf 5 6 7\nf 5 7 8\n\
         o ball\nusemtl glass\nv 5 5 5\nv 6 5 5\nv 5 6 5\nf 9 10 11\n",
    );
    files.insert(
        "m/parts.mtl",
        "newmtl chrome\nKa 0 0 0\nKd 0 0 0\nKs 0.9 0.9 0.9\nillum 3\n\
         newmtl lamp\nKa 0 0 0\nKd 0 0 0\nKs 0 0 0\nKe 0.8 0.6 0.4\nillum 1\n\
         newmtl glass\nKa 0 0 0\nKd 0 0 0\nKs 0.1 0.1 0.1\nTf 1 1 1\nNi 1.5\nillum 7\n",
    );
    let (scene, _) = illum_scene::load_from(std::path::Path::new("m/scene.toml"), &files).expect("loads");
    let by_name = |n: &str| scene.materials.iter().find(|m| m.name == n).expect(n).material;
    let (chrome, glass) = (by_name("chrome"), by_name("glass"));
    assert_eq!(chrome.mirror, Color::splat(0.9));
    assert_eq!((glass.transmittance, glass.ior, glass.fresnel), (Color::splat(0.9), 1.5, true));
    // Without area-light sampling the lamp lights nothing (the mirror's k_s would catch it).
    let image = Whitted { area_light_samples: 0, ..tracer(2) }.render(&scene, &NoProgress);
    // Pixel (15, 10): x = −0.03, y = 0.34, inside the reflection (x ∈ [−0.45, 0.35], y ∈ [−0.2, 0.9]).
    let c = image.get(15, 10);
    assert!((c.r - 0.72).abs() < 1e-5 && (c.g - 0.54).abs() < 1e-5 && (c.b - 0.36).abs() < 1e-5, "{c:?}");
    assert_eq!(image.get(2, 2), Color::BLACK, "outside the reflection");
}

#[test]
fn an_analytic_sphere_shows_its_exact_disc_lit_by_its_exact_normal() {
    // Seen along −z through an orthographic window 2.5 units high, the sphere of radius 1 at
    // the origin covers the pixels whose centre (x, y) has x² + y² < 1, and a diffuse-only
    // material (k_d 0.8) under a distant light travelling −z shows k_d (n·l) = 0.8 √(1 − x² − y²)
    // there. Its level-3 mesh (256 triangles, the same object without `analytic`) is off by
    // its facets.
    let mut scene = ortho_scene(Vec3::new(0.0, 0.0, 10.0), Vec3::ZERO, Vec3::Y, 2.5, 80, 80);
    let matte = Material { k_a: Color::BLACK, k_d: Color::splat(0.8), ..Material::default() };
    let ball = add(&mut scene, "ball", shapes::tetra_sphere(3), Mat4::IDENTITY, matte);
    scene.lights.push(Light::distant(Vec3::Z, Color::WHITE));
    let rays = CameraRays::new(&scene.camera, 80, 80);
    let worst = |scene: &illum_scene::Scene| {
        let image = tracer(0).render(scene, &NoProgress);
        let (mut worst, mut covered) = (0.0f32, 0);
        for j in 0..80 {
            for i in 0..80 {
                let o = rays.origin(i as f32 + 0.5, j as f32 + 0.5);
                let r2 = o.x * o.x + o.y * o.y;
                if (r2 - 1.0).abs() < 1e-3 {
                    continue; // On the rim, f32 decides.
                }
                let expect = if r2 < 1.0 { 0.8 * (1.0 - r2).sqrt() } else { 0.0 };
                covered += usize::from(r2 < 1.0);
                worst = worst.max((image.get(i, j).g - expect).abs());
            }
        }
        (worst, covered)
    };
    scene.objects[ball].analytic = Some(Analytic::Sphere);
    let (exact, covered) = worst(&scene);
    assert!(exact < 2e-6, "the analytic sphere is off by {exact}");
    // π r² in pixels of 1/32 unit: about 3217.
    assert!((3150..3290).contains(&covered), "{covered}");
    scene.objects[ball].analytic = None;
    let (mesh, _) = worst(&scene);
    assert!(mesh > 0.05, "the mesh is off by only {mesh}");
}

#[test]
fn an_analytic_spherical_lamp_lights_the_floor_below_by_its_form_factor() {
    // A floor (k_d 0.6, lecture Phong, no ambient) under a sphere of radius R = 0.25 and
    // radiance L_e = 4 centred at height d = 1: the point below it receives E = π L_e (R/d)²
    // (the form factor of a sphere from an element facing its centre is (R/d)²), so the
    // Whitted estimate of k_d/π · E over the sphere's area-light samples must give
    // k_d L_e (R/d)² = 0.15. The samples fall on the cap visible from the floor, so 16 per
    // pixel are close to it already.
    let mut scene = ortho_scene(Vec3::new(0.0, 0.5, 0.0), Vec3::ZERO, Vec3::NEG_Z, 0.002, 8, 8);
    let floor = quad(
        Vec3::new(-4.0, 0.0, 4.0),
        Vec3::new(4.0, 0.0, 4.0),
        Vec3::new(4.0, 0.0, -4.0),
        Vec3::new(-4.0, 0.0, -4.0),
    );
    let matte = Material { k_a: Color::BLACK, k_d: Color::splat(0.6), ..Material::default() };
    add(&mut scene, "floor", floor, Mat4::IDENTITY, matte);
    let at = Mat4::from_translation(Vec3::new(0.0, 1.0, 0.0)) * Mat4::from_scale(Vec3::splat(0.25));
    let lamp = add(&mut scene, "lamp", shapes::tetra_sphere(0), at, emitter(Color::splat(4.0)));
    scene.objects[lamp].analytic = Some(Analytic::Sphere);
    let image = Whitted { area_light_samples: 16, ..tracer(0) }.render(&scene, &NoProgress);
    let mean = image.pixels.iter().map(|c| c.r).sum::<f32>() / image.pixels.len() as f32;
    assert!((mean - 0.15).abs() < 0.003, "{mean} against 0.15");
}
