//! Rasterization state (GL 1.5 §3.3-3.6): culling, front face, polygon mode, line width and
//! point size, and the drawing of points, lines and non-filled polygons.

use super::*;

impl Context {
    /// glCullFace.
    pub fn cull_face(&mut self, face: Face) {
        if self.state_command(|| Command::CullFace(face)) {
            self.cull_face = face;
        }
    }

    /// glFrontFace.
    pub fn front_face(&mut self, winding: FrontFace) {
        if self.state_command(|| Command::FrontFace(winding)) {
            self.front_face = winding;
        }
    }

    /// glPolygonMode.
    pub fn polygon_mode(&mut self, face: Face, mode: PolygonMode) {
        if self.state_command(|| Command::PolygonMode(face, mode)) {
            for (side, on) in face.sides().into_iter().enumerate() {
                if on {
                    self.polygon_mode[side] = mode;
                }
            }
        }
    }

    /// glLineWidth; GL_INVALID_VALUE unless positive. Lines are drawn 1 pixel wide whatever
    /// the width.
    pub fn line_width(&mut self, width: f32) {
        if !self.state_command(|| Command::LineWidth(width)) {
            return;
        }
        if width.is_nan() || width <= 0.0 {
            return self.record_error(GlError::InvalidValue);
        }
        self.line_width = width;
    }

    /// glPointSize; GL_INVALID_VALUE unless positive. Points are drawn 1 pixel large whatever
    /// the size.
    pub fn point_size(&mut self, size: f32) {
        if !self.state_command(|| Command::PointSize(size)) {
            return;
        }
        if size.is_nan() || size <= 0.0 {
            return self.record_error(GlError::InvalidValue);
        }
        self.point_size = size;
    }

    pub(super) fn draw_state(&self) -> DrawState {
        let cull = if self.enabled.contains(&Capability::CullFace) {
            match self.cull_face {
                Face::Front => Cull::Front,
                Face::Back => Cull::Back,
                Face::FrontAndBack => Cull::FrontAndBack,
            }
        } else {
            Cull::None
        };
        DrawState {
            viewport: self.viewport,
            depth_range: (self.depth_range.0 as f32, self.depth_range.1 as f32),
            depth_test: self.enabled.contains(&Capability::DepthTest).then_some(self.depth_func),
            depth_write: self.depth_mask,
            cull,
            front_ccw: self.front_face == FrontFace::Ccw,
        }
    }

    /// Assembles processed vertices into points, lines, or polygons under a polygon mode other
    /// than GL_FILL, and draws them (filled polygons go straight into the batch, see
    /// `draw_source`).
    pub(super) fn rasterize(&mut self, mode: Primitive, layout: Layout, clip: &[Vec4], colors: &[f32]) {
        let n = clip.len();
        let k = layout.floats();
        let flat = self.shade_model == ShadeModel::Flat;
        let state = self.draw_state();
        let of = |i: usize| &colors[i * k..(i + 1) * k];
        match assembly::kind(mode) {
            Kind::Points => {
                self.pending.flush(&mut self.fb);
                for (i, &c) in clip.iter().enumerate() {
                    render::point(&mut self.fb, &state, c, layout.color(true, of(i)));
                }
            }
            Kind::Lines => {
                self.pending.flush(&mut self.fb);
                let fb = &mut self.fb;
                assembly::for_each_segment(mode, n, |[a, b], provoking| {
                    let flat_color = flat.then(|| layout.color(true, of(provoking)));
                    render::line(fb, &state, layout, (clip[a], of(a)), (clip[b], of(b)), flat_color);
                });
            }
            Kind::Polygons => self.rasterize_polygon_modes(mode, layout, flat, state, clip, colors),
        }
    }

    /// Polygons under glPolygonMode other than GL_FILL on both faces: each polygon's facing picks
    /// its mode; culled polygons are dropped; lines and points take the side's colours.
    pub(super) fn rasterize_polygon_modes(
        &mut self,
        mode: Primitive,
        layout: Layout,
        flat: bool,
        state: DrawState,
        clip: &[Vec4],
        colors: &[f32],
    ) {
        let k = layout.floats();
        let of = |i: usize| &colors[i * k..(i + 1) * k];
        let mut polygons: Vec<(Vec<usize>, usize)> = Vec::new();
        assembly::for_each_polygon(mode, clip.len(), |p, v| polygons.push((p.to_vec(), v)));
        let line_state = DrawState { cull: Cull::None, ..state };
        // Where the vertices start in the pending batch, once they are there.
        let mut base: Option<u32> = None;
        for (polygon, provoking) in polygons {
            let corners: Vec<Vec4> = polygon.iter().map(|&i| clip[i]).collect();
            let front = (render::window_area(&state, &corners) > 0.0) == state.front_ccw;
            let culled = match state.cull {
                Cull::None => false,
                Cull::Front => front,
                Cull::Back => !front,
                Cull::FrontAndBack => true,
            };
            if culled {
                continue;
            }
            let side_color = |i: usize| layout.color(front, of(i));
            match self.polygon_mode[usize::from(!front)] {
                PolygonMode::Fill => {
                    self.pending.prepare(&mut self.fb, state, layout, flat);
                    let b = *base.get_or_insert_with(|| self.pending.add_vertices(clip, colors));
                    assembly::for_each_triangle_of(&polygon, |t| {
                        self.pending.add_triangle(t.map(|i| b + i as u32), of(provoking));
                    });
                }
                PolygonMode::Line => {
                    self.pending.flush(&mut self.fb);
                    base = None;
                    // The varyings of a back face's side, moved to the front slot for the line.
                    let side = |i: usize| -> Vec<f32> {
                        let v = of(i);
                        if layout.two_sided && !front { v[layout.side_floats()..].to_vec() } else { v.to_vec() }
                    };
                    let one_side = Layout { two_sided: false, ..layout };
                    for e in 0..polygon.len() {
                        let (a, b) = (polygon[e], polygon[(e + 1) % polygon.len()]);
                        let flat_color = flat.then(|| side_color(provoking));
                        let (va, vb) = (side(a), side(b));
                        render::line(&mut self.fb, &line_state, one_side, (clip[a], &va), (clip[b], &vb), flat_color);
                    }
                }
                PolygonMode::Point => {
                    self.pending.flush(&mut self.fb);
                    base = None;
                    for &i in &polygon {
                        let c = if flat { side_color(provoking) } else { side_color(i) };
                        render::point(&mut self.fb, &line_state, clip[i], c);
                    }
                }
            }
        }
    }
}
