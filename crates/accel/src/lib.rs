//! illum-accel: ray casting for illum's ray-based backends (Whitted ray tracing, the path
//! tracer, ray-cast radiosity form factors).
//!
//! **Design.** One [`Bvh`] holds triangles and analytic spheres. It is built as a binary tree by
//! the binned surface area heuristic (Wald 2007; [`BuildOptions`]: 16 bins, an exact SAH sweep
//! for nodes of at most 16 primitives, leaves of at most 4), in parallel with rayon and
//! deterministically: the same input gives the same tree, bit for bit, on any number of
//! threads. The tree is then flattened depth first into nodes of 32 bytes per child (a box and a
//! 32-bit child or packet offset with a count), grouped so that siblings are tested together:
//! [`Branching::Binary`] keeps both children of a node in one 64-byte cache line;
//! [`Branching::Quad`] collapses the binary tree into 4-wide nodes, each child's box one lane
//! of six 4-lane planes; [`Branching::Oct`] (the default) into 8-wide ones. A leaf's triangles
//! are copied into packets of four, stored by coordinate (160 bytes with their input indices)
//! and tested together; a sphere takes a packet of its own. The SAH counts packets, not
//! triangles, which favours full ones.
//!
//! Traversal keeps an explicit stack. A node's child boxes are slab-tested in one SIMD pass
//! against the precomputed reciprocal direction, each axis entering by the plane its sign
//! selects; the nearest child hit is entered and the others are pushed farthest first with
//! their entry distances, which lets a pop skip boxes beyond the closest hit; the lines of the
//! children pushed are prefetched then, so that their cache misses overlap the work on the
//! nearest one. Box exits are widened by 1 + 2γ (Ize 2013) so that rounding never culls a box
//! that a ray grazes. Triangles use the watertight test of Woop, Benthin and Wald (2013), four
//! lanes at a time with the paper's operations in the paper's order: a ray through an edge or
//! vertex shared by two triangles hits at least one of them. [`Bvh::intersect`] returns the
//! closest [`Hit`] (distance, input primitive index, barycentrics, unit geometric normal,
//! position); [`Bvh::occluded`] answers shadow rays at the first hit. Boxes are culled against
//! the nearest hit widened by 1 + 2⁻¹⁰ and the triangles' scaled range test is widened by
//! 1 + 2⁻²⁰ before the exact `t` test, so that the hit found does not depend on the order the
//! leaves are visited in (bar exact ties between two primitives).
//!
//! [`lanes`] traces [`LANES`] = 16 rays at once ([`Bvh::intersect_lanes`],
//! [`Bvh::occluded_lanes`], rays stored by coordinate in [`RayLanes`]), for a path tracer that
//! follows 16 paths in lockstep: a packet traversal of the 8-wide (and 4-wide) tree whose lane
//! code is compiled for AVX-512, AVX2 and the baseline and chosen at run time, with per-lane
//! arithmetic identical to the single-ray tests, handing subtrees that few lanes enter to the
//! single-ray traversal.
//!
//! Secondary rays start at [`offset_ray_origin`] (Wächter and Binder 2019), an offset along the
//! geometric normal that scales with the position's floating-point error, so they neither
//! re-hit their own surface nor leak through thin ones. Each [`Hit`] also carries its own error
//! bound along the normal ([`Hit::error`]: the point's, as pbrt-v4 bounds it, and the
//! watertight test's for a ray starting there), from which illum-trace offsets the rays that
//! leave it, by the same amount wherever in the scene the primitive lies. Degenerate or non-finite primitives are
//! left out at build time and counted in [`BuildStats`]; rays with NaN hit nothing. Meshes can be
//! instanced with a transform each through [`BvhBuilder`], which keeps the map from a primitive
//! index back to (object, triangle) ([`Bvh::origin`]). [`Bvh::memory`] reports the bytes held.
//!
//! ```
//! use illum_accel::{Bvh, BvhBuilder, BuildOptions, Ray, Sphere};
//! use illum_core::{shapes::tetra_sphere, Mat4, Vec3};
//!
//! let sphere = tetra_sphere(3);
//! let mut builder = BvhBuilder::new();
//! let mesh = builder.add_mesh(&sphere.positions, &sphere.triangles, Mat4::IDENTITY);
//! let ball = builder.add_spheres(&[Sphere { center: Vec3::new(0.5, 0.5, 3.0), radius: 0.25 }]);
//! let bvh: Bvh = builder.build(&BuildOptions::default());
//! assert_eq!(bvh.stats().n_triangles, 256);
//!
//! // A primary ray down −z passes the ball and hits the unit sphere's mesh near z = 1.
//! let hit = bvh.intersect(&Ray::new(Vec3::new(0.1, 0.2, 5.0), -Vec3::Z)).expect("in view");
//! assert!((hit.t - 4.0).abs() < 0.05);
//! assert_eq!(bvh.origin(hit.prim_idx).map(|o| o.object), Some(mesh));
//!
//! // Shadow rays from the hit: the ball is between it and one light, not the other.
//! assert!(bvh.occluded(&Ray::spawn_to(hit.point, hit.normal, Vec3::new(0.9, 0.8, 5.0))));
//! assert!(!bvh.occluded(&Ray::spawn_to(hit.point, hit.normal, Vec3::new(0.1, 0.2, 5.0))));
//!
//! // The ball itself is analytic: hit at exactly 5 − 3.25.
//! let h = bvh.intersect(&Ray::new(Vec3::new(0.5, 0.5, 5.0), -Vec3::Z)).expect("the ball");
//! assert_eq!((h.t, h.normal), (1.75, Vec3::Z));
//! assert_eq!(bvh.origin(h.prim_idx).map(|o| o.object), Some(ball));
//! ```

mod build;
mod bvh;
pub mod lanes;
mod node;
mod prefetch;
mod ray;
mod sphere;
mod traverse;
mod triangle;

pub use build::{Branching, BuildOptions, MAX_BINS, MAX_LEAF_SIZE};
pub use bvh::{BuildStats, Bvh, BvhBuilder, MemoryUsage, PrimKind, PrimOrigin};
/// The instruction sets the lane code is compiled for (illum-core's, re-exported for the lane
/// queries' callers).
pub use illum_core::isa::Isa;
pub use lanes::{HitLanes, LANES, RayLanes, lookup16, lookup32, pack as pack_lanes};
pub use ray::{Hit, Ray, TEST_ERROR, gamma, hit_error, offset_ray_origin, sphere_hit_error};
pub use sphere::Sphere;
