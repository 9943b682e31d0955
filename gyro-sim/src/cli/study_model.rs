//! The model a study runs: one gimbal's equations (with their Jacobian for the Lyapunov
//! exponent), or a chosen coordinate of a generated multi-body model (docs/cli.md §2.2).
//!
//! A study of a tree applies its c_PTO to every joint's PTO and reports the chosen
//! coordinate's absorbed power; `--q0` sets the other coordinates' initial values and
//! `--wave-moment` drives the free rotations at each case's forcing period. A hull with
//! BEM data is run in regular waves of the wave flags at each case's period
//! ([`HullCoordinate`]), for the studies of one harmonic case that take them.

use gyro_engine::equations::{Jacobian, ModelKind};
use gyro_engine::hull::HullHydro;
use gyro_engine::hull::coordinate::HullCoordinate;
use gyro_engine::hull::run::HULL_STATES;
use gyro_engine::hull::waves::WaveField;
use gyro_engine::model::{Dynamics, TreeVisitor};
use gyro_engine::output::WavesSummary;
use gyro_engine::provenance::{Provenance, SpecSource};
use gyro_engine::simulate::{DynCoordinate, StudyModel, TreeCoordinate};
use model_spec::{Rotation, Spec};

use super::CliError;
use super::args::{ReadSpec, SpecArgs, TreeArgs, WaveArgs};
use super::simulate_hull::{is_hull, load_hydro};
use super::simulate_tree::{
    TreeSetup, free_rotations, refuse_on_one_gimbal, require_full, visit_model,
};

/// A study's model, loaded.
pub struct StudyLoaded {
    /// The model, seen through one coordinate.
    pub model: StudyModel,
    /// The generated Jacobian, for one gimbal's full model only.
    pub jacobian: Option<Jacobian>,
    /// The spec's name in messages and outputs.
    pub origin: String,
    /// Where the spec came from.
    pub source: SpecSource,
    /// The spec's default c_PTO: its gimbal's damping, or the chosen joint's.
    pub default_c_pto: f64,
    /// The free platform rotations (their prescribed amplitudes are 0).
    pub free: Vec<Rotation>,
    /// The chosen coordinate's name, for a tree.
    pub coordinate: Option<String>,
    /// For a hull with BEM data: its regular waves (at the case's period).
    pub sea: Option<WavesSummary>,
}

impl StudyLoaded {
    /// The provenance of a result computed with this model by this process.
    pub fn provenance(&self) -> Provenance {
        super::provenance(
            self.source.clone(),
            self.model.name(),
            self.model.flavour_name(),
        )
    }

    /// Refuses a spec whose pitch is free, for the studies that prescribe pitch.
    pub fn require_prescribed_pitch(&self, command: &str) -> Result<(), CliError> {
        if self.free.contains(&Rotation::Pitch) {
            return Err(CliError::Usage(format!(
                "{command}: expected a spec whose pitch is prescribed (it sweeps pitch \
                 amplitudes), found {}, whose hull pitches freely",
                self.origin
            )));
        }
        Ok(())
    }
}

/// The sea a study of one harmonic case puts a hull with BEM data in: the wave flags,
/// and the case's period.
#[derive(Clone, Copy)]
pub struct HullSea<'a> {
    /// `--waves regular --wave-height --heading`.
    pub waves: &'a WaveArgs,
    /// The case's period, s.
    pub period: f64,
}

/// Reads the spec and loads its study model; `harmonic` says whether the study's
/// excitation is harmonic (wave moments need it). A hull with BEM data is refused: the
/// `command` takes no waves.
pub fn load_study(
    spec: &SpecArgs,
    tree: &TreeArgs,
    harmonic: bool,
    command: &str,
) -> Result<StudyLoaded, CliError> {
    load_study_in(spec, tree, harmonic, command, None)
}

/// [`load_study`] for a study that puts a hull with BEM data in `sea` (`None`: it takes
/// no hull). Wave flags on a spec without BEM data are exit 2 naming the flag.
pub fn load_study_in(
    spec: &SpecArgs,
    tree: &TreeArgs,
    harmonic: bool,
    command: &str,
    sea: Option<HullSea<'_>>,
) -> Result<StudyLoaded, CliError> {
    let read = spec.read()?;
    if is_hull(&read.spec) {
        return match sea {
            Some(sea) => load_hull(spec.model, tree, read, command, sea),
            None => Err(CliError::Usage(format!(
                "{command}: expected a spec without BEM data ([platform.hull.hydro]), found {}, a hull with BEM data (simulate, regime, sweep-pto, power-map and heading-sweep take its --waves)",
                read.origin
            ))),
        };
    }
    if let Some(flag) = sea.and_then(|s| s.waves.given()) {
        return Err(CliError::Usage(format!(
            "{flag}: expected a hull with BEM data ([platform.hull.hydro]), found {}, whose platform motion is prescribed or driven by --wave-moment",
            read.origin
        )));
    }
    if read.spec.is_single_gimbal() {
        refuse_on_one_gimbal(tree, &read)?;
        let jacobian = match spec.model {
            ModelKind::Full => Some(
                Jacobian::new(&read.spec, &read.origin)
                    .map_err(|e| CliError::Usage(e.to_string()))?,
            ),
            _ => None,
        };
        let loaded = read.one_coordinate(spec.model)?;
        return Ok(StudyLoaded {
            model: StudyModel::One(loaded.equations),
            jacobian,
            origin: loaded.origin,
            source: loaded.source,
            default_c_pto: loaded.gimbal.damping,
            free: Vec::new(),
            coordinate: None,
            sea: None,
        });
    }
    require_full(spec.model, &read)?;
    let setup = TreeSetup::new(&read.spec, tree, [0.0, 0.0], harmonic)?;
    let model = visit_model(spec.model, &read, Build { setup: &setup })?;
    Ok(StudyLoaded {
        model: StudyModel::Tree(model),
        jacobian: None,
        default_c_pto: chosen_damping(&read.spec, &setup),
        free: free_rotations(&read.spec),
        coordinate: Some(setup.coordinates[setup.chosen].name.clone()),
        origin: read.origin,
        source: read.source,
        sea: None,
    })
}

/// A hull with BEM data in regular waves of `sea` (JONSWAP is refused: a study of one
/// harmonic case), seen through the chosen coordinate.
fn load_hull(
    model: ModelKind,
    tree: &TreeArgs,
    read: ReadSpec,
    command: &str,
    sea: HullSea<'_>,
) -> Result<StudyLoaded, CliError> {
    let hydro = hull_hydro(model, tree, &read, command, sea.waves)?;
    let built = sea.waves.build(sea.period, band(&hydro))?;
    let setup = TreeSetup::new(&read.spec, tree, [0.0, 0.0], false)?;
    hull_in(model, &read, &setup, hydro, built.summary)
}

/// A hull with BEM data, one model per wave height: `heights[j]`'s is the hull in regular
/// waves of that height and `waves`'s heading (`--waves` and `--heading` only are read
/// from it), at every period of `periods` (each within the data's frequencies, or exit 2
/// naming `periods_flag`). The spec is read once, its files loaded and fitted once.
pub fn load_hull_heights(
    spec: &SpecArgs,
    tree: &TreeArgs,
    command: &str,
    waves: &WaveArgs,
    heights: &[f64],
    (periods_flag, periods): (&str, &[f64]),
) -> Result<Vec<StudyLoaded>, CliError> {
    let read = spec.read()?;
    let hydro = hull_hydro(spec.model, tree, &read, command, waves)?;
    let band = band(&hydro);
    for &t in periods {
        super::args::in_band(periods_flag, std::f64::consts::TAU / t, band)?;
    }
    let setup = TreeSetup::new(&read.spec, tree, [0.0, 0.0], false)?;
    let first = periods.first().copied().unwrap_or(std::f64::consts::TAU);
    heights
        .iter()
        .map(|&h| {
            let at = WaveArgs {
                wave_height: Some(super::args::Num {
                    value: h,
                    text: h.to_string(),
                }),
                waves: waves.waves.clone(),
                heading: waves.heading.clone(),
                ..WaveArgs::default()
            };
            let built = at.build(first, band)?;
            // A heading the data does not cover fails here, not in the first case's run.
            WaveField::new(&built.sea, &hydro)
                .map_err(|e| CliError::Usage(format!("--heading: {e}")))?;
            hull_in(spec.model, &read, &setup, hydro.clone(), built.summary)
        })
        .collect()
}

/// The checks of a hull study's flags (the full model, regular waves, no
/// `--wave-moment`), then its BEM data loaded and fitted.
fn hull_hydro(
    model: ModelKind,
    tree: &TreeArgs,
    read: &ReadSpec,
    command: &str,
    waves: &WaveArgs,
) -> Result<HullHydro, CliError> {
    require_full(model, read)?;
    if waves.waves.as_deref() == Some("jonswap") {
        return Err(CliError::Usage(format!(
            "--waves: expected regular for {command} (the steady state of one harmonic case), found jonswap"
        )));
    }
    if !tree.wave_moment.is_empty() {
        return Err(CliError::Usage(format!(
            "--wave-moment: expected --waves for {}, a hull with BEM data (the wave moments come from its files), found --wave-moment",
            read.origin
        )));
    }
    load_hydro(read)
}

/// The BEM data's frequencies, rad/s.
fn band(hydro: &HullHydro) -> (f64, f64) {
    let w = &hydro.rotations[0].omega;
    (w[0], w[w.len() - 1])
}

/// The hull in the regular waves of `summary`, seen through the chosen coordinate.
fn hull_in(
    model: ModelKind,
    read: &ReadSpec,
    setup: &TreeSetup,
    hydro: HullHydro,
    summary: WavesSummary,
) -> Result<StudyLoaded, CliError> {
    let visit = BuildHull {
        setup,
        hydro,
        height: summary.height_m,
        heading_deg: summary.heading_deg,
    };
    let coordinate = visit_model(model, read, visit)?;
    Ok(StudyLoaded {
        model: StudyModel::Tree(coordinate),
        jacobian: None,
        default_c_pto: chosen_damping(&read.spec, setup),
        free: free_rotations(&read.spec),
        coordinate: Some(setup.coordinates[setup.chosen].name.clone()),
        origin: read.origin.clone(),
        source: read.source.clone(),
        sea: Some(summary),
    })
}

/// The chosen joint's default damping (the first joint's when a rotation is chosen).
fn chosen_damping(spec: &Spec, setup: &TreeSetup) -> f64 {
    let name = &setup.coordinates[setup.chosen].name;
    spec.joint
        .iter()
        .find(|j| &j.name == name)
        .or_else(|| spec.joint.iter().find(|j| !j.locked))
        .map_or(0.0, |j| j.damping)
}

/// Boxes the generated model of the spec's structure, seen through the chosen coordinate.
struct Build<'a> {
    setup: &'a TreeSetup,
}

impl TreeVisitor for Build<'_> {
    type Output = Box<dyn DynCoordinate>;

    fn visit<const N: usize, const S: usize, D>(
        self,
        model: &D,
        ptos: usize,
        _waves: usize,
        _locked: usize,
    ) -> Self::Output
    where
        D: Dynamics<N> + Clone + Send + Sync + 'static,
    {
        let s = self.setup;
        Box::new(TreeCoordinate::<D, N, S> {
            model: model.clone(),
            k: s.chosen,
            base: std::array::from_fn(|i| if i < N { s.q0[i] } else { s.q_dot0[i - N] }),
            ptos,
            wave_amplitude: s.wave_amplitude.clone(),
            locked: s.locked.clone(),
        })
    }
}

/// Boxes the generated model of a hull's structure with its BEM data, seen through the
/// chosen coordinate.
struct BuildHull<'a> {
    setup: &'a TreeSetup,
    hydro: HullHydro,
    height: f64,
    heading_deg: f64,
}

/// The smaller state a hull run can take (as `simulate`'s).
const SMALL_STATES: usize = 16;

impl TreeVisitor for BuildHull<'_> {
    type Output = Box<dyn DynCoordinate>;

    fn visit<const N: usize, const S: usize, D>(
        self,
        model: &D,
        _ptos: usize,
        _waves: usize,
        _locked: usize,
    ) -> Self::Output
    where
        D: Dynamics<N> + Clone + Send + Sync + 'static,
    {
        let s = self.setup;
        let base: Vec<f64> = s.q0.iter().chain(&s.q_dot0).copied().collect();
        if 2 * N + self.hydro.states() <= SMALL_STATES {
            Box::new(HullCoordinate::<D, N, SMALL_STATES> {
                model: model.clone(),
                hydro: self.hydro,
                height: self.height,
                heading_deg: self.heading_deg,
                k: s.chosen,
                base,
                locked: s.locked.clone(),
            })
        } else {
            Box::new(HullCoordinate::<D, N, HULL_STATES> {
                model: model.clone(),
                hydro: self.hydro,
                height: self.height,
                heading_deg: self.heading_deg,
                k: s.chosen,
                base,
                locked: s.locked.clone(),
            })
        }
    }
}
