//! Render-farm parts: the accumulator of one region of the image and one range of sample
//! indices, under a header that says which render it belongs to, and the [`Assembly`] of parts
//! into the accumulator of the whole image.
//!
//! A part is what `illum render --region / --tile / --spp-range` writes and `illum merge` reads
//! (docs/farm.md). Its format, version 1, is a short text header, then the exact fixed-point
//! sums of [`Accumulator::encode`] for the region alone:
//!
//! ```text
//! illum-part 1
//! size 64 64                  the whole image, width and height
//! region 0 16 64 20           x0 y0 x1 y1: the pixels x0 ≤ x < x1, y0 ≤ y < y1
//! samples 0 16                sample indices a ≤ s < b of every pixel of the region
//! seed 0
//! depth 64
//! fingerprint 0123456789abcdef   FNV-1a of the scene and the tracer's options
//! tile 4 16                   optional: tile i of n (`--tile i/n`)
//! payload 7184 89abcdef01234567  bytes that follow, and their FNV-1a
//!                             (an empty line ends the header)
//! illumac1 …                  Accumulator::encode of the region: 16 + 28 bytes a pixel
//! ```

use std::fmt::Write as _;
use std::io::{BufRead, Read, Write};
use std::ops::Range;

use illum_scene::Scene;

use crate::accumulator::{Accumulator, DecodeError, Region};
use crate::integrator::PathTracer;

/// The first line of a part file (format version 1).
pub const PART_MAGIC: &str = "illum-part 1";

/// The most header lines and bytes a line a reader accepts before it gives up on a file.
const MAX_HEADER_LINES: usize = 16;
const MAX_LINE_BYTES: usize = 256;

/// 64-bit FNV-1a, a fixed, documented hash (unlike std's `DefaultHasher`, whose algorithm may
/// change between Rust releases), so that parts made by different builds can be compared.
#[derive(Clone, Copy, Debug)]
pub struct Fnv1a(u64);

impl Default for Fnv1a {
    fn default() -> Fnv1a {
        Fnv1a(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv1a {
    /// Adds `bytes`.
    pub fn update(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
        }
    }

    /// The hash so far.
    #[must_use]
    pub fn finish(self) -> u64 {
        self.0
    }
}

impl std::fmt::Write for Fnv1a {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        self.update(s.as_bytes());
        Ok(())
    }
}

impl PathTracer {
    /// A fingerprint of everything the image depends on besides the region and the sample
    /// range: the scene (camera, size, lights, materials, every vertex) and this tracer's
    /// options other than `spp`. Parts merge only when their fingerprints agree.
    ///
    /// It hashes the scene's `Debug` text, which prints every float exactly (shortest
    /// round-trip form), streamed through [`Fnv1a`] without building the string.
    #[must_use]
    pub fn fingerprint(&self, scene: &Scene) -> u64 {
        let mut h = Fnv1a::default();
        let opts = PathTracer { spp: 0, ..self.clamped() };
        let _ = write!(h, "{opts:?}\n{scene:?}");
        h.finish()
    }
}

/// Which render a part belongs to and which samples of which pixels it holds.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PartHeader {
    /// Width of the whole image.
    pub width: u32,
    /// Height of the whole image.
    pub height: u32,
    /// The pixels the part holds, inside the image, not empty.
    pub region: Region,
    /// The sample indices it holds for each of them, not empty.
    pub samples: Range<u32>,
    /// The tracer's seed.
    pub seed: u64,
    /// The tracer's depth limit.
    pub max_depth: u32,
    /// [`PathTracer::fingerprint`] of the render.
    pub fingerprint: u64,
    /// Tile i of n, when the part was asked for as a tile.
    pub tile: Option<(u32, u32)>,
}

/// A part: its header and the accumulator of its region (of the region's size).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Part {
    /// What the part is.
    pub header: PartHeader,
    /// The sums and counts of the region's pixels, the region's top left pixel first.
    pub accumulator: Accumulator,
}

/// A part file that cannot be read back.
#[derive(Debug, thiserror::Error)]
pub enum PartError {
    /// Reading failed or the file ends early.
    #[error("cannot read the part (truncated?)")]
    Io(#[from] std::io::Error),
    /// The first line is not [`PART_MAGIC`].
    #[error("not an illum part file (no `{PART_MAGIC}` first line)")]
    NotAPart,
    /// A header line is malformed, unknown, repeated or missing, or its values are
    /// inconsistent.
    #[error("header line {line}: {message}")]
    Header {
        /// 1-based line number (the line after the header for a missing key).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The data after the header is not what the header says.
    #[error("{0}")]
    Payload(String),
    /// The accumulator itself cannot be decoded.
    #[error("the accumulator cannot be decoded")]
    Accumulator(#[from] DecodeError),
}

impl Part {
    /// The part of `header.region` cut out of `whole`, an accumulator of the whole image (as
    /// [`PathTracer::accumulate`] returns it), or `None` when the region is not inside it.
    #[must_use]
    pub fn cut(header: PartHeader, whole: &Accumulator) -> Option<Part> {
        let accumulator = whole.crop(header.region)?;
        Some(Part { header, accumulator })
    }

    /// Writes the part in the format of the module documentation.
    ///
    /// # Errors
    ///
    /// What `w` returns.
    pub fn encode(&self, mut w: impl Write) -> std::io::Result<()> {
        let mut payload = Vec::new();
        self.accumulator.encode(&mut payload)?;
        let mut hash = Fnv1a::default();
        hash.update(&payload);
        let h = &self.header;
        let Region { x0, y0, x1, y1 } = h.region;
        let mut text = format!(
            "{PART_MAGIC}\nsize {} {}\nregion {x0} {y0} {x1} {y1}\nsamples {} {}\nseed {}\ndepth {}\nfingerprint {:016x}\n",
            h.width, h.height, h.samples.start, h.samples.end, h.seed, h.max_depth, h.fingerprint
        );
        if let Some((i, n)) = h.tile {
            let _ = writeln!(text, "tile {i} {n}");
        }
        let _ = writeln!(text, "payload {} {:016x}\n", payload.len(), hash.finish());
        w.write_all(text.as_bytes())?;
        w.write_all(&payload)
    }

    /// Reads what [`Part::encode`] wrote, checking the header's values against each other
    /// and against illum's image limits, the payload's length and hash, and that every pixel
    /// of the region holds exactly the header's number of samples; nothing may follow.
    ///
    /// # Errors
    ///
    /// [`PartError`], saying what is wrong and, for the header, on which line.
    pub fn decode(mut r: impl BufRead) -> Result<Part, PartError> {
        let mut fields: Vec<(usize, String, Vec<u64>)> = Vec::new();
        let mut raw = Vec::new();
        let mut n = 0;
        loop {
            raw.clear();
            n += 1;
            // Bytes, not a String: a binary file (a PNG given by mistake) is "not a part", not
            // a read error.
            let read = (&mut r).take(MAX_LINE_BYTES as u64).read_until(b'\n', &mut raw)?;
            if n == 1 {
                if raw.strip_suffix(b"\n") != Some(PART_MAGIC.as_bytes()) {
                    return Err(PartError::NotAPart);
                }
                continue;
            }
            let bad = |message: String| PartError::Header { line: n, message };
            if read == 0 || !raw.ends_with(b"\n") {
                return Err(bad(format!("the line is cut off or longer than {MAX_LINE_BYTES} bytes")));
            }
            let text = std::str::from_utf8(&raw[..raw.len() - 1]).map_err(|_| bad("the line is not text".into()))?;
            if text.is_empty() {
                break;
            }
            if n > MAX_HEADER_LINES {
                return Err(bad(format!("more than {MAX_HEADER_LINES} header lines")));
            }
            let mut words = text.split(' ');
            let key = words.next().unwrap_or_default().to_owned();
            let hex = matches!(key.as_str(), "fingerprint" | "payload");
            let values = words
                .enumerate()
                .map(|(k, w)| {
                    let v = if hex && (key == "fingerprint" || k == 1) {
                        u64::from_str_radix(w, 16)
                    } else {
                        w.parse::<u64>()
                    };
                    v.map_err(|_| bad(format!("`{w}` in `{text}` is not a number")))
                })
                .collect::<Result<Vec<_>, _>>()?;
            if fields.iter().any(|(_, k, _)| *k == key) {
                return Err(bad(format!("`{key}` is repeated")));
            }
            fields.push((n, key, values));
        }
        let end = n;
        let get = |key: &str, arity: usize| -> Result<(usize, Vec<u64>), PartError> {
            match fields.iter().find(|(_, k, _)| k == key) {
                None => Err(PartError::Header { line: end, message: format!("no `{key}` line") }),
                Some((l, _, v)) if v.len() != arity => Err(PartError::Header {
                    line: *l,
                    message: format!("`{key}` takes {arity} value{}", if arity == 1 { "" } else { "s" }),
                }),
                Some((l, _, v)) => Ok((*l, v.clone())),
            }
        };
        const KNOWN: [&str; 8] = ["size", "region", "samples", "seed", "depth", "fingerprint", "tile", "payload"];
        if let Some((l, k, _)) = fields.iter().find(|(_, k, _)| !KNOWN.contains(&k.as_str())) {
            return Err(PartError::Header { line: *l, message: format!("unknown key `{k}`") });
        }
        let u32_of = |l: usize, v: u64| {
            u32::try_from(v).map_err(|_| PartError::Header { line: l, message: format!("{v} is out of range") })
        };
        let (l, size) = get("size", 2)?;
        let (width, height) = (u32_of(l, size[0])?, u32_of(l, size[1])?);
        let side = 1..=illum_scene::MAX_IMAGE_SIDE;
        if !side.contains(&width)
            || !side.contains(&height)
            || u64::from(width) * u64::from(height) > illum_scene::MAX_IMAGE_PIXELS
        {
            return Err(PartError::Header { line: l, message: format!("size {width}x{height} is out of range") });
        }
        let (l, r4) = get("region", 4)?;
        let region =
            Region { x0: u32_of(l, r4[0])?, y0: u32_of(l, r4[1])?, x1: u32_of(l, r4[2])?, y1: u32_of(l, r4[3])? };
        if region.x0 >= region.x1 || region.y0 >= region.y1 || region.x1 > width || region.y1 > height {
            return Err(PartError::Header {
                line: l,
                message: format!(
                    "region {},{},{},{} is empty or not inside the {width}x{height} image",
                    region.x0, region.y0, region.x1, region.y1
                ),
            });
        }
        let (l, s) = get("samples", 2)?;
        let samples = u32_of(l, s[0])?..u32_of(l, s[1])?;
        if samples.is_empty() {
            return Err(PartError::Header {
                line: l,
                message: format!("sample range {}..{} is empty", samples.start, samples.end),
            });
        }
        let seed = get("seed", 1)?.1[0];
        let (l, d) = get("depth", 1)?;
        let max_depth = u32_of(l, d[0])?;
        let fingerprint = get("fingerprint", 1)?.1[0];
        let tile = match fields.iter().find(|(_, k, _)| k == "tile") {
            None => None,
            Some(_) => {
                let (l, t) = get("tile", 2)?;
                let (i, n) = (u32_of(l, t[0])?, u32_of(l, t[1])?);
                if Region::tile(width, height, i, n) != Some(region) {
                    return Err(PartError::Header {
                        line: l,
                        message: format!("tile {i}/{n} of a {width}x{height} image is not the region of the part"),
                    });
                }
                Some((i, n))
            }
        };
        let (l, p) = get("payload", 2)?;
        let expected = 16 + 28 * region.n_pixels();
        if p[0] != expected {
            return Err(PartError::Header {
                line: l,
                message: format!(
                    "payload of {} bytes; a region of {} pixels takes {expected}",
                    p[0],
                    region.n_pixels()
                ),
            });
        }
        // Read what is there, up to the announced length, rather than allocate that length
        // first: a short file claiming a huge region must not make the reader take gigabytes
        // (issue 28). The buffer grows with the bytes that arrive.
        let mut payload = Vec::new();
        (&mut r).take(expected).read_to_end(&mut payload)?;
        if payload.len() as u64 != expected {
            return Err(PartError::Payload(format!("the data ends after {} of its {expected} bytes", payload.len())));
        }
        let mut hash = Fnv1a::default();
        hash.update(&payload);
        if hash.finish() != p[1] {
            return Err(PartError::Payload("the data does not match its hash (damaged file?)".into()));
        }
        if r.read(&mut [0u8; 1])? != 0 {
            return Err(PartError::Payload(format!("bytes follow the {expected} bytes of data")));
        }
        let accumulator = Accumulator::decode(payload.as_slice())?;
        let (w, h) = (region.x1 - region.x0, region.y1 - region.y0);
        if (accumulator.width(), accumulator.height()) != (w, h) {
            return Err(PartError::Payload(format!(
                "the accumulator is {}x{}, the region {w}x{h}",
                accumulator.width(),
                accumulator.height()
            )));
        }
        let per_pixel = samples.end - samples.start;
        if let Some(i) = accumulator.counts().iter().position(|&c| c != per_pixel) {
            let (x, y) = (region.x0 + i as u32 % w, region.y0 + i as u32 / w);
            return Err(PartError::Payload(format!(
                "pixel ({x}, {y}) holds {} samples, not the {per_pixel} of samples {}..{}",
                accumulator.counts()[i],
                samples.start,
                samples.end
            )));
        }
        let header = PartHeader { width, height, region, samples, seed, max_depth, fingerprint, tile };
        Ok(Part { header, accumulator })
    }
}

/// Parts that do not assemble into one image; each variant names the parts involved.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum AssembleError {
    /// A part belongs to another render than the first one.
    #[error("{part}: {what}, not {first_value} as in {first}; it is a part of another render")]
    Mismatch {
        /// The part.
        part: String,
        /// What differs, with this part's value.
        what: String,
        /// The first part's value.
        first_value: String,
        /// The first part.
        first: String,
    },
    /// Two parts hold some of the same samples of the same pixels.
    #[error("{part} overlaps {other}: both hold samples {samples} of pixels {region}")]
    Overlap {
        /// The later part.
        part: String,
        /// The earlier one.
        other: String,
        /// The common samples, `a..b`.
        samples: String,
        /// The common pixels, `x0,y0,x1,y1`.
        region: String,
    },
    /// Some pixel lacks some of the samples 0..n that others have (n the largest sample end).
    #[error("parts are missing: {0}")]
    Missing(String),
    /// No parts at all.
    #[error("no parts to merge")]
    Empty,
}

/// Parts being assembled into the accumulator of a whole image.
///
/// Every part must come from the same render (size, seed, depth and fingerprint); no two may
/// hold the same sample of the same pixel; at the end every pixel must hold the samples
/// 0..n, n being the largest sample index any part ends with. Then the accumulator equals the
/// one a single run of n samples per pixel makes, bit for bit, since its sums are integers.
#[derive(Debug, Default)]
pub struct Assembly {
    first: Option<(String, PartHeader)>,
    placed: Vec<(String, Region, Range<u32>)>,
    accumulator: Option<Accumulator>,
}

impl Assembly {
    /// No parts yet.
    #[must_use]
    pub fn new() -> Assembly {
        Assembly::default()
    }

    /// Adds `part`, called `name` in errors (its file name).
    ///
    /// # Errors
    ///
    /// [`AssembleError::Mismatch`] or [`AssembleError::Overlap`]; the assembly is unchanged.
    pub fn add(&mut self, name: &str, part: &Part) -> Result<(), AssembleError> {
        let h = &part.header;
        if let Some((first_name, f)) = &self.first {
            let mismatch = |what: &str, this: String, first: String| AssembleError::Mismatch {
                part: name.to_owned(),
                what: format!("{what} {this}"),
                first_value: first,
                first: first_name.clone(),
            };
            if (h.width, h.height) != (f.width, f.height) {
                return Err(mismatch("size", format!("{}x{}", h.width, h.height), format!("{}x{}", f.width, f.height)));
            }
            if h.seed != f.seed {
                return Err(mismatch("seed", h.seed.to_string(), f.seed.to_string()));
            }
            if h.max_depth != f.max_depth {
                return Err(mismatch("depth", h.max_depth.to_string(), f.max_depth.to_string()));
            }
            if h.fingerprint != f.fingerprint {
                return Err(mismatch(
                    "scene or options fingerprint",
                    format!("{:016x}", h.fingerprint),
                    format!("{:016x}", f.fingerprint),
                ));
            }
        }
        for (other, region, samples) in &self.placed {
            let common = intersect(*region, h.region);
            let s = samples.start.max(h.samples.start)..samples.end.min(h.samples.end);
            if let Some(c) = common.filter(|_| !s.is_empty()) {
                return Err(AssembleError::Overlap {
                    part: name.to_owned(),
                    other: other.clone(),
                    samples: format!("{}..{}", s.start, s.end),
                    region: format!("{},{},{},{}", c.x0, c.y0, c.x1, c.y1),
                });
            }
        }
        let acc = self.accumulator.get_or_insert_with(|| Accumulator::new(h.width, h.height));
        acc.merge_at(h.region.x0, h.region.y0, &part.accumulator)
            .expect("a decoded part's region lies inside its image, whose size the first part fixed");
        if self.first.is_none() {
            self.first = Some((name.to_owned(), h.clone()));
        }
        self.placed.push((name.to_owned(), h.region, h.samples.clone()));
        Ok(())
    }

    /// The accumulator of the whole image and the number of samples per pixel.
    ///
    /// # Errors
    ///
    /// [`AssembleError::Empty`] without parts; [`AssembleError::Missing`] when some pixel lacks
    /// samples, naming the first such pixel, the samples it lacks and, for parts made with
    /// `--tile i/n`, the tiles not complete.
    pub fn finish(self) -> Result<(Accumulator, u32), AssembleError> {
        let (Some(acc), Some((_, first))) = (self.accumulator, self.first) else {
            return Err(AssembleError::Empty);
        };
        let n = self.placed.iter().map(|(_, _, s)| s.end).max().unwrap_or(0);
        let w = acc.width();
        let Some(i) = acc.counts().iter().position(|&c| c != n) else {
            return Ok((acc, n));
        };
        let (x, y) = (i as u32 % w, i as u32 / w);
        let mut have: Vec<Range<u32>> = self
            .placed
            .iter()
            .filter(|(_, r, _)| (r.x0..r.x1).contains(&x) && (r.y0..r.y1).contains(&y))
            .map(|(_, _, s)| s.clone())
            .collect();
        have.sort_by_key(|s| s.start);
        let mut lacks = Vec::new();
        let mut at = 0;
        for s in &have {
            if s.start > at {
                lacks.push(format!("{at}..{}", s.start));
            }
            at = at.max(s.end);
        }
        if at < n {
            lacks.push(format!("{at}..{n}"));
        }
        let mut message = format!("pixel ({x}, {y}) lacks samples {} of 0..{n}", lacks.join(", "));
        if let Some((_, n_tiles)) = first.tile {
            let incomplete: Vec<String> = (0..n_tiles)
                .filter(|&t| {
                    Region::tile(first.width, first.height, t, n_tiles)
                        .is_some_and(|r| (r.y0..r.y1).any(|y| (r.x0..r.x1).any(|x| acc.samples(x, y) != n)))
                })
                .map(|t| t.to_string())
                .collect();
            let _ = write!(message, "; tiles of {n_tiles} not complete: {}", incomplete.join(", "));
        }
        Err(AssembleError::Missing(message))
    }
}

/// The common pixels of two regions, if any.
fn intersect(a: Region, b: Region) -> Option<Region> {
    let r = Region { x0: a.x0.max(b.x0), y0: a.y0.max(b.y0), x1: a.x1.min(b.x1), y1: a.y1.min(b.y1) };
    (r.x0 < r.x1 && r.y0 < r.y1).then_some(r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use illum_core::Color;

    /// A part of a 6×4 image, every sample of pixel (x, y) worth x + 10y + s/100.
    fn part(region: Region, samples: Range<u32>, tile: Option<(u32, u32)>) -> Part {
        let mut whole = Accumulator::new(6, 4);
        for y in region.y0..region.y1 {
            for x in region.x0..region.x1 {
                for s in samples.clone() {
                    whole.add(x, y, Color::splat(x as f32 + 10.0 * y as f32 + s as f32 / 100.0));
                }
            }
        }
        let header =
            PartHeader { width: 6, height: 4, region, samples, seed: 7, max_depth: 5, fingerprint: 0x1234, tile };
        Part::cut(header, &whole).expect("inside")
    }

    fn bytes(p: &Part) -> Vec<u8> {
        let mut b = Vec::new();
        p.encode(&mut b).expect("into memory");
        b
    }

    #[test]
    fn a_part_reads_back_exactly_and_its_header_is_text() {
        let p = part(Region::tile(6, 4, 1, 2).expect("i < n"), 3..5, Some((1, 2)));
        let b = bytes(&p);
        let text = String::from_utf8_lossy(&b[..b.windows(2).position(|w| w == b"\n\n").expect("header end")]);
        assert!(text.starts_with("illum-part 1\nsize 6 4\nregion 0 2 6 4\nsamples 3 5\nseed 7\n"), "{text}");
        assert_eq!(Part::decode(b.as_slice()).expect("reads back"), p);
    }

    #[test]
    fn damaged_parts_are_rejected_with_the_reason() {
        let p = part(Region { x0: 1, y0: 1, x1: 3, y1: 2 }, 0..2, None);
        let good = bytes(&p);
        let err = |b: &[u8]| Part::decode(b).expect_err("damaged").to_string();
        assert!(err(b"PNG").contains("not an illum part"));
        assert!(err(b"\x89PNG\r\n\x1a\n\0\0\xff").contains("not an illum part"));
        assert_eq!(err(b"illum-part 1\nsize 6 4"), "header line 2: the line is cut off or longer than 256 bytes");
        assert_eq!(err(b"illum-part 1\nsize \xff\n"), "header line 2: the line is not text");
        assert!(err(&good[..good.len() - 1]).contains("the data ends after 71 of its 72 bytes"));
        let mut longer = good.clone();
        longer.push(0);
        assert!(err(&longer).contains("bytes follow"));
        let mut flipped = good.clone();
        *flipped.last_mut().expect("not empty") ^= 1;
        assert!(err(&flipped).contains("hash"));
        let head = good.windows(2).position(|w| w == b"\n\n").expect("header end") + 2;
        let text = std::str::from_utf8(&good[..head]).expect("the header is text");
        let edit = |from: &str, to: &str| {
            let mut b = text.replacen(from, to, 1).into_bytes();
            b.extend_from_slice(&good[head..]);
            err(&b)
        };
        assert_eq!(
            edit("region 1 1 3 2", "region 1 1 9 2"),
            "header line 3: region 1,1,9,2 is empty or not inside the 6x4 image"
        );
        assert_eq!(edit("samples 0 2", "samples 2 2"), "header line 4: sample range 2..2 is empty");
        assert_eq!(edit("seed 7", "seed x"), "header line 5: `x` in `seed x` is not a number");
        assert_eq!(edit("depth 5\n", "depth 5\ncolour 3\n"), "header line 7: unknown key `colour`");
        assert_eq!(edit("seed 7\n", ""), "header line 8: no `seed` line");
        assert_eq!(edit("depth 5\n", "depth 5\ndepth 5\n"), "header line 7: `depth` is repeated");
        assert!(edit("samples 0 2", "samples 0 3").contains("pixel (1, 1) holds 2 samples, not the 3"));
        assert!(
            edit("region 1 1 3 2", "region 1 1 3 3").contains("payload of 72 bytes; a region of 4 pixels takes 128")
        );
        assert!(edit("size 6 4\n", "size 6 4\ntile 0 2\n").contains("tile 0/2 of a 6x4 image is not the region"));
    }

    #[test]
    fn issue_28_a_short_part_claiming_a_huge_region_is_refused_for_its_length() {
        // 8192 × 8192 pixels announce 1.88 GB of payload; the file holds 40 bytes of it.
        let header = format!(
            "{PART_MAGIC}\nsize 8192 8192\nregion 0 0 8192 8192\nsamples 0 1\nseed 0\ndepth 5\n\
             fingerprint 0\npayload {} 0\n\n",
            16 + 28 * 8192u64 * 8192
        );
        let mut b = header.into_bytes();
        b.extend_from_slice(&[0; 40]);
        assert_eq!(
            Part::decode(b.as_slice()).expect_err("short").to_string(),
            "the data ends after 40 of its 1879048208 bytes"
        );
        // The accumulator's own decoder: a header claiming 8192 × 8192 on 16 bytes.
        let mut acc = b"illumac1".to_vec();
        acc.extend_from_slice(&8192u32.to_le_bytes());
        acc.extend_from_slice(&8192u32.to_le_bytes());
        assert!(Accumulator::decode(acc.as_slice()).is_err());
    }

    #[test]
    fn tiles_and_sample_ranges_assemble_into_the_single_run() {
        let single = part(Region::full(6, 4), 0..4, None);
        let mut a = Assembly::new();
        // Tile 0 in one range, tile 1 in two, added in a scrambled order.
        a.add("t1b", &part(Region::tile(6, 4, 1, 2).expect("i < n"), 1..4, Some((1, 2)))).expect("fits");
        a.add("t0", &part(Region::tile(6, 4, 0, 2).expect("i < n"), 0..4, Some((0, 2)))).expect("fits");
        a.add("t1a", &part(Region::tile(6, 4, 1, 2).expect("i < n"), 0..1, Some((1, 2)))).expect("fits");
        let (acc, n) = a.finish().expect("complete");
        assert_eq!(n, 4);
        assert_eq!(acc, single.accumulator);
    }

    #[test]
    fn mismatched_overlapping_and_missing_parts_are_named() {
        let t = |i, s: Range<u32>| part(Region::tile(6, 4, i, 4).expect("i < n"), s, Some((i, 4)));
        let mut a = Assembly::new();
        a.add("a.illumpart", &t(0, 0..4)).expect("first");
        let mut other = t(1, 0..4);
        other.header.seed = 8;
        assert_eq!(
            a.add("b.illumpart", &other).expect_err("another seed").to_string(),
            "b.illumpart: seed 8, not 7 as in a.illumpart; it is a part of another render"
        );
        other.header.seed = 7;
        other.header.fingerprint = 1;
        assert!(a.add("b.illumpart", &other).expect_err("another scene").to_string().contains("fingerprint"));
        let over = part(Region { x0: 2, y0: 0, x1: 4, y1: 2 }, 3..6, None);
        assert_eq!(
            a.add("c.illumpart", &over).expect_err("overlap").to_string(),
            "c.illumpart overlaps a.illumpart: both hold samples 3..4 of pixels 2,0,4,1"
        );
        a.add("d.illumpart", &t(2, 0..2)).expect("fits");
        a.add("e.illumpart", &t(3, 2..4)).expect("fits");
        assert_eq!(
            a.finish().expect_err("incomplete").to_string(),
            "parts are missing: pixel (0, 1) lacks samples 0..4 of 0..4; tiles of 4 not complete: 1, 2, 3"
        );
        assert_eq!(Assembly::new().finish().expect_err("empty"), AssembleError::Empty);
    }

    #[test]
    fn fnv1a_matches_its_published_values() {
        let h = |s: &str| {
            let mut f = Fnv1a::default();
            f.update(s.as_bytes());
            f.finish()
        };
        assert_eq!(h(""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(h("a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(h("foobar"), 0x8594_4171_f739_67e8);
    }
}
