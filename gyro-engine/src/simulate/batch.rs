//! One-coordinate runs in lockstep: up to [`LANES`] cases of one model integrated by the
//! Taylor method together, their series computed in [`Lanes`] (element by element, so
//! vectorised), each case keeping its own step size, end time and observer.
//!
//! Each lane does exactly what its case does alone (the same series operations in the
//! same order, the same step-size rule, the same steps), so its outcome and every step
//! its observer sees equal a one-at-a-time [`run`](super::run) to the last bit, as long
//! as all lanes take the same series program (pitch only, or any motion) as they would
//! alone — which they do when every case's motion is pitch only, or none is.

use super::{Integrator, RunConfig};
use crate::excitation::Excitation;
use crate::integrate::{IntegrateError, Observer, Outcome};
use crate::model::EquationOfMotion;
use crate::series::{
    LANES, Lanes, MAX_ORDER, Series, Workspace, input_series, one_coordinate_lanes,
};

/// Runs `cases` (at most [`LANES`]; each an excitation and a configuration whose
/// integrator is the Taylor method, all at the same tolerances) in lockstep, showing
/// `observers[i]` every step of case i. One result per case, in order: a case that fails
/// stops there and the others go on.
///
/// # Errors
/// For the whole batch (before any step): more cases than lanes, observers not one per
/// case, an integrator that is not the Taylor method or tolerances that differ.
pub fn run_batch<M, E, O>(
    model: &M,
    cases: &[(&E, RunConfig)],
    observers: &mut [O],
) -> Result<Vec<Result<Outcome, IntegrateError>>, IntegrateError>
where
    M: EquationOfMotion + ?Sized,
    E: Excitation + ?Sized,
    O: Observer,
{
    let taylor = batch_method(cases, observers.len())?;
    let p = taylor.order();
    let mut lanes: Vec<Lane<'_, E>> = cases.iter().map(|(e, cfg)| Lane::start(*e, cfg)).collect();
    // The cases' first series, then each observer's `begin` (as one run does).
    let mut batch = Batch::new(lanes.len());
    batch.series(model, &mut lanes, p);
    for (lane, obs) in lanes.iter_mut().zip(observers.iter_mut()) {
        if lane.result.is_none() {
            obs.begin(lane.cfg.t0, &lane.cfg.y0, lane.cfg.t_end);
            if lane.cfg.t_end == lane.cfg.t0 {
                lane.result = Some(Ok(()));
            }
        }
    }
    while lanes.iter().any(|l| l.result.is_none()) {
        for (l, (lane, obs)) in lanes.iter_mut().zip(observers.iter_mut()).enumerate() {
            if lane.result.is_some() {
                continue;
            }
            let coeffs = batch.coefficients(l, p);
            match taylor.advance(
                &coeffs[..=p],
                lane.horizon,
                lane.cfg.t_end,
                &mut lane.out,
                obs,
            ) {
                Ok(true) => lane.result = Some(Ok(())),
                Ok(false) => {}
                Err(e) => lane.result = Some(Err(e)),
            }
        }
        if lanes.iter().any(|l| l.result.is_none()) {
            batch.series(model, &mut lanes, p);
        }
    }
    Ok(lanes.into_iter().map(Lane::finish).collect())
}

/// The Taylor method every case shares, checked.
fn batch_method(
    cases: &[(&(impl Excitation + ?Sized), RunConfig)],
    observers: usize,
) -> Result<crate::integrate::Taylor, IntegrateError> {
    let invalid = |m: String| Err(IntegrateError::InvalidArgument(m));
    if cases.len() > LANES || cases.len() != observers {
        return invalid(format!(
            "a batch takes 1 to {LANES} cases with one observer each, found {} cases and {observers} observers",
            cases.len()
        ));
    }
    let Some(Integrator::Taylor(first)) = cases.first().map(|c| c.1.integrator) else {
        return invalid("a batch runs the Taylor method".to_owned());
    };
    if cases
        .iter()
        .any(|(_, cfg)| cfg.integrator != Integrator::Taylor(first))
    {
        return invalid("a batch's cases share one Taylor method and its tolerances".to_owned());
    }
    first.check()?;
    Ok(first)
}

/// A batch's lanes run the damper (engaged or not): the torque of the other laws is
/// built per case (`pto::series`), which the lanes do not.
fn damper_only(ws: &Workspace) -> Result<(), crate::integrate::NoSeries> {
    if ws.torque.law().runs_in_lanes() {
        Ok(())
    } else {
        Err(crate::integrate::NoSeries(
            "a batch runs the damper PTO law only (the other laws run one case at a time)",
        ))
    }
}

/// One case of a batch: where it is, and how it ended.
struct Lane<'a, E: ?Sized> {
    excitation: &'a E,
    cfg: &'a RunConfig,
    out: Outcome,
    horizon: f64,
    result: Option<Result<(), IntegrateError>>,
}

impl<'a, E: Excitation + ?Sized> Lane<'a, E> {
    fn start(excitation: &'a E, cfg: &'a RunConfig) -> Self {
        let result = crate::integrate::check_span(cfg.t0, &cfg.y0, cfg.t_end)
            .err()
            .map(Err);
        Lane {
            excitation,
            cfg,
            out: Outcome::at_start(cfg.t0, cfg.y0),
            horizon: f64::INFINITY,
            result,
        }
    }

    fn finish(self) -> Result<Outcome, IntegrateError> {
        match self.result {
            Some(Err(e)) => Err(e),
            _ => Ok(self.out),
        }
    }
}

/// The batch's working memory: each lane's input series, the lanes' slots and series.
struct Batch {
    ws: [Workspace; LANES],
    slots: Vec<Series<Lanes>>,
    out: [[Lanes; 2]; MAX_ORDER + 1],
    /// The lanes in use (the rest repeat the last one's inputs, their results unused).
    used: usize,
}

impl Batch {
    fn new(used: usize) -> Self {
        Batch {
            ws: std::array::from_fn(|_| Workspace::new()),
            slots: Vec::new(),
            out: [[Lanes::default(); 2]; MAX_ORDER + 1],
            used,
        }
    }

    /// The series of every running lane at its current state (a finished lane's inputs
    /// are refreshed too, harmlessly: its result is kept).
    fn series<M, E>(&mut self, model: &M, lanes: &mut [Lane<'_, E>], p: usize)
    where
        M: EquationOfMotion + ?Sized,
        E: Excitation + ?Sized,
    {
        let mut program = None;
        let mut y = [[0.0; 2]; LANES];
        for (l, lane) in lanes.iter_mut().enumerate() {
            y[l] = lane.out.y;
            if lane.result.is_some() {
                continue;
            }
            let pto = &lane.cfg.pto;
            match input_series(model, lane.excitation, pto, lane.out.t, p, &mut self.ws[l])
                .and_then(|r| damper_only(&self.ws[l]).map(|()| r))
            {
                Ok((prog, horizon)) => {
                    lane.horizon = horizon;
                    lane.out.stats.rhs_evals += 1;
                    program = Some(prog);
                }
                Err(e) => {
                    let msg = format!("Taylor: {}", e.0);
                    lane.result = Some(Err(IntegrateError::InvalidArgument(msg)));
                }
            }
        }
        let Some(program) = program else { return };
        // Unused lanes repeat the last used lane, so every lane computes finite numbers.
        for l in self.used..LANES {
            self.ws[l] = self.ws[self.used - 1].clone();
            y[l] = y[self.used - 1];
        }
        one_coordinate_lanes(&program, &y, p, &self.ws, &mut self.slots, &mut self.out);
    }

    /// Lane `l`'s series `[ε_k, ε̇_k]`, k = 0…p.
    fn coefficients(&self, l: usize, p: usize) -> [[f64; 2]; MAX_ORDER + 1] {
        let mut c = [[0.0; 2]; MAX_ORDER + 1];
        for (k, row) in c.iter_mut().enumerate().take(p + 1) {
            *row = self.out[k].map(|v| v.0[l]);
        }
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::equations::{Equations, ModelKind};
    use crate::excitation::{Chirp, Direction, Harmonic, Sweep};
    use crate::integrate::{Step, Taylor};
    use crate::pto::PtoLaw;
    use model_spec::Spec;
    use std::ops::ControlFlow;

    /// Every step an observer sees: its ends and the state at its end, as bits.
    #[derive(Default)]
    struct Record(Vec<[u64; 4]>);
    impl Observer for Record {
        fn observe(&mut self, s: &Step<'_>) -> ControlFlow<()> {
            let mid = s.dense(0.5 * (s.t_old + s.t_new));
            self.0
                .push([s.t_new, s.y_new[1], mid[0], mid[1]].map(f64::to_bits));
            ControlFlow::Continue(())
        }
    }

    fn model() -> Equations {
        Equations::new(&Spec::default_spec(), "default", ModelKind::Full).unwrap()
    }

    fn taylor() -> Integrator {
        Integrator::Taylor(Taylor::new(1e-9, 1e-9))
    }

    /// Four chirps of different amplitudes, dampings and lengths (and three, leaving a
    /// lane unused): each lane's steps, dense output and outcome equal its run alone, bit
    /// for bit.
    #[test]
    fn a_batch_equals_its_cases_one_at_a_time() {
        let model = model();
        let chirps: Vec<Chirp> = [4.0, 8.0, 12.0, 16.0f64]
            .iter()
            .map(|a| {
                let amp = [0.0, a.to_radians(), 0.0];
                Chirp::new(amp, (3.0, 15.0), 400.0, Direction::Up, Sweep::Frequency).unwrap()
            })
            .collect();
        let cfgs: Vec<RunConfig> = [(0.0, 400.0), (4000.0, 400.0), (2000.0, 250.0), (0.0, 333.0)]
            .iter()
            .map(|&(c, t_end)| {
                let mut cfg = RunConfig::new(t_end, PtoLaw::Constant(c)).with_integrator(taylor());
                cfg.y0 = [0.1, -0.2];
                cfg
            })
            .collect();
        for n in [4, 3] {
            let cases: Vec<(&Chirp, RunConfig)> = chirps
                .iter()
                .zip(&cfgs)
                .take(n)
                .map(|(e, c)| (e, *c))
                .collect();
            let mut batch: Vec<Record> = (0..n).map(|_| Record::default()).collect();
            let outcomes = run_batch(&model, &cases, &mut batch).unwrap();
            for (i, (e, cfg)) in cases.iter().enumerate() {
                let mut alone = Record::default();
                let o = super::super::run(&model, *e, cfg, &mut alone).unwrap();
                let b = outcomes[i].as_ref().unwrap();
                assert_eq!(b.t, cfg.t_end);
                assert_eq!(
                    b.y.map(f64::to_bits),
                    o.y.map(f64::to_bits),
                    "case {i} of {n}"
                );
                assert_eq!(b.stats, o.stats, "case {i} of {n}");
                assert!(alone.0.len() > 50, "case {i}: {} steps", alone.0.len());
                assert!(batch[i].0 == alone.0, "case {i} of {n}: the steps differ");
            }
        }
    }

    #[test]
    fn a_batch_refuses_what_it_cannot_run() {
        let model = model();
        let waves = Harmonic::from_degrees([0.0, 8.0, 0.0], 5.0).unwrap();
        let cfg = RunConfig::new(10.0, PtoLaw::Constant(0.0)).with_integrator(taylor());
        let five = vec![(&waves, cfg); 5];
        let mut obs = vec![(); 5];
        assert!(run_batch(&model, &five, &mut obs).is_err());
        let dop = cfg.with_integrator(Integrator::dop853(1e-9, 1e-9));
        assert!(run_batch(&model, &[(&waves, dop)], &mut [()]).is_err());
        let other = cfg.with_integrator(Integrator::Taylor(Taylor::new(1e-6, 1e-6)));
        let err = run_batch(&model, &[(&waves, cfg), (&waves, other)], &mut [(), ()]);
        assert!(matches!(err, Err(IntegrateError::InvalidArgument(m)) if m.contains("share")));
        // A model without series fails its case, not the batch.
        let linear = Equations::new(&Spec::default_spec(), "default", ModelKind::Linear).unwrap();
        let r = run_batch(&linear, &[(&waves, cfg)], &mut [()]).unwrap();
        assert!(
            matches!(&r[0], Err(IntegrateError::InvalidArgument(m)) if m.contains("no Taylor series"))
        );
    }
}
