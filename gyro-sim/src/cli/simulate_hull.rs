//! `gyro-sim simulate` on a hull with BEM data (`[platform.hull.hydro]`; docs/cli.md
//! §3.6): the Cummins equation of the free rotations, the radiation states in the ODE
//! state, the excitation of regular or JONSWAP waves in metres with a heading.
//!
//! The flags, outputs and order of work of a spec of several coordinates
//! ([`simulate_tree`](super::simulate_tree)), with the sea from `--waves` instead of
//! prescribed motion or `--wave-moment`, and CSV columns `eta` (the elevation at O', m)
//! and `m_exc_ROT_nm` (each free rotation's excitation moment) after the tree's.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::time::Instant;

use gyro_engine::hull::HullHydro;
use gyro_engine::hull::energy::{BalanceMeter, EnergyAccount, Losses};
use gyro_engine::hull::run::{HULL_STATES, HullRunConfig, run_hull};

/// The smaller state a hull run can take (2N + R ≤ 16: iswec-like's 8 + 8); runs that
/// need more take [`HULL_STATES`]. Each size is one monomorphisation.
pub(super) const SMALL_STATES: usize = 16;
use gyro_engine::hull::waves::WaveField;
use gyro_engine::integrate::{GridSampler, Outcome, Solver, Step};
use gyro_engine::model::{Dynamics, TreeVisitor};
use gyro_engine::output::{EnergySummary, ExcitationSummary, FinalState, ModeBound, Summary};
use gyro_engine::provenance::Provenance;
use gyro_engine::pto::{Control, PtoLaw, PtoMeter};
use gyro_engine::simulate::tree::TreeRunError;
use gyro_engine::simulate::{Integrator, PowerMeter, Sample};
use gyro_plot::plot::PlotLabels;
use model_spec::{Rotation, Spec};

use super::CliError;
use super::args::{ReadSpec, WaveArgs};
use super::outputs::{RunOutputs, Written};
use super::progress::RunProgress;
use super::simulate::{CheckedFlags, SimulateArgs, Simulated, integrator_text, run_failed, short};
use super::simulate_tree::{
    Coordinate, TreeSetup, coordinate_summaries, joint_meters, joint_pto, joint_ptos, require_full,
    run_lines, visit_model,
};

/// Whether a spec is a hull with BEM data.
pub fn is_hull(spec: &Spec) -> bool {
    spec.platform
        .hull
        .as_ref()
        .is_some_and(|h| h.hydro.is_some())
}

/// The wave flags on a spec without BEM data: exit 2 naming the flag.
pub fn refuse_wave_flags(waves: &WaveArgs, read: &ReadSpec) -> Result<(), CliError> {
    // --heading on a prescribed platform splits the wave slope (simulate.rs): the other
    // wave flags are the ones to name.
    let given = if read.spec.platform.free.is_empty() {
        waves.given_except("--heading")
    } else {
        waves.given()
    };
    match given {
        Some(flag) => Err(CliError::Usage(format!(
            "{flag}: expected a hull with BEM data ([platform.hull.hydro]), found {}, whose platform motion is {}",
            read.origin,
            if read.spec.platform.free.is_empty() {
                "prescribed (--roll-deg, --pitch-deg, --yaw-deg)"
            } else {
                "driven by --wave-moment"
            }
        ))),
        None => Ok(()),
    }
}

/// Loads a hull's BEM data for the spec read from `origin` (exit 2 on a data error).
pub fn load_hydro(read: &ReadSpec) -> Result<HullHydro, CliError> {
    HullHydro::load(&read.spec, Path::new(&read.origin)).map_err(|e| CliError::Usage(e.to_string()))
}

/// Prescribed amplitudes on a hull with BEM data: on a free rotation exit 2 naming the
/// rotation, on a held one naming the flag (its rotations that are not free stay 0).
fn refuse_prescribed(a: &SimulateArgs, read: &ReadSpec) -> Result<(), CliError> {
    let h = &a.excitation.harmonic;
    for (r, flag, amp) in [
        (Rotation::Roll, "--roll-deg", &h.roll_deg),
        (Rotation::Pitch, "--pitch-deg", &h.pitch_deg),
        (Rotation::Yaw, "--yaw-deg", &h.yaw_deg),
    ] {
        let id = flag.trim_start_matches("--").replace('-', "_");
        if !super::explicit(&id) || amp.value == 0.0 {
            continue;
        }
        let why = if read.spec.platform.free.contains(&r) {
            format!(
                "{} is free in this spec (the hull's own coordinate, driven by --waves)",
                r.name()
            )
        } else {
            format!(
                "{} is held at 0 on {}, a hull with BEM data",
                r.name(),
                read.origin
            )
        };
        return Err(CliError::Usage(format!(
            "{flag}: expected 0 or nothing: {why}, found {}",
            amp.value
        )));
    }
    Ok(())
}

/// Everything checked, ready to run.
struct HullPlan {
    spec_origin: String,
    source: gyro_engine::provenance::SpecSource,
    model: gyro_engine::equations::ModelKind,
    hydro: HullHydro,
    waves: WaveField,
    sea_summary: gyro_engine::output::WavesSummary,
    coordinates: Vec<Coordinate>,
    chosen: usize,
    y0: Vec<f64>,
    pto: Vec<PtoLaw>,
    /// Each PTO's torque law (as `pto`).
    control: Vec<Control>,
    locked: Vec<f64>,
    losses: Losses,
    integrator: Integrator,
    duration: f64,
    dt_out: f64,
    out: Option<PathBuf>,
    plot: Option<PathBuf>,
    quiet: bool,
}

/// Runs `simulate` on a hull with BEM data.
/// Runs `simulate` on a hull with BEM data (see
/// [`simulate::simulate`](super::simulate::simulate)); with `keep`, the samples stay in
/// memory too.
pub fn run(
    a: &SimulateArgs,
    c: CheckedFlags,
    read: ReadSpec,
    keep: bool,
) -> Result<Simulated, CliError> {
    let plan = plan(a, c, &read)?;
    let report = visit_model(a.spec.model, &read, Visit { plan: &plan, keep })??;
    let summary = summary(&plan, &report);
    Ok(Simulated::new(summary, report.written, keep, |s| {
        human(&plan, s)
    }))
}

fn plan(a: &SimulateArgs, c: CheckedFlags, read: &ReadSpec) -> Result<HullPlan, CliError> {
    let spec = &read.spec;
    require_full(a.spec.model, read)?;
    refuse_prescribed(a, read)?;
    if a.excitation.chirp.is_some() {
        return Err(CliError::Usage(format!(
            "--chirp: expected --waves regular or jonswap for {}, a hull with BEM data, found a chirp of prescribed motion",
            read.origin
        )));
    }
    if let Some(flag) = a.tree.wave_moment.first().map(|_| "--wave-moment") {
        return Err(CliError::Usage(format!(
            "{flag}: expected --waves for {}, a hull with BEM data (the wave moments come from its files), found --wave-moment",
            read.origin
        )));
    }
    let hydro = load_hydro(read)?;
    let band = {
        let w = &hydro.rotations[0].omega;
        (w[0], w[w.len() - 1])
    };
    let sea = a.waves.build(a.excitation.harmonic.period()?, band)?;
    let waves =
        WaveField::new(&sea.sea, &hydro).map_err(|e| CliError::Usage(format!("--heading: {e}")))?;
    // Many components: tabulated for cubic Hermite interpolation (docs/hydro.md §5).
    let waves = if sea.sea.components.len() > 1 {
        waves.tabulated(0.0, c.duration)
    } else {
        waves
    };
    let setup = TreeSetup::new(spec, &a.tree, [c.eps0, c.eps_dot0], false)?;
    let (pto, control) = joint_ptos(read, &c)?;
    let y0 = setup.q0.iter().chain(&setup.q_dot0).copied().collect();
    Ok(HullPlan {
        spec_origin: read.origin.clone(),
        source: read.source.clone(),
        model: a.spec.model,
        hydro,
        waves,
        sea_summary: sea.summary,
        coordinates: setup.coordinates,
        chosen: setup.chosen,
        y0,
        pto,
        control,
        locked: setup.locked,
        losses: Losses::of(spec),
        integrator: c.integrator,
        duration: c.duration,
        dt_out: c.dt_out,
        out: a.out.clone(),
        plot: a.plot.clone(),
        quiet: a.quiet,
    })
}

/// What a run produced.
struct HullReport {
    end_t: f64,
    end_y: Vec<f64>,
    stats: gyro_engine::integrate::Stats,
    meters: Vec<PowerMeter>,
    /// Each joint's PTO metrics (as `meters`).
    metrics: Vec<PtoMeter>,
    max_total_w: f64,
    flavour: &'static str,
    written: Written,
    energy: Option<EnergyAccount>,
    wall_time_s: f64,
}

struct Visit<'a> {
    plan: &'a HullPlan,
    keep: bool,
}

impl TreeVisitor for Visit<'_> {
    type Output = Result<HullReport, CliError>;

    fn visit<const N: usize, const S: usize, D: Dynamics<N> + Sync>(
        self,
        model: &D,
        _ptos: usize,
        _waves: usize,
        _locked: usize,
    ) -> Self::Output {
        if self.plan.coordinates.len() != N {
            return Err(CliError::Run(format!(
                "internal: the model of {} has {N} coordinates, the spec {}",
                self.plan.spec_origin,
                self.plan.coordinates.len()
            )));
        }
        if 2 * N + self.plan.hydro.states() <= SMALL_STATES {
            execute::<N, SMALL_STATES, D>(self.plan, model, self.keep)
        } else {
            execute::<N, HULL_STATES, D>(self.plan, model, self.keep)
        }
    }
}

/// The extra CSV columns: the other coordinates, each PTO's power, η, the excitation.
fn extra_columns(p: &HullPlan) -> Vec<String> {
    let mut cols = Vec::new();
    for (_, c) in p
        .coordinates
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != p.chosen)
    {
        cols.push(format!("q_{}", c.name));
        cols.push(format!("q_{}_dot", c.name));
    }
    for c in p.coordinates.iter().filter(|c| c.pto.is_some()) {
        cols.push(format!("power_{}_w", c.name));
    }
    cols.push("eta".into());
    for r in &p.hydro.rotations {
        cols.push(format!("m_exc_{}_nm", r.rotation.name()));
    }
    cols
}

fn row<const N: usize, const P: usize>(
    p: &HullPlan,
    t: f64,
    y: &[f64; P],
    extra: &mut Vec<f64>,
) -> Sample {
    let mut angle = [0.0; 3];
    for (i, c) in p.coordinates.iter().enumerate() {
        if let Some(r) = c.rotation {
            angle[r.index()] = y[i];
        }
    }
    extra.clear();
    for i in (0..N).filter(|&i| i != p.chosen) {
        extra.extend([y[i], y[N + i]]);
    }
    let total = push_powers::<N>(p, t, y, extra);
    let mut m = [0.0; 16];
    let nr = p.hydro.rotations.len();
    let eta = p.waves.at(t, &mut m[..nr]);
    extra.push(eta);
    extra.extend_from_slice(&m[..nr]);
    let k = p.chosen;
    Sample {
        t,
        eps: y[k],
        eps_dot: y[N + k],
        power_w: total,
        angle,
        c_pto: p.coordinates[k].pto.map_or(0.0, |j| p.pto[j].c_pto(t)),
    }
}

fn push_powers<const N: usize>(p: &HullPlan, t: f64, y: &[f64], extra: &mut Vec<f64>) -> f64 {
    let mut total = 0.0;
    for (i, c) in p.coordinates.iter().enumerate() {
        if let Some(k) = c.pto {
            let w = joint_pto(&p.pto, &p.control, k).power(t, y[i], y[N + i]);
            total += w;
            extra.push(w);
        }
    }
    total
}

fn execute<const N: usize, const P: usize, D: Dynamics<N> + ?Sized>(
    p: &HullPlan,
    model: &D,
    keep: bool,
) -> Result<HullReport, CliError> {
    let started = Instant::now();
    let cfg = HullRunConfig {
        t0: 0.0,
        t_end: p.duration,
        y0: p.y0.clone(),
        pto: p.pto.clone(),
        control: p.control.clone(),
        locked: p.locked.clone(),
        integrator: p.integrator,
    };
    let mut outputs = RunOutputs::open(
        p.out.as_deref(),
        p.plot.as_deref(),
        &extra_columns(p),
        (cfg.t0, cfg.t_end),
        keep.then_some(p.dt_out),
    )?;
    let (mut meters, mut metrics) = joint_meters::<N>(&p.coordinates, &p.pto, &p.control);
    let mut progress = RunProgress::new(p.quiet, cfg.t0, cfg.t_end);
    let mut scratch = Vec::new();
    let mut max_total_w = push_powers::<N>(p, 0.0, &cfg.y0, &mut scratch);
    let mut each_step = |step: &Step<'_, P>| {
        progress.tick(step.t_new);
        scratch.clear();
        max_total_w = max_total_w.max(push_powers::<N>(p, step.t_new, &step.y_new, &mut scratch));
        ControlFlow::Continue(())
    };
    let mut extra = Vec::new();
    let mut grid = outputs.wants_samples().then(|| {
        GridSampler::new(p.dt_out, |t, y: [f64; P]| {
            let s = row::<N, P>(p, t, &y, &mut extra);
            outputs.push(&s, &extra)
        })
    });
    let mut energy =
        BalanceMeter::<D, N, P>::new(model, &p.hydro, &p.waves, &cfg, p.losses.clone());
    let result = run_hull::<D, _, N, P>(
        model,
        &p.hydro,
        &p.waves,
        &cfg,
        &mut (
            &mut (&mut meters, &mut metrics),
            &mut each_step,
            &mut grid,
            &mut energy,
        ),
    );
    progress.finish();
    let end = result.map_err(|e| match e {
        TreeRunError::Loads(msg) => CliError::Usage(format!("{}: {msg}", p.spec_origin)),
        TreeRunError::Integrate(e) => run_failed(e),
    })?;
    let total_mean: f64 = meters.iter().map(PowerMeter::mean_w).sum();
    let written = outputs
        .close(|| labels(p, model.flavour_name(), total_mean, max_total_w))?
        .into();
    let end: Outcome<P> = end;
    Ok(HullReport {
        end_t: end.t,
        end_y: end.y.to_vec(),
        stats: end.stats,
        meters,
        metrics,
        max_total_w,
        flavour: model.flavour_name(),
        written,
        energy: energy.account(),
        wall_time_s: started.elapsed().as_secs_f64(),
    })
}

pub(super) fn sea_text(s: &gyro_engine::output::WavesSummary) -> String {
    match s.kind {
        "regular" => format!(
            "regular waves H = {} m, T = {} s, heading {}°",
            short(s.height_m),
            short(s.period_s),
            short(s.heading_deg)
        ),
        _ => format!(
            "JONSWAP H_s = {} m, T_p = {} s, γ = {}, heading {}°, {}, seed {}, {} components",
            short(s.height_m),
            short(s.period_s),
            short(s.gamma.unwrap_or(0.0)),
            short(s.heading_deg),
            s.spreading.map_or("long-crested".to_owned(), |x| format!(
                "cos-2s spreading s = {}",
                short(x)
            )),
            s.seed.unwrap_or(0),
            s.components.unwrap_or(0)
        ),
    }
}

fn labels(p: &HullPlan, flavour: &str, mean_w: f64, max_w: f64) -> PlotLabels {
    PlotLabels {
        title: format!(
            "gyro-sim: {} (hull with BEM data, {} coordinates, {flavour}), {}; shown: {}",
            p.spec_origin,
            p.coordinates.len(),
            integrator_text(&p.integrator),
            p.coordinates[p.chosen].name
        ),
        subtitle: format!(
            "{}  ·  total mean power {} W, max {} W",
            sea_text(&p.sea_summary),
            short(mean_w),
            short(max_w)
        ),
        mean_power_w: Some(mean_w),
    }
}

fn summary(p: &HullPlan, r: &HullReport) -> Summary {
    let n = p.coordinates.len();
    let k = p.chosen;
    let ends = (&r.end_y[..n], &r.end_y[n..]);
    let coordinates = coordinate_summaries(
        &p.coordinates,
        &p.pto,
        (&r.meters, &r.metrics),
        ends,
        p.duration,
    );
    let chosen_law = p.coordinates[k].pto.map(|j| p.pto[j]);
    Summary {
        model: p.model.name(),
        flavour: r.flavour,
        spec: p.spec_origin.clone(),
        integrator: p.integrator.name(),
        excitation: ExcitationSummary {
            kind: p.sea_summary.kind,
            amplitude_deg: [0.0; 3],
            period_s: Some(p.sea_summary.period_s),
            direction: None,
            period_range_s: None,
            sweep: None,
            waves: Some(p.sea_summary.clone()),
        },
        c_pto: chosen_law.map_or([0.0; 2], |l| [l.c_pto(0.0), l.c_pto(p.duration)]),
        duration_s: p.duration,
        dt_out_s: p.dt_out,
        mean_power_w: r.meters.iter().map(PowerMeter::mean_w).sum(),
        max_power_w: r.max_total_w,
        energy_j: r.meters.iter().map(PowerMeter::energy_j).sum(),
        final_state: FinalState {
            t: r.end_t,
            eps: r.end_y[k],
            eps_dot: r.end_y[n + k],
        },
        steps_accepted: r.stats.accepted,
        steps_rejected: r.stats.rejected,
        rhs_evaluations: r.stats.rhs_evals,
        wall_time_s: r.wall_time_s,
        rows_written: r.written.rows,
        out: p.out.as_ref().map(|x| x.display().to_string()),
        plot: p.plot.as_ref().map(|x| x.display().to_string()),
        provenance: Provenance::of_this_process(p.source.clone(), p.model.name(), r.flavour),
        coordinates: Some(coordinates),
        max_reaction_nm: None,
        energy: r.energy.as_ref().map(|a| {
            let names: Vec<String> = p
                .coordinates
                .iter()
                .filter(|c| c.pto.is_some())
                .map(|c| c.name.clone())
                .collect();
            EnergySummary::new(a, &names)
        }),
        pto_metrics: p.coordinates[k].pto.map(|j| r.metrics[j].metrics()),
        mode_bounds: Some(mode_bounds(
            p,
            r.meters.iter().map(PowerMeter::mean_w).sum(),
        )),
    }
}

/// Each free rotation's single-mode bound over the run's waves, and the share of it the
/// PTOs' total mean power `absorbed_w` is.
fn mode_bounds(p: &HullPlan, absorbed_w: f64) -> Vec<ModeBound> {
    let bounds = p.waves.single_mode_bounds(&p.hydro);
    p.hydro
        .rotations
        .iter()
        .zip(bounds)
        .map(|(r, bound_w)| ModeBound {
            rotation: r.rotation.name(),
            bound_w,
            fraction: bound_w.filter(|&b| b > 0.0).map(|b| absorbed_w / b),
        })
        .collect()
}

fn human(p: &HullPlan, s: &Summary) -> String {
    let fits: Vec<String> = p
        .hydro
        .rotations
        .iter()
        .map(|r| {
            format!(
                "{} order {} (R² {:.4}, {:.4})",
                r.rotation.name(),
                r.fit.order(),
                r.fit.r2_damping,
                r.fit.r2_added_mass
            )
        })
        .collect();
    let mut lines = vec![
        format!(
            "gyro-sim simulate: hull with BEM data, {} coordinates, {} model ({}), {}",
            p.coordinates.len(),
            s.model,
            s.flavour,
            integrator_text(&p.integrator)
        ),
        format!("  spec        {}", s.spec),
        format!("  waves       {}", sea_text(&p.sea_summary)),
        format!(
            "  radiation   {} ({} states)",
            fits.join(", "),
            p.hydro.states()
        ),
    ];
    lines.extend(run_lines(s));
    if let Some(e) = &s.energy {
        lines.push(energy_line(e));
    }
    lines.extend(s.mode_bounds.iter().flatten().filter_map(bound_line));
    lines.join("\n")
}

/// One rotation's single-mode bound and the share of it absorbed, in one line (none for a
/// rotation the waves do not excite).
fn bound_line(b: &ModeBound) -> Option<String> {
    let (bound, fraction) = (b.bound_w?, b.fraction?);
    Some(format!(
        "  bound       {} |X a|²/(8B) {} kW: the PTOs took {:.1} %",
        b.rotation,
        short(bound / 1e3),
        100.0 * fraction
    ))
}

/// The balance in one line, MJ: excitation = radiated + hull + PTO + friction + Δh +
/// residual, and the spin motors' work.
fn energy_line(e: &EnergySummary) -> String {
    let mj = |x: f64| short(x / 1e6);
    format!(
        "  energy      excitation {} MJ = radiated {} + hull damping {} + PTO {} + friction {} + Δh {} + residual {} MJ ({:.1e} of the excitation); spin motors {} MJ",
        mj(e.excitation_j),
        mj(e.radiated_j),
        mj(e.hull_damping_j),
        mj(e.pto_j),
        mj(e.friction_j),
        mj(e.jacobi_change_j),
        mj(e.residual_j),
        e.relative_residual,
        mj(e.spin_motor_j)
    )
}
