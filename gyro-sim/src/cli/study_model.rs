//! The model a study runs: one gimbal's equations (with their Jacobian for the Lyapunov
//! exponent), or a chosen coordinate of a generated multi-body model (docs/cli.md §2.2).
//!
//! A study of a tree applies its c_PTO to every joint's PTO and reports the chosen
//! coordinate's absorbed power; `--q0` sets the other coordinates' initial values and
//! `--wave-moment` drives the free rotations at each case's forcing period.

use gyro_engine::equations::{Jacobian, ModelKind};
use gyro_engine::model::{Dynamics, TreeVisitor};
use gyro_engine::provenance::{Provenance, SpecSource};
use gyro_engine::simulate::{DynCoordinate, StudyModel, TreeCoordinate};
use model_spec::{Rotation, Spec};

use super::CliError;
use super::args::{SpecArgs, TreeArgs};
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

/// Reads the spec and loads its study model; `harmonic` says whether the study's
/// excitation is harmonic (wave moments need it).
pub fn load_study(
    spec: &SpecArgs,
    tree: &TreeArgs,
    harmonic: bool,
) -> Result<StudyLoaded, CliError> {
    let read = spec.read()?;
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
