//! Triangulation of an OBJ or PLY face, convex or concave, by ear clipping in its plane.
//!
//! **Design.** [`reference`] is the method as textbooks state it (Meisters 1975: every simple
//! polygon with more than three corners has two "ears", three consecutive corners turning the
//! polygon's way with no other corner inside them; cut one off and repeat): the corners in a
//! vector, each candidate ear tested against every other corner. That is quadratic at best, cubic
//! at worst, and a single 100,000-corner face took 107 s (issue 28). [`triangulate`] cuts the same
//! ears in the same order, with the corners in a doubly linked ring (a cut is O(1)) and only the
//! corners that can lie inside an ear, those not strictly convex, counted in a 2-d tree whose
//! nodes an ear's test enters only where they meet its triangle (Held 2001, "FIST: Fast
//! Industrial-Strength Triangulation of Polygons", keeps reflex vertices apart for the same
//! reason): of a simple polygon, an ear's triangle holds another corner only if it holds one that
//! is not strictly convex (the corner inside it farthest from the ear's diagonal is reflex). On
//! simple polygons the two give the same triangles, which the tests check on random polygons,
//! except where a convex corner lies exactly on an ear's diagonal (the reference refuses that
//! ear, the fast method cuts it: both triangulations are valid); on polygons that cross
//! themselves both end with n − 2 triangles, not always the same ones.

use illum_core::Vec3;
use illum_core::normals::polygon_normal;

/// The polygon projected onto its plane, counter-clockwise in (u, v), with the tolerance for
/// "turns": the plane is the Newell normal's, and the projection drops its largest component.
struct Projected {
    pts: Vec<[f64; 2]>,
    eps: f64,
}

impl Projected {
    fn new(polygon: &[Vec3]) -> Projected {
        let normal = polygon_normal(polygon);
        let axis = normal.abs().max_position();
        let (u_axis, v_axis) = match axis {
            0 => (1, 2),
            1 => (2, 0),
            _ => (0, 1),
        };
        // Projected so that the polygon winds counter-clockwise in (u, v).
        let flip = normal[axis] < 0.0;
        let pts: Vec<[f64; 2]> = polygon
            .iter()
            .map(|p| {
                let (u, v) = (f64::from(p[u_axis]), f64::from(p[v_axis]));
                if flip { [v, u] } else { [u, v] }
            })
            .collect();
        let scale = pts.iter().fold(0.0f64, |m, p| m.max(p[0].abs()).max(p[1].abs())).max(f64::MIN_POSITIVE);
        Projected { pts, eps: 1e-12 * scale * scale }
    }
}

/// Twice the signed area of (a, b, c): positive when they turn counter-clockwise.
fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Whether `q`, not one of the ear's corners, lies in the closed triangle (pa, pb, pc): the test
/// of both methods. A corner at the same place as one of the ear's (a bridge to a hole repeats
/// corners) does not count.
fn blocks(q: [f64; 2], pa: [f64; 2], pb: [f64; 2], pc: [f64; 2]) -> bool {
    if q == pa || q == pb || q == pc {
        return false;
    }
    orient(pa, pb, q) >= 0.0 && orient(pb, pc, q) >= 0.0 && orient(pc, pa, q) >= 0.0
}

/// Indices into `polygon` of the n − 2 triangles of a simple polygon (convex or concave,
/// possibly with a hole joined to the outside by a bridge of repeated vertices), by ear clipping
/// in the polygon's plane; counter-clockwise polygons give counter-clockwise triangles.
///
/// Fans (0, i, i+1) are only right for convex polygons. Collinear corners give zero-area ears,
/// which callers drop. The same triangles as [`reference`] (see the module documentation), in
/// time about linear in the corners for the shapes faces have (convex, stars, combs, spirals;
/// the test `issue_28_a_face_of_100_000_corners_takes_linear_work` counts the ear tests).
#[must_use]
pub fn triangulate(polygon: &[Vec3]) -> Vec<[usize; 3]> {
    let n = polygon.len();
    if n < 3 {
        return Vec::new();
    }
    if n == 3 {
        return vec![[0, 1, 2]];
    }
    let Projected { pts, eps } = Projected::new(polygon);
    let mut next: Vec<usize> = (1..=n).map(|i| i % n).collect();
    let mut prev: Vec<usize> = (0..n).map(|i| (i + n - 1) % n).collect();
    let mut alive = vec![true; n];
    let turn = |prev: &[usize], next: &[usize], k: usize| orient(pts[prev[k]], pts[k], pts[next[k]]);
    let mut grid = Grid::new(&pts, (0..n).filter(|&k| turn(&prev, &next, k) <= eps).collect(), eps);
    let mut triangles = Vec::with_capacity(n - 2);
    // The lowest corner still in the ring: where the reference's scans by index begin.
    let mut lowest = 0;
    let mut start = 0;
    let mut m = n;
    while m > 3 {
        let is_ear = |k: usize| {
            #[cfg(test)]
            tests::WORK.with(|w| w.set(w.get() + 1));
            let (a, c) = (prev[k], next[k]);
            let (pa, pb, pc) = (pts[a], pts[k], pts[c]);
            if orient(pa, pb, pc) <= eps {
                return false;
            }
            !grid.any_inside(pa, pb, pc, |q| q != a && q != k && q != c && blocks(pts[q], pa, pb, pc))
        };
        let mut k = start;
        let mut found = None;
        for _ in 0..m {
            if is_ear(k) {
                found = Some(k);
                break;
            }
            k = next[k];
        }
        // Without a proper ear (collinear corners, or a polygon that is not simple) cut off a
        // flat corner, or failing that the most convex one (the last of equals, as `max_by`
        // picks), so that the loop always ends.
        let k = found.unwrap_or_else(|| {
            while !alive[lowest] {
                lowest += 1;
            }
            let mut k = lowest;
            let (mut flat, mut best, mut best_turn) = (None, lowest, f64::NEG_INFINITY);
            for _ in 0..m {
                let t = turn(&prev, &next, k);
                if t.abs() <= eps {
                    flat = Some(k);
                    break;
                }
                // Turns here are beyond ±eps, so `>=` orders them as `total_cmp` does.
                if t >= best_turn {
                    (best, best_turn) = (k, t);
                }
                k = next[k];
            }
            flat.unwrap_or(best)
        });
        let (a, c) = (prev[k], next[k]);
        triangles.push([a, k, c]);
        next[a] = c;
        prev[c] = a;
        alive[k] = false;
        grid.set(k, false);
        m -= 1;
        start = c;
        // Only the two neighbours' turns changed.
        for v in [a, c] {
            let not_convex = turn(&prev, &next, v) <= eps;
            grid.set(v, not_convex);
        }
    }
    let a = start;
    triangles.push(ring_from_lowest(&alive, &next, a));
    triangles
}

/// The last three corners in the reference's order: by index from the lowest.
fn ring_from_lowest(alive: &[bool], next: &[usize], any: usize) -> [usize; 3] {
    let first = (0..alive.len()).find(|&i| alive[i]).unwrap_or(any);
    [first, next[first], next[next[first]]]
}

/// The corners that may lie inside an ear, those not strictly convex, in a 2-d tree over every
/// corner (built once, leaves of up to [`LEAF`] corners) whose nodes count the members below
/// them: an ear's test descends only into nodes that hold members and whose box meets the ear's
/// triangle, so that a long thin ear (a fan over a long straight run of corners) visits the few
/// nodes along it, not everything in its bounding box.
struct Grid {
    /// The corners, in the tree's order (each node's a contiguous range).
    order: Vec<u32>,
    /// Each corner's position in `order`.
    slot: Vec<u32>,
    /// Which corners are members.
    member: Vec<bool>,
    /// The nodes: box, range of `order`, children (none for a leaf), member count.
    nodes: Vec<Node>,
    /// The leaf holding each slot of `order`, and each node's parent.
    leaf_of_slot: Vec<u32>,
    parent: Vec<u32>,
    /// How far outside an edge a box must lie to be skipped (rounding of the box's corners).
    margin: f64,
}

/// Corners per leaf of [`Grid`]'s tree at most.
const LEAF: usize = 8;

struct Node {
    lo: [f64; 2],
    hi: [f64; 2],
    start: u32,
    end: u32,
    children: Option<[u32; 2]>,
    members: u32,
}

impl Grid {
    fn new(pts: &[[f64; 2]], initial: Vec<usize>, eps: f64) -> Grid {
        let n = pts.len();
        let mut grid = Grid {
            order: (0..n as u32).collect(),
            slot: vec![0; n],
            member: vec![false; n],
            nodes: Vec::new(),
            leaf_of_slot: vec![0; n],
            parent: Vec::new(),
            margin: eps.max(f64::MIN_POSITIVE) * 16.0,
        };
        grid.build(pts, 0, n, u32::MAX);
        for (i, &k) in grid.order.iter().enumerate() {
            grid.slot[k as usize] = i as u32;
        }
        for k in initial {
            grid.set(k, true);
        }
        grid
    }

    /// Builds the node over `order[start..end]` (split at the median of its box's longer side).
    fn build(&mut self, pts: &[[f64; 2]], start: usize, end: usize, parent: u32) -> u32 {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for &k in &self.order[start..end] {
            for a in 0..2 {
                lo[a] = lo[a].min(pts[k as usize][a]);
                hi[a] = hi[a].max(pts[k as usize][a]);
            }
        }
        let idx = self.nodes.len() as u32;
        self.nodes.push(Node { lo, hi, start: start as u32, end: end as u32, children: None, members: 0 });
        self.parent.push(parent);
        if end - start <= LEAF {
            for s in start..end {
                self.leaf_of_slot[s] = idx;
            }
            return idx;
        }
        let axis = usize::from(hi[1] - lo[1] > hi[0] - lo[0]);
        let mid = start + (end - start) / 2;
        self.order[start..end]
            .select_nth_unstable_by(mid - start, |&x, &y| pts[x as usize][axis].total_cmp(&pts[y as usize][axis]));
        let left = self.build(pts, start, mid, idx);
        let right = self.build(pts, mid, end, idx);
        self.nodes[idx as usize].children = Some([left, right]);
        idx
    }

    /// Makes corner `k` a member or not.
    fn set(&mut self, k: usize, present: bool) {
        if self.member[k] == present {
            return;
        }
        self.member[k] = present;
        let mut node = self.leaf_of_slot[self.slot[k] as usize];
        while node != u32::MAX {
            let count = &mut self.nodes[node as usize].members;
            *count = if present { *count + 1 } else { *count - 1 };
            node = self.parent[node as usize];
        }
    }

    /// Whether `blocks` holds for some member that may lie in the closed counter-clockwise
    /// triangle (pa, pb, pc).
    fn any_inside(&self, pa: [f64; 2], pb: [f64; 2], pc: [f64; 2], blocks: impl Fn(usize) -> bool) -> bool {
        let tri = [pa, pb, pc];
        let (tlo, thi) = ([0, 1].map(|a| pa[a].min(pb[a]).min(pc[a])), [0, 1].map(|a| pa[a].max(pb[a]).max(pc[a])));
        // The tree is balanced, so its depth is about log₂(n / LEAF): 64 entries hold any stack.
        let mut stack = [0u32; 64];
        let mut depth = 1;
        while depth > 0 {
            depth -= 1;
            let i = stack[depth];
            #[cfg(test)]
            tests::WORK.with(|w| w.set(w.get() + 1));
            let node = &self.nodes[i as usize];
            if node.members == 0 || (0..2).any(|a| node.hi[a] < tlo[a] || node.lo[a] > thi[a]) {
                continue;
            }
            // Skipped when the box lies wholly outside one edge (with a margin for rounding).
            let corners = [node.lo, [node.hi[0], node.lo[1]], node.hi, [node.lo[0], node.hi[1]]];
            if (0..3).any(|e| corners.iter().all(|&q| orient(tri[e], tri[(e + 1) % 3], q) < -self.margin)) {
                continue;
            }
            match node.children {
                Some([l, r]) => {
                    stack[depth] = l;
                    stack[depth + 1] = r;
                    depth += 2;
                }
                None => {
                    let slots = node.start as usize..node.end as usize;
                    if self.order[slots].iter().any(|&q| self.member[q as usize] && blocks(q as usize)) {
                        return true;
                    }
                }
            }
        }
        false
    }
}

/// The textbook ear clipping that [`triangulate`] speeds up, kept as the reference it is tested
/// against: the corners in a vector, each candidate ear tested against every other corner, the
/// search for the next ear starting after the last one cut.
#[must_use]
pub fn reference(polygon: &[Vec3]) -> Vec<[usize; 3]> {
    let n = polygon.len();
    if n < 3 {
        return Vec::new();
    }
    if n == 3 {
        return vec![[0, 1, 2]];
    }
    let Projected { pts, eps } = Projected::new(polygon);
    let mut ring: Vec<usize> = (0..n).collect();
    let mut triangles = Vec::with_capacity(n - 2);
    let mut start = 0;
    while ring.len() > 3 {
        let m = ring.len();
        let corner = |k: usize| (ring[(k + m - 1) % m], ring[k % m], ring[(k + 1) % m]);
        let is_ear = |k: usize| {
            let (a, b, c) = corner(k);
            let (pa, pb, pc) = (pts[a], pts[b], pts[c]);
            if orient(pa, pb, pc) <= eps {
                return false;
            }
            !ring.iter().any(|&q| q != a && q != b && q != c && blocks(pts[q], pa, pb, pc))
        };
        let found = (0..m).map(|i| (start + i) % m).find(|&k| is_ear(k));
        let k = found.unwrap_or_else(|| {
            let turn = |k: usize| {
                let (a, b, c) = corner(k);
                orient(pts[a], pts[b], pts[c])
            };
            (0..m)
                .find(|&k| turn(k).abs() <= eps)
                .unwrap_or_else(|| (0..m).max_by(|&x, &y| turn(x).total_cmp(&turn(y))).unwrap_or(0))
        });
        let (a, b, c) = corner(k);
        triangles.push([a, b, c]);
        ring.remove(k % m);
        start = k % ring.len();
    }
    triangles.push([ring[0], ring[1], ring[2]]);
    triangles
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A star of `n` points: radius 1 and `inner` alternately.
    fn star(n: usize, inner: f32) -> Vec<Vec3> {
        (0..2 * n)
            .map(|i| {
                let a = i as f32 * std::f32::consts::PI / n as f32;
                let r = if i % 2 == 0 { 1.0 } else { inner };
                Vec3::new(r * a.cos(), r * a.sin(), 0.0)
            })
            .collect()
    }

    /// A comb: a base and `teeth` teeth.
    fn comb(teeth: usize) -> Vec<Vec3> {
        let mut p = vec![Vec3::new(0.0, 0.0, 0.0), Vec3::new(2.0 * teeth as f32, 0.0, 0.0)];
        for t in (0..teeth).rev() {
            let x = 2.0 * t as f32;
            p.extend([Vec3::new(x + 2.0, 1.0, 0.0), Vec3::new(x + 1.5, 5.0, 0.0), Vec3::new(x + 1.0, 1.0, 0.0)]);
        }
        p.pop();
        p
    }

    /// A star-shaped polygon of `n` corners at random radii (splitmix64 from a fixed seed).
    fn random_polygon(n: usize) -> Vec<Vec3> {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        (0..n)
            .map(|i| {
                state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
                let mut z = state;
                z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
                z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
                let r = 0.2 + 0.8 * ((z ^ (z >> 31)) >> 40) as f32 / (1u64 << 24) as f32;
                let a = i as f32 * std::f32::consts::TAU / n as f32;
                Vec3::new(r * a.cos(), r * a.sin(), 0.0)
            })
            .collect()
    }

    /// A thick spiral of `n` corners: out along one arm, back along another.
    fn spiral(n: usize) -> Vec<Vec3> {
        let half = n / 2;
        let turns = 5.0;
        let arm = |i: usize, r0: f32| {
            let t = i as f32 / half as f32;
            let a = t * turns * std::f32::consts::TAU;
            let r = r0 + t * turns;
            Vec3::new(r * a.cos(), r * a.sin(), 0.0)
        };
        let mut p: Vec<Vec3> = (0..half).map(|i| arm(i, 1.0)).collect();
        p.extend((0..n - half).rev().map(|i| arm(i * half / (n - half), 1.5)));
        p
    }

    /// A simple polygon from a random star-shaped outline: `n` angles, sorted, each at a random
    /// radius (so concave almost everywhere), in a random plane.
    fn random_star(angles: &[f32], radii: &[f32], tilt: f32) -> Vec<Vec3> {
        let mut a = angles.to_vec();
        a.sort_by(f32::total_cmp);
        a.dedup();
        let rot = illum_core::Mat3::from_rotation_x(tilt);
        a.iter().zip(radii).map(|(&t, &r)| rot * Vec3::new(r * t.cos(), r * t.sin(), 0.0)).collect()
    }

    fn area2(points: &[Vec3], tris: &[[usize; 3]]) -> f64 {
        let p = Projected::new(points).pts;
        tris.iter().map(|t| orient(p[t[0]], p[t[1]], p[t[2]])).sum()
    }

    #[test]
    fn shapes_give_the_references_triangles() {
        for polygon in [star(50, 0.3), comb(40), star(7, 0.9), comb(1)] {
            let t = triangulate(&polygon);
            assert_eq!(t, reference(&polygon));
            assert_eq!(t.len(), polygon.len() - 2);
            assert!(t.iter().all(|t| {
                let p = Projected::new(&polygon).pts;
                orient(p[t[0]], p[t[1]], p[t[2]]) > 0.0
            }));
        }
        // Collinear corners, a bridge of repeated corners to a hole, a polygon that folds back.
        let sq: Vec<Vec3> = [(0, 0), (1, 0), (2, 0), (2, 1), (2, 2), (1, 2), (0, 2), (0, 1)]
            .iter()
            .map(|&(x, y)| Vec3::new(x as f32, y as f32, 0.0))
            .collect();
        let holed: Vec<Vec3> = [(0, 0), (4, 0), (4, 4), (0, 4), (0, 0), (1, 1), (1, 3), (3, 3), (3, 1), (1, 1)]
            .iter()
            .map(|&(x, y)| Vec3::new(x as f32, y as f32, 0.0))
            .collect();
        let bowtie: Vec<Vec3> =
            [(0, 0), (2, 2), (2, 0), (0, 2), (1, 5)].iter().map(|&(x, y)| Vec3::new(x as f32, y as f32, 0.0)).collect();
        for polygon in [sq, holed, bowtie] {
            assert_eq!(triangulate(&polygon), reference(&polygon), "{polygon:?}");
        }
    }

    thread_local! {
        /// Ear tests and tree nodes visited by [`triangulate`] on this thread: its work, counted
        /// rather than timed.
        pub(super) static WORK: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
    }

    /// The work [`triangulate`] does on `polygon`, per corner.
    fn work_per_corner(polygon: &[Vec3]) -> (Vec<[usize; 3]>, f64) {
        WORK.with(|w| w.set(0));
        let t = triangulate(polygon);
        (t, WORK.with(std::cell::Cell::get) as f64 / polygon.len() as f64)
    }

    #[test]
    fn issue_28_a_face_of_100_000_corners_takes_linear_work() {
        // The reference tests every corner against every ear: about 10¹⁰ tests for one concave
        // face of 100,000 corners (107 s). Here the work per corner stays about the same from
        // 1,000 corners to 100,000 (a quadratic method's grows a hundredfold), for each shape of
        // face: linear for stars, combs and spirals; the random outline's big late ears make a
        // 2-d tree visit more nodes, within the same bound.
        for (name, shape) in [
            ("star", &(|n: usize| star(n / 2, 0.5)) as &dyn Fn(usize) -> Vec<Vec3>),
            ("comb", &|n: usize| comb(n / 3)),
            ("random", &|n: usize| random_polygon(n)),
            ("spiral", &|n: usize| spiral(n)),
        ] {
            let (_, small) = work_per_corner(&shape(1_000));
            let polygon = shape(100_000);
            let (t, large) = work_per_corner(&polygon);
            assert_eq!(t.len(), polygon.len() - 2, "{name}");
            let whole = orient_sum(&polygon);
            assert!((area2(&polygon, &t) - whole).abs() <= 1e-6 * whole.abs(), "{name}: the triangles cover it");
            assert!(large < 10.0 * small.max(10.0), "{name}: {small:.1} per corner at 1,000, {large:.1} at 100,000");
        }
    }

    /// Twice the polygon's own area (the shoelace formula in its plane).
    fn orient_sum(polygon: &[Vec3]) -> f64 {
        let p = Projected::new(polygon).pts;
        (1..p.len() - 1).map(|i| orient(p[0], p[i], p[i + 1])).sum()
    }

    proptest! {
        #[test]
        fn random_simple_polygons_give_the_references_triangles(
            angles in prop::collection::vec(0.0f32..std::f32::consts::TAU, 3..60),
            radii in prop::collection::vec(0.05f32..1.0, 60),
            tilt in 0.0f32..3.0,
        ) {
            // Corners sorted by angle around the origin make a simple (star-shaped) polygon only
            // when no gap between consecutive angles reaches π; otherwise an edge can cross
            // another (a case proptest found: both methods then give n − 2 triangles, not the
            // same ones, as the next test allows).
            let mut sorted = angles.clone();
            sorted.sort_by(f32::total_cmp);
            sorted.dedup();
            let wrap = std::f32::consts::TAU - sorted[sorted.len() - 1] + sorted[0];
            let widest = sorted.windows(2).map(|w| w[1] - w[0]).fold(wrap, f32::max);
            prop_assume!(widest < std::f32::consts::PI - 1e-3);
            let polygon = random_star(&angles, &radii, tilt);
            prop_assume!(polygon.len() >= 3);
            prop_assert_eq!(triangulate(&polygon), reference(&polygon));
        }

        #[test]
        fn random_polygons_that_cross_themselves_end_with_n_minus_2_triangles(
            points in prop::collection::vec((-10i32..10, -10i32..10), 3..40),
        ) {
            let polygon: Vec<Vec3> = points.iter().map(|&(x, y)| Vec3::new(x as f32, y as f32, 0.0)).collect();
            let t = triangulate(&polygon);
            prop_assert_eq!(t.len(), polygon.len() - 2);
            prop_assert!(t.iter().flatten().all(|&i| i < polygon.len()));
        }
    }
}
