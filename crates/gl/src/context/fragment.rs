//! Per-fragment operations and the framebuffer (GL 1.5 §4.1-4.2): the depth test's function and
//! mask, and glClear with its clear values.

use super::*;

impl Context {
    /// glClear: sets the chosen buffers of the whole window (the viewport does not limit it).
    pub fn clear(&mut self, buffers: ClearBuffers) {
        if !self.state_command(|| Command::Clear(buffers)) {
            return;
        }
        self.pending.flush(&mut self.fb);
        if buffers.color {
            let [r, g, b, _] = self.clear_color.map(render::unorm8);
            self.fb.clear_color(Color::new(r, g, b));
        }
        if buffers.depth {
            self.fb.clear_depth(self.clear_depth as f32);
        }
    }

    /// glClearColor; components clamped to [0, 1].
    pub fn clear_color(&mut self, r: f32, g: f32, b: f32, a: f32) {
        if self.state_command(|| Command::ClearColor([r, g, b, a])) {
            self.clear_color = [r, g, b, a].map(|c| c.clamp(0.0, 1.0));
        }
    }

    /// glClearDepth; clamped to [0, 1].
    pub fn clear_depth(&mut self, depth: f64) {
        if self.state_command(|| Command::ClearDepth(depth)) {
            self.clear_depth = depth.clamp(0.0, 1.0);
        }
    }

    /// glDepthFunc.
    pub fn depth_func(&mut self, func: DepthFunc) {
        if self.state_command(|| Command::DepthFunc(func)) {
            self.depth_func = func;
        }
    }

    /// glDepthMask.
    pub fn depth_mask(&mut self, write: bool) {
        if self.state_command(|| Command::DepthMask(write)) {
            self.depth_mask = write;
        }
    }
}
