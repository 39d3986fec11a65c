//! Display lists, feedback and synchronisation (GL 1.5 §5.3-5.5): glNewList … glCallList, the
//! feedback buffer and glRenderMode, glFlush and glFinish.

use super::*;

impl Context {
    /// glGenLists: the first of `range` consecutive unused list names, 0 if there are none or
    /// `range` is 0; GL_INVALID_VALUE for a negative range.
    pub fn gen_lists(&mut self, range: i32) -> u32 {
        if self.inside_begin() {
            return 0;
        }
        if range < 0 {
            self.record_error(GlError::InvalidValue);
            return 0;
        }
        if range == 0 {
            return 0;
        }
        let range = range as u32;
        let mut ns = self.shared.lock();
        let mut first = 1u32;
        loop {
            let Some(last) = first.checked_add(range - 1) else { return 0 };
            if let Some((&used, _)) = ns.lists.range(first..=last).next_back() {
                first = match used.checked_add(1) {
                    Some(next) => next,
                    None => return 0,
                };
                continue;
            }
            // The reserved range with the largest start <= last is the only one that can overlap.
            if let Some((_, &end)) = ns.reserved.range(..=last).next_back()
                && end >= first
            {
                first = match end.checked_add(1) {
                    Some(next) => next,
                    None => return 0,
                };
                continue;
            }
            ns.reserved.insert(first, last);
            return first;
        }
    }

    /// glNewList; GL_INVALID_VALUE for name 0, GL_INVALID_OPERATION while compiling.
    pub fn new_list(&mut self, name: u32, mode: ListMode) {
        if self.inside_begin() {
            return;
        }
        if name == 0 {
            return self.record_error(GlError::InvalidValue);
        }
        if self.compiling.is_some() || self.list_depth > 0 {
            return self.record_error(GlError::InvalidOperation);
        }
        self.compiling = Some(Compiling { name, mode, commands: Vec::new() });
    }

    /// glEndList; GL_INVALID_OPERATION without glNewList.
    pub fn end_list(&mut self) {
        if self.inside_begin() {
            return;
        }
        match self.compiling.take() {
            Some(c) => {
                let commands: Arc<[Command]> = Arc::from(crate::lists::fuse(c.commands));
                self.shared.lock().lists.insert(c.name, commands);
            }
            None => self.record_error(GlError::InvalidOperation),
        }
    }

    /// glCallList: runs the list's commands; an undefined list does nothing, and nesting deeper
    /// than GL_MAX_LIST_NESTING is ignored.
    pub fn call_list(&mut self, name: u32) {
        if self.capture(|| Command::CallList(name)) {
            return;
        }
        if self.list_depth >= MAX_LIST_NESTING {
            return;
        }
        let Some(commands) = self.shared.lock().lists.get(&name).cloned() else { return };
        self.list_depth += 1;
        for c in commands.iter() {
            c.execute(self);
        }
        self.list_depth -= 1;
    }

    /// Replays a fused glBegin … glEnd of a display list: the same vertices, normals and colours
    /// as its commands give, and the same current normal and colour afterwards.
    pub(crate) fn replay_run(&mut self, run: &VertexRun) {
        if self.begin.is_some() {
            // glBegin inside glBegin: replay command by command so that the errors and the open
            // primitive come out as they would.
            self.begin(run.mode);
            for i in 0..run.indices.len() {
                let v = run.vertex(i);
                if let Some(n) = v.normal {
                    self.normal(n.x, n.y, n.z);
                }
                if let Some([r, g, b, a]) = v.color {
                    self.color(r, g, b, a);
                }
                self.vertex(v.obj.x, v.obj.y, v.obj.z, v.obj.w);
            }
            return self.end();
        }
        let source = RunSource {
            run,
            normal: self.current_normal,
            color: self.current_color,
            secondary: self.current_secondary,
            fog: self.current_fog_coord,
        };
        if let Some(n) = run.last_normal {
            self.current_normal = n;
        }
        if let Some(c) = run.last_color {
            self.current_color = c;
            if self.enabled.contains(&Capability::ColorMaterial) {
                self.track_color();
            }
        }
        let snapshots = [self.materials];
        self.draw_indexed(run.mode, &source, Some(&run.indices), &snapshots, TexCoords::Current);
    }

    /// glCallLists with the names already read: each offset by glListBase.
    pub fn call_lists(&mut self, names: &[u32]) {
        for &n in names {
            self.call_list(self.list_base.wrapping_add(n));
        }
    }

    /// glListBase.
    pub fn list_base(&mut self, base: u32) {
        if self.state_command(|| Command::ListBase(base)) {
            self.list_base = base;
        }
    }

    /// glDeleteLists; GL_INVALID_VALUE for a negative range.
    pub fn delete_lists(&mut self, first: u32, range: i32) {
        if self.inside_begin() {
            return;
        }
        if range < 0 {
            return self.record_error(GlError::InvalidValue);
        }
        if range == 0 {
            return;
        }
        let last = first.saturating_add(range as u32 - 1);
        let mut ns = self.shared.lock();
        let defined: Vec<u32> = ns.lists.range(first..=last).map(|(&name, _)| name).collect();
        for name in defined {
            ns.lists.remove(&name);
        }
        // Cut [first, last] out of the reserved ranges, keeping what lies either side.
        let overlapping: Vec<(u32, u32)> = ns
            .reserved
            .range(..=last)
            .rev()
            .take_while(|&(_, &end)| end >= first)
            .map(|(&start, &end)| (start, end))
            .collect();
        for (start, end) in overlapping {
            ns.reserved.remove(&start);
            if start < first {
                ns.reserved.insert(start, first - 1);
            }
            if end > last {
                ns.reserved.insert(last + 1, end);
            }
        }
    }

    /// glIsList: a list defined by glNewList, or a name glGenLists reserved (an empty list).
    pub fn is_list(&mut self, name: u32) -> bool {
        if self.inside_begin() {
            return false;
        }
        let ns = self.shared.lock();
        ns.lists.contains_key(&name) || ns.reserved.range(..=name).next_back().is_some_and(|(_, &end)| end >= name)
    }

    /// Reports primitives to the feedback buffer instead of drawing them (GL 2.1 §5.3): window
    /// coordinates and the lit (or current) colour of each vertex, after culling. Polygons are
    /// reported as the triangles they are drawn as; a primitive with a vertex outside the view
    /// volume is left out rather than clipped.
    pub(super) fn emit_feedback(
        &mut self,
        mode: Primitive,
        layout: Layout,
        clip: &[Vec4],
        colors: &[f32],
        alphas: &[f32],
    ) {
        let state = self.draw_state();
        let Some(fb) = self.feedback.as_mut() else { return };
        let k = layout.floats();
        let vp = state.viewport;
        let (near, far) = state.depth_range;
        let inside = |c: &Vec4| c.w > 0.0 && c.x.abs() <= c.w && c.y.abs() <= c.w && c.z.abs() <= c.w;
        let vertex = |fb: &mut Feedback, i: usize, front: bool| {
            let c = clip[i];
            let x = (c.x / c.w + 1.0) * 0.5 * vp.width as f32 + vp.x as f32;
            let y = (c.y / c.w + 1.0) * 0.5 * vp.height as f32 + vp.y as f32;
            let z = (c.z / c.w * (far - near) + (near + far)) * 0.5;
            let col = layout.color_sum(front, &colors[i * k..(i + 1) * k]);
            let rgba = [col.r, col.g, col.b, alphas[i]];
            match fb.ty {
                FeedbackType::TwoD => fb.push(&[x, y]),
                FeedbackType::ThreeD => fb.push(&[x, y, z]),
                FeedbackType::ThreeDColor => fb.push(&[x, y, z, rgba[0], rgba[1], rgba[2], rgba[3]]),
                FeedbackType::ThreeDColorTexture => {
                    fb.push(&[x, y, z, rgba[0], rgba[1], rgba[2], rgba[3], 0.0, 0.0, 0.0, 1.0]);
                }
                FeedbackType::FourDColorTexture => {
                    fb.push(&[x, y, z, c.w, rgba[0], rgba[1], rgba[2], rgba[3], 0.0, 0.0, 0.0, 1.0]);
                }
            }
        };
        let token = |t: u32| t as f32;
        match assembly::kind(mode) {
            Kind::Points => {
                for i in (0..clip.len()).filter(|&i| inside(&clip[i])) {
                    fb.push(&[token(GL_POINT_TOKEN)]);
                    vertex(fb, i, true);
                }
            }
            Kind::Lines => {
                let mut first = true;
                assembly::for_each_segment(mode, clip.len(), |[a, b], _| {
                    if inside(&clip[a]) && inside(&clip[b]) {
                        let reset = first || mode == Primitive::Lines;
                        fb.push(&[token(if reset { GL_LINE_RESET_TOKEN } else { GL_LINE_TOKEN })]);
                        vertex(fb, a, true);
                        vertex(fb, b, true);
                    }
                    first = false;
                });
            }
            Kind::Polygons => {
                assembly::for_each_polygon(mode, clip.len(), |polygon, _| {
                    assembly::for_each_triangle_of(mode, polygon, false, |t| {
                        if !t.iter().all(|&i| inside(&clip[i])) {
                            return;
                        }
                        let corners = t.map(|i| clip[i]);
                        let front = (render::window_area(&state, &corners) > 0.0) == state.front_ccw;
                        let culled = match state.cull {
                            Cull::None => false,
                            Cull::Front => front,
                            Cull::Back => !front,
                            Cull::FrontAndBack => true,
                        };
                        if !culled {
                            fb.push(&[token(GL_POLYGON_TOKEN), 3.0]);
                            t.iter().for_each(|&i| vertex(fb, i, front));
                        }
                    });
                });
            }
        }
    }

    /// glFeedbackBuffer: where feedback mode writes (`address` is the caller's, handed back by
    /// [`Context::feedback_output`]) and how much. GL_INVALID_VALUE for a negative size,
    /// GL_INVALID_OPERATION in feedback mode.
    pub fn feedback_buffer(&mut self, size: i32, ty: FeedbackType, address: usize) {
        if self.inside_begin() {
            return;
        }
        if size < 0 {
            return self.record_error(GlError::InvalidValue);
        }
        if self.render_mode == RenderMode::Feedback {
            return self.record_error(GlError::InvalidOperation);
        }
        self.feedback = Some(Feedback { ty, capacity: size as usize, address, values: Vec::new(), overflow: false });
    }

    /// The feedback buffer's address and the values written to it in the current feedback
    /// session (`None` outside feedback mode).
    #[must_use]
    pub fn feedback_output(&self) -> Option<(usize, &[f32])> {
        match (&self.feedback, self.render_mode) {
            (Some(f), RenderMode::Feedback) => Some((f.address, &f.values)),
            _ => None,
        }
    }

    /// glPassThrough: a marker in the feedback buffer.
    pub fn pass_through(&mut self, token: f32) {
        if self.inside_begin() {
            return;
        }
        if let (Some(f), RenderMode::Feedback) = (self.feedback.as_mut(), self.render_mode) {
            f.push(&[GL_PASS_THROUGH_TOKEN as f32, token]);
        }
    }

    /// glRenderMode: switches mode and returns, for the mode left, the number of feedback values
    /// written (−1 if the buffer overflowed), 0 for GL_RENDER and GL_SELECT (no hits are
    /// recorded). GL_INVALID_OPERATION for feedback mode without a buffer.
    pub fn render_mode(&mut self, mode: RenderMode) -> i32 {
        if self.inside_begin() {
            return 0;
        }
        if mode == RenderMode::Feedback && self.feedback.is_none() {
            self.record_error(GlError::InvalidOperation);
            return 0;
        }
        self.pending.flush(&mut self.fb);
        let result = match (self.render_mode, self.feedback.as_ref()) {
            (RenderMode::Feedback, Some(f)) => {
                if f.overflow {
                    -1
                } else {
                    f.values.len() as i32
                }
            }
            _ => 0,
        };
        if mode == RenderMode::Feedback
            && let Some(f) = self.feedback.as_mut()
        {
            f.values.clear();
            f.overflow = false;
        }
        self.render_mode = mode;
        result
    }

    /// glFlush: draws everything pending.
    pub fn flush(&mut self) {
        if !self.inside_begin() {
            self.pending.flush(&mut self.fb);
        }
    }

    /// glFinish: draws everything pending and returns when it is done.
    pub fn finish(&mut self) {
        self.flush();
    }
}

/// A display list's vertex run as a [`VertexSource`]: each chunk is decoded where it is
/// processed (in parallel), with the normal and colour current at the replay where the run
/// gives none.
struct RunSource<'a> {
    run: &'a VertexRun,
    normal: Vec3,
    color: [f32; 4],
    secondary: [f32; 3],
    fog: f32,
}

impl VertexSource for RunSource<'_> {
    fn len(&self) -> usize {
        self.run.distinct.len()
    }

    fn chunk<'s>(&'s self, range: std::ops::Range<usize>, scratch: &'s mut Vec<VertexIn>) -> &'s [VertexIn] {
        scratch.clear();
        scratch.extend(self.run.distinct[range].iter().map(|v| VertexIn {
            obj: v.obj,
            normal: v.normal.unwrap_or(self.normal),
            color: v.color.unwrap_or(self.color),
            material: 0,
            secondary: self.secondary,
            fog: self.fog,
        }));
        scratch
    }
}
