//! A view-independent radiosity solution and its file format.
//!
//! A solution is the display mesh (positions, a radiosity per vertex, triangles and the scene
//! object of each triangle) and a summary of the solve. It is all any camera needs, so
//! `illum radiosity SCENE -o file` can solve once and later renders read the file.
//!
//! **Format, version 1** (`.illumrad` by convention), all numbers little-endian:
//!
//! | offset | type | field |
//! |---:|---|---|
//! | 0 | 8 bytes | magic `ILLUMRAD` |
//! | 8 | u32 | format version, 1 |
//! | 12 | u32 | solver: 0 Jacobi, 1 Gauss–Seidel, 2 progressive |
//! | 16 | u32 | patches |
//! | 20 | u32 | elements |
//! | 24 | u32 | iterations |
//! | 28 | f32 | bound on the relative error reached (+∞ before there was one) |
//! | 32 | u32 | converged: 0 or 1 |
//! | 36 | u32 | V, vertices (≤ 2²⁸) |
//! | 40 | u32 | T, triangles (≤ 2²⁸) |
//! | 44 | V × 3 f32 | positions x, y, z (world space) |
//! | | V × 3 f32 | radiosity r, g, b (radiance units, ≥ 0) |
//! | | T × 3 u32 | triangles, vertex indices, counter-clockwise from the front |
//! | | T × u32 | the scene object of each triangle |
//!
//! and nothing after. Reading checks everything before trusting it: the magic, the version, the
//! length the counts imply (before allocating), every index, every number finite, radiosities
//! non-negative. Each error names the file and the byte offset.

use std::path::Path;

use illum_core::{Color, Vec3};

use crate::display::DisplayMesh;
use crate::error::RadiosityError;
use crate::solve::Solver;

/// The first eight bytes of a solution file.
pub const MAGIC: &[u8; 8] = b"ILLUMRAD";
/// The format version written and read.
pub const FORMAT_VERSION: u32 = 1;
/// The most vertices or triangles a file may announce.
pub const MAX_FILE_ITEMS: u32 = 1 << 28;
/// The header's length in bytes.
pub const HEADER_BYTES: usize = 44;
const HEADER: usize = HEADER_BYTES;
/// The longest file the format allows: the header and [`MAX_FILE_ITEMS`] vertices and
/// triangles. [`Solution::load`] reads no more than a file's header announces, and so never
/// more than this.
pub const MAX_FILE_BYTES: u64 = HEADER as u64 + MAX_FILE_ITEMS as u64 * (24 + 16);

/// How a solution was reached.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolutionInfo {
    /// The solver.
    pub solver: Solver,
    /// Patches of the mesh.
    pub n_patches: u32,
    /// Elements of the mesh, after refinement.
    pub n_elements: u32,
    /// Sweeps or shots made.
    pub iterations: u32,
    /// The bound on the relative error reached ([`crate::solve`]; +∞ before there was one).
    pub residual: f32,
    /// Whether the bound reached the tolerance (false for an interrupted solve).
    pub converged: bool,
}

/// A view-independent solution: what the display draws.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    /// Triangles with per-vertex radiosity.
    pub mesh: DisplayMesh,
    /// The solve's summary.
    pub info: SolutionInfo,
}

fn solver_code(s: Solver) -> u32 {
    match s {
        Solver::Jacobi => 0,
        Solver::GaussSeidel => 1,
        Solver::Progressive => 2,
    }
}

impl Solution {
    /// The file's bytes.
    #[must_use]
    pub fn to_bytes(&self) -> Vec<u8> {
        let m = &self.mesh;
        let mut b = Vec::with_capacity(HEADER + m.positions.len() * 24 + m.triangles.len() * 16);
        b.extend_from_slice(MAGIC);
        let i = &self.info;
        for v in [FORMAT_VERSION, solver_code(i.solver), i.n_patches, i.n_elements, i.iterations] {
            b.extend_from_slice(&v.to_le_bytes());
        }
        b.extend_from_slice(&i.residual.to_le_bytes());
        for v in [u32::from(i.converged), m.positions.len() as u32, m.triangles.len() as u32] {
            b.extend_from_slice(&v.to_le_bytes());
        }
        for p in &m.positions {
            for x in p.to_array() {
                b.extend_from_slice(&x.to_le_bytes());
            }
        }
        for c in &m.radiosity {
            for x in c.to_array() {
                b.extend_from_slice(&x.to_le_bytes());
            }
        }
        for t in &m.triangles {
            for x in t {
                b.extend_from_slice(&x.to_le_bytes());
            }
        }
        for o in &m.triangle_object {
            b.extend_from_slice(&o.to_le_bytes());
        }
        b
    }

    /// Parses a file's bytes; `name` is used in messages.
    ///
    /// # Errors
    /// [`RadiosityError::BadSolution`] naming the byte offset of the first problem.
    pub fn from_bytes(bytes: &[u8], name: &Path) -> Result<Solution, RadiosityError> {
        let bad = |offset: usize, message: String| RadiosityError::BadSolution {
            path: name.to_path_buf(),
            offset: offset as u64,
            message,
        };
        if bytes.len() < MAGIC.len() || &bytes[..MAGIC.len()] != MAGIC {
            return Err(bad(0, "not an illum radiosity solution (the file does not start with `ILLUMRAD`)".into()));
        }
        if bytes.len() < HEADER {
            return Err(bad(bytes.len(), format!("the file ends inside its {HEADER}-byte header")));
        }
        let u32_at = |o: usize| u32::from_le_bytes(bytes[o..o + 4].try_into().expect("four bytes"));
        let f32_at = |o: usize| f32::from_le_bytes(bytes[o..o + 4].try_into().expect("four bytes"));
        let version = u32_at(8);
        if version != FORMAT_VERSION {
            return Err(bad(
                8,
                format!("format version {version} is not supported (this illum reads version {FORMAT_VERSION})"),
            ));
        }
        let solver = match u32_at(12) {
            0 => Solver::Jacobi,
            1 => Solver::GaussSeidel,
            2 => Solver::Progressive,
            s => return Err(bad(12, format!("unknown solver code {s} (0, 1 or 2)"))),
        };
        let residual = f32_at(28);
        if residual.is_nan() || residual < 0.0 {
            return Err(bad(28, format!("error bound {residual} is not a number ≥ 0")));
        }
        let converged = match u32_at(32) {
            0 => false,
            1 => true,
            c => return Err(bad(32, format!("converged flag {c} is neither 0 nor 1"))),
        };
        let (n_v, n_t) = (u32_at(36), u32_at(40));
        for (o, n, what) in [(36, n_v, "vertices"), (40, n_t, "triangles")] {
            if n > MAX_FILE_ITEMS {
                return Err(bad(o, format!("{n} {what} is over the limit of {MAX_FILE_ITEMS}")));
            }
        }
        let (nv, nt) = (n_v as usize, n_t as usize);
        let expected = HEADER + nv * 24 + nt * 16;
        if bytes.len() != expected {
            return Err(bad(
                bytes.len().min(expected),
                format!(
                    "the header announces {nv} vertices and {nt} triangles, {expected} bytes in all, but the file has {}",
                    bytes.len()
                ),
            ));
        }
        let mut o = HEADER;
        let mut positions = Vec::with_capacity(nv);
        for k in 0..nv {
            let p = Vec3::new(f32_at(o), f32_at(o + 4), f32_at(o + 8));
            if !p.is_finite() {
                return Err(bad(o, format!("vertex {k}: position {p} is not finite")));
            }
            positions.push(p);
            o += 12;
        }
        let mut radiosity = Vec::with_capacity(nv);
        for k in 0..nv {
            let c = Color::new(f32_at(o), f32_at(o + 4), f32_at(o + 8));
            if !(c.is_finite() && c.r >= 0.0 && c.g >= 0.0 && c.b >= 0.0) {
                return Err(bad(o, format!("vertex {k}: radiosity ({}, {}, {}) is not finite and ≥ 0", c.r, c.g, c.b)));
            }
            radiosity.push(c);
            o += 12;
        }
        let mut triangles = Vec::with_capacity(nt);
        for k in 0..nt {
            let t = [u32_at(o), u32_at(o + 4), u32_at(o + 8)];
            if let Some(&v) = t.iter().find(|&&v| v >= n_v) {
                return Err(bad(o, format!("triangle {k}: vertex index {v} is out of range ({nv} vertices)")));
            }
            triangles.push(t);
            o += 12;
        }
        let triangle_object = (0..nt).map(|k| u32_at(o + 4 * k)).collect();
        Ok(Solution {
            mesh: DisplayMesh { positions, radiosity, triangles, triangle_object },
            info: SolutionInfo {
                solver,
                n_patches: u32_at(16),
                n_elements: u32_at(20),
                iterations: u32_at(24),
                residual,
                converged,
            },
        })
    }

    /// The length in bytes of a file whose header is `header` (at least [`HEADER_BYTES`]
    /// bytes), from its counts; `None` unless the header is one this version reads (then
    /// [`Solution::from_bytes`] says why).
    #[must_use]
    pub fn file_len(header: &[u8]) -> Option<u64> {
        if header.len() < HEADER || &header[..MAGIC.len()] != MAGIC {
            return None;
        }
        let u32_at = |o: usize| u32::from_le_bytes(header[o..o + 4].try_into().expect("four bytes"));
        let (n_v, n_t) = (u32_at(36), u32_at(40));
        (u32_at(8) == FORMAT_VERSION && n_v <= MAX_FILE_ITEMS && n_t <= MAX_FILE_ITEMS)
            .then(|| HEADER as u64 + u64::from(n_v) * 24 + u64::from(n_t) * 16)
    }

    /// Reads a solution from `path`, bounded by the format's own limits: the header first, then
    /// exactly the bytes its counts imply (and one more, to see whether the file goes on), never
    /// more than [`MAX_FILE_BYTES`]; a regular file's length is checked against the header
    /// before the rest is read, and the buffer grows only with the bytes that arrive (a pipe or
    /// a device such as /dev/zero cannot make it allocate what it merely announces).
    ///
    /// # Errors
    /// [`RadiosityError::Io`] or [`RadiosityError::BadSolution`], naming the file.
    pub fn load(path: &Path) -> Result<Solution, RadiosityError> {
        use std::io::Read as _;
        let io = |source| RadiosityError::Io { action: "read", path: path.to_path_buf(), source };
        let file = std::fs::File::open(path).map_err(io)?;
        let regular_len = file.metadata().ok().filter(std::fs::Metadata::is_file).map(|m| m.len());
        let mut bytes = Vec::with_capacity(HEADER);
        let mut reader = file.take(HEADER as u64);
        reader.read_to_end(&mut bytes).map_err(io)?;
        let Some(expected) = Solution::file_len(&bytes) else {
            // Not a header this version reads: from_bytes names the problem.
            return Solution::from_bytes(&bytes, path).and_then(|_| unreachable_header(path));
        };
        if let Some(len) = regular_len
            && len != expected
        {
            return Err(RadiosityError::BadSolution {
                path: path.to_path_buf(),
                offset: len.min(expected),
                message: format!(
                    "the header announces {} vertices and {} triangles, {expected} bytes in all, but the file has {len}",
                    u32::from_le_bytes(bytes[36..40].try_into().expect("four bytes")),
                    u32::from_le_bytes(bytes[40..44].try_into().expect("four bytes")),
                ),
            });
        }
        let mut reader = reader.into_inner().take(expected + 1 - HEADER as u64);
        reader.read_to_end(&mut bytes).map_err(io)?;
        Solution::from_bytes(&bytes, path)
    }
}

/// [`Solution::file_len`] refused a header that [`Solution::from_bytes`] accepted: they check
/// the same things, so this is a bug, reported rather than trusted.
fn unreachable_header(path: &Path) -> Result<Solution, RadiosityError> {
    Err(RadiosityError::BadSolution {
        path: path.to_path_buf(),
        offset: 0,
        message: "the header is inconsistent (a bug in illum's reader)".into(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Solution {
        Solution {
            mesh: DisplayMesh {
                positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
                radiosity: vec![Color::new(0.1, 0.2, 0.3), Color::WHITE, Color::BLACK],
                triangles: vec![[0, 1, 2]],
                triangle_object: vec![7],
            },
            info: SolutionInfo {
                solver: Solver::Progressive,
                n_patches: 1,
                n_elements: 1,
                iterations: 12,
                residual: 0.004,
                converged: true,
            },
        }
    }

    #[test]
    fn round_trips_bit_for_bit() {
        let s = sample();
        let bytes = s.to_bytes();
        assert_eq!(bytes.len(), 44 + 3 * 24 + 16);
        assert_eq!(Solution::from_bytes(&bytes, Path::new("s")).unwrap(), s);
    }

    #[test]
    fn bad_files_name_the_byte_and_the_problem() {
        let good = sample().to_bytes();
        let err = |b: &[u8]| Solution::from_bytes(b, Path::new("sol.illumrad")).unwrap_err().to_string();
        assert_eq!(
            err(b"P6 1 1 255\n"),
            "sol.illumrad: byte 0: not an illum radiosity solution (the file does not start with `ILLUMRAD`)"
        );
        assert_eq!(err(&good[..20]), "sol.illumrad: byte 20: the file ends inside its 44-byte header");
        let mut b = good.clone();
        b[8] = 2;
        assert!(err(&b).contains("byte 8: format version 2 is not supported"));
        let mut b = good.clone();
        b[12] = 9;
        assert!(err(&b).contains("byte 12: unknown solver code 9"));
        let mut b = good.clone();
        b[36..40].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(err(&b).contains("byte 36: 4294967295 vertices is over the limit"));
        assert!(
            err(&good[..good.len() - 1])
                .contains("announces 3 vertices and 1 triangles, 132 bytes in all, but the file has 131")
        );
        let mut b = good.clone();
        b.push(0);
        assert!(err(&b).contains("but the file has 133"));
        // Triangle indices start after 44 + 72 bytes.
        let mut b = good.clone();
        b[116 + 4..116 + 8].copy_from_slice(&3u32.to_le_bytes());
        assert_eq!(err(&b), "sol.illumrad: byte 116: triangle 0: vertex index 3 is out of range (3 vertices)");
        let mut b = good.clone();
        b[44 + 36..44 + 40].copy_from_slice(&f32::NAN.to_le_bytes());
        assert!(err(&b).contains("byte 80: vertex 0: radiosity (NaN, 0.2, 0.3) is not finite and ≥ 0"), "{}", err(&b));
        let mut b = good;
        b[44..48].copy_from_slice(&f32::INFINITY.to_le_bytes());
        assert!(err(&b).contains("byte 44: vertex 0: position"));
    }

    #[test]
    fn issue_28_loading_reads_no_more_than_the_header_announces() {
        let dir = std::env::temp_dir().join(format!("illum-solution-load-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let good = sample().to_bytes();
        let path = dir.join("good.illumrad");
        std::fs::write(&path, &good).unwrap();
        assert_eq!(Solution::load(&path).unwrap(), sample());
        // A header announcing the most vertices the format allows, on a 44-byte file: refused by
        // the file's length before anything else is read.
        let mut huge = good[..44].to_vec();
        huge[36..40].copy_from_slice(&MAX_FILE_ITEMS.to_le_bytes());
        std::fs::write(&path, &huge).unwrap();
        let err = Solution::load(&path).unwrap_err().to_string();
        assert!(err.contains("byte 44: the header announces 268435456 vertices and 1 triangles"), "{err}");
        assert!(err.ends_with("but the file has 44"), "{err}");
        // A device that never ends: not a solution after 8 bytes.
        #[cfg(unix)]
        assert_eq!(
            Solution::load(Path::new("/dev/zero")).unwrap_err().to_string(),
            "/dev/zero: byte 0: not an illum radiosity solution (the file does not start with `ILLUMRAD`)"
        );
        // Truncated, or with bytes after: the length check names both sizes.
        std::fs::write(&path, &good[..good.len() - 3]).unwrap();
        assert!(Solution::load(&path).unwrap_err().to_string().contains("132 bytes in all, but the file has 129"));
        std::fs::write(&path, &good[..30]).unwrap();
        assert!(
            Solution::load(&path).unwrap_err().to_string().contains("byte 30: the file ends inside its 44-byte header")
        );
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn missing_files_are_named() {
        let err = Solution::load(Path::new("/nonexistent/dir/s.illumrad")).unwrap_err().to_string();
        assert_eq!(err, "cannot read /nonexistent/dir/s.illumrad");
    }
}
