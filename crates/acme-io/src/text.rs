//! Text in pictures: the public-domain 8 × 8 bitmap font of font8x8, scaled by whole pixels,
//! so legends and plot labels need no system font.

use image::{Rgb, RgbImage};

/// Glyph cell side at scale 1, in pixels.
pub(crate) const GLYPH: u32 = 8;

/// The glyph of `c`: ASCII from font8x8, a few symbols the labels use mapped to look-alikes,
/// anything else a question mark.
fn glyph(c: char) -> [u8; 8] {
    let c = match c {
        '−' | '–' => '-',
        '·' | '×' => '*',
        _ => c,
    };
    let code = c as usize;
    if code < 128 {
        font8x8::legacy::BASIC_LEGACY[code]
    } else {
        font8x8::legacy::BASIC_LEGACY[usize::from(b'?')]
    }
}

/// Width in pixels of `text` at `scale` (glyphs are 8 px apart at scale 1; the last glyph's
/// right column is usually empty, which suits a margin).
pub(crate) fn text_width(text: &str, scale: u32) -> u32 {
    GLYPH * scale * text.chars().count() as u32
}

/// Calls `put(x, y)` for every pixel of `text` at `scale`, laid left to right with the
/// top-left corner of its first glyph at (`x`, `y`).
pub(crate) fn each_pixel(
    text: &str,
    (x, y): (i64, i64),
    scale: u32,
    mut put: impl FnMut(i64, i64),
) {
    let s = i64::from(scale);
    let step = i64::from(GLYPH) * s;
    for (k, c) in text.chars().enumerate() {
        for (row, bits) in glyph(c).iter().enumerate() {
            for col in 0..8 {
                // font8x8: bit 0 is the leftmost pixel.
                if bits & (1 << col) == 0 {
                    continue;
                }
                let (u, v) = (k as i64 * step + col as i64 * s, row as i64 * s);
                for dy in 0..s {
                    for dx in 0..s {
                        put(x + u + dx, y + v + dy);
                    }
                }
            }
        }
    }
}

/// Draws `text` left to right with its top-left corner at (`x`, `y`), clipped to the image.
pub(crate) fn draw_text(
    image: &mut RgbImage,
    (x, y): (i64, i64),
    text: &str,
    scale: u32,
    color: Rgb<u8>,
) {
    let (w, h) = (i64::from(image.width()), i64::from(image.height()));
    each_pixel(text, (x, y), scale, |px, py| {
        if (0..w).contains(&px) && (0..h).contains(&py) {
            image.put_pixel(px as u32, py as u32, color);
        }
    });
}
