//! Vertex specification and transformation (GL 1.5 §2.6-2.11): matrices, viewport and depth
//! range, glBegin/glEnd with the current normal and colour, and the draw that takes a primitive's
//! vertices through the vertex stage to the rasterizer.

use super::*;

impl Context {
    pub(super) fn stack(&mut self) -> &mut MatrixStack {
        match self.matrix_mode {
            MatrixMode::Modelview => &mut self.modelview,
            MatrixMode::Projection => &mut self.projection,
            MatrixMode::Texture => {
                self.tex.epoch += 1;
                &mut self.tex.units[self.tex.active].matrix
            }
        }
    }

    pub(super) fn multiply(&mut self, m: Mat4) {
        let s = self.stack();
        let top = s.top();
        s.set_top(top * m);
    }

    /// glMatrixMode.
    pub fn matrix_mode(&mut self, mode: MatrixMode) {
        if self.state_command(|| Command::MatrixMode(mode)) {
            self.matrix_mode = mode;
        }
    }

    /// glLoadIdentity.
    pub fn load_identity(&mut self) {
        if self.state_command(|| Command::LoadIdentity) {
            self.stack().set_top(Mat4::IDENTITY);
        }
    }

    /// glLoadMatrixf: 16 values in column-major order.
    pub fn load_matrix(&mut self, m: &[f32; 16]) {
        let m = Mat4::from_cols_array(m);
        if self.state_command(|| Command::LoadMatrix(m)) {
            self.stack().set_top(m);
        }
    }

    /// glMultMatrixf: the current matrix times `m` (column-major).
    pub fn mult_matrix(&mut self, m: &[f32; 16]) {
        let m = Mat4::from_cols_array(m);
        if self.state_command(|| Command::MultMatrix(m)) {
            self.multiply(m);
        }
    }

    /// glPushMatrix.
    pub fn push_matrix(&mut self) {
        if self.state_command(|| Command::PushMatrix) {
            let r = self.stack().push();
            self.check(r);
        }
    }

    /// glPopMatrix.
    pub fn pop_matrix(&mut self) {
        if self.state_command(|| Command::PopMatrix) {
            let r = self.stack().pop();
            self.check(r);
        }
    }

    /// glTranslatef.
    pub fn translate(&mut self, x: f32, y: f32, z: f32) {
        if self.state_command(|| Command::Translate(x, y, z)) {
            self.multiply(matrix::translation(x, y, z));
        }
    }

    /// glRotatef: `angle_deg` degrees about (x, y, z).
    pub fn rotate(&mut self, angle_deg: f32, x: f32, y: f32, z: f32) {
        if self.state_command(|| Command::Rotate(angle_deg, x, y, z)) {
            self.multiply(matrix::rotation(angle_deg, x, y, z));
        }
    }

    /// glScalef.
    pub fn scale(&mut self, x: f32, y: f32, z: f32) {
        if self.state_command(|| Command::Scale(x, y, z)) {
            self.multiply(matrix::scaling(x, y, z));
        }
    }

    /// glOrtho; GL_INVALID_VALUE when left = right, bottom = top or near = far.
    pub fn ortho(&mut self, l: f64, r: f64, b: f64, t: f64, n: f64, f: f64) {
        if !self.state_command(|| Command::Ortho([l, r, b, t, n, f])) {
            return;
        }
        if l == r || b == t || n == f {
            return self.record_error(GlError::InvalidValue);
        }
        self.multiply(transforms::ortho(l as f32, r as f32, b as f32, t as f32, n as f32, f as f32));
    }

    /// glFrustum; GL_INVALID_VALUE when near or far is not positive, or left = right,
    /// bottom = top, near = far.
    pub fn frustum(&mut self, l: f64, r: f64, b: f64, t: f64, n: f64, f: f64) {
        if !self.state_command(|| Command::Frustum([l, r, b, t, n, f])) {
            return;
        }
        if n <= 0.0 || f <= 0.0 || l == r || b == t || n == f {
            return self.record_error(GlError::InvalidValue);
        }
        self.multiply(transforms::frustum(l as f32, r as f32, b as f32, t as f32, n as f32, f as f32));
    }

    /// gluPerspective (GLU 1.3 §4.2): `fovy_deg` is the vertical field of view in degrees.
    pub fn glu_perspective(&mut self, fovy_deg: f64, aspect: f64, z_near: f64, z_far: f64) {
        if let Some(m) = matrix::glu_perspective(fovy_deg, aspect, z_near, z_far) {
            self.mult_matrix(&m.to_cols_array());
        }
    }

    /// gluLookAt: the rotation to the eye frame, then glTranslated(−eye).
    pub fn glu_look_at(&mut self, eye: [f64; 3], center: [f64; 3], up: [f64; 3]) {
        if let Some(m) = matrix::glu_look_at_rotation(eye, center, up) {
            self.mult_matrix(&m.to_cols_array());
            self.translate(-eye[0] as f32, -eye[1] as f32, -eye[2] as f32);
        }
    }

    /// gluOrtho2D: glOrtho with near −1 and far 1.
    pub fn glu_ortho_2d(&mut self, l: f64, r: f64, b: f64, t: f64) {
        self.ortho(l, r, b, t, -1.0, 1.0);
    }

    /// glViewport; GL_INVALID_VALUE for a negative size. Sizes are clamped to
    /// GL_MAX_VIEWPORT_DIMS.
    pub fn viewport(&mut self, x: i32, y: i32, width: i32, height: i32) {
        if !self.state_command(|| Command::Viewport(x, y, width, height)) {
            return;
        }
        if width < 0 || height < 0 {
            return self.record_error(GlError::InvalidValue);
        }
        let clamp = |v: i32| (v as u32).min(MAX_VIEWPORT_DIM);
        self.viewport = Viewport { x, y, width: clamp(width), height: clamp(height) };
    }

    /// glDepthRange; both values clamped to [0, 1], NaN to 0 (as Mesa stores it: GL leaves NaN
    /// undefined, and a NaN depth range would make every fragment's depth NaN).
    pub fn depth_range(&mut self, near: f64, far: f64) {
        if self.state_command(|| Command::DepthRange(near, far)) {
            let clamp = |v: f64| if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) };
            self.depth_range = (clamp(near), clamp(far));
        }
    }

    /// glBegin; GL_INVALID_OPERATION inside another glBegin.
    pub fn begin(&mut self, mode: Primitive) {
        if self.capture(|| Command::Begin(mode)) {
            return;
        }
        if self.inside_begin() {
            return;
        }
        self.begin = Some(mode);
        self.vertices.clear();
        self.snapshots.clear();
        self.snapshots.push(self.materials);
        self.vertex_tex.clear();
        self.textured_begin = self.tex.any_enabled();
    }

    /// glEnd: draws the primitive; GL_INVALID_OPERATION without glBegin.
    pub fn end(&mut self) {
        if self.capture(|| Command::End) {
            return;
        }
        let Some(mode) = self.begin.take() else {
            return self.record_error(GlError::InvalidOperation);
        };
        let vertices = std::mem::take(&mut self.vertices);
        let snapshots = std::mem::take(&mut self.snapshots);
        let tex = std::mem::take(&mut self.vertex_tex);
        let coords = if self.textured_begin { TexCoords::PerVertex(&tex) } else { TexCoords::Current };
        self.draw_indexed(mode, &vertices[..], None, &snapshots, coords);
        // Keep the allocations for the next primitive.
        self.vertices = vertices;
        self.snapshots = snapshots;
        self.vertex_tex = tex;
    }

    /// glVertex4f: a vertex with the current normal, colour and material. Outside glBegin/glEnd
    /// it does nothing (GL leaves that undefined).
    #[inline]
    pub fn vertex(&mut self, x: f32, y: f32, z: f32, w: f32) {
        let obj = Vec4::new(x, y, z, w);
        if self.capture(|| Command::Vertex(obj)) || self.begin.is_none() {
            return;
        }
        let material = (self.snapshots.len() - 1) as u32;
        self.vertices.push(VertexIn {
            obj,
            normal: self.current_normal,
            color: self.current_color,
            material,
            secondary: self.current_secondary,
            fog: self.current_fog_coord,
        });
        if self.textured_begin {
            self.vertex_tex.extend(self.tex.units.iter().map(|u| u.current));
        }
    }

    /// glNormal3f: the current normal.
    #[inline]
    pub fn normal(&mut self, x: f32, y: f32, z: f32) {
        let n = Vec3::new(x, y, z);
        if !self.capture(|| Command::Normal(n)) {
            self.current_normal = n;
        }
    }

    /// glColor4f: the current colour; with GL_COLOR_MATERIAL on, the tracked material
    /// parameters take it too (GL 2.1 §2.14.3).
    #[inline]
    pub fn color(&mut self, r: f32, g: f32, b: f32, a: f32) {
        let c = [r, g, b, a];
        if self.capture(|| Command::Color(c)) {
            return;
        }
        self.current_color = c;
        if self.enabled.contains(&Capability::ColorMaterial) {
            self.track_color();
        }
    }

    /// Transforms, lights and rasterizes one primitive's vertices.
    pub(super) fn draw_source<S: VertexSource + ?Sized>(
        &mut self,
        mode: Primitive,
        source: &S,
        snapshots: &[[MaterialState; 2]],
        coords: TexCoords<'_>,
    ) {
        self.draw_indexed(mode, source, None, snapshots, coords);
    }

    /// [`Context::draw_source`] of the primitive whose vertex `i` is `source`'s vertex
    /// `indices[i]` (`source` itself without indices).
    pub(super) fn draw_indexed<S: VertexSource + ?Sized>(
        &mut self,
        mode: Primitive,
        source: &S,
        indices: Option<&[u32]>,
        snapshots: &[[MaterialState; 2]],
        coords: TexCoords<'_>,
    ) {
        let n = indices.map_or(source.len(), <[u32]>::len);
        if n == 0 {
            return;
        }
        let texturing = self.texture_stages();
        let lit = self.enabled.contains(&Capability::Lighting);
        // GL 1.5 §3.9: with lighting on the colour sum is always applied (the secondary colour
        // is the separate specular sum, or none); off, it is GL_COLOR_SUM's choice.
        let color_sum = if lit { self.separate_specular } else { self.enabled.contains(&Capability::ColorSum) };
        // Textured fragments take the forward path: their alpha and colour come out of the
        // texture environments, after the vertex stage.
        let forward = texturing.is_some() || self.forward_path();
        let fog = forward && self.enabled.contains(&Capability::Fog);
        let layout = Layout { separate: color_sum, two_sided: lit && self.two_side, alpha: forward, fog, tex_units: 0 };
        let frag_stage = FragmentStage { fog: self.fog_stage() };
        let model = LightingModel {
            ambient: crate::lighting::rgb(self.model_ambient),
            local_viewer: self.local_viewer,
            two_sided: self.two_side,
            separate_specular: self.separate_specular,
            ..LightingModel::opengl()
        };
        // Eye space: the eye at the origin, the infinite viewer along +z (§2.14.1).
        let viewer = Viewer { position: Vec3::ZERO, direction: Vec3::Z };
        let lights: Vec<illum_lighting::Light> =
            (0..MAX_LIGHTS).filter(|&i| self.enabled.contains(&LIGHTS[i])).map(|i| self.lights[i].light()).collect();
        let lights = prepare_lights(&lights, &model, &viewer);
        let materials: Vec<[Material; 2]> = snapshots.iter().map(|s| s.map(|m| m.material())).collect();
        let modelview = self.modelview.top();
        let (normal_matrix, rescale) = matrix::normal_matrix(&modelview);
        let color_material = self
            .enabled
            .contains(&Capability::ColorMaterial)
            .then(|| (self.color_material_face.sides(), self.color_material_mode.tracking()));
        let batched = if lit { Lighting::batch(&materials, &lights, &model, color_material) } else { Vec::new() };
        let stage = VertexStage {
            modelview,
            mvp: self.projection.top() * modelview,
            normal_matrix,
            rescale: self.enabled.contains(&Capability::RescaleNormal).then_some(rescale),
            normalize: self.enabled.contains(&Capability::Normalize),
            lighting: lit.then_some(Lighting {
                lights: &lights,
                model,
                viewer,
                materials: &materials,
                color_material,
                batched: &batched,
            }),
            layout,
            fog_from_depth: self.frag.fog_coord_src == FogCoordSource::FragmentDepth,
        };
        let k = layout.floats();
        let fill = assembly::kind(mode) == Kind::Polygons && self.polygon_mode == [PolygonMode::Fill; 2];
        if let Some((tstage, cstage)) = &texturing {
            if self.render_mode == RenderMode::Render && fill {
                return self.draw_textured(mode, &stage, &frag_stage, source, indices, coords, tstage, cstage);
            }
            if self.render_mode == RenderMode::Render {
                // Textured points, lines and polygons drawn as lines or points are not built.
                crate::unimplemented::refuse(
                    "texturing of points, lines and GL_POINT/GL_LINE polygon modes",
                    "the draw",
                    "GL_INVALID_OPERATION",
                );
                return self.record_error(GlError::InvalidOperation);
            }
        }
        if self.render_mode == RenderMode::Render && fill {
            // The common case: lit vertices go straight into the pending batch.
            let flat = self.shade_model == ShadeModel::Flat;
            let state = self.draw_state();
            self.pending.prepare(&mut self.fb, state, layout, flat, &frag_stage, forward, None);
            let unique = if indices.is_some() { stage.run_each(source) } else { stage.run_unique(source) };
            let base = self.pending.add_vertices(&unique.clip, &unique.colors);
            let remap = |i: usize| base + indices.map_or_else(|| unique.remap[i], |idx| idx[i]);
            let clipped = unique.clip.iter().any(assembly::outside_view_volume);
            let pending = &mut self.pending;
            assembly::for_each_polygon(mode, n, |polygon, provoking| {
                assembly::for_each_triangle_of(mode, polygon, clipped, |t| {
                    pending.add_triangle_provoked(t.map(remap), remap(provoking))
                });
            });
            return;
        }
        if let Some(indices) = indices {
            // The other modes take the primitive's vertices one by one.
            let mut scratch = Vec::new();
            let distinct = source.chunk(0..source.len(), &mut scratch);
            let vertices: Vec<VertexIn> = indices.iter().map(|&i| distinct[i as usize]).collect();
            return self.draw_indexed(mode, &vertices[..], None, snapshots, coords);
        }
        let mut clip = vec![Vec4::ZERO; n];
        let mut colors = vec![0.0f32; n * k];
        stage.run(source, &mut clip, &mut colors);
        match self.render_mode {
            RenderMode::Render => self.rasterize(mode, layout, &frag_stage, forward, &clip, &colors),
            RenderMode::Feedback => {
                let mut scratch = Vec::new();
                let alphas: Vec<f32> = source.chunk(0..n, &mut scratch).iter().map(|v| stage.alpha(v)).collect();
                self.emit_feedback(mode, layout, &clip, &colors, &alphas);
            }
            RenderMode::Select => {}
        }
    }
}

impl Context {
    /// The draw of filled polygons with texturing: each vertex's colours as for untextured
    /// draws, then its texture coordinates (generated and transformed per unit), into a
    /// textured batch.
    #[allow(clippy::too_many_arguments)]
    fn draw_textured<S: VertexSource + ?Sized>(
        &mut self,
        mode: Primitive,
        stage: &VertexStage<'_>,
        frag_stage: &FragmentStage,
        source: &S,
        indices: Option<&[u32]>,
        coords: TexCoords<'_>,
        texture: &crate::texturing::stage::TextureStage,
        coord_stage: &crate::texturing::texgen::CoordStage,
    ) {
        let n = indices.map_or(source.len(), <[u32]>::len);
        let layout = stage.layout;
        let k = layout.floats();
        let flat = self.shade_model == ShadeModel::Flat;
        let state = self.draw_state();
        // Every source vertex is processed: vertices equal in position, normal and colour may
        // differ in texture coordinates.
        let unique = stage.run_each(source);
        let mut scratch = Vec::new();
        let verts = source.chunk(0..source.len(), &mut scratch);
        let t = texture.coord_floats();
        let mut tex_coords = vec![0.0f32; verts.len() * t];
        let mut given = [[0.0f32; 4]; MAX_TEXTURE_UNITS];
        for (i, (v, tc)) in verts.iter().zip(tex_coords.chunks_exact_mut(t)).enumerate() {
            for (g, u) in given.iter_mut().zip(&coord_stage.units) {
                *g = coords.get(i, u.unit).unwrap_or(self.tex.units[u.unit].current);
            }
            coord_stage.coords(v.obj, v.normal, &given[..coord_stage.units.len()], tc);
        }
        debug_assert_eq!(unique.colors.len(), verts.len() * k);
        self.pending.prepare(&mut self.fb, state, layout, flat, frag_stage, true, Some(texture));
        let base = self.pending.add_vertices(&unique.clip, &unique.colors);
        self.pending.add_tex_coords(&tex_coords);
        let remap = |i: usize| base + indices.map_or(i as u32, |idx| idx[i]);
        let clipped = unique.clip.iter().any(assembly::outside_view_volume);
        let pending = &mut self.pending;
        assembly::for_each_polygon(mode, n, |polygon, provoking| {
            assembly::for_each_triangle_of(mode, polygon, clipped, |tri| {
                pending.add_triangle_provoked(tri.map(remap), remap(provoking))
            });
        });
    }
}
