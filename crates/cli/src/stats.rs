//! The `--stats` report of `illum render --shading raytrace|path`: rays cast, rays per pixel,
//! rays per second, and the BVH's build time and memory.

use std::fmt::Write as _;
use std::time::Duration;

use illum_accel::{BuildStats, MemoryUsage};
use illum_trace::{Geometry, TraceStats};

/// The numbers of one traced render.
pub struct Report {
    trace: TraceStats,
    n_pixels: u64,
    spp: u32,
    tracing: Duration,
    build: BuildStats,
    memory: MemoryUsage,
}

impl Report {
    /// The report of a render that traced `spp` samples in each of `n_pixels` pixels through
    /// `geometry` in `tracing` (wall time, the BVH build excluded).
    pub fn new(geometry: &Geometry, trace: TraceStats, n_pixels: u64, spp: u32, tracing: Duration) -> Report {
        Report { trace, n_pixels, spp, tracing, build: *geometry.build_stats(), memory: geometry.memory() }
    }

    /// The report as lines of `name: value`, for people and scripts alike; counts are exact.
    pub fn describe(&self, threads: usize) -> String {
        let Report { trace: t, n_pixels, spp, tracing, build: b, memory: m } = self;
        let total = t.total();
        let per = |n: u64, d: u64| if d == 0 { 0.0 } else { n as f64 / d as f64 };
        let seconds = tracing.as_secs_f64();
        let mut s = String::new();
        let _ = writeln!(s, "stats: {n_pixels} pixels, {spp} samples per pixel, {threads} threads");
        let _ = writeln!(
            s,
            "rays: {total} = {} primary + {} secondary + {} shadow",
            t.primary_rays, t.secondary_rays, t.shadow_rays
        );
        let _ = writeln!(s, "rays per pixel: {:.3}", per(total, *n_pixels));
        let _ = writeln!(s, "rays per sample: {:.3}", per(total, n_pixels * u64::from(*spp)));
        let rate = if seconds > 0.0 { total as f64 / seconds } else { 0.0 };
        let _ = writeln!(s, "rays/s: {:.4e} in {seconds:.6} s of tracing", rate);
        let _ = writeln!(
            s,
            "bvh: {} triangles, {} spheres, {} excluded, {} nodes, {} leaves, {} packets, depth {}",
            b.n_triangles,
            b.n_spheres,
            b.n_excluded(),
            b.n_nodes,
            b.n_leaves,
            b.n_packets,
            b.max_depth
        );
        let _ = writeln!(s, "bvh build: {:.3} ms", b.build_time.as_secs_f64() * 1e3);
        let _ = writeln!(
            s,
            "bvh memory: {} bytes = {} nodes + {} primitives + {} other",
            m.total_bytes(),
            m.node_bytes,
            m.primitive_bytes,
            m.other_bytes
        );
        let _ = writeln!(s, "bvh bytes per primitive: {:.3}", m.bytes_per_primitive());
        s
    }
}
