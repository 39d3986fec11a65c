//! A tiny bitmap font for labels on contact sheets and diff images: 5×7 glyphs of ASCII 32–126
//! in a 6×8 cell, drawn by the author for illum, scaled by pixel replication.

use illum_core::{Color, Image};

/// Width of a glyph's ink in font pixels.
pub const GLYPH_WIDTH: u32 = 5;
/// Height of a glyph's ink in font pixels.
pub const GLYPH_HEIGHT: u32 = 7;
/// Horizontal advance from one character to the next, in font pixels (one column of spacing).
pub const ADVANCE: u32 = GLYPH_WIDTH + 1;
/// Height of a line of text, in font pixels (one row of spacing).
pub const LINE_HEIGHT: u32 = GLYPH_HEIGHT + 1;

/// Glyphs for ASCII 32 (space) to 126 (`~`): seven rows from the top, the five low bits of each
/// row from the left (bit 4 is the leftmost column).
const GLYPHS: [[u8; 7]; 95] = [
    [0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b00000], //  32 space
    [0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b00000, 0b00100], //  33 '!'
    [0b01010, 0b01010, 0b01010, 0b00000, 0b00000, 0b00000, 0b00000], //  34 '"'
    [0b01010, 0b01010, 0b11111, 0b01010, 0b11111, 0b01010, 0b01010], //  35 '#'
    [0b00100, 0b01111, 0b10100, 0b01110, 0b00101, 0b11110, 0b00100], //  36 '$'
    [0b11000, 0b11001, 0b00010, 0b00100, 0b01000, 0b10011, 0b00011], //  37 '%'
    [0b01100, 0b10010, 0b10100, 0b01000, 0b10101, 0b10010, 0b01101], //  38 '&'
    [0b00100, 0b00100, 0b01000, 0b00000, 0b00000, 0b00000, 0b00000], //  39 '\''
    [0b00010, 0b00100, 0b01000, 0b01000, 0b01000, 0b00100, 0b00010], //  40 '('
    [0b01000, 0b00100, 0b00010, 0b00010, 0b00010, 0b00100, 0b01000], //  41 ')'
    [0b00000, 0b00100, 0b10101, 0b01110, 0b10101, 0b00100, 0b00000], //  42 '*'
    [0b00000, 0b00100, 0b00100, 0b11111, 0b00100, 0b00100, 0b00000], //  43 '+'
    [0b00000, 0b00000, 0b00000, 0b00000, 0b01100, 0b00100, 0b01000], //  44 ','
    [0b00000, 0b00000, 0b00000, 0b11111, 0b00000, 0b00000, 0b00000], //  45 '-'
    [0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b01100, 0b01100], //  46 '.'
    [0b00000, 0b00001, 0b00010, 0b00100, 0b01000, 0b10000, 0b00000], //  47 '/'
    [0b01110, 0b10001, 0b10011, 0b10101, 0b11001, 0b10001, 0b01110], //  48 '0'
    [0b00100, 0b01100, 0b00100, 0b00100, 0b00100, 0b00100, 0b01110], //  49 '1'
    [0b01110, 0b10001, 0b00001, 0b00010, 0b00100, 0b01000, 0b11111], //  50 '2'
    [0b11111, 0b00010, 0b00100, 0b00010, 0b00001, 0b10001, 0b01110], //  51 '3'
    [0b00010, 0b00110, 0b01010, 0b10010, 0b11111, 0b00010, 0b00010], //  52 '4'
    [0b11111, 0b10000, 0b11110, 0b00001, 0b00001, 0b10001, 0b01110], //  53 '5'
    [0b00110, 0b01000, 0b10000, 0b11110, 0b10001, 0b10001, 0b01110], //  54 '6'
    [0b11111, 0b00001, 0b00010, 0b00100, 0b01000, 0b01000, 0b01000], //  55 '7'
    [0b01110, 0b10001, 0b10001, 0b01110, 0b10001, 0b10001, 0b01110], //  56 '8'
    [0b01110, 0b10001, 0b10001, 0b01111, 0b00001, 0b00010, 0b01100], //  57 '9'
    [0b00000, 0b01100, 0b01100, 0b00000, 0b01100, 0b01100, 0b00000], //  58 ':'
    [0b00000, 0b01100, 0b01100, 0b00000, 0b01100, 0b00100, 0b01000], //  59 ';'
    [0b00001, 0b00010, 0b00100, 0b01000, 0b00100, 0b00010, 0b00001], //  60 '<'
    [0b00000, 0b00000, 0b11111, 0b00000, 0b11111, 0b00000, 0b00000], //  61 '='
    [0b10000, 0b01000, 0b00100, 0b00010, 0b00100, 0b01000, 0b10000], //  62 '>'
    [0b01110, 0b10001, 0b00001, 0b00010, 0b00100, 0b00000, 0b00100], //  63 '?'
    [0b01110, 0b10001, 0b00001, 0b01101, 0b10101, 0b10101, 0b01110], //  64 '@'
    [0b01110, 0b10001, 0b10001, 0b11111, 0b10001, 0b10001, 0b10001], //  65 'A'
    [0b11110, 0b10001, 0b10001, 0b11110, 0b10001, 0b10001, 0b11110], //  66 'B'
    [0b01110, 0b10001, 0b10000, 0b10000, 0b10000, 0b10001, 0b01110], //  67 'C'
    [0b11100, 0b10010, 0b10001, 0b10001, 0b10001, 0b10010, 0b11100], //  68 'D'
    [0b11111, 0b10000, 0b10000, 0b11110, 0b10000, 0b10000, 0b11111], //  69 'E'
    [0b11111, 0b10000, 0b10000, 0b11110, 0b10000, 0b10000, 0b10000], //  70 'F'
    [0b01110, 0b10001, 0b10000, 0b10111, 0b10001, 0b10001, 0b01111], //  71 'G'
    [0b10001, 0b10001, 0b10001, 0b11111, 0b10001, 0b10001, 0b10001], //  72 'H'
    [0b01110, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b01110], //  73 'I'
    [0b00111, 0b00010, 0b00010, 0b00010, 0b00010, 0b10010, 0b01100], //  74 'J'
    [0b10001, 0b10010, 0b10100, 0b11000, 0b10100, 0b10010, 0b10001], //  75 'K'
    [0b10000, 0b10000, 0b10000, 0b10000, 0b10000, 0b10000, 0b11111], //  76 'L'
    [0b10001, 0b11011, 0b10101, 0b10101, 0b10001, 0b10001, 0b10001], //  77 'M'
    [0b10001, 0b10001, 0b11001, 0b10101, 0b10011, 0b10001, 0b10001], //  78 'N'
    [0b01110, 0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b01110], //  79 'O'
    [0b11110, 0b10001, 0b10001, 0b11110, 0b10000, 0b10000, 0b10000], //  80 'P'
    [0b01110, 0b10001, 0b10001, 0b10001, 0b10101, 0b10010, 0b01101], //  81 'Q'
    [0b11110, 0b10001, 0b10001, 0b11110, 0b10100, 0b10010, 0b10001], //  82 'R'
    [0b01111, 0b10000, 0b10000, 0b01110, 0b00001, 0b00001, 0b11110], //  83 'S'
    [0b11111, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100], //  84 'T'
    [0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b01110], //  85 'U'
    [0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b01010, 0b00100], //  86 'V'
    [0b10001, 0b10001, 0b10001, 0b10101, 0b10101, 0b10101, 0b01010], //  87 'W'
    [0b10001, 0b10001, 0b01010, 0b00100, 0b01010, 0b10001, 0b10001], //  88 'X'
    [0b10001, 0b10001, 0b01010, 0b00100, 0b00100, 0b00100, 0b00100], //  89 'Y'
    [0b11111, 0b00001, 0b00010, 0b00100, 0b01000, 0b10000, 0b11111], //  90 'Z'
    [0b01110, 0b01000, 0b01000, 0b01000, 0b01000, 0b01000, 0b01110], //  91 '['
    [0b00000, 0b10000, 0b01000, 0b00100, 0b00010, 0b00001, 0b00000], //  92 '\\'
    [0b01110, 0b00010, 0b00010, 0b00010, 0b00010, 0b00010, 0b01110], //  93 ']'
    [0b00100, 0b01010, 0b10001, 0b00000, 0b00000, 0b00000, 0b00000], //  94 '^'
    [0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b11111], //  95 '_'
    [0b01000, 0b00100, 0b00010, 0b00000, 0b00000, 0b00000, 0b00000], //  96 '`'
    [0b00000, 0b00000, 0b01110, 0b00001, 0b01111, 0b10001, 0b01111], //  97 'a'
    [0b10000, 0b10000, 0b10110, 0b11001, 0b10001, 0b10001, 0b11110], //  98 'b'
    [0b00000, 0b00000, 0b01110, 0b10000, 0b10000, 0b10001, 0b01110], //  99 'c'
    [0b00001, 0b00001, 0b01101, 0b10011, 0b10001, 0b10001, 0b01111], // 100 'd'
    [0b00000, 0b00000, 0b01110, 0b10001, 0b11111, 0b10000, 0b01110], // 101 'e'
    [0b00110, 0b01001, 0b01000, 0b11100, 0b01000, 0b01000, 0b01000], // 102 'f'
    [0b00000, 0b00000, 0b01111, 0b10001, 0b01111, 0b00001, 0b01110], // 103 'g'
    [0b10000, 0b10000, 0b10110, 0b11001, 0b10001, 0b10001, 0b10001], // 104 'h'
    [0b00100, 0b00000, 0b01100, 0b00100, 0b00100, 0b00100, 0b01110], // 105 'i'
    [0b00010, 0b00000, 0b00110, 0b00010, 0b00010, 0b10010, 0b01100], // 106 'j'
    [0b10000, 0b10000, 0b10010, 0b10100, 0b11000, 0b10100, 0b10010], // 107 'k'
    [0b01100, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b01110], // 108 'l'
    [0b00000, 0b00000, 0b11010, 0b10101, 0b10101, 0b10001, 0b10001], // 109 'm'
    [0b00000, 0b00000, 0b10110, 0b11001, 0b10001, 0b10001, 0b10001], // 110 'n'
    [0b00000, 0b00000, 0b01110, 0b10001, 0b10001, 0b10001, 0b01110], // 111 'o'
    [0b00000, 0b00000, 0b11110, 0b10001, 0b11110, 0b10000, 0b10000], // 112 'p'
    [0b00000, 0b00000, 0b01101, 0b10011, 0b01111, 0b00001, 0b00001], // 113 'q'
    [0b00000, 0b00000, 0b10110, 0b11001, 0b10000, 0b10000, 0b10000], // 114 'r'
    [0b00000, 0b00000, 0b01110, 0b10000, 0b01110, 0b00001, 0b11110], // 115 's'
    [0b01000, 0b01000, 0b11100, 0b01000, 0b01000, 0b01001, 0b00110], // 116 't'
    [0b00000, 0b00000, 0b10001, 0b10001, 0b10001, 0b10011, 0b01101], // 117 'u'
    [0b00000, 0b00000, 0b10001, 0b10001, 0b10001, 0b01010, 0b00100], // 118 'v'
    [0b00000, 0b00000, 0b10001, 0b10001, 0b10101, 0b10101, 0b01010], // 119 'w'
    [0b00000, 0b00000, 0b10001, 0b01010, 0b00100, 0b01010, 0b10001], // 120 'x'
    [0b00000, 0b00000, 0b10001, 0b10001, 0b01111, 0b00001, 0b01110], // 121 'y'
    [0b00000, 0b00000, 0b11111, 0b00010, 0b00100, 0b01000, 0b11111], // 122 'z'
    [0b00010, 0b00100, 0b00100, 0b01000, 0b00100, 0b00100, 0b00010], // 123 '{'
    [0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100], // 124 '|'
    [0b01000, 0b00100, 0b00100, 0b00010, 0b00100, 0b00100, 0b01000], // 125 '}'
    [0b00000, 0b00000, 0b01000, 0b10101, 0b00010, 0b00000, 0b00000], // 126 '~'
];

/// The rows of the glyph for `ch`; characters outside ASCII 32–126 show as `?`.
fn glyph(ch: char) -> &'static [u8; 7] {
    let code = ch as u32;
    let idx = if (32..=126).contains(&code) { code - 32 } else { '?' as u32 - 32 };
    &GLYPHS[idx as usize]
}

/// Width in image pixels of `text` drawn at `scale`, without the trailing spacing column.
#[must_use]
pub fn text_width(text: &str, scale: u32) -> u32 {
    let n = text.chars().count() as u32;
    (n * ADVANCE).saturating_sub(1) * scale
}

/// Draws `text` in `color` with its top-left corner at (`x`, `y`), each font pixel a
/// `scale × scale` block (`scale` 0 draws nothing). Parts outside the image are clipped, so
/// `x` and `y` may be negative. One line only: a newline shows as `?`, like any character
/// outside ASCII 32–126.
pub fn draw_text(image: &mut Image, x: i32, y: i32, text: &str, color: Color, scale: u32) {
    let s = i64::from(scale);
    let (w, h) = (i64::from(image.width), i64::from(image.height));
    for (i, ch) in text.chars().enumerate() {
        let left = i64::from(x) + i as i64 * i64::from(ADVANCE) * s;
        if left >= w {
            break;
        }
        for (row, bits) in glyph(ch).iter().enumerate() {
            for col in 0..GLYPH_WIDTH {
                if bits >> (GLYPH_WIDTH - 1 - col) & 1 == 0 {
                    continue;
                }
                let (px, py) = (left + i64::from(col) * s, i64::from(y) + row as i64 * s);
                for yy in py.max(0)..(py + s).min(h) {
                    for xx in px.max(0)..(px + s).min(w) {
                        image.set(xx as u32, yy as u32, color);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The image as rows of `#` (ink) and `.`, for comparing with hand-drawn glyphs.
    fn ascii_art(image: &Image) -> Vec<String> {
        (0..image.height)
            .map(|y| (0..image.width).map(|x| if image.get(x, y) == Color::WHITE { '#' } else { '.' }).collect())
            .collect()
    }

    #[test]
    fn draws_a_glyph_at_scale_one() {
        let mut image = Image::new(6, 8, Color::BLACK);
        draw_text(&mut image, 0, 0, "A", Color::WHITE, 1);
        let expected = [".###..", "#...#.", "#...#.", "#####.", "#...#.", "#...#.", "#...#.", "......"];
        assert_eq!(ascii_art(&image), expected);
    }

    #[test]
    fn scale_replicates_pixels_and_text_advances_by_six() {
        let mut image = Image::new(24, 14, Color::BLACK);
        draw_text(&mut image, 0, 0, "||", Color::WHITE, 2);
        // '|' is the middle column: font column 2 → image columns 4–5, then 16–17 for the second.
        let art = ascii_art(&image);
        assert_eq!(art[0], "....##..........##......");
        assert_eq!(art[13], "....##..........##......");
        assert_eq!(text_width("||", 2), 22);
        assert_eq!(text_width("", 3), 0);
    }

    #[test]
    fn clips_at_every_border_and_maps_unknown_characters_to_question_mark() {
        let mut image = Image::new(4, 4, Color::BLACK);
        draw_text(&mut image, -2, -3, "Hi", Color::WHITE, 1);
        draw_text(&mut image, 3, 3, "WWW", Color::WHITE, 5);
        draw_text(&mut image, i32::MIN, i32::MAX, "x", Color::WHITE, u32::MAX);
        let mut a = Image::new(6, 8, Color::BLACK);
        let mut b = Image::new(6, 8, Color::BLACK);
        draw_text(&mut a, 0, 0, "é", Color::WHITE, 1);
        draw_text(&mut b, 0, 0, "?", Color::WHITE, 1);
        assert_eq!(a, b);
    }

    #[test]
    fn every_printable_glyph_has_ink_except_space_and_fits_five_columns() {
        for (idx, rows) in GLYPHS.iter().enumerate() {
            let ink = rows.iter().any(|&r| r != 0);
            assert_eq!(ink, idx != 0, "glyph {}", idx + 32);
            assert!(rows.iter().all(|&r| r < 1 << GLYPH_WIDTH), "glyph {}", idx + 32);
        }
    }
}
