//! Runs of a switching PTO law (latching, declutching: docs/pto.md §1.3): a chain of
//! integrations, one per mode, joined at events located on the dense output.
//!
//! The switching function is the precession rate, `g = ε̇`. In the free mode (unlatched,
//! engaged) each accepted step is checked for a sign change of g; where one is, its
//! instant t* is the root of the step's dense polynomial (Brent's method to machine
//! precision), the step is not shown to the observers, and the integration is redone from
//! the step's start to t* exactly, so that the observers see steps that end on the event.
//! There the mode changes and the integrator restarts (DOP853 with the step size it
//! proposed). The held mode (latched, declutched) ends at the time event `t* + T`, reached
//! as the end of that segment's integration. No step straddles a switch, so every step's
//! right-hand side is smooth and the integrator keeps its order.
//!
//! Observers learn of each mode through [`FollowsPto`] (their power and torque are the
//! mode's: zero while declutched).

use std::cell::Cell;
use std::ops::ControlFlow;

use crate::analysis::extremes::brent;
use crate::excitation::Excitation;
use crate::integrate::{IntegrateError, NoObserver, Observer, Outcome, Solver, State, Stats, Step};
use crate::model::EquationOfMotion;
use crate::pto::{Control, Pto, PtoMeter};

use super::{Integrator, PowerMeter, Rhs, RunConfig};

/// An observer whose view of the PTO follows the mode of a switching law: told the
/// PTO of each segment of a [`run_switched`] before its steps.
pub trait FollowsPto {
    /// The PTO (its law in the mode now in force) of the steps that follow.
    fn set_pto(&mut self, _pto: Pto) {}
}

impl FollowsPto for PowerMeter {
    fn set_pto(&mut self, pto: Pto) {
        self.pto = pto;
    }
}

impl FollowsPto for PtoMeter {
    fn set_pto(&mut self, pto: Pto) {
        self.pto = pto;
    }
}

impl FollowsPto for () {}
impl FollowsPto for NoObserver {}
impl<K> FollowsPto for crate::integrate::GridSampler<K> {}

impl<O: FollowsPto> FollowsPto for Option<O> {
    fn set_pto(&mut self, pto: Pto) {
        if let Some(o) = self {
            o.set_pto(pto);
        }
    }
}

impl<O: FollowsPto> FollowsPto for Vec<O> {
    fn set_pto(&mut self, pto: Pto) {
        for o in self {
            o.set_pto(pto);
        }
    }
}

macro_rules! tuple_follows {
    ($($name:ident),+) => {
        impl<$($name: FollowsPto),+> FollowsPto for ($(&mut $name,)+) {
            fn set_pto(&mut self, pto: Pto) {
                #[allow(non_snake_case)]
                let ($($name,)+) = self;
                $($name.set_pto(pto);)+
            }
        }
    };
}

tuple_follows!(A, B);
tuple_follows!(A, B, C);
tuple_follows!(A, B, C, D);

/// An observer that does not depend on the PTO (a progress bar, a step counter): it
/// follows nothing.
pub struct Ignoring<O>(pub O);

impl<const N: usize, O: Observer<N>> Observer<N> for Ignoring<O> {
    fn begin(&mut self, t0: f64, y0: &[f64; N], t_end: f64) {
        self.0.begin(t0, y0, t_end);
    }
    fn observe(&mut self, step: &Step<'_, N>) -> ControlFlow<()> {
        self.0.observe(step)
    }
}

impl<O> FollowsPto for Ignoring<O> {}

/// A cell holding the PTO of the current mode, for closures (a grid sampler's sink) that
/// compute a sample's power: an observer that looks at no step.
pub struct PtoCell<'a>(pub &'a Cell<Pto>);

impl<const N: usize> Observer<N> for PtoCell<'_> {
    fn observe(&mut self, _: &Step<'_, N>) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
}

impl FollowsPto for PtoCell<'_> {
    fn set_pto(&mut self, pto: Pto) {
        self.0.set(pto);
    }
}

/// What happened at a switch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SwitchKind {
    /// ε̇ reached zero and the brake caught the gyro (latching).
    Latch,
    /// The hold time passed and the brake let go.
    Release,
    /// ε̇ reached zero and the PTO was disengaged (declutching).
    Declutch,
    /// The declutch time passed and the PTO engaged again.
    Engage,
}

/// One switch of a switching law: when, and what.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Switch {
    /// The switching instant, s (an event's root on the dense output, or a hold's end).
    pub t: f64,
    /// What switched.
    pub kind: SwitchKind,
}

/// One window of the MPPT law: its c_PTO and the mean power it measured.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct MpptWindow {
    /// The window's start, s.
    pub t: f64,
    /// Its c_PTO, N m s/rad.
    pub c_pto: f64,
    /// Its mean absorbed power, W.
    pub mean_power_w: f64,
}

/// Where a switched run ended, and its switches.
#[derive(Clone, Debug, PartialEq)]
pub struct SwitchedOutcome {
    /// The end of the run, its steps and evaluations summed over the segments.
    pub outcome: Outcome,
    /// Every switch, in time order.
    pub switches: Vec<Switch>,
    /// The MPPT law's windows, in time order (empty for the other laws).
    pub windows: Vec<MpptWindow>,
}

/// The mode law of `control` with its mode set: free (false) or held (true).
fn in_mode(control: Control, held: bool) -> Control {
    match control {
        Control::Latching { hold, .. } => Control::Latching {
            hold,
            latched: held,
        },
        Control::Declutching { duration, .. } => Control::Declutching {
            duration,
            declutched: held,
        },
        c => c,
    }
}

/// The hold time of a switching law, s.
fn hold_time(control: Control) -> f64 {
    match control {
        Control::Latching { hold, .. } => hold,
        Control::Declutching { duration, .. } => duration,
        _ => f64::INFINITY,
    }
}

/// Integrates one run of a switching law (or of any law: a law that does not switch is
/// one segment, as [`super::run`]): `model` driven by `excitation` and `cfg.pto` from
/// `(cfg.t0, cfg.y0)` to `cfg.t_end`, the run starting in the free mode (unlatched,
/// engaged). `observer` sees every step once, in order, each within one mode, is told
/// the mode before its steps, and sees `begin` once and `last` on the run's last step
/// only.
///
/// # Errors
/// The integrator's, as [`super::run`] (the step budget of DOP853 counts per segment).
pub fn run_switched<M, E, O>(
    model: &M,
    excitation: &E,
    cfg: &RunConfig,
    observer: &mut O,
) -> Result<SwitchedOutcome, IntegrateError>
where
    M: EquationOfMotion + ?Sized,
    E: Excitation + ?Sized,
    O: Observer + FollowsPto,
{
    let mut chain = Chain {
        t: cfg.t0,
        y: cfg.y0,
        t_end: cfg.t_end,
        integrator: cfg.integrator,
        stats: Stats::default(),
        h_next: 0.0,
        switches: Vec::new(),
    };
    let control = cfg.pto.control;
    observer.begin(cfg.t0, &cfg.y0, cfg.t_end);
    if let Control::Mppt {
        window,
        step,
        shrink,
    } = control
    {
        return chain.mppt(model, excitation, cfg, window, (step, shrink), observer);
    }
    let mut held = false;
    let mut stopped = false;
    while chain.t < chain.t_end && !stopped {
        let pto = Pto::new(cfg.pto.damping, in_mode(control, held));
        observer.set_pto(pto);
        let mut rhs = Rhs {
            model,
            excitation,
            pto,
        };
        if held {
            let until = (chain.t + hold_time(control)).min(chain.t_end);
            stopped = chain.segment(&mut rhs, until, observer)?;
            if chain.t < chain.t_end && !stopped {
                let kind = match control {
                    Control::Latching { .. } => SwitchKind::Release,
                    _ => SwitchKind::Engage,
                };
                chain.switches.push(Switch { t: chain.t, kind });
            }
            held = false;
        } else {
            stopped = chain.free_segment(&mut rhs, control.is_switching(), observer)?;
            if chain.t < chain.t_end && !stopped {
                let kind = match control {
                    Control::Latching { .. } => {
                        // The brake catches the gyro at rest.
                        chain.y[1] = 0.0;
                        SwitchKind::Latch
                    }
                    _ => SwitchKind::Declutch,
                };
                chain.switches.push(Switch { t: chain.t, kind });
                held = true;
            }
        }
    }
    Ok(SwitchedOutcome {
        outcome: Outcome {
            t: chain.t,
            y: chain.y,
            stopped_early: stopped,
            h_next: chain.h_next,
            stats: chain.stats,
        },
        switches: chain.switches,
        windows: Vec::new(),
    })
}

/// The state of a chain of integrations.
struct Chain {
    t: f64,
    y: State,
    t_end: f64,
    integrator: Integrator,
    stats: Stats,
    h_next: f64,
    switches: Vec<Switch>,
}

impl Chain {
    /// The MPPT law's run: windows of `window` s at constant c_PTO, each followed by the
    /// perturb-and-observe update `c ← max(0, c + d Δc)`, the direction d (+1 at the
    /// start) reversed whenever a window's mean power falls below the previous one's, and
    /// Δc multiplied by `shrink` F at each reversal (`(step, shrink)`).
    fn mppt<M, E, O>(
        mut self,
        model: &M,
        excitation: &E,
        cfg: &RunConfig,
        window: f64,
        (mut step, shrink): (f64, f64),
        observer: &mut O,
    ) -> Result<SwitchedOutcome, IntegrateError>
    where
        M: EquationOfMotion + ?Sized,
        E: Excitation + ?Sized,
        O: Observer + FollowsPto,
    {
        let mut c = cfg.pto.c_pto(cfg.t0);
        let mut direction = 1.0;
        let mut previous: Option<f64> = None;
        let mut windows = Vec::new();
        let mut stopped = false;
        while self.t < self.t_end && !stopped {
            let damping = crate::pto::PtoLaw::Constant(c);
            observer.set_pto(Pto::new(damping, cfg.pto.control));
            // The equations take the window's c_PTO straight (the damper, bit for bit).
            let mut rhs = Rhs {
                model,
                excitation,
                pto: Pto::from(damping),
            };
            let mut meter = PowerMeter::new(damping);
            let t_start = self.t;
            let until = (self.t + window).min(self.t_end);
            stopped = self.segment(&mut rhs, until, &mut (&mut *observer, &mut meter))?;
            let p = meter.mean_w();
            windows.push(MpptWindow {
                t: t_start,
                c_pto: c,
                mean_power_w: p,
            });
            if previous.is_some_and(|q| p < q) {
                direction = -direction;
                step *= shrink;
            }
            previous = Some(p);
            if self.t < self.t_end {
                c = (c + direction * step).max(0.0);
            }
        }
        Ok(SwitchedOutcome {
            outcome: Outcome {
                t: self.t,
                y: self.y,
                stopped_early: stopped,
                h_next: self.h_next,
                stats: self.stats,
            },
            switches: Vec::new(),
            windows,
        })
    }

    /// The integrator for the next segment: DOP853 starts with the step size it last
    /// proposed.
    fn solver(&self) -> Integrator {
        match self.integrator {
            Integrator::Dop853(mut o) if self.h_next > 0.0 => {
                o.h0 = Some(self.h_next);
                Integrator::Dop853(o)
            }
            i => i,
        }
    }

    fn add(&mut self, out: &Outcome) {
        self.stats.accepted += out.stats.accepted;
        self.stats.rejected += out.stats.rejected;
        self.stats.rhs_evals += out.stats.rhs_evals;
        if out.h_next > 0.0 {
            self.h_next = out.h_next;
        }
    }

    /// Integrates to `until` with no event, showing every step; whether an observer
    /// stopped the run.
    fn segment<S, O>(
        &mut self,
        rhs: &mut S,
        until: f64,
        observer: &mut O,
    ) -> Result<bool, IntegrateError>
    where
        S: crate::integrate::System,
        O: Observer,
    {
        let last = until >= self.t_end;
        let mut forward = Forward {
            inner: observer,
            run_ends_here: last,
        };
        let out = self
            .solver()
            .integrate(rhs, self.t, self.y, until, &mut forward)?;
        self.add(&out);
        self.t = out.t;
        self.y = out.y;
        Ok(out.stopped_early)
    }

    /// Integrates the free mode until the first zero of ε̇ (when `detect`) or the run's
    /// end; ends on the event's instant, having shown the observers only the steps before
    /// it and the steps that redo the last one up to it. Whether an observer stopped it.
    fn free_segment<S, O>(
        &mut self,
        rhs: &mut S,
        detect: bool,
        observer: &mut O,
    ) -> Result<bool, IntegrateError>
    where
        S: crate::integrate::System,
        O: Observer,
    {
        if !detect {
            return self.segment(rhs, self.t_end, observer);
        }
        let mut detector = Detector {
            inner: observer,
            event: None,
            stopped: false,
        };
        let out = self
            .solver()
            .integrate(rhs, self.t, self.y, self.t_end, &mut detector)?;
        self.add(&out);
        let (event, stopped) = (detector.event, detector.stopped);
        match event {
            None => {
                self.t = out.t;
                self.y = out.y;
                Ok(out.stopped_early || stopped)
            }
            Some(ev) => {
                // Redo the step that held the event, from its start to the event.
                self.t = ev.t_old;
                self.y = ev.y_old;
                self.h_next = ev.t - ev.t_old;
                let stopped = self.segment(rhs, ev.t, observer)?;
                self.t = ev.t;
                Ok(stopped)
            }
        }
    }
}

/// Shows each step to `inner` as an inner step of the whole run (its `last` only when
/// the segment ends the run), and no `begin`: the chain calls that once.
struct Forward<'o, O> {
    inner: &'o mut O,
    run_ends_here: bool,
}

impl<O: Observer> Observer for Forward<'_, O> {
    fn observe(&mut self, step: &Step<'_>) -> ControlFlow<()> {
        if step.last && self.run_ends_here {
            self.inner.observe(step)
        } else {
            step.as_inner(|s| self.inner.observe(s))
        }
    }
}

/// The first zero of ε̇ in a step: where it is, and the step's start.
#[derive(Clone, Copy, Debug)]
struct Event {
    t: f64,
    t_old: f64,
    y_old: State,
}

/// Looks for the first zero of ε̇ in each step; shows the steps before it to `inner` and
/// stops the integration at the step that holds it.
struct Detector<'o, O> {
    inner: &'o mut O,
    event: Option<Event>,
    stopped: bool,
}

impl<O: Observer> Observer for Detector<'_, O> {
    fn observe(&mut self, step: &Step<'_>) -> ControlFlow<()> {
        if let Some(t) = rate_zero(step) {
            self.event = Some(Event {
                t,
                t_old: step.t_old,
                y_old: step.y_old,
            });
            return ControlFlow::Break(());
        }
        // The detector integrates to the run's end: its last step is the run's.
        let flow = if step.last {
            self.inner.observe(step)
        } else {
            step.as_inner(|s| self.inner.observe(s))
        };
        if flow.is_break() {
            self.stopped = true;
        }
        flow
    }
}

/// The instant in `(t_old, t_new]` where the dense output's ε̇ changes sign, if it does
/// between the step's ends (a step that starts at ε̇ = 0, as one after a release, takes
/// the sign ε̇ leaves zero with). Two zeros inside one step are not seen (the integrator's
/// steps are a small part of a precession cycle).
pub(crate) fn rate_zero(step: &Step<'_>) -> Option<f64> {
    let g = |t: f64| step.dense(t)[1];
    let (t0, t1) = (step.t_old, step.t_new);
    let g1 = step.y_new[1];
    let (mut a, mut ga) = (t0, step.y_old[1]);
    if ga == 0.0 {
        // Leaving rest: bracket from a point inside the step where ε̇ has its sign.
        let leaving = step.f_old[1];
        if leaving == 0.0 {
            return None;
        }
        let mut found = false;
        for k in 1..=40 {
            let t = t0 + (t1 - t0) * 0.5f64.powi(k);
            let gt = g(t);
            if gt != 0.0 && (gt > 0.0) == (leaving > 0.0) {
                (a, ga) = (t, gt);
                found = true;
                break;
            }
        }
        if !found {
            return None;
        }
    }
    if g1 == 0.0 {
        return Some(t1);
    }
    if (ga > 0.0) == (g1 > 0.0) {
        return None;
    }
    Some(brent(g, a, t1, ga, g1))
}

#[cfg(test)]
mod tests;
