//! The phase portrait ε̇ against ε mod 2π: of one run (`gyro-sim simulate --plot`) and in
//! the figures (Figs. 4, 5, 8, 12).

use std::f64::consts::{PI, TAU};

use plotters::prelude::*;

use super::{Area, Axes, BarLabels, DrawResult, RED, Style, chart, colour_bar_h, grid, viridis};

/// Where ε goes on the x axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PhaseAxis {
    /// The points' ε is already in [0, 2π): the axis is 0 to 2π.
    ZeroToTwoPi,
    /// ε is wrapped to a 2π window centred on the orbit's circular mean (rounded to a
    /// multiple of π/4, so that the window stays inside [−π, 3π) and its ticks readable).
    CentredOnMean,
}

/// How the trajectory is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Trajectory {
    /// A line 2 px wide of opacity `alpha` (1: opaque), broken where ε wraps around.
    Line {
        /// Opacity of the line (1: opaque).
        alpha: f64,
    },
    /// A dot of 1 px per point (for a subsample far apart in time).
    Dots,
    /// A line 2 px wide in one colour, broken where ε wraps around (the portraits of a
    /// census, each in its attractor's colour).
    Colour(RGBAColor),
}

/// A phase portrait: the trajectory `points` coloured by time (viridis over `t_span`),
/// the stroboscopic samples `strobe` as red markers.
pub struct Phase<'a> {
    /// Above the chart.
    pub caption: &'a str,
    /// The trajectory, `[t (s), ε (rad), ε̇ (rad/s)]`, in time order.
    pub points: &'a [[f64; 3]],
    /// The stroboscopic samples, `[t (s), ε (rad), ε̇ (rad/s)]`.
    pub strobe: &'a [[f64; 3]],
    /// The times of the colour map's ends, s.
    pub t_span: (f64, f64),
    /// Marker radius of the stroboscopic samples, px (outlined in black from 3 px on).
    pub marker: u32,
    /// The markers' colour.
    pub marker_colour: RGBAColor,
    /// Line or dots.
    pub trajectory: Trajectory,
    /// Where ε goes on the x axis.
    pub axis: PhaseAxis,
}

impl<'a> Phase<'a> {
    /// The portrait of `points` coloured over `t_span` with the markers `strobe`: an opaque
    /// line in the 2π window centred on the mean, markers of 3 px (the other choices by
    /// struct update).
    pub fn line(
        caption: &'a str,
        points: &'a [[f64; 3]],
        strobe: &'a [[f64; 3]],
        t_span: (f64, f64),
    ) -> Phase<'a> {
        Phase {
            caption,
            points,
            strobe,
            t_span,
            marker: 3,
            marker_colour: RED.mix(0.9),
            trajectory: Trajectory::Line { alpha: 1.0 },
            axis: PhaseAxis::CentredOnMean,
        }
    }
}

/// The colour bar of time under phase portraits ([`phase_grid`]).
pub struct TimeBar<'s> {
    /// The height of its strip at the bottom of the area, px.
    pub height: u32,
    /// Its texts.
    pub labels: BarLabels<'s>,
    /// Where the bar ends: px from the strip's left and from its right edge.
    pub inset: (i32, i32),
}

/// Draws `portraits` in `style` into an even grid of `layout` (rows, columns) over `area`
/// less the strip of `bar`, and in that strip the colour bar of their time (viridis) in
/// `bar_style`.
pub fn phase_grid(
    area: &Area<'_>,
    layout: (usize, usize),
    portraits: &[Phase<'_>],
    style: &Style,
    bar: &TimeBar<'_>,
    bar_style: &Style,
) -> DrawResult {
    let (panels, strip) = area.split_vertically(area.dim_in_pixel().1.saturating_sub(bar.height));
    grid(&panels, layout, portraits, |a, p| {
        phase_portrait(a, p, style)
    })?;
    let w = strip.dim_in_pixel().0 as i32;
    let (left, right) = bar.inset;
    colour_bar_h(&strip, &viridis, &bar.labels, (left, w - right), bar_style)
}

/// The centre of the 2π window of ε: the circular mean of the trajectory's ε (of the
/// strobe samples if there is no trajectory) rounded to a multiple of π/4, or π.
fn window_centre(p: &Phase<'_>) -> f64 {
    if p.axis == PhaseAxis::ZeroToTwoPi {
        return PI;
    }
    let src = if p.points.is_empty() {
        p.strobe
    } else {
        p.points
    };
    let (s, c) = src
        .iter()
        .fold((0.0, 0.0), |(s, c), q| (s + q[1].sin(), c + q[1].cos()));
    let centre = if s == 0.0 && c == 0.0 {
        PI
    } else {
        s.atan2(c).rem_euclid(TAU)
    };
    (centre / (PI / 4.0)).round() * (PI / 4.0)
}

/// The trajectory's segments, 2 px wide, coloured by `line(t)` at their start, none
/// across a wrap of ε.
fn segments<'a>(
    points: &'a [[f64; 3]],
    wrap: &'a dyn Fn(f64) -> f64,
    line: impl Fn(f64) -> RGBAColor + 'a,
) -> impl Iterator<Item = PathElement<(f64, f64)>> + 'a {
    points.windows(2).filter_map(move |w| {
        let (xa, xb) = (wrap(w[0][1]), wrap(w[1][1]));
        ((xa - xb).abs() < PI).then(|| {
            PathElement::new(
                vec![(xa, w[0][2]), (xb, w[1][2])],
                line(w[0][0]).stroke_width(2),
            )
        })
    })
}

/// Draws the phase portrait `p` in `area`: ε̇ (rad/s) against ε mod 2π (rad).
pub fn phase_portrait(area: &Area<'_>, p: &Phase<'_>, style: &Style) -> DrawResult {
    let centre = window_centre(p);
    let wrapped = p.axis == PhaseAxis::CentredOnMean;
    let wrap = |e: f64| {
        if wrapped {
            centre + (e - centre + PI).rem_euclid(TAU) - PI
        } else {
            e
        }
    };
    let x = if wrapped {
        (centre - PI)..(centre + PI)
    } else {
        0.0..TAU
    };
    let y = style.padded(p.points.iter().chain(p.strobe).map(|q| q[2]), false);
    let mut ch = chart(
        area,
        &Axes {
            caption: p.caption,
            x,
            y,
            x_desc: "ε mod 2π (rad)",
            y_desc: "dε/dt (rad/s)",
        },
        style,
    )?;
    let (t0, t1) = p.t_span;
    let span = if t1 > t0 { t1 - t0 } else { 1.0 };
    let colour = |t: f64| viridis((t - t0) / span);
    match p.trajectory {
        Trajectory::Line { alpha } => {
            ch.draw_series(segments(p.points, &wrap, |t| colour(t).mix(alpha)))?;
        }
        Trajectory::Colour(c) => {
            ch.draw_series(segments(p.points, &wrap, |_| c))?;
        }
        Trajectory::Dots => {
            ch.draw_series(
                p.points
                    .iter()
                    .map(|q| Circle::new((wrap(q[1]), q[2]), 1, colour(q[0]).filled())),
            )?;
        }
    }
    let r = p.marker;
    ch.draw_series(
        p.strobe
            .iter()
            .map(|q| Circle::new((wrap(q[1]), q[2]), r, p.marker_colour.filled())),
    )?;
    if r >= 3 {
        ch.draw_series(
            p.strobe
                .iter()
                .map(|q| Circle::new((wrap(q[1]), q[2]), r, BLACK.stroke_width(1))),
        )?;
    }
    Ok(())
}
