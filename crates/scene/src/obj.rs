//! A Wavefront OBJ reader: vertices, faces (n-gons by ear clipping), objects, groups, materials
//! and smoothing groups, with every error naming its file and line (docs/obj-mtl.md).
//!
//! Our own parser rather than the `tobj` crate: tobj reports no line numbers, and it
//! triangulates n-gons as fans, which is wrong for concave polygons.

use std::borrow::Cow;
use std::collections::HashMap;
use std::path::Path;

use illum_core::normals::polygon_normal;
use illum_core::{Color, Mesh, Vec3};
use illum_lighting::Material;

pub use crate::triangulate::triangulate;

use crate::error::{Location, SceneError, Warning};
use crate::load::{FileSource, MAX_COORDINATE, MAX_TRIANGLES, decode_text, read_referenced};
use crate::{NamedMaterial, mtl};

/// Where vertex normals come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NormalSource {
    /// As the file says: its `vn` normals where every corner of a face has one, else averaged
    /// over the face's smoothing group (`s`), or the face normal for `s off`.
    File,
    /// Face normals everywhere (the file's normals and smoothing groups are ignored).
    Flat,
    /// Normals averaged over the whole mesh (the file's normals and smoothing groups are ignored).
    Smooth,
}

/// How an OBJ file becomes meshes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObjOptions {
    /// Where vertex normals come from.
    pub normals: NormalSource,
    /// For normals the file leaves to the loader (faces before any `s` statement, and every face
    /// with [`NormalSource::Smooth`]): a face takes part in a corner's average only if its normal
    /// is within this angle (radians) of the corner's face; `None` averages all of them. Faces in
    /// a numbered smoothing group (`s 1`) are always averaged over the whole group, as the file
    /// asks.
    pub crease_angle: Option<f32>,
}

impl Default for ObjOptions {
    /// The file's normals, averaging within a 60° crease angle where the file says nothing, so
    /// that a box listed without normals or smoothing groups (the Cornell box) keeps its edges
    /// while a scanned surface (the bunny) is smooth.
    fn default() -> ObjOptions {
        ObjOptions { normals: NormalSource::File, crease_angle: Some(60f32.to_radians()) }
    }
}

/// An OBJ file's meshes and the materials they use.
#[derive(Clone, Debug)]
pub struct ObjModel {
    /// One part per object, group and material, in order of first appearance. Parts without
    /// faces are left out.
    pub parts: Vec<ObjPart>,
    /// The materials the parts use, in order of first use (`default` for faces with no
    /// material or an undefined one).
    pub materials: Vec<NamedMaterial>,
}

/// The faces of one object, group and material.
#[derive(Clone, Debug)]
pub struct ObjPart {
    /// `object/group`, with ` [material]` where that object and group use several materials.
    pub name: String,
    /// The triangles, with normals (and colours where the file has `v x y z r g b`).
    pub mesh: Mesh,
    /// Index into [`ObjModel::materials`].
    pub material: usize,
}

/// The name of the material for faces with no `usemtl`, or one no MTL file defines.
pub const DEFAULT_MATERIAL: &str = "default";

/// Reads OBJ `text` (named `file` in messages); `mtllib` files are read from `files` relative to
/// `base_dir` (none: not read, with a warning). More than `max_triangles` triangles is an error.
///
/// # Errors
/// A [`SceneError`] naming the file and line of the first malformed statement.
pub fn read_obj(
    text: &str,
    file: &str,
    base_dir: Option<&Path>,
    files: &dyn FileSource,
    options: &ObjOptions,
    max_triangles: u64,
    warnings: &mut Vec<Warning>,
) -> Result<ObjModel, SceneError> {
    let parsed = Parser::new(file, max_triangles).parse(text, warnings)?;
    let library = load_libraries(&parsed, file, base_dir, files, warnings)?;
    Ok(build(&parsed, file, &library, options, warnings))
}

/// One corner of a face: indices (0-based, resolved) into the file's v, vt and vn lists.
#[derive(Clone, Copy, Debug)]
struct Corner {
    v: u32,
    vn: Option<u32>,
}

#[derive(Clone, Debug)]
struct Face {
    /// Range into `Parsed::corners`.
    first: u32,
    len: u32,
    line: u32,
    part: u32,
    /// `None` before any `s`, `Some(0)` for `s off`, `Some(n)` for group n.
    smoothing: Option<u32>,
}

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
struct PartKey {
    object: String,
    group: String,
    material: Option<String>,
}

#[derive(Default)]
struct Parsed {
    positions: Vec<Vec3>,
    colors: Vec<Color>,
    has_colors: bool,
    normals: Vec<Vec3>,
    corners: Vec<Corner>,
    faces: Vec<Face>,
    parts: Vec<PartKey>,
    /// Material name → line of its first `usemtl` (a map: a file may name 40,000 materials).
    usemtl: HashMap<String, u32>,
    /// (file name, line of its first `mtllib`), each file once: exporters repeat `mtllib` lines,
    /// and a library named ten times is read once.
    mtllibs: Vec<(String, u32)>,
    mtllib_names: std::collections::HashSet<String>,
}

struct Parser<'a> {
    file: &'a str,
    max_triangles: u64,
    n_triangles: u64,
    out: Parsed,
    part_index: HashMap<PartKey, u32>,
    /// The part faces go to, until the next `o`, `g` or `usemtl`.
    current_part: Option<u32>,
    object: String,
    group: String,
    material: Option<String>,
    smoothing: Option<u32>,
    n_texcoords: u32,
    /// Unsupported statements: keyword → (first line, count).
    ignored: HashMap<String, (u32, u32)>,
    /// Corners whose positive indices are checked once the whole file is read (OBJ allows a face
    /// to name a vertex defined later): (index kind, index, line).
    forward: Vec<(&'static str, u32, u32)>,
    clamped_colors: Option<u32>,
}

/// Splits an OBJ/MTL line into its keyword and the rest, dropping a `#` comment (a `#` at the
/// start of a token; `#` inside a name is kept).
pub(crate) fn split_statement(line: &str) -> Option<(&str, &str)> {
    let mut body = line;
    let bytes = line.as_bytes();
    for (i, &b) in bytes.iter().enumerate() {
        if b == b'#' && (i == 0 || bytes[i - 1].is_ascii_whitespace()) {
            body = &line[..i];
            break;
        }
    }
    let body = body.trim();
    if body.is_empty() {
        return None;
    }
    match body.find(|c: char| c.is_whitespace()) {
        Some(i) => Some((&body[..i], body[i..].trim())),
        None => Some((body, "")),
    }
}

/// Joins lines ending in a backslash with the next (the OBJ line continuation), yielding each
/// logical line with the number of its first physical line. CRLF line ends are accepted.
pub(crate) fn logical_lines(text: &str) -> impl Iterator<Item = (u32, Cow<'_, str>)> + '_ {
    let mut physical = text.split('\n').enumerate();
    std::iter::from_fn(move || {
        let (i, first) = physical.next()?;
        let first = first.strip_suffix('\r').unwrap_or(first);
        if !first.ends_with('\\') {
            return Some((i as u32 + 1, Cow::Borrowed(first)));
        }
        let mut line = first.to_owned();
        while line.ends_with('\\') {
            line.pop();
            match physical.next() {
                Some((_, next)) => {
                    line.push(' ');
                    line.push_str(next.strip_suffix('\r').unwrap_or(next));
                }
                None => break,
            }
        }
        Some((i as u32 + 1, Cow::Owned(line)))
    })
}

/// Parses one number of an OBJ or MTL statement: Rust's float syntax (`.8e-1`, `2.`, `+1`,
/// `1E2` are all accepted), finite and within f32's range.
pub(crate) fn number(token: &str, at: impl FnOnce() -> Location) -> Result<f32, SceneError> {
    match token.parse::<f32>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(_) => Err(SceneError::Syntax {
            at: at(),
            message: format!("`{token}` is not a finite number (or is beyond the f32 range)"),
        }),
        Err(_) => Err(SceneError::Syntax { at: at(), message: format!("bad number `{token}`") }),
    }
}

impl<'a> Parser<'a> {
    fn new(file: &'a str, max_triangles: u64) -> Parser<'a> {
        Parser {
            file,
            max_triangles,
            n_triangles: 0,
            out: Parsed::default(),
            part_index: HashMap::new(),
            current_part: None,
            object: String::new(),
            group: String::new(),
            material: None,
            smoothing: None,
            n_texcoords: 0,
            ignored: HashMap::new(),
            forward: Vec::new(),
            clamped_colors: None,
        }
    }

    fn at(&self, line: u32) -> Location {
        Location::line(self.file, line)
    }

    fn syntax(&self, line: u32, message: impl Into<String>) -> SceneError {
        SceneError::Syntax { at: self.at(line), message: message.into() }
    }

    fn numbers(&self, rest: &str, line: u32) -> Result<Vec<f32>, SceneError> {
        rest.split_whitespace().map(|t| number(t, || self.at(line))).collect()
    }

    fn ignore(&mut self, keyword: &str, line: u32) {
        self.ignored.entry(keyword.to_owned()).or_insert((line, 0)).1 += 1;
    }

    fn parse(mut self, text: &str, warnings: &mut Vec<Warning>) -> Result<Parsed, SceneError> {
        for (line, content) in logical_lines(text) {
            let Some((keyword, rest)) = split_statement(&content) else { continue };
            self.statement(keyword, rest, line)?;
        }
        for &(kind, idx, line) in &self.forward {
            let count = match kind {
                "vertex" => self.out.positions.len(),
                "normal" => self.out.normals.len(),
                _ => self.n_texcoords as usize,
            };
            if idx as usize >= count {
                return Err(self.syntax(
                    line,
                    format!("{kind} index {} is out of range: the file has {count} {}", idx + 1, plural(kind)),
                ));
            }
        }
        if let Some(line) = self.clamped_colors {
            warnings.push(Warning { at: self.at(line), message: "vertex colours outside [0, 1] were clamped".into() });
        }
        let mut ignored: Vec<_> = self.ignored.into_iter().collect();
        ignored.sort_by_key(|(_, (line, _))| *line);
        for (keyword, (line, count)) in ignored {
            let what = match keyword.as_str() {
                "l" => "lines (`l`) are not drawn".to_owned(),
                "p" => "points (`p`) are not drawn".to_owned(),
                k => format!("unsupported statement `{k}` ignored"),
            };
            let times = if count > 1 { format!(" ({count} statements)") } else { String::new() };
            warnings.push(Warning { at: Location::line(self.file, line), message: format!("{what}{times}") });
        }
        Ok(self.out)
    }

    fn statement(&mut self, keyword: &str, rest: &str, line: u32) -> Result<(), SceneError> {
        match keyword {
            "v" => {
                let n = self.numbers(rest, line)?;
                let (p, c) = match n.len() {
                    3 | 4 => (Vec3::new(n[0], n[1], n[2]), None),
                    6 => (Vec3::new(n[0], n[1], n[2]), Some(Color::new(n[3], n[4], n[5]))),
                    k => {
                        return Err(
                            self.syntax(line, format!("`v` needs x y z, optionally w or r g b; found {k} numbers"))
                        );
                    }
                };
                if p.abs().max_element() > MAX_COORDINATE {
                    return Err(self.syntax(line, format!("coordinate beyond ±{MAX_COORDINATE:e}")));
                }
                if self.out.positions.len() >= u32::MAX as usize {
                    return Err(self.syntax(line, "too many vertices"));
                }
                self.out.positions.push(p);
                let c = c.map(|c| {
                    let clamped = c.clamp01();
                    if clamped != c && self.clamped_colors.is_none() {
                        self.clamped_colors = Some(line);
                    }
                    self.out.has_colors = true;
                    clamped
                });
                self.out.colors.push(c.unwrap_or(Color::WHITE));
            }
            "vn" => {
                let n = self.numbers(rest, line)?;
                if n.len() != 3 {
                    return Err(self.syntax(line, format!("`vn` needs 3 numbers, found {}", n.len())));
                }
                self.out.normals.push(Vec3::new(n[0], n[1], n[2]));
            }
            "vt" => {
                let n = self.numbers(rest, line)?;
                if n.is_empty() || n.len() > 3 {
                    return Err(self.syntax(line, format!("`vt` needs 1 to 3 numbers, found {}", n.len())));
                }
                self.n_texcoords += 1;
            }
            "f" | "fo" => self.face(rest, line)?,
            "o" => {
                self.object = rest.to_owned();
                self.group.clear();
                self.current_part = None;
            }
            "g" => {
                self.group = rest.split_whitespace().collect::<Vec<_>>().join(" ");
                self.current_part = None;
            }
            "s" => {
                self.smoothing = match rest {
                    "off" | "0" => Some(0),
                    r => match r.parse::<u32>() {
                        Ok(n) => Some(n),
                        Err(_) => {
                            return Err(
                                self.syntax(line, format!("bad smoothing group `{r}` (expected a number or `off`)"))
                            );
                        }
                    },
                };
            }
            "usemtl" => {
                if !self.out.usemtl.contains_key(rest) {
                    self.out.usemtl.insert(rest.to_owned(), line);
                }
                self.material = Some(rest.to_owned());
                self.current_part = None;
            }
            "mtllib" => {
                let names = split_escaped(rest);
                if names.is_empty() {
                    return Err(self.syntax(line, "`mtllib` names no file"));
                }
                for name in names {
                    if self.out.mtllib_names.insert(name.clone()) {
                        self.out.mtllibs.push((name, line));
                    }
                }
            }
            k => self.ignore(k, line),
        }
        Ok(())
    }

    fn face(&mut self, rest: &str, line: u32) -> Result<(), SceneError> {
        let first = self.out.corners.len() as u32;
        for token in rest.split_whitespace() {
            let corner = self.corner(token, line)?;
            self.out.corners.push(corner);
        }
        let len = self.out.corners.len() as u32 - first;
        if len < 3 {
            return Err(self.syntax(line, format!("a face needs at least 3 vertices, found {len}")));
        }
        self.n_triangles += u64::from(len - 2);
        if self.n_triangles > self.max_triangles {
            return Err(self.syntax(
                line,
                format!(
                    "more than {} triangles: over the limit of {MAX_TRIANGLES} a scene may hold",
                    self.max_triangles
                ),
            ));
        }
        let part = match self.current_part {
            Some(p) => p,
            None => {
                let key =
                    PartKey { object: self.object.clone(), group: self.group.clone(), material: self.material.clone() };
                let n_parts = self.part_index.len() as u32;
                let part = *self.part_index.entry(key.clone()).or_insert(n_parts);
                if part == n_parts {
                    self.out.parts.push(key);
                }
                self.current_part = Some(part);
                part
            }
        };
        self.out.faces.push(Face { first, len, line, part, smoothing: self.smoothing });
        Ok(())
    }

    fn corner(&mut self, token: &str, line: u32) -> Result<Corner, SceneError> {
        let mut fields = token.split('/');
        let v = fields.next().unwrap_or("");
        let vt = fields.next().filter(|s| !s.is_empty());
        let vn = fields.next().filter(|s| !s.is_empty());
        if fields.next().is_some() || v.is_empty() {
            return Err(self.syntax(line, format!("bad face vertex `{token}` (expected v, v/vt, v//vn or v/vt/vn)")));
        }
        let v = self.index(v, "vertex", self.out.positions.len(), line)?;
        if let Some(vt) = vt {
            self.index(vt, "texture coordinate", self.n_texcoords as usize, line)?;
        }
        let vn = vn.map(|vn| self.index(vn, "normal", self.out.normals.len(), line)).transpose()?;
        Ok(Corner { v, vn })
    }

    /// Resolves a 1-based index, or a negative one relative to the `count` items read so far.
    fn index(&mut self, token: &str, kind: &'static str, count: usize, line: u32) -> Result<u32, SceneError> {
        let raw: i64 = token.parse().map_err(|_| self.syntax(line, format!("bad {kind} index `{token}`")))?;
        if raw == 0 {
            return Err(self.syntax(line, format!("{kind} index 0 is invalid (OBJ indices start at 1)")));
        }
        if raw < 0 {
            let idx = count as i64 + raw;
            if idx < 0 {
                return Err(self.syntax(
                    line,
                    format!("relative {kind} index {raw} is out of range: only {count} {} so far", plural(kind)),
                ));
            }
            return Ok(idx as u32);
        }
        let idx =
            u32::try_from(raw - 1).map_err(|_| self.syntax(line, format!("{kind} index {raw} is out of range")))?;
        if idx as usize >= count {
            self.forward.push((kind, idx, line));
        }
        Ok(idx)
    }
}

fn plural(kind: &str) -> &'static str {
    match kind {
        "vertex" => "vertices",
        "normal" => "normals",
        _ => "texture coordinates",
    }
}

/// Splits an `mtllib` argument into file names: separated by white space, with `\ ` an escaped
/// space inside a name.
fn split_escaped(rest: &str) -> Vec<String> {
    let mut names = Vec::new();
    let mut current = String::new();
    let mut chars = rest.chars().peekable();
    while let Some(c) = chars.next() {
        if c == '\\' && chars.peek().is_some_and(|n| n.is_whitespace()) {
            current.push(chars.next().unwrap_or(' '));
        } else if c.is_whitespace() {
            if !current.is_empty() {
                names.push(std::mem::take(&mut current));
            }
        } else {
            current.push(c);
        }
    }
    if !current.is_empty() {
        names.push(current);
    }
    names
}

/// Warnings of one kind that a file can give thousands of times (200,000 materials defined
/// again, 40,000 undefined ones): the first [`Repeated::SHOWN`] in full, then one that counts
/// the rest.
#[derive(Default)]
struct Repeated {
    shown: usize,
    more: usize,
}

impl Repeated {
    const SHOWN: usize = 5;

    fn note(&mut self, warnings: &mut Vec<Warning>, warning: Warning) {
        if self.shown < Self::SHOWN {
            self.shown += 1;
            warnings.push(warning);
        } else {
            self.more += 1;
        }
    }

    /// The count of the rest, `N more WHAT`, at `at`.
    fn finish(self, warnings: &mut Vec<Warning>, at: Location, what: &str) {
        if self.more > 0 {
            warnings.push(Warning { at, message: format!("{} more {what}", self.more) });
        }
    }
}

/// Materials by name from the `mtllib` files; the first definition of a name wins.
fn load_libraries(
    parsed: &Parsed,
    file: &str,
    base_dir: Option<&Path>,
    files: &dyn FileSource,
    warnings: &mut Vec<Warning>,
) -> Result<HashMap<String, (Material, Vec<Warning>)>, SceneError> {
    let mut library: HashMap<String, (Material, Location, Vec<Warning>)> = HashMap::new();
    let mut read_paths = std::collections::HashSet::new();
    for (name, line) in &parsed.mtllibs {
        let at = Location::line(file, *line);
        let Some(base) = base_dir else {
            warnings.push(Warning { at, message: format!("MTL file `{name}` not read (no base directory given)") });
            continue;
        };
        let read = read_referenced(files, Some(base), name, &at).or_else(|first| {
            // Exporters often write the path where the file was made (`C:\models\x.mtl`); look for
            // the bare file name next to the OBJ too.
            let bare = name.rsplit(['/', '\\']).next().unwrap_or(name);
            if bare != name { read_referenced(files, Some(base), bare, &at).map_err(|_| first) } else { Err(first) }
        });
        let (path, bytes) = match read {
            Ok(r) => r,
            Err(e) => {
                let reason = match &e {
                    SceneError::Io { source, .. } => source.to_string(),
                    other => other.to_string(),
                };
                warnings.push(Warning {
                    at,
                    message: format!(
                        "cannot read MTL file `{name}` ({reason}); its materials are replaced by the default"
                    ),
                });
                continue;
            }
        };
        if !read_paths.insert(path.clone()) {
            continue; // the same file under another name
        }
        let mtl_name = path.display().to_string();
        let text = decode_text(&bytes, &mtl_name, true, warnings)?;
        let mut again = Repeated::default();
        for m in mtl::parse_mtl(&text, &mtl_name, warnings)? {
            let here = Location::line(&mtl_name, m.line);
            match library.get(&m.name) {
                Some((_, first, _)) => again.note(
                    warnings,
                    Warning {
                        at: here,
                        message: format!(
                            "material `{}` is already defined at {first}; this definition is ignored",
                            m.name
                        ),
                    },
                ),
                None => {
                    library.insert(m.name, (m.material, here, m.notes));
                }
            }
        }
        again.finish(
            warnings,
            Location::line(&mtl_name, 1),
            "materials of this file are already defined; those definitions are ignored",
        );
    }
    Ok(library.into_iter().map(|(k, (m, _, notes))| (k, (m, notes))).collect())
}

/// True for a triangle of (almost) no area: twice its area is below 10⁻⁶ of its longest edge
/// squared, in f64, so that collinear points read from text count as collinear.
pub(crate) fn is_degenerate(p: [Vec3; 3]) -> bool {
    let d = |a: Vec3, b: Vec3| [f64::from(b.x - a.x), f64::from(b.y - a.y), f64::from(b.z - a.z)];
    let (e1, e2, e3) = (d(p[0], p[1]), d(p[0], p[2]), d(p[1], p[2]));
    let cross = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]];
    let len2 = |v: [f64; 3]| v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    let longest = len2(e1).max(len2(e2)).max(len2(e3));
    longest == 0.0 || len2(cross) <= 1e-12 * longest * longest
}

/// The unit vector along a file's normal `n` (finite), or `None` for the zero vector. Where the
/// squared length overflows f32 (components over about 1.8·10¹⁹, where `normalize` gives the zero
/// vector) or underflows it, `n` is divided by its largest component first, so that it keeps its
/// direction.
fn unit_normal(n: Vec3) -> Option<Vec3> {
    let largest = n.abs().max_element();
    n.try_normalize().or_else(|| if largest > 0.0 { (n / largest).try_normalize() } else { None })
}

/// Collects triangles with shared vertices keyed by `K`.
struct Builder<K> {
    mesh: Mesh,
    index: HashMap<K, u32>,
}

impl<K: std::hash::Hash + Eq> Builder<K> {
    fn new(colors: bool) -> Builder<K> {
        Builder { mesh: Mesh { colors: colors.then(Vec::new), ..Mesh::default() }, index: HashMap::new() }
    }

    fn vertex(&mut self, key: K, p: Vec3, n: Vec3, c: Color) -> u32 {
        let mesh = &mut self.mesh;
        *self.index.entry(key).or_insert_with(|| {
            mesh.positions.push(p);
            mesh.normals.push(n);
            if let Some(colors) = &mut mesh.colors {
                colors.push(c);
            }
            (mesh.positions.len() - 1) as u32
        })
    }
}

/// The faces of one smoothing group, whose normals are averaged once all are read.
#[derive(Default)]
struct Group {
    /// Per corner: the file's vertex index and the face it belongs to.
    corner_v: Vec<u32>,
    corner_face: Vec<u32>,
    /// Per face: its unit normal (Newell's, so the whole polygon's, not one triangle's).
    face_normal: Vec<Vec3>,
    /// Triangles as indices into the corner lists.
    triangles: Vec<[u32; 3]>,
}

impl Group {
    fn add(&mut self, corners: &[Corner], triangles: &[[usize; 3]], normal: Vec3) {
        let base = self.corner_v.len() as u32;
        let face = self.face_normal.len() as u32;
        self.corner_v.extend(corners.iter().map(|c| c.v));
        self.corner_face.extend(std::iter::repeat_n(face, corners.len()));
        self.face_normal.push(normal);
        self.triangles.extend(triangles.iter().map(|t| t.map(|i| base + i as u32)));
    }

    /// The group's mesh with vertex normals n = (n₁ + … + n_k)/|n₁ + … + n_k| over the k polygons
    /// around each vertex (lecture 6.5), counting each polygon once however it was triangulated
    /// (a quad split in two would otherwise weigh double at two of its corners).
    ///
    /// Vertices are welded by position (and colour) first, so that files which repeat a vertex
    /// per face or per patch (the npm teapot) are smooth across those seams; this is what
    /// `Mesh::weld` does, at the level of the file's indices. With `crease`, a polygon joins a
    /// corner's average only if its normal is within that angle of the corner's own polygon,
    /// and corners that end up with different normals get their own vertices.
    fn smooth(&self, parsed: &Parsed, crease: Option<f32>) -> Mesh {
        let colors = parsed.has_colors;
        let mut weld: HashMap<([u32; 3], [u32; 3]), u32> = HashMap::new();
        let mut faces_at: Vec<Vec<u32>> = Vec::new();
        let canon: Vec<u32> = self
            .corner_v
            .iter()
            .zip(&self.corner_face)
            .map(|(&v, &face)| {
                let p = parsed.positions[v as usize];
                // −0.0 and 0.0 are the same place.
                let bits = p.to_array().map(|x| if x == 0.0 { 0 } else { x.to_bits() });
                let color = if colors { parsed.colors[v as usize].to_array().map(f32::to_bits) } else { [0; 3] };
                let next = faces_at.len() as u32;
                let id = *weld.entry((bits, color)).or_insert(next);
                if id == next {
                    faces_at.push(Vec::new());
                }
                let around = &mut faces_at[id as usize];
                if around.last() != Some(&face) {
                    around.push(face);
                }
                id
            })
            .collect();
        for around in &mut faces_at {
            around.sort_unstable();
            around.dedup();
        }
        let cos_crease = crease.map(f32::cos);
        // The sum at a corner is that of the faces around its position whose normal is within
        // the crease angle of its own face's: a sum over all the faces around, for each corner
        // around. Where every pair of those faces is within the angle (nearly always), it is the
        // same sum, in the same order, for every corner, computed once: 100,000 triangles fanned
        // around one vertex took 58 s (issue 28, item 8). Otherwise the sums are memoised by the
        // corner's own normal.
        let uniform: Vec<Option<Vec3>> = faces_at
            .iter()
            .map(|around| {
                let normals = around.iter().map(|&f| self.face_normal[f as usize]);
                let total: Vec3 = normals.clone().sum();
                let Some(c) = cos_crease else { return Some(total) };
                let mean = total.try_normalize()?;
                let mut cos_max_angle = 1.0f32;
                for n in normals {
                    if n == Vec3::ZERO {
                        return None;
                    }
                    cos_max_angle = cos_max_angle.min(n.dot(mean));
                }
                // Any two normals are within twice the largest angle to the mean; cos 2θ with
                // a margin far above the dot products' rounding.
                let cos_pair = 2.0 * cos_max_angle * cos_max_angle - 1.0;
                (cos_max_angle > 0.0 && cos_pair >= c + 1e-4).then_some(total)
            })
            .collect();
        let mut memo: HashMap<(u32, [u32; 3]), Vec3> = HashMap::new();
        let mut trees: HashMap<u32, NormalTree> = HashMap::new();
        let mut out: Builder<(u32, [u32; 3])> = Builder::new(colors);
        let index: Vec<u32> = (0..self.corner_v.len())
            .map(|i| {
                let (id, own) = (canon[i], self.face_normal[self.corner_face[i] as usize]);
                let sum_around = || -> Vec3 {
                    faces_at[id as usize]
                        .iter()
                        .map(|&f| self.face_normal[f as usize])
                        .filter(|nf| cos_crease.is_none_or(|c| own == Vec3::ZERO || nf.dot(own) >= c))
                        .sum()
                };
                let sum = match (uniform[id as usize], cos_crease) {
                    (Some(total), _) => total,
                    (None, Some(c)) if own != Vec3::ZERO && faces_at[id as usize].len() > NormalTree::LEAF * 8 => {
                        let tree = trees.entry(id).or_insert_with(|| {
                            NormalTree::new(
                                faces_at[id as usize].iter().map(|&f| self.face_normal[f as usize]).collect(),
                            )
                        });
                        *memo.entry((id, own.to_array().map(f32::to_bits))).or_insert_with(|| tree.sum_within(own, c))
                    }
                    (None, _) => *memo.entry((id, own.to_array().map(f32::to_bits))).or_insert_with(sum_around),
                };
                let n = sum.try_normalize().or(own.try_normalize()).unwrap_or(Vec3::Z);
                // Without a crease every corner at a position shares one vertex.
                let key = if crease.is_some() { n.to_array().map(f32::to_bits) } else { [0; 3] };
                let v = self.corner_v[i] as usize;
                out.vertex((id, key), parsed.positions[v], n, parsed.colors[v])
            })
            .collect();
        out.mesh.triangles = self.triangles.iter().map(|t| t.map(|c| index[c as usize])).collect();
        out.mesh
    }
}

/// The face normals around one position, in a k-d tree whose nodes know their sum, for the sum
/// of those within the crease angle of a corner's own normal (`n · own ≥ cos θ`) without looking
/// at each: a node wholly inside that half-space adds its sum, one wholly outside nothing, by
/// the bounds of `n · own` over its box (with a margin far above rounding; the normals in
/// between are tested one by one, as the plain sum tests them). Used where many faces meet at a
/// position and spread beyond the angle: 100,000 faces of a steep fan around one vertex. The
/// sum is the plain one's up to the order of addition (a few ulps), and the same on every run.
struct NormalTree {
    normals: Vec<Vec3>,
    /// Depth first: an inner node's left child follows it, `right` names the other.
    nodes: Vec<NormalNode>,
}

#[derive(Clone, Copy)]
struct NormalNode {
    lo: Vec3,
    hi: Vec3,
    sum: Vec3,
    range: (u32, u32),
    leaf: bool,
    right: u32,
}

impl NormalTree {
    const LEAF: usize = 8;
    /// The margin on `n · own` within which a node is opened rather than decided whole.
    const MARGIN: f32 = 1e-4;

    fn new(mut normals: Vec<Vec3>) -> NormalTree {
        let mut nodes = Vec::new();
        let n = normals.len();
        Self::build(&mut normals, 0, n, &mut nodes);
        NormalTree { normals, nodes }
    }

    /// Builds the node of `normals[start..end]`, depth first; its index.
    fn build(normals: &mut [Vec3], start: usize, end: usize, nodes: &mut Vec<NormalNode>) -> usize {
        let part = &normals[start..end];
        let (lo, hi) = part.iter().fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(l, h), &p| (l.min(p), h.max(p)));
        let sum: Vec3 = part.iter().copied().sum();
        let k = nodes.len();
        nodes.push(NormalNode { lo, hi, sum, range: (start as u32, end as u32), leaf: true, right: 0 });
        if end - start > Self::LEAF {
            let axis = (hi - lo).max_position();
            // Stable, so that equal coordinates keep the file's order: the same tree every run.
            normals[start..end].sort_by(|a, b| a[axis].total_cmp(&b[axis]));
            let mid = start + (end - start) / 2;
            nodes[k].leaf = false;
            Self::build(normals, start, mid, nodes);
            let right = Self::build(normals, mid, end, nodes);
            nodes[k].right = right as u32;
        }
        k
    }

    /// Σ n over the normals with `n · own ≥ c`.
    fn sum_within(&self, own: Vec3, c: f32) -> Vec3 {
        let mut sum = Vec3::ZERO;
        let mut stack = vec![0usize];
        while let Some(k) = stack.pop() {
            let node = self.nodes[k];
            let (a, b) = (own * node.lo, own * node.hi);
            let (low, high) = (a.min(b).element_sum(), a.max(b).element_sum());
            if high < c - Self::MARGIN {
                continue;
            }
            if low >= c + Self::MARGIN {
                sum += node.sum;
            } else if node.leaf {
                let (s, e) = node.range;
                sum += self.normals[s as usize..e as usize].iter().copied().filter(|n| n.dot(own) >= c).sum::<Vec3>();
            } else {
                stack.push(node.right as usize);
                stack.push(k + 1);
            }
        }
        sum
    }
}

/// How one face gets its normals.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Normals {
    Explicit,
    Flat,
    /// Averaged within a smoothing group (`None`: faces before any `s` statement).
    Group(Option<u32>),
}

fn build(
    parsed: &Parsed,
    file: &str,
    library: &HashMap<String, (Material, Vec<Warning>)>,
    options: &ObjOptions,
    warnings: &mut Vec<Warning>,
) -> ObjModel {
    // Materials in order of first use; undefined names fall back to the default.
    let mut materials: Vec<NamedMaterial> = Vec::new();
    let mut material_of: HashMap<Option<&str>, usize> = HashMap::new();
    let mut default_idx = None;
    let mut default_material = |materials: &mut Vec<NamedMaterial>| {
        *default_idx.get_or_insert_with(|| {
            materials.push(NamedMaterial { name: DEFAULT_MATERIAL.into(), material: Material::default() });
            materials.len() - 1
        })
    };
    let mut part_material = Vec::with_capacity(parsed.parts.len());
    let has_faces: Vec<bool> = {
        let mut v = vec![false; parsed.parts.len()];
        for f in &parsed.faces {
            v[f.part as usize] = true;
        }
        v
    };
    let mut undefined = Repeated::default();
    for (key, _) in parsed.parts.iter().zip(&has_faces).filter(|(_, h)| **h) {
        let name = key.material.as_deref();
        let idx = match material_of.get(&name) {
            Some(&i) => i,
            None => {
                let i = match name.and_then(|n| library.get(n).map(|m| (n, m))) {
                    Some((n, (m, notes))) => {
                        warnings.extend(notes.iter().cloned());
                        materials.push(NamedMaterial { name: n.to_owned(), material: *m });
                        materials.len() - 1
                    }
                    None => {
                        if let Some(n) = name {
                            let line = parsed.usemtl.get(n).copied().unwrap_or(1);
                            let why = if parsed.mtllibs.is_empty() { " (the file has no mtllib)" } else { "" };
                            undefined.note(
                                warnings,
                                Warning {
                                    at: Location::line(file, line),
                                    message: format!("material `{n}` is not defined{why}; using the default material"),
                                },
                            );
                        }
                        default_material(&mut materials)
                    }
                };
                material_of.insert(name, i);
                i
            }
        };
        part_material.push(idx);
    }
    undefined.finish(
        warnings,
        Location::line(file, 1),
        "materials are not defined either; they use the default material",
    );

    let colors = parsed.has_colors;
    let mut part_faces: Vec<Vec<&Face>> = vec![Vec::new(); parsed.parts.len()];
    for f in &parsed.faces {
        part_faces[f.part as usize].push(f);
    }
    let mut dropped = 0u32;
    let mut first_dropped = None;
    let mut zero_normals = 0u32;
    let mut first_zero_normal = None;
    let mut parts = Vec::new();
    for ((key, faces), material) in
        parsed.parts.iter().zip(&part_faces).filter(|(_, f)| !f.is_empty()).zip(part_material)
    {
        let mut explicit: Builder<(u32, u32)> = Builder::new(colors);
        let mut flat: Builder<(usize, u32)> = Builder::new(colors);
        let mut groups: std::collections::BTreeMap<Option<u32>, Group> = std::collections::BTreeMap::new();
        let mut points = Vec::new();
        let mut triangles = Vec::new();
        let mut local = Vec::new();
        for (face_idx, face) in faces.iter().enumerate() {
            let corners = &parsed.corners[face.first as usize..(face.first + face.len) as usize];
            points.clear();
            points.extend(corners.iter().map(|c| parsed.positions[c.v as usize]));
            triangles.clear();
            if points.len() == 3 {
                triangles.push([0, 1, 2]);
            } else {
                triangles.extend(triangulate(&points));
            }
            triangles.retain(|t: &[usize; 3]| !is_degenerate(t.map(|i| points[i])));
            let n_dropped = face.len - 2 - triangles.len() as u32;
            if n_dropped > 0 {
                dropped += n_dropped;
                first_dropped.get_or_insert(face.line);
            }
            if triangles.is_empty() {
                continue;
            }
            let file_normals: Option<Vec<Vec3>> =
                corners.iter().map(|c| c.vn.map(|i| parsed.normals[i as usize])).collect();
            let usable = file_normals.as_ref().filter(|ns| ns.iter().all(|&n| unit_normal(n).is_some()));
            if file_normals.is_some() && usable.is_none() && options.normals == NormalSource::File {
                zero_normals += 1;
                first_zero_normal.get_or_insert(face.line);
            }
            let how = match options.normals {
                NormalSource::Flat => Normals::Flat,
                NormalSource::Smooth => Normals::Group(None),
                NormalSource::File if usable.is_some() => Normals::Explicit,
                NormalSource::File if face.smoothing == Some(0) => Normals::Flat,
                NormalSource::File => Normals::Group(face.smoothing),
            };
            // A polygon that folds back over itself has a zero Newell normal though its
            // triangles have area: it then takes its first triangle's normal.
            let face_normal = unit_normal(polygon_normal(&points))
                .or_else(|| {
                    triangles.iter().find_map(|t| {
                        let [a, b, c] = t.map(|i| points[i]);
                        unit_normal((b - a).cross(c - a))
                    })
                })
                .unwrap_or(Vec3::Z);
            if let Normals::Group(g) = how {
                groups.entry(g).or_default().add(corners, &triangles, face_normal);
                continue;
            }
            let color = |c: &Corner| parsed.colors[c.v as usize];
            local.clear();
            for (k, c) in corners.iter().enumerate() {
                let p = points[k];
                let idx = match how {
                    Normals::Explicit => {
                        let vn = c.vn.unwrap_or(0);
                        let n = usable.and_then(|ns| unit_normal(ns[k])).unwrap_or(face_normal);
                        explicit.vertex((c.v, vn), p, n, color(c))
                    }
                    _ => flat.vertex((face_idx, c.v), p, face_normal, color(c)),
                };
                local.push(idx);
            }
            let target = if how == Normals::Explicit { &mut explicit.mesh } else { &mut flat.mesh };
            target.triangles.extend(triangles.iter().map(|t| t.map(|i| local[i])));
        }
        let mut mesh = Mesh { colors: colors.then(Vec::new), ..Mesh::default() };
        mesh.append(&explicit.mesh);
        mesh.append(&flat.mesh);
        for (id, group) in groups {
            let crease = if id.is_some() { None } else { options.crease_angle };
            mesh.append(&group.smooth(parsed, crease));
        }
        if mesh.triangles.is_empty() {
            continue;
        }
        parts.push((key, mesh, material));
    }
    if dropped > 0 {
        warnings.push(Warning {
            at: Location::line(file, first_dropped.unwrap_or(1)),
            message: format!("dropped {dropped} zero-area triangle(s) (the first from this face)"),
        });
    }
    if zero_normals > 0 {
        warnings.push(Warning {
            at: Location::line(file, first_zero_normal.unwrap_or(1)),
            message: format!("{zero_normals} face(s) have a zero-length `vn` normal; their normals were recomputed"),
        });
    }
    let stem = Path::new(file).file_stem().and_then(|s| s.to_str()).unwrap_or("model").to_owned();
    let base_name = |k: &PartKey| {
        let names: Vec<&str> = [k.object.as_str(), k.group.as_str()].into_iter().filter(|s| !s.is_empty()).collect();
        if names.is_empty() { stem.clone() } else { names.join("/") }
    };
    let mut n_materials: HashMap<String, usize> = HashMap::new();
    for (k, _, _) in &parts {
        *n_materials.entry(base_name(k)).or_default() += 1;
    }
    let parts = parts
        .into_iter()
        .map(|(k, mesh, material)| {
            let base = base_name(k);
            let name = if n_materials[&base] > 1 { format!("{base} [{}]", materials[material].name) } else { base };
            ObjPart { name, mesh, material }
        })
        .collect();
    ObjModel { parts, materials }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::load::MemoryFiles;

    fn read(text: &str) -> Result<(ObjModel, Vec<Warning>), SceneError> {
        let mut warnings = Vec::new();
        let m = read_obj(text, "t.obj", None, &MemoryFiles::new(), &ObjOptions::default(), 1000, &mut warnings)?;
        Ok((m, warnings))
    }

    fn area(points: &[Vec3], tris: &[[usize; 3]]) -> f32 {
        tris.iter().map(|t| polygon_normal(&t.map(|i| points[i])).length() / 2.0).sum()
    }

    #[test]
    fn statements_drop_comments_but_keep_hashes_inside_names() {
        assert_eq!(split_statement("  v 1 2 3 # c"), Some(("v", "1 2 3")));
        assert_eq!(split_statement("usemtl mat#1"), Some(("usemtl", "mat#1")));
        assert_eq!(split_statement("\t# only a comment"), None);
        assert_eq!(split_statement("   "), None);
        assert_eq!(split_statement("o"), Some(("o", "")));
    }

    #[test]
    fn continuation_lines_join_and_keep_the_first_line_number() {
        let lines: Vec<_> = logical_lines("v 1 \\\n 2 3\r\nf 1 2 3").collect();
        assert_eq!(lines, vec![(1, Cow::from("v 1   2 3")), (3, Cow::from("f 1 2 3"))]);
    }

    #[test]
    fn escaped_spaces_stay_inside_mtllib_names() {
        assert_eq!(split_escaped(r"a.mtl my\ file.mtl  b.mtl"), vec!["a.mtl", "my file.mtl", "b.mtl"]);
    }

    #[test]
    fn numbers_accept_obj_forms_and_reject_the_rest() {
        let at = || Location::line("t", 1);
        for (s, v) in [(".8e-1", 0.08), ("2.", 2.0), ("+1", 1.0), ("1E2", 100.0), ("-.7e+2", -70.0)] {
            assert_eq!(number(s, at).unwrap(), v, "{s}");
        }
        for s in ["3.1+e2", "1.#IND", "nan", "inf", "1e39", "x"] {
            assert!(number(s, at).is_err(), "{s}");
        }
    }

    #[test]
    fn fan_of_a_convex_quad_and_ears_of_a_concave_pentagon() {
        let quad = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
        let t = triangulate(&quad);
        assert_eq!(t.len(), 2);
        assert!((area(&quad, &t) - 1.0).abs() < 1e-6);
        // The concave pentagon of normals.rs, area 2.5; a fan from corner 0 would be right here,
        // so start the polygon at the reflex corner (1, 1), where a fan leaves the polygon.
        let pent = [
            Vec3::new(1.0, 1.0, 2.0),
            Vec3::new(0.0, 2.0, 2.0),
            Vec3::new(0.0, 0.0, 2.0),
            Vec3::new(2.0, 0.0, 2.0),
            Vec3::new(2.0, 1.0, 2.0),
        ];
        let t = triangulate(&pent);
        assert_eq!(t.len(), 3);
        assert!((area(&pent, &t) - 2.5).abs() < 1e-5, "{}", area(&pent, &t));
        for tri in &t {
            let n = polygon_normal(&tri.map(|i| pent[i]));
            assert!(n.z > 0.0, "counter-clockwise like the polygon");
        }
    }

    #[test]
    fn clockwise_polygons_in_any_plane_keep_their_winding() {
        // An L shape in the plane x = 1, wound so that its normal is −x.
        let l = [
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(1.0, 2.0, 0.0),
            Vec3::new(1.0, 2.0, 1.0),
            Vec3::new(1.0, 1.0, 1.0),
            Vec3::new(1.0, 1.0, 2.0),
            Vec3::new(1.0, 0.0, 2.0),
        ];
        let normal = polygon_normal(&l);
        let t = triangulate(&l);
        assert_eq!(t.len(), 4);
        assert!((area(&l, &t) - normal.length() / 2.0).abs() < 1e-5);
        for tri in &t {
            assert!(polygon_normal(&tri.map(|i| l[i])).dot(normal) > 0.0);
        }
    }

    #[test]
    fn collinear_corners_give_zero_area_ears_that_are_degenerate() {
        // A square with a midpoint on each side: 8 corners, 6 triangles, total area 4.
        let sq: Vec<Vec3> = [(0, 0), (1, 0), (2, 0), (2, 1), (2, 2), (1, 2), (0, 2), (0, 1)]
            .iter()
            .map(|&(x, y)| Vec3::new(x as f32, y as f32, 0.0))
            .collect();
        let t = triangulate(&sq);
        assert_eq!(t.len(), 6);
        assert!((area(&sq, &t) - 4.0).abs() < 1e-5);
        assert!(is_degenerate([Vec3::ZERO, Vec3::X, 2.0 * Vec3::X]));
        assert!(!is_degenerate([Vec3::ZERO, Vec3::X, Vec3::Y]));
    }

    #[test]
    fn negative_indices_are_relative_to_the_vertices_so_far() {
        let (m, _) = read("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 5 5 5\nv 6 5 5\nv 5 6 5\nf -3 -2 -1\n").unwrap();
        let mesh = &m.parts[0].mesh;
        assert_eq!(mesh.n_triangles(), 2);
        assert_eq!(mesh.corners(1), [Vec3::splat(5.0), Vec3::new(6.0, 5.0, 5.0), Vec3::new(5.0, 6.0, 5.0)]);
    }

    #[test]
    fn bad_lines_name_their_line() {
        let cases = [
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "t.obj:4: vertex index 4 is out of range"),
            ("v 0 0 0\nf 0 1 1\n", "t.obj:2: vertex index 0 is invalid"),
            ("v 0 0 0\nv 1 0 0\nf 1 2\n", "t.obj:3: a face needs at least 3 vertices, found 2"),
            ("v 0 0\n", "t.obj:1: `v` needs x y z"),
            ("\nv 0 0 1.#IND\n", "t.obj:2: bad number `1.#IND`"),
            ("v 0 2e15 0\n", "t.obj:1: coordinate beyond ±1e15"),
            ("f -1 -2 -3\n", "t.obj:1: relative vertex index -1 is out of range: only 0 vertices so far"),
            ("v 0 0 0\nf 1/1 1/1 1/1\n", "t.obj:2: texture coordinate index 1 is out of range"),
            ("v 0 0 0\ns maybe\n", "t.obj:2: bad smoothing group `maybe`"),
            ("v 0 0 0\nf 1/2/3/4 1 1\n", "t.obj:2: bad face vertex `1/2/3/4`"),
        ];
        for (text, want) in cases {
            let err = read(text).unwrap_err().to_string();
            assert!(err.starts_with(want), "{err:?} should start with {want:?}");
        }
    }

    /// Issue 28: `mtllib` repeated 2,000 times re-read and re-parsed the library each time, with
    /// a warning per material per read; 40,000 `usemtl` names took seconds in a linear scan.
    #[test]
    fn a_library_named_again_is_read_once_and_repeated_warnings_are_counted() {
        struct Counting(MemoryFiles, std::cell::Cell<usize>);
        impl FileSource for Counting {
            fn read(&self, path: &Path) -> std::io::Result<Vec<u8>> {
                self.1.set(self.1.get() + 1);
                self.0.read(path)
            }
        }
        let mut mtl = String::new();
        for i in 0..20 {
            mtl.push_str(&format!("newmtl m{}\nKd 0.5 0.5 0.5\n", i % 10));
        }
        let mut files = MemoryFiles::new();
        files.insert("d/m.mtl", mtl);
        let files = Counting(files, std::cell::Cell::new(0));
        let mut obj = "mtllib m.mtl\n".repeat(2000);
        obj.push_str("v 0 0 0\nv 1 0 0\nv 0 1 0\n");
        for i in 0..12 {
            obj.push_str(&format!("usemtl u{i}\nf 1 2 3\n"));
        }
        let mut warnings = Vec::new();
        let model =
            read_obj(&obj, "t.obj", Some(Path::new("d")), &files, &ObjOptions::default(), 1000, &mut warnings).unwrap();
        assert_eq!(files.1.get(), 1, "the library was read {} times", files.1.get());
        let messages: Vec<String> = warnings.iter().map(|w| format!("{}: {}", w.at, w.message)).collect();
        // m0..m9 defined twice: 5 in full, then the count of the other 5.
        let again: Vec<&String> = messages.iter().filter(|m| m.contains("already defined")).collect();
        assert_eq!(again.len(), 6, "{messages:#?}");
        assert!(again[0].starts_with("d/m.mtl:21: material `m0` is already defined at d/m.mtl:1"), "{}", again[0]);
        assert_eq!(
            again[5],
            "d/m.mtl:1: 5 more materials of this file are already defined; those definitions are ignored"
        );
        // u0..u11 undefined: 5 named with their line, then the count.
        let undefined: Vec<&String> = messages.iter().filter(|m| m.contains("not defined")).collect();
        assert_eq!(undefined.len(), 6, "{messages:#?}");
        assert_eq!(undefined[0], "t.obj:2004: material `u0` is not defined; using the default material");
        assert_eq!(undefined[5], "t.obj:1: 7 more materials are not defined either; they use the default material");
        assert_eq!(model.parts.len(), 12);
    }

    #[test]
    fn triangle_limit_is_an_error_at_the_face() {
        let mut text = "v 0 0 0\nv 1 0 0\nv 0 1 0\n".to_owned();
        for _ in 0..1001 {
            text.push_str("f 1 2 3\n");
        }
        let err = read(&text).unwrap_err().to_string();
        assert_eq!(err, "t.obj:1004: more than 1000 triangles: over the limit of 50000000 a scene may hold");
    }

    /// The hub of a fan: its normal at each corner as the corner-by-corner sum gives it, whether
    /// every pair of faces is within the crease angle (one sum for all) or not (the normal tree's
    /// sums); issue 28: 100,000 faces around one vertex took 58 s.
    #[test]
    fn a_fan_around_one_vertex_gets_the_per_corner_sums() {
        for wave in [0.05f32, 2.0] {
            let n = 900;
            let mut text = "v 0 0 0\n".to_owned();
            for i in 0..=n {
                let a = std::f32::consts::TAU * i as f32 / (n + 1) as f32;
                text.push_str(&format!("v {} {} {}\n", a.cos(), a.sin(), wave * (5.0 * a).sin()));
            }
            for i in 0..n {
                text.push_str(&format!("f 1 {} {}\n", i + 2, i + 3));
            }
            let (m, _) = read(&text).unwrap();
            let mesh = &m.parts[0].mesh;
            let faces: Vec<Vec3> = (0..mesh.n_triangles()).map(|t| unit_normal(mesh.face_normal(t)).unwrap()).collect();
            let cos = 60f32.to_radians().cos();
            let mut hub_vertices = std::collections::BTreeSet::new();
            for (t, tri) in mesh.triangles.iter().enumerate() {
                for &v in tri {
                    if mesh.positions[v as usize] != Vec3::ZERO {
                        continue;
                    }
                    hub_vertices.insert(v);
                    let own = faces[t];
                    let sum: Vec3 = faces.iter().copied().filter(|nf| nf.dot(own) >= cos).sum();
                    let want = sum.try_normalize().unwrap();
                    assert!(mesh.normals[v as usize].abs_diff_eq(want, 1e-5), "wave {wave}, face {t}");
                }
            }
            // The gentle fan shares one hub vertex; the steep one splits where faces part.
            if wave < 1.0 {
                assert_eq!(hub_vertices.len(), 1);
            } else {
                assert!(hub_vertices.len() > 1, "{}", hub_vertices.len());
            }
        }
    }

    #[test]
    fn smoothing_groups_average_within_and_off_stays_flat() {
        // Two triangles folded at a right angle along the x axis, sharing v1 and v2.
        let fold = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
        let (m, _) = read(&format!("{fold}f 1 2 3\nf 2 1 4\n")).unwrap();
        assert_eq!(m.parts[0].mesh.positions.len(), 6, "without `s`, the 60° crease keeps a right angle sharp");
        let (m, _) = read(&format!("{fold}s 1\nf 1 2 3\nf 2 1 4\n")).unwrap();
        let mesh = &m.parts[0].mesh;
        assert_eq!(mesh.positions.len(), 4, "a numbered group is averaged whatever the angle");
        let shared = mesh.positions.iter().position(|p| *p == Vec3::ZERO).unwrap();
        assert!(mesh.normals[shared].abs_diff_eq((Vec3::Z + Vec3::Y).normalize(), 1e-6));
        // Different groups share nothing; `s off` gives each face its own normal.
        for text in [format!("{fold}s 1\nf 1 2 3\ns 2\nf 2 1 4\n"), format!("{fold}s off\nf 1 2 3\nf 2 1 4\n")] {
            let (m, _) = read(&text).unwrap();
            let mesh = &m.parts[0].mesh;
            assert_eq!(mesh.positions.len(), 6, "{text}");
            for t in 0..2 {
                let n = mesh.face_normal(t);
                assert!(mesh.triangles[t].iter().all(|&v| mesh.normals[v as usize].abs_diff_eq(n, 1e-6)));
            }
        }
    }

    #[test]
    fn explicit_normals_win_and_zero_ones_are_recomputed() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 2\nvn 0 0 0\nf 1//1 2//1 3//1\nf 1//2 3//2 2//2\n";
        let (m, w) = read(text).unwrap();
        let mesh = &m.parts[0].mesh;
        assert_eq!(mesh.n_triangles(), 2);
        assert!(mesh.normals[..3].iter().all(|n| *n == Vec3::Z), "normalised file normals");
        assert!(mesh.normals[3..].iter().all(|n| n.abs_diff_eq(-Vec3::Z, 1e-6)), "recomputed from the face");
        assert!(w.iter().any(|w| w.to_string().starts_with("t.obj:7: 1 face(s) have a zero-length `vn`")), "{w:?}");
    }

    #[test]
    fn parts_split_by_object_group_and_material_and_colours_are_kept() {
        let text = "mtllib m.mtl\nv 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\no a\nusemtl x\nf 1 2 3\nusemtl y\nf 1 2 3\n\
                    o b\nf 1 2 3\nl 1 2\nl 2 3\n";
        let (m, w) = read(text).unwrap();
        let names: Vec<_> = m.parts.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["a [default]", "a [default]", "b"]);
        assert_eq!(m.materials.len(), 1, "x and y are undefined and share the default");
        assert_eq!(m.parts[0].mesh.colors.as_ref().unwrap()[0], Color::new(1.0, 0.0, 0.0));
        let w: Vec<String> = w.iter().map(ToString::to_string).collect();
        assert!(w.contains(&"t.obj:1: MTL file `m.mtl` not read (no base directory given)".to_owned()), "{w:?}");
        assert!(w.contains(&"t.obj:6: material `x` is not defined; using the default material".to_owned()), "{w:?}");
        assert!(w.contains(&"t.obj:12: lines (`l`) are not drawn (2 statements)".to_owned()), "{w:?}");
    }
}
