//! Every figure of the paper's results (Figs. 4–14), from one call: [`make_all`] (what
//! `gyro-sim figures` and `cargo xtask figures` run).
//!
//! Each figure is one module (`fig04` … `fig14`) in three steps:
//!
//! * `compute` runs what the figure needs, or takes it from the runs several figures
//!   share (`shared::SharedData`: the chirp responses of Figs. 8–11, the c_PTO ramps of
//!   Figs. 12 and 14, the fixed-c_PTO regimes of Figs. 12–13), into the figure's data
//!   struct (`Fig06Data`, …; Figs. 4–5 share `fig04::ValidationData`);
//! * `draw` draws that data into one PNG (labelled axes with units, through
//!   [`crate::draw`] in [`crate::draw::Style::FIGURE`]);
//! * `report` turns the same data, and nothing else, into a [`FigureReport`]: what the
//!   paper says about that figure, what ours shows with the numbers of this run, and a
//!   [`Verdict`] from checks of the paper's statements. Each is tested on synthetic data.
//!
//! [`make_all`] then writes `README.md` beside the figures from those reports
//! (`readme`), so the text is regenerated with the images and never claims more than
//! the run found. Every file is written under a temporary name and renamed when
//! complete; [`file_names`] lists them (with the one figure that is not the paper's: the
//! basins of Fig. 7's coexisting attractors at 0.3 Hz, `fig07-basins.png`).
//!
//! Two settings: the paper's ([`Settings::full`]: 30,000 s chirps for 13 amplitudes,
//! 25 × 13 ramp cases of 2,000 periods) and a coarse one for CI ([`Settings::quick`]:
//! 3,000 s chirps, 4 amplitudes, 5 × 4 ramp cases of 300 periods). Cases run in
//! parallel with rayon; every case is computed independently, so the figures do not
//! depend on the number of threads.

mod bounds;
pub(crate) mod classes;
mod fig04;
mod fig05;
mod fig06;
mod fig07;
mod fig08;
mod fig09;
mod fig10;
mod fig11;
mod fig12;
mod fig13;
mod fig14;
mod readme;
mod report;
mod runs;
mod settings;
mod shared;
#[cfg(test)]
pub(crate) mod test_data;

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::time::Instant;

use plotters::style::RGBAColor;
use rayon::prelude::*;

use crate::draw::{self, Area, Axes, Chart, DrawResult, Phase, Style, TimeBar, Trajectory};

use gyro_engine::equations::StructureMismatch;
use gyro_engine::output::TempFile;
use gyro_engine::studies::{Progress, SeriesPoint, StudyError};

pub use report::{FigureReport, Verdict};
pub use settings::Settings;
use shared::SharedData;

/// Why the figures could not be made.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// A study (a run, a classification) failed.
    #[error("figure {figure}: {source}")]
    Study {
        /// The figure concerned (0: the shared data).
        figure: u8,
        /// What failed.
        #[source]
        source: StudyError,
    },
    /// The default spec does not fit the generated equations (a stale build).
    #[error("{0}")]
    Model(#[from] StructureMismatch),
    /// Drawing or encoding a PNG failed.
    #[error("{path}: drawing failed: {message}")]
    Draw {
        /// The file concerned.
        path: String,
        /// What went wrong.
        message: String,
    },
    /// A file could not be written or renamed.
    #[error("{path}: {source}")]
    Io {
        /// The file concerned.
        path: String,
        /// What went wrong.
        #[source]
        source: std::io::Error,
    },
}

impl FigureError {
    fn io(path: &Path, source: std::io::Error) -> Self {
        FigureError::Io {
            path: path.display().to_string(),
            source,
        }
    }
}

/// Turns a study error into figure `n`'s [`FigureError::Study`] (for `map_err`; 0: the
/// shared data).
fn study_failed(n: u8) -> impl Fn(StudyError) -> FigureError {
    move |source| FigureError::Study { figure: n, source }
}

/// Makes one figure: from the shared data, into its PNG (the path given), with the
/// progress bar; returns its report.
type Maker = fn(&SharedData, &Path, &dyn Progress) -> Result<FigureReport, FigureError>;

/// The [`Maker`] of a figure module whose steps are `compute(shared)` (returning its data,
/// or with `?` a `Result` of it), `draw(&data, png)` and `report(&data)`.
macro_rules! figure {
    ($fig:ident) => {
        |shared, png, _| drawn($fig::compute(shared), png, $fig::draw, $fig::report)
    };
    ($fig:ident?) => {
        |shared, png, _| drawn($fig::compute(shared)?, png, $fig::draw, $fig::report)
    };
}

/// The figures, in order.
const FIGURES: [(u8, Maker); 11] = [
    (4, |s, png, p| fig04::make(&fig04::FIG4, s, png, p)),
    (5, |s, png, p| fig04::make(&fig05::FIG5, s, png, p)),
    (6, figure!(fig06?)),
    (7, figure!(fig07?)),
    (8, figure!(fig08?)),
    (9, |s, png, _| fig09::make(s, png)),
    (10, figure!(fig10)),
    (11, figure!(fig11)),
    (12, figure!(fig12?)),
    (13, fig13::make),
    (14, figure!(fig14)),
];

/// The last two steps of a figure: draws its `data` into `png`, then reports on it.
fn drawn<D>(
    data: D,
    png: &Path,
    draw: fn(&D, &Path) -> Result<(), FigureError>,
    report: fn(&D) -> FigureReport,
) -> Result<FigureReport, FigureError> {
    draw(&data, png)?;
    Ok(report(&data))
}

/// The figures' further PNGs, not in the paper: the basins of the coexisting attractors
/// of Fig. 7's 0.3 Hz case.
const EXTRA_FILES: [(u8, &str); 1] = [(7, fig07::BASINS_FILE)];

/// The further PNGs of figure `n`.
fn extra_files(n: u8) -> Vec<&'static str> {
    EXTRA_FILES
        .iter()
        .filter(|(m, _)| *m == n)
        .map(|(_, f)| *f)
        .collect()
}

/// The file names [`make_all`] writes (the PNGs, each figure's own then its further ones,
/// then `README.md`).
pub fn file_names() -> Vec<String> {
    FIGURES
        .iter()
        .flat_map(|&(n, _)| {
            std::iter::once(file_name(n)).chain(extra_files(n).into_iter().map(str::to_owned))
        })
        .chain(std::iter::once("README.md".to_owned()))
        .collect()
}

/// Makes every figure into `out_dir` (created if missing) with the paper's settings, or
/// the coarse CI ones when `quick`, and writes `out_dir/README.md` from the reports.
pub fn make_all(
    out_dir: &Path,
    quick: bool,
    progress: &dyn Progress,
) -> Result<Vec<FigureReport>, FigureError> {
    let settings = if quick {
        Settings::quick()
    } else {
        Settings::full()
    };
    make_all_with(out_dir, settings, progress)
}

/// [`make_all`] with explicit settings.
pub fn make_all_with(
    out_dir: &Path,
    settings: Settings,
    progress: &dyn Progress,
) -> Result<Vec<FigureReport>, FigureError> {
    let start = Instant::now();
    std::fs::create_dir_all(out_dir).map_err(|e| FigureError::io(out_dir, e))?;
    // Find out early whether the directory is writable.
    drop(
        TempFile::new(&out_dir.join("README.md"), ".md")
            .map_err(|e| FigureError::io(out_dir, e))?,
    );
    progress.begin(settings.planned_cases());
    progress.message("chirps, ramps and the T = 5 s sweep");
    let data = shared::compute(settings, progress)?;
    let shared_s = start.elapsed().as_secs_f64();
    let mut reports: Vec<FigureReport> = FIGURES
        .par_iter()
        .map(|&(n, make)| {
            let t = Instant::now();
            let mut r = make(&data, &png_path(out_dir, n), progress)?;
            r.number = n;
            r.seconds = t.elapsed().as_secs_f64();
            progress.message(&format!("fig. {n} done"));
            progress.tick();
            Ok(r)
        })
        .collect::<Result<_, FigureError>>()?;
    reports.sort_by_key(|r| r.number);
    let total_s = start.elapsed().as_secs_f64();
    let (arm_m, gimbal_offset_m) = data.assumed_geometry();
    let run = readme::RunSummary {
        settings: &data.settings,
        arm_m,
        gimbal_offset_m,
        fixed_t5: &data.fixed_t5,
        shared_s,
        total_s,
        threads: rayon::current_num_threads(),
    };
    let readme = readme::readme(&run, &reports);
    readme::write_text(&out_dir.join("README.md"), &readme)?;
    Ok(reports)
}

/// The frequency range of the chirps (periods 15 s to 3 s), Hz.
const CHIRP_HZ: (f64, f64) = (1.0 / 15.0, 1.0 / 3.0);

/// A chart over the chirps' frequency range ([`CHIRP_HZ`]) in `style`, y over `y`
/// described by `y_desc`, `caption` above (none if empty).
fn chirp_chart<'a, 'b>(
    area: &'a Area<'b>,
    caption: &str,
    y: Range<f64>,
    y_desc: &str,
    style: &Style,
) -> DrawResult<Chart<'a, 'b>> {
    let (fmin, fmax) = CHIRP_HZ;
    let axes = Axes {
        caption,
        x: fmin..fmax,
        y,
        x_desc: "instantaneous forcing frequency (Hz)",
        y_desc,
    };
    draw::chart(area, &axes, style)
}

/// A chart over the first `t_end` s of a run from rest, in `style`, y over `y` described
/// by `y_desc`, `caption` above (none if empty).
fn time_chart<'a, 'b>(
    area: &'a Area<'b>,
    caption: &str,
    t_end: f64,
    y: Range<f64>,
    y_desc: &str,
    style: &Style,
) -> DrawResult<Chart<'a, 'b>> {
    let axes = Axes {
        caption,
        x: 0.0..t_end,
        y,
        x_desc: "time t (s)",
        y_desc,
    };
    draw::chart(area, &axes, style)
}

/// A chirp's series against frequency as dots of 1 px.
fn chirp_dots(ch: &mut Chart<'_, '_>, series: &[SeriesPoint], colour: RGBAColor) -> DrawResult {
    draw::dots(
        ch,
        series.iter().map(|p| (p.frequency_hz, p.value)),
        colour,
        1,
    )
}

/// The look of the figures.
const STYLE: Style = Style::FIGURE;
/// The look of their phase portraits (narrower label areas).
const PHASE_STYLE: Style = Style::FIGURE.label_areas(52, 76);

/// One phase portrait of a figure: a run coloured by time, with red markers.
struct Portrait {
    /// Above the chart.
    caption: String,
    /// The run, `[t (s), ε (rad), ε̇ (rad/s)]`.
    points: Vec<[f64; 3]>,
    /// The marked stroboscopic samples, `[t (s), ε (rad), ε̇ (rad/s)]`.
    strobe: Vec<[f64; 3]>,
    /// The times of the colour map's ends, s.
    t_span: (f64, f64),
    /// Marker radius, px.
    marker: u32,
    /// Opacity of the line (1: opaque).
    alpha: f64,
}

/// Draws `portraits` on an even grid of `layout` (rows, columns) over `area`, above the
/// colour bar of time `bar`.
fn draw_portraits(
    area: &Area<'_>,
    layout: (usize, usize),
    portraits: &[Portrait],
    bar: &TimeBar<'_>,
) -> DrawResult {
    let phases: Vec<Phase<'_>> = portraits
        .iter()
        .map(|p| Phase {
            marker: p.marker,
            trajectory: Trajectory::Line { alpha: p.alpha },
            ..Phase::line(&p.caption, &p.points, &p.strobe, p.t_span)
        })
        .collect();
    draw::phase_grid(area, layout, &phases, &PHASE_STYLE, bar, &STYLE)
}

/// Draws a PNG of `size` (px) into `path` through a temporary file renamed when complete:
/// the title band ([`draw::header`] of `title` and `subtitle`), and `draw` on the rest.
fn write_png(
    path: &Path,
    size: (u32, u32),
    title: &str,
    subtitle: &str,
    draw: impl FnOnce(&Area<'_>) -> DrawResult,
) -> Result<(), FigureError> {
    let err = |e: draw::RenderError| FigureError::Draw {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    draw::ensure_font().map_err(err)?;
    let tmp = TempFile::new(path, ".png").map_err(|e| FigureError::io(path, e))?;
    draw::render(tmp.temp_path(), size, |root| {
        draw(&draw::header(root, title, subtitle, &STYLE)?)
    })
    .map_err(err)?;
    tmp.commit().map_err(|e| FigureError::io(path, e))
}

/// The PNG of figure `n`: `fig04.png`.
fn file_name(n: u8) -> String {
    format!("fig{n:02}.png")
}

/// The PNG of figure `n` in `out_dir`.
fn png_path(out_dir: &Path, n: u8) -> PathBuf {
    out_dir.join(file_name(n))
}
