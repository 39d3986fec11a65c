//! Lanes: N values computed at once, by component (structure of arrays). The one lane vector
//! type of the lane code of every backend: the rasterizer's and GL's 8-lane shading
//! (illum-lighting's `LaneLighting`) and the path tracer's 16 lanes.
//!
//! Every method is a loop over the lanes of plain `f32` arithmetic, inlined into its caller, so
//! that the compiler turns the loops into SIMD instructions of the width the caller was
//! compiled for. Rust neither contracts `a * b + c` into a fused multiply-add nor reorders
//! float operations, so lane j of every method is, bit for bit, glam's `Vec3` operation on lane
//! j (the tests below check it): the lane code of a backend may be tested against its one-value
//! reference to the bit.

#![allow(clippy::needless_range_loop, reason = "lane loops index several arrays by lane, the form that vectorises")]

use crate::{Color, Vec3};

/// N 3-vectors (or colours, r g b), one lane per vector, by component.
///
/// 64-byte aligned: a component of 16 lanes is one AVX-512 register and never splits across
/// cache lines.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(64))]
pub struct Vec3Lanes<const N: usize> {
    /// The x (or red) components.
    pub x: [f32; N],
    /// The y (or green) components.
    pub y: [f32; N],
    /// The z (or blue) components.
    pub z: [f32; N],
}

impl<const N: usize> Default for Vec3Lanes<N> {
    fn default() -> Vec3Lanes<N> {
        Vec3Lanes::ZERO
    }
}

impl<const N: usize> Vec3Lanes<N> {
    /// Zero in every lane.
    pub const ZERO: Vec3Lanes<N> = Vec3Lanes { x: [0.0; N], y: [0.0; N], z: [0.0; N] };

    /// `v` in every lane.
    #[must_use]
    #[inline(always)]
    pub fn splat(v: Vec3) -> Vec3Lanes<N> {
        Vec3Lanes { x: [v.x; N], y: [v.y; N], z: [v.z; N] }
    }

    /// Lane `i` as a vector.
    #[must_use]
    #[inline(always)]
    pub fn get(&self, i: usize) -> Vec3 {
        Vec3::new(self.x[i], self.y[i], self.z[i])
    }

    /// Sets lane `i` to `v`.
    #[inline(always)]
    pub fn set(&mut self, i: usize, v: Vec3) {
        self.x[i] = v.x;
        self.y[i] = v.y;
        self.z[i] = v.z;
    }

    /// Lane `i` as a colour.
    #[must_use]
    #[inline(always)]
    pub fn color(&self, i: usize) -> Color {
        Color::new(self.x[i], self.y[i], self.z[i])
    }

    /// Sets lane `i` to the colour `c`.
    #[inline(always)]
    pub fn set_color(&mut self, i: usize, c: Color) {
        self.x[i] = c.r;
        self.y[i] = c.g;
        self.z[i] = c.b;
    }

    /// Per lane, `Vec3::dot`: (x·x + y·y) + z·z.
    #[must_use]
    #[inline(always)]
    pub fn dot(&self, other: &Vec3Lanes<N>) -> [f32; N] {
        let mut r = [0.0; N];
        for i in 0..N {
            r[i] = self.x[i] * other.x[i] + self.y[i] * other.y[i] + self.z[i] * other.z[i];
        }
        r
    }

    /// Minus every lane (exact).
    #[must_use]
    #[inline(always)]
    pub fn neg(&self) -> Vec3Lanes<N> {
        Vec3Lanes { x: self.x.map(|c| -c), y: self.y.map(|c| -c), z: self.z.map(|c| -c) }
    }

    /// Per lane, `Vec3::normalize_or_zero`: v / |v|, or zero where 1/|v| is not a positive
    /// finite number.
    #[must_use]
    #[inline(always)]
    pub fn normalize_or_zero(&self) -> Vec3Lanes<N> {
        self.normalize_or(&Vec3Lanes::ZERO)
    }

    /// Per lane, `Vec3::normalize_or(fallback)` (glam: the reciprocal length, then a product),
    /// lane j of `fallback` where 1/|v| is not a positive finite number.
    #[must_use]
    #[inline(always)]
    pub fn normalize_or(&self, fallback: &Vec3Lanes<N>) -> Vec3Lanes<N> {
        let d = self.dot(self);
        let rcp: [f32; N] = std::array::from_fn(|j| 1.0 / d[j].sqrt());
        let ok: [bool; N] = std::array::from_fn(|j| rcp[j].is_finite() && rcp[j] > 0.0);
        Vec3Lanes {
            x: std::array::from_fn(|j| if ok[j] { self.x[j] * rcp[j] } else { fallback.x[j] }),
            y: std::array::from_fn(|j| if ok[j] { self.y[j] * rcp[j] } else { fallback.y[j] }),
            z: std::array::from_fn(|j| if ok[j] { self.z[j] * rcp[j] } else { fallback.z[j] }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn specials() -> Vec<Vec3> {
        let s = [0.0, -0.0, 1.0, -2.5, 1e-30, 3e38, f32::NAN, f32::INFINITY, 0.1];
        let mut v = Vec::new();
        for &x in &s {
            for &y in &s[..5] {
                for &z in &s[3..] {
                    v.push(Vec3::new(x, y, z));
                }
            }
        }
        v
    }

    #[test]
    fn each_lane_is_glams_operation_bit_for_bit() {
        let bits = |v: Vec3| v.to_array().map(f32::to_bits);
        let all = specials();
        let mut rotated = all.clone();
        rotated.rotate_left(7);
        for (chunk, other) in all.chunks(16).zip(rotated.chunks(16)) {
            let mut a = Vec3Lanes::<16>::ZERO;
            let mut b = Vec3Lanes::<16>::splat(Vec3::new(0.5, -1.0, 2.0));
            for (i, (&p, &q)) in chunk.iter().zip(other).enumerate() {
                a.set(i, p);
                b.set(i, q);
            }
            let (d, n, m) = (a.dot(&b), a.normalize_or_zero(), a.neg());
            let f = a.normalize_or(&b);
            for i in 0..chunk.len() {
                let (p, q) = (chunk[i], other[i]);
                assert_eq!(d[i].to_bits(), p.dot(q).to_bits(), "{p} · {q}");
                assert_eq!(bits(n.get(i)), bits(p.normalize_or_zero()), "normalize {p}");
                assert_eq!(bits(m.get(i)), bits(-p), "-{p}");
                assert_eq!(bits(f.get(i)), bits(p.normalize_or(q)), "normalize {p} or {q}");
                let c = a.color(i);
                assert_eq!(bits(Vec3::new(c.r, c.g, c.b)), bits(p), "colour {p}");
            }
        }
    }

    #[test]
    fn the_dot_product_adds_in_glams_order() {
        // (1 + 10⁸) − 10⁸ = 0 in f32, where 1 + (10⁸ − 10⁸) = 1.
        let mut a = Vec3Lanes::<4>::splat(Vec3::new(1.0, 1e8, -1e8));
        a.set(1, Vec3::new(-1e8, 1e8, 1.0));
        let d = a.dot(&Vec3Lanes::splat(Vec3::ONE));
        assert_eq!(d[0], Vec3::new(1.0, 1e8, -1e8).dot(Vec3::ONE));
        assert_eq!((d[0], d[1]), (0.0, 1.0));
    }

    #[test]
    fn colours_and_vectors_share_the_lanes() {
        let mut v = Vec3Lanes::<8>::default();
        v.set_color(3, Color::new(0.25, 0.5, 0.75));
        assert_eq!(v.get(3), Vec3::new(0.25, 0.5, 0.75));
        assert_eq!(v.get(2), Vec3::ZERO);
        assert_eq!(std::mem::align_of::<Vec3Lanes<8>>(), 64);
    }
}
