//! `gyro-sim optimize --plot`: the search's convergence. Top, the objective's mean power
//! of every evaluation (kW, in the order they were made; a point the search asked for
//! outside the bounds, evaluated at the nearest point inside, hollow) and the best so far
//! as a line; bottom, each variable's value at every evaluation as a fraction of its
//! bounds (0 = LO, 1 = HI), so that variables of different units share one axis.

use std::path::Path;

use gyro_engine::studies::OptimizeReport;
use plotters::prelude::*;

use super::{Labels, STYLE};
use crate::draw::{self, Axes, PALETTE, RenderError};

/// The PNG's size, px.
pub const SIZE: (u32, u32) = (1600, 1150);

/// What the plot shows.
#[derive(Clone, Debug, PartialEq)]
pub struct ConvergencePlot {
    /// (evaluation index, kW) of every successful evaluation inside the bounds.
    pub inside: Vec<(f64, f64)>,
    /// The same of the clamped ones (asked for outside the bounds).
    pub clamped: Vec<(f64, f64)>,
    /// (index, kW) of the best power so far, a step at each improvement.
    pub best: Vec<(f64, f64)>,
    /// Each variable's name and (index, fraction of its bounds) at every evaluation.
    pub variables: Vec<(String, Vec<(f64, f64)>)>,
    /// The number of evaluations (the x axis' end).
    pub evaluations: usize,
}

/// The plot's data from the search's report.
pub fn compute(r: &OptimizeReport) -> ConvergencePlot {
    let (mut inside, mut clamped, mut best) = (Vec::new(), Vec::new(), Vec::new());
    let mut top = f64::NEG_INFINITY;
    for e in &r.evaluations {
        let Some(p) = e.mean_power_w.filter(|p| p.is_finite()) else {
            continue;
        };
        let point = (e.index as f64, p / 1e3);
        if e.clamped {
            clamped.push(point);
            continue;
        }
        inside.push(point);
        if p > top {
            if let Some(&(_, last)) = best.last() {
                best.push((point.0, last));
            }
            best.push(point);
            top = p;
        }
    }
    if let Some(&(_, last)) = best.last() {
        best.push((r.evaluations.len().saturating_sub(1) as f64, last));
    }
    let variables = r
        .variables
        .iter()
        .enumerate()
        .map(|(k, name)| {
            let [lo, hi] = r.bounds[k];
            let pts = r
                .evaluations
                .iter()
                .map(|e| (e.index as f64, (e.x[k] - lo) / (hi - lo)))
                .collect();
            ((*name).to_owned(), pts)
        })
        .collect();
    ConvergencePlot {
        inside,
        clamped,
        best,
        variables,
        evaluations: r.evaluations.len(),
    }
}

impl ConvergencePlot {
    /// The power axis: 0 (or the least power, if negative) to the largest, padded.
    fn power_range(&self) -> std::ops::Range<f64> {
        let all = self.inside.iter().chain(&self.clamped).map(|p| p.1);
        let (lo, hi) = all.fold((0.0f64, 0.0f64), |(a, b), p| (a.min(p), b.max(p)));
        let pad = 0.05 * (hi - lo).max(1e-3);
        (lo - pad)..(hi + pad)
    }

    fn index_range(&self) -> std::ops::Range<f64> {
        -0.5..(self.evaluations.max(1) as f64 - 0.5)
    }
}

/// Draws the plot into the PNG file `path`.
pub fn render(path: &Path, data: &ConvergencePlot, labels: &Labels) -> Result<(), RenderError> {
    labels.draw_png(path, SIZE, |body| {
        let (top, bottom) = body.split_vertically(body.dim_in_pixel().1 * 3 / 5);
        let style = STYLE.label_areas(56, 80);
        let mut ch = draw::chart(
            &top,
            &Axes {
                caption: "mean power of each evaluation (kW); line: the best so far",
                x: data.index_range(),
                y: data.power_range(),
                x_desc: "evaluation",
                y_desc: "mean power (kW)",
            },
            &style,
        )?;
        draw::dots(&mut ch, data.inside.clone(), draw::GREY.to_rgba(), 4)?;
        ch.draw_series(
            data.clamped
                .iter()
                .map(|&p| Circle::new(p, 4, draw::GREY.stroke_width(1))),
        )?;
        ch.draw_series(LineSeries::new(
            data.best.clone(),
            PALETTE[0].stroke_width(3),
        ))?;
        let mut ch = draw::chart(
            &bottom,
            &Axes {
                caption: "each variable at each evaluation, as a fraction of its bounds",
                x: data.index_range(),
                y: -0.05..1.05,
                x_desc: "evaluation",
                y_desc: "(x − LO) / (HI − LO)",
            },
            &style,
        )?;
        for (k, (name, pts)) in data.variables.iter().enumerate() {
            let colour = PALETTE[(k + 1) % PALETTE.len()];
            ch.draw_series(LineSeries::new(pts.clone(), colour.stroke_width(2)))?
                .label(name.clone())
                .legend(draw::line_swatch(colour, 24, 2));
        }
        draw::series_legend(&mut ch, SeriesLabelPosition::UpperRight, 16, &STYLE)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use gyro_engine::studies::Evaluation;

    fn eval(index: usize, x: f64, p: Option<f64>, clamped: bool) -> Evaluation {
        Evaluation {
            index,
            x: vec![x],
            mean_power_w: p,
            margin: None,
            bifurcation: None,
            attractors: None,
            seeds: None,
            cases: None,
            clamped,
            error: p.is_none().then(|| "failed".to_owned()),
            cost: 0.0,
        }
    }

    fn report(evaluations: Vec<Evaluation>) -> OptimizeReport {
        OptimizeReport {
            variables: vec!["c_pto"],
            bounds: vec![[0.0, 10000.0]],
            start: vec![5000.0],
            optimum: vec![6000.0],
            mean_power_w: 3000.0,
            margin: None,
            iterations: 2,
            termination: "done".to_owned(),
            failed: None,
            evaluations,
            robustness: Vec::new(),
        }
    }

    #[test]
    fn the_best_so_far_steps_up_and_skips_failed_and_clamped_points() {
        let r = report(vec![
            eval(0, 5000.0, Some(2000.0), false),
            eval(1, 7500.0, Some(1500.0), false),
            eval(2, 10000.0, Some(9000.0), true),
            eval(3, 6000.0, None, false),
            eval(4, 6000.0, Some(3000.0), false),
            eval(5, 5500.0, Some(2900.0), false),
        ]);
        let d = compute(&r);
        assert_eq!(d.inside, [(0.0, 2.0), (1.0, 1.5), (4.0, 3.0), (5.0, 2.9)]);
        assert_eq!(d.clamped, [(2.0, 9.0)]);
        assert_eq!(d.best, [(0.0, 2.0), (4.0, 2.0), (4.0, 3.0), (5.0, 3.0)]);
        assert_eq!(d.variables[0].0, "c_pto");
        assert_eq!(d.variables[0].1[1], (1.0, 0.75));
        assert_eq!(d.evaluations, 6);
        let y = d.power_range();
        assert!(y.start < 0.0 && y.end > 9.0);
    }

    #[test]
    fn renders_a_png_of_its_size() {
        let r = report(
            (0..30)
                .map(|i| {
                    let x =
                        5000.0 + 3000.0 * (0.8f64).powi(i) * if i % 2 == 0 { 1.0 } else { -1.0 };
                    eval(
                        i as usize,
                        x,
                        Some(3000.0 - (x - 5000.0).abs() / 10.0),
                        false,
                    )
                })
                .collect(),
        );
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("conv.png");
        render(&path, &compute(&r), &Labels::default()).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
        let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
        assert_eq!((w, h), SIZE);
    }
}
