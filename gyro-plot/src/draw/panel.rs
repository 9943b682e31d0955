//! Panels: the title band, charts with a light grid and labelled axes, and what is drawn
//! on and beside them (dots, shaded bands, legends, colour bars).

use std::ops::Range;

use plotters::prelude::*;

use super::{Area, Chart, DrawResult, Style, num};

/// Draws the title and the subtitle on a band at the top of `root`, in `style`'s
/// [`HeaderStyle`](super::HeaderStyle): each shrunk to fit the width (less 48 px) within
/// its sizes, the subtitle wrapped on two lines at the space nearest its middle if it
/// still does not fit and the style allows it. Returns the rest of `root`.
pub fn header<'a>(
    root: &Area<'a>,
    title: &str,
    subtitle: &str,
    style: &Style,
) -> DrawResult<Area<'a>> {
    let h = &style.header;
    let room = root.dim_in_pixel().0.saturating_sub(48);
    let width = |s: &str, px: u32| -> DrawResult<u32> {
        Ok(root.estimate_text_size(s, &style.font(px))?.0)
    };
    let mut ts = h.title_px.0;
    while ts > h.title_px.1 && width(title, ts)? > room {
        ts -= 1;
    }
    let mut lines = vec![subtitle.to_owned()];
    let mut ss = h.subtitle_px.0;
    while ss > h.subtitle_px.1 && width(subtitle, ss)? > room {
        ss -= 1;
    }
    if let Some(wrap_px) = h.wrap_px
        && width(subtitle, ss)? > room
    {
        let spaces: Vec<usize> = subtitle.match_indices(' ').map(|(i, _)| i).collect();
        let mid = subtitle.len() / 2;
        let best = spaces.iter().copied().min_by_key(|&i| i.abs_diff(mid));
        if let Some(i) = best {
            lines = vec![subtitle[..i].to_owned(), subtitle[i + 1..].to_owned()];
        }
        while ss > wrap_px
            && lines
                .iter()
                .map(|l| width(l, ss))
                .collect::<DrawResult<Vec<_>>>()?
                .iter()
                .any(|w| *w > room)
        {
            ss -= 1;
        }
    }
    let (head, body) = root.split_vertically(h.band.0 + h.band.1 * lines.len() as u32);
    head.draw(&Text::new(
        title.to_owned(),
        (h.left, h.title_top),
        style.font(ts),
    ))?;
    let sub = (super::FAMILY, ss).into_font().color(&h.subtitle_colour);
    for (k, l) in lines.iter().enumerate() {
        head.draw(&Text::new(
            l.clone(),
            (h.left, h.subtitle_top + 24 * k as i32),
            sub.clone(),
        ))?;
    }
    Ok(body)
}

/// Draws each of `items` with `cell` into the cells of an even grid of `(rows, columns)`
/// over `area`, row by row (the cells beyond the items stay empty).
pub fn grid<T>(
    area: &Area<'_>,
    layout: (usize, usize),
    items: impl IntoIterator<Item = T>,
    mut cell: impl FnMut(&Area<'_>, T) -> DrawResult,
) -> DrawResult {
    for (a, item) in area.split_evenly(layout).iter().zip(items) {
        cell(a, item)?;
    }
    Ok(())
}

/// What a chart shows: its caption (none if empty), ranges and axis descriptions (with
/// units).
pub struct Axes<'s> {
    /// Above the chart; empty for none.
    pub caption: &'s str,
    /// The x range, in x's unit.
    pub x: Range<f64>,
    /// The y range, in y's unit.
    pub y: Range<f64>,
    /// Below the x axis, e.g. `time t (s)`.
    pub x_desc: &'s str,
    /// Left of the y axis, e.g. `dε/dt (rad/s)`.
    pub y_desc: &'s str,
}

/// A chart in `area` with a caption, a light grid and labelled axes (ticks written by
/// [`num`]), in `style`.
pub fn chart<'a, 'b>(
    area: &'a Area<'b>,
    ax: &Axes<'_>,
    style: &Style,
) -> DrawResult<Chart<'a, 'b>> {
    let mut b = ChartBuilder::on(area);
    if !ax.caption.is_empty() {
        b.caption(ax.caption, style.font(style.caption_px));
    }
    let mut c = b
        .margin(style.margin)
        .margin_right(style.margin_right)
        .x_label_area_size(style.x_label_area)
        .y_label_area_size(style.y_label_area)
        .build_cartesian_2d(ax.x.clone(), ax.y.clone())?;
    c.configure_mesh()
        .bold_line_style(style.grid_bold)
        .light_line_style(style.grid)
        .x_desc(ax.x_desc)
        .y_desc(ax.y_desc)
        .axis_desc_style(style.font(style.desc_px))
        .label_style(style.label_font(style.label_px))
        .x_label_formatter(&|x| num(*x))
        .y_label_formatter(&|y| num(*y))
        .x_labels(style.x_labels)
        .y_labels(style.y_labels)
        .max_light_lines(style.light_lines)
        .draw()?;
    Ok(c)
}

/// The legend of the chart's labelled series at `position`, text of `px` pixels, on a
/// white box framed in the bold grid colour.
pub fn series_legend<'a, 'b: 'a>(
    chart: &mut Chart<'a, 'b>,
    position: SeriesLabelPosition,
    px: u32,
    style: &Style,
) -> DrawResult {
    chart
        .configure_series_labels()
        .position(position)
        .label_font(style.font(px))
        .background_style(WHITE.mix(style.legend_background))
        .border_style(style.grid_bold)
        .draw()?;
    Ok(())
}

/// The swatch of a line series in a series legend: a line `len` px long and `width` px
/// wide from the entry's anchor (for `.legend(…)`).
pub fn line_swatch(
    colour: RGBColor,
    len: i32,
    width: u32,
) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    move |(x, y)| PathElement::new(vec![(x, y), (x + len, y)], colour.stroke_width(width))
}

/// Filled dots of `radius` px at `pts` (those outside the chart's ranges left out).
pub fn dots(
    chart: &mut Chart<'_, '_>,
    pts: impl IntoIterator<Item = (f64, f64)>,
    colour: RGBAColor,
    radius: u32,
) -> DrawResult {
    let (xr, yr) = (chart.x_range(), chart.y_range());
    chart.draw_series(
        pts.into_iter()
            .filter(|p| xr.contains(&p.0) && yr.contains(&p.1))
            .map(|p| Circle::new(p, radius, colour.filled())),
    )?;
    Ok(())
}

/// A band `x0..x1` (in x's unit, clipped to the chart) over the chart's whole height.
pub fn shade_x(chart: &mut Chart<'_, '_>, x0: f64, x1: f64, colour: RGBAColor) -> DrawResult {
    let (x, y) = (chart.x_range(), chart.y_range());
    let (x0, x1) = (x0.clamp(x.start, x.end), x1.clamp(x.start, x.end));
    if x1 <= x0 {
        return Ok(());
    }
    chart.draw_series(std::iter::once(Rectangle::new(
        [(x0, y.start), (x1, y.end)],
        colour.filled(),
    )))?;
    Ok(())
}

/// What a legend swatch looks like.
#[derive(Clone, Copy, Debug)]
pub enum Swatch {
    /// A short thick line.
    Line,
    /// A dot.
    Dot,
    /// A filled box.
    Box,
}

/// A legend entry drawn by hand at pixel `(x, y)` of `area`: a swatch and a 17 px text.
pub fn legend_entry(
    area: &Area<'_>,
    (x, y): (i32, i32),
    colour: RGBAColor,
    label: &str,
    kind: Swatch,
    style: &Style,
) -> DrawResult {
    match kind {
        Swatch::Line => area.draw(&PathElement::new(
            vec![(x, y + 9), (x + 28, y + 9)],
            colour.stroke_width(3),
        ))?,
        Swatch::Dot => area.draw(&Circle::new((x + 14, y + 9), 5, colour.filled()))?,
        Swatch::Box => area.draw(&Rectangle::new(
            [(x, y + 1), (x + 28, y + 17)],
            colour.filled(),
        ))?,
    }
    area.draw(&Text::new(label.to_owned(), (x + 36, y), style.font(17)))?;
    Ok(())
}

/// The texts of a horizontal colour bar: at its left and right ends, and in the middle.
pub struct BarLabels<'s> {
    /// Under the left end (the value of `cmap(0)`).
    pub left: &'s str,
    /// Under the right end (the value of `cmap(1)`).
    pub right: &'s str,
    /// Under the middle: what the colour means.
    pub title: &'s str,
}

/// A horizontal colour bar in `area` from pixel column `x0` to `x1`, from `cmap(0)` to
/// `cmap(1)`, framed, with 16 px labels under it (nothing if `x1 ≤ x0`).
pub fn colour_bar_h(
    area: &Area<'_>,
    cmap: &dyn Fn(f64) -> RGBColor,
    labels: &BarLabels<'_>,
    (x0, x1): (i32, i32),
    style: &Style,
) -> DrawResult {
    if x1 <= x0 {
        return Ok(());
    }
    let (y0, y1) = style.bar_rows;
    for x in x0..x1 {
        let c = cmap((x - x0) as f64 / (x1 - x0) as f64);
        area.draw(&Rectangle::new([(x, y0), (x + 1, y1)], c.filled()))?;
    }
    area.draw(&Rectangle::new([(x0, y0), (x1, y1)], style.grid_bold))?;
    let st = style.label_font(16);
    let y = y1 + style.bar_label_gap;
    area.draw(&Text::new(labels.left.to_owned(), (x0, y), st.clone()))?;
    let (w, _) = area.estimate_text_size(labels.right, &st)?;
    area.draw(&Text::new(
        labels.right.to_owned(),
        (x1 - w as i32, y),
        st.clone(),
    ))?;
    let (w, _) = area.estimate_text_size(labels.title, &st)?;
    area.draw(&Text::new(
        labels.title.to_owned(),
        ((x0 + x1 - w as i32) / 2, y),
        st,
    ))?;
    Ok(())
}

/// A vertical colour bar in `area` from pixel row `y0` to `y1` (`cmap(1)` at the top),
/// with ticks `(value in [0, 1], label)` and a title above.
pub fn colour_bar_v(
    area: &Area<'_>,
    cmap: &dyn Fn(f64) -> RGBColor,
    ticks: &[(f64, String)],
    title: &str,
    (y0, y1): (i32, i32),
    style: &Style,
) -> DrawResult {
    let (x0, x1) = (10, 34);
    for y in y0..y1 {
        let c = cmap(1.0 - (y - y0) as f64 / (y1 - y0).max(1) as f64);
        area.draw(&Rectangle::new([(x0, y), (x1, y + 1)], c.filled()))?;
    }
    area.draw(&Rectangle::new([(x0, y0), (x1, y1)], style.grid_bold))?;
    let st = style.label_font(16);
    for (v, label) in ticks {
        let y = y1 - (v * (y1 - y0) as f64).round() as i32;
        area.draw(&PathElement::new(
            vec![(x1, y), (x1 + 5, y)],
            style.label_colour,
        ))?;
        area.draw(&Text::new(label.clone(), (x1 + 8, y - 8), st.clone()))?;
    }
    area.draw(&Text::new(title.to_owned(), (4, y0 - 26), style.font(17)))?;
    Ok(())
}
