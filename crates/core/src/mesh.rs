//! The indexed triangle mesh every backend consumes, and vertex normals by averaging (6.5).

use std::collections::HashMap;

use glam::Vec3;

use crate::Color;
use crate::normals::polygon_normal;

/// An indexed triangle mesh. Front faces wind counter-clockwise (GL's default).
///
/// `normals` has one unit normal per vertex; `colors`, when present, one colour per vertex (used
/// by colour material, GL_COLOR_MATERIAL). Triangle order is kept as built, so that primitives
/// are drawn in a known order (the lecture's recursion order for the sphere).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions in object space.
    pub positions: Vec<Vec3>,
    /// Unit vertex normals, one per position.
    pub normals: Vec<Vec3>,
    /// Optional per-vertex colours, one per position.
    pub colors: Option<Vec<Color>>,
    /// Triangles as indices into `positions`, counter-clockwise from the front.
    pub triangles: Vec<[u32; 3]>,
}

/// Axis-aligned bounds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// Component-wise minimum.
    pub min: Vec3,
    /// Component-wise maximum.
    pub max: Vec3,
}

impl Bounds {
    /// The empty box (min = +∞, max = −∞), the identity of [`Bounds::union`].
    pub const EMPTY: Bounds = Bounds { min: Vec3::INFINITY, max: Vec3::NEG_INFINITY };

    /// Grows the box to hold `p`.
    #[must_use]
    pub fn with_point(self, p: Vec3) -> Bounds {
        Bounds { min: self.min.min(p), max: self.max.max(p) }
    }

    /// The smallest box holding both.
    #[must_use]
    pub fn union(self, o: Bounds) -> Bounds {
        Bounds { min: self.min.min(o.min), max: self.max.max(o.max) }
    }

    /// True when the box holds no point.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x
    }

    /// Centre of the box.
    #[must_use]
    pub fn center(&self) -> Vec3 {
        0.5 * (self.min + self.max)
    }

    /// Half the diagonal: the radius of a sphere around the centre holding the box.
    #[must_use]
    pub fn radius(&self) -> f32 {
        0.5 * (self.max - self.min).length()
    }
}

impl Mesh {
    /// Number of triangles.
    #[must_use]
    pub fn n_triangles(&self) -> usize {
        self.triangles.len()
    }

    /// The three corner positions of triangle `tri_idx`.
    #[must_use]
    pub fn corners(&self, tri_idx: usize) -> [Vec3; 3] {
        let [a, b, c] = self.triangles[tri_idx];
        [self.positions[a as usize], self.positions[b as usize], self.positions[c as usize]]
    }

    /// Unit face normal of triangle `tri_idx` by the cross product, or zero if degenerate.
    #[must_use]
    pub fn face_normal(&self, tri_idx: usize) -> Vec3 {
        polygon_normal(&self.corners(tri_idx)).normalize_or_zero()
    }

    /// Axis-aligned bounds of the positions.
    #[must_use]
    pub fn bounds(&self) -> Bounds {
        self.positions.iter().fold(Bounds::EMPTY, |b, &p| b.with_point(p))
    }

    /// Appends `other`, re-indexing its triangles. Colours are kept only if both have them,
    /// or filled with white for the side that has none when exactly one has them.
    pub fn append(&mut self, other: &Mesh) {
        let base = self.positions.len() as u32;
        match (&mut self.colors, &other.colors) {
            (Some(a), Some(b)) => a.extend_from_slice(b),
            (Some(a), None) => a.extend(std::iter::repeat_n(Color::WHITE, other.positions.len())),
            (None, Some(b)) => {
                let mut a = vec![Color::WHITE; self.positions.len()];
                a.extend_from_slice(b);
                self.colors = Some(a);
            }
            (None, None) => {}
        }
        self.positions.extend_from_slice(&other.positions);
        self.normals.extend_from_slice(&other.normals);
        self.triangles.extend(other.triangles.iter().map(|t| [t[0] + base, t[1] + base, t[2] + base]));
    }

    /// Merges vertices with bit-identical positions (and colours), keeping the first. Normals of
    /// merged vertices are those of the first; call [`Mesh::compute_vertex_normals`] afterwards.
    ///
    /// Used before averaging normals of meshes stored as separate patches (the npm teapot), whose
    /// seams would otherwise show.
    pub fn weld(&mut self) {
        let mut first: HashMap<[u32; 3], u32> = HashMap::with_capacity(self.positions.len());
        let mut remap = Vec::with_capacity(self.positions.len());
        let mut keep = Vec::new();
        for (i, p) in self.positions.iter().enumerate() {
            let mut key = [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
            // -0.0 and 0.0 are the same place.
            for (k, v) in key.iter_mut().zip(p.to_array()) {
                if v == 0.0 {
                    *k = 0;
                }
            }
            let same_color = |j: u32| self.colors.as_ref().is_none_or(|c| c[j as usize] == c[i]);
            match first.get(&key) {
                Some(&j) if same_color(keep[j as usize]) => remap.push(j),
                _ => {
                    let new_idx = keep.len() as u32;
                    first.insert(key, new_idx);
                    keep.push(i as u32);
                    remap.push(new_idx);
                }
            }
        }
        let pick = |v: &[Vec3]| keep.iter().map(|&i| v[i as usize]).collect::<Vec<_>>();
        self.positions = pick(&self.positions);
        if self.normals.len() == remap.len() {
            self.normals = pick(&self.normals);
        }
        if let Some(c) = &self.colors {
            self.colors = Some(keep.iter().map(|&i| c[i as usize]).collect());
        }
        for t in &mut self.triangles {
            for v in t.iter_mut() {
                *v = remap[*v as usize];
            }
        }
    }

    /// Vertex normals by averaging the unit normals of the adjacent faces,
    /// n = (n₁ + n₂ + … + n_k)/|n₁ + n₂ + … + n_k| (lecture 6.5, Gouraud).
    ///
    /// With `crease_angle` (radians), a face takes part in a corner's average only if its normal
    /// is within that angle of the corner's own face normal; corners that end up with different
    /// normals get their own vertices, so sharp edges stay sharp. Degenerate faces contribute
    /// nothing. A vertex with no usable face keeps the normal it had, or +z if it had none.
    pub fn compute_vertex_normals(&mut self, crease_angle: Option<f32>) {
        let face_normals: Vec<Vec3> = (0..self.triangles.len()).map(|t| self.face_normal(t)).collect();
        let fallback = |i: usize, normals: &[Vec3]| {
            normals.get(i).copied().filter(|n| n.is_finite() && *n != Vec3::ZERO).unwrap_or(Vec3::Z)
        };
        let Some(crease) = crease_angle else {
            let mut sum = vec![Vec3::ZERO; self.positions.len()];
            for (t, n) in self.triangles.iter().zip(&face_normals) {
                for &v in t {
                    sum[v as usize] += *n;
                }
            }
            let normals = sum
                .iter()
                .enumerate()
                .map(|(i, s)| s.try_normalize().unwrap_or_else(|| fallback(i, &self.normals)))
                .collect();
            self.normals = normals;
            return;
        };
        let cos_crease = crease.cos();
        let mut faces_of = vec![Vec::new(); self.positions.len()];
        for (t_idx, t) in self.triangles.iter().enumerate() {
            for &v in t {
                faces_of[v as usize].push(t_idx);
            }
        }
        let old_normals = std::mem::take(&mut self.normals);
        let mut positions = Vec::new();
        let mut normals = Vec::new();
        let mut colors = self.colors.as_ref().map(|_| Vec::new());
        let mut made: HashMap<(u32, [u32; 3]), u32> = HashMap::new();
        for t_idx in 0..self.triangles.len() {
            let own = face_normals[t_idx];
            for corner in 0..3 {
                let v = self.triangles[t_idx][corner];
                let mut sum = Vec3::ZERO;
                for &f in &faces_of[v as usize] {
                    let nf = face_normals[f];
                    if own == Vec3::ZERO || nf.dot(own) >= cos_crease {
                        sum += nf;
                    }
                }
                let n = sum.try_normalize().unwrap_or_else(|| fallback(v as usize, &old_normals));
                let key = (v, [n.x.to_bits(), n.y.to_bits(), n.z.to_bits()]);
                let idx = *made.entry(key).or_insert_with(|| {
                    positions.push(self.positions[v as usize]);
                    normals.push(n);
                    if let (Some(out), Some(c)) = (&mut colors, &self.colors) {
                        out.push(c[v as usize]);
                    }
                    (positions.len() - 1) as u32
                });
                self.triangles[t_idx][corner] = idx;
            }
        }
        self.positions = positions;
        self.normals = normals;
        self.colors = colors;
    }

    /// Applies `transform` to positions and its inverse transpose to normals (renormalised).
    pub fn transform(&mut self, transform: glam::Mat4) {
        let normal_matrix = glam::Mat3::from_mat4(transform).inverse().transpose();
        for p in &mut self.positions {
            *p = transform.transform_point3(*p);
        }
        for n in &mut self.normals {
            *n = (normal_matrix * *n).normalize_or_zero();
        }
        if glam::Mat3::from_mat4(transform).determinant() < 0.0 {
            // A mirroring transform turns counter-clockwise into clockwise; swap to keep fronts.
            for t in &mut self.triangles {
                t.swap(1, 2);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_faces_at_right_angle() -> Mesh {
        // Two triangles sharing the edge (0,0,0)-(1,0,0): one in z = 0 facing +z, one in y = 0
        // facing −y.
        Mesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(0.0, 0.0, 1.0)],
            normals: vec![],
            colors: None,
            triangles: vec![[0, 1, 2], [0, 1, 3]],
        }
    }

    #[test]
    fn averaging_gives_the_normalised_sum_of_face_normals() {
        let mut m = two_faces_at_right_angle();
        assert_eq!(m.face_normal(0), Vec3::Z);
        assert_eq!(m.face_normal(1), -Vec3::Y);
        m.compute_vertex_normals(None);
        let expect = (Vec3::Z - Vec3::Y).normalize();
        assert!(m.normals[0].abs_diff_eq(expect, 1e-6));
        assert!(m.normals[1].abs_diff_eq(expect, 1e-6));
        assert_eq!(m.normals[2], Vec3::Z);
        assert_eq!(m.normals[3], -Vec3::Y);
    }

    #[test]
    fn crease_angle_keeps_a_right_angle_sharp_and_splits_vertices() {
        let mut m = two_faces_at_right_angle();
        m.compute_vertex_normals(Some(60f32.to_radians()));
        assert_eq!(m.positions.len(), 6, "the two shared vertices are split");
        for t in 0..2 {
            let fn_ = m.face_normal(t);
            for &v in &m.triangles[t] {
                assert!(m.normals[v as usize].abs_diff_eq(fn_, 1e-6));
            }
        }
        // A crease wider than the angle smooths it again.
        let mut m = two_faces_at_right_angle();
        m.compute_vertex_normals(Some(100f32.to_radians()));
        assert_eq!(m.positions.len(), 4);
    }

    #[test]
    fn weld_merges_duplicate_positions() {
        let mut m = Mesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y],
            normals: vec![Vec3::Z; 6],
            colors: None,
            triangles: vec![[0, 1, 2], [3, 4, 5]],
        };
        m.weld();
        assert_eq!(m.positions.len(), 4);
        assert_eq!(m.triangles, vec![[0, 1, 2], [1, 3, 2]]);
    }

    #[test]
    fn mirroring_transform_keeps_front_faces_front() {
        let mut m = Mesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
            normals: vec![Vec3::Z; 3],
            colors: None,
            triangles: vec![[0, 1, 2]],
        };
        m.transform(glam::Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)));
        assert!(m.face_normal(0).abs_diff_eq(Vec3::Z, 1e-6));
        assert!(m.normals[0].abs_diff_eq(Vec3::Z, 1e-6));
    }
}
