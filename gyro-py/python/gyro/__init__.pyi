"""Type stubs of the Python package gyro (see the docstrings in __init__.py)."""

import os
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "Spec",
    "SpecError",
    "RunError",
    "Run",
    "StudyResult",
    "PowerMap",
    "ChirpMap",
    "SweepPto",
    "simulate",
    "regime",
    "attractors",
    "continuation",
    "optimize",
    "heading_sweep",
    "sweep_pto",
    "chirp_map",
    "power_map",
    "cases",
    "run_cases",
    "merge",
    "__version__",
]

__version__: str

_SpecLike = Union[None, "Spec", str, os.PathLike[str]]
_Pair = Union[None, str, Tuple[float, float], Sequence[float]]
_List = Union[None, str, float, Sequence[float]]

class SpecError(ValueError):
    """A spec that cannot be read or is invalid."""

    path: str
    line: Optional[int]
    column: Optional[int]
    field: str
    message: str

class RunError(RuntimeError):
    """A run that failed (exit status 1 of the command line)."""

@final
class Spec:
    """A spec, read and validated."""

    @staticmethod
    def default() -> Spec: ...
    @staticmethod
    def load(path: Union[str, os.PathLike[str]]) -> Spec: ...
    @staticmethod
    def from_toml(text: str, name: str = "<string>") -> Spec: ...
    @property
    def path(self) -> str: ...
    @property
    def sha256(self) -> str: ...
    @property
    def coordinates(self) -> List[str]: ...
    @property
    def single_gimbal(self) -> bool: ...
    @property
    def from_file(self) -> bool: ...

class Run:
    """One run: a numpy array per CSV column, and the JSON summary."""

    summary: Dict[str, Any]
    columns: Tuple[str, ...]
    t: npt.NDArray[np.float64]
    eps: npt.NDArray[np.float64]
    eps_dot: npt.NDArray[np.float64]
    power_w: npt.NDArray[np.float64]
    roll: npt.NDArray[np.float64]
    pitch: npt.NDArray[np.float64]
    yaw: npt.NDArray[np.float64]
    c_pto: npt.NDArray[np.float64]
    def __init__(self, summary: Dict[str, Any], names: Sequence[str], arrays: Sequence[Any]) -> None: ...
    def __getattr__(self, name: str) -> npt.NDArray[np.float64]: ...
    def __getitem__(self, name: str) -> npt.NDArray[np.float64]: ...
    def __len__(self) -> int: ...
    def to_pandas(self) -> Any: ...

class StudyResult(Dict[str, Any]): ...

class PowerMap(StudyResult):
    def to_xarray(self) -> Any: ...

class ChirpMap(StudyResult):
    def to_xarray(self) -> Any: ...

class SweepPto(StudyResult):
    def to_xarray(self) -> Any: ...

def simulate(
    spec: _SpecLike = None,
    *,
    roll_deg: Optional[float] = None,
    pitch_deg: Optional[float] = None,
    yaw_deg: Optional[float] = None,
    period: Optional[float] = None,
    chirp: Optional[str] = None,
    period_range: _Pair = None,
    sweep: Optional[str] = None,
    c_pto: Optional[float] = None,
    c_pto_ramp: _Pair = None,
    pto_law: Optional[str] = None,
    k_pto: Optional[float] = None,
    max_torque: Optional[float] = None,
    max_power: Optional[float] = None,
    coulomb_torque: Optional[float] = None,
    coulomb_rate: Optional[float] = None,
    latch_hold: Optional[float] = None,
    declutch_time: Optional[float] = None,
    mppt_window: Optional[float] = None,
    mppt_step: Optional[float] = None,
    duration: Optional[float] = None,
    dt_out: Optional[float] = None,
    eps0: Optional[float] = None,
    eps_dot0: Optional[float] = None,
    coordinate: Optional[str] = None,
    q0: Optional[Mapping[str, float]] = None,
    wave_moment: Optional[Mapping[str, float]] = None,
    waves: Optional[str] = None,
    wave_height: Optional[float] = None,
    heading: Optional[float] = None,
    hs: Optional[float] = None,
    tp: Optional[float] = None,
    gamma: Optional[float] = None,
    spreading: Optional[float] = None,
    seed: Optional[int] = None,
    components: Optional[int] = None,
    integrator: Optional[str] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    step: Optional[float] = None,
    max_steps: Optional[int] = None,
    model: Optional[str] = None,
) -> Run: ...
def regime(
    spec: _SpecLike = None,
    *,
    roll_deg: Optional[float] = None,
    pitch_deg: Optional[float] = None,
    yaw_deg: Optional[float] = None,
    period: Optional[float] = None,
    c_pto: Optional[float] = None,
    transient_periods: Optional[int] = None,
    window_periods: Optional[int] = None,
    lyapunov_periods: Optional[int] = None,
    coordinate: Optional[str] = None,
    q0: Optional[Mapping[str, float]] = None,
    wave_moment: Optional[Mapping[str, float]] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    model: Optional[str] = None,
) -> StudyResult: ...
def attractors(
    spec: _SpecLike = None,
    *,
    roll_deg: Optional[float] = None,
    pitch_deg: Optional[float] = None,
    yaw_deg: Optional[float] = None,
    period: Optional[float] = None,
    c_pto: Optional[float] = None,
    samples: Optional[int] = None,
    seed: Optional[int] = None,
    eps0_range: Union[None, str, Sequence[float]] = None,
    eps_dot0_range: Union[None, str, Sequence[float]] = None,
    transient_periods: Optional[int] = None,
    window_periods: Optional[int] = None,
    lyapunov_periods: Optional[int] = None,
    coordinate: Optional[str] = None,
    q0: Optional[Mapping[str, float]] = None,
    wave_moment: Optional[Mapping[str, float]] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    model: Optional[str] = None,
) -> StudyResult: ...
def continuation(
    spec: _SpecLike = None,
    *,
    from_: float,
    to: float,
    param: Optional[str] = None,
    roll_deg: Optional[float] = None,
    pitch_deg: Optional[float] = None,
    yaw_deg: Optional[float] = None,
    period: Optional[float] = None,
    c_pto: Optional[float] = None,
    from_state: Union[None, str, Sequence[float]] = None,
    from_largest_basin: Optional[bool] = None,
    subharmonic: Optional[int] = None,
    transient_periods: Optional[int] = None,
    max_branches: Optional[int] = None,
    model: Optional[str] = None,
) -> StudyResult: ...
def optimize(
    spec: _SpecLike = None,
    *,
    vary: Union[str, Sequence[str], Mapping[str, Sequence[float]]],
    sea: Union[None, str, "os.PathLike[str]"] = None,
    objective: Optional[str] = None,
    margin_delta: Optional[float] = None,
    basin_samples: Optional[int] = None,
    basin_seed: Optional[int] = None,
    hs_deg: Optional[float] = None,
    tp: Optional[float] = None,
    gamma: Optional[float] = None,
    seeds: Optional[int] = None,
    first_seed: Optional[int] = None,
    kappa: Optional[float] = None,
    waves: Optional[str] = None,
    wave_height: Optional[float] = None,
    heading: Optional[float] = None,
    hs: Optional[float] = None,
    spreading: Optional[float] = None,
    seed: Optional[int] = None,
    components: Optional[int] = None,
    roll_deg: Optional[float] = None,
    pitch_deg: Optional[float] = None,
    yaw_deg: Optional[float] = None,
    period: Optional[float] = None,
    c_pto: Optional[float] = None,
    pto_law: Optional[str] = None,
    k_pto: Optional[float] = None,
    max_torque: Optional[float] = None,
    max_power: Optional[float] = None,
    coulomb_torque: Optional[float] = None,
    coulomb_rate: Optional[float] = None,
    latch_hold: Optional[float] = None,
    declutch_time: Optional[float] = None,
    mppt_window: Optional[float] = None,
    mppt_step: Optional[float] = None,
    transient_periods: Optional[int] = None,
    window_periods: Optional[int] = None,
    scan: Optional[int] = None,
    max_iters: Optional[int] = None,
    tolerance: Optional[float] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    model: Optional[str] = None,
) -> StudyResult: ...
def heading_sweep(
    spec: _SpecLike = None,
    *,
    headings: Union[None, str, float, Sequence[float]] = None,
    pitch_deg: Optional[float] = None,
    period: Optional[float] = None,
    waves: Optional[str] = None,
    wave_height: Optional[float] = None,
    hs: Optional[float] = None,
    tp: Optional[float] = None,
    gamma: Optional[float] = None,
    spreading: Optional[float] = None,
    seed: Optional[int] = None,
    components: Optional[int] = None,
    duration: Optional[float] = None,
    transient: Optional[float] = None,
    c_pto: Optional[float] = None,
    coordinate: Optional[str] = None,
    q0: Optional[Mapping[str, float]] = None,
    wave_moment: Optional[Mapping[str, float]] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    model: Optional[str] = None,
) -> StudyResult: ...
def sweep_pto(
    spec: _SpecLike = None,
    *,
    roll_deg: Optional[float] = None,
    pitch_deg: Optional[float] = None,
    yaw_deg: Optional[float] = None,
    period: Optional[float] = None,
    c_range: _Pair = None,
    steps: Optional[int] = None,
    ramp: Optional[bool] = None,
    ramp_periods: Optional[int] = None,
    transient_periods: Optional[int] = None,
    window_periods: Optional[int] = None,
    lyapunov_periods: Optional[int] = None,
    coordinate: Optional[str] = None,
    q0: Optional[Mapping[str, float]] = None,
    wave_moment: Optional[Mapping[str, float]] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    model: Optional[str] = None,
) -> SweepPto: ...
def chirp_map(
    spec: _SpecLike = None,
    *,
    amplitudes_deg: _List = None,
    direction: Optional[str] = None,
    period_range: _Pair = None,
    sweep: Optional[str] = None,
    duration: Optional[float] = None,
    window_cycles: Optional[int] = None,
    c_pto: Optional[float] = None,
    series: Optional[bool] = None,
    coordinate: Optional[str] = None,
    q0: Optional[Mapping[str, float]] = None,
    wave_moment: Optional[Mapping[str, float]] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    model: Optional[str] = None,
) -> ChirpMap: ...
def power_map(
    spec: _SpecLike = None,
    *,
    periods: _List = None,
    amplitudes_deg: _List = None,
    waves: Optional[str] = None,
    wave_heights: _List = None,
    heading: Optional[float] = None,
    c_max: Optional[float] = None,
    ramp_periods: Optional[int] = None,
    coordinate: Optional[str] = None,
    q0: Optional[Mapping[str, float]] = None,
    wave_moment: Optional[Mapping[str, float]] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    model: Optional[str] = None,
) -> PowerMap: ...
def cases(study: str, spec: _SpecLike = None, **flags: Any) -> List[Dict[str, Any]]: ...
def run_cases(case_list: Iterable[Mapping[str, Any]]) -> List[Dict[str, Any]]: ...
def merge(results: Iterable[Mapping[str, Any]], study: Optional[str] = None) -> StudyResult: ...
