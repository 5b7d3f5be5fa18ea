//! Registration of the embedded font with plotters' `ab_glyph` text renderer.

use std::sync::OnceLock;

use plotters::style::{FontStyle, register_font};

use crate::plot::PlotError;

/// The font family name that every text style of this module uses.
pub(crate) const FAMILY: &str = "sans-serif";

/// Registers DejaVu Sans (regular, bold, oblique) under [`FAMILY`], once per process.
/// Without it plotters fails with `FontUnavailable`, as no system font is looked up.
pub(crate) fn ensure_registered() -> Result<(), PlotError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = DONE.get_or_init(|| {
        [
            (FontStyle::Normal, dejavu::sans::regular()),
            (FontStyle::Bold, dejavu::sans::bold()),
            (FontStyle::Oblique, dejavu::sans::oblique()),
            (FontStyle::Italic, dejavu::sans::oblique()),
        ]
        .into_iter()
        .all(|(style, bytes)| register_font(FAMILY, style, bytes).is_ok())
    });
    if *ok { Ok(()) } else { Err(PlotError::Font) }
}
