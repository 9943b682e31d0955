//! Classifications turned into intervals and text: the [`Class`] of a chirp window or a
//! steady state by its branch count, runs of equal class merged into intervals, and
//! summaries of regimes and intervals in words.

use plotters::style::RGBColor;

use crate::draw::{BRANCH_COLOURS, CHAOTIC, UNDETERMINED};

use gyro_engine::studies::{ChirpWindow, RegimeReport};

/// A branch count for a table: "N" or "> 16".
pub(crate) fn branches_text(b: Option<usize>) -> String {
    b.map_or_else(|| "> 16".to_owned(), |n| n.to_string())
}

/// A steady regime in words: "period 2, oscillation, λ = −0.03/s".
pub(crate) fn regime_text(r: &RegimeReport) -> String {
    let kind = match r.branches {
        Some(n) => format!("period {n}"),
        None if r.chaotic => "chaotic (> 16 branches)".to_owned(),
        None => "no period ≤ 16 (undetermined)".to_owned(),
    };
    let motion = if r.rotation {
        "rotation"
    } else {
        "oscillation"
    };
    let amp = match r.branches_amplitude {
        Some(1) => "1 branch".to_owned(),
        Some(n) => format!("{n} branches"),
        None => "> 16 branches".to_owned(),
    };
    let lam = r
        .lyapunov_per_s
        .map_or(String::new(), |l| format!(", λ = {l:+.3}/s"));
    if r.branches.is_some() {
        format!("{kind} ({amp} of ε̇_a), {motion}{lam}")
    } else {
        format!("{kind}, {motion}{lam}")
    }
}

/// A span `[lo, hi]` of some quantity (frequency in Hz, c_PTO in N m s/rad, …).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Span {
    /// The lower edge.
    pub lo: f64,
    /// The upper edge.
    pub hi: f64,
}

impl Span {
    /// `hi − lo`.
    pub fn width(self) -> f64 {
        self.hi - self.lo
    }

    /// Whether `x` lies in `[lo, hi]`.
    pub fn contains(self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }
}

/// A span `[lo, hi]` of one class.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Interval<T> {
    /// The lower edge.
    pub lo: f64,
    /// The upper edge.
    pub hi: f64,
    /// What holds over it.
    pub class: T,
}

impl<T> Interval<T> {
    /// Its edges.
    pub fn span(&self) -> Span {
        Span {
            lo: self.lo,
            hi: self.hi,
        }
    }

    /// `hi − lo`.
    pub fn width(&self) -> f64 {
        self.hi - self.lo
    }

    /// Whether `x` lies in `[lo, hi]`.
    pub fn contains(&self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }
}

/// The spans of the intervals of `iv` whose class is `true`.
pub(crate) fn spans_where(iv: &[Interval<bool>]) -> Vec<Span> {
    iv.iter().filter(|x| x.class).map(Interval::span).collect()
}

/// Consecutive items of equal class merged into intervals; the items are `(centre,
/// class)` sorted by centre, and the edges lie half-way between centres.
pub(crate) fn intervals<T: PartialEq + Clone>(items: &[(f64, T)]) -> Vec<Interval<T>> {
    let n = items.len();
    let edge = |k: usize| -> f64 {
        if k == 0 {
            items[0].0 - 0.5 * (items.get(1).map_or(0.0, |i| i.0 - items[0].0))
        } else if k == n {
            items[n - 1].0 + 0.5 * (items[n - 1].0 - items[n.saturating_sub(2)].0)
        } else {
            0.5 * (items[k - 1].0 + items[k].0)
        }
    };
    let mut out: Vec<Interval<T>> = Vec::new();
    let mut start = 0;
    for k in 1..=n {
        if k == n || items[k].1 != items[start].1 {
            out.push(Interval {
                lo: edge(start),
                hi: edge(k),
                class: items[start].1.clone(),
            });
            start = k;
        }
    }
    out
}

/// A list of spans as text with `digits` decimals: "0.070–0.110, 0.250–0.300" ("none"
/// if empty).
pub(crate) fn ranges_text(r: &[Span], digits: usize) -> String {
    if r.is_empty() {
        return "none".to_owned();
    }
    r.iter()
        .map(|s| format!("{:.digits$}–{:.digits$}", s.lo, s.hi))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The distinct classes among `classes`, by branch count, then chaotic, then undetermined
/// (the order of a legend).
pub fn present(classes: impl Iterator<Item = Class>) -> Vec<Class> {
    let mut v: Vec<Class> = classes.collect();
    v.sort_by_key(|c| match c {
        Class::Periodic(n) => *n,
        Class::Chaotic => 100,
        Class::Undetermined => 101,
    });
    v.dedup();
    v
}

/// The class of a window or a steady state by its branch count.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Class {
    /// The smallest N ≤ 16 that fits.
    Periodic(usize),
    /// No N ≤ 16 fits.
    Chaotic,
    /// Too short to test.
    Undetermined,
}

impl Class {
    /// The class of a branch count (`None`: chaotic if `chaotic`, else undetermined).
    pub fn of(b: Option<usize>, chaotic: bool) -> Class {
        match (b, chaotic) {
            (Some(n), _) => Class::Periodic(n),
            (None, true) => Class::Chaotic,
            (None, false) => Class::Undetermined,
        }
    }

    /// `1 branch`, `4 branches`, `> 16 (chaotic)`, `undetermined`.
    pub fn text(self) -> String {
        match self {
            Class::Periodic(n) => format!("{n} branch{}", if n == 1 { "" } else { "es" }),
            Class::Chaotic => "> 16 (chaotic)".to_owned(),
            Class::Undetermined => "undetermined".to_owned(),
        }
    }

    /// Its colour on the maps ([`BRANCH_COLOURS`] by count).
    pub fn colour(self) -> RGBColor {
        match self {
            Class::Periodic(n) => BRANCH_COLOURS[(n.clamp(1, 16)) - 1],
            Class::Chaotic => CHAOTIC,
            Class::Undetermined => UNDETERMINED,
        }
    }
}

/// The classes of a chirp's windows against frequency (sorted): of ε̇_m, or of ε̇_a
/// (`amplitude`; no count there reads as > 16).
pub(crate) fn chirp_classes(w: &[ChirpWindow], amplitude: bool) -> Vec<(f64, Class)> {
    let mut v: Vec<(f64, Class)> = w
        .iter()
        .map(|w| {
            let c = if amplitude {
                Class::of(w.branches_amplitude, true)
            } else {
                Class::of(w.branches, w.chaotic)
            };
            (w.frequency_hz, c)
        })
        .collect();
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    v
}

/// The cells of a chirp's windows: a frequency interval (Hz) and its class per window,
/// sorted by frequency, the edges half-way between window centres.
pub(crate) fn chirp_cells(w: &[ChirpWindow], amplitude: bool) -> Vec<Interval<Class>> {
    let items = chirp_classes(w, amplitude);
    let n = items.len();
    (0..n)
        .map(|k| {
            let lo = if k == 0 {
                items[0].0 - 0.5 * items.get(1).map_or(0.0, |i| i.0 - items[0].0)
            } else {
                0.5 * (items[k - 1].0 + items[k].0)
            };
            let hi = if k + 1 == n {
                items[k].0 + 0.5 * (items[k].0 - items[k.saturating_sub(1)].0)
            } else {
                0.5 * (items[k].0 + items[k + 1].0)
            };
            Interval {
                lo,
                hi,
                class: items[k].1,
            }
        })
        .collect()
}

/// Intervals of each class, widest class first: "> 16 (chaotic): 0.110–0.290 (0.180 Hz
/// in all); 1 branch: …" (the unit only with the total). Intervals narrower than
/// `min_width` are left out of the list (not of the totals); at most `max_list` per
/// class.
pub(crate) fn class_summary(
    iv: &[Interval<Class>],
    unit: &str,
    digits: usize,
    min_width: f64,
    max_list: usize,
) -> String {
    let mut classes: Vec<Class> = Vec::new();
    for x in iv {
        if !classes.contains(&x.class) {
            classes.push(x.class);
        }
    }
    let total = |c: Class| -> f64 {
        iv.iter()
            .filter(|x| x.class == c)
            .fold(0.0, |s, x| s + x.width())
    };
    classes.sort_by(|a, b| total(*b).total_cmp(&total(*a)));
    classes
        .iter()
        .map(|&c| {
            let list: Vec<Span> = iv
                .iter()
                .filter(|x| x.class == c && x.width() >= min_width)
                .map(Interval::span)
                .collect();
            let shown = list.len().min(max_list);
            let more = if list.len() > shown {
                format!(" and {} more", list.len() - shown)
            } else {
                String::new()
            };
            let places = if list.is_empty() {
                "only narrow windows".to_owned()
            } else {
                format!("{}{more}", ranges_text(&list[..shown], digits))
            };
            format!(
                "{}: {places} ({:.digits$} {unit} in all)",
                c.text(),
                total(c)
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn intervals_merge_equal_neighbours() {
        let items = [(1.0, 'a'), (2.0, 'a'), (3.0, 'b'), (4.0, 'a')];
        let iv = intervals(&items);
        let iv: Vec<(f64, f64, char)> = iv.iter().map(|x| (x.lo, x.hi, x.class)).collect();
        assert_eq!(iv, [(0.5, 2.5, 'a'), (2.5, 3.5, 'b'), (3.5, 4.5, 'a')]);
    }
}
