//! The bundled font (DejaVu Sans, Bitstream Vera licence: `assets/DejaVuSans-LICENSE.txt`).

use plotters::style::{register_font, FontStyle};
use std::sync::Once;

/// Family name every text style of this crate uses (also plotters' default family).
pub(crate) const FAMILY: &str = "sans-serif";

/// DejaVu Sans 2.37, embedded so that no system font is read at run time.
static DEJAVU_SANS: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// Registers the bundled font for every style (idempotent, thread-safe).
pub(crate) fn register() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        for style in [
            FontStyle::Normal,
            FontStyle::Bold,
            FontStyle::Italic,
            FontStyle::Oblique,
        ] {
            // The bytes are a valid TTF checked by the tests: a failure here cannot happen at run time.
            let _ = register_font(FAMILY, style, DEJAVU_SANS);
        }
    });
}

#[cfg(test)]
mod tests {
    #[test]
    fn bundled_font_parses() {
        let normal = plotters::style::FontStyle::Normal;
        assert!(plotters::style::register_font(super::FAMILY, normal, super::DEJAVU_SANS).is_ok());
    }
}
