//! `gyro-sim chirp-map --plot`: per chirp — a line per amplitude and direction, a colour
//! per amplitude (solid up, dashed down) — the largest ε̇_a and the mean ε̄ of each window
//! against the instantaneous forcing frequency (two panels), and under them a strip per
//! chirp of the windows' classification (the branch count of ε̇_m, chaotic or
//! undetermined; an orange foot where the response rotates).

use std::ops::Range;
use std::path::Path;

use plotters::prelude::*;

use super::Class;
use super::{
    Entry, Labels, ROWS_STYLE, STYLE, legend_band, legend_height, legend_rows, row_label_spacing,
    row_labels, runs,
};
use crate::draw::{self, Area, Axes, DrawResult, RenderError, Swatch};
use crate::figures::classes;
use gyro_engine::studies::{ChirpResponse, ChirpWindow};

/// The PNG's size, px.
pub const SIZE: (u32, u32) = (1600, 1350);
/// The most amplitudes named in the legend (beyond, every k-th and the last).
pub const MAX_LEGEND: usize = 20;

/// One window's cell in a chirp's strip.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StripCell {
    /// Its lower frequency edge, Hz (half-way to the neighbouring window's centre).
    pub lo: f64,
    /// Its upper frequency edge, Hz.
    pub hi: f64,
    /// The branch count of ε̇_m.
    pub class: Class,
    /// Whether ε̇ keeps its sign throughout.
    pub rotation: bool,
}

/// One chirp.
#[derive(Clone, Debug, PartialEq)]
pub struct ChirpLine {
    /// `8° up`.
    pub label: String,
    /// Its pitch amplitude, degrees.
    pub amplitude_deg: f64,
    /// Whether the frequency rises (drawn solid; falling: dashed).
    pub up: bool,
    /// Its amplitude's colour.
    pub colour: RGBColor,
    /// `(frequency, largest ε̇_a)` per window in time order, Hz and rad/s.
    pub amplitude: Vec<(f64, Option<f64>)>,
    /// `(frequency, mean ε̄)` per window in time order, Hz and rad/s.
    pub mean: Vec<(f64, Option<f64>)>,
    /// Its windows' cells, by frequency.
    pub cells: Vec<StripCell>,
}

/// What the plot shows.
#[derive(Clone, Debug, PartialEq)]
pub struct ChirpPlot {
    /// The chirps, in the command's order (amplitude-major, up before down).
    pub lines: Vec<ChirpLine>,
    /// The frequency axis: 1/B to 1/A of the period range, Hz.
    pub frequency: (f64, f64),
    /// The amplitudes, ascending, with their colours.
    pub amplitudes: Vec<(f64, RGBColor)>,
}

/// A colour per amplitude of `amplitudes` (sorted, duplicates dropped): the palette's
/// first five for up to five, viridis over the amplitudes' order beyond.
pub fn amplitude_colours(amplitudes: &[f64]) -> Vec<(f64, RGBColor)> {
    let mut a = amplitudes.to_vec();
    a.sort_by(f64::total_cmp);
    a.dedup();
    let n = a.len();
    a.into_iter()
        .enumerate()
        .map(|(i, x)| {
            let c = if n <= 5 {
                draw::PALETTE[i]
            } else {
                draw::viridis(0.92 * i as f64 / (n - 1) as f64)
            };
            (x, c)
        })
        .collect()
}

/// The cells of a chirp's windows, sorted by frequency, the edges half-way between
/// neighbouring centres (the first and last as wide as their neighbour's gap).
pub fn strip_cells(windows: &[ChirpWindow]) -> Vec<StripCell> {
    let mut w: Vec<&ChirpWindow> = windows.iter().collect();
    w.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    let f: Vec<f64> = w.iter().map(|x| x.frequency_hz).collect();
    let n = f.len();
    let gap = |k: usize| {
        if n > 1 {
            f[k.min(n - 2) + 1] - f[k.min(n - 2)]
        } else {
            0.0
        }
    };
    (0..n)
        .map(|k| StripCell {
            lo: if k == 0 {
                f[0] - 0.5 * gap(0)
            } else {
                0.5 * (f[k - 1] + f[k])
            },
            hi: if k + 1 == n {
                f[k] + 0.5 * gap(k)
            } else {
                0.5 * (f[k] + f[k + 1])
            },
            class: Class::of(w[k].branches, w[k].chaotic),
            rotation: w[k].rotation,
        })
        .collect()
}

/// The plot's data from the command's `responses` over `period_range` (s).
pub fn compute(responses: &[ChirpResponse], period_range: (f64, f64)) -> ChirpPlot {
    let all: Vec<f64> = responses.iter().map(|r| r.amplitude_deg).collect();
    let amplitudes = amplitude_colours(&all);
    let colour_of = |a: f64| {
        amplitudes
            .iter()
            .find(|x| x.0 == a)
            .map_or(draw::GREY, |x| x.1)
    };
    let lines = responses
        .iter()
        .map(|r| ChirpLine {
            label: format!("{}° {}", draw::num(r.amplitude_deg), r.direction),
            amplitude_deg: r.amplitude_deg,
            up: r.direction == "up",
            colour: colour_of(r.amplitude_deg),
            amplitude: r
                .windows
                .iter()
                .map(|w| (w.frequency_hz, w.eps_dot_amplitude_max))
                .collect(),
            mean: r
                .windows
                .iter()
                .map(|w| (w.frequency_hz, w.eps_bar_mean))
                .collect(),
            cells: strip_cells(&r.windows),
        })
        .collect();
    ChirpPlot {
        lines,
        frequency: (1.0 / period_range.1, 1.0 / period_range.0),
        amplitudes,
    }
}

impl ChirpPlot {
    /// A panel's y axis, rad/s: from 0 to above every value of `series` of every chirp.
    pub fn y_axis(&self, series: Series) -> Range<f64> {
        let values = self
            .lines
            .iter()
            .flat_map(|l| series(l).iter().filter_map(|p| p.1));
        STYLE.padded(values, true)
    }

    /// The classes of the strips, by branch count, then chaotic, then undetermined.
    pub fn classes_present(&self) -> Vec<Class> {
        classes::present(
            self.lines
                .iter()
                .flat_map(|l| l.cells.iter().map(|c| c.class)),
        )
    }

    /// The amplitudes the legend names: all up to [`MAX_LEGEND`], else every k-th and
    /// the last.
    pub fn legend_amplitudes(&self) -> Vec<(f64, RGBColor)> {
        let a = &self.amplitudes;
        let k = a.len().div_ceil(MAX_LEGEND).max(1);
        let mut v: Vec<(f64, RGBColor)> = a.iter().copied().step_by(k).collect();
        if let Some(&last) = a.last()
            && v.last() != Some(&last)
        {
            v.push(last);
        }
        v
    }

    /// The legend above the panels: the amplitudes' colours, and the directions' lines.
    fn legend(&self) -> Vec<Entry> {
        let mut v: Vec<Entry> = self
            .legend_amplitudes()
            .into_iter()
            .map(|(a, c)| {
                (
                    c.to_rgba(),
                    format!("θ_a = {}°", draw::num(a)),
                    Swatch::Line,
                )
            })
            .collect();
        let (up, down) = (
            self.lines.iter().any(|l| l.up),
            self.lines.iter().any(|l| !l.up),
        );
        if up && down {
            let text = "solid: up-chirp (frequency rising), dashed: down-chirp".to_owned();
            v.push((draw::GREY.to_rgba(), text, Swatch::Line));
        }
        v
    }

    /// The legend under the strips: the classes present, and rotation.
    fn strip_legend(&self) -> Vec<Entry> {
        let mut v: Vec<Entry> = self
            .classes_present()
            .into_iter()
            .map(|c| (c.colour().to_rgba(), c.text(), Swatch::Box))
            .collect();
        let rotation = "rotation (foot)".to_owned();
        v.push((draw::ORANGE.to_rgba(), rotation, Swatch::Box));
        v
    }

    /// The strips' height, px: 100 for the caption and the axis, and per chirp 26 px for
    /// up to 8 chirps, down to 14 px for 20 and more; at most 520.
    pub fn strip_height(&self) -> u32 {
        let n = self.lines.len() as u32;
        let row = 26u32.saturating_sub(n.saturating_sub(8)).max(14);
        (100 + n * row).clamp(150, 520)
    }
}

/// Draws the plot into the PNG file `path`: the title band, the amplitudes' legend, the
/// two panels, the strips and the classes' legend.
pub fn render(path: &Path, data: &ChirpPlot, labels: &Labels) -> Result<(), RenderError> {
    labels.draw_png(path, SIZE, |body| {
        let rest = legend_band(body, &data.legend())?;
        let classes = data.strip_legend();
        let classes_band = legend_height(&classes, 100, SIZE.0);
        let h = rest.dim_in_pixel().1;
        let (panels, rest) = rest.split_vertically(h - data.strip_height() - classes_band);
        let (strips, strip_legend) = rest.split_vertically(data.strip_height());
        let halves = panels.split_evenly((2, 1));
        let amplitude = ("largest dε/dt_a (rad/s)", line_amplitude as Series);
        draw_panel(&halves[0], data, amplitude)?;
        draw_panel(&halves[1], data, ("mean of extremes (rad/s)", line_mean))?;
        draw_strips(&strips, data)?;
        legend_rows(&strip_legend, &classes, (100, 6))
    })
}

/// Which series of a chirp a panel shows: its windows' `(frequency, value)`.
pub type Series = fn(&ChirpLine) -> &[(f64, Option<f64>)];

fn line_amplitude(l: &ChirpLine) -> &[(f64, Option<f64>)] {
    &l.amplitude
}

fn line_mean(l: &ChirpLine) -> &[(f64, Option<f64>)] {
    &l.mean
}

/// One panel: a line per chirp through its windows (broken where a window has no
/// value), a dot at each window.
fn draw_panel(area: &Area<'_>, data: &ChirpPlot, (y_desc, series): (&str, Series)) -> DrawResult {
    let (f0, f1) = data.frequency;
    let mut ch = draw::chart(
        area,
        &Axes {
            caption: "",
            x: f0..f1,
            y: data.y_axis(series),
            x_desc: "instantaneous forcing frequency (Hz)",
            y_desc,
        },
        &STYLE.label_areas(56, 84),
    )?;
    for line in &data.lines {
        let style = line.colour.mix(0.9).stroke_width(2);
        for run in runs(series(line)) {
            if line.up {
                ch.draw_series(LineSeries::new(run.iter().copied(), style))?;
            } else {
                ch.draw_series(DashedLineSeries::new(run.iter().copied(), 9, 6, style))?;
            }
            draw::dots(&mut ch, run, line.colour.to_rgba(), 3)?;
        }
    }
    Ok(())
}

/// A strip per chirp, top to bottom in the command's order: a cell per window coloured
/// by its class, an orange foot where it rotates, the chirp named on the left.
fn draw_strips(area: &Area<'_>, data: &ChirpPlot) -> DrawResult {
    let (f0, f1) = data.frequency;
    let n = data.lines.len().max(1) as f64;
    let mut ch = draw::chart(
        area,
        &Axes {
            caption: "per window: branches of dε/dt_m (the response's period); > 16: chaotic",
            x: f0..f1,
            y: 0.0..n,
            x_desc: "instantaneous forcing frequency (Hz)",
            y_desc: "",
        },
        &ROWS_STYLE,
    )?;
    let mut labels = Vec::new();
    for (k, line) in data.lines.iter().enumerate() {
        let b = n - 1.0 - k as f64;
        ch.draw_series(line.cells.iter().map(|c| {
            Rectangle::new(
                [(c.lo, b + 0.36), (c.hi, b + 0.92)],
                c.class.colour().filled(),
            )
        }))?;
        ch.draw_series(
            line.cells
                .iter()
                .filter(|c| c.rotation)
                .map(|c| Rectangle::new([(c.lo, b + 0.1), (c.hi, b + 0.3)], draw::ORANGE.filled())),
        )?;
        labels.push((b + 0.5, line.label.clone()));
    }
    // The names as large as the rows allow, every k-th when they are close.
    let row_px = (ch.backend_coord(&(f0, 0.0)).1 - ch.backend_coord(&(f0, 1.0)).1) as f64;
    let (px, step) = row_label_spacing(row_px);
    let shown: Vec<(f64, String)> = labels.into_iter().step_by(step).collect();
    row_labels(area, &ch, &shown, px)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::test_data::{chirp, window, windows};

    #[test]
    fn each_amplitude_has_its_own_colour() {
        let c = amplitude_colours(&[8.0, 4.0, 8.0, 12.0]);
        assert_eq!(
            c,
            [(4.0, draw::BLUE), (8.0, draw::ORANGE), (12.0, draw::GREEN)]
        );
        let many: Vec<f64> = (4..=16).map(f64::from).collect();
        let c = amplitude_colours(&many);
        assert_eq!(c.len(), 13);
        assert_eq!(c[0].1, draw::viridis(0.0));
        assert_eq!(c[12].1, draw::viridis(0.92));
        for (i, a) in c.iter().enumerate() {
            assert!(c[i + 1..].iter().all(|b| b.1 != a.1));
        }
    }

    #[test]
    fn strip_cells_tile_the_frequencies_in_order() {
        // A down-chirp: windows in falling frequency.
        let mut w = vec![
            window(0.3, Some(1), Some(1)),
            window(0.2, None, None),
            window(0.1, Some(2), Some(2)),
        ];
        w[0].rotation = true;
        let cells = strip_cells(&w);
        let edges: Vec<(f64, f64)> = cells.iter().map(|c| (c.lo, c.hi)).collect();
        let near = |a: f64, b: f64| (a - b).abs() < 1e-12;
        let want = [(0.05, 0.15), (0.15, 0.25), (0.25, 0.35)];
        assert!(
            edges
                .iter()
                .zip(want)
                .all(|(e, w)| near(e.0, w.0) && near(e.1, w.1))
        );
        let classes: Vec<Class> = cells.iter().map(|c| c.class).collect();
        assert_eq!(
            classes,
            [Class::Periodic(2), Class::Chaotic, Class::Periodic(1)]
        );
        assert_eq!(
            cells.iter().map(|c| c.rotation).collect::<Vec<_>>(),
            [false, false, true]
        );
        let one = strip_cells(&w[..1]);
        assert_eq!((one[0].lo, one[0].hi), (0.3, 0.3));
        assert!(strip_cells(&[]).is_empty());
    }

    fn responses() -> Vec<ChirpResponse> {
        let mut v = Vec::new();
        for a in [4.0, 8.0] {
            for up in [true, false] {
                let mut w = windows(1.0 / 15.0, 1.0 / 3.0, 12, |f| {
                    let b = if f < 0.2 { Some(1) } else { None };
                    (b, b)
                });
                if !up {
                    w.reverse();
                }
                for (k, x) in w.iter_mut().enumerate() {
                    x.eps_dot_amplitude_max = (k != 3).then_some(0.1 * a);
                    x.eps_bar_mean = Some(0.01 * a * k as f64);
                }
                v.push(chirp(a, up, w));
            }
        }
        v
    }

    #[test]
    fn lines_axes_and_legends_follow_the_chirps() {
        let d = compute(&responses(), (3.0, 15.0));
        assert_eq!(d.frequency, (1.0 / 15.0, 1.0 / 3.0));
        let labels: Vec<&str> = d.lines.iter().map(|l| l.label.as_str()).collect();
        assert_eq!(labels, ["4° up", "4° down", "8° up", "8° down"]);
        assert_eq!(d.lines[1].colour, draw::BLUE);
        assert_eq!(d.lines[2].colour, draw::ORANGE);
        assert!(d.lines[0].up && !d.lines[1].up);
        assert_eq!(d.lines[0].amplitude[3].1, None);
        let y = d.y_axis(line_amplitude);
        assert!(y.start < 0.0 && y.end > 0.8 && y.end < 0.9, "{y:?}");
        assert_eq!(d.classes_present(), [Class::Periodic(1), Class::Chaotic]);
        let legend: Vec<String> = d.legend().into_iter().map(|e| e.1).collect();
        assert_eq!(legend[..2], ["θ_a = 4°", "θ_a = 8°"]);
        assert!(legend[2].starts_with("solid: up-chirp"));
        let strip: Vec<String> = d.strip_legend().into_iter().map(|e| e.1).collect();
        assert_eq!(strip, ["1 branch", "> 16 (chaotic)", "rotation (foot)"]);
    }

    #[test]
    fn strips_get_thinner_with_more_chirps() {
        let plot = |n: usize| {
            let r: Vec<ChirpResponse> = (0..n)
                .map(|a| chirp(a as f64 + 1.0, true, Vec::new()))
                .collect();
            compute(&r, (3.0, 15.0)).strip_height()
        };
        assert_eq!(plot(1), 150);
        assert_eq!(plot(4), 204);
        assert_eq!(plot(13), 100 + 13 * 21);
        assert_eq!(plot(26), 100 + 26 * 14);
        assert_eq!(plot(100), 520);
    }

    #[test]
    fn a_long_list_of_amplitudes_is_named_in_part() {
        let many: Vec<ChirpResponse> = (1..=45)
            .map(|a| chirp(f64::from(a), true, Vec::new()))
            .collect();
        let d = compute(&many, (3.0, 15.0));
        let named: Vec<f64> = d.legend_amplitudes().iter().map(|a| a.0).collect();
        assert_eq!(named.len(), 16);
        assert_eq!((named[0], named[1], named[15]), (1.0, 4.0, 45.0));
        assert_eq!(d.legend().len(), 16, "one direction: no line-style entry");
    }

    #[test]
    fn renders_a_png_of_its_size() {
        let d = compute(&responses(), (3.0, 15.0));
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("chirp.png");
        render(&path, &d, &Labels::default()).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
        let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
        assert_eq!((w, h), SIZE);
    }
}
