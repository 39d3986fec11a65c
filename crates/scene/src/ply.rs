//! A PLY (Stanford polygon file format, Turk 1994) reader: ASCII and binary little- and
//! big-endian, vertices with optional normals, colours and texture coordinates, faces of any size
//! (triangulated as OBJ's are), triangle strips, and every other element or property skipped
//! with a warning that names it (docs/obj-mtl.md, "PLY").
//!
//! Our own reader rather than the `ply-rs` crate: ply-rs keeps every property of every element
//! as a map of boxed values (a 1M-triangle scan then costs gigabytes and several times our time,
//! docs/performance.md), reports no byte offsets, and allocates what a header declares before
//! checking it against the file. Here a header is checked first: every element's count times
//! the least number of bytes one instance can take must fit in the rest of the file, so that a
//! few bytes that declare 2³¹ vertices are refused before anything is allocated. Errors name the
//! file and the line (header, ASCII data) or the byte offset (binary data).

use illum_core::normals::polygon_normal;
use illum_core::{Color, Mesh, Vec3};

use crate::error::{Location, SceneError, Warning};
use crate::load::MAX_COORDINATE;
use crate::obj::{NormalSource, ObjOptions, is_degenerate, triangulate};

/// A PLY file's mesh.
#[derive(Clone, Debug)]
pub struct PlyModel {
    /// The triangles, with normals (the file's, or averaged as [`ObjOptions`] says) and colours
    /// where the vertices have `red`, `green` and `blue`.
    pub mesh: Mesh,
}

/// A property's scalar type (PLY's `char` … `double`, or their sized names `int8` … `float64`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(name: &str) -> Option<Scalar> {
        Some(match name {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    fn is_integer(self) -> bool {
        !matches!(self, Scalar::F32 | Scalar::F64)
    }

    /// The largest value of an unsigned integer type, by which colours are normalised.
    fn unit(self) -> f32 {
        match self {
            Scalar::U8 => 255.0,
            Scalar::U16 => 65535.0,
            Scalar::I8 => 127.0,
            Scalar::I16 => 32767.0,
            Scalar::I32 => 2_147_483_647.0,
            Scalar::U32 => 4_294_967_295.0,
            Scalar::F32 | Scalar::F64 => 1.0,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Scalar(Scalar),
    List { count: Scalar, item: Scalar },
}

#[derive(Clone, Debug)]
struct Property {
    name: String,
    kind: Kind,
}

#[derive(Clone, Debug)]
struct Element {
    name: String,
    count: u64,
    properties: Vec<Property>,
    /// The header line of its `element` statement.
    line: u32,
}

impl Element {
    fn property(&self, names: &[&str]) -> Option<usize> {
        names.iter().find_map(|n| self.properties.iter().position(|p| p.name == *n))
    }

    /// The fewest bytes one instance can take: in binary, the fixed sizes and each list's count
    /// (a list may be empty); in ASCII, one character and one separator per value.
    fn min_bytes(&self, encoding: Encoding) -> u64 {
        self.properties
            .iter()
            .map(|p| match (encoding, p.kind) {
                (Encoding::Ascii, _) => 2,
                (_, Kind::Scalar(s)) => s.size() as u64,
                (_, Kind::List { count, .. }) => count.size() as u64,
            })
            .sum()
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Encoding {
    Ascii,
    LittleEndian,
    BigEndian,
}

struct Header {
    encoding: Encoding,
    elements: Vec<Element>,
    /// The byte offset where the data starts, after `end_header`'s line end.
    data_start: usize,
    /// The line number of the first data line (ASCII).
    data_line: u32,
}

/// Reads PLY `bytes` (named `file` in messages) into one mesh. More than `max_triangles`
/// triangles is an error.
///
/// ```
/// use illum_scene::ply::read_ply;
/// use illum_scene::obj::ObjOptions;
/// let text = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n\
///             property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n\
///             0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
/// let model = read_ply(text.as_bytes(), "quad.ply", &ObjOptions::default(), 100, &mut Vec::new()).unwrap();
/// assert_eq!(model.mesh.n_triangles(), 2);
/// let err = read_ply(b"ply\nformat ascii 1.0\nelement vertex 2147483648\nproperty float x\nend_header\n",
///                    "huge.ply", &ObjOptions::default(), 100, &mut Vec::new()).unwrap_err();
/// assert!(err.to_string().starts_with("huge.ply:3: element `vertex` declares 2147483648 instances"), "{err}");
/// ```
///
/// # Errors
/// A [`SceneError`] naming the file and the line (header and ASCII data) or byte offset (binary
/// data) of the first problem.
pub fn read_ply(
    bytes: &[u8],
    file: &str,
    options: &ObjOptions,
    max_triangles: u64,
    warnings: &mut Vec<Warning>,
) -> Result<PlyModel, SceneError> {
    let header = parse_header(bytes, file)?;
    let data = &bytes[header.data_start..];
    let mut reader = match header.encoding {
        Encoding::Ascii => Reader::Ascii(AsciiReader::new(data, file, header.data_line)),
        e => {
            Reader::Binary(BinaryReader { data, pos: 0, base: header.data_start, file, big: e == Encoding::BigEndian })
        }
    };
    let mut raw = Raw { ascii: header.encoding == Encoding::Ascii, ..Raw::default() };
    let mut skipped: Vec<String> = Vec::new();
    for element in &header.elements {
        match element.name.as_str() {
            "vertex" => read_vertices(element, &mut reader, &mut raw, &mut skipped)?,
            "face" | "tristrips" => read_faces(element, &mut reader, &mut raw, max_triangles, &mut skipped)?,
            _ => {
                if element.count > 0 {
                    skipped.push(format!("element `{}` ({} instances)", element.name, element.count));
                }
                for _ in 0..element.count {
                    reader.begin()?;
                    for p in &element.properties {
                        reader.skip(p.kind)?;
                    }
                    reader.end()?;
                }
            }
        }
    }
    if let Reader::Ascii(a) = &mut reader {
        a.expect_end()?;
    }
    if !skipped.is_empty() {
        warnings.push(Warning { at: Location::line(file, 1), message: format!("ignored {}", skipped.join(", ")) });
    }
    Ok(PlyModel { mesh: build(raw, file, options, warnings)? })
}

fn parse_header(bytes: &[u8], file: &str) -> Result<Header, SceneError> {
    let syntax = |line: u32, message: String| SceneError::Syntax { at: Location::line(file, line), message };
    if !bytes.starts_with(b"ply\n") && !bytes.starts_with(b"ply\r\n") {
        return Err(syntax(1, "not a PLY file: it must start with the line `ply`".into()));
    }
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    let mut pos = 0;
    let mut line = 0u32;
    loop {
        line += 1;
        let Some(len) = bytes[pos..].iter().position(|&b| b == b'\n') else {
            return Err(syntax(line, "the header ends before `end_header`".into()));
        };
        let raw = &bytes[pos..pos + len];
        pos += len + 1;
        let Ok(text) = std::str::from_utf8(raw) else {
            return Err(syntax(line, "the header is not text".into()));
        };
        let text = text.strip_suffix('\r').unwrap_or(text);
        let mut words = text.split_whitespace();
        let keyword = words.next().unwrap_or("");
        let rest: Vec<&str> = words.collect();
        match keyword {
            "ply" if line == 1 => {}
            "" | "comment" | "obj_info" => {}
            "format" => {
                let e = match rest.as_slice() {
                    ["ascii", "1.0"] => Encoding::Ascii,
                    ["binary_little_endian", "1.0"] => Encoding::LittleEndian,
                    ["binary_big_endian", "1.0"] => Encoding::BigEndian,
                    _ => {
                        return Err(syntax(
                            line,
                            format!(
                                "unknown format `{}` (expected ascii, binary_little_endian or binary_big_endian, \
                                 version 1.0)",
                                rest.join(" ")
                            ),
                        ));
                    }
                };
                if encoding.replace(e).is_some() {
                    return Err(syntax(line, "a second `format` line".into()));
                }
            }
            "element" => {
                let [name, count] = rest.as_slice() else {
                    return Err(syntax(line, "`element` needs a name and a count".into()));
                };
                let Ok(count) = count.parse::<u64>() else {
                    return Err(syntax(line, format!("bad element count `{count}`")));
                };
                if elements.iter().any(|e| e.name == *name) {
                    return Err(syntax(line, format!("element `{name}` is declared twice")));
                }
                elements.push(Element { name: (*name).to_owned(), count, properties: Vec::new(), line });
            }
            "property" => {
                let Some(element) = elements.last_mut() else {
                    return Err(syntax(line, "`property` before any `element`".into()));
                };
                let ty = |name: &str| {
                    Scalar::parse(name).ok_or_else(|| {
                        syntax(line, format!("unknown property type `{name}` (expected char, uchar, short, ushort, int, uint, float, double or their sized names)"))
                    })
                };
                let (kind, name) = match rest.as_slice() {
                    ["list", count, item, name] => {
                        let count = ty(count)?;
                        if !count.is_integer() {
                            return Err(syntax(line, "a list's count type must be an integer type".into()));
                        }
                        (Kind::List { count, item: ty(item)? }, *name)
                    }
                    [t, name] if *t != "list" => (Kind::Scalar(ty(t)?), *name),
                    _ => {
                        return Err(syntax(
                            line,
                            "`property` needs a type and a name, or `list COUNT_TYPE ITEM_TYPE name`".into(),
                        ));
                    }
                };
                if element.properties.iter().any(|p| p.name == name) {
                    return Err(syntax(line, format!("property `{name}` of `{}` is declared twice", element.name)));
                }
                element.properties.push(Property { name: name.to_owned(), kind });
            }
            "end_header" => break,
            k => return Err(syntax(line, format!("unknown header keyword `{k}`"))),
        }
    }
    let Some(encoding) = encoding else {
        return Err(syntax(2, "the header has no `format` line".into()));
    };
    // Check every declared count against the bytes that follow, before anything is allocated.
    let available = (bytes.len() - pos) as u64;
    let mut needed = 0u64;
    for e in &elements {
        if e.count > 0 && e.properties.is_empty() {
            return Err(syntax(e.line, format!("element `{}` has instances but no properties", e.name)));
        }
        // ASCII: the last value of the file needs no separator after it.
        let least = u128::from(e.count) * u128::from(e.min_bytes(encoding));
        let total = u128::from(needed) + least;
        let slack = u128::from(encoding == Encoding::Ascii);
        if total > u128::from(available) + slack {
            return Err(syntax(
                e.line,
                format!(
                    "element `{}` declares {} instances, which need at least {least} bytes, but the file has only \
                     {available} bytes after its header",
                    e.name, e.count
                ),
            ));
        }
        needed = total as u64;
    }
    Ok(Header { encoding, elements, data_start: pos, data_line: line + 1 })
}

/// What the vertex and face elements hold, as read.
#[derive(Default)]
struct Raw {
    positions: Vec<Vec3>,
    normals: Option<Vec<Vec3>>,
    colors: Option<Vec<Color>>,
    /// Polygons as ranges into `corners`, with the place each was read (a line, or a byte
    /// offset: see [`Reader::pos`]).
    corners: Vec<u32>,
    polygons: Vec<(u32, u32, u64)>,
    /// How to name a place of `polygons`.
    ascii: bool,
    n_triangles: u64,
}

fn read_vertices(
    element: &Element,
    reader: &mut Reader<'_>,
    raw: &mut Raw,
    skipped: &mut Vec<String>,
) -> Result<(), SceneError> {
    if element.count > u64::from(u32::MAX) {
        return Err(SceneError::Invalid {
            at: Location::line(reader.file(), element.line),
            message: format!("{} vertices is over the limit of {} (32-bit indices)", element.count, u32::MAX),
        });
    }
    let scalar = |names: &[&str]| -> Result<Option<usize>, SceneError> {
        match element.property(names) {
            Some(i) if matches!(element.properties[i].kind, Kind::List { .. }) => Err(SceneError::Invalid {
                at: Location::line(reader.file(), element.line),
                message: format!("vertex property `{}` must be a number, not a list", element.properties[i].name),
            }),
            other => Ok(other),
        }
    };
    let axes = |names: [&[&str]; 3], what: &str| -> Result<Option<[usize; 3]>, SceneError> {
        let found = [scalar(names[0])?, scalar(names[1])?, scalar(names[2])?];
        match found {
            [Some(a), Some(b), Some(c)] => Ok(Some([a, b, c])),
            [None, None, None] => Ok(None),
            _ => Err(SceneError::Invalid {
                at: Location::line(reader.file(), element.line),
                message: format!("the vertex has some of {what} but not all three"),
            }),
        }
    };
    let Some(position) = axes([&["x"], &["y"], &["z"]], "x, y, z")? else {
        return Err(SceneError::Invalid {
            at: Location::line(reader.file(), element.line),
            message: "the vertex element has no `x`, `y` and `z`".into(),
        });
    };
    let normal = axes([&["nx"], &["ny"], &["nz"]], "nx, ny, nz")?;
    let color = axes(
        [&["red", "diffuse_red", "r"], &["green", "diffuse_green", "g"], &["blue", "diffuse_blue", "b"]],
        "red, green, blue",
    )?;
    let used: Vec<usize> =
        position.iter().chain(normal.iter().flatten()).chain(color.iter().flatten()).copied().collect();
    let ignored: Vec<String> = (0..element.properties.len())
        .filter(|i| !used.contains(i))
        .map(|i| format!("`{}`", element.properties[i].name))
        .collect();
    if !ignored.is_empty() {
        skipped.push(format!("vertex properties {}", ignored.join(", ")));
    }
    let n = element.count as usize;
    raw.positions = Vec::with_capacity(n);
    raw.normals = normal.map(|_| Vec::with_capacity(n));
    raw.colors = color.map(|_| Vec::with_capacity(n));
    let mut values = vec![0f32; element.properties.len()];
    for v in 0..n {
        reader.begin()?;
        for (i, p) in element.properties.iter().enumerate() {
            match p.kind {
                Kind::Scalar(s) => values[i] = reader.float(s, || format!("property `{}` of vertex {v}", p.name))?,
                Kind::List { .. } => reader.skip(p.kind)?,
            }
        }
        let [x, y, z] = position.map(|i| values[i]);
        let p = Vec3::new(x, y, z);
        if !p.is_finite() || p.abs().max_element() > MAX_COORDINATE {
            return Err(SceneError::Syntax {
                at: reader.here(),
                message: format!("vertex {v} at {p} is not finite or is beyond ±{MAX_COORDINATE:e}"),
            });
        }
        reader.end()?;
        raw.positions.push(p);
        if let (Some(idx), Some(out)) = (normal, &mut raw.normals) {
            let [x, y, z] = idx.map(|i| values[i]);
            out.push(Vec3::new(x, y, z));
        }
        if let (Some(idx), Some(out)) = (color, &mut raw.colors) {
            let c = idx.map(|i| match element.properties[i].kind {
                Kind::Scalar(s) => values[i] / s.unit(),
                Kind::List { .. } => 0.0,
            });
            out.push(Color::new(c[0], c[1], c[2]).clamp01());
        }
    }
    Ok(())
}

fn read_faces(
    element: &Element,
    reader: &mut Reader<'_>,
    raw: &mut Raw,
    max_triangles: u64,
    skipped: &mut Vec<String>,
) -> Result<(), SceneError> {
    let strips = element.name == "tristrips";
    let invalid = |message: String| SceneError::Invalid { at: Location::line(reader.file(), element.line), message };
    let Some(list) = element.property(&["vertex_indices", "vertex_index"]) else {
        return Err(invalid(format!("the {} element has no `vertex_indices` list", element.name)));
    };
    let Kind::List { item, .. } = element.properties[list].kind else {
        return Err(invalid(format!("`{}` must be a list", element.properties[list].name)));
    };
    if !item.is_integer() {
        return Err(invalid(format!("`{}` must be a list of integers", element.properties[list].name)));
    }
    let ignored: Vec<String> = element
        .properties
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != list)
        .map(|(_, p)| format!("`{}`", p.name))
        .collect();
    if !ignored.is_empty() {
        skipped.push(format!("{} properties {}", element.name, ignored.join(", ")));
    }
    let n_vertices = raw.positions.len() as u64;
    // The counts were checked against the file's size: each face takes at least one byte.
    raw.polygons.reserve(element.count as usize);
    let mut strip = Vec::new();
    for f in 0..element.count {
        reader.begin()?;
        for (i, p) in element.properties.iter().enumerate() {
            if i != list {
                reader.skip(p.kind)?;
                continue;
            }
            let Kind::List { count, item } = p.kind else { unreachable!("checked above") };
            let at = reader.pos();
            let len = reader.index(count, || format!("the vertex count of {} {f}", element.name))?;
            let first = raw.corners.len() as u32;
            if strips {
                strip.clear();
            }
            for k in 0..len {
                let at_index = reader.pos();
                let v = reader.index(item, || format!("vertex index {k} of {} {f}", element.name))?;
                if strips && v == -1 {
                    strip.push(u32::MAX);
                    continue;
                }
                if v < 0 || v as u64 >= n_vertices {
                    return Err(SceneError::Syntax {
                        at: reader.locate(at_index),
                        message: format!(
                            "vertex index {v} of {} {f} is out of range: the file has {n_vertices} vertices{}",
                            element.name,
                            if n_vertices == 0 { " (or the faces come before them)" } else { "" }
                        ),
                    });
                }
                if strips {
                    strip.push(v as u32);
                } else {
                    raw.corners.push(v as u32);
                }
            }
            if strips {
                strip_triangles(&strip, raw, at);
            } else {
                if len < 3 {
                    return Err(SceneError::Syntax {
                        at: reader.locate(at),
                        message: format!("{} {f} has {len} vertices; a face needs at least 3", element.name),
                    });
                }
                raw.polygons.push((first, len as u32, at));
                raw.n_triangles += len as u64 - 2;
            }
            if raw.n_triangles > max_triangles {
                return Err(SceneError::Invalid {
                    at: reader.here(),
                    message: format!(
                        "more than {max_triangles} triangles: over the limit of {} a scene may hold",
                        crate::load::MAX_TRIANGLES
                    ),
                });
            }
        }
        reader.end()?;
    }
    Ok(())
}

/// The triangles of one strip (−1 restarts it), every second one flipped so that all keep the
/// strip's first winding, as triangles.
fn strip_triangles(strip: &[u32], raw: &mut Raw, at: u64) {
    for run in strip.split(|&v| v == u32::MAX) {
        for (k, w) in run.windows(3).enumerate() {
            let t = if k % 2 == 0 { [w[0], w[1], w[2]] } else { [w[1], w[0], w[2]] };
            let first = raw.corners.len() as u32;
            raw.corners.extend_from_slice(&t);
            raw.polygons.push((first, 3, at));
            raw.n_triangles += 1;
        }
    }
}

/// The mesh: polygons triangulated as OBJ's (ear clipping, zero-area triangles dropped), normals
/// from the file or averaged as `options` says, with the same rules and the same arithmetic as
/// an OBJ file without `vn` (crates/scene/tests/ply.rs checks the bunny pixel for pixel).
fn build(raw: Raw, file: &str, options: &ObjOptions, warnings: &mut Vec<Warning>) -> Result<Mesh, SceneError> {
    let mut triangles = Vec::with_capacity(raw.n_triangles as usize);
    let mut dropped = 0u64;
    let mut first_dropped = None;
    let mut points = Vec::new();
    for (first, len, at) in &raw.polygons {
        let corners = &raw.corners[*first as usize..(*first + *len) as usize];
        points.clear();
        points.extend(corners.iter().map(|&v| raw.positions[v as usize]));
        let local: Vec<[usize; 3]> = if *len == 3 { vec![[0, 1, 2]] } else { triangulate(&points) };
        for t in local {
            if is_degenerate(t.map(|i| points[i])) {
                dropped += 1;
                first_dropped.get_or_insert(*at);
                continue;
            }
            triangles.push(t.map(|i| corners[i]));
        }
    }
    if dropped > 0 {
        warnings.push(Warning {
            at: match first_dropped {
                Some(at) if raw.ascii => Location::line(file, at as u32),
                Some(at) => Location::byte(file, at),
                None => Location::line(file, 1),
            },
            message: format!("dropped {dropped} zero-area triangle(s) (the first from this face)"),
        });
    }
    if triangles.is_empty() {
        return Err(SceneError::Empty { at: Location::line(file, 1), message: "no faces to draw".into() });
    }
    let n = raw.positions.len();
    let mut mesh = Mesh { positions: raw.positions, normals: Vec::new(), colors: raw.colors, triangles };
    let file_normals = raw.normals.filter(|_| options.normals == NormalSource::File);
    match file_normals {
        Some(normals) => {
            let zero = normals.iter().filter(|v| v.try_normalize().is_none()).count();
            mesh.normals = normals.iter().map(|v| v.try_normalize().unwrap_or(Vec3::ZERO)).collect();
            if zero > 0 {
                // Recomputed where the file's normal says nothing, from the faces around.
                warnings.push(Warning {
                    at: Location::line(file, 1),
                    message: format!(
                        "{zero} vertices have a zero-length normal; their normals were averaged from the faces"
                    ),
                });
                let mut sum = vec![Vec3::ZERO; n];
                for t in &mesh.triangles {
                    let face = polygon_normal(&t.map(|i| mesh.positions[i as usize])).normalize_or_zero();
                    for &v in t {
                        sum[v as usize] += face;
                    }
                }
                for (v, s) in mesh.normals.iter_mut().zip(sum) {
                    if *v == Vec3::ZERO {
                        *v = s.try_normalize().unwrap_or(Vec3::Z);
                    }
                }
            }
        }
        None => {
            match options.normals {
                NormalSource::Flat => flatten(&mut mesh),
                NormalSource::Smooth => {
                    mesh.weld();
                    mesh.compute_vertex_normals(None);
                }
                NormalSource::File => {
                    // As OBJ faces before any `s` statement: welded by position, then averaged
                    // within the crease angle.
                    mesh.weld();
                    mesh.compute_vertex_normals(options.crease_angle);
                }
            }
        }
    }
    Ok(mesh)
}

/// Gives every corner its own vertex with its triangle's normal (`smooth = false`).
fn flatten(mesh: &mut Mesh) {
    let mut flat = Mesh { colors: mesh.colors.as_ref().map(|_| Vec::new()), ..Mesh::default() };
    for (t, tri) in mesh.triangles.iter().enumerate() {
        let n = mesh.face_normal(t);
        let base = flat.positions.len() as u32;
        for &v in tri {
            flat.positions.push(mesh.positions[v as usize]);
            flat.normals.push(n);
            if let (Some(out), Some(c)) = (&mut flat.colors, &mesh.colors) {
                out.push(c[v as usize]);
            }
        }
        flat.triangles.push([base, base + 1, base + 2]);
    }
    *mesh = flat;
}

/// The data after the header, read value by value.
enum Reader<'a> {
    Ascii(AsciiReader<'a>),
    Binary(BinaryReader<'a>),
}

impl Reader<'_> {
    fn file(&self) -> &str {
        match self {
            Reader::Ascii(a) => a.file,
            Reader::Binary(b) => b.file,
        }
    }

    /// Where the next value is, as a number: a line (ASCII) or a byte offset (binary).
    fn pos(&self) -> u64 {
        match self {
            Reader::Ascii(a) => u64::from(a.line),
            Reader::Binary(b) => (b.base + b.pos) as u64,
        }
    }

    /// The place [`Reader::pos`] gave.
    fn locate(&self, pos: u64) -> Location {
        match self {
            Reader::Ascii(a) => Location::line(a.file, pos as u32),
            Reader::Binary(b) => Location::byte(b.file, pos),
        }
    }

    /// Where the next value is.
    fn here(&self) -> Location {
        match self {
            Reader::Ascii(a) => Location::line(a.file, a.line),
            Reader::Binary(b) => Location::byte(b.file, (b.base + b.pos) as u64),
        }
    }

    /// Starts an element instance (ASCII: its own line).
    fn begin(&mut self) -> Result<(), SceneError> {
        match self {
            Reader::Ascii(a) => a.next_line(),
            Reader::Binary(_) => Ok(()),
        }
    }

    /// Ends an element instance (ASCII: nothing may be left on its line).
    fn end(&mut self) -> Result<(), SceneError> {
        match self {
            Reader::Ascii(a) => a.end_line(),
            Reader::Binary(_) => Ok(()),
        }
    }

    fn float(&mut self, ty: Scalar, what: impl Fn() -> String) -> Result<f32, SceneError> {
        match self {
            Reader::Ascii(a) => a.float(ty, what),
            Reader::Binary(b) => b.float(ty, what),
        }
    }

    /// An integer value (a list's count or a vertex index).
    fn index(&mut self, ty: Scalar, what: impl Fn() -> String) -> Result<i64, SceneError> {
        match self {
            Reader::Ascii(a) => a.integer(ty, what),
            Reader::Binary(b) => b.integer(ty, what),
        }
    }

    fn skip(&mut self, kind: Kind) -> Result<(), SceneError> {
        match kind {
            Kind::Scalar(s) => self.skip_scalar(s),
            Kind::List { count, item } => {
                let n = self.index(count, || "a list's count".into())?;
                if n < 0 {
                    return Err(SceneError::Syntax { at: self.here(), message: format!("negative list count {n}") });
                }
                if let Reader::Binary(b) = self {
                    // Skipped whole, once its length is checked against the file.
                    let len = (n as u64).saturating_mul(item.size() as u64);
                    return b.advance(len, "a list's items");
                }
                for _ in 0..n {
                    self.skip_scalar(item)?;
                }
                Ok(())
            }
        }
    }

    fn skip_scalar(&mut self, ty: Scalar) -> Result<(), SceneError> {
        match self {
            Reader::Ascii(a) => a.token(&|| "a value".into()).map(|_| ()),
            Reader::Binary(b) => b.advance(ty.size() as u64, "a value"),
        }
    }
}

struct BinaryReader<'a> {
    data: &'a [u8],
    pos: usize,
    /// The data's offset in the file, for messages.
    base: usize,
    file: &'a str,
    big: bool,
}

impl BinaryReader<'_> {
    fn truncated(&self, what: &str) -> SceneError {
        SceneError::Syntax {
            at: Location::byte(self.file, (self.base + self.pos) as u64),
            message: format!("the file ends inside {what} (truncated?)"),
        }
    }

    fn advance(&mut self, n: u64, what: &str) -> Result<(), SceneError> {
        if n > (self.data.len() - self.pos) as u64 {
            return Err(self.truncated(what));
        }
        self.pos += n as usize;
        Ok(())
    }

    fn bytes<const N: usize>(&mut self, what: &impl Fn() -> String) -> Result<[u8; N], SceneError> {
        let Some(b) = self.data.get(self.pos..self.pos + N) else { return Err(self.truncated(&what())) };
        let mut out = [0; N];
        out.copy_from_slice(b);
        if self.big {
            out.reverse();
        }
        self.pos += N;
        Ok(out)
    }

    /// The value as f64: exact for every PLY type but `double`.
    fn value(&mut self, ty: Scalar, what: &impl Fn() -> String) -> Result<f64, SceneError> {
        Ok(match ty {
            Scalar::I8 => f64::from(i8::from_le_bytes(self.bytes(what)?)),
            Scalar::U8 => f64::from(u8::from_le_bytes(self.bytes(what)?)),
            Scalar::I16 => f64::from(i16::from_le_bytes(self.bytes(what)?)),
            Scalar::U16 => f64::from(u16::from_le_bytes(self.bytes(what)?)),
            Scalar::I32 => f64::from(i32::from_le_bytes(self.bytes(what)?)),
            Scalar::U32 => f64::from(u32::from_le_bytes(self.bytes(what)?)),
            Scalar::F32 => f64::from(f32::from_le_bytes(self.bytes(what)?)),
            Scalar::F64 => f64::from_le_bytes(self.bytes(what)?),
        })
    }

    fn float(&mut self, ty: Scalar, what: impl Fn() -> String) -> Result<f32, SceneError> {
        if ty == Scalar::F32 {
            return Ok(f32::from_le_bytes(self.bytes(&what)?));
        }
        Ok(self.value(ty, &what)? as f32)
    }

    fn integer(&mut self, ty: Scalar, what: impl Fn() -> String) -> Result<i64, SceneError> {
        let at = self.base + self.pos;
        let v = self.value(ty, &what)?;
        if !ty.is_integer() && v.fract() != 0.0 || !v.is_finite() || v.abs() > 4e9 {
            return Err(SceneError::Syntax {
                at: Location::byte(self.file, at as u64),
                message: format!("{} must be an integer, got {v}", what()),
            });
        }
        Ok(v as i64)
    }
}

struct AsciiReader<'a> {
    rest: &'a [u8],
    /// The tokens of the current line.
    tokens: std::str::SplitAsciiWhitespace<'a>,
    file: &'a str,
    /// The current line's number.
    line: u32,
    /// The number of the next line to read.
    next: u32,
}

impl<'a> AsciiReader<'a> {
    fn new(data: &'a [u8], file: &'a str, first_line: u32) -> AsciiReader<'a> {
        AsciiReader { rest: data, tokens: "".split_ascii_whitespace(), file, line: first_line, next: first_line }
    }

    fn syntax(&self, message: String) -> SceneError {
        SceneError::Syntax { at: Location::line(self.file, self.line), message }
    }

    /// Moves to the next line that is not blank.
    fn next_line(&mut self) -> Result<(), SceneError> {
        loop {
            if self.rest.is_empty() {
                self.line = self.next;
                return Err(self.syntax("the file ends before all declared elements are read (truncated?)".into()));
            }
            let len = self.rest.iter().position(|&b| b == b'\n').unwrap_or(self.rest.len());
            let (line, rest) = self.rest.split_at(len);
            self.rest = rest.get(1..).unwrap_or(&[]);
            self.line = self.next;
            self.next += 1;
            let Ok(text) = std::str::from_utf8(line) else {
                return Err(self.syntax("not ASCII text".into()));
            };
            self.tokens = text.split_ascii_whitespace();
            if self.tokens.clone().next().is_some() {
                return Ok(());
            }
        }
    }

    fn end_line(&mut self) -> Result<(), SceneError> {
        match self.tokens.next() {
            None => Ok(()),
            Some(t) => Err(self.syntax(format!("unexpected `{t}` after the element's last property"))),
        }
    }

    /// After the last element: only blank lines may follow.
    fn expect_end(&mut self) -> Result<(), SceneError> {
        match self.next_line() {
            Err(_) => Ok(()),
            Ok(()) => Err(self.syntax("data after the last declared element".into())),
        }
    }

    fn token(&mut self, what: &impl Fn() -> String) -> Result<&'a str, SceneError> {
        self.tokens.next().ok_or_else(|| self.syntax(format!("the line ends before {}", what())))
    }

    fn float(&mut self, ty: Scalar, what: impl Fn() -> String) -> Result<f32, SceneError> {
        let t = self.token(&what)?;
        // Parsed straight to f32 where the file says float, as OBJ's numbers are, so that the
        // same text gives the same bits in both formats.
        let v = match ty {
            Scalar::F32 => t.parse::<f32>().ok(),
            Scalar::F64 => t.parse::<f64>().ok().map(|v| v as f32),
            _ => t.parse::<i64>().ok().map(|v| v as f32),
        };
        match v {
            Some(v) if v.is_finite() => Ok(v),
            _ => Err(self.syntax(format!("bad number `{t}` for {}", what()))),
        }
    }

    fn integer(&mut self, _ty: Scalar, what: impl Fn() -> String) -> Result<i64, SceneError> {
        let t = self.token(&what)?;
        match t.parse::<i64>() {
            Ok(v) if v.abs() <= 4_000_000_000 => Ok(v),
            _ => Err(self.syntax(format!("bad integer `{t}` for {}", what()))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(bytes: &[u8]) -> Result<(Mesh, Vec<Warning>), SceneError> {
        let mut warnings = Vec::new();
        let m = read_ply(bytes, "t.ply", &ObjOptions::default(), 1000, &mut warnings)?;
        Ok((m.mesh, warnings))
    }

    const HEAD: &str =
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n";

    /// A binary PLY of a unit quad with the given endianness.
    fn binary_quad(big: bool) -> Vec<u8> {
        let format = if big { "binary_big_endian" } else { "binary_little_endian" };
        let mut out = format!(
            "ply\nformat {format} 1.0\ncomment made by hand\nelement vertex 4\nproperty float x\nproperty float y\n\
             property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nproperty float confidence\n\
             element face 1\nproperty list uchar int vertex_indices\nend_header\n"
        )
        .into_bytes();
        let f = |x: f32| if big { x.to_be_bytes() } else { x.to_le_bytes() };
        let i = |x: i32| if big { x.to_be_bytes() } else { x.to_le_bytes() };
        for (x, y) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
            out.extend(f(x));
            out.extend(f(y));
            out.extend(f(0.0));
            out.extend([255, 0, 51]);
            out.extend(f(0.5));
        }
        out.push(4);
        for v in 0..4 {
            out.extend(i(v));
        }
        out
    }

    #[test]
    fn ascii_binary_little_and_big_endian_give_the_same_mesh() {
        let ascii = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n\
                     property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float confidence\n\
                     element face 1\nproperty list uchar int vertex_indices\nend_header\n\
                     0 0 0 255 0 51 0.5\n1 0 0 255 0 51 0.5\n1 1 0 255 0 51 0.5\n0 1 0 255 0 51 0.5\n4 0 1 2 3\n";
        let (a, w) = read(ascii.as_bytes()).unwrap();
        assert_eq!(a.n_triangles(), 2);
        assert_eq!(a.colors.as_ref().unwrap()[0], Color::new(1.0, 0.0, 0.2));
        assert!(a.normals.iter().all(|n| *n == Vec3::Z), "{:?}", a.normals);
        assert_eq!(w.len(), 1);
        assert_eq!(w[0].to_string(), "t.ply:1: ignored vertex properties `confidence`");
        for big in [false, true] {
            let (b, _) = read(&binary_quad(big)).unwrap();
            assert_eq!(a, b, "big endian: {big}");
        }
    }

    #[test]
    fn file_normals_are_kept_and_unknown_elements_skipped() {
        let text = format!(
            "{}property float nx\nproperty float ny\nproperty float nz\nelement face 2\n\
             property list uchar uint vertex_index\nproperty uchar flags\nelement edge 1\nproperty int vertex1\n\
             property int vertex2\nend_header\n0 0 0 0 0 2\n1 0 0 0 0 1\n1 1 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2 7\n\
             3 0 2 3 7\n0 1\n",
            HEAD
        );
        let (m, w) = read(text.as_bytes()).unwrap();
        assert_eq!(m.n_triangles(), 2);
        assert!(m.normals.iter().all(|n| *n == Vec3::Z));
        let w: Vec<String> = w.iter().map(ToString::to_string).collect();
        assert_eq!(w, ["t.ply:1: ignored face properties `flags`, element `edge` (1 instances)"]);
    }

    #[test]
    fn triangle_strips_keep_one_winding() {
        let text = format!(
            "{HEAD}element tristrips 1\nproperty list int int vertex_indices\nend_header\n\
             0 0 0\n1 0 0\n0 1 0\n1 1 0\n5 0 1 2 3 -1\n"
        );
        let (m, _) = read(text.as_bytes()).unwrap();
        assert_eq!(m.n_triangles(), 2);
        for t in 0..2 {
            assert!(m.face_normal(t).abs_diff_eq(Vec3::Z, 1e-6), "{t}");
        }
    }

    #[test]
    fn bad_files_name_the_line_or_byte() {
        let cases: [(String, &str); 10] = [
            ("plx\n".into(), "t.ply:1: not a PLY file"),
            ("ply\nformat ascii 2.0\nend_header\n".into(), "t.ply:2: unknown format `ascii 2.0`"),
            ("ply\nformat ascii 1.0\nelement vertex 1\n".into(), "t.ply:4: the header ends before `end_header`"),
            (
                "ply\nformat ascii 1.0\nproperty float x\nend_header\n".into(),
                "t.ply:3: `property` before any `element`",
            ),
            (
                "ply\nformat ascii 1.0\nelement v 1\nproperty half x\nend_header\n".into(),
                "t.ply:4: unknown property type `half`",
            ),
            (
                format!(
                    "{HEAD}element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 9\n"
                ),
                "t.ply:14: vertex index 9 of face 0 is out of range: the file has 4 vertices",
            ),
            (
                format!(
                    "{HEAD}element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n2 0 1\n"
                ),
                "t.ply:14: face 0 has 2 vertices",
            ),
            (
                format!("{HEAD}end_header\n0 0 0\n1.0 0.0\n0 1 0\n0 0 1\n"),
                "t.ply:9: the line ends before property `z` of vertex 1",
            ),
            (
                format!("{HEAD}end_header\n0 0 0\n1 0 x\n0 1 0\n0 0 1\n"),
                "t.ply:9: bad number `x` for property `z` of vertex 1",
            ),
            (format!("{HEAD}end_header\n0 0 0\n1 0 0 7\n0 1 0\n0 0 1\n"), "t.ply:9: unexpected `7`"),
        ];
        for (text, want) in cases {
            let err = read(text.as_bytes()).unwrap_err().to_string();
            assert!(err.starts_with(want), "{err:?} should start with {want:?}");
        }
        // Binary: the byte offset of the first missing value.
        let quad = binary_quad(false);
        let err = read(&quad[..quad.len() - 3]).unwrap_err().to_string();
        assert!(
            err.starts_with(&format!("t.ply, byte {}: the file ends inside vertex index 3", quad.len() - 4)),
            "{err}"
        );
    }

    #[test]
    fn a_header_that_declares_more_than_the_file_holds_is_refused_before_allocating() {
        // 2³¹ vertices of 12 bytes: 24 GiB declared by a 100-byte file.
        let huge = "ply\nformat binary_little_endian 1.0\nelement vertex 2147483648\nproperty float x\n\
                    property float y\nproperty float z\nend_header\n";
        let err = read(huge.as_bytes()).unwrap_err().to_string();
        assert_eq!(
            err,
            "t.ply:3: element `vertex` declares 2147483648 instances, which need at least 25769803776 bytes, but \
             the file has only 0 bytes after its header"
        );
        // Faces: each needs at least its count byte.
        let faces = "ply\nformat binary_big_endian 1.0\nelement face 4000000000\nproperty list uchar int vertex_indices\nend_header\n\0\0";
        assert!(
            read(faces.as_bytes()).unwrap_err().to_string().starts_with("t.ply:3: element `face` declares 4000000000")
        );
        // A count that does not fit in u64 at all.
        let bad = "ply\nformat ascii 1.0\nelement vertex 99999999999999999999\nend_header\n";
        assert!(read(bad.as_bytes()).unwrap_err().to_string().starts_with("t.ply:3: bad element count"));
    }

    #[test]
    fn the_triangle_limit_is_an_error_at_the_face() {
        let mut text = format!(
            "{HEAD}element face 1001\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
        );
        for _ in 0..1001 {
            text.push_str("3 0 1 2\n");
        }
        let err = read(text.as_bytes()).unwrap_err().to_string();
        assert!(err.starts_with("t.ply:1014: more than 1000 triangles"), "{err}");
    }
}
