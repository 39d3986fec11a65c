//! The flattened BVH over triangles and spheres: building it from meshes, and tracing rays
//! through it (closest hit and any hit).

use std::time::Duration;

use glam::{Mat4, Vec3, Vec3A};
use illum_core::clock::Instant;
use rayon::prelude::*;

use crate::build::{
    Aabb, Branching, BuildNode, BuildOptions, BuildPrim, MAX_BINS, MAX_LEAF_SIZE, bounds_of_par, build_node,
};
use crate::node::{LEAF_BIT, Link, NodeOct, NodePair, NodeQuad, flatten_binary, flatten_wide};
use crate::ray::{Hit, Ray, hit_error, sphere_hit_error};
use crate::sphere::{Sphere, sphere_surface};
use crate::traverse::{Closest, Packet, SPHERE_BIT, traverse};

/// What kind of primitive an input index names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PrimKind {
    /// A triangle of a mesh.
    Triangle,
    /// An analytic sphere.
    Sphere,
}

/// Where a primitive came from: the object (mesh or sphere list, numbered in the order they were
/// added to the [`BvhBuilder`]) and its index within that object.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PrimOrigin {
    /// Object number, as returned by [`BvhBuilder::add_mesh`] or [`BvhBuilder::add_spheres`].
    pub object: u32,
    /// Triangle (or sphere) index within the object.
    pub index: u32,
    /// Triangle or sphere.
    pub kind: PrimKind,
}

/// Counts and timing of one build.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BuildStats {
    /// Triangles in the tree.
    pub n_triangles: usize,
    /// Spheres in the tree.
    pub n_spheres: usize,
    /// Excluded: triangles of zero (or, from overflow, unrepresentable) area; spheres whose
    /// radius is not positive.
    pub n_degenerate: usize,
    /// Excluded: a corner, centre or radius that is NaN or infinite (or bounds that overflow).
    pub n_non_finite: usize,
    /// Excluded: a triangle with a vertex index past the end of its positions.
    pub n_bad_index: usize,
    /// Nodes of the binary tree as built, the root and the leaves included (4- and 8-wide
    /// layouts merge its interior nodes; [`MemoryUsage::node_bytes`] is what is stored).
    pub n_nodes: usize,
    /// Leaves of the binary tree.
    pub n_leaves: usize,
    /// Packets of up to four triangles (or one sphere) that the leaves hold.
    pub n_packets: usize,
    /// Depth of the deepest leaf (the root has depth 0).
    pub max_depth: usize,
    /// Wall time of [`BvhBuilder::build`]: classification, tree, flattening, primitive copy.
    pub build_time: Duration,
}

impl BuildStats {
    /// All excluded primitives.
    #[must_use]
    pub fn n_excluded(&self) -> usize {
        self.n_degenerate + self.n_non_finite + self.n_bad_index
    }
}

/// Memory held by a [`Bvh`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MemoryUsage {
    /// Flattened nodes: 32 bytes per child slot, the unused slots of wide nodes included.
    pub node_bytes: usize,
    /// Primitive packets, 160 bytes each (up to four triangles, or one sphere).
    pub primitive_bytes: usize,
    /// Object table and the struct itself.
    pub other_bytes: usize,
    /// Triangles and spheres in the tree.
    pub n_primitives: usize,
}

impl MemoryUsage {
    /// Everything.
    #[must_use]
    pub fn total_bytes(&self) -> usize {
        self.node_bytes + self.primitive_bytes + self.other_bytes
    }

    /// Total bytes per primitive in the tree (per triangle for a mesh; 0 when empty).
    #[must_use]
    pub fn bytes_per_primitive(&self) -> f64 {
        if self.n_primitives == 0 { 0.0 } else { self.total_bytes() as f64 / self.n_primitives as f64 }
    }
}

/// An input primitive, in world space.
#[derive(Clone, Copy, Debug)]
enum Source {
    Triangle([Vec3; 3]),
    Sphere(Sphere),
    BadIndex,
}

#[derive(Clone, Copy, Debug)]
struct Object {
    first_prim: u32,
    kind: PrimKind,
}

/// Collects meshes (each with its own transform) and spheres into one primitive list, then
/// builds a [`Bvh`] over it.
///
/// Primitive indices ([`Hit::prim_idx`]) number the primitives in the order they were added:
/// the first mesh's triangles, then the next object's, and so on; excluded primitives keep their
/// number, unused. [`Bvh::origin`] maps an index back to (object, index within it).
#[derive(Clone, Debug, Default)]
pub struct BvhBuilder {
    sources: Vec<Source>,
    objects: Vec<Object>,
}

impl BvhBuilder {
    /// An empty scene.
    #[must_use]
    pub fn new() -> BvhBuilder {
        BvhBuilder::default()
    }

    /// Adds a triangle mesh whose positions are mapped to world space by the affine
    /// `world_from_object`; returns its object number. Triangles with an index out of range
    /// are kept as placeholders and excluded at build time.
    pub fn add_mesh(&mut self, positions: &[Vec3], triangles: &[[u32; 3]], world_from_object: Mat4) -> u32 {
        let world: Vec<Vec3> = if world_from_object == Mat4::IDENTITY {
            positions.to_vec()
        } else {
            positions.iter().map(|&p| world_from_object.transform_point3(p)).collect()
        };
        let object = self.push_object(PrimKind::Triangle, triangles.len());
        self.sources.extend(triangles.iter().map(|t| match t.map(|i| world.get(i as usize)) {
            [Some(&a), Some(&b), Some(&c)] => Source::Triangle([a, b, c]),
            _ => Source::BadIndex,
        }));
        object
    }

    /// Adds world-space spheres as one object; returns its object number.
    pub fn add_spheres(&mut self, spheres: &[Sphere]) -> u32 {
        let object = self.push_object(PrimKind::Sphere, spheres.len());
        self.sources.extend(spheres.iter().map(|&s| Source::Sphere(s)));
        object
    }

    fn push_object(&mut self, kind: PrimKind, n: usize) -> u32 {
        assert!(
            self.sources.len() + n < SPHERE_BIT as usize,
            "a BVH holds fewer than 2^31 primitives (its indices keep one bit for the kind)"
        );
        self.objects.push(Object { first_prim: self.sources.len() as u32, kind });
        (self.objects.len() - 1) as u32
    }

    /// Builds the BVH on the current rayon pool (use `ThreadPool::install` to choose the number
    /// of threads; the tree is the same for any number).
    #[must_use]
    pub fn build(&self, options: &BuildOptions) -> Bvh {
        let start = Instant::now();
        let opts = BuildOptions {
            bins: options.bins.clamp(2, MAX_BINS),
            max_leaf_size: options.max_leaf_size.clamp(1, MAX_LEAF_SIZE),
            traversal_cost: if options.traversal_cost.is_finite() { options.traversal_cost.max(0.0) } else { 1.0 },
            parallel_threshold: options.parallel_threshold.max(1),
            branching: options.branching,
        };
        let mut stats = BuildStats::default();
        let classified: Vec<Result<BuildPrim, Exclusion>> =
            self.sources.par_iter().enumerate().map(|(i, s)| classify(i as u32, s)).collect();
        let mut prims = Vec::with_capacity(classified.len());
        for c in classified {
            match c {
                Ok(p) => prims.push(p),
                Err(Exclusion::Degenerate) => stats.n_degenerate += 1,
                Err(Exclusion::NonFinite) => stats.n_non_finite += 1,
                Err(Exclusion::BadIndex) => stats.n_bad_index += 1,
            }
        }
        let mut nodes = Nodes::Binary(Vec::new());
        let mut bounds = None;
        let mut packets = Vec::new();
        if !prims.is_empty() {
            let (root_bounds, _) = bounds_of_par(&prims, 4 * opts.parallel_threshold);
            let tree = build_node(&mut prims, 0, root_bounds, 0, &opts);
            tree_stats(&tree, 0, &mut stats);
            let leaf = &mut |start: u32, count: u32| {
                let first = packets.len() as u32;
                self.pack(&prims[start as usize..(start + count) as usize], &mut packets);
                Link { offset: first, meta: LEAF_BIT | (packets.len() as u32 - first) }
            };
            nodes = match opts.branching {
                Branching::Binary => Nodes::Binary(flatten_binary(&tree, leaf)),
                Branching::Quad => Nodes::Quad(flatten_wide(&tree, leaf)),
                Branching::Oct => Nodes::Oct(flatten_wide(&tree, leaf)),
            };
            bounds = Some(root_bounds);
        }
        stats.n_spheres =
            prims.iter().filter(|p| matches!(self.sources[p.prim_idx() as usize], Source::Sphere(_))).count();
        stats.n_triangles = prims.len() - stats.n_spheres;
        stats.n_packets = packets.len();
        stats.build_time = start.elapsed();
        let n_inputs = self.sources.len();
        Bvh { nodes, packets, bounds, objects: self.objects.clone(), n_inputs, stats }
    }
}

impl BvhBuilder {
    /// Appends the packets of one leaf: its triangles four at a time, each sphere alone.
    fn pack(&self, leaf: &[BuildPrim], packets: &mut Vec<Packet>) {
        let mut tris: Vec<([Vec3; 3], u32)> = Vec::with_capacity(4);
        for p in leaf {
            let idx = p.prim_idx();
            match self.sources[idx as usize] {
                Source::Triangle(t) => {
                    tris.push((t, idx));
                    if tris.len() == 4 {
                        packets.push(Packet::triangles(&tris));
                        tris.clear();
                    }
                }
                Source::Sphere(s) => packets.push(Packet::sphere(s.center, s.radius, idx)),
                Source::BadIndex => unreachable!("classify excludes placeholders"),
            }
        }
        if !tris.is_empty() {
            packets.push(Packet::triangles(&tris));
        }
    }
}

enum Exclusion {
    Degenerate,
    NonFinite,
    BadIndex,
}

fn classify(idx: u32, s: &Source) -> Result<BuildPrim, Exclusion> {
    match *s {
        Source::Triangle([a, b, c]) => {
            if !(a.is_finite() && b.is_finite() && c.is_finite()) {
                return Err(Exclusion::NonFinite);
            }
            // Zero area is a zero cross product; its squared length would overflow for edges
            // over about 4e9 and call such a triangle degenerate (issue 28: scenes larger than
            // about 2^31 units rendered black).
            let n = (b - a).cross(c - a);
            if n == Vec3::ZERO || !n.is_finite() {
                return Err(Exclusion::Degenerate);
            }
            let (a, b, c) = (Vec3A::from(a), Vec3A::from(b), Vec3A::from(c));
            Ok(BuildPrim::new(a.min(b).min(c), a.max(b).max(c), idx))
        }
        Source::Sphere(Sphere { center, radius }) => {
            if !(center.is_finite() && radius.is_finite()) {
                return Err(Exclusion::NonFinite);
            }
            if radius <= 0.0 {
                return Err(Exclusion::Degenerate);
            }
            let (lo, hi) = (Vec3A::from(center) - radius, Vec3A::from(center) + radius);
            if !(lo.is_finite() && hi.is_finite()) {
                return Err(Exclusion::NonFinite);
            }
            Ok(BuildPrim::new(lo, hi, idx))
        }
        Source::BadIndex => Err(Exclusion::BadIndex),
    }
}

/// Counts the nodes and leaves of the binary tree and its depth.
fn tree_stats(node: &BuildNode, depth: usize, stats: &mut BuildStats) {
    stats.n_nodes += 1;
    match node {
        BuildNode::Leaf { .. } => {
            stats.n_leaves += 1;
            stats.max_depth = stats.max_depth.max(depth);
        }
        BuildNode::Interior { children, .. } => children.iter().for_each(|c| tree_stats(c, depth + 1, stats)),
    }
}

/// The flattened tree in one of the two layouts.
#[derive(Clone, Debug)]
pub(crate) enum Nodes {
    Binary(Vec<NodePair>),
    Quad(Vec<NodeQuad>),
    Oct(Vec<NodeOct>),
}

/// A bounding volume hierarchy over triangles and spheres (see the crate documentation).
#[derive(Clone, Debug)]
pub struct Bvh {
    pub(crate) nodes: Nodes,
    pub(crate) packets: Vec<Packet>,
    bounds: Option<Aabb>,
    objects: Vec<Object>,
    n_inputs: usize,
    stats: BuildStats,
}

impl Bvh {
    /// A BVH over one triangle mesh in world space, built with the default options.
    #[must_use]
    pub fn from_triangles(positions: &[Vec3], triangles: &[[u32; 3]]) -> Bvh {
        let mut b = BvhBuilder::new();
        b.add_mesh(positions, triangles, Mat4::IDENTITY);
        b.build(&BuildOptions::default())
    }

    /// A BVH over world-space spheres, built with the default options.
    #[must_use]
    pub fn from_spheres(spheres: &[Sphere]) -> Bvh {
        let mut b = BvhBuilder::new();
        b.add_spheres(spheres);
        b.build(&BuildOptions::default())
    }

    /// Counts and timing of the build, including how many primitives were excluded.
    #[must_use]
    pub fn stats(&self) -> &BuildStats {
        &self.stats
    }

    /// Number of primitives in the tree (excluded ones do not count).
    #[must_use]
    pub fn n_primitives(&self) -> usize {
        self.stats.n_triangles + self.stats.n_spheres
    }

    /// Bytes held by nodes and primitive packets, and per primitive.
    #[must_use]
    pub fn memory(&self) -> MemoryUsage {
        let node_bytes = match &self.nodes {
            Nodes::Binary(n) => n.len() * size_of::<NodePair>(),
            Nodes::Quad(n) => n.len() * size_of::<NodeQuad>(),
            Nodes::Oct(n) => n.len() * size_of::<NodeOct>(),
        };
        MemoryUsage {
            node_bytes,
            primitive_bytes: self.packets.len() * size_of::<Packet>(),
            other_bytes: self.objects.len() * size_of::<Object>() + size_of::<Bvh>(),
            n_primitives: self.n_primitives(),
        }
    }

    /// Bounds of everything in the tree, or `None` when it is empty.
    #[must_use]
    pub fn bounds(&self) -> Option<illum_core::mesh::Bounds> {
        self.bounds.map(|b| illum_core::mesh::Bounds { min: b.lo.into(), max: b.hi.into() })
    }

    /// The object and index within it that input primitive `prim_idx` came from.
    #[must_use]
    pub fn origin(&self, prim_idx: u32) -> Option<PrimOrigin> {
        let k = self.objects.partition_point(|o| o.first_prim <= prim_idx).checked_sub(1)?;
        let o = self.objects[k];
        let end = self.objects.get(k + 1).map_or(u32::MAX, |n| n.first_prim);
        (prim_idx < end && (prim_idx as usize) < self.n_inputs).then_some(PrimOrigin {
            object: k as u32,
            index: prim_idx - o.first_prim,
            kind: o.kind,
        })
    }

    /// The closest hit with `t_min ≤ t < t_max`, or `None`. Rays with a NaN or infinite
    /// component, a zero direction or an empty interval hit nothing.
    #[must_use]
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        let c = self.traverse::<false>(ray)?;
        Some(self.hit(ray, c))
    }

    /// The [`Hit`] of `ray` for the nearest primitive found by a traversal.
    #[inline(always)]
    pub(crate) fn hit(&self, ray: &Ray, c: Closest) -> Hit {
        let p = &self.packets[c.packet as usize];
        let lane = c.lane as usize;
        if p.is_sphere() {
            let (center, radius) = p.sphere_data();
            let (normal, point, u, v) = sphere_surface(center, radius, ray.at(c.t));
            let error = sphere_hit_error(center, radius, normal);
            Hit { t: c.t, prim_idx: p.idx[0] & !SPHERE_BIT, u, v, normal, point, error }
        } else {
            let (a, b, d) = (p.corner(0, lane), p.corner(1, lane), p.corner(2, lane));
            let normal = illum_core::normals::unit_or_zero((b - a).cross(d - a));
            let w = 1.0 - c.u - c.v;
            let point = w * a + c.u * b + c.v * d;
            let error = hit_error(a.to_array(), b.to_array(), d.to_array(), (w, c.u, c.v), normal.to_array());
            Hit { t: c.t, prim_idx: p.idx[lane], u: c.u, v: c.v, normal, point, error }
        }
    }

    /// Whether anything lies at `t_min ≤ t < t_max` (a shadow ray); stops at the first hit.
    #[must_use]
    pub fn occluded(&self, ray: &Ray) -> bool {
        self.traverse::<true>(ray).is_some()
    }

    #[inline(always)]
    fn traverse<const ANY: bool>(&self, ray: &Ray) -> Option<Closest> {
        match &self.nodes {
            Nodes::Binary(n) => traverse::<ANY, NodePair>(n, &self.packets, ray),
            Nodes::Quad(n) => traverse::<ANY, NodeQuad>(n, &self.packets, ray),
            Nodes::Oct(n) => traverse::<ANY, NodeOct>(n, &self.packets, ray),
        }
    }

    /// Bit patterns of the nodes and the primitive order, to compare two builds exactly.
    #[cfg(test)]
    fn layout(&self) -> (Vec<Vec<u32>>, Vec<u32>) {
        let nodes = match &self.nodes {
            Nodes::Binary(n) => n.iter().map(NodePair::bits).collect(),
            Nodes::Quad(n) => n.iter().map(NodeQuad::bits).collect(),
            Nodes::Oct(n) => n.iter().map(NodeOct::bits).collect(),
        };
        (nodes, self.packets.iter().flat_map(|p| p.idx).collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::offset_ray_origin;
    use crate::sphere::intersect_sphere;
    use crate::triangle::WatertightRay;
    use illum_core::shapes::tetra_sphere;
    use proptest::prelude::*;

    /// splitmix64 (Steele, Lea and Flood 2014): a tiny seeded generator for test rays.
    struct Rng(u64);

    impl Rng {
        fn next(&mut self) -> f32 {
            self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^= z >> 31;
            (z >> 40) as f32 / (1u64 << 24) as f32
        }

        fn vec(&mut self, lo: f32, hi: f32) -> Vec3 {
            Vec3::new(self.next(), self.next(), self.next()) * (hi - lo) + Vec3::splat(lo)
        }
    }

    /// The closest hit by testing every primitive.
    fn brute_force(sources: &[Source], ray: &Ray) -> Option<(f32, u32)> {
        let w = WatertightRay::new(ray.origin, ray.direction);
        let mut best: Option<(f32, u32)> = None;
        for (i, s) in sources.iter().enumerate() {
            let t_max = best.map_or(ray.t_max, |b| b.0);
            let t = match *s {
                Source::Triangle(t) => w.intersect_one(&t.map(|p| p.to_array()), ray.t_min, t_max).map(|h| h.t),
                Source::Sphere(s) => intersect_sphere(s.center, s.radius, ray.origin, ray.direction, ray.t_min, t_max),
                Source::BadIndex => None,
            };
            if let Some(t) = t {
                best = Some((t, i as u32));
            }
        }
        best
    }

    fn mixed_scene() -> BvhBuilder {
        let mut b = BvhBuilder::new();
        let m = tetra_sphere(3);
        b.add_mesh(&m.positions, &m.triangles, Mat4::IDENTITY);
        b.add_mesh(
            &m.positions,
            &m.triangles,
            Mat4::from_translation(Vec3::new(2.5, 0.0, 0.0)) * Mat4::from_scale(Vec3::splat(0.5)),
        );
        b.add_spheres(&[
            Sphere { center: Vec3::new(-2.0, 0.5, 0.0), radius: 0.7 },
            Sphere { center: Vec3::new(0.0, 0.0, 0.0), radius: 0.5 },
            Sphere { center: Vec3::new(0.0, 2.0, 1.0), radius: 0.25 },
        ]);
        b
    }

    #[test]
    fn closest_hit_matches_brute_force_on_a_mixed_scene() {
        let b = mixed_scene();
        for branching in [Branching::Binary, Branching::Quad, Branching::Oct] {
            let bvh = b.build(&BuildOptions { max_leaf_size: 2, branching, ..BuildOptions::default() });
            matches_brute_force(&b, &bvh);
        }
    }

    fn matches_brute_force(b: &BvhBuilder, bvh: &Bvh) {
        assert_eq!(bvh.stats().n_triangles, 2 * 256);
        assert_eq!(bvh.stats().n_spheres, 3);
        let mut rng = Rng(7);
        let mut n_hits = 0;
        for i in 0..2000 {
            let origin = rng.vec(-3.0, 3.0);
            // Half the rays aim into the scene, half go anywhere.
            let direction = if i % 2 == 0 { rng.vec(-2.0, 3.0) - origin } else { rng.vec(-1.0, 1.0) };
            let ray = Ray { origin, direction, t_min: 0.0, t_max: if i % 4 == 0 { 1.5 } else { f32::INFINITY } };
            let expect = brute_force(&b.sources, &ray);
            let got = bvh.intersect(&ray);
            assert_eq!(got.map(|h| h.t), expect.map(|e| e.0), "ray {i}: {ray:?}");
            assert_eq!(bvh.occluded(&ray), expect.is_some(), "ray {i}");
            if let (Some(h), Some((_, idx))) = (got, expect) {
                n_hits += 1;
                // Equal t on two primitives (a shared edge) may pick either; both are right.
                if h.prim_idx != idx {
                    assert!(matches!(b.sources[idx as usize], Source::Triangle(_)));
                }
                assert!(h.point.abs_diff_eq(ray.at(h.t), 1e-4), "ray {i}: {h:?}");
                assert!((h.normal.length() - 1.0).abs() < 1e-5);
            }
        }
        assert!(n_hits > 300, "the scene is in the way of many rays: {n_hits}");
    }

    #[test]
    fn origin_maps_primitive_indices_back_to_objects() {
        let bvh = mixed_scene().build(&BuildOptions::default());
        assert_eq!(bvh.origin(0), Some(PrimOrigin { object: 0, index: 0, kind: PrimKind::Triangle }));
        assert_eq!(bvh.origin(300), Some(PrimOrigin { object: 1, index: 44, kind: PrimKind::Triangle }));
        assert_eq!(bvh.origin(513), Some(PrimOrigin { object: 2, index: 1, kind: PrimKind::Sphere }));
        assert_eq!(bvh.origin(515), None);
        // The sphere at the origin lies inside the first mesh; from inside it, the sphere is hit.
        let h = bvh.intersect(&Ray::new(Vec3::ZERO, Vec3::X)).expect("inside the small sphere");
        assert_eq!(bvh.origin(h.prim_idx).map(|o| o.kind), Some(PrimKind::Sphere));
        assert_eq!(h.t, 0.5);
        assert_eq!(h.normal, Vec3::X);
        // The transformed copy: its near side at x = 2.5 − 0.5.
        let h = bvh.intersect(&Ray::new(Vec3::new(2.0 - 1.0, 0.0, 0.0), Vec3::X)).expect("the second mesh");
        let o = bvh.origin(h.prim_idx).expect("a valid index");
        assert_eq!(o.object, 1);
        assert!(h.point.x > 1.9 && h.point.x <= 2.0 + 1e-6, "{h:?}");
    }

    #[test]
    fn the_tree_does_not_depend_on_the_number_of_threads() {
        let m = tetra_sphere(5);
        let mut b = BvhBuilder::new();
        b.add_mesh(&m.positions, &m.triangles, Mat4::IDENTITY);
        b.add_spheres(&[Sphere { center: Vec3::ZERO, radius: 0.3 }]);
        // A low threshold sends every path (parallel binning, join) through rayon.
        for branching in [Branching::Binary, Branching::Quad, Branching::Oct] {
            let opts = BuildOptions { parallel_threshold: 16, branching, ..BuildOptions::default() };
            let build = |threads: usize| {
                let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("a small pool");
                pool.install(|| b.build(&opts))
            };
            let one = build(1);
            for threads in [2, 4] {
                assert_eq!(one.layout(), build(threads).layout(), "{threads} threads");
            }
            // And the thresholds themselves do not change the tree.
            assert_eq!(one.layout(), b.build(&BuildOptions { branching, ..BuildOptions::default() }).layout());
            assert_eq!(one.stats().n_nodes, 2 * one.stats().n_leaves - 1);
        }
    }

    #[test]
    fn nodes_are_32_bytes_and_share_cache_lines() {
        assert_eq!((size_of::<NodePair>(), align_of::<NodePair>()), (64, 64), "two nodes of 32 bytes");
        // Wide nodes start on a 128-byte boundary (a pair of lines, which the L2 fetches
        // together); packets on a 32-byte one, so that each spans exactly three lines.
        assert_eq!((size_of::<NodeQuad>(), align_of::<NodeQuad>()), (128, 128), "four nodes of 32 bytes");
        assert_eq!((size_of::<NodeOct>(), align_of::<NodeOct>()), (256, 128), "eight nodes of 32 bytes");
        assert_eq!((size_of::<Packet>(), align_of::<Packet>()), (160, 32));
        let m = tetra_sphere(4);
        let mut b = BvhBuilder::new();
        b.add_mesh(&m.positions, &m.triangles, Mat4::IDENTITY);
        for branching in [Branching::Binary, Branching::Quad, Branching::Oct] {
            let bvh = b.build(&BuildOptions { branching, ..BuildOptions::default() });
            let (mem, s) = (bvh.memory(), bvh.stats());
            // Leaves of at most four triangles: one packet each, mostly full.
            assert_eq!(s.n_packets, s.n_leaves);
            assert!(s.n_packets < 1024 / 2, "{s:?}");
            assert_eq!(mem.primitive_bytes, 160 * s.n_packets);
            match branching {
                // Every node but the root sits in its parent's pair.
                Branching::Binary => assert_eq!(mem.node_bytes, 32 * (s.n_nodes - 1)),
                // Collapsing drops the inner binary nodes and leaves some lanes empty; every
                // leaf still has a slot of 32 bytes.
                Branching::Quad | Branching::Oct => {
                    assert!(mem.node_bytes >= 32 * s.n_leaves && mem.node_bytes < 64 * s.n_nodes, "{mem:?}")
                }
            }
            let per = mem.bytes_per_primitive();
            assert!(per > 40.0 && per < 110.0, "{per}");
            assert!(s.max_depth <= crate::build::MAX_DEPTH);
        }
    }

    #[test]
    fn degenerate_and_nan_triangles_are_excluded_and_never_hit() {
        let nan = f32::NAN;
        let positions = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(nan, 0.0, 0.0),
            Vec3::new(0.0, f32::INFINITY, 0.0),
            Vec3::new(3.0e38, 0.0, 0.0),
            Vec3::new(0.0, 3.0e38, 0.0),
        ];
        let triangles = [
            [0, 1, 2], // good
            [0, 1, 3], // collinear
            [0, 0, 2], // repeated vertex
            [0, 1, 4], // NaN
            [0, 5, 1], // infinite
            [0, 1, 9], // index out of range
            [0, 6, 7], // area overflows
        ];
        let mut b = BvhBuilder::new();
        b.add_mesh(&positions, &triangles, Mat4::IDENTITY);
        b.add_spheres(&[
            Sphere { center: Vec3::new(nan, 0.0, 0.0), radius: 1.0 },
            Sphere { center: Vec3::ZERO, radius: 0.0 },
            Sphere { center: Vec3::ZERO, radius: -1.0 },
            Sphere { center: Vec3::ZERO, radius: nan },
            Sphere { center: Vec3::new(3.0e38, 0.0, 0.0), radius: 1.0e38 },
        ]);
        let bvh = b.build(&BuildOptions::default());
        let s = bvh.stats();
        assert_eq!((s.n_triangles, s.n_spheres), (1, 0));
        assert_eq!((s.n_degenerate, s.n_non_finite, s.n_bad_index), (5, 5, 1));
        assert_eq!(s.n_excluded(), 11);
        let mut rng = Rng(3);
        for i in 0..500 {
            let ray = Ray::new(rng.vec(-2.0, 2.0), rng.vec(-1.0, 1.0));
            if let Some(h) = bvh.intersect(&ray) {
                assert_eq!(h.prim_idx, 0, "ray {i}");
                assert!(h.t.is_finite() && h.u.is_finite() && h.v.is_finite() && h.point.is_finite());
            }
        }
    }

    #[test]
    fn rays_with_nan_or_zero_components_hit_nothing_and_do_not_panic() {
        let m = tetra_sphere(2);
        let bvh = Bvh::from_triangles(&m.positions, &m.triangles);
        let nan = f32::NAN;
        let o = Vec3::new(0.0, 0.0, -3.0);
        for ray in [
            Ray::new(Vec3::new(nan, 0.0, -3.0), Vec3::Z),
            Ray::new(o, Vec3::new(0.0, nan, 1.0)),
            Ray::new(o, Vec3::ZERO),
            Ray::new(Vec3::new(0.0, f32::INFINITY, 0.0), Vec3::Z),
            Ray { t_min: nan, ..Ray::new(o, Vec3::Z) },
            Ray { t_max: nan, ..Ray::new(o, Vec3::Z) },
            Ray { t_min: 5.0, t_max: 1.0, ..Ray::new(o, Vec3::Z) },
        ] {
            assert_eq!(bvh.intersect(&ray), None, "{ray:?}");
            assert!(!bvh.occluded(&ray));
        }
        // Axis-aligned rays (zero components, reciprocal clamped) still hit.
        for d in [Vec3::X, Vec3::Y, Vec3::Z, -Vec3::X, -Vec3::Y, -Vec3::Z] {
            let h = bvh.intersect(&Ray::new(-3.0 * d, d)).expect("the sphere is in the way");
            // Level 2 is coarse: its faces come as close as 0.8 to the centre.
            assert!(h.t > 1.99 && h.t < 2.2, "{d}: {h:?}");
        }
    }

    #[test]
    fn an_empty_bvh_hits_nothing() {
        let bvh = Bvh::from_triangles(&[], &[]);
        assert_eq!(bvh.n_primitives(), 0);
        assert_eq!(bvh.bounds(), None);
        assert_eq!(bvh.intersect(&Ray::new(Vec3::ZERO, Vec3::X)), None);
        assert!(!bvh.occluded(&Ray::new(Vec3::ZERO, Vec3::X)));
    }

    /// A grid of `n × n` unit squares split into two triangles each, in the plane z = 0 with
    /// corners at integer coordinates times `scale`, shifted by `offset`.
    fn grid(n: u32, scale: f32, offset: Vec3) -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let mut positions = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                positions.push(offset + scale * Vec3::new(i as f32, j as f32, 0.0));
            }
        }
        let mut triangles = Vec::new();
        for j in 0..n {
            for i in 0..n {
                let a = j * (n + 1) + i;
                let (b, c, d) = (a + 1, a + n + 2, a + n + 1);
                // Alternate the diagonal so that vertices have 4 and 8 neighbours.
                if (i + j) % 2 == 0 {
                    triangles.extend([[a, b, c], [a, c, d]]);
                } else {
                    triangles.extend([[a, b, d], [b, c, d]]);
                }
            }
        }
        (positions, triangles)
    }

    proptest! {
        #[test]
        fn rays_at_grid_edges_and_vertices_never_slip_through(
            i in 1u32..8, j in 1u32..8, along in 0.0f32..1.0, pick in 0u32..3,
            ox in -20.0f32..28.0, oy in -20.0f32..28.0, oz in 1.0f32..30.0,
        ) {
            let (positions, triangles) = grid(8, 1.0, Vec3::ZERO);
            let mut b = BvhBuilder::new();
            b.add_mesh(&positions, &triangles, Mat4::IDENTITY);
            let bvh = b.build(&BuildOptions { max_leaf_size: 1, ..BuildOptions::default() });
            // An inner vertex, or a point on an inner grid line along x or along y: shared
            // edges, many of them on node box faces. (Boundary edges have one triangle only,
            // and a ray grazing one may miss it.)
            let target = match pick {
                0 => Vec3::new(i as f32, j as f32, 0.0),
                1 => Vec3::new(i as f32 + along, j as f32, 0.0),
                _ => Vec3::new(i as f32, j as f32 + along, 0.0),
            };
            let origin = Vec3::new(ox, oy, oz);
            let ray = Ray::new(origin, target - origin);
            let h = bvh.intersect(&ray);
            prop_assert!(h.is_some(), "{ray:?}");
            prop_assert!((h.map_or(0.0, |h| h.t) - 1.0).abs() < 1e-4);
            prop_assert!(bvh.occluded(&ray));
        }
    }

    #[test]
    fn secondary_rays_from_a_far_away_surface_do_not_re_hit_it() {
        // A tilted grid far from the origin: coordinates near 10⁵, where an ulp is 2⁻⁷.
        let (positions, triangles) = grid(16, 3.0, Vec3::new(1.0e5, -7.0e4, 3.0e4));
        let tilt = Mat4::from_translation(Vec3::new(1.0e5, -7.0e4, 3.0e4))
            * Mat4::from_rotation_x(0.3)
            * Mat4::from_rotation_y(0.2)
            * Mat4::from_translation(-Vec3::new(1.0e5, -7.0e4, 3.0e4));
        let mut b = BvhBuilder::new();
        b.add_mesh(&positions, &triangles, tilt);
        let bvh = b.build(&BuildOptions::default());
        let center = tilt.transform_point3(Vec3::new(1.0e5 + 24.0, -7.0e4 + 24.0, 3.0e4));
        let mut rng = Rng(11);
        let (mut n_primary, mut n_naive_rehits) = (0, 0);
        for _ in 0..300 {
            let eye = center + Vec3::new(0.0, 0.0, 60.0) + rng.vec(-20.0, 20.0);
            let aim = center + rng.vec(-20.0, 20.0) * Vec3::new(1.0, 1.0, 0.0);
            let ray = Ray::new(eye, aim - eye);
            let Some(h) = bvh.intersect(&ray) else { continue };
            n_primary += 1;
            // Mirror reflection and a shadow ray to a light on the same side.
            let d = ray.direction.normalize();
            let reflected = d - 2.0 * d.dot(h.normal) * h.normal;
            let r = Ray::spawn(h.point, h.normal, reflected);
            assert!(bvh.intersect(&r).is_none(), "reflected ray re-hit its surface: {h:?}");
            let light = eye + Vec3::new(5.0, 0.0, 10.0);
            assert!(!bvh.occluded(&Ray::spawn_to(h.point, h.normal, light)), "shadow acne at {h:?}");
            // Without the offset the same rays would often start behind the surface.
            let naive = Ray::new(h.point, reflected);
            n_naive_rehits += usize::from(bvh.intersect(&naive).is_some());
            // A transmitted ray (straight on) must also leave cleanly from the far side.
            let through = Ray { origin: offset_ray_origin(h.point, -h.normal * h.normal.dot(-d).signum()), ..ray };
            assert!(bvh.intersect(&through).is_none(), "transmitted ray re-hit: {h:?}");
        }
        assert!(n_primary > 200, "{n_primary}");
        // The test is sharp: without the offset, some of the same rays do re-hit.
        assert!(n_naive_rehits > 0);
    }

    #[test]
    fn spheres_are_hit_from_inside_and_outside_through_the_bvh() {
        let bvh = Bvh::from_spheres(&[
            Sphere { center: Vec3::new(0.0, 0.0, 0.0), radius: 1.0 },
            Sphere { center: Vec3::new(5.0, 0.0, 0.0), radius: 2.0 },
        ]);
        let h = bvh.intersect(&Ray::new(Vec3::new(-5.0, 0.0, 0.0), Vec3::X)).expect("outside");
        assert_eq!((h.t, h.prim_idx, h.normal, h.point), (4.0, 0, -Vec3::X, Vec3::new(-1.0, 0.0, 0.0)));
        let h = bvh.intersect(&Ray::new(Vec3::new(5.0, 0.5, 0.0), Vec3::Y)).expect("inside");
        assert_eq!((h.t, h.prim_idx, h.normal), (1.5, 1, Vec3::Y));
        // Leaving the first sphere from inside, the next hit along +x is the second one.
        let h = bvh.intersect(&Ray::spawn(Vec3::X, Vec3::X, Vec3::X)).expect("the next sphere");
        assert_eq!(h.prim_idx, 1);
        // The origin moved 256 ulps of 1.0 off the first sphere.
        assert!((h.t - 2.0).abs() < 1e-4, "{h:?}");
        assert!(!bvh.occluded(&Ray { t_max: 1.9, ..Ray::spawn(Vec3::X, Vec3::X, Vec3::X) }));
    }
}
