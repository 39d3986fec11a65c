//! The lecture's "Rendering Options" slide (6.5) as one image: five panels side by side, each
//! labelled underneath, under a title line.

use illum_core::{Color, Image};
use illum_imageio::font::{LINE_HEIGHT, draw_text, text_width};
use illum_scene::ShadingMode;

/// The panels in the lecture's order, with their labels.
pub const PANELS: [(ShadingMode, &str); 5] = [
    (ShadingMode::Wireframe, "wireframe"),
    (ShadingMode::Ambient, "ambient"),
    (ShadingMode::Flat, "flat"),
    (ShadingMode::Gouraud, "Gouraud"),
    (ShadingMode::Phong, "Phong"),
];

/// Around and between the panels.
const BACKGROUND: Color = Color::splat(0.15);
/// Title and labels.
const INK: Color = Color::splat(0.9);

/// The geometry of a sheet of `n` panels of `width × height`: text scale and margin grow with the
/// panel so that labels stay legible on large panels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layout {
    /// Panel width.
    pub panel_width: u32,
    /// Panel height.
    pub panel_height: u32,
    /// Number of panels.
    pub n_panels: u32,
    /// Font scale: font pixels are `scale × scale` image pixels.
    pub scale: u32,
    /// Margin around and between panels, in pixels.
    pub margin: u32,
}

impl Layout {
    /// The layout for `n_panels` panels of `width × height`.
    #[must_use]
    pub fn new(width: u32, height: u32, n_panels: u32) -> Layout {
        let scale = (width.min(height) / 128).clamp(1, 4);
        Layout { panel_width: width, panel_height: height, n_panels, scale, margin: 4 * scale }
    }

    fn text_height(&self) -> u32 {
        LINE_HEIGHT * self.scale
    }

    /// Top of the panels: below the title line.
    fn panels_top(&self) -> u32 {
        self.margin + self.text_height() + self.margin
    }

    /// Left edge of panel `i`.
    fn panel_left(&self, i: u32) -> u32 {
        self.margin + i * (self.panel_width + self.margin)
    }

    /// Width and height of the whole sheet, as u64 so that the caller can check the limits.
    #[must_use]
    pub fn size(&self) -> (u64, u64) {
        let (w, h, m) = (u64::from(self.panel_width), u64::from(self.panel_height), u64::from(self.margin));
        let n = u64::from(self.n_panels);
        (n * w + (n + 1) * m, u64::from(self.panels_top()) + h + m + u64::from(self.text_height()) + m)
    }

    /// Composes the sheet: `title` at the top left, `panels` (image and label) left to right, each
    /// label centred under its panel. Text too long for its place is clipped.
    #[must_use]
    pub fn compose(&self, title: &str, panels: &[(Image, &str)]) -> Image {
        let (w, h) = self.size();
        let mut sheet = Image::new(w as u32, h as u32, BACKGROUND);
        let m = self.margin as i32;
        draw_text(&mut sheet, m, m, title, INK, self.scale);
        let label_top = (self.panels_top() + self.panel_height + self.margin) as i32;
        for (i, (panel, label)) in panels.iter().enumerate() {
            let left = self.panel_left(i as u32);
            sheet.blit(panel, left, self.panels_top());
            let indent = (i64::from(self.panel_width) - i64::from(text_width(label, self.scale))) / 2;
            draw_text(&mut sheet, left as i32 + indent as i32, label_top, label, INK, self.scale);
        }
        sheet
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_of_five_64_pixel_panels() {
        let layout = Layout::new(64, 64, 5);
        assert_eq!((layout.scale, layout.margin), (1, 4));
        // 5·64 + 6·4 wide; 4 + 8 + 4 (title) + 64 + 4 + 8 + 4 (labels) high.
        assert_eq!(layout.size(), (344, 96));
        assert_eq!(Layout::new(512, 300, 5).scale, 2);
        assert_eq!(Layout::new(4096, 4096, 5).scale, 4);
    }

    #[test]
    fn panels_land_in_their_places_and_text_is_drawn() {
        let layout = Layout::new(64, 64, 5);
        let panels: Vec<(Image, &str)> =
            (0..5).map(|i| (Image::new(64, 64, Color::splat(i as f32 / 10.0)), PANELS[i].1)).collect();
        let sheet = layout.compose("TITLE", &panels);
        assert_eq!((sheet.width, sheet.height), (344, 96));
        // Panel 2 spans x 140..204, y 16..80.
        assert_eq!(sheet.get(140, 16), Color::splat(0.2));
        assert_eq!(sheet.get(203, 79), Color::splat(0.2));
        assert_eq!(sheet.get(139, 16), BACKGROUND);
        // 'T' starts with a full top row at the margin.
        assert!((4..9).all(|x| sheet.get(x, 4) == INK));
        // "flat" (23 pixels wide) is centred under panel 2: x = 140 + 20 = 160, y = 84.
        let label_ink = (160..183).any(|x| (84..91).any(|y| sheet.get(x, y) == INK));
        assert!(label_ink);
        assert!((84..91).all(|y| sheet.get(159, y) == BACKGROUND));
    }
}
