//! The PTO torque-law flags (`--pto-law` and its parameters, docs/cli.md §3), checked
//! into the engine's [`Control`] before any file is read.

use clap::Args;
use clap::builder::TypedValueParser;
use gyro_engine::pto::{Control, DEFAULT_COULOMB_RATE};
use model_spec::PtoLawKind;

/// The `--pto-law` choices, the spec's laws (the name `optimize` still uses).
pub use model_spec::PtoLawKind as LawArg;

use super::CliError;
use super::args::{Num, choices, finite, num, positive};

/// `--pto-law`: the spec's laws ([`PtoLawKind`]), each with its help line here.
fn laws() -> impl TypedValueParser<Value = PtoLawKind> {
    choices(PtoLawKind::ALL.map(|law| {
        let help = match law {
            PtoLawKind::Damper => "τ = −c ε̇ (the linear damper)",
            PtoLawKind::SpringDamper => "τ = −c ε̇ − k ε (reactive; needs --k-pto)",
            PtoLawKind::Saturated => "The spring–damper clipped to |τ| ≤ --max-torque",
            PtoLawKind::Rated => "The spring–damper scaled to |τ ε̇| ≤ --max-power",
            PtoLawKind::Coulomb => "τ = −c ε̇ − τ_C tanh(ε̇/ω_C) (needs --coulomb-torque)",
            PtoLawKind::Latching => {
                "The damper, latched (ε held) for --latch-hold s at every stop of the precession"
            }
            PtoLawKind::Declutching => {
                "The damper, disengaged for --declutch-time s after every stop of the precession"
            }
            PtoLawKind::Mppt => {
                "Perturb-and-observe MPPT: c_PTO moved by --mppt-step after every --mppt-window s"
            }
        };
        (law.name(), help)
    }))
}

/// The PTO's torque law.
#[derive(Clone, Debug, Args, Default)]
pub struct PtoLawArgs {
    /// The PTO torque law [default: the spec's, else damper] (docs/pto.md).
    #[arg(long, value_parser = laws())]
    pub pto_law: Option<PtoLawKind>,

    /// PTO stiffness k_PTO, N m/rad, any sign (spring-damper, saturated, rated) [default:
    /// the spec's, else 0].
    #[arg(long, value_name = "K", value_parser = num, allow_hyphen_values = true)]
    pub k_pto: Option<Num>,

    /// Torque limit τ_max of `saturated`, N m, > 0.
    #[arg(long, value_name = "NM", value_parser = num, allow_hyphen_values = true)]
    pub max_torque: Option<Num>,

    /// Power rating P_max of `rated`, W, > 0.
    #[arg(long, value_name = "W", value_parser = num, allow_hyphen_values = true)]
    pub max_power: Option<Num>,

    /// Coulomb torque τ_C of `coulomb`, N m, > 0.
    #[arg(long, value_name = "NM", value_parser = num, allow_hyphen_values = true)]
    pub coulomb_torque: Option<Num>,

    /// The rate ω_C over which `coulomb` smooths its sign, rad/s, > 0 [default: 1e-3].
    #[arg(long, value_name = "RAD_S", value_parser = num, allow_hyphen_values = true)]
    pub coulomb_rate: Option<Num>,

    /// Hold time T_L of `latching`: how long the brake holds ε at each stop, s, > 0.
    #[arg(long, value_name = "S", value_parser = num, allow_hyphen_values = true)]
    pub latch_hold: Option<Num>,

    /// Time T_D of `declutching`: how long the PTO stays disengaged after each stop, s, > 0.
    #[arg(long, value_name = "S", value_parser = num, allow_hyphen_values = true)]
    pub declutch_time: Option<Num>,

    /// Window T_w of `mppt`: how long each c_PTO is held and its mean power measured, s,
    /// > 0 (whole forcing periods measure best).
    #[arg(long, value_name = "S", value_parser = num, allow_hyphen_values = true)]
    pub mppt_window: Option<Num>,

    /// Step Δc of `mppt`: the change of c_PTO after each window, N m s/rad, > 0.
    #[arg(long, value_name = "C", value_parser = num, allow_hyphen_values = true)]
    pub mppt_step: Option<Num>,

    /// Factor F of `mppt`'s step at each reversal of direction, 0 < F ≤ 1 [default: 1, a
    /// fixed step].
    #[arg(long, value_name = "F", value_parser = num, allow_hyphen_values = true)]
    pub mppt_shrink: Option<Num>,
}

/// `--mppt-shrink`: a factor in (0, 1].
fn shrink_factor(n: &Num) -> Result<f64, CliError> {
    match n.value {
        v if v > 0.0 && v <= 1.0 => Ok(v),
        _ => Err(CliError::flag(
            "--mppt-shrink",
            "a factor in (0, 1] (1 keeps the step fixed)",
            &n.text,
        )),
    }
}

/// A checked torque-law choice, before the spec is known.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ControlChoice {
    /// No law flag: the spec's law (the damper when it has none).
    FromSpec,
    /// The law of the flags.
    Given(Control),
}

impl ControlChoice {
    /// The law, with the spec's as the default.
    pub fn or(self, spec: Control) -> Control {
        match self {
            ControlChoice::FromSpec => spec,
            ControlChoice::Given(c) => c,
        }
    }
}

impl PtoLawArgs {
    /// The first law flag given, if any (for the commands and specs that refuse them).
    pub fn given(&self) -> Option<&'static str> {
        if self.pto_law.is_some() {
            return Some("--pto-law");
        }
        self.parameters()
            .into_iter()
            .find_map(|(flag, _, n)| n.map(|_| flag))
    }

    /// Each parameter's flag, the spec's name of its field ([`PtoLawKind::fields`]) and
    /// its value.
    fn parameters(&self) -> [(&'static str, &'static str, Option<&Num>); 10] {
        [
            ("--k-pto", "stiffness", self.k_pto.as_ref()),
            ("--max-torque", "max_torque", self.max_torque.as_ref()),
            ("--max-power", "max_power", self.max_power.as_ref()),
            (
                "--coulomb-torque",
                "coulomb_torque",
                self.coulomb_torque.as_ref(),
            ),
            ("--coulomb-rate", "coulomb_rate", self.coulomb_rate.as_ref()),
            ("--latch-hold", "latch_hold", self.latch_hold.as_ref()),
            (
                "--declutch-time",
                "declutch_time",
                self.declutch_time.as_ref(),
            ),
            ("--mppt-window", "mppt_window", self.mppt_window.as_ref()),
            ("--mppt-step", "mppt_step", self.mppt_step.as_ref()),
            ("--mppt-shrink", "mppt_shrink", self.mppt_shrink.as_ref()),
        ]
    }

    /// Checks the values and that each parameter belongs to the law: a parameter without
    /// `--pto-law`, or one the law does not take, is a usage error naming it.
    pub fn validate(&self) -> Result<ControlChoice, CliError> {
        let Some(law) = self.pto_law else {
            return match self.given() {
                None => Ok(ControlChoice::FromSpec),
                Some(flag) => Err(CliError::flag(
                    flag,
                    "--pto-law naming the law it belongs to",
                    "no --pto-law",
                )),
            };
        };
        let (_, takes) = law.fields();
        let name = law.name();
        for (flag, field, n) in self.parameters() {
            if n.is_some() && !takes.contains(&field) {
                return Err(CliError::flag(
                    flag,
                    &format!("only the parameters of --pto-law {name}"),
                    &format!("{flag} with --pto-law {name}"),
                ));
            }
        }
        let stiffness = match &self.k_pto {
            Some(n) => finite("--k-pto", n, "a finite stiffness (N m/rad)")?,
            None => 0.0,
        };
        let control = match law {
            PtoLawKind::Damper => Control::Damper,
            PtoLawKind::SpringDamper => Control::SpringDamper {
                stiffness: required("--k-pto", name, self.k_pto.as_ref(), |n| {
                    finite("--k-pto", n, "a finite stiffness (N m/rad)")
                })?,
            },
            PtoLawKind::Saturated => Control::Saturated {
                stiffness,
                max_torque: required("--max-torque", name, self.max_torque.as_ref(), |n| {
                    positive("--max-torque", n, "a torque > 0 (N m)")
                })?,
            },
            PtoLawKind::Rated => Control::Rated {
                stiffness,
                max_power: required("--max-power", name, self.max_power.as_ref(), |n| {
                    positive("--max-power", n, "a power > 0 (W)")
                })?,
            },
            PtoLawKind::Coulomb => Control::Coulomb {
                torque: required(
                    "--coulomb-torque",
                    name,
                    self.coulomb_torque.as_ref(),
                    |n| positive("--coulomb-torque", n, "a torque > 0 (N m)"),
                )?,
                rate_scale: match &self.coulomb_rate {
                    Some(n) => positive("--coulomb-rate", n, "a rate > 0 (rad/s)")?,
                    None => DEFAULT_COULOMB_RATE,
                },
            },
            PtoLawKind::Latching => Control::Latching {
                hold: required("--latch-hold", name, self.latch_hold.as_ref(), |n| {
                    positive("--latch-hold", n, "a hold time > 0 (s)")
                })?,
                latched: false,
            },
            PtoLawKind::Declutching => Control::Declutching {
                duration: required("--declutch-time", name, self.declutch_time.as_ref(), |n| {
                    positive("--declutch-time", n, "a time > 0 (s)")
                })?,
                declutched: false,
            },
            PtoLawKind::Mppt => Control::Mppt {
                window: required("--mppt-window", name, self.mppt_window.as_ref(), |n| {
                    positive("--mppt-window", n, "a window > 0 (s)")
                })?,
                step: required("--mppt-step", name, self.mppt_step.as_ref(), |n| {
                    positive("--mppt-step", n, "a step > 0 (N m s/rad)")
                })?,
                shrink: match self.mppt_shrink.as_ref() {
                    None => 1.0,
                    Some(n) => shrink_factor(n)?,
                },
            },
        };
        Ok(ControlChoice::Given(control))
    }
}

fn required(
    flag: &str,
    law: &str,
    n: Option<&Num>,
    check: impl FnOnce(&Num) -> Result<f64, CliError>,
) -> Result<f64, CliError> {
    match n {
        Some(n) => check(n),
        None => Err(CliError::Usage(format!(
            "{flag}: expected a value with --pto-law {law}, found none"
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn n(s: &str) -> Option<Num> {
        Some(num(s).unwrap())
    }

    #[test]
    fn laws_and_their_parameters() {
        let a = PtoLawArgs {
            pto_law: Some(PtoLawKind::Saturated),
            k_pto: n("-2e4"),
            max_torque: n("5000"),
            ..PtoLawArgs::default()
        };
        assert_eq!(
            a.validate().unwrap(),
            ControlChoice::Given(Control::Saturated {
                stiffness: -2e4,
                max_torque: 5000.0
            })
        );
        let c = PtoLawArgs {
            pto_law: Some(PtoLawKind::Coulomb),
            coulomb_torque: n("300"),
            ..PtoLawArgs::default()
        };
        assert_eq!(
            c.validate().unwrap(),
            ControlChoice::Given(Control::Coulomb {
                torque: 300.0,
                rate_scale: DEFAULT_COULOMB_RATE
            })
        );
        assert_eq!(
            PtoLawArgs::default().validate().unwrap(),
            ControlChoice::FromSpec
        );
    }

    #[test]
    fn bad_combinations_name_the_flag() {
        let err = |a: PtoLawArgs| match a.validate().unwrap_err() {
            CliError::Usage(m) => m,
            CliError::Run(m) => panic!("a usage error expected, found a run error: {m}"),
        };
        let e = err(PtoLawArgs {
            k_pto: n("1"),
            ..PtoLawArgs::default()
        });
        assert!(e.starts_with("--k-pto: expected --pto-law"), "{e}");
        let e = err(PtoLawArgs {
            pto_law: Some(PtoLawKind::Damper),
            max_power: n("1"),
            ..PtoLawArgs::default()
        });
        assert!(e.contains("--max-power with --pto-law damper"), "{e}");
        let e = err(PtoLawArgs {
            pto_law: Some(PtoLawKind::SpringDamper),
            ..PtoLawArgs::default()
        });
        assert_eq!(
            e,
            "--k-pto: expected a value with --pto-law spring-damper, found none"
        );
        let e = err(PtoLawArgs {
            pto_law: Some(PtoLawKind::Saturated),
            max_torque: n("-1"),
            ..PtoLawArgs::default()
        });
        assert_eq!(e, "--max-torque: expected a torque > 0 (N m), found -1");
        let e = err(PtoLawArgs {
            pto_law: Some(PtoLawKind::Latching),
            ..PtoLawArgs::default()
        });
        assert_eq!(
            e,
            "--latch-hold: expected a value with --pto-law latching, found none"
        );
        let e = err(PtoLawArgs {
            pto_law: Some(PtoLawKind::Declutching),
            declutch_time: n("0"),
            ..PtoLawArgs::default()
        });
        assert_eq!(e, "--declutch-time: expected a time > 0 (s), found 0");
        let e = err(PtoLawArgs {
            pto_law: Some(PtoLawKind::Declutching),
            latch_hold: n("1"),
            ..PtoLawArgs::default()
        });
        assert!(e.contains("--latch-hold with --pto-law declutching"), "{e}");
        let e = err(PtoLawArgs {
            pto_law: Some(PtoLawKind::Mppt),
            mppt_window: n("10"),
            ..PtoLawArgs::default()
        });
        assert_eq!(
            e,
            "--mppt-step: expected a value with --pto-law mppt, found none"
        );
        let e = err(PtoLawArgs {
            pto_law: Some(PtoLawKind::Mppt),
            mppt_window: n("-1"),
            mppt_step: n("100"),
            mppt_shrink: None,
            ..PtoLawArgs::default()
        });
        assert_eq!(e, "--mppt-window: expected a window > 0 (s), found -1");
    }

    #[test]
    fn latching_and_declutching_take_their_times() {
        let a = PtoLawArgs {
            pto_law: Some(PtoLawKind::Latching),
            latch_hold: n("0.4"),
            ..PtoLawArgs::default()
        };
        assert_eq!(
            a.validate().unwrap(),
            ControlChoice::Given(Control::Latching {
                hold: 0.4,
                latched: false
            })
        );
        let d = PtoLawArgs {
            pto_law: Some(PtoLawKind::Declutching),
            declutch_time: n("1.5"),
            ..PtoLawArgs::default()
        };
        assert_eq!(
            d.validate().unwrap(),
            ControlChoice::Given(Control::Declutching {
                duration: 1.5,
                declutched: false
            })
        );
    }
}
