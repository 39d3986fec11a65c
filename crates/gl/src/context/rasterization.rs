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
        let scissor = self.enabled.contains(&Capability::ScissorTest).then(|| {
            let (x, y, w, h) = self.frag.scissor;
            Scissor { x, y, width: w as u32, height: h as u32 }
        });
        DrawState {
            viewport: self.viewport,
            depth_range: (self.depth_range.0 as f32, self.depth_range.1 as f32),
            depth_test: self.enabled.contains(&Capability::DepthTest).then_some(self.depth_func),
            depth_write: self.depth_mask,
            cull,
            front_ccw: self.front_face == FrontFace::Ccw,
            scissor,
            ops: self.fragment_ops(),
        }
    }

    /// Whether draws take the forward path: per-fragment operations that read the framebuffer
    /// or discard fragments, an alpha buffer (whose values the deferred path does not compute),
    /// or a fragment stage beyond the colour (fog).
    pub(super) fn forward_path(&self) -> bool {
        !self.fragment_ops().is_plain(self.fb.alpha) || self.enabled.contains(&Capability::Fog)
    }

    /// Assembles processed vertices into points, lines, or polygons under a polygon mode other
    /// than GL_FILL, and draws them (filled polygons go straight into the batch, see
    /// `draw_source`). Points and lines always go through the per-fragment operations.
    pub(super) fn rasterize(
        &mut self,
        mode: Primitive,
        layout: Layout,
        stage: &FragmentStage,
        forward: bool,
        clip: &[Vec4],
        colors: &[f32],
    ) {
        let n = clip.len();
        let k = layout.floats();
        let flat = self.shade_model == ShadeModel::Flat;
        let state = self.draw_state();
        let of = |i: usize| &colors[i * k..(i + 1) * k];
        let shader = render::ForwardShader { layout, flat: None, stage, texture: None };
        match assembly::kind(mode) {
            Kind::Points => {
                self.pending.flush(&mut self.fb);
                for (i, &c) in clip.iter().enumerate() {
                    render::point(&mut self.fb, &state, &shader, c, of(i), i as u32);
                }
            }
            Kind::Lines => {
                self.pending.flush(&mut self.fb);
                let fb = &mut self.fb;
                let mut prim = 0;
                assembly::for_each_segment(mode, n, |[a, b], provoking| {
                    let (va, vb) = if flat {
                        (flat_varyings(layout, of(provoking), of(a)), flat_varyings(layout, of(provoking), of(b)))
                    } else {
                        (of(a).to_vec(), of(b).to_vec())
                    };
                    render::line(fb, &state, &shader, (clip[a], &va), (clip[b], &vb), prim);
                    prim += 1;
                });
            }
            Kind::Polygons => self.rasterize_polygon_modes(mode, layout, stage, forward, flat, state, clip, colors),
        }
    }

    /// Polygons under glPolygonMode other than GL_FILL on both faces: each polygon's facing picks
    /// its mode; culled polygons are dropped; lines and points take the side's colours.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn rasterize_polygon_modes(
        &mut self,
        mode: Primitive,
        layout: Layout,
        stage: &FragmentStage,
        forward: bool,
        flat: bool,
        state: DrawState,
        clip: &[Vec4],
        colors: &[f32],
    ) {
        let k = layout.floats();
        let of = |i: usize| &colors[i * k..(i + 1) * k];
        let mut polygons: Vec<(Vec<usize>, usize)> = Vec::new();
        assembly::for_each_polygon(mode, clip.len(), |p, v| polygons.push((p.to_vec(), v)));
        let clipped = clip.iter().any(assembly::outside_view_volume);
        let line_state = DrawState { cull: Cull::None, ..state };
        // The front side's layout, for lines and points of either face: a back face's colours
        // are moved to the front slot.
        let one_side = Layout { two_sided: false, ..layout };
        let shader = render::ForwardShader { layout: one_side, flat: None, stage, texture: None };
        // Where the vertices start in the pending batch, once they are there.
        let mut base: Option<u32> = None;
        for (prim, (polygon, provoking)) in polygons.into_iter().enumerate() {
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
            // A vertex's varyings for a line or point of this face: its side's colours (the
            // provoking vertex's in flat shading), then the rest.
            let side = |i: usize| -> Vec<f32> {
                let c = of(if flat { provoking } else { i });
                let s = layout.side_floats();
                let o = if layout.two_sided && !front { s } else { 0 };
                let mut v = c[o..o + s].to_vec();
                v.extend_from_slice(&of(i)[layout.color_floats()..]);
                v
            };
            match self.polygon_mode[usize::from(!front)] {
                PolygonMode::Fill => {
                    self.pending.prepare(&mut self.fb, state, layout, flat, stage, forward, None);
                    let b = *base.get_or_insert_with(|| self.pending.add_vertices(clip, colors));
                    assembly::for_each_triangle_of(mode, &polygon, clipped, |t| {
                        self.pending.add_triangle(t.map(|i| b + i as u32), of(provoking));
                    });
                }
                PolygonMode::Line => {
                    self.pending.flush(&mut self.fb);
                    base = None;
                    for e in 0..polygon.len() {
                        let (a, b) = (polygon[e], polygon[(e + 1) % polygon.len()]);
                        let (va, vb) = (side(a), side(b));
                        render::line(&mut self.fb, &line_state, &shader, (clip[a], &va), (clip[b], &vb), prim as u32);
                    }
                }
                PolygonMode::Point => {
                    self.pending.flush(&mut self.fb);
                    base = None;
                    for &i in &polygon {
                        render::point(&mut self.fb, &line_state, &shader, clip[i], &side(i), prim as u32);
                    }
                }
            }
        }
    }
}

/// A line end's varyings in flat shading: the provoking vertex's colours, the end's own rest.
fn flat_varyings(layout: Layout, provoking: &[f32], end: &[f32]) -> Vec<f32> {
    let n = layout.color_floats();
    let mut v = provoking[..n].to_vec();
    v.extend_from_slice(&end[n..]);
    v
}
