//! Line segments (wireframe, glBegin(GL_LINES)): clipped in clip space, then one fragment per
//! column (x-major) or row (y-major) whose centre the segment crosses, half-open at the end as
//! GL's diamond-exit rule makes it (GL 2.1 §3.4.1).

use illum_core::{Color, Vec4};

use crate::framebuffer::Framebuffer;
use crate::pipeline::{DrawState, MAX_FORWARD_VARYINGS};

/// Clips segment a→b (with its parameter range) against near/far and the guard band. Returns the
/// parameters (t0, t1) of the visible part.
fn clip_segment(a: Vec4, b: Vec4) -> Option<(f32, f32)> {
    let (mut t0, mut t1) = (0.0f32, 1.0f32);
    let g = crate::clip::GUARD;
    let planes: [fn(Vec4, f32) -> f32; 6] = [
        |p, _| p.z + p.w,
        |p, _| p.w - p.z,
        |p, g| p.x + g * p.w,
        |p, g| g * p.w - p.x,
        |p, g| p.y + g * p.w,
        |p, g| g * p.w - p.y,
    ];
    for d in planes {
        let (da, db) = (d(a, g), d(b, g));
        if da < 0.0 && db < 0.0 {
            return None;
        }
        if da < 0.0 {
            t0 = t0.max(da / (da - db));
        } else if db < 0.0 {
            t1 = t1.min(da / (da - db));
        }
    }
    (t0 < t1).then_some((t0, t1))
}

/// Draws the segment between clip positions `a` and `b` carrying `va` and `vb` varyings; `shade`
/// turns interpolated varyings into a colour. Fragments are depth-tested before they are shaded.
pub fn draw_line(
    fb: &mut Framebuffer,
    state: &DrawState,
    (a, va): (Vec4, &[f32]),
    (b, vb): (Vec4, &[f32]),
    shade: &dyn Fn(&[f32]) -> Color,
) {
    let width = fb.width as usize;
    for_each_line_fragment(fb.width, fb.height, state, (a, va), (b, vb), |x, y, z, vary| {
        let idx = y as usize * width + x as usize;
        if let Some(f) = state.depth_test {
            if !f.passes(z, fb.depth[idx]) {
                return;
            }
            if state.depth_write {
                fb.depth[idx] = z;
            }
        }
        fb.color[idx] = shade(vary);
    });
}

/// Calls `f(x, y, z, varyings)` for each fragment of the segment between clip positions `a` and
/// `b` (varyings `va`, `vb`, at most [`MAX_FORWARD_VARYINGS`]) inside `state`'s bounds (viewport
/// and scissor) of a `width` × `height` framebuffer, in order along the segment; `z` is window
/// depth clamped to [0, 1] and the varyings are perspective-correct.
pub fn for_each_line_fragment(
    width: u32,
    height: u32,
    state: &DrawState,
    (a, va): (Vec4, &[f32]),
    (b, vb): (Vec4, &[f32]),
    mut f: impl FnMut(i32, i32, f32, &[f32]),
) {
    let Some((t0, t1)) = clip_segment(a, b) else { return };
    let (ca, cb) = (a + t0 * (b - a), a + t1 * (b - a));
    if ca.w <= 0.0 || cb.w <= 0.0 {
        return;
    }
    let n = va.len().min(MAX_FORWARD_VARYINGS);
    let vp = &state.viewport;
    let to_window = |c: Vec4| {
        let inv_w = 1.0 / c.w;
        let x = (c.x * inv_w + 1.0) * 0.5 * vp.width as f32 + vp.x as f32;
        let y = (c.y * inv_w + 1.0) * 0.5 * vp.height as f32 + vp.y as f32;
        let (dn, df) = state.depth_range;
        let z = (c.z * inv_w * (df - dn) + (dn + df)) * 0.5;
        (x, y, z, inv_w)
    };
    let (xa, ya, za, wa) = to_window(ca);
    let (xb, yb, zb, wb) = to_window(cb);
    if ![xa, ya, wa, xb, yb, wb].iter().all(|v| v.is_finite()) {
        // w so small that 1/w overflows (it passes the clip tests): no window position. A fuzz
        // finding: the loop below ran from i64::MIN to i64::MAX.
        return;
    }
    let x_major = (xb - xa).abs() >= (yb - ya).abs();
    let (major_a, major_b) = if x_major { (xa, xb) } else { (ya, yb) };
    let len = major_b - major_a;
    if len == 0.0 {
        return;
    }
    // Pixel centres c + ½ with major coordinate in [a, b) (direction of travel).
    let (lo, hi) = if len > 0.0 { (major_a, major_b) } else { (major_b, major_a) };
    let Some((x0, y0, x1, y1)) = state.bounds(width, height) else { return };
    let (x_lim, y_lim) = ((x0, x1), (y0, y1));
    // Only the columns (rows) inside the framebuffer: the others are skipped below anyway.
    let major_lim = if x_major { x_lim } else { y_lim };
    let first = ((lo - 0.5).ceil() as i64).max(major_lim.0.into());
    let last = ((hi - 0.5).ceil() as i64 - 1).min(major_lim.1.into());
    let mut vary = [0f32; MAX_FORWARD_VARYINGS];
    for m in first..=last {
        let centre = m as f32 + 0.5;
        let s = (centre - major_a) / len; // screen-space parameter along the clipped segment
        if !(0.0..=1.0).contains(&s) {
            continue;
        }
        let (px, py) =
            if x_major { (m, (ya + s * (yb - ya)).floor() as i64) } else { ((xa + s * (xb - xa)).floor() as i64, m) };
        if px < x_lim.0 as i64 || px > x_lim.1 as i64 || py < y_lim.0 as i64 || py > y_lim.1 as i64 {
            continue;
        }
        let z = (za + s * (zb - za)).clamp(0.0, 1.0);
        // Perspective-correct varyings: interpolate v/w and 1/w linearly in screen space, and
        // map the clipped parameter range back onto the original segment.
        let iw = wa + s * (wb - wa);
        let tb = (s * wb) / iw; // parameter of the clipped segment, in clip space
        let t = t0 + tb * (t1 - t0);
        for k in 0..n {
            vary[k] = va[k] + t * (vb[k] - va[k]);
        }
        f(px as i32, py as i32, z, &vary[..n]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn horizontal_line_covers_half_open_columns() {
        let mut fb = Framebuffer::new(8, 4, Color::BLACK);
        let state = DrawState { depth_test: None, ..DrawState::new(8, 4) };
        // From window x = 1.0 to 5.0 at y = 1.5: columns 1..=4.
        let at = |x: f32, y: f32| Vec4::new(x / 4.0 - 1.0, y / 2.0 - 1.0, 0.0, 1.0);
        draw_line(&mut fb, &state, (at(1.0, 1.5), &[]), (at(5.0, 1.5), &[]), &|_| Color::WHITE);
        let row: Vec<bool> = (0..8).map(|x| fb.pixel(x, 1) == Color::WHITE).collect();
        assert_eq!(row, [false, true, true, true, true, false, false, false]);
    }

    #[test]
    fn segment_behind_the_eye_is_dropped() {
        let mut fb = Framebuffer::new(4, 4, Color::BLACK);
        let state = DrawState::new(4, 4);
        let a = Vec4::new(0.0, 0.0, -2.0, 1.0);
        let b = Vec4::new(0.5, 0.0, -3.0, 1.0);
        draw_line(&mut fb, &state, (a, &[]), (b, &[]), &|_| Color::WHITE);
        assert!(fb.color.iter().all(|c| *c == Color::BLACK));
    }

    #[test]
    fn an_end_without_a_window_position_draws_nothing_at_once() {
        // Fuzz finding (gl_calls): w = 1e-40 passes the clip tests but 1/w is infinite, and the
        // column loop ran from i64::MIN to i64::MAX.
        let mut fb = Framebuffer::new(4, 4, Color::BLACK);
        let state = DrawState::new(4, 4);
        let a = Vec4::new(1e-40, 0.0, 0.0, 1e-40);
        let b = Vec4::new(0.5, 0.0, 0.0, 1.0);
        draw_line(&mut fb, &state, (a, &[]), (b, &[]), &|_| Color::WHITE);
        draw_line(&mut fb, &state, (b, &[]), (a, &[]), &|_| Color::WHITE);
        assert!(fb.color.iter().all(|c| *c == Color::BLACK));
    }

    #[test]
    fn a_line_far_longer_than_the_framebuffer_draws_its_visible_columns() {
        // The loop is limited to the framebuffer's columns; the pixels are those it would draw.
        let mut fb = Framebuffer::new(8, 4, Color::BLACK);
        let state = DrawState { depth_test: None, ..DrawState::new(8, 4) };
        let a = Vec4::new(-3.9, 0.0, 0.0, 1.0);
        let b = Vec4::new(3.9, 0.0, 0.0, 1.0);
        draw_line(&mut fb, &state, (a, &[]), (b, &[]), &|_| Color::WHITE);
        let row: Vec<bool> = (0..8).map(|x| fb.pixel(x, 2) == Color::WHITE).collect();
        assert_eq!(row, [true; 8]);
    }
}
