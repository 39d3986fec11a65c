//! Vertex arrays and buffer objects (GL 2.1 §2.8, §2.9): where glDrawArrays and glDrawElements
//! read positions, normals and colours from, and how components of each type become floats.
//!
//! An array's `pointer` is an offset into the buffer object bound when the pointer was set, or,
//! with no buffer bound, an address in the application's memory. The safe Rust API reads only
//! buffer objects; the C ABI passes a [`ClientMemory`] that reads application memory.

use std::collections::HashMap;

use crate::enums::DataType;
use crate::error::{GlError, GlResult};

/// Read access to the application's memory for client-side arrays and indices.
pub trait ClientMemory {
    /// The `len` bytes at `address`, or `None` if they cannot be read.
    fn bytes(&self, address: usize, len: usize) -> Option<&[u8]>;
}

/// No client memory: client-side arrays cannot be used (the safe Rust API's default, which
/// reads vertex data from buffer objects only).
#[derive(Clone, Copy, Debug, Default)]
pub struct NoClientMemory;

impl ClientMemory for NoClientMemory {
    fn bytes(&self, _address: usize, _len: usize) -> Option<&[u8]> {
        None
    }
}

/// One vertex array's description (gl*Pointer) and whether it is enabled (glEnableClientState).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct ArraySpec {
    pub(crate) enabled: bool,
    pub(crate) size: usize,
    pub(crate) ty: DataType,
    /// Bytes between consecutive elements as given (0 = tightly packed).
    pub(crate) stride: usize,
    /// Offset into `buffer`, or an address when `buffer` is 0.
    pub(crate) pointer: usize,
    pub(crate) buffer: u32,
}

impl ArraySpec {
    pub(crate) fn new(size: usize) -> ArraySpec {
        ArraySpec { enabled: false, size, ty: DataType::Float, stride: 0, pointer: 0, buffer: 0 }
    }

    fn element_bytes(&self) -> usize {
        self.size * self.ty.size()
    }

    fn effective_stride(&self) -> usize {
        if self.stride == 0 { self.element_bytes() } else { self.stride }
    }

    /// The bytes of elements `first .. first + count`, checked to be there.
    ///
    /// # Errors
    /// GL_INVALID_OPERATION when the data lie outside the bound buffer object or in client
    /// memory that cannot be read.
    pub(crate) fn view<'a>(
        &self,
        first: usize,
        count: usize,
        normalized: bool,
        buffers: &'a Buffers,
        mem: &'a dyn ClientMemory,
    ) -> GlResult<View<'a>> {
        let stride = self.effective_stride();
        let view = |bytes| View { bytes, stride, size: self.size, ty: self.ty, normalized };
        if count == 0 {
            return Ok(view(&[]));
        }
        let bad = GlError::InvalidOperation;
        let start = first.checked_mul(stride).ok_or(bad)?;
        let len = (count - 1).checked_mul(stride).and_then(|v| v.checked_add(self.element_bytes())).ok_or(bad)?;
        let bytes = if self.buffer != 0 {
            let data = buffers.data(self.buffer).ok_or(bad)?;
            let from = self.pointer.checked_add(start).ok_or(bad)?;
            data.get(from..from.checked_add(len).ok_or(bad)?).ok_or(bad)?
        } else {
            let address = self.pointer.checked_add(start).ok_or(bad)?;
            mem.bytes(address, len).ok_or(bad)?
        };
        Ok(view(bytes))
    }

    /// Elements `first .. first + count` as up to four floats each (see [`View::get`]).
    ///
    /// # Errors
    /// As [`ArraySpec::view`].
    pub(crate) fn gather(
        &self,
        first: usize,
        count: usize,
        normalized: bool,
        buffers: &Buffers,
        mem: &dyn ClientMemory,
    ) -> GlResult<Vec<[f32; 4]>> {
        let view = self.view(first, count, normalized, buffers, mem)?;
        Ok((0..count).map(|i| view.get(i)).collect())
    }
}

/// Checked bytes of consecutive array elements, read one element at a time.
#[derive(Clone, Copy, Debug)]
pub(crate) struct View<'a> {
    bytes: &'a [u8],
    stride: usize,
    size: usize,
    ty: DataType,
    normalized: bool,
}

impl View<'_> {
    /// Elements `range` as three floats each, where the view holds GL_FLOAT triples (the
    /// common case: one bounds check for the whole range).
    fn float3(&self, range: std::ops::Range<usize>) -> Option<impl Iterator<Item = [f32; 3]> + '_> {
        if self.ty != DataType::Float || self.size != 3 || range.is_empty() {
            return None;
        }
        let bytes = self.bytes.get(range.start * self.stride..(range.end - 1) * self.stride + 12)?;
        let f = |e: &[u8], c: usize| f32::from_ne_bytes([e[4 * c], e[4 * c + 1], e[4 * c + 2], e[4 * c + 3]]);
        Some((0..range.len()).map(move |k| {
            let e = &bytes[k * self.stride..k * self.stride + 12];
            [f(e, 0), f(e, 1), f(e, 2)]
        }))
    }

    /// Element `i` (counted from the view's first) as up to four floats, missing components 0,
    /// converted as GL does: integer colours and normals normalised (GL 2.1 Table 2.9), integer
    /// positions as they are.
    #[inline]
    pub(crate) fn get(&self, i: usize) -> [f32; 4] {
        let at = i * self.stride;
        let f = |e: &[u8], c: usize| f32::from_ne_bytes([e[4 * c], e[4 * c + 1], e[4 * c + 2], e[4 * c + 3]]);
        match (self.ty, self.size) {
            // The common cases, with one bounds check per element.
            (DataType::Float, 3) => {
                let e = &self.bytes[at..at + 12];
                [f(e, 0), f(e, 1), f(e, 2), 0.0]
            }
            (DataType::Float, 4) => {
                let e = &self.bytes[at..at + 16];
                [f(e, 0), f(e, 1), f(e, 2), f(e, 3)]
            }
            _ => {
                let size = self.ty.size();
                let e = &self.bytes[at..at + self.size * size];
                let mut v = [0.0f32; 4];
                for (c, slot) in v.iter_mut().enumerate().take(self.size) {
                    *slot = decode(self.ty, &e[c * size..(c + 1) * size], self.normalized);
                }
                v
            }
        }
    }
}

/// One component of type `ty` from its native-endian bytes.
fn decode(ty: DataType, b: &[u8], normalized: bool) -> f32 {
    let arr = |n: usize| -> [u8; 8] {
        let mut a = [0u8; 8];
        a[..n].copy_from_slice(&b[..n]);
        a
    };
    match ty {
        DataType::Float => f32::from_ne_bytes([b[0], b[1], b[2], b[3]]),
        DataType::Double => f64::from_ne_bytes(arr(8)) as f32,
        DataType::UnsignedByte => norm_unsigned(f64::from(b[0]), 8, normalized),
        DataType::Byte => norm_signed(f64::from(b[0] as i8), 8, normalized),
        DataType::UnsignedShort => norm_unsigned(f64::from(u16::from_ne_bytes([b[0], b[1]])), 16, normalized),
        DataType::Short => norm_signed(f64::from(i16::from_ne_bytes([b[0], b[1]])), 16, normalized),
        DataType::UnsignedInt => norm_unsigned(f64::from(u32::from_ne_bytes([b[0], b[1], b[2], b[3]])), 32, normalized),
        DataType::Int => norm_signed(f64::from(i32::from_ne_bytes([b[0], b[1], b[2], b[3]])), 32, normalized),
    }
}

/// c / (2^b − 1) (GL 2.1 Table 2.9), or c itself.
pub(crate) fn norm_unsigned(c: f64, bits: u32, normalized: bool) -> f32 {
    if normalized { (c / (2f64.powi(bits as i32) - 1.0)) as f32 } else { c as f32 }
}

/// (2c + 1) / (2^b − 1) (GL 2.1 Table 2.9), or c itself.
pub(crate) fn norm_signed(c: f64, bits: u32, normalized: bool) -> f32 {
    if normalized { ((2.0 * c + 1.0) / (2f64.powi(bits as i32) - 1.0)) as f32 } else { c as f32 }
}

/// Array elements as a draw's vertex source: positions from the vertex array, normals and
/// colours from theirs or the current values, one element per index (or `first ..` in order).
pub(crate) struct ArraysSource<'a> {
    pub(crate) positions: View<'a>,
    pub(crate) position_size: usize,
    pub(crate) normals: Option<View<'a>>,
    pub(crate) colors: Option<View<'a>>,
    pub(crate) color_size: usize,
    /// Element indices relative to the views' first element; `None`: all `count`, in order.
    pub(crate) indices: Option<&'a [u32]>,
    pub(crate) count: usize,
    pub(crate) normal: illum_core::Vec3,
    pub(crate) color: [f32; 4],
    /// The secondary colour and fog coordinate arrays (GL 1.4), where enabled.
    pub(crate) secondaries: Option<View<'a>>,
    pub(crate) fog_coords: Option<View<'a>>,
    /// The current secondary colour and fog coordinate, for vertices without those arrays.
    pub(crate) secondary: [f32; 3],
    pub(crate) fog: f32,
}

impl crate::render::VertexSource for ArraysSource<'_> {
    fn len(&self) -> usize {
        self.indices.map_or(self.count, <[u32]>::len)
    }

    fn chunk<'s>(
        &'s self,
        range: std::ops::Range<usize>,
        scratch: &'s mut Vec<crate::render::VertexIn>,
    ) -> &'s [crate::render::VertexIn] {
        scratch.clear();
        scratch.reserve(range.len());
        let plain = self.secondaries.is_none() && self.fog_coords.is_none();
        if self.indices.is_none() && self.colors.is_none() && self.position_size == 3 && plain {
            // The common case: float positions and normals, no colours, no indices.
            let positions = self.positions.float3(range.clone());
            let normals = self.normals.as_ref().map(|v| v.float3(range.clone()));
            if let (Some(positions), Some(Some(normals))) = (positions, normals) {
                scratch.extend(positions.zip(normals).map(|(q, n)| crate::render::VertexIn {
                    obj: illum_core::Vec4::new(q[0], q[1], q[2], 1.0),
                    normal: illum_core::Vec3::from_array(n),
                    color: self.color,
                    material: 0,
                    secondary: self.secondary,
                    fog: self.fog,
                }));
                return scratch;
            }
        }
        for k in range {
            let e = self.indices.map_or(k, |ix| ix[k] as usize);
            let q = self.positions.get(e);
            let s = self.position_size;
            let obj =
                illum_core::Vec4::new(q[0], q[1], if s >= 3 { q[2] } else { 0.0 }, if s == 4 { q[3] } else { 1.0 });
            let normal = self.normals.map_or(self.normal, |v| {
                let n = v.get(e);
                illum_core::Vec3::new(n[0], n[1], n[2])
            });
            let color = self.colors.map_or(self.color, |v| {
                let c = v.get(e);
                [c[0], c[1], c[2], if self.color_size == 4 { c[3] } else { 1.0 }]
            });
            let secondary = self.secondaries.map_or(self.secondary, |v| {
                let c = v.get(e);
                [c[0], c[1], c[2]]
            });
            let fog = self.fog_coords.map_or(self.fog, |v| v.get(e)[0]);
            scratch.push(crate::render::VertexIn { obj, normal, color, material: 0, secondary, fog });
        }
        scratch
    }
}

/// Buffer objects by name (glGenBuffers, glBufferData).
#[derive(Clone, Debug, Default)]
pub(crate) struct Buffers {
    data: HashMap<u32, Vec<u8>>,
    next: u32,
}

impl Buffers {
    pub(crate) fn generate(&mut self) -> u32 {
        loop {
            self.next = self.next.wrapping_add(1).max(1);
            if !self.data.contains_key(&self.next) {
                self.data.insert(self.next, Vec::new());
                return self.next;
            }
        }
    }

    /// Makes `name` exist (glBindBuffer creates a buffer object on first bind).
    pub(crate) fn touch(&mut self, name: u32) {
        self.data.entry(name).or_default();
    }

    pub(crate) fn exists(&self, name: u32) -> bool {
        self.data.contains_key(&name)
    }

    pub(crate) fn data(&self, name: u32) -> Option<&[u8]> {
        self.data.get(&name).map(Vec::as_slice)
    }

    pub(crate) fn data_mut(&mut self, name: u32) -> Option<&mut Vec<u8>> {
        self.data.get_mut(&name)
    }

    pub(crate) fn delete(&mut self, name: u32) {
        self.data.remove(&name);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Slice<'a>(usize, &'a [u8]);

    impl ClientMemory for Slice<'_> {
        fn bytes(&self, address: usize, len: usize) -> Option<&[u8]> {
            self.1.get(address.checked_sub(self.0)?..address - self.0 + len)
        }
    }

    #[test]
    fn integer_components_normalise_by_table_2_9() {
        assert_eq!(norm_unsigned(255.0, 8, true), 1.0);
        assert_eq!(norm_signed(-128.0, 8, true), -1.0);
        assert_eq!(norm_signed(127.0, 8, true), 1.0);
        assert_eq!(norm_signed(3.0, 16, false), 3.0);
    }

    #[test]
    fn strided_floats_and_bytes_from_client_memory_and_buffers() {
        // Two elements of 3 floats with a stride of 16 bytes.
        let mut raw = Vec::new();
        for v in [1.0f32, 2.0, 3.0, 9.0, 4.0, 5.0, 6.0, 9.0] {
            raw.extend_from_slice(&v.to_ne_bytes());
        }
        let spec = ArraySpec { enabled: true, size: 3, ty: DataType::Float, stride: 16, pointer: 1000, buffer: 0 };
        let got = spec.gather(0, 2, false, &Buffers::default(), &Slice(1000, &raw)).expect("readable");
        assert_eq!(got, [[1.0, 2.0, 3.0, 0.0], [4.0, 5.0, 6.0, 0.0]]);
        assert_eq!(spec.gather(0, 2, false, &Buffers::default(), &NoClientMemory), Err(GlError::InvalidOperation));
        let mut buffers = Buffers::default();
        let name = buffers.generate();
        *buffers.data_mut(name).expect("generated") = vec![0, 255, 51, 0];
        let spec =
            ArraySpec { enabled: true, size: 4, ty: DataType::UnsignedByte, stride: 0, pointer: 0, buffer: name };
        let got = spec.gather(0, 1, true, &buffers, &NoClientMemory).expect("in the buffer");
        assert_eq!(got, [[0.0, 1.0, 0.2, 0.0]]);
        assert_eq!(spec.gather(0, 2, true, &buffers, &NoClientMemory), Err(GlError::InvalidOperation));
    }
}
