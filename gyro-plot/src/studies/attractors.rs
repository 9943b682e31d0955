//! `gyro-sim attractors --plot` and `gyro-sim basins --plot`: the coexisting attractors of
//! one harmonic case. Left, the initial states `[ε0, ε̇0]` coloured by the attractor each
//! reached — the census's quasi-random samples as dots, or the basins' grid as cells —
//! with rest (0, 0) marked; right, the phase portrait of each attractor (ε̇ against
//! ε mod 2π) in its colour, its stroboscopic samples ε̇_m as black markers; above, a
//! legend naming each attractor with its basin fraction.
//!
//! The census keeps no trajectories, so [`compute`] runs each attractor again from its
//! example initial state as `regime` runs (the same transient, model, excitation, c_PTO
//! and tolerances: [`super::regime::compute`]) over a short window: [`PORTRAIT_PERIODS`]
//! forcing periods for a periodic attractor (its orbit, K ≤ 16 periods, at least once),
//! the census's window for the others.

use std::path::Path;

use plotters::prelude::*;
use rayon::prelude::*;

use super::{Entry, Labels, STYLE, legend_band};
use crate::draw::{
    self, Area, Axes, BRANCH_COLOURS, DrawResult, GREY, INK, Phase, RenderError, Style, Swatch,
    Trajectory,
};
use gyro_engine::excitation::Harmonic;
use gyro_engine::simulate::OneCoordinate;
use gyro_engine::studies::{Attractor, Census, RegimeOptions, StudyError};

/// The PNG's size, px.
pub const SIZE: (u32, u32) = (1600, 1000);
/// The most attractors drawn as portraits (the largest basins).
pub const MAX_PORTRAITS: usize = 6;
/// The most attractors named in the legend and given their own colour (the rest share
/// [`OTHERS`]).
pub const MAX_NAMED: usize = 8;
/// Forcing periods of a periodic attractor's portrait.
pub const PORTRAIT_PERIODS: usize = 16;
/// The colour of the attractors beyond [`MAX_NAMED`].
pub const OTHERS: RGBColor = GREY;

/// The look of the portraits (narrower label areas).
const PORTRAIT_STYLE: Style = STYLE.label_areas(52, 76);

/// The colour of attractor `k` (0: the largest basin).
pub fn colour(k: usize) -> RGBColor {
    if k < MAX_NAMED {
        BRANCH_COLOURS[k]
    } else {
        OTHERS
    }
}

/// The initial states and the attractor each reached.
#[derive(Clone, Debug, PartialEq)]
pub enum Starts {
    /// The census's states, drawn as dots.
    Samples {
        /// `[ε0, ε̇0]`, in the census's order.
        states: Vec<[f64; 2]>,
        /// The attractor of each.
        labels: Vec<usize>,
    },
    /// A grid of `nx × ny` cells over the ranges, ε̇0-major from the lowest ε̇0
    /// (`gyro_engine::studies::grid_states`), drawn as cells.
    Grid {
        /// Cells along ε0.
        nx: usize,
        /// Cells along ε̇0.
        ny: usize,
        /// The attractor of each cell.
        labels: Vec<usize>,
    },
}

/// One attractor's portrait.
#[derive(Clone, Debug, PartialEq)]
pub struct Portrait {
    /// Above the chart.
    pub caption: String,
    /// The attractor's colour.
    pub colour: RGBColor,
    /// The rerun's samples, `[t (s), ε (rad), ε̇ (rad/s)]`.
    pub points: Vec<[f64; 3]>,
    /// Its stroboscopic samples, `[t, ε, ε̇]`.
    pub strobe: Vec<[f64; 3]>,
}

/// What the plot shows.
#[derive(Clone, Debug, PartialEq)]
pub struct AttractorsPlot {
    /// The initial states and their attractors.
    pub starts: Starts,
    /// The range of ε0, rad.
    pub eps0_range: (f64, f64),
    /// The range of ε̇0, rad/s.
    pub eps_dot0_range: (f64, f64),
    /// The legend: a colour and a text per named attractor (and one for the others).
    pub legend: Vec<(RGBColor, String)>,
    /// The portraits of the largest basins.
    pub portraits: Vec<Portrait>,
}

/// `A1` for attractor 0.
pub fn name(k: usize) -> String {
    format!("A{}", k + 1)
}

/// The legend: each named attractor's words and basin, then the others together.
pub fn legend(census: &Census) -> Vec<(RGBColor, String)> {
    let total = census.initial_states.len();
    let mut out: Vec<(RGBColor, String)> = census
        .attractors
        .iter()
        .take(MAX_NAMED)
        .enumerate()
        .map(|(k, a)| {
            let text = format!(
                "{}: {}, {} ({} of {total})",
                name(k),
                a.words(),
                percent(a.basin_fraction),
                a.samples
            );
            (colour(k), text)
        })
        .collect();
    let rest = &census.attractors[census.attractors.len().min(MAX_NAMED)..];
    if !rest.is_empty() {
        let n: usize = rest.iter().map(|a| a.samples).sum();
        let text = format!(
            "{} more attractors, {} ({n} of {total})",
            rest.len(),
            percent(n as f64 / total.max(1) as f64)
        );
        out.push((OTHERS, text));
    }
    out
}

/// `34.4 %`.
pub fn percent(x: f64) -> String {
    format!("{:.1} %", 100.0 * x)
}

/// The plot's data: the starts as given, the legend, and the portraits of the
/// [`MAX_PORTRAITS`] largest basins, each rerun from its example initial state (in
/// parallel).
pub fn compute<M: OneCoordinate + ?Sized>(
    model: &M,
    excitation: &Harmonic,
    c_pto: f64,
    opts: &RegimeOptions,
    census: &Census,
    starts: Starts,
    ranges: ((f64, f64), (f64, f64)),
) -> Result<AttractorsPlot, StudyError> {
    let portraits = census
        .attractors
        .par_iter()
        .take(MAX_PORTRAITS)
        .enumerate()
        .map(|(k, a)| portrait(model, excitation, c_pto, opts, k, a))
        .collect::<Result<_, _>>()?;
    Ok(AttractorsPlot {
        starts,
        eps0_range: ranges.0,
        eps_dot0_range: ranges.1,
        legend: legend(census),
        portraits,
    })
}

/// Attractor `k`'s portrait: a rerun from its initial state over a short window.
fn portrait<M: OneCoordinate + ?Sized>(
    model: &M,
    excitation: &Harmonic,
    c_pto: f64,
    opts: &RegimeOptions,
    k: usize,
    a: &Attractor,
) -> Result<Portrait, StudyError> {
    let window_periods = if a.branches.is_some() {
        PORTRAIT_PERIODS
    } else {
        opts.window_periods
    };
    let o = RegimeOptions {
        y0: a.initial_state,
        window_periods,
        ..*opts
    };
    let trace = super::regime::compute(model, excitation, c_pto, &o)?;
    Ok(Portrait {
        caption: format!("{}: {}, {}", name(k), a.words(), percent(a.basin_fraction)),
        colour: colour(k),
        points: trace.phase,
        strobe: trace
            .strobe
            .iter()
            .map(|s| [s.t, s.eps, s.eps_dot])
            .collect(),
    })
}

/// The grid of portraits: one column up to two, then two columns.
pub fn portrait_layout(n: usize) -> (usize, usize) {
    match n {
        0 | 1 => (1, 1),
        2 => (2, 1),
        n => (n.div_ceil(2), 2),
    }
}

/// Draws the plot into the PNG file `path`: the title band, the legend, then the starts
/// and the portraits.
pub fn render(path: &Path, data: &AttractorsPlot, labels: &Labels) -> Result<(), RenderError> {
    labels.draw_png(path, SIZE, |body| draw_body(body, data))
}

/// The legend band, the starts on the left (760 px) and the portraits on the right, in
/// `area` (what the figures draw too).
pub fn draw_body(area: &Area<'_>, data: &AttractorsPlot) -> DrawResult {
    let entries: Vec<Entry> = data
        .legend
        .iter()
        .map(|(c, t)| (c.to_rgba(), t.clone(), Swatch::Box))
        .collect();
    let rest = legend_band(area, &entries)?;
    let (left, right) = rest.split_horizontally(760);
    draw_starts(&left, data)?;
    draw_portraits(&right, &data.portraits)
}

/// The initial states coloured by attractor, and rest marked.
fn draw_starts(area: &Area<'_>, data: &AttractorsPlot) -> DrawResult {
    let ((a0, a1), (b0, b1)) = (data.eps0_range, data.eps_dot0_range);
    let caption = match &data.starts {
        Starts::Samples { states, .. } => format!(
            "{} quasi-random initial states, coloured by attractor",
            states.len()
        ),
        Starts::Grid { nx, ny, .. } => format!("Basins: {nx} × {ny} initial states"),
    };
    let mut ch = draw::chart(
        area,
        &Axes {
            caption: &caption,
            x: a0..a1,
            y: b0..b1,
            x_desc: "ε0 (rad)",
            y_desc: "dε/dt0 (rad/s)",
        },
        &STYLE,
    )?;
    match &data.starts {
        Starts::Samples { states, labels } => {
            ch.draw_series(
                states
                    .iter()
                    .zip(labels)
                    .map(|(s, &l)| Circle::new((s[0], s[1]), 6, colour(l).filled())),
            )?;
        }
        Starts::Grid { nx, ny, labels } => {
            let (dx, dy) = ((a1 - a0) / *nx as f64, (b1 - b0) / *ny as f64);
            ch.draw_series(labels.iter().enumerate().map(|(k, &l)| {
                let (i, j) = ((k % nx) as f64, (k / nx) as f64);
                let (x, y) = (a0 + i * dx, b0 + j * dy);
                Rectangle::new([(x, y), (x + dx, y + dy)], colour(l).filled())
            }))?;
        }
    }
    if (a0..a1).contains(&0.0) && (b0..b1).contains(&0.0) {
        ch.draw_series(std::iter::once(Cross::new(
            (0.0, 0.0),
            9,
            INK.stroke_width(3),
        )))?;
        let font = STYLE.font(17);
        // Beside the cross, clear of its arm.
        let at = (0.02 * (a1 - a0), 0.015 * (b1 - b0));
        ch.draw_series(std::iter::once(Text::new(
            "rest".to_owned(),
            at,
            font.pos(plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Left,
                plotters::style::text_anchor::VPos::Bottom,
            )),
        )))?;
    }
    Ok(())
}

/// The portraits on their grid.
fn draw_portraits(area: &Area<'_>, portraits: &[Portrait]) -> DrawResult {
    let phases: Vec<Phase<'_>> = portraits
        .iter()
        .map(|p| {
            let span = match (p.points.first(), p.points.last()) {
                (Some(a), Some(b)) => (a[0], b[0]),
                _ => (0.0, 1.0),
            };
            Phase {
                marker: 4,
                marker_colour: INK.to_rgba(),
                trajectory: Trajectory::Colour(p.colour.to_rgba()),
                ..Phase::line(&p.caption, &p.points, &p.strobe, span)
            }
        })
        .collect();
    draw::grid(area, portrait_layout(phases.len()), &phases, |a, p| {
        draw::phase_portrait(a, p, &PORTRAIT_STYLE)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn attractor(branches: Option<usize>, samples: usize, total: usize) -> Attractor {
        Attractor {
            branches,
            chaotic: branches.is_none(),
            classification: if branches.is_some() {
                "periodic"
            } else {
                "chaotic"
            },
            rotation: false,
            rotation_direction: "none",
            basin_fraction: samples as f64 / total as f64,
            samples,
            mean_power_w: 0.0,
            eps_dot_strobe: vec![1.0, -1.0],
            lyapunov_per_s: None,
            floquet_multipliers: None,
            initial_state: [0.5, 0.5],
        }
    }

    fn census(sizes: &[usize]) -> Census {
        let total: usize = sizes.iter().sum();
        Census {
            initial_states: vec![[0.0, 0.0]; total],
            labels: sizes
                .iter()
                .enumerate()
                .flat_map(|(k, &n)| std::iter::repeat_n(k, n))
                .collect(),
            attractors: sizes
                .iter()
                .map(|&n| attractor(Some(2), n, total))
                .collect(),
        }
    }

    #[test]
    fn the_legend_names_eight_attractors_and_groups_the_rest() {
        let c = census(&[22, 15, 15, 12]);
        let l = legend(&c);
        assert_eq!(l.len(), 4);
        assert_eq!(l[0].1, "A1: period 2, oscillation, 34.4 % (22 of 64)");
        assert_eq!(l[3].0, BRANCH_COLOURS[3]);
        let c = census(&[10, 9, 8, 7, 6, 5, 4, 3, 2, 1]);
        let l = legend(&c);
        assert_eq!(l.len(), MAX_NAMED + 1);
        assert_eq!(
            l[8],
            (OTHERS, "2 more attractors, 5.5 % (3 of 55)".to_owned())
        );
        assert_eq!(colour(9), OTHERS);
    }

    #[test]
    fn portraits_go_in_one_column_then_two() {
        assert_eq!(portrait_layout(1), (1, 1));
        assert_eq!(portrait_layout(2), (2, 1));
        assert_eq!(portrait_layout(3), (2, 2));
        assert_eq!(portrait_layout(6), (3, 2));
    }

    fn plot(starts: Starts, n: usize) -> AttractorsPlot {
        let c = census(&vec![3; n]);
        let points: Vec<[f64; 3]> = (0..400)
            .map(|k| {
                let t = 0.05 * k as f64;
                [t, t.sin(), t.cos()]
            })
            .collect();
        AttractorsPlot {
            starts,
            eps0_range: (-3.2, 3.2),
            eps_dot0_range: (-3.0, 3.0),
            legend: legend(&c),
            portraits: (0..n.min(MAX_PORTRAITS))
                .map(|k| Portrait {
                    caption: format!("{}: period 1", name(k)),
                    colour: colour(k),
                    points: points.clone(),
                    strobe: vec![[1.0, 0.84, 0.54]],
                })
                .collect(),
        }
    }

    #[test]
    fn renders_samples_and_grids_as_pngs_of_their_size() {
        let dir = tempfile::tempdir().unwrap();
        let labels = Labels {
            title: "attractors".into(),
            subtitle: "0.3 Hz".into(),
        };
        let samples = Starts::Samples {
            states: vec![[0.1, 0.2], [-1.0, 2.0], [2.0, -2.5]],
            labels: vec![0, 1, 2],
        };
        let grid = Starts::Grid {
            nx: 4,
            ny: 3,
            labels: (0..12).map(|k| k % 3).collect(),
        };
        for (name, starts, n) in [("s.png", samples, 3), ("g.png", grid, 7)] {
            let path = dir.path().join(name);
            render(&path, &plot(starts, n), &labels).unwrap();
            let bytes = std::fs::read(&path).unwrap();
            assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
            let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
            let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
            assert_eq!((w, h), SIZE);
        }
    }
}
