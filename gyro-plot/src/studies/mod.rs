//! The plots of the study commands — `gyro-sim regime`, `sweep-pto`, `chirp-map`,
//! `power-map`, `attractors`, `basins`, `continuation`, `hydro`, `heading-sweep` and `optimize` with
//! `--plot FILE.png` (docs/cli.md §4–7, §11–16) — one module per command (`attractors` draws both census
//! plots), each in two steps as the figures are:
//!
//! * `compute` turns what the command found into the plot's data: the classes and colours
//!   of the points, the axis ranges, the cells of a map (for [`regime`] also a run of the
//!   classified window, since the engine's report has no trajectory), tested on synthetic
//!   data;
//! * `render` draws those data into one PNG of `SIZE` pixels in the figures' look
//!   ([`Style::FIGURE`], their width, the bundled font), with labelled axes and units.
//!
//! `render` writes the file it is given, directly: the commands render into the
//! temporary file of [`crate::plot::png_temp_file`] and rename it when complete.

pub mod attractors;
pub mod chirp_map;
pub mod continuation;
pub mod heading;
pub mod hydro;
pub mod optimize;
pub mod power_map;
pub mod regime;
pub mod sweep;

use std::path::Path;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::draw::{self, Area, Chart, DrawResult, RenderError, Style, Swatch};

/// The class of a steady state or a window by its branch count of ε̇_m (the figures').
pub use crate::figures::classes::Class;

/// The texts above a plot, in the command's own words (the case, the classification,
/// the settings).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Labels {
    /// The headline.
    pub title: String,
    /// The line under it (wrapped on two lines when long).
    pub subtitle: String,
}

impl Labels {
    /// Draws a PNG of `size` (px) into `path`: the title band of these labels, and `body`
    /// on the rest.
    fn draw_png(
        &self,
        path: &Path,
        size: (u32, u32),
        body: impl FnOnce(&Area<'_>) -> DrawResult,
    ) -> Result<(), RenderError> {
        draw::render(path, size, |root| {
            body(&draw::header(root, &self.title, &self.subtitle, &STYLE)?)
        })
    }
}

/// The look of the study plots: the figures'.
const STYLE: Style = Style::FIGURE;
/// The look of a chart whose rows are labelled by hand ([`row_labels`]): no y ticks.
const ROWS_STYLE: Style = Style {
    y_labels: 0,
    ..STYLE.label_areas(56, 84)
};

/// One entry of a hand-drawn legend: its colour, its text and its swatch.
type Entry = (RGBAColor, String, Swatch);

/// The width of a legend entry with `label`, its swatch and the gap to the next, px.
fn entry_width(label: &str) -> i32 {
    50 + 10 * label.chars().count() as i32
}

/// Where the entries of a legend go from pixel `(x0, y0)` in an area `width` px wide: in
/// a row, wrapped onto further rows 26 px apart when the width (less 20 px) runs out.
fn legend_layout(entries: &[Entry], (x0, y0): (i32, i32), width: u32) -> Vec<(i32, i32)> {
    let right = width as i32 - 20;
    let (mut x, mut y) = (x0, y0);
    entries
        .iter()
        .map(|(_, label, _)| {
            let w = entry_width(label);
            if x > x0 && x + w > right {
                (x, y) = (x0, y + 26);
            }
            x += w;
            (x - w, y)
        })
        .collect()
}

/// The height of a band holding the legend `entries` drawn from `(x0, 6)` in a width of
/// `width` px: 26 px a row and 12 px to spare.
fn legend_height(entries: &[Entry], x0: i32, width: u32) -> u32 {
    let last = legend_layout(entries, (x0, 6), width)
        .last()
        .map_or(6, |p| p.1);
    (last + 26 + 6) as u32
}

/// Draws the legend `entries` in a band at the top of `area` (from x = 100 px), and
/// returns the rest of the area.
fn legend_band<'a>(area: &Area<'a>, entries: &[Entry]) -> DrawResult<Area<'a>> {
    let band = legend_height(entries, 100, area.dim_in_pixel().0);
    let (legend, rest) = area.split_vertically(band);
    legend_rows(&legend, entries, (100, 6))?;
    Ok(rest)
}

/// Draws the legend `entries` from pixel `(x0, y0)` of `area`, wrapped as
/// [`legend_layout`] says.
fn legend_rows(area: &Area<'_>, entries: &[Entry], (x0, y0): (i32, i32)) -> DrawResult {
    let at = legend_layout(entries, (x0, y0), area.dim_in_pixel().0);
    for ((colour, label, swatch), xy) in entries.iter().zip(at) {
        draw::legend_entry(area, xy, *colour, label, *swatch, &STYLE)?;
    }
    Ok(())
}

/// Texts right-aligned left of the chart `ch` drawn in `area`, at heights `y` in the
/// chart's y unit (the rows of a strip, the classes of a branch axis), `px` high.
fn row_labels(area: &Area<'_>, ch: &Chart<'_, '_>, rows: &[(f64, String)], px: u32) -> DrawResult {
    let base = area.get_base_pixel();
    let x = ch.x_range().start;
    let font = STYLE
        .label_font(px)
        .pos(Pos::new(HPos::Right, VPos::Center));
    for (y, label) in rows {
        let (px, py) = ch.backend_coord(&(x, *y));
        let at = (px - base.0 - 8, py - base.1);
        area.draw(&Text::new(label.clone(), at, font.clone()))?;
    }
    Ok(())
}

/// How to name rows `row_px` pixels apart: the text size (16 px, down to 10 where rows
/// are closer) and every how many rows a name goes, so that names stay 2 px apart.
fn row_label_spacing(row_px: f64) -> (u32, usize) {
    let px = (row_px - 2.0).clamp(10.0, 16.0);
    let step = ((px + 2.0) / row_px.max(1e-9)).ceil().max(1.0);
    (px as u32, step as usize)
}

/// Light horizontal lines across the chart at heights `ys` (the rows of a categorical
/// axis, which has no grid of its own).
fn row_lines(ch: &mut Chart<'_, '_>, ys: impl IntoIterator<Item = f64>) -> DrawResult {
    let x = ch.x_range();
    let grid = STYLE.grid_bold;
    ch.draw_series(
        ys.into_iter()
            .map(|y| PathElement::new(vec![(x.start, y), (x.end, y)], grid)),
    )?;
    Ok(())
}

/// The runs of consecutive points with a value, `(x, value)` each (a line is broken
/// where a value is missing).
fn runs(points: &[(f64, Option<f64>)]) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current = Vec::new();
    for &(x, v) in points {
        match v.filter(|v| v.is_finite()) {
            Some(v) => current.push((x, v)),
            None if !current.is_empty() => out.push(std::mem::take(&mut current)),
            None => {}
        }
    }
    if !current.is_empty() {
        out.push(current);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn row_names_shrink_then_thin_out() {
        assert_eq!(row_label_spacing(30.0), (16, 1));
        assert_eq!(row_label_spacing(13.0), (11, 1));
        assert_eq!(row_label_spacing(8.0), (10, 2));
        assert_eq!(row_label_spacing(3.0), (10, 4));
    }

    #[test]
    fn lines_break_where_a_value_is_missing() {
        let pts = [
            (1.0, Some(1.0)),
            (2.0, Some(2.0)),
            (3.0, None),
            (4.0, Some(f64::NAN)),
            (5.0, Some(5.0)),
        ];
        assert_eq!(
            runs(&pts),
            vec![vec![(1.0, 1.0), (2.0, 2.0)], vec![(5.0, 5.0)]]
        );
        assert!(runs(&[(1.0, None)]).is_empty());
    }

    #[test]
    fn legend_entries_are_as_wide_as_their_text_and_wrap() {
        assert_eq!(entry_width("8° up"), 100);
        assert!(entry_width("periodic rotation") > entry_width("chaotic"));
        let e = |label: &str| (BLACK.to_rgba(), label.to_owned(), Swatch::Dot);
        let entries = [e("8° up"), e("8° down"), e("12° up")];
        // 100 + 120 + 110 px from x = 100: one row in 500 px, two in 400.
        assert_eq!(
            legend_layout(&entries, (100, 6), 500),
            [(100, 6), (200, 6), (320, 6)]
        );
        assert_eq!(
            legend_layout(&entries, (100, 6), 400),
            [(100, 6), (200, 6), (100, 32)]
        );
        assert_eq!(legend_height(&entries, 100, 500), 38);
        assert_eq!(legend_height(&entries, 100, 400), 64);
        assert_eq!(legend_height(&[], 100, 400), 38);
    }
}
