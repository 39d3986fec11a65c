//! Form factors against analytic values (Howell's catalogue of configuration factors), for the
//! hemicube and both ray-cast estimators; reciprocity; rows of a closed box summing to 1.

mod common;

use common::{box_walls, diffuse, quad, scene_of};
use illum_core::Vec3;
use illum_radiosity::formfactor::{Row, patch_rows};
use illum_radiosity::hemicube::{Hemicube, ItemGeometry};
use illum_radiosity::mesh::Polygon;
use illum_radiosity::raycast::point_to_polygon;
use illum_radiosity::{FormFactorMethod, FormFactors, MeshOptions, PointToArea, RadiosityMesh, RayCast};
use illum_scene::{NoProgress, Scene};

const METHODS: [FormFactorMethod; 3] = [
    FormFactorMethod::Hemicube { resolution: 128 },
    FormFactorMethod::RayCast(RayCast::POLYGON),
    FormFactorMethod::RayCast(RayCast::DISC),
];

/// F from object `from` to object `to`: the area average over `from`'s elements of their
/// point-to-area form factors to `to`'s patches.
fn area_to_area(scene: &Scene, options: &MeshOptions, method: FormFactorMethod, from: u32, to: u32) -> f32 {
    let mesh = RadiosityMesh::from_scene(scene, options).unwrap();
    let ff = FormFactors::new(&mesh, method).unwrap();
    let elements: Vec<usize> = (0..mesh.elements.len()).filter(|&e| mesh.element_surface(e).object == from).collect();
    let rows = ff.rows(&mesh, &elements, &NoProgress);
    let area: f32 = elements.iter().map(|&e| mesh.elements[e].area).sum();
    elements
        .iter()
        .zip(&rows)
        .map(|(&e, row)| {
            let to_b: f32 =
                row.iter().filter(|&&(p, _)| mesh.patch_surface(p as usize).object == to).map(|&(_, f)| f).sum();
            mesh.elements[e].area / area * to_b
        })
        .sum()
}

fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::new(x, y, z)
}

#[test]
fn parallel_unit_squares_at_distance_one() {
    // Howell C-11 with X = Y = 1: (2/π)(ln √(4/3) + 2√2 atan(1/√2) − 2 atan 1) = 0.199825.
    let exact = 0.199_825;
    let a = quad([v(0., 0., 0.), v(1., 0., 0.), v(1., 1., 0.), v(0., 1., 0.)]);
    let b = quad([v(0., 0., 1.), v(0., 1., 1.), v(1., 1., 1.), v(1., 0., 1.)]);
    let scene = scene_of(vec![(a, diffuse(0.5, 0.0)), (b, diffuse(0.5, 0.0))], v(0.5, 0.5, 5.0));
    let options = MeshOptions { patch_size: 1.0, element_size: 1.0 / 8.0, ..MeshOptions::default() };
    for method in METHODS {
        let f = area_to_area(&scene, &options, method, 0, 1);
        assert!((f / exact - 1.0).abs() < 0.01, "{method:?}: {f} against {exact}");
    }
}

#[test]
fn perpendicular_unit_squares_sharing_an_edge() {
    // Howell C-14 with H = W = 1: 0.200044.
    let exact = 0.200_044;
    let a = quad([v(0., 0., 0.), v(1., 0., 0.), v(1., 1., 0.), v(0., 1., 0.)]);
    let b = quad([v(0., 0., 0.), v(0., 1., 0.), v(0., 1., 1.), v(0., 0., 1.)]);
    let scene = scene_of(vec![(a, diffuse(0.5, 0.0)), (b, diffuse(0.5, 0.0))], v(3.0, 2.0, 3.0));
    let options = MeshOptions { patch_size: 1.0, element_size: 1.0 / 16.0, ..MeshOptions::default() };
    for method in METHODS {
        let f = area_to_area(&scene, &options, method, 0, 1);
        assert!((f / exact - 1.0).abs() < 0.01, "{method:?}: {f} against {exact}");
    }
}

#[test]
fn differential_area_to_a_coaxial_disc() {
    // Howell B-13: R² / (h² + R²) for a disc of radius R at height h; R = h = 1 gives ½, less
    // the 0.04 % of area that a 128-gon misses.
    let (segments, exact) = (128, 0.5 * (128.0 / 2.0 * (std::f32::consts::TAU / 128.0).sin()) / std::f32::consts::PI);
    let rim = |k: u32| {
        let t = std::f32::consts::TAU * k as f32 / segments as f32;
        v(t.cos(), t.sin(), 1.0)
    };
    // Fan triangles facing down, towards the differential area at the origin.
    let disc: Vec<Polygon> = (0..segments).map(|k| Polygon::Triangle([v(0., 0., 1.), rim(k + 1), rim(k)])).collect();
    let geometry = ItemGeometry::from_polygons(disc.iter().copied());
    let mut out = vec![0.0; disc.len()];
    Hemicube::new(256).unwrap().accumulate(Vec3::ZERO, Vec3::Z, &geometry, &mut out);
    let f: f32 = out.iter().sum();
    assert!((f / exact - 1.0).abs() < 0.01, "hemicube: {f} against {exact}");
    for rc in [RayCast::POLYGON, RayCast::DISC] {
        let mut scratch = Vec::new();
        let f: f32 = disc
            .iter()
            .map(|t| {
                let cells = rc.cells_for(t.center(), t.radius(), Vec3::ZERO, false);
                point_to_polygon(None, Vec3::ZERO, Vec3::Z, t, t.normal(), cells, rc.estimator, &mut scratch)
            })
            .sum();
        assert!((f / exact - 1.0).abs() < 0.01, "{:?}: {f} against {exact}", rc.estimator);
    }
}

/// A closed box of unequal sides, so that its patches differ in size.
fn closed_box() -> (Scene, MeshOptions) {
    let walls = box_walls(Vec3::ZERO, v(1.0, 0.6, 0.8));
    let scene = scene_of(walls.into_iter().map(|m| (m, diffuse(0.5, 1.0))).collect(), v(0.5, 0.3, 0.4));
    (scene, MeshOptions { patch_size: 0.3, element_size: 0.1, ..MeshOptions::default() })
}

fn all_rows(mesh: &RadiosityMesh, method: FormFactorMethod) -> Vec<Row> {
    let ff = FormFactors::new(mesh, method).unwrap();
    let all: Vec<usize> = (0..mesh.elements.len()).collect();
    ff.rows(mesh, &all, &NoProgress)
}

#[test]
fn rows_of_a_closed_box_sum_to_one() {
    let (scene, options) = closed_box();
    let mesh = RadiosityMesh::from_scene(&scene, &options).unwrap();
    for (method, tolerance) in [
        (FormFactorMethod::Hemicube { resolution: 32 }, 1e-4),
        (FormFactorMethod::RayCast(RayCast::POLYGON), 1e-3),
        (FormFactorMethod::RayCast(RayCast::DISC), 0.02),
    ] {
        for (e, row) in all_rows(&mesh, method).iter().enumerate() {
            let sum: f32 = row.iter().map(|&(_, f)| f).sum();
            assert!((sum - 1.0).abs() < tolerance, "{method:?}, element {e}: row sums to {sum}");
        }
    }
}

#[test]
fn patch_form_factors_are_reciprocal() {
    // A_p F_pq = A_q F_qp holds for exact area-to-area form factors; the patch rows are area
    // averages of point-to-area ones over 3 × 3 elements, for which it holds to within the
    // quadrature's error, largest between patches that share an edge.
    let (scene, options) = closed_box();
    let mesh = RadiosityMesh::from_scene(&scene, &options).unwrap();
    for method in [FormFactorMethod::RayCast(RayCast::POLYGON), FormFactorMethod::Hemicube { resolution: 128 }] {
        let rows = patch_rows(&mesh, &all_rows(&mesh, method));
        let n = mesh.patches.len();
        let mut dense = vec![0f32; n * n];
        for (p, row) in rows.iter().enumerate() {
            for &(q, f) in row {
                dense[p * n + q as usize] = f;
            }
        }
        let (mut err, mut total, mut worst) = (0f64, 0f64, 0f32);
        for p in 0..n {
            for q in 0..n {
                let (ap, aq) = (mesh.patches[p].area, mesh.patches[q].area);
                let (x, y) = (ap * dense[p * n + q], aq * dense[q * n + p]);
                err += f64::from((x - y).abs());
                total += f64::from(x);
                if x.max(y) > 0.0 {
                    worst = worst.max((x - y).abs() / x.max(y));
                }
            }
        }
        let mean = err / total;
        // Measured: ray casting 0.84 % (worst pair 3.1 %), the hemicube at 128 cells 1.1 %
        // (9.3 %; 2.0 % and 24 % at 64 cells, its aliasing of small far patches).
        assert!(mean < 0.015, "{method:?}: mean relative reciprocity error {mean}");
        assert!(worst < 0.1, "{method:?}: worst pair {worst}");
    }
}

#[test]
fn disc_estimator_is_exact_for_a_coaxial_disc_sample() {
    // With one cell, Wallace's estimator is ΔA / (π h² + ΔA): for the 1 × 1 square at height 1,
    // 1 / (π + 1).
    let sq = Polygon::Quad([v(0., 0., 1.), v(0., 1., 1.), v(1., 1., 1.), v(1., 0., 1.)]);
    let mut scratch = Vec::new();
    let f = point_to_polygon(None, v(0.5, 0.5, 0.0), Vec3::Z, &sq, -Vec3::Z, 1, PointToArea::Disc, &mut scratch);
    assert!((f - 1.0 / (std::f32::consts::PI + 1.0)).abs() < 1e-6, "{f}");
}
