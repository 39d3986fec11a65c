//! The flattened node layouts traversal reads: binary (two children per 64-byte line), 4-wide
//! (four children per two lines) and 8-wide (eight per four lines), all with 32 bytes per child,
//! and the flattening of the built binary tree into each.

use glam::{Vec4, Vec4Swizzles};

use crate::build::{Aabb, BuildNode};
use crate::traverse::RayData;

/// Marks a leaf in a [`Link`]'s meta word; the low bits hold its primitive count.
pub(crate) const LEAF_BIT: u32 = 1 << 31;

/// Ize 2013 ("Robust BVH Ray Traversal", JCGT 2(2)): scaling the exit distance of a slab test by
/// 1 + 2γ₃, γ_n = nε/(1 − nε), ε = 2⁻²⁴, makes it conservative despite rounding, so that a ray
/// grazing a box face still enters the box (needed for watertightness across boxes). Wide
/// nodes fold it into the reciprocal direction, which costs one more rounding: γ₄ covers it.
const ROBUST_EXIT: f32 = 1.0 + 2.0 * gamma(3);
pub(crate) const ROBUST_EXIT_RCP: f32 = 1.0 + 2.0 * gamma(4);

/// γ_n = nε / (1 − nε) with ε = 2⁻²⁴ (Higham; pbrt's notation).
const fn gamma(n: u32) -> f32 {
    let e = n as f32 * f32::EPSILON * 0.5;
    e / (1.0 - e)
}

/// What a child slot points to: for a leaf, `offset` is its first packet of primitives and
/// `meta` is `LEAF_BIT | number of packets`; for an interior node, `offset` is the index of the
/// wide node holding its children and `meta` is 0.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(C)]
pub(crate) struct Link {
    pub(crate) offset: u32,
    pub(crate) meta: u32,
}

impl Link {
    /// A leaf with no primitives: what unused child slots hold.
    pub(crate) const EMPTY: Link = Link { offset: 0, meta: LEAF_BIT };

    pub(crate) fn is_leaf(self) -> bool {
        self.meta & LEAF_BIT != 0
    }

    pub(crate) fn packets(self) -> std::ops::Range<usize> {
        self.offset as usize..(self.offset + (self.meta & !LEAF_BIT)) as usize
    }
}

/// A node holding the boxes and links of its children, tested together.
pub(crate) trait WideNode: Copy + Send + Sync {
    /// Which children the ray's interval `[t_min, t_far]` overlaps (bit i for child i); their
    /// entry distances go to `t[i]`.
    fn entry(&self, r: &RayData, t_far: f32, t: &mut [f32; 8]) -> u32;
    /// Child `i` (taken modulo the width).
    fn link(&self, i: usize) -> Link;
}

/// Two sibling nodes in one 64-byte cache line, 32 bytes each: their boxes stored by axis
/// (`x = (lo_x₀, lo_x₁, hi_x₀, hi_x₁)`, likewise y and z) so that one SIMD slab test checks
/// both, and their links.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(64))]
pub(crate) struct NodePair {
    x: Vec4,
    y: Vec4,
    z: Vec4,
    link: [Link; 2],
}

impl NodePair {
    fn new(b: [&Aabb; 2], link: [Link; 2]) -> NodePair {
        let [b0, b1] = b;
        NodePair {
            x: Vec4::new(b0.lo.x, b1.lo.x, b0.hi.x, b1.hi.x),
            y: Vec4::new(b0.lo.y, b1.lo.y, b0.hi.y, b1.hi.y),
            z: Vec4::new(b0.lo.z, b1.lo.z, b0.hi.z, b1.hi.z),
            link,
        }
    }

    #[cfg(test)]
    pub(crate) fn bits(&self) -> Vec<u32> {
        let mut v: Vec<u32> = [self.x, self.y, self.z].iter().flat_map(|q| q.to_array().map(f32::to_bits)).collect();
        v.extend(self.link.iter().flat_map(|l| [l.offset, l.meta]));
        v
    }
}

impl WideNode for NodePair {
    /// Slab test (Kay and Kajiya 1986) of both boxes at once; lanes 2 and 3 repeat 0 and 1.
    /// The clamped reciprocal direction keeps NaN out (0·∞ never occurs), so min and max need
    /// no NaN rules.
    #[inline(always)]
    fn entry(&self, r: &RayData, t_far: f32, t: &mut [f32; 8]) -> u32 {
        let tx = (self.x - r.origin[0]) * r.inv_dir[0];
        let ty = (self.y - r.origin[1]) * r.inv_dir[1];
        let tz = (self.z - r.origin[2]) * r.inv_dir[2];
        let (sx, sy, sz) = (tx.zwxy(), ty.zwxy(), tz.zwxy());
        let t_enter = tx.min(sx).max(ty.min(sy)).max(tz.min(sz)).max(r.t_min);
        let t_exit = (tx.max(sx).min(ty.max(sy)).min(tz.max(sz)) * ROBUST_EXIT).min(Vec4::splat(t_far));
        t_enter.write_to_slice(&mut t[..4]);
        t_enter.cmple(t_exit).bitmask() & 3
    }

    #[inline(always)]
    fn link(&self, i: usize) -> Link {
        self.link[i & 1]
    }
}

/// Four sibling nodes per 128 bytes (two cache lines), 32 bytes each: the six planes of their
/// boxes by lane (`planes = [lo_x, lo_y, lo_z, hi_x, hi_y, hi_z]`), and their links; `H` such
/// groups make a node of `4·H` children (`H = 1`: 4-wide, `H = 2`: 8-wide). Unused lanes hold
/// the point box at (+∞, +∞, +∞), which no ray enters.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(128))]
pub(crate) struct NodeWide<const H: usize> {
    pub(crate) planes: [[Vec4; 6]; H],
    link: [[Link; 4]; H],
}

/// Four children per node.
pub(crate) type NodeQuad = NodeWide<1>;
/// Eight children per node.
pub(crate) type NodeOct = NodeWide<2>;

impl<const H: usize> NodeWide<H> {
    fn new(children: &[(&Aabb, Link)]) -> NodeWide<H> {
        debug_assert!(children.len() <= 4 * H);
        let mut n = NodeWide { planes: [[Vec4::INFINITY; 6]; H], link: [[Link::EMPTY; 4]; H] };
        for (i, (b, link)) in children.iter().enumerate() {
            let (h, lane) = (i / 4, i % 4);
            for axis in 0..3 {
                n.planes[h][axis][lane] = b.lo[axis];
                n.planes[h][axis + 3][lane] = b.hi[axis];
            }
            n.link[h][lane] = *link;
        }
        n
    }

    /// The box of child `i < 4·H` as `[lo_x, lo_y, lo_z, hi_x, hi_y, hi_z]` (all +∞ in an
    /// unused slot).
    #[inline(always)]
    pub(crate) fn child_box(&self, i: usize) -> [f32; 6] {
        let (h, lane) = ((i / 4) % H, i % 4);
        // Through `AsRef`, a load at the lane's offset: glam's `Vec4` index is a match, which
        // compiled to a jump table, an indirect branch per child that mispredicted.
        std::array::from_fn(|plane| {
            let v: &[f32; 4] = self.planes[h][plane].as_ref();
            v[lane]
        })
    }

    #[cfg(test)]
    pub(crate) fn bits(&self) -> Vec<u32> {
        let mut v: Vec<u32> = self.planes.iter().flatten().flat_map(|q| q.to_array().map(f32::to_bits)).collect();
        v.extend(self.link.iter().flatten().flat_map(|l| [l.offset, l.meta]));
        v
    }
}

impl<const H: usize> WideNode for NodeWide<H> {
    /// Slab test of four boxes at once per group. The plane each axis enters by is chosen by
    /// the sign of the direction (Williams et al. 2005, "An Efficient and Robust Ray–Box
    /// Intersection Algorithm"), precomputed per ray as plane indices, so no min/max sorts the
    /// slab distances and the chain from load to mask is short. Exits use the reciprocal
    /// widened by Ize's factor. An unused lane's box at +∞ is entered at +∞ when the ray goes
    /// up an axis and left at −∞ when it goes down one: never hit. No NaN arises (see
    /// [`RayData`]).
    #[inline(always)]
    fn entry(&self, r: &RayData, t_far: f32, t: &mut [f32; 8]) -> u32 {
        let mut mask = 0;
        for h in 0..H {
            let p = &self.planes[h];
            // Axis a is entered by plane a (lo) going up, a + 3 (hi) going down.
            let near = |a: usize| (p[a + 3 * usize::from(r.down[a])] - r.origin[a]) * r.inv_dir[a];
            let far = |a: usize| (p[a + 3 * usize::from(!r.down[a])] - r.origin[a]) * r.inv_dir_exit[a];
            let t_enter = near(0).max(near(1)).max(near(2).max(r.t_min));
            let t_exit = far(0).min(far(1)).min(far(2).min(Vec4::splat(t_far)));
            t_enter.write_to_slice(&mut t[4 * h..4 * h + 4]);
            mask |= t_enter.cmple(t_exit).bitmask() << (4 * h);
        }
        mask
    }

    #[inline(always)]
    fn link(&self, i: usize) -> Link {
        self.link[(i / 4) % H][i % 4]
    }
}

/// The link to a leaf, made by `leaf(start, count)` from its primitive range (which writes its
/// packets), or `None` for an interior node.
fn leaf_link(node: &BuildNode, leaf: &mut impl FnMut(u32, u32) -> Link) -> Option<Link> {
    match node {
        BuildNode::Leaf { start, count, .. } => Some(leaf(*start, *count)),
        BuildNode::Interior { .. } => None,
    }
}

/// The binary tree as [`NodePair`]s, depth first; node 0 holds the root's children (or the root
/// leaf beside an empty one). `leaf` turns a leaf's primitive range into a link.
pub(crate) fn flatten_binary(root: &BuildNode, leaf: &mut impl FnMut(u32, u32) -> Link) -> Vec<NodePair> {
    fn go(node: &BuildNode, out: &mut Vec<NodePair>, leaf: &mut impl FnMut(u32, u32) -> Link) -> Link {
        if let Some(link) = leaf_link(node, leaf) {
            return link;
        }
        let BuildNode::Interior { children, .. } = node else { unreachable!("not a leaf") };
        let slot = out.len();
        out.push(NodePair::new([children[0].bounds(), children[1].bounds()], [Link::EMPTY; 2]));
        let links = [go(&children[0], out, leaf), go(&children[1], out, leaf)];
        out[slot].link = links;
        Link { offset: slot as u32, meta: 0 }
    }
    let mut out = Vec::new();
    if let Some(link) = leaf_link(root, leaf) {
        let empty = Aabb { lo: root.bounds().lo, hi: root.bounds().lo };
        out.push(NodePair::new([root.bounds(), &empty], [link, Link::EMPTY]));
    } else {
        go(root, &mut out, leaf);
    }
    out
}

/// The binary tree collapsed into [`NodeWide`]s of up to `4·H` children: each takes the two
/// children of a binary node and keeps opening the child with the largest surface area (the
/// likeliest to be entered) until it has enough. Node 0 holds the root's; the interior
/// children of a node are adjacent, laid out depth first.
pub(crate) fn flatten_wide<const H: usize>(
    root: &BuildNode,
    leaf: &mut impl FnMut(u32, u32) -> Link,
) -> Vec<NodeWide<H>> {
    /// Fills slot `slot` with interior `node`: its interior children get adjacent slots, then
    /// each is filled in turn, so that siblings share cache lines and DRAM pages.
    fn go<const H: usize>(
        node: &BuildNode,
        slot: usize,
        out: &mut Vec<NodeWide<H>>,
        leaf: &mut impl FnMut(u32, u32) -> Link,
    ) {
        let kids = open(node, 4 * H);
        let n_interior = kids.iter().filter(|k| matches!(k, BuildNode::Interior { .. })).count();
        let mut next = out.len();
        out.extend(std::iter::repeat_n(NodeWide::new(&[]), n_interior));
        let links: Vec<Link> = kids
            .iter()
            .map(|k| {
                leaf_link(k, leaf).unwrap_or_else(|| {
                    next += 1;
                    Link { offset: (next - 1) as u32, meta: 0 }
                })
            })
            .collect();
        let children: Vec<(&Aabb, Link)> = kids.iter().map(|k| k.bounds()).zip(links.iter().copied()).collect();
        out[slot] = NodeWide::new(&children);
        for (k, link) in kids.iter().zip(&links) {
            if !link.is_leaf() {
                go(k, link.offset as usize, out, leaf);
            }
        }
    }
    let mut out = Vec::new();
    if let Some(link) = leaf_link(root, leaf) {
        out.push(NodeWide::new(&[(root.bounds(), link)]));
    } else {
        out.push(NodeWide::new(&[]));
        go(root, 0, &mut out, leaf);
    }
    out
}

/// Up to `width` descendants of interior `node` that together hold all its primitives.
fn open(node: &BuildNode, width: usize) -> Vec<&BuildNode> {
    let mut kids: Vec<&BuildNode> = match node {
        BuildNode::Interior { children, .. } => children.iter().collect(),
        BuildNode::Leaf { .. } => vec![node],
    };
    while kids.len() < width {
        // The interior child of largest area; the first on ties, so the layout is deterministic.
        let mut best: Option<(usize, f32)> = None;
        for (i, k) in kids.iter().enumerate() {
            if matches!(k, BuildNode::Interior { .. }) {
                let area = k.bounds().half_area();
                if best.is_none_or(|(_, a)| area > a) {
                    best = Some((i, area));
                }
            }
        }
        let Some((i, _)) = best else { break };
        let BuildNode::Interior { children, .. } = kids[i] else { unreachable!("chosen as interior") };
        kids[i] = &children[0];
        kids.insert(i + 1, &children[1]);
    }
    kids
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3A;

    fn leaf(x: f32, start: u32) -> BuildNode {
        BuildNode::Leaf {
            bounds: Aabb { lo: Vec3A::new(x, 0.0, 0.0), hi: Vec3A::new(x + 1.0, 1.0, 1.0) },
            start,
            count: 1,
        }
    }

    fn interior(a: BuildNode, b: BuildNode) -> BuildNode {
        let bounds = Aabb { lo: a.bounds().lo.min(b.bounds().lo), hi: a.bounds().hi.max(b.bounds().hi) };
        BuildNode::Interior { bounds, children: Box::new([a, b]) }
    }

    #[test]
    fn collapsing_opens_the_largest_children_first() {
        // ((0, 1), ((2, 3), 4)): the right child is larger and opens first, then (0, 1).
        let t = interior(
            interior(leaf(0.0, 0), leaf(1.0, 1)),
            interior(interior(leaf(2.0, 2), leaf(3.0, 3)), leaf(4.0, 4)),
        );
        let kids: Vec<u32> = open(&t, 4)
            .iter()
            .map(|k| match k {
                BuildNode::Leaf { start, .. } => *start,
                BuildNode::Interior { .. } => 100,
            })
            .collect();
        assert_eq!(kids, vec![0, 1, 100, 4]);
        let leaf = &mut |start, count| Link { offset: start, meta: LEAF_BIT | count };
        let quads = flatten_wide::<1>(&t, leaf);
        assert_eq!(quads.len(), 2);
        assert_eq!(quads[0].link[0][2], Link { offset: 1, meta: 0 });
        assert_eq!(
            quads[1].link[0][..2],
            [Link { offset: 2, meta: LEAF_BIT | 1 }, Link { offset: 3, meta: LEAF_BIT | 1 }]
        );
        assert_eq!(quads[1].link[0][2..], [Link::EMPTY; 2]);
        // Eight wide, the whole tree fits one node.
        let octs = flatten_wide::<2>(&t, leaf);
        assert_eq!(octs.len(), 1);
        assert_eq!(octs[0].link[0].map(|l| l.offset), [0, 1, 2, 3]);
        assert_eq!(octs[0].link[1], [Link { offset: 4, meta: LEAF_BIT | 1 }, Link::EMPTY, Link::EMPTY, Link::EMPTY]);
        let pairs = flatten_binary(&t, leaf);
        assert_eq!(pairs.len(), 4, "one pair per interior node");
    }
}
