//! Text over the image: a panel at the bottom of the window holding a diagnostic (the text
//! `raytracer check` prints, box-drawing characters included), drawn into the RGBA pixels with
//! an 8×8 bitmap font. The image above the panel is left as it is.

use font8x8::UnicodeFonts;

/// Pixels per glyph, both ways.
const GLYPH: usize = 8;
/// Space around the text.
const MARGIN: usize = 4;
const TEXT: [u8; 3] = [255, 214, 214];
const PANEL: [u8; 3] = [48, 10, 10];

/// The glyph of `c`: ASCII, Latin-1 and box drawing; others show as `?`.
fn glyph(c: char) -> [u8; 8] {
    font8x8::BASIC_FONTS
        .get(c)
        .or_else(|| font8x8::BOX_FONTS.get(c))
        .or_else(|| font8x8::LATIN_FONTS.get(c))
        .or_else(|| font8x8::BASIC_FONTS.get('?'))
        .unwrap_or([0; 8])
}

/// The rows the panel for `text` covers in an image `height` rows high: at most the bottom
/// half, and as many text lines as fit.
pub fn panel_rows(text: &str, height: u32) -> std::ops::Range<u32> {
    let lines = text.lines().count().max(1);
    let wanted = (lines * (GLYPH + 2) + 2 * MARGIN) as u32;
    let rows = wanted.min(height / 2).max(1.min(height));
    height - rows..height
}

/// Draws `text` in a panel at the bottom of `rgba` (`width × height`, 4 bytes a pixel): the
/// panel's pixels are darkened towards red, the text drawn over them, cut at the panel's edges.
pub fn draw_panel(rgba: &mut [u8], width: u32, height: u32, text: &str) {
    let rows = panel_rows(text, height);
    let (w, top) = (width as usize, rows.start as usize);
    for y in top..height as usize {
        for x in 0..w {
            let p = &mut rgba[4 * (y * w + x)..][..3];
            for (c, panel) in p.iter_mut().zip(PANEL) {
                *c = ((u16::from(*c) + 3 * u16::from(panel)) / 4) as u8;
            }
        }
    }
    for (line, content) in text.lines().enumerate() {
        let y0 = top + MARGIN + line * (GLYPH + 2);
        for (column, c) in content.chars().enumerate() {
            let x0 = MARGIN + column * GLYPH;
            if x0 >= w {
                break;
            }
            let bits = glyph(c);
            for (dy, row) in bits.iter().enumerate() {
                let y = y0 + dy;
                if y >= height as usize {
                    return;
                }
                for dx in 0..GLYPH {
                    // font8x8 keeps the leftmost pixel in the lowest bit.
                    if row >> dx & 1 == 1 && x0 + dx < w {
                        rgba[4 * (y * w + x0 + dx)..][..3].copy_from_slice(&TEXT);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_panel_covers_the_bottom_and_leaves_the_rest() {
        let (w, h) = (64u32, 40u32);
        let mut rgba = vec![100u8; (4 * w * h) as usize];
        let text = "error: x\n  ┌─ a.cfg:1:2";
        draw_panel(&mut rgba, w, h, text);
        let rows = panel_rows(text, h);
        assert_eq!(rows, 20..40, "two lines want 28 rows, half the image is 20");
        let row = |y: u32| &rgba[(4 * w * y) as usize..(4 * w * (y + 1)) as usize];
        assert!(
            row(19).iter().all(|&c| c == 100),
            "above the panel untouched"
        );
        assert!(row(30).iter().any(|&c| c == TEXT[0]), "text drawn");
        assert_ne!(glyph('┌'), glyph('?'), "box drawing has glyphs");
    }
}
