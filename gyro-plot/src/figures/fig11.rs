//! Fig. 11: the number of branches over amplitude × frequency, from the up-chirps of
//! Fig. 10 — per 48-cycle window, of ε̇_a (the paper's map, top) and of ε̇_m (the
//! response's period in forcing periods, bottom); "> 16" = chaotic.

use std::path::Path;

use plotters::prelude::*;

use super::classes::{self, Class, Interval, Span};
use super::{FigureError, FigureReport, STYLE, SharedData, Verdict};
use crate::draw::{self, Area, DrawResult, Swatch};

const TITLE: &str = "branch-count map, amplitude × frequency";
const PAPER: &str = "\"there is a small region with a single branch, namely at low amplitude \
    and high frequency; an even smaller region of 4 branches appears instead at the highest \
    amplitude and smallest frequency. The largest region of periodic solutions has 8 \
    branches\" (of ε̇_a, > 16 = chaotic).";

/// One amplitude's row of a branch-count map.
pub(super) struct MapRow {
    /// The up-chirp's amplitude, degrees.
    pub amplitude_deg: f64,
    /// Its windows as frequency cells (Hz) with their class, by frequency.
    pub cells: Vec<Interval<Class>>,
}

/// What Fig. 11 shows.
pub(super) struct Fig11Data {
    /// The branch counts of ε̇_a (the paper's map), a row per amplitude.
    pub amplitude_map: Vec<MapRow>,
    /// The branch counts of ε̇_m, a row per amplitude.
    pub strobe_map: Vec<MapRow>,
    /// The height of a row: the smallest spacing of the amplitudes (1 if none), degrees.
    pub step_deg: f64,
}

/// The two maps from the shared up-chirps' windows.
pub(super) fn compute(shared: &SharedData) -> Fig11Data {
    let chirps = &shared.chirps_up;
    let step = chirps
        .windows(2)
        .map(|w| (w[1].amplitude_deg - w[0].amplitude_deg).abs())
        .fold(f64::INFINITY, f64::min);
    let map = |amplitude: bool| -> Vec<MapRow> {
        chirps
            .iter()
            .map(|c| MapRow {
                amplitude_deg: c.amplitude_deg,
                cells: classes::chirp_cells(&c.windows, amplitude),
            })
            .collect()
    };
    Fig11Data {
        amplitude_map: map(true),
        strobe_map: map(false),
        step_deg: if step.is_finite() && step > 0.0 {
            step
        } else {
            1.0
        },
    }
}

impl Fig11Data {
    /// The rows' amplitudes, degrees.
    fn amplitudes(&self) -> impl Iterator<Item = f64> + '_ {
        self.amplitude_map.iter().map(|r| r.amplitude_deg)
    }

    /// The classes on either map, by branch count, then chaotic, then undetermined.
    fn classes_present(&self) -> Vec<Class> {
        classes::present(
            self.amplitude_map
                .iter()
                .chain(&self.strobe_map)
                .flat_map(|row| row.cells.iter().map(|c| c.class)),
        )
    }
}

/// Draws the figure into `path`: the two maps and a legend of the classes.
pub(super) fn draw(data: &Fig11Data, path: &Path) -> Result<(), FigureError> {
    super::write_png(
        path,
        (1600, 1150),
        "Fig. 11 — number of branches over amplitude × frequency (up-chirps, c_PTO = 0)",
        "Per window of 48 forcing cycles along each up-chirp of Fig. 10: the smallest N ≤ 16 for \
         which the series repeats every N points (0.5 %, confirmed at 2N and 3N); > 16 = chaotic.",
        |body| {
            let (legend, plots) = body.split_vertically(40);
            let halves = plots.split_evenly((2, 1));
            draw_map(
                &halves[0],
                data,
                &data.amplitude_map,
                "branches of dε/dt_a (semi-distances of extremes; the paper's Fig. 11)",
            )?;
            draw_map(
                &halves[1],
                data,
                &data.strobe_map,
                "branches of dε/dt_m (dε/dt once per forcing period: the response's period)",
            )?;
            let mut x = 24;
            for c in &data.classes_present() {
                let label = match c {
                    Class::Periodic(n) => format!("{n}"),
                    Class::Chaotic => "> 16".to_owned(),
                    Class::Undetermined => "too short".to_owned(),
                };
                let colour = c.colour().to_rgba();
                draw::legend_entry(&legend, (x, 8), colour, &label, Swatch::Box, &STYLE)?;
                x += 36 + 12 * label.len() as i32 + 22;
            }
            Ok(())
        },
    )
}

fn draw_map(area: &Area<'_>, data: &Fig11Data, map: &[MapRow], caption: &str) -> DrawResult {
    let step = data.step_deg;
    let lo = data.amplitudes().fold(f64::INFINITY, f64::min) - 0.5 * step;
    let hi = data.amplitudes().fold(f64::NEG_INFINITY, f64::max) + 0.5 * step;
    let style = STYLE.label_areas(56, 80);
    let mut ch = super::chirp_chart(area, caption, lo..hi, "pitch amplitude θ_a (°)", &style)?;
    for row in map {
        let a = row.amplitude_deg;
        ch.draw_series(row.cells.iter().map(|c| {
            Rectangle::new(
                [(c.lo, a - 0.5 * step), (c.hi, a + 0.5 * step)],
                c.class.colour().filled(),
            )
        }))?;
    }
    Ok(())
}

/// The area of a map (Hz × degrees) covered by each class, largest first, and the
/// map's total.
fn shares(map: &[MapRow], step: f64) -> (Vec<(Class, f64)>, f64) {
    let mut by: Vec<(Class, f64)> = Vec::new();
    for row in map {
        for c in &row.cells {
            match by.iter_mut().find(|x| x.0 == c.class) {
                Some(x) => x.1 += (c.hi - c.lo) * step,
                None => by.push((c.class, (c.hi - c.lo) * step)),
            }
        }
    }
    let total: f64 = by.iter().map(|x| x.1).sum();
    by.sort_by(|a, b| b.1.total_cmp(&a.1));
    (by, total)
}

/// `ε̇_a: share of the map by count — 8 branches 40 %, > 16 (chaotic) 30 %, …`.
fn shares_sentence(name: &str, map: &[MapRow], step: f64) -> String {
    let (by, total) = shares(map, step);
    format!(
        "{name}: share of the map by count — {}.",
        by.iter()
            .take(6)
            .map(|(c, a)| format!("{} {:.0} %", c.text(), 100.0 * a / total.max(1e-300)))
            .collect::<Vec<_>>()
            .join(", ")
    )
}

/// The report: the shares of both maps, the regions of 1, 4 and 8 branches of ε̇_a, the
/// largest periodic region. Verdict: a small (< 15 % of the map) 1-branch region at
/// amplitudes ≤ 6° reaching 0.25 Hz; a 4-branch region at the largest amplitude starting
/// below 0.15 Hz; the largest periodic region of 8 branches.
pub(super) fn report(data: &Fig11Data) -> FigureReport {
    let step = data.step_deg;
    let mut ours = vec![
        shares_sentence("ε̇_a", &data.amplitude_map, step),
        shares_sentence("ε̇_m", &data.strobe_map, step),
    ];
    let regions = regions(&data.amplitude_map, step);
    let total: f64 = regions.iter().fold(0.0, |s, r| s + r.area);
    let describe = |r: &Region| {
        format!(
            "{}°–{}°, {:.3}–{:.3} Hz ({:.1} % of the map)",
            draw::num(r.amp.lo),
            draw::num(r.amp.hi),
            r.freq.lo,
            r.freq.hi,
            100.0 * r.area / total.max(1e-300)
        )
    };
    let list = |n: usize| {
        let v: Vec<String> = regions
            .iter()
            .filter(|r| r.class == Class::Periodic(n) && r.area >= 0.002 * total)
            .take(3)
            .map(describe)
            .collect();
        if v.is_empty() {
            "none".to_owned()
        } else {
            v.join("; ")
        }
    };
    let a_max = data.amplitudes().fold(f64::NEG_INFINITY, f64::max);
    let largest = regions
        .iter()
        .find(|r| matches!(r.class, Class::Periodic(_)));
    ours.push(format!("Regions of 1 branch of ε̇_a: {}.", list(1)));
    ours.push(format!("Regions of 4 branches: {}.", list(4)));
    ours.push(format!("Regions of 8 branches: {}.", list(8)));
    if let Some(r) = largest {
        ours.push(format!(
            "Largest connected periodic region: {} of ε̇_a, {} (paper: 8 branches).",
            r.class.text(),
            describe(r)
        ));
    }
    let checks = [
        regions.iter().any(|r| {
            r.class == Class::Periodic(1)
                && r.amp.hi <= 6.0
                && r.freq.hi >= 0.25
                && r.area < 0.15 * total
        }),
        regions
            .iter()
            .any(|r| r.class == Class::Periodic(4) && r.amp.hi >= a_max && r.freq.lo < 0.15),
        largest.is_some_and(|r| r.class == Class::Periodic(8)),
    ];
    FigureReport::new(11, TITLE, PAPER, ours, Verdict::from_checks(&checks))
}

/// A connected region of cells of one class.
struct Region {
    /// The class of its cells.
    class: Class,
    /// Its area, Hz × degrees.
    area: f64,
    /// The amplitudes it spans, degrees.
    amp: Span,
    /// The frequencies it spans, Hz.
    freq: Span,
}

/// Disjoint sets of cells (union–find with path compression).
struct Components {
    parent: Vec<usize>,
}

impl Components {
    fn new(n: usize) -> Self {
        Components {
            parent: (0..n).collect(),
        }
    }

    fn find(&mut self, x: usize) -> usize {
        let p = &mut self.parent;
        let mut r = x;
        while p[r] != r {
            r = p[r];
        }
        let mut y = x;
        while p[y] != r {
            let next = p[y];
            p[y] = r;
            y = next;
        }
        r
    }

    fn join(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            self.parent[ra] = rb;
        }
    }
}

/// The connected regions of a map (cells touching along frequency within one amplitude,
/// or overlapping in frequency between neighbouring amplitudes), largest first.
fn regions(map: &[MapRow], step: f64) -> Vec<Region> {
    let idx: Vec<(usize, usize)> = map
        .iter()
        .enumerate()
        .flat_map(|(i, row)| (0..row.cells.len()).map(move |k| (i, k)))
        .collect();
    let id =
        |i: usize, k: usize| -> usize { map[..i].iter().map(|m| m.cells.len()).sum::<usize>() + k };
    let mut sets = Components::new(idx.len());
    for (i, row) in map.iter().enumerate() {
        let cs = &row.cells;
        for k in 0..cs.len() {
            if k + 1 < cs.len() && cs[k + 1].class == cs[k].class {
                sets.join(id(i, k), id(i, k + 1));
            }
            if let Some(above) = map.get(i + 1) {
                for (j, c) in above.cells.iter().enumerate() {
                    if c.class == cs[k].class && c.lo < cs[k].hi && cs[k].lo < c.hi {
                        sets.join(id(i, k), id(i + 1, j));
                    }
                }
            }
        }
    }
    let mut out: Vec<(usize, Region)> = Vec::new();
    for &(i, k) in &idx {
        let root = sets.find(id(i, k));
        let (a, cell) = (map[i].amplitude_deg, map[i].cells[k]);
        match out.iter_mut().find(|r| r.0 == root) {
            Some((_, r)) => {
                r.area += (cell.hi - cell.lo) * step;
                r.amp = Span {
                    lo: r.amp.lo.min(a),
                    hi: r.amp.hi.max(a),
                };
                r.freq = Span {
                    lo: r.freq.lo.min(cell.lo),
                    hi: r.freq.hi.max(cell.hi),
                };
            }
            None => out.push((
                root,
                Region {
                    class: cell.class,
                    area: (cell.hi - cell.lo) * step,
                    amp: Span { lo: a, hi: a },
                    freq: cell.span(),
                },
            )),
        }
    }
    let mut v: Vec<Region> = out.into_iter().map(|r| r.1).collect();
    v.sort_by(|a, b| b.area.total_cmp(&a.area));
    v
}

#[cfg(test)]
mod tests {
    use super::super::CHIRP_HZ;
    use super::*;

    /// A map over amplitudes 4, 8, 12, 16° and 20 frequency cells, the class of each cell
    /// from its amplitude and centre frequency.
    fn map(class: impl Fn(f64, f64) -> Class) -> Vec<MapRow> {
        let (f0, f1) = CHIRP_HZ;
        let w = (f1 - f0) / 20.0;
        [4.0, 8.0, 12.0, 16.0]
            .iter()
            .map(|&a| MapRow {
                amplitude_deg: a,
                cells: (0..20)
                    .map(|k| {
                        let lo = f0 + k as f64 * w;
                        Interval {
                            lo,
                            hi: lo + w,
                            class: class(a, lo + 0.5 * w),
                        }
                    })
                    .collect(),
            })
            .collect()
    }

    /// The paper's map: 1 branch at 4° above 0.3 Hz, 4 branches at 16° below 0.1 Hz, a
    /// large region of `middle` branches over 0.15–0.28 Hz, chaos elsewhere.
    fn paper_like(middle: usize) -> Fig11Data {
        let class = |a: f64, f: f64| {
            if a == 4.0 && f > 0.3 {
                Class::Periodic(1)
            } else if a == 16.0 && f < 0.1 {
                Class::Periodic(4)
            } else if (0.15..0.28).contains(&f) {
                Class::Periodic(middle)
            } else {
                Class::Chaotic
            }
        };
        Fig11Data {
            amplitude_map: map(class),
            strobe_map: map(|_, _| Class::Periodic(2)),
            step_deg: 4.0,
        }
    }

    #[test]
    fn the_paper_map_agrees() {
        let r = report(&paper_like(8));
        assert_eq!(r.verdict, Verdict::Agrees);
        assert_eq!(
            r.ours[0],
            "ε̇_a: share of the map by count — 8 branches 50 %, > 16 (chaotic) 44 %, 4 \
             branches 4 %, 1 branch 2 %."
        );
        assert_eq!(
            r.ours[1],
            "ε̇_m: share of the map by count — 2 branches 100 %."
        );
        assert_eq!(
            r.ours[2],
            "Regions of 1 branch of ε̇_a: 4°–4°, 0.307–0.333 Hz (2.5 % of the map)."
        );
        assert_eq!(
            r.ours[3],
            "Regions of 4 branches: 16°–16°, 0.067–0.107 Hz (3.8 % of the map)."
        );
        assert!(r.ours[5].starts_with(
            "Largest connected periodic region: 8 branches of ε̇_a, 4°–16°, 0.147–0.280 Hz"
        ));
    }

    #[test]
    fn a_largest_region_of_2_branches_is_partly() {
        let r = report(&paper_like(2));
        assert_eq!(r.verdict, Verdict::Partly);
        assert!(
            r.ours[4].starts_with("Regions of 8 branches: none."),
            "{}",
            r.ours[4]
        );
    }

    #[test]
    fn a_chaotic_map_differs() {
        let d = Fig11Data {
            amplitude_map: map(|_, _| Class::Chaotic),
            strobe_map: map(|_, _| Class::Chaotic),
            step_deg: 4.0,
        };
        let r = report(&d);
        assert_eq!(r.verdict, Verdict::Differs);
        assert_eq!(r.ours.len(), 5, "no periodic region to name");
    }

    #[test]
    fn regions_join_across_amplitudes() {
        let m = map(|a, f| {
            if f < 0.2 || a == 16.0 {
                Class::Periodic(1)
            } else {
                Class::Chaotic
            }
        });
        let r = regions(&m, 4.0);
        let ones: Vec<&Region> = r.iter().filter(|r| r.class == Class::Periodic(1)).collect();
        assert_eq!(ones.len(), 1, "one region joined through the 16° row");
        assert_eq!((ones[0].amp.lo, ones[0].amp.hi), (4.0, 16.0));
        let chaos = r.iter().filter(|r| r.class == Class::Chaotic).count();
        assert_eq!(chaos, 1);
    }
}
