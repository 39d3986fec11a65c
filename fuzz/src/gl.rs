//! Fuzz entry point for illum-gl's state machine: the input bytes are a program of GL calls with
//! their arguments (enumerants from GL's ranges or arbitrary, NaN and infinite floats, negative
//! and huge counts, `glBegin` inside `glBegin`, display lists calling themselves, client arrays
//! pointing anywhere), run on a 32 × 32 [`Context`] through the Rust API.
//!
//! A raw enumerant that names no value of the argument's type is treated as the C ABI treats it:
//! `GL_INVALID_ENUM` is recorded and the call is skipped. The context must never panic, whatever
//! the order of the calls; every call it refuses must leave a GL error, as GL says.

use illum_gl::{
    BufferTarget, Capability, ClearBuffers, ClientArray, ClientMemory, ColorMaterialMode, Context, DataType, Face,
    FrontFace, GlError, LightId, LightModelParam, LightParam, ListMode, MaterialParam, MatrixMode, PixelFormat,
    PolygonMode, Primitive, ShadeModel,
};

/// Client memory for the vertex-array calls: the fuzz input itself, at address 0x1000.
struct Input<'a>(&'a [u8]);

/// Where [`Input`] starts in the fake address space.
const BASE: usize = 0x1000;

impl ClientMemory for Input<'_> {
    fn bytes(&self, address: usize, len: usize) -> Option<&[u8]> {
        let start = address.checked_sub(BASE)?;
        self.0.get(start..start.checked_add(len)?)
    }
}

/// The bytes of the program, read front to back; past the end everything reads as zero.
struct Program<'a> {
    data: &'a [u8],
    at: usize,
    /// Whether a list may be compiling (a glNewList since the last glEndList), and the lists
    /// called since that glNewList (see opcode 37).
    compiling: bool,
    calls_in_list: u32,
}

/// Bases of the ranges GL's enumerants live in (primitives, lists, faces, lighting, pixel formats,
/// matrices, lights, arrays, buffers), so that a random byte often lands on a real one.
const ENUM_BASES: [u32; 20] = [
    0x0000, 0x0400, 0x0900, 0x0B00, 0x0B40, 0x0B50, 0x0B70, 0x0BA0, 0x0C00, 0x0D00, 0x1200, 0x1300, 0x1400, 0x1500,
    0x1700, 0x1900, 0x1B00, 0x1D00, 0x4000, 0x8070,
];

impl Program<'_> {
    fn done(&self) -> bool {
        self.at >= self.data.len()
    }

    fn u8(&mut self) -> u8 {
        let b = self.data.get(self.at).copied().unwrap_or(0);
        self.at += 1;
        b
    }

    fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }

    /// An enumerant: mostly near a GL range, sometimes any value at all.
    fn raw_enum(&mut self) -> u32 {
        match self.u8() {
            0..=239 => {
                let base = ENUM_BASES[usize::from(self.u8()) % ENUM_BASES.len()];
                base + u32::from(self.u8() % 0x40)
            }
            240..=247 => 0x8890 + u32::from(self.u8() % 0x10),
            _ => self.u32(),
        }
    }

    /// A count or size: small, or one of the values at the edges of `i32`.
    fn count(&mut self) -> i32 {
        match self.u8() {
            0..=199 => i32::from(self.u8() % 16),
            200..=219 => -i32::from(self.u8()),
            220..=229 => i32::MAX,
            230..=239 => i32::MIN,
            240..=249 => 1 << (self.u8() % 31),
            _ => self.u32() as i32,
        }
    }

    /// A float: small, or NaN, an infinity, a huge or a tiny one.
    fn float(&mut self) -> f32 {
        match self.u8() {
            0..=199 => f32::from(self.u8() as i8) / 16.0,
            200..=209 => f32::NAN,
            210..=214 => f32::INFINITY,
            215..=219 => f32::NEG_INFINITY,
            220..=229 => f32::MAX,
            230..=234 => f32::MIN_POSITIVE / 2.0,
            _ => f32::from_bits(self.u32()),
        }
    }

    fn floats<const N: usize>(&mut self) -> [f32; N] {
        std::array::from_fn(|_| self.float())
    }

    /// A client address: inside the input, at its edges, NULL or anywhere.
    fn pointer(&mut self) -> usize {
        match self.u8() {
            0..=199 => BASE + usize::from(self.u8()),
            200..=219 => 0,
            220..=229 => usize::MAX - usize::from(self.u8()),
            _ => self.u32() as usize,
        }
    }

    /// A typed enumerant, or `None` after recording GL_INVALID_ENUM as the C ABI does for a
    /// value of no such type.
    fn typed<T>(&mut self, gl: &mut Context, from_gl: fn(u32) -> Option<T>) -> Option<T> {
        let v = from_gl(self.raw_enum());
        if v.is_none() {
            gl.record_error(GlError::InvalidEnum);
        }
        v
    }
}

/// The most calls one input runs, so that a long input cannot make one run slow.
const MAX_CALLS: usize = 2_000;

/// Runs the GL program in `data` on a fresh 32 × 32 context and reads the image back.
pub fn gl_calls(data: &[u8]) {
    let mut gl = Context::new(32, 32);
    let mem = Input(data);
    let mut p = Program { data, at: 0, compiling: false, calls_in_list: 0 };
    let mut calls = 0;
    // ILLUM_FUZZ_TRACE=1 prints each call's opcode, offset and time, to find the slow one.
    let trace = std::env::var_os("ILLUM_FUZZ_TRACE").is_some();
    while !p.done() && calls < MAX_CALLS {
        calls += 1;
        let (at, start) = (p.at, std::time::Instant::now());
        if trace {
            eprint!("call {calls}: opcode {} at byte {at}", data[at] % 48);
        }
        call(&mut gl, &mut p, &mem);
        if trace {
            eprintln!(", {:?}", start.elapsed());
        }
    }
    let image = gl.image();
    assert_eq!((image.width, image.height), (32, 32));
    while gl.get_error().is_some() {}
}

/// Whether `gl` is compiling a display list (GL_LIST_INDEX is not 0); inside glBegin, where
/// glGet is refused, assumed so.
fn compiling(gl: &mut Context) -> bool {
    gl.get(illum_gl::consts::GL_LIST_INDEX).map_or(true, |v| v.to_i32().first() != Some(&0))
}

/// One GL call, chosen by the next byte.
fn call(gl: &mut Context, p: &mut Program, mem: &Input) {
    match p.u8() % 48 {
        0 => {
            if let Some(m) = p.typed(gl, Primitive::from_gl) {
                gl.begin(m);
            }
        }
        1 => gl.end(),
        2 => {
            let [x, y, z, w] = p.floats();
            gl.vertex(x, y, z, w);
        }
        3 => {
            let [x, y, z] = p.floats();
            gl.normal(x, y, z);
        }
        4 => {
            let [r, g, b, a] = p.floats();
            gl.color(r, g, b, a);
        }
        5 => {
            if let Some(m) = p.typed(gl, MatrixMode::from_gl) {
                gl.matrix_mode(m);
            }
        }
        6 => gl.load_identity(),
        7 => gl.push_matrix(),
        8 => gl.pop_matrix(),
        9 => {
            let [x, y, z] = p.floats();
            gl.translate(x, y, z);
        }
        10 => {
            let [a, x, y, z] = p.floats();
            gl.rotate(a, x, y, z);
        }
        11 => {
            let [x, y, z] = p.floats();
            gl.scale(x, y, z);
        }
        12 => {
            let m = p.floats::<16>();
            gl.load_matrix(&m);
        }
        13 => {
            let m = p.floats::<16>();
            gl.mult_matrix(&m);
        }
        14 => {
            let [l, r, b, t, n, f] = p.floats::<6>().map(f64::from);
            gl.frustum(l, r, b, t, n, f);
        }
        15 => {
            let [l, r, b, t, n, f] = p.floats::<6>().map(f64::from);
            gl.ortho(l, r, b, t, n, f);
        }
        16 => {
            let [fovy, aspect, near, far] = p.floats::<4>().map(f64::from);
            gl.glu_perspective(fovy, aspect, near, far);
        }
        17 => {
            let v = p.floats::<9>().map(f64::from);
            gl.glu_look_at([v[0], v[1], v[2]], [v[3], v[4], v[5]], [v[6], v[7], v[8]]);
        }
        18 => {
            let (x, y, w, h) = (p.count(), p.count(), p.count(), p.count());
            gl.viewport(x, y, w, h);
        }
        19 => {
            let [n, f] = p.floats::<2>().map(f64::from);
            gl.depth_range(n, f);
        }
        20 => {
            let Some(light) = p.typed(gl, LightId::from_gl) else { return };
            let Some(param) = p.typed(gl, LightParam::from_gl) else { return };
            let n = usize::from(p.u8() % 5);
            let v = p.floats::<4>();
            gl.light(light, param, &v[..n]);
        }
        21 => {
            let Some(param) = p.typed(gl, LightModelParam::from_gl) else { return };
            let n = usize::from(p.u8() % 5);
            let v = p.floats::<4>();
            gl.light_model(param, &v[..n]);
        }
        22 => {
            let Some(face) = p.typed(gl, Face::from_gl) else { return };
            let Some(param) = p.typed(gl, MaterialParam::from_gl) else { return };
            let n = usize::from(p.u8() % 5);
            let v = p.floats::<4>();
            gl.material(face, param, &v[..n]);
        }
        23 => {
            let Some(face) = p.typed(gl, Face::from_gl) else { return };
            if let Some(mode) = p.typed(gl, ColorMaterialMode::from_gl) {
                gl.color_material(face, mode);
            }
        }
        24 => {
            if let Some(m) = p.typed(gl, ShadeModel::from_gl) {
                gl.shade_model(m);
            }
        }
        25 => {
            if let Some(cap) = p.typed(gl, Capability::from_gl) {
                gl.enable(cap);
            }
        }
        26 => {
            if let Some(cap) = p.typed(gl, Capability::from_gl) {
                gl.disable(cap);
            }
        }
        27 => match ClearBuffers::from_gl(p.u32() & 0x4700) {
            Some(b) => gl.clear(b),
            None => gl.record_error(GlError::InvalidValue),
        },
        28 => {
            let [r, g, b, a] = p.floats();
            gl.clear_color(r, g, b, a);
        }
        29 => {
            if let Some(face) = p.typed(gl, Face::from_gl) {
                gl.cull_face(face);
            }
        }
        30 => {
            if let Some(w) = p.typed(gl, FrontFace::from_gl) {
                gl.front_face(w);
            }
        }
        31 => {
            let Some(face) = p.typed(gl, Face::from_gl) else { return };
            if let Some(mode) = p.typed(gl, PolygonMode::from_gl) {
                gl.polygon_mode(face, mode);
            }
        }
        32 => gl.line_width(p.float()),
        33 => gl.point_size(p.float()),
        34 => {
            gl.gen_lists(p.count());
        }
        35 => {
            let name = u32::from(p.u8() % 8);
            if let Some(mode) = p.typed(gl, ListMode::from_gl) {
                gl.new_list(name, mode);
                let was = std::mem::replace(&mut p.compiling, compiling(gl));
                if p.compiling && !was {
                    p.calls_in_list = 0;
                }
            }
        }
        36 => {
            gl.end_list();
            p.compiling = compiling(gl);
            if !p.compiling {
                p.calls_in_list = 0;
            }
        }
        // Masked finding (docs/reliability.md, open): a list that calls lists twice (itself, or
        // two others that do the same) runs 2⁶⁴ lists at GL's nesting limit of 64, a hang. Between
        // glNewList and glEndList at most one list is called here, so that the fuzzer can look
        // further; a list then calls at most one other and a call runs at most 64.
        37 => {
            let name = u32::from(p.u8() % 8);
            p.calls_in_list += u32::from(p.compiling);
            if p.calls_in_list <= 1 {
                gl.call_list(name);
            }
        }
        38 => {
            let names: Vec<u32> = (0..p.u8() % 8).map(|_| u32::from(p.u8())).collect();
            if p.compiling {
                p.calls_in_list += names.len() as u32;
            }
            if p.calls_in_list <= 1 {
                gl.call_lists(&names);
            }
        }
        39 => {
            let (first, range) = (u32::from(p.u8() % 8), p.count());
            gl.delete_lists(first, range);
        }
        40 => {
            let enabled = p.u8().is_multiple_of(2);
            if let Some(a) = p.typed(gl, ClientArray::from_gl) {
                gl.client_state(a, enabled);
            }
        }
        41 => {
            let which = p.u8() % 3;
            let size = p.count();
            let Some(ty) = p.typed(gl, DataType::from_gl) else { return };
            let (stride, pointer) = (p.count(), p.pointer());
            match which {
                0 => gl.vertex_pointer(size, ty, stride, pointer),
                1 => gl.normal_pointer(ty, stride, pointer),
                _ => gl.color_pointer(size, ty, stride, pointer),
            }
        }
        42 => {
            let Some(mode) = p.typed(gl, Primitive::from_gl) else { return };
            let (first, count) = (p.count(), p.count());
            gl.draw_arrays_from(mode, first, count, mem);
        }
        43 => {
            let Some(mode) = p.typed(gl, Primitive::from_gl) else { return };
            let count = p.count();
            let Some(ty) = p.typed(gl, DataType::from_gl) else { return };
            let indices = p.pointer();
            gl.draw_elements_from(mode, count, ty, indices, mem);
        }
        44 => gl.array_element_from(p.count(), mem),
        45 => {
            let op = p.u8() % 4;
            let Some(target) = p.typed(gl, BufferTarget::from_gl) else { return };
            match op {
                0 => {
                    let names = gl.gen_buffers(i32::from(p.u8() % 4));
                    if let Some(&n) = names.first() {
                        gl.bind_buffer(target, n);
                    }
                }
                1 => gl.bind_buffer(target, u32::from(p.u8() % 8)),
                2 => {
                    let size = p.count();
                    // The data from the input when it is long enough, else NULL (storage only).
                    let with_data = p.u8().is_multiple_of(2);
                    let data = mem.0.get(..size.max(0) as usize).filter(|_| with_data);
                    gl.buffer_data(target, size as isize, data);
                }
                _ => {
                    let offset = p.count();
                    let len = usize::from(p.u8());
                    gl.buffer_sub_data(target, offset as isize, &mem.0[..len.min(mem.0.len())]);
                }
            }
        }
        46 => {
            let (x, y, w, h) = (p.count(), p.count(), p.count(), p.count());
            let Some(format) = p.typed(gl, PixelFormat::from_gl) else { return };
            let Some(ty) = p.typed(gl, DataType::from_gl) else { return };
            let _ = gl.read_pixels(x, y, w, h, format, ty);
        }
        _ => {
            let _ = gl.get(p.raw_enum());
            let _ = gl.get_error();
        }
    }
}
