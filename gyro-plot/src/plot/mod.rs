//! The PNG figure of a run (`gyro-sim simulate --plot FILE.png`): three panels — the
//! precession rate dε/dt against time, the absorbed power against time, and the phase
//! portrait dε/dt against ε mod 2π, coloured by time.
//!
//! The data are collected *during* the run, in bounded memory, by a [`PlotCollector`]:
//!
//! * the two time series keep, for each of [`TIME_BUCKETS`] equal time buckets of the
//!   run, the sample with the smallest and the one with the largest value (min/max
//!   decimation: every peak survives, at most 2 × 8,192 points per series however long
//!   the run);
//! * the phase portrait keeps every `stride`-th sample, at most [`PHASE_POINTS`]: when the
//!   buffer fills up, every other point is dropped and the stride doubles (a uniform
//!   subsample in time).
//!
//! Drawing goes through the crate's drawing layer ([`crate::draw`], in
//! [`Style::RUN_PLOT`]) and its bundled font. The PNG is written under a temporary name
//! and renamed when complete (see [`gyro_engine::output`]).

mod collect;

use std::path::Path;

use plotters::prelude::*;

use crate::draw::{
    self, Area, Axes, BLUE, BarLabels, DARK_ORANGE, DARK_RED, DrawResult, Phase, PhaseAxis,
    PowerScale, RenderError, Style, TimeBar, Trajectory, ZERO_LINE, num,
};
use gyro_engine::output::TempFile;

pub use collect::{MinMaxSeries, PlotCollector, StridedPoints};

/// Time buckets of the min/max decimation of the time series.
pub const TIME_BUCKETS: usize = 8192;
/// Most points kept for the phase portrait.
pub const PHASE_POINTS: usize = 20_000;

/// Image size, pixels.
const WIDTH: u32 = 1800;
const HEIGHT: u32 = 1050;
/// The look of the run plot.
const STYLE: Style = Style::RUN_PLOT;

/// Why a plot could not be written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The temporary file could not be created, written or renamed.
    #[error("{path}: {source}")]
    Io {
        /// The file concerned.
        path: String,
        /// What went wrong.
        #[source]
        source: std::io::Error,
    },
    /// Plotters failed to draw or encode.
    #[error("drawing failed: {0}")]
    Draw(String),
    /// The bundled font could not be loaded (a broken build).
    #[error("the bundled font could not be registered")]
    Font,
}

impl PlotError {
    fn of_render(path: &Path, e: RenderError) -> Self {
        match e {
            RenderError::Font => PlotError::Font,
            RenderError::Draw(m) => PlotError::Draw(m),
            RenderError::Io(source) => PlotError::Io {
                path: path.display().to_string(),
                source,
            },
        }
    }
}

/// Texts on the figure.
#[derive(Clone, Debug, Default)]
pub struct PlotLabels {
    /// The headline, e.g. `full model (specialised), DOP853`.
    pub title: String,
    /// A second line: excitation, PTO, …
    pub subtitle: String,
    /// The mean absorbed power over the run, W, drawn as a dashed line (if given).
    pub mean_power_w: Option<f64>,
}

/// Renders the figure into a PNG at `final_path`, through a temporary file renamed when
/// complete.
pub fn write_png(
    final_path: &Path,
    data: &PlotCollector,
    labels: &PlotLabels,
) -> Result<(), PlotError> {
    let io = |path: &Path, source| PlotError::Io {
        path: path.display().to_string(),
        source,
    };
    let temp = png_temp_file(final_path).map_err(|e| io(final_path, e))?;
    render(temp.temp_path(), data, labels)?;
    temp.commit().map_err(|e| io(final_path, e))
}

/// The temporary file a PNG for `final_path` is rendered into (`.NAME.tmp-PID-RANDOM.png`):
/// create it before a run to find out early whether the directory is writable, render
/// into its [`TempFile::temp_path`] with [`render`], and commit it when everything else
/// has succeeded.
pub fn png_temp_file(final_path: &Path) -> std::io::Result<TempFile> {
    TempFile::new(final_path, ".png")
}

/// Renders the figure into the PNG file `path` directly (its extension must be `.png`).
pub fn render(path: &Path, data: &PlotCollector, labels: &PlotLabels) -> Result<(), PlotError> {
    draw::render(path, (WIDTH, HEIGHT), |root| draw_all(root, data, labels))
        .map_err(|e| PlotError::of_render(path, e))
}

fn draw_all(root: &Area<'_>, data: &PlotCollector, labels: &PlotLabels) -> DrawResult {
    let body = draw::header(root, &labels.title, &labels.subtitle, &STYLE)?;
    let (left, right) = body.split_horizontally(1080);
    let (top, bottom) = left.split_vertically(479);
    draw_eps_dot(&top, data)?;
    draw_power(&bottom, data, labels.mean_power_w)?;
    draw_phase(&right, data)?;
    Ok(())
}

/// An axis range over a series' `(smallest, largest)` value, padded (`None`: as 0 to 1).
fn padded(range: Option<(f64, f64)>, include_zero: bool) -> std::ops::Range<f64> {
    let (lo, hi) = range.unwrap_or((0.0, 1.0));
    STYLE.padded([lo, hi], include_zero)
}

/// The time axis, s: the run's span (at least 1 s if empty).
fn time_range(data: &PlotCollector) -> (f64, f64) {
    let (t0, t_end) = data.time_span();
    if t_end > t0 {
        (t0, t_end)
    } else {
        (t0, t0 + 1.0)
    }
}

fn draw_eps_dot(area: &Area<'_>, data: &PlotCollector) -> DrawResult {
    let (t0, t1) = time_range(data);
    let y = padded(data.eps_dot().range(), false);
    let (lo, hi) = (y.start, y.end);
    let mut chart = draw::chart(
        area,
        &Axes {
            caption: "Precession rate dε/dt",
            x: t0..t1,
            y,
            x_desc: "time t (s)",
            y_desc: "dε/dt (rad/s)",
        },
        &STYLE,
    )?;
    if lo < 0.0 && hi > 0.0 {
        chart.draw_series(LineSeries::new([(t0, 0.0), (t1, 0.0)], ZERO_LINE))?;
    }
    chart.draw_series(LineSeries::new(
        data.eps_dot().points(),
        BLUE.stroke_width(1),
    ))?;
    Ok(())
}

fn draw_power(area: &Area<'_>, data: &PlotCollector, mean_w: Option<f64>) -> DrawResult {
    let (t0, t1) = time_range(data);
    let scale = PowerScale::for_peak(data.power().range().map_or(0.0, |r| r.1));
    let range = data
        .power()
        .range()
        .map(|(a, b)| (scale.apply(a), scale.apply(b)));
    let y_desc = format!("P ({})", scale.unit);
    let mut chart = draw::chart(
        area,
        &Axes {
            caption: "Absorbed power P = c_PTO (dε/dt)²",
            x: t0..t1,
            y: padded(range, true),
            x_desc: "time t (s)",
            y_desc: &y_desc,
        },
        &STYLE,
    )?;
    chart
        .draw_series(LineSeries::new(
            data.power()
                .points()
                .into_iter()
                .map(|(t, p)| (t, scale.apply(p))),
            DARK_ORANGE.stroke_width(1),
        ))?
        .label("P(t)")
        .legend(draw::line_swatch(DARK_ORANGE, 24, 3));
    if let Some(m) = mean_w.filter(|m| m.is_finite()) {
        let m = scale.apply(m);
        chart
            .draw_series(DashedLineSeries::new(
                [(t0, m), (t1, m)],
                10,
                6,
                DARK_RED.stroke_width(2),
            ))?
            .label(format!("mean {} {}", num(m), scale.unit))
            .legend(draw::line_swatch(DARK_RED, 24, 2));
    }
    draw::series_legend(
        &mut chart,
        SeriesLabelPosition::UpperLeft,
        STYLE.desc_px,
        &STYLE,
    )
}

fn draw_phase(area: &Area<'_>, data: &PlotCollector) -> DrawResult {
    let (t0, t1) = time_range(data);
    // The collector keeps [ε mod 2π, ε̇, t]; the portrait takes [t, ε, ε̇].
    let pts: Vec<[f64; 3]> = data
        .phase()
        .points()
        .iter()
        .map(|p| [p[2], p[0], p[1]])
        .collect();
    let portrait = Phase {
        caption: "Phase portrait",
        points: &pts,
        strobe: &[],
        t_span: (t0, t1),
        marker: 0,
        marker_colour: crate::draw::RED.mix(0.9),
        // Every sample: a line; a subsample far apart in time: dots.
        trajectory: if data.phase().is_complete() {
            Trajectory::Line { alpha: 1.0 }
        } else {
            Trajectory::Dots
        },
        axis: PhaseAxis::ZeroToTwoPi,
    };
    let bar = TimeBar {
        height: 70,
        labels: BarLabels {
            left: &format!("t = {} s", num(t0)),
            right: &format!("{} s", num(t1)),
            title: "colour: time",
        },
        inset: (96, 40),
    };
    draw::phase_grid(area, (1, 1), &[portrait], &STYLE, &bar, &STYLE)
}

#[cfg(test)]
mod tests {
    use super::*;
    use gyro_engine::simulate::Sample;

    #[test]
    fn renders_a_png_with_the_bundled_font() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("fig.png");
        let mut c = PlotCollector::new(0.0, 20.0);
        for k in 0..=2000 {
            let t = k as f64 * 0.01;
            c.push(&Sample {
                t,
                eps: 0.3 * t,
                eps_dot: 0.3 + 0.2 * t.sin(),
                power_w: 4000.0 * (0.3 + 0.2 * t.sin()).powi(2),
                angle: [0.0, 0.1 * t.cos(), 0.0],
                c_pto: 4000.0,
            });
        }
        write_png(
            &path,
            &c,
            &PlotLabels {
                title: "test".into(),
                subtitle: "sub".into(),
                mean_power_w: Some(500.0),
            },
        )
        .unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }
}
