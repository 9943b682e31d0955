//! The crate's one drawing layer, used by the plot of one run ([`crate::plot`]) and by
//! the paper's figures ([`crate::figures`]):
//!
//! * [`style`]: the looks — a [`Style`] per kind of picture ([`Style::FIGURE`],
//!   [`Style::RUN_PLOT`]: fonts, grid, margins, padding), the palette, viridis;
//! * [`scale`]: numbers ([`num`]), padded axis ranges, round ticks, W or kW
//!   ([`PowerScale`]);
//! * [`panel`]: the title band, charts with labelled axes, dots, bands, legends, colour
//!   bars;
//! * [`phase`]: the phase portrait;
//! * [`heatmap`]: heat maps over a grid of two quantities, with a colour bar.
//!
//! Pictures are PNGs drawn with plotters' bitmap backend ([`render`]) in the DejaVu Sans
//! font bundled with the crate (`assets/DejaVuSans.ttf`, registered through plotters'
//! `ab_glyph` route), so nothing depends on system fonts or fontconfig.

pub mod heatmap;
pub mod panel;
pub mod phase;
pub mod scale;
pub mod style;

use std::path::Path;
use std::sync::OnceLock;

use plotters::chart::ChartContext;
use plotters::coord::Shift;
use plotters::coord::cartesian::Cartesian2d;
use plotters::coord::types::RangedCoordf64;
use plotters::drawing::{DrawingArea, DrawingAreaErrorKind, IntoDrawingArea};
use plotters::prelude::BitMapBackend;
use plotters::style::WHITE;
use plotters::style::{FontStyle, register_font};
use plotters_backend::DrawingErrorKind;
use plotters_bitmap::BitMapBackendError;

pub use heatmap::{Cell, HeatMap, heat_map};
pub use panel::{
    Axes, BarLabels, Swatch, chart, colour_bar_h, colour_bar_v, dots, grid, header, legend_entry,
    line_swatch, series_legend, shade_x,
};
pub use phase::{Phase, PhaseAxis, TimeBar, Trajectory, phase_grid, phase_portrait};
pub use scale::{PowerScale, nice_ticks, num, padded};
pub use style::{
    BLUE, BRANCH_COLOURS, CHAOTIC, DARK_ORANGE, DARK_RED, GREEN, GREY, HeaderStyle, INK, NO_VALUE,
    ORANGE, OSCILLATION, PALETTE, PERIOD_SHADE, PURPLE, RED, ROTATION, Style, UNDETERMINED,
    ZERO_LINE, viridis,
};

/// A drawing area of a PNG.
pub type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;
/// A chart with f64 axes on a PNG.
pub type Chart<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;
/// What drawing returns: plotters' errors boxed.
pub type DrawResult<T = ()> = Result<T, Box<dyn std::error::Error>>;

/// The bundled font (DejaVu Sans, Bitstream Vera license, see `assets/`).
static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
/// The family name the font is registered under.
pub const FAMILY: &str = "sans-serif";

/// Why a picture could not be drawn.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// The bundled font could not be loaded (a broken build).
    #[error("the bundled font could not be registered")]
    Font,
    /// Plotters failed to draw or encode.
    #[error("{0}")]
    Draw(String),
    /// The PNG could not be written: the operating system's reason.
    #[error("{0}")]
    Io(#[source] std::io::Error),
}

/// Registers the bundled font with plotters under [`FAMILY`] (once per process).
pub fn ensure_font() -> Result<(), RenderError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| register_font(FAMILY, FontStyle::Normal, FONT).is_ok());
    if ok { Ok(()) } else { Err(RenderError::Font) }
}

/// Draws a PNG of `size` (width, height in px) into the file `path` (whose extension
/// must be `.png`): a white page handed to `draw`, then encoded.
pub fn render(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&Area<'_>) -> DrawResult,
) -> Result<(), RenderError> {
    ensure_font()?;
    let err = |e: Box<dyn std::error::Error>| RenderError::Draw(e.to_string());
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e.into()))?;
    draw(&root).map_err(err)?;
    root.present().map_err(write_error)?;
    Ok(())
}

/// A failed write of the PNG as its I/O error (`No space left on device (os error 28)`):
/// plotters' bitmap errors display as their `Debug` text
/// (`ImageError(IoError(Custom { .. }))`).
fn write_error(e: DrawingAreaErrorKind<BitMapBackendError>) -> RenderError {
    match e {
        DrawingAreaErrorKind::BackendError(DrawingErrorKind::DrawingError(b)) => match b {
            BitMapBackendError::IOError(e) => RenderError::Io(e),
            // The encoder's error displays as the I/O error it wraps (as text).
            BitMapBackendError::ImageError(e) => {
                RenderError::Io(std::io::Error::other(e.to_string()))
            }
            b => RenderError::Draw(b.to_string()),
        },
        e => RenderError::Draw(e.to_string()),
    }
}
