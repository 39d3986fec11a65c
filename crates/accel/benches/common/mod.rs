//! What the ray-casting benches share: their random numbers and rays, the Cornell box of the
//! path tracer's tests as one triangle list, and the median of repeated runs.

#![allow(dead_code, reason = "each bench uses its own part of this module")]

use illum_accel::Ray;
use illum_core::Vec3;

/// splitmix64 (Steele, Lea and Flood 2014), top 24 bits as a float in [0, 1).
pub struct SplitMix(pub u64);

impl SplitMix {
    pub fn next_f32(&mut self) -> f32 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 40) as f32 * (1.0 / 16_777_216.0)
    }
}

/// v / |v| with the reciprocal square root taken in f32, as `bench/embree/embree_bench.c` does it.
pub fn normalize(v: Vec3) -> Vec3 {
    let inv = 1.0 / (v.x * v.x + v.y * v.y + v.z * v.z).sqrt();
    Vec3::new(v.x * inv, v.y * inv, v.z * inv)
}

/// Origins uniform in the box [`lo`, `hi`], directions uniform on the sphere (rejection from the
/// cube), from the stream `seed`: the random rays of `bench/embree/embree_bench.c`, float
/// operation for float operation.
pub fn random_rays(n: usize, lo: Vec3, hi: Vec3, seed: u64) -> Vec<Ray> {
    let mut rng = SplitMix(seed);
    (0..n)
        .map(|_| {
            let ox = lo.x + (hi.x - lo.x) * rng.next_f32();
            let oy = lo.y + (hi.y - lo.y) * rng.next_f32();
            let oz = lo.z + (hi.z - lo.z) * rng.next_f32();
            let d = loop {
                let d = Vec3::new(2.0 * rng.next_f32() - 1.0, 2.0 * rng.next_f32() - 1.0, 2.0 * rng.next_f32() - 1.0);
                let l2 = d.x * d.x + d.y * d.y + d.z * d.z;
                if l2 > 1.0e-4 && l2 <= 1.0 {
                    break d;
                }
            };
            Ray::new(Vec3::new(ox, oy, oz), normalize(d))
        })
        .collect()
}

/// The Cornell box of the path tracer's tests (crates/pathtrace/tests/data/cornell), its
/// objects placed and merged into one list of positions and triangles.
pub fn cornell_box() -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../pathtrace/tests/data/cornell/cornell.obj");
    let scene = illum_scene::load(std::path::Path::new(path)).expect("the Cornell box of the path tracer's tests");
    let (mut positions, mut triangles) = (Vec::new(), Vec::new());
    for o in &scene.objects {
        let base = positions.len() as u32;
        positions.extend(o.mesh.positions.iter().map(|&p| o.transform.transform_point3(p)));
        triangles.extend(o.mesh.triangles.iter().map(|t| t.map(|i| i + base)));
    }
    (positions, triangles)
}

/// The median of `v` (the upper one of an even count).
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}
