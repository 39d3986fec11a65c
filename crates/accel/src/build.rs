//! Binned SAH construction of the binary BVH (Wald 2007, "On fast Construction of SAH-based
//! Bounding Volume Hierarchies"), in parallel with rayon and deterministic.
//!
//! Each node bins its primitives' centroids into `bins` equal slabs of the centroids' bounds, on
//! all three axes in one pass, then sweeps the bins to price every slab boundary with the surface
//! area heuristic: cost = C_trav + (A_L·N_L + A_R·N_R) / A, against the leaf cost N (MacDonald
//! and Booth 1990), N counting packets of four triangles, the unit of a leaf test. The cheapest boundary partitions the
//! primitives in place; a node becomes a leaf when that is cheaper and it holds at most
//! `max_leaf_size` primitives. Nodes of at most 16 primitives skip the bins and price every
//! position of the sorted centroids on each axis instead (the exact SAH, and cheaper there).
//!
//! Determinism: large nodes bin in parallel chunks whose partial bins are merged by integer
//! addition and float min/max, which are exact whatever the grouping; the cost sweep and the
//! partition are serial; the two subtrees are built with `rayon::join` on disjoint halves of the
//! primitive array. So the tree and the primitive order depend only on the input, not on the
//! number of threads or their timing.

use glam::{Vec3A, Vec4, Vec4Swizzles};
use rayon::prelude::*;

/// The most bins [`BuildOptions::bins`] may ask for.
pub const MAX_BINS: usize = 32;
/// The most primitives [`BuildOptions::max_leaf_size`] may put in a leaf.
pub const MAX_LEAF_SIZE: usize = 8;
/// Below this depth splits follow the SAH; deeper, they halve the primitives by the median
/// centroid, which bounds the depth of any tree (and so the traversal stack) by [`MAX_DEPTH`].
const MAX_SAH_DEPTH: usize = 48;
/// No leaf is deeper than this: 32 halvings reduce any count below 2³² to one.
pub(crate) const MAX_DEPTH: usize = MAX_SAH_DEPTH + 32;

/// How many children the flattened nodes have. The build is binary either way; a 4- or 8-wide
/// tree is the binary one collapsed, each node taking up to four or eight of its descendants.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Branching {
    /// Two children per node: one 64-byte line holds both boxes.
    Binary,
    /// Four children per node (two lines), tested in one 4-lane SIMD slab test.
    Quad,
    /// Eight children per node (four lines), tested in two 4-lane slab tests; the default, the
    /// fastest of the three on the benchmark of docs/performance.md once children are
    /// prefetched (a random ray visits 7.8 nodes instead of 11.6, so its chain of dependent
    /// misses is shorter).
    Oct,
}

/// Parameters of the build. The defaults suit both coherent and incoherent rays (measured in
/// docs/performance.md, "Ray casting").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BuildOptions {
    /// Number of centroid bins per axis, 2 to [`MAX_BINS`] (Wald uses 16; 32 gives slightly
    /// better trees at a slightly slower build).
    pub bins: usize,
    /// Largest leaf in primitives, 1 to [`MAX_LEAF_SIZE`]. Leaves test their triangles in
    /// packets of four, so the default 4 is one packet.
    pub max_leaf_size: usize,
    /// Cost of visiting a node relative to testing one packet of up to four triangles (the
    /// SAH's C_trav / C_isect). The SAH prices binary nodes, and the flattened tree merges
    /// about three levels of them into one 8-wide node, whose visit costs less than a packet
    /// test: the default 0.3 reflects that. With 1.0 the SAH kept walls of the Cornell box
    /// that face each other in one leaf (one box spanning the room, entered by every ray), and
    /// the path tracer ran 12 % more instructions per sample; the 1M-triangle sphere of the
    /// ray-casting benchmark gets the same tree within 0.6 % of its nodes either way.
    pub traversal_cost: f32,
    /// Nodes with at least this many primitives build their two subtrees in parallel; at 16
    /// times this they also bin in parallel chunks. Changing it never changes the tree.
    pub parallel_threshold: usize,
    /// Node width of the flattened tree.
    pub branching: Branching,
}

impl Default for BuildOptions {
    fn default() -> BuildOptions {
        BuildOptions {
            bins: 16,
            max_leaf_size: 4,
            traversal_cost: 0.3,
            parallel_threshold: 4096,
            branching: Branching::Oct,
        }
    }
}

/// A primitive's bounds during the build. `lo.w` holds the bits of its input index.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BuildPrim {
    lo: Vec4,
    hi: Vec4,
}

impl BuildPrim {
    pub(crate) fn new(lo: Vec3A, hi: Vec3A, prim_idx: u32) -> BuildPrim {
        BuildPrim { lo: lo.extend(f32::from_bits(prim_idx)), hi: hi.extend(0.0) }
    }

    pub(crate) fn prim_idx(&self) -> u32 {
        self.lo.w.to_bits()
    }

    // The spare lane is overwritten (xyzz): an index's bits make a denormal float, and SIMD
    // arithmetic on denormals, even in an unused lane, costs a microcode assist each time.
    fn lo(&self) -> Vec3A {
        Vec3A::from_vec4(self.lo.xyzz())
    }

    fn hi(&self) -> Vec3A {
        Vec3A::from_vec4(self.hi.xyzz())
    }

    /// Twice the centroid (the factor cancels in every use).
    fn centroid2(&self) -> Vec3A {
        self.lo() + self.hi()
    }
}

/// An axis-aligned box as the build handles it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Aabb {
    pub(crate) lo: Vec3A,
    pub(crate) hi: Vec3A,
}

impl Aabb {
    const EMPTY: Aabb = Aabb { lo: Vec3A::INFINITY, hi: Vec3A::NEG_INFINITY };

    fn grow(self, lo: Vec3A, hi: Vec3A) -> Aabb {
        Aabb { lo: self.lo.min(lo), hi: self.hi.max(hi) }
    }

    fn union(self, o: Aabb) -> Aabb {
        self.grow(o.lo, o.hi)
    }

    /// Half the surface area; only ratios matter.
    pub(crate) fn half_area(&self) -> f32 {
        let d = self.hi - self.lo;
        d.x * d.y + d.y * d.z + d.z * d.x
    }
}

/// The bounds of primitives and, separately, of their (doubled) centroids.
fn bounds_of(prims: &[BuildPrim]) -> (Aabb, Aabb) {
    prims.iter().fold((Aabb::EMPTY, Aabb::EMPTY), |(b, c), p| {
        let c2 = p.centroid2();
        (b.grow(p.lo(), p.hi()), c.grow(c2, c2))
    })
}

/// [`bounds_of`] in parallel chunks; exact, so the same as the serial fold.
pub(crate) fn bounds_of_par(prims: &[BuildPrim], chunk: usize) -> (Aabb, Aabb) {
    prims
        .par_chunks(chunk.max(1))
        .map(bounds_of)
        .reduce(|| (Aabb::EMPTY, Aabb::EMPTY), |(b0, c0), (b1, c1)| (b0.union(b1), c0.union(c1)))
}

/// The binary tree as built, before it is flattened.
#[derive(Debug)]
pub(crate) enum BuildNode {
    /// Primitives `start .. start + count` of the reordered array.
    Leaf { bounds: Aabb, start: u32, count: u32 },
    /// Two children.
    Interior { bounds: Aabb, children: Box<[BuildNode; 2]> },
}

impl BuildNode {
    pub(crate) fn bounds(&self) -> &Aabb {
        match self {
            BuildNode::Leaf { bounds, .. } | BuildNode::Interior { bounds, .. } => bounds,
        }
    }
}

#[derive(Clone, Copy)]
struct Bin {
    bounds: Aabb,
    count: u32,
}

impl Bin {
    const EMPTY: Bin = Bin { bounds: Aabb::EMPTY, count: 0 };
}

/// Maps centroids to bins on all three axes.
#[derive(Clone, Copy)]
struct Binning {
    origin: Vec3A,
    scale: Vec3A,
    last: u32,
}

impl Binning {
    fn new(centroids: &Aabb, bins: usize) -> Binning {
        let extent = centroids.hi - centroids.lo;
        // A flat axis puts everything in bin 0, where no boundary separates anything.
        let scale = Vec3A::select(extent.cmpgt(Vec3A::ZERO), Vec3A::splat(bins as f32) / extent, Vec3A::ZERO);
        Binning { origin: centroids.lo, scale, last: bins as u32 - 1 }
    }

    /// Bin of a doubled centroid on each axis: the scaled offset less ½, clamped to [0, last],
    /// rounded to an integer by adding 2²³ (after which the integer sits in the low mantissa
    /// bits; cheaper than three saturating casts), which is the offset's floor but for ties.
    /// The map is monotonic and the same in binning and partitioning, which is all the SAH needs
    /// of it. NaN (0·∞ on a nearly flat axis) clamps to 0.
    fn index(&self, c2: Vec3A) -> [usize; 3] {
        const ROUND: f32 = 8_388_608.0;
        let x = (c2 - self.origin) * self.scale - Vec3A::splat(0.5);
        let k = x.max(Vec3A::ZERO).min(Vec3A::splat(self.last as f32)) + ROUND;
        k.to_array().map(|k| (k.to_bits() & 0xff) as usize)
    }
}

type Bins = [[Bin; MAX_BINS]; 3];

fn bin_into(bins: &mut Bins, prims: &[BuildPrim], binning: &Binning) {
    for p in prims {
        let k = binning.index(p.centroid2());
        let (lo, hi) = (p.lo(), p.hi());
        for axis in 0..3 {
            let b = &mut bins[axis][k[axis]];
            b.bounds = b.bounds.grow(lo, hi);
            b.count += 1;
        }
    }
}

fn merge_bins(mut a: Box<Bins>, b: Box<Bins>) -> Box<Bins> {
    for (axis_a, axis_b) in a.iter_mut().zip(b.iter()) {
        for (x, y) in axis_a.iter_mut().zip(axis_b.iter()) {
            x.bounds = x.bounds.union(y.bounds);
            x.count += y.count;
        }
    }
    a
}

/// The cheapest SAH split of a node: on `axis`, at bin boundary (or sorted position) `at`.
#[derive(Clone, Copy)]
struct Split {
    axis: usize,
    at: usize,
    /// C_trav + (A_L·N_L + A_R·N_R) / A.
    cost: f32,
    left: Aabb,
    right: Aabb,
}

fn binned_split(prims: &[BuildPrim], bounds: &Aabb, binning: &Binning, opts: &BuildOptions) -> Option<Split> {
    let n_bins = opts.bins;
    let par = opts.parallel_threshold;
    let mut serial_bins;
    let parallel_bins;
    let bins: &Bins = if prims.len() >= 16 * par {
        parallel_bins = prims
            .par_chunks(4 * par)
            .map(|c| {
                let mut b = Box::new([[Bin::EMPTY; MAX_BINS]; 3]);
                bin_into(&mut b, c, binning);
                b
            })
            .reduce(|| Box::new([[Bin::EMPTY; MAX_BINS]; 3]), merge_bins);
        &parallel_bins
    } else {
        serial_bins = [[Bin::EMPTY; MAX_BINS]; 3];
        bin_into(&mut serial_bins, prims, binning);
        &serial_bins
    };
    let area = bounds.half_area();
    let mut best: Option<Split> = None;
    for (axis, bins) in bins.iter().enumerate() {
        // right[i]: bins i.. merged, for i in 1..n_bins.
        let mut right = [Bin::EMPTY; MAX_BINS];
        let mut acc = Bin::EMPTY;
        for i in (1..n_bins).rev() {
            acc = Bin { bounds: acc.bounds.union(bins[i].bounds), count: acc.count + bins[i].count };
            right[i] = acc;
        }
        let mut left = Bin::EMPTY;
        for i in 1..n_bins {
            left = Bin { bounds: left.bounds.union(bins[i - 1].bounds), count: left.count + bins[i - 1].count };
            let r = right[i];
            if left.count == 0 || r.count == 0 {
                continue;
            }
            // A_L·N_L + A_R·N_R; C_trav and the division by A come once, at the end.
            let cost =
                left.bounds.half_area() * blocks(left.count as usize) + r.bounds.half_area() * blocks(r.count as usize);
            // Strictly cheaper wins, so ties keep the lowest axis and bin: deterministic.
            if best.is_none_or(|b| cost < b.cost) {
                best = Some(Split { axis, at: i, cost, left: left.bounds, right: r.bounds });
            }
        }
    }
    best.map(|b| Split { cost: opts.traversal_cost + b.cost / area, ..b })
}

/// Nodes this small evaluate every split position of the centroid order exactly (a full SAH
/// sweep), which is cheaper than setting up bins and finds the best split.
const SWEEP_MAX: usize = 16;

/// Centroid order on `axis`, ties broken by input index: a total order, so sorting by it is
/// deterministic.
fn by_centroid(axis: usize) -> impl Fn(&BuildPrim, &BuildPrim) -> std::cmp::Ordering {
    move |a, b| a.centroid2()[axis].total_cmp(&b.centroid2()[axis]).then(a.prim_idx().cmp(&b.prim_idx()))
}

fn sweep_split(prims: &[BuildPrim], bounds: &Aabb, opts: &BuildOptions) -> Option<Split> {
    let n = prims.len();
    debug_assert!((2..=SWEEP_MAX).contains(&n));
    let area = bounds.half_area();
    let mut best: Option<Split> = None;
    for axis in 0..3 {
        // Sort integer keys (centroid bits in a monotonic encoding, then the position):
        // much faster than comparing floats through a closure, and the same order.
        let mut keys = [0u64; SWEEP_MAX];
        for (k, p) in keys.iter_mut().zip(prims) {
            *k = u64::from(monotonic_bits(p.centroid2()[axis])) << 32;
        }
        for (i, k) in keys[..n].iter_mut().enumerate() {
            *k |= i as u64;
        }
        keys[..n].sort_unstable();
        let at = |i: usize| &prims[(keys[i] & 0xffff_ffff) as usize];
        let mut right = [Aabb::EMPTY; SWEEP_MAX];
        let mut acc = Aabb::EMPTY;
        for i in (1..n).rev() {
            acc = acc.grow(at(i).lo(), at(i).hi());
            right[i] = acc;
        }
        let mut left = Aabb::EMPTY;
        for (i, r) in right.iter().enumerate().take(n).skip(1) {
            left = left.grow(at(i - 1).lo(), at(i - 1).hi());
            let cost = left.half_area() * blocks(i) + r.half_area() * blocks(n - i);
            if best.is_none_or(|b| cost < b.cost) {
                best = Some(Split { axis, at: i, cost, left, right: *r });
            }
        }
    }
    best.map(|b| Split { cost: opts.traversal_cost + b.cost / area, ..b })
}

/// Maps a float's bits to an unsigned integer of the same order (for non-NaN floats).
fn monotonic_bits(x: f32) -> u32 {
    let b = x.to_bits();
    if b & 0x8000_0000 != 0 { !b } else { b | 0x8000_0000 }
}

/// Sorts `prims` by centroid on `axis`, keeping the original order among equal centroids, as
/// [`sweep_split`] ranks them.
fn sort_by_centroid(prims: &mut [BuildPrim], axis: usize) {
    prims.sort_by_key(|p| monotonic_bits(p.centroid2()[axis]));
}

/// Cost of testing `n` primitives: leaves store triangles in packets of four, tested at once,
/// so the SAH counts packets (Embree's "block size"), which favours full packets.
fn blocks(n: usize) -> f32 {
    n.div_ceil(4) as f32
}

/// How a node's primitives are divided: the first `mid` (moved to the front) go left.
struct Division {
    mid: usize,
    left: Aabb,
    right: Aabb,
}

/// Chooses a division of `prims`, or `None` for a leaf.
fn divide(prims: &mut [BuildPrim], bounds: &Aabb, depth: usize, opts: &BuildOptions) -> Option<Division> {
    let n = prims.len();
    let must_split = n > opts.max_leaf_size;
    let worth = |s: &Split| must_split || s.cost < blocks(n);
    let mut centroids = None;
    if depth < MAX_SAH_DEPTH {
        if n <= SWEEP_MAX {
            if let Some(s) = sweep_split(prims, bounds, opts).filter(worth) {
                sort_by_centroid(prims, s.axis);
                return Some(Division { mid: s.at, left: s.left, right: s.right });
            }
        } else {
            let par = opts.parallel_threshold;
            let (_, c) = if n >= 16 * par { bounds_of_par(prims, 4 * par) } else { bounds_of(prims) };
            let binning = Binning::new(&c, opts.bins);
            if let Some(s) = binned_split(prims, bounds, &binning, opts).filter(worth) {
                let mid = partition(prims, |p| binning.index(p.centroid2())[s.axis] < s.at);
                debug_assert!(mid > 0 && mid < n, "binning and partition use the same bin index");
                return Some(Division { mid, left: s.left, right: s.right });
            }
            centroids = Some(c);
        }
    }
    if !must_split {
        return None;
    }
    // No usable boundary (all centroids in one bin, or too deep): halve at the median centroid
    // of the widest axis.
    let c = centroids.unwrap_or_else(|| bounds_of(prims).1);
    let extent = c.hi - c.lo;
    let axis = if extent.x >= extent.y && extent.x >= extent.z {
        0
    } else if extent.y >= extent.z {
        1
    } else {
        2
    };
    let mid = n / 2;
    prims.select_nth_unstable_by(mid, by_centroid(axis));
    Some(Division { mid, left: bounds_of(&prims[..mid]).0, right: bounds_of(&prims[mid..]).0 })
}

/// Moves the primitives satisfying `goes_left` to the front; returns how many there are.
fn partition(prims: &mut [BuildPrim], goes_left: impl Fn(&BuildPrim) -> bool) -> usize {
    let (mut i, mut j) = (0, prims.len());
    while i < j {
        if goes_left(&prims[i]) {
            i += 1;
        } else {
            j -= 1;
            prims.swap(i, j);
        }
    }
    i
}

/// Builds the subtree over `prims`, which start at `start` in the whole array.
pub(crate) fn build_node(
    prims: &mut [BuildPrim],
    start: usize,
    bounds: Aabb,
    depth: usize,
    opts: &BuildOptions,
) -> BuildNode {
    let n = prims.len();
    let division = if n == 1 { None } else { divide(prims, &bounds, depth, opts) };
    let Some(Division { mid, left, right }) = division else {
        return BuildNode::Leaf { bounds, start: start as u32, count: n as u32 };
    };
    let (lp, rp) = prims.split_at_mut(mid);
    let (l, r) = if n >= opts.parallel_threshold {
        rayon::join(
            || build_node(lp, start, left, depth + 1, opts),
            || build_node(rp, start + mid, right, depth + 1, opts),
        )
    } else {
        (build_node(lp, start, left, depth + 1, opts), build_node(rp, start + mid, right, depth + 1, opts))
    };
    BuildNode::Interior { bounds, children: Box::new([l, r]) }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn prim(lo: [f32; 3], hi: [f32; 3], idx: u32) -> BuildPrim {
        BuildPrim::new(Vec3A::from_array(lo), Vec3A::from_array(hi), idx)
    }

    #[test]
    fn build_prim_keeps_its_index_in_the_spare_lane() {
        let p = prim([0.0; 3], [1.0; 3], 0x7fc0_1234);
        assert_eq!(p.prim_idx(), 0x7fc0_1234, "even a NaN bit pattern survives");
        assert_eq!(p.centroid2(), Vec3A::ONE);
    }

    #[test]
    fn sah_splits_two_clusters_between_them() {
        // Four unit boxes at x = 0..1 and four at x = 10..11: the split separates the clusters.
        let mut prims: Vec<_> = (0..8)
            .map(|i| {
                let x = if i % 2 == 0 { 0.0 } else { 10.0 };
                prim([x, i as f32, 0.0], [x + 1.0, i as f32 + 1.0, 1.0], i)
            })
            .collect();
        let (bounds, _) = bounds_of(&prims);
        let opts = BuildOptions { max_leaf_size: 4, ..BuildOptions::default() };
        let BuildNode::Interior { children, .. } = build_node(&mut prims, 0, bounds, 0, &opts) else {
            panic!("eight primitives in two clusters must split");
        };
        for (child, x) in children.iter().zip([0.0, 10.0]) {
            let b = child.bounds();
            assert_eq!((b.lo.x, b.hi.x), (x, x + 1.0));
        }
    }

    #[test]
    fn identical_primitives_are_halved_down_to_leaves() {
        let mut prims: Vec<_> = (0..20).map(|i| prim([0.0; 3], [1.0; 3], i)).collect();
        let (bounds, _) = bounds_of(&prims);
        let opts = BuildOptions { max_leaf_size: 2, ..BuildOptions::default() };
        fn leaves(n: &BuildNode, out: &mut Vec<(u32, u32)>) {
            match n {
                BuildNode::Leaf { start, count, .. } => out.push((*start, *count)),
                BuildNode::Interior { children, .. } => children.iter().for_each(|c| leaves(c, out)),
            }
        }
        let mut out = Vec::new();
        leaves(&build_node(&mut prims, 0, bounds, 0, &opts), &mut out);
        assert!(out.iter().all(|&(_, c)| (1..=2).contains(&c)));
        assert_eq!(out.iter().map(|&(_, c)| c).sum::<u32>(), 20);
        // Leaves tile the array in order.
        let mut next = 0;
        for (s, c) in out {
            assert_eq!(s, next);
            next += c;
        }
    }
}
