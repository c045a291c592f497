//! 2D overlays composited on the CPU into the read-back image: a 5×7 bitmap font (digits,
//! `. : - = s t m F N` and space) and the force-vs-time trace.

use std::collections::VecDeque;

/// Glyph width and height in font pixels.
pub const GLYPH_W: usize = 5;
/// Glyph height in font pixels.
pub const GLYPH_H: usize = 7;

/// The 5×7 bitmap of `c` (bit 4 = leftmost column), or `None` if the font lacks it.
pub fn glyph(c: char) -> Option<[u8; GLYPH_H]> {
    Some(match c {
        '0' => [0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E],
        '1' => [0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E],
        '2' => [0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F],
        '3' => [0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E],
        '4' => [0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02],
        '5' => [0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E],
        '6' => [0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E],
        '7' => [0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08],
        '8' => [0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E],
        '9' => [0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C],
        '.' => [0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C],
        ':' => [0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00],
        '-' => [0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00],
        '=' => [0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00],
        's' => [0x00, 0x00, 0x0E, 0x10, 0x0E, 0x01, 0x1E],
        't' => [0x08, 0x08, 0x1C, 0x08, 0x08, 0x09, 0x06],
        'm' => [0x00, 0x00, 0x1A, 0x15, 0x15, 0x11, 0x11],
        'F' => [0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10],
        'N' => [0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11],
        ' ' => [0; GLYPH_H],
        _ => return None,
    })
}

/// A mutable view of an RGBA8 image, rows top first.
pub struct Canvas<'a> {
    /// Pixels, `width * height * 4` bytes.
    pub rgba: &'a mut [u8],
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
}

impl Canvas<'_> {
    /// Blends `color` over pixel (x, y) with `alpha` in 0..1; outside pixels are ignored.
    pub fn blend(&mut self, x: i64, y: i64, color: [u8; 3], alpha: f32) {
        if x < 0 || y < 0 || x as usize >= self.width || y as usize >= self.height {
            return;
        }
        let at = (y as usize * self.width + x as usize) * 4;
        for (k, &c) in color.iter().enumerate() {
            let old = f32::from(self.rgba[at + k]);
            self.rgba[at + k] = (old + (f32::from(c) - old) * alpha).round() as u8;
        }
        self.rgba[at + 3] = 255;
    }

    /// Blends a filled rectangle.
    pub fn fill_rect(&mut self, x: i64, y: i64, w: i64, h: i64, color: [u8; 3], alpha: f32) {
        for yy in y..y + h {
            for xx in x..x + w {
                self.blend(xx, yy, color, alpha);
            }
        }
    }

    /// Draws `text` with its top-left corner at (x, y), each font pixel `scale` pixels wide,
    /// with a one-pixel dark outline; unknown characters are drawn as spaces.
    pub fn text(&mut self, x: i64, y: i64, scale: i64, text: &str, color: [u8; 3]) {
        for pass in [0, 1] {
            for (i, c) in text.chars().enumerate() {
                let gx = x + i as i64 * (GLYPH_W as i64 + 1) * scale;
                let rows = glyph(c).unwrap_or([0; GLYPH_H]);
                self.glyph(gx, y, scale, rows, pass, color);
            }
        }
    }

    /// One glyph: pass 0 draws the outline, pass 1 the face.
    fn glyph(&mut self, x: i64, y: i64, scale: i64, rows: [u8; GLYPH_H], pass: u8, color: [u8; 3]) {
        for (r, bits) in rows.iter().enumerate() {
            for col in 0..GLYPH_W {
                if bits >> (GLYPH_W - 1 - col) & 1 == 0 {
                    continue;
                }
                let (px, py) = (x + col as i64 * scale, y + r as i64 * scale);
                if pass == 0 {
                    self.fill_rect(px - 1, py - 1, scale + 2, scale + 2, [0, 0, 0], 0.6);
                } else {
                    self.fill_rect(px, py, scale, scale, color, 1.0);
                }
            }
        }
    }

    /// Draws a line segment of thickness `scale` (DDA).
    pub fn line(&mut self, a: (f64, f64), b: (f64, f64), scale: i64, color: [u8; 3]) {
        let steps = (b.0 - a.0).abs().max((b.1 - a.1).abs()).ceil().max(1.0) as usize;
        for s in 0..=steps {
            let t = s as f64 / steps as f64;
            let x = (a.0 + (b.0 - a.0) * t).round() as i64;
            let y = (a.1 + (b.1 - a.1) * t).round() as i64;
            self.fill_rect(x, y, scale, scale, color, 1.0);
        }
    }
}

/// The force samples shown by the trace: (simulated time, force) over a sliding window.
#[derive(Debug, Clone, Default)]
pub struct ForceTrace {
    samples: VecDeque<(f64, f64)>,
}

/// Colour of the trace line.
const TRACE_RGB: [u8; 3] = [255, 200, 40];
/// Colour of the text.
const TEXT_RGB: [u8; 3] = [255, 255, 255];

impl ForceTrace {
    /// Adds a sample and drops those older than `window_s`; restarts if time goes back.
    pub fn push(&mut self, time_s: f64, force_n: f64, window_s: f64) {
        if self.samples.back().is_some_and(|&(t, _)| time_s < t) {
            self.samples.clear();
        }
        self.samples.push_back((time_s, force_n));
        while self
            .samples
            .front()
            .is_some_and(|&(t, _)| t < time_s - window_s)
        {
            self.samples.pop_front();
        }
    }

    /// Number of samples kept.
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Whether no samples are kept.
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// Force range shown: always contains 0 and spans at least 1 N.
    fn range(&self) -> (f64, f64) {
        let (lo, hi) = self
            .samples
            .iter()
            .fold((0.0f64, 0.0f64), |(lo, hi), &(_, f)| (lo.min(f), hi.max(f)));
        let span = (hi - lo).max(1.0) * 1.1;
        (lo.min(hi - span), hi.max(lo + span))
    }

    /// Draws the panel in the bottom-right corner with a zero line, the polyline and a label.
    pub fn draw(&self, canvas: &mut Canvas, window_s: f64, scale: i64) {
        let (w, h) = (canvas.width as i64 / 3, canvas.height as i64 / 5);
        let margin = 6 * scale;
        let (x0, y0) = (
            canvas.width as i64 - w - margin,
            canvas.height as i64 - h - margin,
        );
        canvas.fill_rect(x0, y0, w, h, [0, 0, 0], 0.55);
        let Some(&(t_now, f_now)) = self.samples.back() else {
            return;
        };
        let (lo, hi) = self.range();
        let to_px = |t: f64, f: f64| {
            let u = 1.0 - (t_now - t) / window_s;
            let v = (f - lo) / (hi - lo);
            (
                x0 as f64 + u * (w - 1) as f64,
                (y0 + h - 1) as f64 - v * (h - 1) as f64,
            )
        };
        canvas.line(
            to_px(t_now - window_s, 0.0),
            to_px(t_now, 0.0),
            1,
            [120, 120, 120],
        );
        let points: Vec<_> = self.samples.iter().map(|&(t, f)| to_px(t, f)).collect();
        for pair in points.windows(2) {
            canvas.line(pair[0], pair[1], scale.min(2), TRACE_RGB);
        }
        let label = format!("F {f_now:.1} N");
        canvas.text(x0 + 3 * scale, y0 + 3 * scale, scale, &label, TEXT_RGB);
    }
}

/// Draws the simulated time in the top-left corner.
pub fn draw_time(canvas: &mut Canvas, time_s: f64, scale: i64) {
    let text = format!("t {time_s:.4} s");
    canvas.text(6 * scale, 6 * scale, scale, &text, TEXT_RGB);
}

/// Font scale for an image height: 1 up to 360 rows, then one more per 360.
pub fn font_scale(height: u32) -> i64 {
    i64::from(height / 360).max(1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn font_covers_the_time_and_force_labels() {
        for c in "0123456789.:-= stmFN".chars() {
            assert!(glyph(c).is_some(), "missing glyph {c:?}");
        }
        assert!(glyph('x').is_none());
    }

    #[test]
    fn glyphs_fit_five_columns_and_are_distinct() {
        let digits: Vec<_> = ('0'..='9').filter_map(glyph).collect();
        for g in &digits {
            assert!(g.iter().all(|row| row >> GLYPH_W == 0));
        }
        for (i, a) in digits.iter().enumerate() {
            for b in &digits[i + 1..] {
                assert_ne!(a, b);
            }
        }
    }

    #[test]
    fn text_draws_the_glyph_pixels() {
        let (w, h) = (20, 12);
        let mut rgba = vec![0u8; w * h * 4];
        let mut canvas = Canvas {
            rgba: &mut rgba,
            width: w,
            height: h,
        };
        canvas.text(2, 2, 1, "1", [255, 255, 255]);
        let lit = |x: usize, y: usize| rgba[(y * w + x) * 4] == 255;
        // '1' is a vertical bar at column 2, rows 1..=5, with a foot at row 6.
        for row in 1..6 {
            assert!(lit(2 + 2, 2 + row), "row {row}");
        }
        assert!(lit(2 + 1, 2 + 6) && lit(2 + 3, 2 + 6));
        assert!(!lit(2 + 4, 2 + 3));
    }

    #[test]
    fn trace_keeps_the_window_and_restarts_when_time_goes_back() {
        let mut trace = ForceTrace::default();
        for k in 0..=300 {
            trace.push(k as f64 * 0.01, 1.0, 2.0);
        }
        assert_eq!(trace.len(), 201);
        trace.push(0.0, 0.0, 2.0);
        assert_eq!(trace.len(), 1);
    }
}
