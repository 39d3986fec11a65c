//! Primitive assembly: which vertices of a glBegin/glEnd sequence form each point, segment or
//! polygon, and which vertex provokes its flat colour (GL 2.1 §2.6.1, §2.14.7 Table 2.12).
//!
//! Indices are 0-based positions in the sequence of `n` vertices. The provoking vertex is the
//! last one of each primitive except for GL_POLYGON (the first) and the closing segment of
//! GL_LINE_LOOP (vertex 0). Incomplete primitives at the end of a sequence are dropped.
//! Polygons are split into triangles as llvmpipe splits them: a quad (v0, v1, v2, v3) into
//! (v0, v1, v2) and (v0, v2, v3), or (v0, v1, v3) and (v1, v2, v3) in a draw that Mesa clips;
//! a polygon into the fan (v0, v_i, v_i+1).

use crate::enums::Primitive;

/// The kind of primitive a mode draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kind {
    Points,
    Lines,
    Polygons,
}

pub(crate) fn kind(mode: Primitive) -> Kind {
    match mode {
        Primitive::Points => Kind::Points,
        Primitive::Lines | Primitive::LineStrip | Primitive::LineLoop => Kind::Lines,
        _ => Kind::Polygons,
    }
}

/// Calls `f(segment, provoking)` for each line segment of a line mode.
pub(crate) fn for_each_segment(mode: Primitive, n: usize, mut f: impl FnMut([usize; 2], usize)) {
    match mode {
        Primitive::Lines => {
            for i in 0..n / 2 {
                f([2 * i, 2 * i + 1], 2 * i + 1);
            }
        }
        Primitive::LineStrip | Primitive::LineLoop if n >= 2 => {
            for i in 0..n - 1 {
                f([i, i + 1], i + 1);
            }
            if mode == Primitive::LineLoop {
                f([n - 1, 0], 0);
            }
        }
        _ => {}
    }
}

/// Calls `f(polygon, provoking)` for each polygon of a polygon mode, its vertices in the order
/// that defines its facing.
pub(crate) fn for_each_polygon(mode: Primitive, n: usize, mut f: impl FnMut(&[usize], usize)) {
    match mode {
        Primitive::Triangles => {
            for i in 0..n / 3 {
                f(&[3 * i, 3 * i + 1, 3 * i + 2], 3 * i + 2);
            }
        }
        Primitive::TriangleStrip => {
            for i in 0..n.saturating_sub(2) {
                // Odd triangles are reversed so that the whole strip has one orientation.
                if i % 2 == 0 {
                    f(&[i, i + 1, i + 2], i + 2);
                } else {
                    f(&[i + 1, i, i + 2], i + 2);
                }
            }
        }
        Primitive::TriangleFan => {
            for i in 0..n.saturating_sub(2) {
                f(&[0, i + 1, i + 2], i + 2);
            }
        }
        Primitive::Quads => {
            for i in 0..n / 4 {
                f(&[4 * i, 4 * i + 1, 4 * i + 2, 4 * i + 3], 4 * i + 3);
            }
        }
        Primitive::QuadStrip => {
            for i in 0..(n / 2).saturating_sub(1) {
                f(&[2 * i, 2 * i + 1, 2 * i + 3, 2 * i + 2], 2 * i + 3);
            }
        }
        Primitive::Polygon if n >= 3 => {
            let all: Vec<usize> = (0..n).collect();
            f(&all, 0);
        }
        _ => {}
    }
}

/// Splits a polygon (as [`for_each_polygon`] gives it) into triangles the way llvmpipe does.
/// `clipped` says whether some vertex of the draw lies outside the view volume: Mesa then
/// sends the whole draw through its draw module's pipeline (draw_pt_fetch_shade_pipeline.c,
/// for the clip stage), whose decomposition (draw_decompose_tmp.h) splits a GL_QUADS quad
/// along the other diagonal, into (v0, v1, v3) and (v1, v2, v3). The diagonal shows wherever
/// the colours or texture coordinates of the corners are not affine over the quad.
pub(crate) fn for_each_triangle_of(mode: Primitive, polygon: &[usize], clipped: bool, mut f: impl FnMut([usize; 3])) {
    if mode == Primitive::Quads && clipped && polygon.len() == 4 {
        f([polygon[0], polygon[1], polygon[3]]);
        f([polygon[1], polygon[2], polygon[3]]);
        return;
    }
    for k in 1..polygon.len().saturating_sub(1) {
        f([polygon[0], polygon[k], polygon[k + 1]]);
    }
}

/// Whether a clip-space position lies outside the view volume, as Mesa's draw module tests
/// it (draw_cliptest_tmp.h: −w ≤ x, y, z ≤ w).
pub(crate) fn outside_view_volume(c: &illum_core::Vec4) -> bool {
    c.x > c.w || -c.x > c.w || c.y > c.w || -c.y > c.w || c.z > c.w || -c.z > c.w
}

#[cfg(test)]
mod tests {
    use super::*;

    fn polygons(mode: Primitive, n: usize) -> Vec<(Vec<usize>, usize)> {
        let mut out = Vec::new();
        for_each_polygon(mode, n, |p, v| out.push((p.to_vec(), v)));
        out
    }

    #[test]
    fn provoking_vertices_follow_table_2_12() {
        // 1-based in the table: triangles 3i, strip i+2, fan i+2, quads 4i, quad strip 2i+2,
        // polygon 1.
        assert_eq!(polygons(Primitive::Triangles, 7).iter().map(|p| p.1).collect::<Vec<_>>(), [2, 5]);
        assert_eq!(polygons(Primitive::TriangleStrip, 5).iter().map(|p| p.1).collect::<Vec<_>>(), [2, 3, 4]);
        assert_eq!(polygons(Primitive::TriangleFan, 5).iter().map(|p| p.1).collect::<Vec<_>>(), [2, 3, 4]);
        assert_eq!(polygons(Primitive::Quads, 9).iter().map(|p| p.1).collect::<Vec<_>>(), [3, 7]);
        assert_eq!(polygons(Primitive::QuadStrip, 7).iter().map(|p| p.1).collect::<Vec<_>>(), [3, 5]);
        assert_eq!(polygons(Primitive::Polygon, 5), [(vec![0, 1, 2, 3, 4], 0)]);
        let mut segs = Vec::new();
        for_each_segment(Primitive::LineLoop, 3, |s, v| segs.push((s, v)));
        assert_eq!(segs, [([0, 1], 1), ([1, 2], 2), ([2, 0], 0)]);
        segs.clear();
        for_each_segment(Primitive::Lines, 5, |s, v| segs.push((s, v)));
        assert_eq!(segs, [([0, 1], 1), ([2, 3], 3)]);
    }

    #[test]
    fn strips_keep_one_orientation_and_quads_split_like_llvmpipe() {
        assert_eq!(polygons(Primitive::TriangleStrip, 4)[1].0, [2, 1, 3]);
        assert_eq!(polygons(Primitive::QuadStrip, 4)[0].0, [0, 1, 3, 2]);
        let mut tris = Vec::new();
        for_each_triangle_of(Primitive::Quads, &[4, 5, 6, 7], false, |t| tris.push(t));
        assert_eq!(tris, [[4, 5, 6], [4, 6, 7]]);
        // In a draw Mesa clips, quads split along the other diagonal; polygons do not.
        tris.clear();
        for_each_triangle_of(Primitive::Quads, &[4, 5, 6, 7], true, |t| tris.push(t));
        assert_eq!(tris, [[4, 5, 7], [5, 6, 7]]);
        tris.clear();
        for_each_triangle_of(Primitive::Polygon, &[4, 5, 6, 7], true, |t| tris.push(t));
        assert_eq!(tris, [[4, 5, 6], [4, 6, 7]]);
        assert!(polygons(Primitive::Polygon, 2).is_empty());
        assert!(polygons(Primitive::TriangleFan, 2).is_empty());
    }
}
