//! `gyro-sim simulate` on a spec of several generalized coordinates (docs/cli.md §3.5):
//! a tree of joints, free platform rotations, or both.
//!
//! The same flags, outputs and order of work as a one-coordinate run
//! ([`simulate`](super::simulate)); in addition `--coordinate` picks the coordinate the
//! contract's columns describe, `--q0` sets the other initial conditions and the locked
//! joints' angles, `--wave-moment` drives the free rotations. The CSV gets the other
//! coordinates and each PTO's power as extra columns; the JSON summary a `coordinates`
//! list and the largest reaction moment on the platform.

use std::ops::ControlFlow;
use std::path::PathBuf;
use std::time::Instant;

use gyro_engine::equations::ModelKind;
use gyro_engine::excitation::Excitation;
use gyro_engine::integrate::{GridSampler, Outcome, Solver, Step};
use gyro_engine::model::{Dynamics, TreeVisitor};
use gyro_engine::output::{CoordinateSummary, ExcitationSummary, FinalState, PtoSummary, Summary};
use gyro_engine::pto::law::runs_on_joints;
use gyro_engine::pto::{Control, Pto, PtoLaw};
use gyro_engine::simulate::tree::{
    TreeRunConfig, TreeRunError, WaveMoments, reaction_at, run_tree,
};
use gyro_engine::simulate::{Integrator, PowerMeter, Sample};
use gyro_plot::plot::PlotLabels;
use model_spec::{CoordinateKind, Rotation, Spec};

use super::CliError;
use super::args::{Named, PlatformMotionChoice, ReadSpec, TreeArgs, finite};
use super::outputs::{RunOutputs, Written};
use super::progress::RunProgress;
use super::pto_law::ControlChoice;
use super::simulate::{
    CheckedFlags, SimulateArgs, Simulated, excitation_text, integrator_text, run_failed, run_line,
    short,
};

/// The flags only a spec of several coordinates has: refused on a one-gimbal spec.
pub fn refuse_tree_flags(a: &SimulateArgs, read: &ReadSpec) -> Result<(), CliError> {
    refuse_on_one_gimbal(&a.tree, read)
}

/// The tree flags on a one-gimbal spec: exit 2 naming the first.
pub fn refuse_on_one_gimbal(tree: &TreeArgs, read: &ReadSpec) -> Result<(), CliError> {
    match tree.given() {
        Some(flag) => Err(CliError::Usage(format!(
            "{flag}: expected a spec of several coordinates, found {}, a single gimbal on a \
             prescribed platform (its coordinate is ε)",
            read.origin
        ))),
        None => Ok(()),
    }
}

/// One coordinate of the run.
pub struct Coordinate {
    pub name: String,
    /// The platform rotation it is, if a free one.
    pub rotation: Option<Rotation>,
    /// Its PTO's index in the loads, if a joint.
    pub pto: Option<usize>,
}

/// Everything checked, ready to run.
struct TreePlan {
    model: ModelKind,
    spec_origin: String,
    source: gyro_engine::provenance::SpecSource,
    coordinates: Vec<Coordinate>,
    /// The coordinate of the contract's columns.
    chosen: usize,
    q0: Vec<f64>,
    q_dot0: Vec<f64>,
    pto: Vec<PtoLaw>,
    /// Each PTO's torque law (as `pto`).
    control: Vec<Control>,
    wave: WaveMoments,
    locked: Vec<f64>,
    waves: PlatformMotionChoice,
    excitation: ExcitationSummary,
    integrator: Integrator,
    duration: f64,
    dt_out: f64,
    out: Option<PathBuf>,
    plot: Option<PathBuf>,
    quiet: bool,
}

/// Runs `simulate` on a spec of several coordinates (see
/// [`simulate::simulate`](super::simulate::simulate)).
pub fn run(
    a: &SimulateArgs,
    c: CheckedFlags,
    read: ReadSpec,
    keep: bool,
) -> Result<Simulated, CliError> {
    let plan = plan(a, c, &read)?;
    let visitor = Visit { plan: &plan, keep };
    let report = visit_model(a.spec.model, &read, visitor)??;
    let summary = summary(&plan, &report);
    Ok(Simulated::new(summary, report.written, keep, |s| {
        human(&plan, s)
    }))
}

/// What a spec of several coordinates needs besides its equations: the coordinates,
/// the chosen one, the initial state, the locked joints' angles and the wave moments'
/// amplitudes, from the tree flags.
pub struct TreeSetup {
    /// The coordinates, in state order.
    pub coordinates: Vec<Coordinate>,
    /// The one the one-coordinate outputs describe.
    pub chosen: usize,
    /// Initial angles, rad.
    pub q0: Vec<f64>,
    /// Initial rates, rad/s.
    pub q_dot0: Vec<f64>,
    /// The locked joints' angles (parents first), rad.
    pub locked: Vec<f64>,
    /// The wave moments' amplitudes on the free rotations, N m.
    pub wave_amplitude: Vec<f64>,
}

impl TreeSetup {
    /// Checks the tree flags against `spec`: `chosen_state` is the chosen coordinate's
    /// `[q, q̇]` from --eps0/--eps-dot0; wave moments need a `harmonic` excitation.
    pub fn new(
        spec: &Spec,
        tree: &TreeArgs,
        chosen_state: [f64; 2],
        harmonic: bool,
    ) -> Result<TreeSetup, CliError> {
        let coordinates = coordinates_of(spec);
        let chosen = chosen_coordinate(tree.coordinate.as_deref(), &coordinates)?;
        let n = coordinates.len();
        let (mut q0, mut q_dot0) = (vec![0.0; n], vec![0.0; n]);
        [q0[chosen], q_dot0[chosen]] = chosen_state;
        let locked_joints = locked_joints(spec);
        let mut locked = vec![0.0; locked_joints.len()];
        initial_values(
            spec,
            &tree.q0,
            &coordinates,
            chosen,
            &locked_joints,
            (&mut q0, &mut q_dot0, &mut locked),
        )?;
        let free = free_rotations(spec);
        let wave_amplitude = wave_amplitudes(&tree.wave_moment, &free, harmonic)?;
        Ok(TreeSetup {
            coordinates,
            chosen,
            q0,
            q_dot0,
            locked,
            wave_amplitude,
        })
    }
}

/// The spec's free platform rotations.
pub fn free_rotations(spec: &Spec) -> Vec<Rotation> {
    spec.platform.free.clone()
}

/// Trees have the full model, generated or hand-written (the reduced models are one
/// gimbal's).
pub fn require_full(model: ModelKind, read: &ReadSpec) -> Result<(), CliError> {
    if matches!(model, ModelKind::Full | ModelKind::Handwritten) {
        return Ok(());
    }
    Err(CliError::Usage(format!(
        "--model: expected full or handwritten for a spec of several coordinates ({}: \
         the reduced models are one gimbal's), found {}",
        read.origin,
        model.name()
    )))
}

/// Shows `v` the model of kind `kind` (full or handwritten) of a tree spec.
pub fn visit_model<V: TreeVisitor>(
    kind: ModelKind,
    read: &ReadSpec,
    v: V,
) -> Result<V::Output, CliError> {
    if kind == ModelKind::Handwritten {
        return gyro_engine::handwritten::visit_tree(&read.spec, v)
            .map_err(|(_, e)| CliError::Usage(format!("{}: {e}", read.origin)));
    }
    gyro_engine::generated::visit_tree(&read.spec, v).map_err(|_| {
        CliError::Usage(format!(
            "{}: no equations were generated for this structure: run `cargo xtask gen --spec {}` \
             and rebuild, or use --model handwritten",
            read.origin, read.origin
        ))
    })
}

fn plan(a: &SimulateArgs, c: CheckedFlags, read: &ReadSpec) -> Result<TreePlan, CliError> {
    let spec = &read.spec;
    require_full(a.spec.model, read)?;
    let (waves, excitation) = match super::simulate::prescribed_heading(a)? {
        Some(beta) if spec.platform.free.is_empty() => {
            a.excitation.build_with_heading(c.duration, beta)?
        }
        _ => a
            .excitation
            .build_with_free(c.duration, &free_rotations(spec))?,
    };
    let harmonic = matches!(waves, PlatformMotionChoice::Harmonic(_));
    let setup = TreeSetup::new(spec, &a.tree, [c.eps0, c.eps_dot0], harmonic)?;
    let (pto, control) = joint_ptos(read, &c)?;
    let period = match &waves {
        PlatformMotionChoice::Harmonic(h) => h.period(),
        PlatformMotionChoice::Chirp(c) => c.period_range().0,
    };
    let TreeSetup {
        coordinates,
        chosen,
        q0,
        q_dot0,
        locked,
        wave_amplitude,
    } = setup;
    Ok(TreePlan {
        model: a.spec.model,
        spec_origin: read.origin.clone(),
        source: read.source.clone(),
        coordinates,
        chosen,
        q0,
        q_dot0,
        pto,
        control,
        wave: WaveMoments {
            amplitude: wave_amplitude,
            period,
        },
        locked,
        waves,
        excitation,
        integrator: c.integrator,
        duration: c.duration,
        dt_out: c.dt_out,
        out: a.out.clone(),
        plot: a.plot.clone(),
        quiet: a.quiet,
    })
}

/// Each joint's PTO, in coordinate order: its damping (`--c-pto`, else the spec's) and
/// its torque law (`--pto-law` for every joint, else each joint's own); a switching law,
/// which only one-coordinate runs take, is a usage error naming the flag or the joint.
pub(super) fn joint_ptos(
    read: &ReadSpec,
    c: &CheckedFlags,
) -> Result<(Vec<PtoLaw>, Vec<Control>), CliError> {
    let spec = &read.spec;
    let joints = joints_with_pto(spec);
    let controls = joints
        .iter()
        .map(|&j| {
            let control = c
                .control
                .or(Control::from_spec(spec.joint[j].control.as_ref()));
            joint_law(control, read, c.control, j)
        })
        .collect::<Result<_, _>>()?;
    let laws = joints
        .iter()
        .map(|&j| c.pto.law(&spec.joint[j], c.duration))
        .collect();
    Ok((laws, controls))
}

/// The joints with a PTO, in coordinate order (the index of each in `spec.joint`).
pub(super) fn joints_with_pto(spec: &Spec) -> Vec<usize> {
    spec.coordinates()
        .iter()
        .filter_map(|k| match k.kind {
            CoordinateKind::Joint(j) => Some(j),
            CoordinateKind::Rotation(_) => None,
        })
        .collect()
}

/// `control` if the joints of a spec of several coordinates take it, else the usage
/// error naming where it came from: `--pto-law` when `choice` is the flags', joint `j`'s
/// `[joint.pto]` otherwise.
pub(super) fn joint_law(
    control: Control,
    read: &ReadSpec,
    choice: ControlChoice,
    j: usize,
) -> Result<Control, CliError> {
    if runs_on_joints(&control) {
        return Ok(control);
    }
    let whose = match choice {
        ControlChoice::Given(_) => "--pto-law".to_owned(),
        ControlChoice::FromSpec => format!("{}: joint[{j}].pto", read.origin),
    };
    Err(CliError::Usage(format!(
        "{whose}: expected a law the joints of a spec of several coordinates take (damper, \
         spring-damper, saturated, rated or coulomb; the switching laws run on one \
         coordinate), found law {}",
        control.name()
    )))
}

/// PTO `k` of a plan: its damping and its torque law.
pub(super) fn joint_pto(pto: &[PtoLaw], control: &[Control], k: usize) -> Pto {
    Pto::new(pto[k], control[k])
}

/// A power meter and a PTO-metrics meter for each joint with a PTO of a run of N
/// coordinates (the state's angles first, then the rates).
pub(super) fn joint_meters<const N: usize>(
    coordinates: &[Coordinate],
    pto: &[PtoLaw],
    control: &[Control],
) -> (Vec<PowerMeter>, Vec<gyro_engine::pto::PtoMeter>) {
    coordinates
        .iter()
        .enumerate()
        .filter_map(|(i, c)| {
            let law = joint_pto(pto, control, c.pto?);
            Some((
                PowerMeter::for_coordinate(law, i, N),
                gyro_engine::pto::PtoMeter::on_coordinate(law, i, N + i),
            ))
        })
        .unzip()
}

fn coordinates_of(spec: &Spec) -> Vec<Coordinate> {
    let mut ptos = 0;
    spec.coordinates()
        .into_iter()
        .map(|c| match c.kind {
            CoordinateKind::Rotation(r) => Coordinate {
                name: c.name,
                rotation: Some(r),
                pto: None,
            },
            CoordinateKind::Joint(_) => {
                ptos += 1;
                Coordinate {
                    name: c.name,
                    rotation: None,
                    pto: Some(ptos - 1),
                }
            }
        })
        .collect()
}

fn names(coordinates: &[Coordinate]) -> String {
    coordinates
        .iter()
        .map(|c| c.name.as_str())
        .collect::<Vec<_>>()
        .join(", ")
}

/// `--coordinate`, or the first joint.
fn chosen_coordinate(flag: Option<&str>, coordinates: &[Coordinate]) -> Result<usize, CliError> {
    match flag {
        Some(name) => coordinates
            .iter()
            .position(|c| c.name == name)
            .ok_or_else(|| {
                CliError::flag(
                    "--coordinate",
                    &format!("one of the spec's coordinates ({})", names(coordinates)),
                    name,
                )
            }),
        None => Ok(coordinates
            .iter()
            .position(|c| c.pto.is_some())
            .unwrap_or(0)),
    }
}

/// The locked joints in the order the equations take their angles: parents first.
fn locked_joints(spec: &Spec) -> Vec<usize> {
    spec.joints_parents_first()
        .unwrap_or_default()
        .into_iter()
        .filter(|&j| spec.joint[j].locked)
        .collect()
}

/// Applies `--q0`: a coordinate's angle, its rate (`NAME_dot`), or a locked joint's
/// angle; each at most once, and not the chosen coordinate's when --eps0/--eps-dot0 set
/// it.
fn initial_values(
    spec: &Spec,
    q0_flags: &[Named],
    coordinates: &[Coordinate],
    chosen: usize,
    locked_joints: &[usize],
    (q0, q_dot0, locked): (&mut [f64], &mut [f64], &mut [f64]),
) -> Result<(), CliError> {
    let mut seen: Vec<&str> = Vec::new();
    for f in q0_flags {
        let v = finite("--q0", &f.value, "NAME=R with R a finite number")?;
        if seen.contains(&f.name.as_str()) {
            return Err(CliError::flag("--q0", "each NAME at most once", &f.name));
        }
        seen.push(&f.name);
        let (base, rate) = match f.name.strip_suffix("_dot") {
            Some(b) if coordinates.iter().any(|c| c.name == b) => (b, true),
            _ => (f.name.as_str(), false),
        };
        if let Some(i) = coordinates.iter().position(|c| c.name == base) {
            let eps_flag = if rate { "eps_dot0" } else { "eps0" };
            if i == chosen && super::explicit(eps_flag) {
                return Err(CliError::flag(
                    "--q0",
                    &format!(
                        "a NAME other than the chosen coordinate's ({}), set by --{}",
                        coordinates[i].name,
                        eps_flag.replace('_', "-")
                    ),
                    &f.name,
                ));
            }
            if rate { q_dot0[i] = v } else { q0[i] = v }
        } else if let Some(l) = locked_joints
            .iter()
            .position(|&j| spec.joint[j].name == f.name)
        {
            locked[l] = v;
        } else {
            let locked_names: Vec<&str> = locked_joints
                .iter()
                .map(|&j| spec.joint[j].name.as_str())
                .collect();
            let mut expected = format!(
                "a coordinate ({}), NAME_dot for its rate",
                names(coordinates)
            );
            if !locked_names.is_empty() {
                expected += &format!(", or a locked joint ({})", locked_names.join(", "));
            }
            return Err(CliError::flag("--q0", &expected, &f.name));
        }
    }
    Ok(())
}

/// `--wave-moment ROTATION=A` on the free rotations, at the harmonic period.
fn wave_amplitudes(
    flags: &[Named],
    free: &[Rotation],
    harmonic: bool,
) -> Result<Vec<f64>, CliError> {
    let mut amplitude = vec![0.0; free.len()];
    for f in flags {
        let a = finite(
            "--wave-moment",
            &f.value,
            "ROTATION=A with A a finite moment in N m",
        )?;
        let Some(i) = free.iter().position(|r| r.name() == f.name) else {
            let list: Vec<&str> = free.iter().map(|r| r.name()).collect();
            let expected = if list.is_empty() {
                "a spec with free platform rotations (this one has none)".to_owned()
            } else {
                format!("a free rotation of the spec ({})", list.join(", "))
            };
            return Err(CliError::flag("--wave-moment", &expected, &f.name));
        };
        amplitude[i] = a;
    }
    if !harmonic && amplitude.iter().any(|&a| a != 0.0) {
        return Err(CliError::Usage(
            "--wave-moment: expected a harmonic run (at --period), found --chirp".to_owned(),
        ));
    }
    Ok(amplitude)
}

/// What a run produced.
struct TreeReport {
    end_t: f64,
    end_q: Vec<f64>,
    end_q_dot: Vec<f64>,
    stats: gyro_engine::integrate::Stats,
    meters: Vec<PowerMeter>,
    /// The PTO metrics of each joint's PTO (as `meters`).
    metrics: Vec<gyro_engine::pto::PtoMeter>,
    max_total_w: f64,
    max_reaction_nm: [f64; 3],
    flavour: &'static str,
    wall_time_s: f64,
    written: Written,
}

/// Runs the plan on the model of the spec's structure, of N coordinates.
struct Visit<'a> {
    plan: &'a TreePlan,
    /// Keep the samples in memory.
    keep: bool,
}

impl TreeVisitor for Visit<'_> {
    type Output = Result<TreeReport, CliError>;

    fn visit<const N: usize, const S: usize, D: Dynamics<N> + Sync>(
        self,
        model: &D,
        ptos: usize,
        waves: usize,
        locked: usize,
    ) -> Self::Output {
        let p = self.plan;
        let sizes = (
            p.coordinates.len(),
            p.pto.len(),
            p.wave.amplitude.len(),
            p.locked.len(),
        );
        if sizes != (N, ptos, waves, locked) {
            // The registry picked the module by the spec's structure: this cannot differ.
            return Err(CliError::Run(format!(
                "internal: the generated model of {} has {N} coordinates, {ptos} PTOs, {waves} \
                 wave moments and {locked} locked joints; the spec {sizes:?}",
                p.spec_origin
            )));
        }
        match &p.waves {
            PlatformMotionChoice::Harmonic(h) => execute::<N, S, _, _>(p, model, h, self.keep),
            PlatformMotionChoice::Chirp(c) => execute::<N, S, _, _>(p, model, c, self.keep),
        }
    }
}

/// The extra CSV columns: the other coordinates' angles and rates, then each PTO's power.
fn extra_columns(p: &TreePlan) -> Vec<String> {
    let mut cols = Vec::new();
    let others = p
        .coordinates
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != p.chosen);
    for (_, c) in others {
        cols.push(format!("q_{}", c.name));
        cols.push(format!("q_{}_dot", c.name));
    }
    for c in p.coordinates.iter().filter(|c| c.pto.is_some()) {
        cols.push(format!("power_{}_w", c.name));
    }
    cols
}

/// The contract's row for the chosen coordinate at `(t, y)`, and the extra columns.
fn row<E: Excitation + ?Sized, const N: usize, const S: usize>(
    p: &TreePlan,
    waves: &E,
    t: f64,
    y: &[f64; S],
    extra: &mut Vec<f64>,
) -> Sample {
    let motion = waves.motion(t);
    let mut angle = motion.angle;
    for (i, c) in p.coordinates.iter().enumerate() {
        if let Some(r) = c.rotation {
            angle[r.index()] = y[i];
        }
    }
    extra.clear();
    for i in (0..N).filter(|&i| i != p.chosen) {
        extra.extend([y[i], y[N + i]]);
    }
    let mut total = 0.0;
    for (i, c) in p.coordinates.iter().enumerate() {
        if let Some(k) = c.pto {
            let w = joint_pto(&p.pto, &p.control, k).power(t, y[i], y[N + i]);
            total += w;
            extra.push(w);
        }
    }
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

/// Total absorbed power at `(t, y)`, W.
fn total_power<const N: usize>(p: &TreePlan, t: f64, y: &[f64]) -> f64 {
    p.coordinates
        .iter()
        .enumerate()
        .filter_map(|(i, c)| {
            c.pto
                .map(|k| joint_pto(&p.pto, &p.control, k).power(t, y[i], y[N + i]))
        })
        .sum()
}

/// The run itself, monomorphised over the size, the model and the excitation.
fn execute<const N: usize, const S: usize, D, E>(
    p: &TreePlan,
    model: &D,
    waves: &E,
    keep: bool,
) -> Result<TreeReport, CliError>
where
    D: Dynamics<N> + ?Sized,
    E: Excitation + ?Sized,
{
    let started = Instant::now();
    let cfg = TreeRunConfig::<S> {
        t0: 0.0,
        t_end: p.duration,
        y0: std::array::from_fn(|i| if i < N { p.q0[i] } else { p.q_dot0[i - N] }),
        pto: p.pto.clone(),
        control: p.control.clone(),
        wave: p.wave.clone(),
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
    let mut max_total_w = total_power::<N>(p, cfg.t0, &cfg.y0);
    let mut max_reaction_nm = reaction_at(model, waves, &cfg, cfg.t0, &cfg.y0).map(f64::abs);
    let mut each_step = |step: &Step<'_, S>| {
        progress.tick(step.t_new);
        max_total_w = max_total_w.max(total_power::<N>(p, step.t_new, &step.y_new));
        let r = reaction_at(model, waves, &cfg, step.t_new, &step.y_new);
        for (m, r) in max_reaction_nm.iter_mut().zip(r) {
            *m = m.max(r.abs());
        }
        ControlFlow::Continue(())
    };
    let mut extra = Vec::new();
    let mut grid = outputs.wants_samples().then(|| {
        GridSampler::new(p.dt_out, |t, y: [f64; S]| {
            let s = row::<E, N, S>(p, waves, t, &y, &mut extra);
            outputs.push(&s, &extra)
        })
    });
    let result = run_tree(
        model,
        waves,
        &cfg,
        &mut (&mut meters, &mut metrics, &mut each_step, &mut grid),
    );
    progress.finish();
    let end: Outcome<S> = result.map_err(|e| match e {
        TreeRunError::Loads(msg) => CliError::Usage(format!("{}: {msg}", p.spec_origin)),
        TreeRunError::Integrate(e) => run_failed(e),
    })?;
    let total_mean: f64 = meters.iter().map(PowerMeter::mean_w).sum();
    let written = outputs
        .close(|| labels(p, model.flavour_name(), total_mean, max_total_w))?
        .into();
    Ok(TreeReport {
        end_t: end.t,
        end_q: end.y[..N].to_vec(),
        end_q_dot: end.y[N..].to_vec(),
        stats: end.stats,
        meters,
        metrics,
        max_total_w,
        max_reaction_nm,
        flavour: model.flavour_name(),
        wall_time_s: started.elapsed().as_secs_f64(),
        written,
    })
}

fn labels(p: &TreePlan, flavour: &str, mean_w: f64, max_w: f64) -> PlotLabels {
    PlotLabels {
        title: format!(
            "gyro-sim: {} ({} coordinates, {}, {flavour}), {}; shown: {}",
            p.spec_origin,
            p.coordinates.len(),
            p.model.name(),
            integrator_text(&p.integrator),
            p.coordinates[p.chosen].name
        ),
        subtitle: format!(
            "{}  ·  {}  ·  total mean power {} W, max {} W",
            excitation_text(&p.excitation),
            pto_text(p),
            short(mean_w),
            short(max_w)
        ),
        mean_power_w: Some(mean_w),
    }
}

fn pto_text(p: &TreePlan) -> String {
    let joints = p.coordinates.iter().filter(|c| c.pto.is_some());
    let parts: Vec<String> = joints
        .map(|c| {
            let law = p.pto[c.pto.unwrap_or(0)];
            let (a, b) = (law.c_pto(0.0), law.c_pto(p.duration));
            if a == b {
                format!("{} c_PTO = {a}", c.name)
            } else {
                format!("{} c_PTO {a} → {b}", c.name)
            }
        })
        .collect();
    format!("{} N m s/rad", parts.join(", "))
}

/// Each coordinate's end state `q`, `q_dot` and, for a joint, its PTO's law over the run
/// of `duration` s and what its meters measured (a tree's run or a hull's).
pub(super) fn coordinate_summaries(
    coordinates: &[Coordinate],
    laws: &[PtoLaw],
    (meters, metrics): (&[PowerMeter], &[gyro_engine::pto::PtoMeter]),
    (q, q_dot): (&[f64], &[f64]),
    duration: f64,
) -> Vec<CoordinateSummary> {
    coordinates
        .iter()
        .enumerate()
        .map(|(i, c)| CoordinateSummary {
            name: c.name.clone(),
            q: q[i],
            q_dot: q_dot[i],
            pto: c.pto.map(|j| {
                let m = &meters[j];
                PtoSummary {
                    c_pto: [laws[j].c_pto(0.0), laws[j].c_pto(duration)],
                    mean_power_w: m.mean_w(),
                    max_power_w: m.max_w(),
                    energy_j: m.energy_j(),
                    metrics: Some(metrics[j].metrics()),
                }
            }),
        })
        .collect()
}

/// The human summary's lines of a run of several coordinates: the run's counts, each
/// coordinate's end state and power, the total power.
pub(super) fn run_lines(s: &Summary) -> Vec<String> {
    let mut lines = vec![run_line(s)];
    for c in s.coordinates.iter().flatten() {
        let power = c.pto.as_ref().map_or(String::new(), |t| {
            format!(
                ", mean power {} W, max {} W",
                short(t.mean_power_w),
                short(t.max_power_w)
            )
        });
        lines.push(format!(
            "  {:<11} final {} rad, {} rad/s{power}",
            c.name,
            short(c.q),
            short(c.q_dot)
        ));
    }
    lines.push(format!(
        "  power       total mean {} W, max {} W (absorbed, Σ c_PTO q̇²)",
        short(s.mean_power_w),
        short(s.max_power_w)
    ));
    lines
}

fn summary(p: &TreePlan, r: &TreeReport) -> Summary {
    let k = p.chosen;
    let chosen_law = p.coordinates[k].pto.map(|j| p.pto[j]);
    let ends = (&r.end_q[..], &r.end_q_dot[..]);
    let coordinates = coordinate_summaries(
        &p.coordinates,
        &p.pto,
        (&r.meters, &r.metrics),
        ends,
        p.duration,
    );
    Summary {
        model: p.model.name(),
        flavour: r.flavour,
        spec: p.spec_origin.clone(),
        integrator: p.integrator.name(),
        excitation: p.excitation.clone(),
        c_pto: chosen_law.map_or([0.0; 2], |l| [l.c_pto(0.0), l.c_pto(p.duration)]),
        duration_s: p.duration,
        dt_out_s: p.dt_out,
        mean_power_w: r.meters.iter().map(PowerMeter::mean_w).sum(),
        max_power_w: r.max_total_w,
        energy_j: r.meters.iter().map(PowerMeter::energy_j).sum(),
        final_state: FinalState {
            t: r.end_t,
            eps: r.end_q[k],
            eps_dot: r.end_q_dot[k],
        },
        steps_accepted: r.stats.accepted,
        steps_rejected: r.stats.rejected,
        rhs_evaluations: r.stats.rhs_evals,
        wall_time_s: r.wall_time_s,
        rows_written: r.written.rows,
        out: p.out.as_ref().map(|x| x.display().to_string()),
        plot: p.plot.as_ref().map(|x| x.display().to_string()),
        provenance: super::provenance(p.source.clone(), p.model.name(), r.flavour),
        coordinates: Some(coordinates),
        max_reaction_nm: Some(r.max_reaction_nm),
        energy: None,
        mode_bounds: None,
        pto_metrics: p.coordinates[k].pto.map(|j| r.metrics[j].metrics()),
    }
}

fn human(p: &TreePlan, s: &Summary) -> String {
    let mut lines = vec![
        format!(
            "gyro-sim simulate: {} coordinates, {} model ({}), {}",
            p.coordinates.len(),
            s.model,
            s.flavour,
            integrator_text(&p.integrator)
        ),
        format!("  spec        {}", s.spec),
        format!("  excitation  {}", excitation_text(&s.excitation)),
        format!("  PTO         {}", pto_text(p)),
    ];
    lines.extend(run_lines(s));
    if let Some([x, y, z]) = s.max_reaction_nm {
        lines.push(format!(
            "  reaction    largest moment on the platform |M| = [{}, {}, {}] N m (roll, pitch, yaw axes)",
            short(x),
            short(y),
            short(z)
        ));
    }
    lines.join("\n")
}
