//! GLUT's solids and wire frames (glutSolidSphere, glutSolidCube, glutSolidTorus,
//! glutSolidCone, glutSolidTeapot and their wire forms) with freeglut 3's tessellation, so that a
//! program that draws them gives the same triangles on illum as on freeglut and Mesa (the
//! teapot: the same surface and sampling, see [`solid_teapot`]).
//!
//! What freeglut 3 does, and so what is done here: vertices and normals are computed in single
//! precision from tables of sin and cos (`circle_table`: angle 2π/n, or π/n for a half circle,
//! as floats, sin and cos taken in double precision of `angle·i` and rounded); solids are drawn
//! as triangle strips (one per stack, slice or side) through indices, wire frames as line
//! strips and loops. The commands issued here are the immediate-mode equivalent of freeglut's
//! glDrawElements calls: the same vertices in the same order, so the same primitives and
//! provoking vertices. Like freeglut, the shapes leave GL_VERTEX_ARRAY and GL_NORMAL_ARRAY
//! disabled; the current normal is left as it was.

use crate::{ClientArray, Context, Primitive};

/// freeglut's `fghCircleTable`: `|n| + 1` samples of sin and cos around a circle (or half circle),
/// reversed for negative `n`; the last sample repeats the first (or is exactly (0, −1) for a
/// half circle).
fn circle_table(n: i32, half: bool) -> (Vec<f32>, Vec<f32>) {
    let size = n.unsigned_abs() as usize;
    let angle = (if half { 1.0f32 } else { 2.0 }) * std::f32::consts::PI / (if n == 0 { 1 } else { n }) as f32;
    let mut sin = vec![0.0f32; size + 1];
    let mut cos = vec![0.0f32; size + 1];
    cos[0] = 1.0;
    for i in 1..size {
        let a = f64::from(angle * i as f32);
        sin[i] = a.sin() as f32;
        cos[i] = a.cos() as f32;
    }
    if half {
        sin[size] = 0.0;
        cos[size] = -1.0;
    } else {
        sin[size] = sin[0];
        cos[size] = cos[0];
    }
    (sin, cos)
}

/// Vertices and normals, three floats each.
struct Geometry {
    vertices: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
}

impl Geometry {
    /// Draws the elements `indices` as one primitive of `mode`.
    fn draw(&self, gl: &mut Context, mode: Primitive, indices: &[u16]) {
        gl.begin(mode);
        for &i in indices {
            let (n, v) = (self.normals[usize::from(i)], self.vertices[usize::from(i)]);
            gl.normal(n[0], n[1], n[2]);
            gl.vertex(v[0], v[1], v[2], 1.0);
        }
        gl.end();
    }
}

/// Runs `draw` with the current normal restored afterwards and the client arrays left disabled
/// (as freeglut's vertex-array drawing leaves them).
fn as_freeglut(gl: &mut Context, draw: impl FnOnce(&mut Context)) {
    let normal = gl.get(crate::consts::GL_CURRENT_NORMAL).map(|v| v.values).unwrap_or_default();
    draw(gl);
    if let [x, y, z] = normal[..] {
        gl.normal(x as f32, y as f32, z as f32);
    }
    gl.client_state(ClientArray::Vertex, false);
    gl.client_state(ClientArray::Normal, false);
}

fn sphere_geometry(radius: f32, slices: i32, stacks: i32) -> Option<Geometry> {
    if slices <= 0 || stacks < 2 {
        return None;
    }
    let (sin1, cos1) = circle_table(-slices, false);
    let (sin2, cos2) = circle_table(stacks, true);
    let mut g = Geometry { vertices: vec![[0.0, 0.0, radius]], normals: vec![[0.0, 0.0, 1.0]] };
    for i in 1..stacks as usize {
        for j in 0..slices as usize {
            let (x, y, z) = (cos1[j] * sin2[i], sin1[j] * sin2[i], cos2[i]);
            g.vertices.push([x * radius, y * radius, z * radius]);
            g.normals.push([x, y, z]);
        }
    }
    g.vertices.push([0.0, 0.0, -radius]);
    g.normals.push([0.0, 0.0, -1.0]);
    Some(g)
}

/// glutSolidSphere: a sphere of `radius` around the origin, `slices` around the z axis and
/// `stacks` along it, one triangle strip per stack.
pub fn solid_sphere(gl: &mut Context, radius: f64, slices: i32, stacks: i32) {
    let Some(g) = sphere_geometry(radius as f32, slices, stacks) else { return };
    let (slices, stacks) = (slices as u16, stacks as u16);
    let last = g.vertices.len() as u16 - 1;
    as_freeglut(gl, |gl| {
        let mut strip = Vec::new();
        for j in 0..slices {
            strip.extend([j + 1, 0]);
        }
        strip.extend([1, 0]);
        g.draw(gl, Primitive::TriangleStrip, &strip);
        for i in 0..stacks - 2 {
            let offset = 1 + i * slices;
            strip.clear();
            for j in 0..slices {
                strip.extend([offset + j + slices, offset + j]);
            }
            strip.extend([offset + slices, offset]);
            g.draw(gl, Primitive::TriangleStrip, &strip);
        }
        let offset = 1 + (stacks - 2) * slices;
        strip.clear();
        for j in 0..slices {
            strip.extend([last, offset + j]);
        }
        strip.extend([last, offset]);
        g.draw(gl, Primitive::TriangleStrip, &strip);
    });
}

/// glutWireSphere: a line strip per slice from pole to pole and a line loop per stack.
pub fn wire_sphere(gl: &mut Context, radius: f64, slices: i32, stacks: i32) {
    let Some(g) = sphere_geometry(radius as f32, slices, stacks) else { return };
    let (slices, stacks) = (slices as u16, stacks as u16);
    let last = g.vertices.len() as u16 - 1;
    as_freeglut(gl, |gl| {
        for i in 0..slices {
            let mut strip = vec![0];
            strip.extend((0..stacks - 1).map(|j| 1 + i + j * slices));
            strip.push(last);
            g.draw(gl, Primitive::LineStrip, &strip);
        }
        for i in 0..stacks - 1 {
            let ring: Vec<u16> = (0..slices).map(|j| 1 + i * slices + j).collect();
            g.draw(gl, Primitive::LineLoop, &ring);
        }
    });
}

/// freeglut's cube: corners, face normals and the faces as quads.
const CUBE_CORNERS: [[f32; 3]; 8] = [
    [0.5, 0.5, 0.5],
    [-0.5, 0.5, 0.5],
    [-0.5, -0.5, 0.5],
    [0.5, -0.5, 0.5],
    [0.5, -0.5, -0.5],
    [0.5, 0.5, -0.5],
    [-0.5, 0.5, -0.5],
    [-0.5, -0.5, -0.5],
];
const CUBE_NORMALS: [[f32; 3]; 6] =
    [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]];
const CUBE_FACES: [[usize; 4]; 6] =
    [[0, 1, 2, 3], [0, 3, 4, 5], [0, 5, 6, 1], [1, 6, 7, 2], [7, 4, 3, 2], [4, 7, 6, 5]];

fn cube_geometry(size: f32) -> Geometry {
    let mut g = Geometry { vertices: Vec::new(), normals: Vec::new() };
    for (face, normal) in CUBE_FACES.iter().zip(CUBE_NORMALS) {
        for &c in face {
            let v = CUBE_CORNERS[c];
            g.vertices.push(if size == 1.0 { v } else { v.map(|x| size * x) });
            g.normals.push(normal);
        }
    }
    g
}

/// glutSolidCube: a cube of edge `size` centred at the origin; each face as the triangles
/// (0, 1, 2), (0, 2, 3) of its quad.
pub fn solid_cube(gl: &mut Context, size: f64) {
    let g = cube_geometry(size as f32);
    let indices: Vec<u16> = (0..6u16).flat_map(|f| [0, 1, 2, 0, 2, 3].map(|k| 4 * f + k)).collect();
    as_freeglut(gl, |gl| g.draw(gl, Primitive::Triangles, &indices));
}

/// glutWireCube: a line loop per face.
pub fn wire_cube(gl: &mut Context, size: f64) {
    let g = cube_geometry(size as f32);
    as_freeglut(gl, |gl| {
        for f in 0..6u16 {
            g.draw(gl, Primitive::LineLoop, &[4 * f, 4 * f + 1, 4 * f + 2, 4 * f + 3]);
        }
    });
}

fn torus_geometry(inner: f32, outer: f32, sides: i32, rings: i32) -> Option<Geometry> {
    if sides < 2 || rings < 2 {
        return None;
    }
    let (spsi, cpsi) = circle_table(rings, false);
    let (sphi, cphi) = circle_table(-sides, false);
    let mut g = Geometry { vertices: Vec::new(), normals: Vec::new() };
    for j in 0..rings as usize {
        for i in 0..sides as usize {
            g.vertices.push([
                cpsi[j] * (outer + cphi[i] * inner),
                spsi[j] * (outer + cphi[i] * inner),
                sphi[i] * inner,
            ]);
            g.normals.push([cpsi[j] * cphi[i], spsi[j] * cphi[i], sphi[i]]);
        }
    }
    Some(g)
}

/// glutSolidTorus: a torus around the z axis with tube radius `inner` and centre-line radius
/// `outer`; one triangle strip per side.
pub fn solid_torus(gl: &mut Context, inner: f64, outer: f64, sides: i32, rings: i32) {
    let Some(g) = torus_geometry(inner as f32, outer as f32, sides, rings) else { return };
    as_freeglut(gl, |gl| {
        for i in 0..sides {
            let ioff = if i == sides - 1 { -i } else { 1 };
            let mut strip: Vec<u16> = Vec::new();
            for j in 0..rings {
                let offset = j * sides + i;
                strip.extend([offset as u16, (offset + ioff) as u16]);
            }
            strip.extend([i as u16, (i + ioff) as u16]);
            g.draw(gl, Primitive::TriangleStrip, &strip);
        }
    });
}

/// glutWireTorus: a line loop per ring and per side.
pub fn wire_torus(gl: &mut Context, inner: f64, outer: f64, sides: i32, rings: i32) {
    let Some(g) = torus_geometry(inner as f32, outer as f32, sides, rings) else { return };
    as_freeglut(gl, |gl| {
        for j in 0..rings {
            let ring: Vec<u16> = (0..sides).map(|i| (j * sides + i) as u16).collect();
            g.draw(gl, Primitive::LineLoop, &ring);
        }
        for i in 0..sides {
            let side: Vec<u16> = (0..rings).map(|j| (j * sides + i) as u16).collect();
            g.draw(gl, Primitive::LineLoop, &side);
        }
    });
}

fn cone_geometry(base: f32, height: f32, slices: i32, stacks: i32) -> Option<Geometry> {
    if slices <= 0 || stacks < 1 {
        return None;
    }
    let z_step = height / stacks as f32;
    let r_step = base / stacks as f32;
    let hyp = f64::from(height * height + base * base).sqrt();
    let (cosn, sinn) = ((f64::from(height) / hyp) as f32, (f64::from(base) / hyp) as f32);
    let (sin, cos) = circle_table(-slices, false);
    let (mut z, mut r) = (0.0f32, base);
    let mut g = Geometry { vertices: vec![[0.0, 0.0, z]], normals: vec![[0.0, 0.0, -1.0]] };
    for j in 0..slices as usize {
        g.vertices.push([cos[j] * r, sin[j] * r, z]);
        g.normals.push([0.0, 0.0, -1.0]);
    }
    for _ in 0..=stacks {
        for j in 0..slices as usize {
            g.vertices.push([cos[j] * r, sin[j] * r, z]);
            g.normals.push([cos[j] * cosn, sin[j] * cosn, sinn]);
        }
        z += z_step;
        r -= r_step;
    }
    Some(g)
}

/// glutSolidCone: a cone on the z = 0 plane with base radius `base` and apex at z = `height`;
/// the base as a strip round its centre, then a strip per stack.
pub fn solid_cone(gl: &mut Context, base: f64, height: f64, slices: i32, stacks: i32) {
    let Some(g) = cone_geometry(base as f32, height as f32, slices, stacks) else { return };
    let (slices, stacks) = (slices as u16, stacks as u16);
    as_freeglut(gl, |gl| {
        let mut strip: Vec<u16> = Vec::new();
        for j in 0..slices {
            strip.extend([0, j + 1]);
        }
        strip.extend([0, 1]);
        g.draw(gl, Primitive::TriangleStrip, &strip);
        for i in 0..stacks {
            let offset = 1 + (i + 1) * slices;
            strip.clear();
            for j in 0..slices {
                strip.extend([offset + j, offset + j + slices]);
            }
            strip.extend([offset, offset + slices]);
            g.draw(gl, Primitive::TriangleStrip, &strip);
        }
    });
}

/// glutWireCone: lines from the base to the apex and a line loop per stack.
pub fn wire_cone(gl: &mut Context, base: f64, height: f64, slices: i32, stacks: i32) {
    let Some(g) = cone_geometry(base as f32, height as f32, slices, stacks) else { return };
    let (slices, stacks) = (slices as u16, stacks as u16);
    as_freeglut(gl, |gl| {
        let lines: Vec<u16> = (0..slices).flat_map(|i| [1 + i + slices, 1 + i + (stacks + 1) * slices]).collect();
        g.draw(gl, Primitive::Lines, &lines);
        for i in 0..stacks {
            let ring: Vec<u16> = (0..slices).map(|j| 1 + (i + 1) * slices + j).collect();
            g.draw(gl, Primitive::LineLoop, &ring);
        }
    });
}

/// Samples per patch side of freeglut's solid and wire teapots.
const TEAPOT_SOLID_SUBDIV: usize = 8;
const TEAPOT_WIRE_SUBDIV: usize = 10;

/// freeglut's teapot geometry for `size`: each of the 32 patches sampled on an `n × n` grid of
/// (u, v) = (r, c)/(n − 1), with freeglut's arithmetic: the control points stood up, lowered by
/// 1.575 (freeglut's centring) and scaled by size/2 first; the Bernstein weights
/// (1−x)³, 3x(1−x)², 3x²(1−x), x³ and their derivatives; the sums over the patch's columns,
/// then its rows, in single precision. Normals are ∂p/∂v × ∂p/∂u normalised, and (0, ±1, 0) along
/// a row that collapses to a point (the lid's knob, the bottom's centre: freeglut's "normal
/// fix").
///
/// freeglut keeps 10 of Newell's patches and rotates or mirrors them into the other 22; this uses
/// Newell's 32 patches directly (illum-core's data), which describe the same surface with the
/// same parameter directions, so the vertices come out the same.
fn teapot_geometry(size: f32, n: usize) -> Geometry {
    let bern: Vec<([f32; 4], [f32; 4])> = (0..n)
        .map(|s| {
            let x = s as f32 / (n as f32 - 1.0);
            let inv = 1.0 - x;
            let (ii, xx) = (inv * inv, x * x);
            let weights = [inv * ii, 3.0 * x * ii, 3.0 * xx * inv, x * xx];
            let derivatives = [-3.0 * ii, 3.0 * ii - 6.0 * x * inv, 6.0 * x * inv - 3.0 * xx, 3.0 * xx];
            (weights, derivatives)
        })
        .collect();
    let half = size / 2.0;
    let mut g = Geometry { vertices: Vec::new(), normals: Vec::new() };
    for patch in illum_core::teapot::teapot_patches() {
        let cp: [[f32; 3]; 16] = patch.map(|v| [v.x * half, (v.y - 1.575) * half, v.z * half]);
        for r in 0..n {
            for c in 0..n {
                let (mut p, mut tan_v, mut tan_u) = ([0.0f32; 3], [0.0f32; 3], [0.0f32; 3]);
                for i in 0..4 {
                    let (mut row, mut row_dv) = ([0.0f32; 3], [0.0f32; 3]);
                    for j in 0..4 {
                        for k in 0..3 {
                            row[k] += bern[c].0[j] * cp[4 * i + j][k];
                            row_dv[k] += bern[c].1[j] * cp[4 * i + j][k];
                        }
                    }
                    for k in 0..3 {
                        p[k] += bern[r].0[i] * row[k];
                        tan_v[k] += bern[r].0[i] * row_dv[k];
                        tan_u[k] += bern[r].1[i] * row[k];
                    }
                }
                let cross = [
                    tan_v[1] * tan_u[2] - tan_v[2] * tan_u[1],
                    tan_v[2] * tan_u[0] - tan_v[0] * tan_u[2],
                    tan_v[0] * tan_u[1] - tan_v[1] * tan_u[0],
                ];
                let len = f64::from(cross[0] * cross[0] + cross[1] * cross[1] + cross[2] * cross[2]).sqrt() as f32;
                let pole = (r == 0 && collapsed(&cp, 0)) || (r == n - 1 && collapsed(&cp, 3));
                let normal = if pole || len == 0.0 { [0.0, p[1].signum(), 0.0] } else { cross.map(|x| x / len) };
                g.vertices.push(p);
                g.normals.push(normal);
            }
        }
    }
    g
}

/// Whether row `i` of a patch's control points is one point (a pole of the surface).
fn collapsed(cp: &[[f32; 3]; 16], i: usize) -> bool {
    (1..4).all(|j| cp[4 * i + j] == cp[4 * i])
}

/// glutSolidTeapot: Newell's teapot `size` across (about), 8 × 8 samples per patch, each grid
/// square as the triangles (A, B, C), (A, C, D) with B and C one row on, as freeglut draws it.
pub fn solid_teapot(gl: &mut Context, size: f64) {
    let n = TEAPOT_SOLID_SUBDIV;
    let g = teapot_geometry(size as f32, n);
    let n_patches = g.vertices.len() / (n * n);
    let mut indices: Vec<u16> = Vec::new();
    for p in 0..n_patches {
        for r in 0..n - 1 {
            for c in 0..n - 1 {
                let row1 = (p * n * n + r * n + c) as u16;
                let row2 = row1 + n as u16;
                indices.extend([row1, row2, row2 + 1, row1, row2 + 1, row1 + 1]);
            }
        }
    }
    as_freeglut(gl, |gl| g.draw(gl, Primitive::Triangles, &indices));
}

/// glutWireTeapot: line strips along u, then along v, 10 samples per patch side.
pub fn wire_teapot(gl: &mut Context, size: f64) {
    let n = TEAPOT_WIRE_SUBDIV;
    let g = teapot_geometry(size as f32, n);
    let n_patches = g.vertices.len() / (n * n);
    as_freeglut(gl, |gl| {
        for p in 0..n_patches {
            for c in 0..n {
                let strip: Vec<u16> = (0..n).map(|r| (p * n * n + r * n + c) as u16).collect();
                g.draw(gl, Primitive::LineStrip, &strip);
            }
        }
        for p in 0..n_patches {
            for r in 0..n {
                let strip: Vec<u16> = (0..n).map(|c| (p * n * n + r * n + c) as u16).collect();
                g.draw(gl, Primitive::LineStrip, &strip);
            }
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circle_tables_close_and_reverse() {
        let (s, c) = circle_table(4, false);
        assert_eq!((s.len(), s[4], c[4]), (5, 0.0, 1.0));
        assert!((s[1] - 1.0).abs() < 1e-7 && c[1].abs() < 1e-7);
        let (s, _) = circle_table(-4, false);
        assert!((s[1] + 1.0).abs() < 1e-7, "negative n runs the other way");
        let (s, c) = circle_table(3, true);
        assert_eq!((s[3], c[3]), (0.0, -1.0));
    }

    #[test]
    fn shapes_have_freeglut_vertex_counts() {
        let g = sphere_geometry(1.0, 8, 4).expect("valid");
        assert_eq!(g.vertices.len(), 8 * 3 + 2);
        for (v, n) in g.vertices.iter().zip(&g.normals) {
            assert!((v[0] * v[0] + v[1] * v[1] + v[2] * v[2] - 1.0).abs() < 1e-6);
            assert_eq!(v, n, "unit sphere: the normal is the position");
        }
        assert!(sphere_geometry(1.0, 8, 1).is_none());
        assert_eq!(torus_geometry(0.25, 1.0, 6, 8).expect("valid").vertices.len(), 48);
        assert_eq!(cone_geometry(1.0, 2.0, 8, 2).expect("valid").vertices.len(), 8 * 4 + 1);
        assert_eq!(cube_geometry(2.0).vertices[0], [1.0, 1.0, 1.0]);
        let t = teapot_geometry(1.0, 8);
        assert_eq!(t.vertices.len(), 32 * 64);
        assert!(t.normals.iter().all(|n| (n[0] * n[0] + n[1] * n[1] + n[2] * n[2] - 1.0).abs() < 1e-5));
    }

    #[test]
    fn a_solid_sphere_fills_the_middle_and_leaves_arrays_off() {
        let mut gl = Context::new(16, 16);
        gl.client_state(ClientArray::Vertex, true);
        gl.normal(0.0, 1.0, 0.0);
        solid_sphere(&mut gl, 0.8, 12, 8);
        let image = gl.image();
        assert_eq!(image.get(8, 8), illum_core::Color::WHITE);
        assert_eq!(image.get(0, 0), illum_core::Color::BLACK);
        let n = gl.get(crate::consts::GL_CURRENT_NORMAL).expect("a valid query");
        assert_eq!(n.values, [0.0, 1.0, 0.0]);
        let on = gl.get(crate::consts::GL_VERTEX_ARRAY).expect("a valid query");
        assert_eq!(on.values, [0.0]);
    }
}
