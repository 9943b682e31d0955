//! Argument groups shared by the commands, and their validation into library types.
//!
//! Numbers are parsed by clap only as far as "is it a number" ([`Num`], [`Pair`] keep the
//! text as typed, for messages); the ranges are checked here, before any file is
//! touched, and each failure names the flag, what was expected and what was found:
//! `--period: expected a positive number of seconds, found -1`.

use std::f64::consts::TAU;
use std::path::PathBuf;

use std::fmt::Display;
use std::str::FromStr;

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use clap::{Args, ValueEnum};
use model_spec::{Joint, Rotation, Spec};

use super::CliError;
use gyro_engine::equations::{Equations, ModelKind};
use gyro_engine::excitation::{Chirp, Direction, Harmonic, Sweep};
use gyro_engine::integrate::{Options, Taylor};
use gyro_engine::model::EquationOfMotion;
use gyro_engine::output::ExcitationSummary;
use gyro_engine::provenance::{Provenance, SpecSource};
use gyro_engine::pto::PtoLaw;
use gyro_engine::simulate::Integrator;

/// A number as typed on the command line: its value and its text.
#[derive(Clone, Debug, PartialEq)]
pub struct Num {
    /// The parsed value (may be NaN or infinite: checked later, with the flag's name).
    pub value: f64,
    /// The text as typed.
    pub text: String,
}

/// Clap value parser of [`Num`].
pub fn num(s: &str) -> Result<Num, String> {
    match s.trim().parse::<f64>() {
        Ok(value) => Ok(Num {
            value,
            text: s.to_owned(),
        }),
        Err(_) => Err("expected a number".to_owned()),
    }
}

/// Two numbers `A:B` as typed.
#[derive(Clone, Debug, PartialEq)]
pub struct Pair {
    /// A.
    pub a: f64,
    /// B.
    pub b: f64,
    /// The text as typed.
    pub text: String,
}

/// Clap value parser of [`Pair`].
pub fn pair(s: &str) -> Result<Pair, String> {
    two_numbers(s, ':', "expected two numbers A:B")
}

/// Two numbers separated by `sep` as a [`Pair`]; `expected` is the error otherwise.
pub fn two_numbers(s: &str, sep: char, expected: &str) -> Result<Pair, String> {
    let err = || expected.to_owned();
    let (a, b) = s.split_once(sep).ok_or_else(err)?;
    let a = a.trim().parse::<f64>().map_err(|_| err())?;
    let b = b.trim().parse::<f64>().map_err(|_| err())?;
    Ok(Pair {
        a,
        b,
        text: s.to_owned(),
    })
}

/// A `NAME=VALUE` pair as typed (`--q0 gimbal_b=0.3`).
#[derive(Clone, Debug, PartialEq)]
pub struct Named {
    /// NAME, trimmed.
    pub name: String,
    /// VALUE.
    pub value: Num,
}

/// Clap value parser of [`Named`].
pub fn named(s: &str) -> Result<Named, String> {
    let err = || "expected NAME=VALUE with VALUE a number".to_owned();
    let (name, value) = s.split_once('=').ok_or_else(err)?;
    let name = name.trim();
    if name.is_empty() {
        return Err(err());
    }
    Ok(Named {
        name: name.to_owned(),
        value: num(value).map_err(|_| err())?,
    })
}

/// `value` if finite and > 0.
pub fn positive(flag: &str, n: &Num, what: &str) -> Result<f64, CliError> {
    if n.value.is_finite() && n.value > 0.0 {
        Ok(n.value)
    } else {
        Err(CliError::flag(flag, what, &n.text))
    }
}

/// `value` if finite.
pub fn finite(flag: &str, n: &Num, what: &str) -> Result<f64, CliError> {
    if n.value.is_finite() {
        Ok(n.value)
    } else {
        Err(CliError::flag(flag, what, &n.text))
    }
}

/// A value parser over a library type's own names, with one line of help per value (as
/// clap shows a derived enum's), so that the CLI needs no mirror enum of the library's.
pub fn choices<T>(
    values: impl IntoIterator<Item = (&'static str, &'static str)>,
) -> impl TypedValueParser<Value = T>
where
    T: FromStr + Clone + Send + Sync + 'static,
    T::Err: Display,
{
    let values: Vec<PossibleValue> = values
        .into_iter()
        .map(|(name, help)| PossibleValue::new(name).help(help))
        .collect();
    PossibleValuesParser::new(values).try_map(|s: String| s.parse::<T>().map_err(|e| e.to_string()))
}

/// `--model`: every [`ModelKind`].
fn model_kinds() -> impl TypedValueParser<Value = ModelKind> {
    choices(ModelKind::ALL.map(|k| (k.name(), k.about())))
}

/// `--chirp`: [`Direction`] up or down.
fn directions() -> impl TypedValueParser<Value = Direction> {
    choices(Direction::ALL.map(|d| (d.name(), d.about())))
}

/// `--sweep`: which [`Sweep`].
pub fn sweeps() -> impl TypedValueParser<Value = Sweep> {
    choices(Sweep::ALL.map(|k| (k.name(), k.about())))
}

/// `--spec` and `--model`.
#[derive(Debug, Args)]
pub struct SpecArgs {
    /// Spec file (TOML, docs/spec.md) [default: the embedded default spec,
    /// model-spec/specs/horizontal-flywheel.toml]. Friction c_f and the default c_PTO
    /// come from it.
    #[arg(long, value_name = "PATH")]
    pub spec: Option<PathBuf>,

    /// Equation of motion.
    #[arg(long, value_parser = model_kinds(), default_value = "full")]
    pub model: ModelKind,

    /// A spec already read, used instead of `--spec` (not a flag: the Python package
    /// passes the spec it loaded, which may come from a string rather than a file).
    #[arg(skip)]
    pub preloaded: Option<ReadSpec>,
}

/// A loaded spec and the equations for it.
#[derive(Debug)]
pub struct LoadedModel {
    /// Its gimbal: the one joint of the one-joint case, the only structure with
    /// equations (friction c_f, the default c_PTO).
    pub gimbal: Joint,
    /// Its name in messages and outputs: the path as typed, or `embedded default`.
    pub origin: String,
    /// Where it came from, with the hash of its bytes.
    pub source: SpecSource,
    /// The equation of motion.
    pub equations: Equations,
}

impl LoadedModel {
    /// The provenance of a result computed with this model by this process.
    pub fn provenance(&self) -> Provenance {
        super::provenance(
            self.source.clone(),
            self.equations.name(),
            self.equations.flavour_name(),
        )
    }
}

/// A spec read and validated, before any equations are picked for it.
#[derive(Clone, Debug)]
pub struct ReadSpec {
    /// The spec.
    pub spec: Spec,
    /// Its name in messages and outputs: the path as typed, or `embedded default`.
    pub origin: String,
    /// Where it came from, with the hash of its bytes.
    pub source: SpecSource,
}

impl SpecArgs {
    /// Reads and validates the spec (errors: the spec's `file:line:col: field: expected …,
    /// found …`).
    pub fn read(&self) -> Result<ReadSpec, CliError> {
        if let Some(read) = &self.preloaded {
            return Ok(read.clone());
        }
        match &self.spec {
            Some(path) => ReadSpec::load(path).map_err(|e| CliError::Usage(e.to_string())),
            None => Ok(ReadSpec::embedded()),
        }
    }
}

impl ReadSpec {
    /// A spec from the TOML `text`, named `origin` in messages and outputs (recorded
    /// with the SHA-256 of `text`, as a file's bytes are).
    pub fn from_toml(text: &str, origin: &str) -> Result<ReadSpec, model_spec::SpecError> {
        let spec = Spec::from_toml_str(text, origin)?;
        Ok(ReadSpec {
            spec,
            origin: origin.to_owned(),
            source: SpecSource::file(origin, text.as_bytes()),
        })
    }

    /// The spec file at `path`, named by the path as given; its bytes are hashed for the
    /// provenance. A file that cannot be read gets the spec reader's own error.
    pub fn load(path: &std::path::Path) -> Result<ReadSpec, model_spec::SpecError> {
        let origin = path.display().to_string();
        match std::fs::read_to_string(path) {
            Ok(text) => ReadSpec::from_toml(&text, &origin),
            Err(_) => {
                // The reader's error names the file and the OS's reason; should the file
                // have become readable in between, read it again.
                Spec::from_path(path)?;
                ReadSpec::load(path)
            }
        }
    }

    /// The embedded default spec (parsed once per process: the Python package reads it
    /// for every call that names no spec).
    pub fn embedded() -> ReadSpec {
        static EMBEDDED: std::sync::OnceLock<ReadSpec> = std::sync::OnceLock::new();
        EMBEDDED
            .get_or_init(|| {
                let source = SpecSource::embedded();
                ReadSpec {
                    origin: source.path.clone(),
                    spec: Spec::default_spec(),
                    source,
                }
            })
            .clone()
    }

    /// The one-coordinate equations of kind `model` for this spec.
    pub fn one_coordinate(self, model: ModelKind) -> Result<LoadedModel, CliError> {
        let ReadSpec {
            spec,
            origin,
            source,
        } = self;
        let equations =
            Equations::new(&spec, &origin, model).map_err(|e| CliError::Usage(e.to_string()))?;
        // Equations exist for the one-joint case only, so this is not refused here; but
        // say why if it were.
        let gimbal = spec
            .single_gimbal()
            .map_err(|e| CliError::Usage(format!("{origin}: {e}")))?
            .clone();
        Ok(LoadedModel {
            gimbal,
            origin,
            source,
            equations,
        })
    }
}

/// The flags of specs of several generalized coordinates (docs/cli.md §3.5), shared by
/// `simulate` and the studies.
#[derive(Debug, Args)]
pub struct TreeArgs {
    /// For a spec of several coordinates: the coordinate the one-coordinate outputs
    /// describe (the CSV's eps, eps_dot and c_pto columns and the plot of `simulate`,
    /// what the studies analyse) [default: the first joint].
    #[arg(long, value_name = "NAME")]
    pub coordinate: Option<String>,

    /// For a spec of several coordinates: an initial angle `NAME=R` (rad) of a coordinate,
    /// `NAME_dot=R` its initial rate (rad/s), or the held angle of a locked joint;
    /// repeatable [default: 0; in `simulate`, --eps0 and --eps-dot0 set the chosen
    /// --coordinate's].
    #[arg(long, value_name = "NAME=R", value_parser = named, allow_hyphen_values = true)]
    pub q0: Vec<Named>,

    /// For a spec with free platform rotations: a harmonic wave moment
    /// `ROTATION=A` (N m), A cos(2πt/T) at the forcing period, on that rotation;
    /// repeatable [default: 0].
    #[arg(long, value_name = "ROTATION=A", value_parser = named, allow_hyphen_values = true)]
    pub wave_moment: Vec<Named>,
}

impl TreeArgs {
    /// The first of these flags given, if any (they mean nothing on a one-gimbal spec).
    pub fn given(&self) -> Option<&'static str> {
        first_given([
            ("--coordinate", self.coordinate.is_some()),
            ("--q0", !self.q0.is_empty()),
            ("--wave-moment", !self.wave_moment.is_empty()),
        ])
    }
}

/// The first flag of `flags` (each with whether it was given, in the order a refusal
/// names them) that was given, if any.
pub fn first_given<const K: usize>(flags: [(&'static str, bool); K]) -> Option<&'static str> {
    flags
        .into_iter()
        .find_map(|(flag, given)| given.then_some(flag))
}

/// One harmonic case: the amplitudes and the period (shared by `simulate` and the studies).
#[derive(Debug, Args)]
pub struct HarmonicArgs {
    /// Roll amplitude δ_a, degrees (roll = δ_a cos(2πt/T)); |A| ≤ 90.
    #[arg(long, value_name = "A", default_value = "0", value_parser = num, allow_hyphen_values = true)]
    pub roll_deg: Num,

    /// Pitch amplitude θ_a, degrees (pitch = θ_a cos(2πt/T)); |A| ≤ 90.
    #[arg(long, value_name = "A", default_value = "8", value_parser = num, allow_hyphen_values = true)]
    pub pitch_deg: Num,

    /// Yaw amplitude ψ_a, degrees (yaw = ψ_a cos(2πt/T)); |A| ≤ 90.
    #[arg(long, value_name = "A", default_value = "0", value_parser = num, allow_hyphen_values = true)]
    pub yaw_deg: Num,

    /// Wave period T, s [default: 2π, i.e. ω_r = 1 rad/s].
    #[arg(long, value_name = "T", value_parser = num, allow_hyphen_values = true)]
    pub period: Option<Num>,
}

impl HarmonicArgs {
    /// The amplitudes `[roll, pitch, yaw]` in degrees, checked (finite, |A| ≤ 90).
    pub fn amplitudes_deg(&self) -> Result<[f64; 3], CliError> {
        Ok([
            amplitude_deg("--roll-deg", &self.roll_deg)?,
            amplitude_deg("--pitch-deg", &self.pitch_deg)?,
            amplitude_deg("--yaw-deg", &self.yaw_deg)?,
        ])
    }

    /// The amplitudes with those of the `free` rotations 0: a free rotation is a
    /// coordinate, driven by its wave moment; an explicit nonzero amplitude for it is an
    /// error naming its flag.
    pub fn free_amplitudes_deg(&self, free: &[Rotation]) -> Result<[f64; 3], CliError> {
        let mut amp = self.amplitudes_deg()?;
        let flags = [
            ("--roll-deg", &self.roll_deg),
            ("--pitch-deg", &self.pitch_deg),
            ("--yaw-deg", &self.yaw_deg),
        ];
        for &r in free {
            let (flag, n) = flags[r.index()];
            if super::explicit(&flag[2..].replace('-', "_")) && n.value != 0.0 {
                return Err(CliError::flag(
                    flag,
                    &format!(
                        "0 or nothing: {} is free in this spec (a coordinate, driven by --wave-moment)",
                        r.name()
                    ),
                    &n.text,
                ));
            }
            amp[r.index()] = 0.0;
        }
        Ok(amp)
    }

    /// The period, checked (within [`budget::PERIOD_RANGE`](super::budget::PERIOD_RANGE)), s.
    pub fn period(&self) -> Result<f64, CliError> {
        match &self.period {
            None => Ok(TAU),
            Some(n) => super::budget::period("--period", n.value, &n.text),
        }
    }

    /// The checked excitation and its amplitudes in degrees.
    pub fn build(&self) -> Result<(Harmonic, [f64; 3]), CliError> {
        self.build_with_free(&[])
    }

    /// [`build`](Self::build) with the `free` rotations not prescribed (see
    /// [`HarmonicArgs::free_amplitudes_deg`]).
    pub fn build_with_free(&self, free: &[Rotation]) -> Result<(Harmonic, [f64; 3]), CliError> {
        let amp = self.free_amplitudes_deg(free)?;
        let h = Harmonic::from_degrees(amp, self.period()?)
            .map_err(|e| CliError::Usage(e.to_string()))?;
        Ok((h, amp))
    }
}

/// The platform motion of `simulate`: a harmonic case, or a chirp over the run.
#[derive(Debug, Args)]
pub struct ExcitationArgs {
    #[command(flatten)]
    pub harmonic: HarmonicArgs,

    /// Sweep the period over the whole run instead: `up` goes from period B to period A
    /// (frequency upward), `down` from A to B. Not with --period: the chirp's periods are
    /// --period-range.
    #[arg(long, value_name = "DIR", value_parser = directions(), conflicts_with = "period")]
    pub chirp: Option<Direction>,

    /// The chirp's periods A:B, s, with 0 < A < B.
    #[arg(long, value_name = "A:B", default_value = "3:15", value_parser = pair, allow_hyphen_values = true, requires = "chirp")]
    pub period_range: Pair,

    /// Which quantity the chirp makes linear in time.
    #[arg(long, value_parser = sweeps(), default_value = "frequency", requires = "chirp")]
    pub sweep: Sweep,
}

/// A validated prescribed motion: harmonic or a chirp (the runs are monomorphised over
/// each).
#[derive(Clone, Debug)]
pub enum PlatformMotionChoice {
    /// Regular waves.
    Harmonic(Harmonic),
    /// A chirp over the run.
    Chirp(Chirp),
}

/// The largest amplitude accepted, degrees.
pub const MAX_AMPLITUDE_DEG: f64 = 90.0;

/// An amplitude in degrees, checked (finite, |A| ≤ 90).
pub fn amplitude_deg(flag: &str, n: &Num) -> Result<f64, CliError> {
    if n.value.is_finite() && n.value.abs() <= MAX_AMPLITUDE_DEG {
        Ok(n.value)
    } else {
        Err(CliError::flag(
            flag,
            "an amplitude in degrees with |A| ≤ 90",
            &n.text,
        ))
    }
}

/// A period range `A:B`, checked (A < B, both within
/// [`budget::PERIOD_RANGE`](super::budget::PERIOD_RANGE)), s.
pub fn period_range(flag: &str, p: &Pair) -> Result<(f64, f64), CliError> {
    let (lo, hi) = super::budget::PERIOD_RANGE;
    let ok = |t: f64| t.is_finite() && (lo..=hi).contains(&t);
    if ok(p.a) && ok(p.b) && p.a < p.b {
        Ok((p.a, p.b))
    } else {
        Err(CliError::flag(
            flag,
            &format!("A:B with {lo} ≤ A < B ≤ {hi} (seconds)"),
            &p.text,
        ))
    }
}

impl ExcitationArgs {
    /// The chirp's period range, checked (0 < A < B, finite), s.
    pub fn period_range(&self) -> Result<(f64, f64), CliError> {
        period_range("--period-range", &self.period_range)
    }

    /// The excitation for a run of `duration` s (the chirp spans it), and its summary.
    pub fn build(
        &self,
        duration: f64,
    ) -> Result<(PlatformMotionChoice, ExcitationSummary), CliError> {
        self.build_with_free(duration, &[])
    }

    /// [`build`](Self::build) for a platform whose `free` rotations are coordinates, not
    /// prescribed: their amplitudes are 0 (a nonzero one given on the command line is
    /// an error naming its flag: a free rotation is driven by its wave moment).
    pub fn build_with_free(
        &self,
        duration: f64,
        free: &[Rotation],
    ) -> Result<(PlatformMotionChoice, ExcitationSummary), CliError> {
        let amp = self.harmonic.free_amplitudes_deg(free)?;
        self.build_amplitudes(duration, amp)
    }

    /// [`build`](Self::build) for a prescribed platform in waves of heading `heading_deg`
    /// (docs/hydro.md §5): --pitch-deg is the amplitude A of the wave slope the platform
    /// follows, split into pitch A cos β and roll −A sin β (for η = a cos(ωt − k·x), a
    /// pitch θ > 0 puts the bow down and a roll δ > 0 lifts +y: θ = −∂η/∂x, δ = +∂η/∂y).
    /// An explicit --roll-deg is refused: the heading sets it.
    pub fn build_with_heading(
        &self,
        duration: f64,
        heading_deg: f64,
    ) -> Result<(PlatformMotionChoice, ExcitationSummary), CliError> {
        if super::explicit("roll_deg") {
            return Err(CliError::Usage(format!(
                "--roll-deg: expected nothing with --heading (the heading splits --pitch-deg's wave slope into roll and pitch), found {}",
                self.harmonic.roll_deg.text
            )));
        }
        let mut amp = self.harmonic.amplitudes_deg()?;
        let (s, c) = heading_deg.to_radians().sin_cos();
        let a = amp[1];
        amp[0] = -a * s;
        amp[1] = a * c;
        self.build_amplitudes(duration, amp)
    }

    fn build_amplitudes(
        &self,
        duration: f64,
        amp: [f64; 3],
    ) -> Result<(PlatformMotionChoice, ExcitationSummary), CliError> {
        let internal = |e: gyro_engine::excitation::ExcitationError| CliError::Usage(e.to_string());
        match self.chirp {
            None => {
                let period = self.harmonic.period()?;
                let h = Harmonic::from_degrees(amp, period).map_err(internal)?;
                let summary = ExcitationSummary {
                    waves: None,
                    kind: "harmonic",
                    amplitude_deg: amp,
                    period_s: Some(period),
                    direction: None,
                    period_range_s: None,
                    sweep: None,
                };
                Ok((PlatformMotionChoice::Harmonic(h), summary))
            }
            Some(direction) => {
                let range = self.period_range()?;
                let sweep = self.sweep;
                let c = Chirp::new(amp.map(f64::to_radians), range, duration, direction, sweep)
                    .map_err(internal)?;
                let summary = ExcitationSummary {
                    waves: None,
                    kind: "chirp",
                    amplitude_deg: amp,
                    period_s: None,
                    direction: Some(direction.to_string()),
                    period_range_s: Some([range.0, range.1]),
                    sweep: Some(sweep.to_string()),
                };
                Ok((PlatformMotionChoice::Chirp(c), summary))
            }
        }
    }
}

/// The PTO damping.
#[derive(Debug, Args)]
pub struct PtoArgs {
    /// PTO damping c_PTO, N m s/rad, ≥ 0 [default: the spec's pto.damping].
    #[arg(long, value_name = "C", value_parser = num, allow_hyphen_values = true, conflicts_with = "c_pto_ramp")]
    pub c_pto: Option<Num>,

    /// Ramp c_PTO linearly from C0 at the start to C1 at the end of the run, N m s/rad,
    /// both ≥ 0.
    #[arg(long, value_name = "C0:C1", value_parser = pair, allow_hyphen_values = true)]
    pub c_pto_ramp: Option<Pair>,
}

/// A PTO damping, checked (finite, ≥ 0), N m s/rad.
pub fn damping(flag: &str, n: &Num) -> Result<f64, CliError> {
    if n.value.is_finite() && n.value >= 0.0 {
        Ok(n.value)
    } else {
        Err(CliError::flag(flag, "a damping ≥ 0 (N m s/rad)", &n.text))
    }
}

/// A checked PTO choice, before the spec is known.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PtoChoice {
    /// The spec's damping.
    FromSpec,
    /// A constant.
    Constant(f64),
    /// A ramp over the run.
    Ramp(f64, f64),
}

impl PtoArgs {
    /// Checks the values (finite, ≥ 0).
    pub fn validate(&self) -> Result<PtoChoice, CliError> {
        if let Some(n) = &self.c_pto {
            return damping("--c-pto", n).map(PtoChoice::Constant);
        }
        if let Some(p) = &self.c_pto_ramp {
            let ok = |x: f64| x.is_finite() && x >= 0.0;
            return if ok(p.a) && ok(p.b) {
                Ok(PtoChoice::Ramp(p.a, p.b))
            } else {
                Err(CliError::flag(
                    "--c-pto-ramp",
                    "C0:C1 with both dampings ≥ 0 (N m s/rad)",
                    &p.text,
                ))
            };
        }
        Ok(PtoChoice::FromSpec)
    }
}

impl PtoChoice {
    /// The law for a run starting at 0 over `duration` s, with the spec's default (its
    /// gimbal's `damping`, `pto.damping` in the legacy form).
    pub fn law(self, gimbal: &Joint, duration: f64) -> PtoLaw {
        match self {
            PtoChoice::FromSpec => PtoLaw::Constant(gimbal.damping),
            PtoChoice::Constant(c) => PtoLaw::Constant(c),
            PtoChoice::Ramp(c0, c1) => PtoLaw::Ramp { c0, c1, duration },
        }
    }
}

/// `--integrator` choices.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum IntegratorArg {
    /// Adaptive Dormand–Prince 8(5,3) with order-7 dense output.
    Dop853,
    /// Classical fixed-step Runge–Kutta 4 (needs --step).
    Rk4,
    /// Adaptive Taylor series of the order the tolerance asks (--rtol/--atol); for
    /// one-coordinate runs of the generated full model with the spec's own numbers.
    Taylor,
}

/// The integrator and its settings.
#[derive(Debug, Args)]
pub struct IntegratorArgs {
    /// Integrator.
    #[arg(long, value_enum, default_value_t = IntegratorArg::Dop853)]
    pub integrator: IntegratorArg,

    /// Relative tolerance of DOP853 (> 2.3e-15, i.e. 10 machine epsilons, and ≤ 0.1).
    #[arg(long, value_name = "TOL", default_value = "1e-9", value_parser = num, allow_hyphen_values = true, conflicts_with = "step")]
    pub rtol: Num,

    /// Absolute tolerance of DOP853 (> 0 and ≤ 0.1).
    #[arg(long, value_name = "TOL", default_value = "1e-9", value_parser = num, allow_hyphen_values = true, conflicts_with = "step")]
    pub atol: Num,

    /// Step size of RK4, s.
    #[arg(long, value_name = "H", value_parser = num, allow_hyphen_values = true, required_if_eq("integrator", "rk4"))]
    pub step: Option<Num>,

    /// Step budget of DOP853: the run fails (exit 1) after this many steps, accepted and
    /// rejected, without reaching the end.
    #[arg(long, value_name = "N", default_value_t = Options::default().max_steps, conflicts_with = "step")]
    pub max_steps: u64,
}

/// DOP853's `--rtol` and `--atol`, checked (rtol > 10 machine epsilons, atol > 0).
pub fn tolerances(rtol: &Num, atol: &Num) -> Result<(f64, f64), CliError> {
    // Above 0.1 a "tolerance" no longer controls anything: the error estimate accepts
    // whatever the step makes.
    let min_rtol = 10.0 * f64::EPSILON;
    if !(rtol.value.is_finite() && rtol.value > min_rtol && rtol.value <= 0.1) {
        return Err(CliError::flag(
            "--rtol",
            "a relative tolerance > 2.3e-15 (10 machine epsilons) and ≤ 0.1",
            &rtol.text,
        ));
    }
    if !(atol.value.is_finite() && atol.value > 0.0 && atol.value <= 0.1) {
        return Err(CliError::flag(
            "--atol",
            "an absolute tolerance > 0 and ≤ 0.1",
            &atol.text,
        ));
    }
    Ok((rtol.value, atol.value))
}

impl IntegratorArgs {
    /// The checked integrator.
    pub fn build(&self) -> Result<Integrator, CliError> {
        match self.integrator {
            IntegratorArg::Dop853 => {
                let (rtol, atol, max_steps) = self.adaptive("DOP853")?;
                let mut o = Options::with_tolerances(rtol, atol);
                o.max_steps = max_steps;
                Ok(Integrator::Dop853(o))
            }
            IntegratorArg::Rk4 => {
                let n = self.step.as_ref().ok_or_else(|| {
                    CliError::Usage(
                        "--step: expected a step size with --integrator rk4, found none".to_owned(),
                    )
                })?;
                let step = positive("--step", n, "a positive step size in seconds")?;
                Ok(Integrator::Rk4 { step })
            }
            IntegratorArg::Taylor => {
                let (rtol, atol, max_steps) = self.adaptive("the Taylor method")?;
                let mut t = Taylor::new(rtol, atol);
                t.max_steps = max_steps;
                Ok(Integrator::Taylor(t))
            }
        }
    }

    /// The settings of an adaptive `method` (DOP853, the Taylor method), checked: no
    /// --step (the method chooses its own steps), the tolerances, a step budget ≥ 1.
    fn adaptive(&self, method: &str) -> Result<(f64, f64, u64), CliError> {
        if self.step.is_some() {
            return Err(CliError::Usage(format!(
                "--step: expected only with --integrator rk4 ({method} chooses its own steps)"
            )));
        }
        let (rtol, atol) = tolerances(&self.rtol, &self.atol)?;
        if self.max_steps == 0 {
            return Err(CliError::flag("--max-steps", "at least 1 step", "0"));
        }
        Ok((rtol, atol, self.max_steps))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parsers() {
        assert_eq!(num("-1.5").unwrap().value, -1.5);
        assert_eq!(num(" 2 ").unwrap().text, " 2 ");
        assert!(num("abc").is_err());
        let p = pair("3:15").unwrap();
        assert_eq!((p.a, p.b), (3.0, 15.0));
        assert!(pair("3").is_err());
        assert!(pair("3:x").is_err());
        assert_eq!(pair("-1:2").unwrap().a, -1.0);
    }
}

/// The sea for a hull with BEM data (`[platform.hull.hydro]`; docs/cli.md §3.6), shared
/// by `simulate` and `hydro`.
#[derive(Debug, Default, Args)]
pub struct WaveArgs {
    /// For a hull with BEM data: the sea, `regular` (height --wave-height, period
    /// --period, --heading) or `jonswap` (--hs, --tp, --gamma, --heading, --spreading,
    /// --seed, --components).
    #[arg(long, value_name = "KIND", value_parser = ["regular", "jonswap"])]
    pub waves: Option<String>,

    /// Regular waves: the height H, crest to trough, m [default: 1].
    #[arg(long, value_name = "H", value_parser = num, allow_hyphen_values = true)]
    pub wave_height: Option<Num>,

    /// The waves' heading β, degrees: the direction they travel in, from the hull's x
    /// axis towards y (0: from astern, 180: head seas) [default: 0].
    #[arg(long, value_name = "DEG", value_parser = num, allow_hyphen_values = true)]
    pub heading: Option<Num>,

    /// JONSWAP: the significant height H_s, m [default: 2].
    #[arg(long, value_name = "H", value_parser = num, allow_hyphen_values = true)]
    pub hs: Option<Num>,

    /// JONSWAP: the peak period T_p, s [default: 8].
    #[arg(long, value_name = "T", value_parser = num, allow_hyphen_values = true)]
    pub tp: Option<Num>,

    /// JONSWAP: the peak enhancement γ ≥ 1 [default: 3.3].
    #[arg(long, value_name = "G", value_parser = num, allow_hyphen_values = true)]
    pub gamma: Option<Num>,

    /// JONSWAP: the cos-2s spreading exponent s > 0 [default: none, long-crested].
    #[arg(long, value_name = "S", value_parser = num, allow_hyphen_values = true)]
    pub spreading: Option<Num>,

    /// JONSWAP: the seed of the phases, bin jitter and directions [default: 1].
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,

    /// JONSWAP: the number of components K [default: 200].
    #[arg(long, value_name = "K")]
    pub components: Option<usize>,
}

/// A validated sea, with its summary.
pub struct SeaChoice {
    /// The components.
    pub sea: gyro_engine::hull::waves::Sea,
    /// For the JSON summary.
    pub summary: gyro_engine::output::WavesSummary,
}

impl WaveArgs {
    /// The first wave flag given, if any (they need a hull with BEM data).
    pub fn given(&self) -> Option<&'static str> {
        self.given_except("")
    }

    /// The first wave flag given other than `skip`, if any.
    pub fn given_except(&self, skip: &str) -> Option<&'static str> {
        [
            ("--waves", self.waves.is_some()),
            ("--wave-height", self.wave_height.is_some()),
            ("--heading", self.heading.is_some()),
        ]
        .into_iter()
        .chain(self.jonswap_flags())
        .find_map(|(flag, given)| (given && flag != skip).then_some(flag))
    }

    /// The flags of JONSWAP seas only, and whether each was given.
    fn jonswap_flags(&self) -> [(&'static str, bool); 6] {
        [
            ("--hs", self.hs.is_some()),
            ("--tp", self.tp.is_some()),
            ("--gamma", self.gamma.is_some()),
            ("--spreading", self.spreading.is_some()),
            ("--seed", self.seed.is_some()),
            ("--components", self.components.is_some()),
        ]
    }

    /// The sea: `period` is --period's (regular waves); `band` the BEM data's frequencies.
    pub fn build(&self, period: f64, band: (f64, f64)) -> Result<SeaChoice, CliError> {
        use gyro_engine::hull::waves::{JonswapSea, Sea};
        use gyro_engine::output::WavesSummary;
        let heading = match &self.heading {
            Some(h) => finite("--heading", h, "a finite heading in degrees")?,
            None => 0.0,
        };
        let kind = self.waves.as_deref().unwrap_or("regular");
        if kind == "regular" {
            if let Some(flag) = first_given(self.jonswap_flags()) {
                return Err(CliError::Usage(format!(
                    "{flag}: expected with --waves jonswap only, found --waves {kind}"
                )));
            }
            let h = match &self.wave_height {
                Some(h) => finite("--wave-height", h, "a wave height ≥ 0 in m")?,
                None => 1.0,
            };
            if h < 0.0 {
                return Err(CliError::flag(
                    "--wave-height",
                    "a wave height ≥ 0 in m",
                    &h.to_string(),
                ));
            }
            in_band("--period", 2.0 * std::f64::consts::PI / period, band)?;
            return Ok(SeaChoice {
                sea: Sea::regular(h, period, heading),
                summary: WavesSummary {
                    kind: "regular",
                    height_m: h,
                    period_s: period,
                    heading_deg: heading,
                    gamma: None,
                    spreading: None,
                    seed: None,
                    components: None,
                },
            });
        }
        if self.wave_height.is_some() {
            return Err(CliError::Usage(
                "--wave-height: expected with --waves regular only (JONSWAP takes --hs), found --waves jonswap".into(),
            ));
        }
        let hs = match &self.hs {
            Some(v) => positive("--hs", v, "a significant height > 0 in m")?,
            None => 2.0,
        };
        let tp = match &self.tp {
            Some(v) => positive("--tp", v, "a peak period > 0 in s")?,
            None => 8.0,
        };
        in_band("--tp", 2.0 * std::f64::consts::PI / tp, band)?;
        let gamma = match &self.gamma {
            Some(v) => finite("--gamma", v, "a peak enhancement γ ≥ 1")?,
            None => 3.3,
        };
        if !(1.0..=20.0).contains(&gamma) {
            return Err(CliError::flag(
                "--gamma",
                "a peak enhancement 1 ≤ γ ≤ 20",
                &gamma.to_string(),
            ));
        }
        let spreading = match &self.spreading {
            Some(v) => Some(positive("--spreading", v, "a cos-2s exponent s > 0")?),
            None => None,
        };
        let components = self.components.unwrap_or(200);
        if !(1..=10_000).contains(&components) {
            return Err(CliError::flag(
                "--components",
                "1 to 10000 components",
                &components.to_string(),
            ));
        }
        let seed = self.seed.unwrap_or(1);
        let p = JonswapSea {
            hs,
            tp,
            gamma,
            heading_deg: heading,
            spreading,
            seed,
            components,
        };
        Ok(SeaChoice {
            sea: Sea::jonswap(&p, band),
            summary: WavesSummary {
                kind: "jonswap",
                height_m: hs,
                period_s: tp,
                heading_deg: heading,
                gamma: Some(gamma),
                spreading,
                seed: Some(seed),
                components: Some(components),
            },
        })
    }
}

/// A frequency inside the BEM data's band, or exit 2 naming the flag.
pub fn in_band(flag: &str, omega: f64, band: (f64, f64)) -> Result<(), CliError> {
    if omega >= band.0 && omega <= band.1 {
        return Ok(());
    }
    let tau = 2.0 * std::f64::consts::PI;
    Err(CliError::flag(
        flag,
        &format!(
            "a period within the BEM data's {:.3}–{:.3} s (frequencies {:.3}–{:.3} rad/s)",
            tau / band.1,
            tau / band.0,
            band.0,
            band.1
        ),
        &format!("{:.4} s", tau / omega),
    ))
}
