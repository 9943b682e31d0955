"""gyro: gyroscopic wave-energy harvesters from Python.

The command line's runs and studies (``gyro-sim``, docs/cli.md) as functions: every
keyword is the flag of the same name (``pitch_deg`` is ``--pitch-deg``), with the same
default and the same checks; a bad value raises ``ValueError`` naming the keyword. A
keyword left at ``None`` takes the command line's default.

>>> import gyro
>>> run = gyro.simulate(pitch_deg=8, period=5, c_pto=4000, duration=300)
>>> run.eps_dot[-1], run.summary["mean_power_w"]
>>> gyro.power_map(periods="4:6:1", amplitudes_deg="6,8").to_xarray()

``simulate`` returns a :class:`Run` (numpy arrays named as the CSV's columns, and the
summary ``--json`` prints); ``regime``, ``attractors``, ``continuation``, ``optimize``,
``heading_sweep``, ``sweep_pto``, ``chirp_map`` and ``power_map`` return the dict ``--json`` prints (the maps with ``to_xarray()``). ``cases``,
``run_cases`` and ``merge`` are the case lists of ``gyro-sim cases``, ``run-cases`` and
``merge``; :mod:`gyro.dask` runs them on a Dask cluster.

Runs release the GIL; Ctrl-C interrupts a run and raises ``KeyboardInterrupt``.
"""

from __future__ import annotations

import json as _json
import numbers as _numbers
import os as _os
from typing import (
    TYPE_CHECKING,
    Annotated,
    Any,
    Dict,
    Iterable,
    List,
    Mapping,
    Optional,
    Sequence,
    Tuple,
    TypedDict,
    Union,
    get_type_hints,
)

from . import _gyro
from ._gyro import RunError, Spec, SpecError, __version__

if TYPE_CHECKING:
    import numpy as np
    import numpy.typing as npt
    from typing_extensions import Unpack

# What names a spec: a Spec, a path to a spec file, or None for the embedded default.
_SpecLike = Union[None, Spec, str, "_os.PathLike[str]"]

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

_PROG = "gyro-sim"

# The kinds of flag values: how a Python value becomes the flag's text (`_values`). Each
# keyword group below is a TypedDict, the keywords' types for a type checker (the
# functions take `**flags: Unpack[...]`) and, through the kind each `Annotated` carries,
# the table `_argv` turns keywords into flags with: one definition of each group, as the
# command line's flag groups (gyro-sim/src/cli/args.rs).
_NUM, _COUNT, _PAIR, _LIST, _TEXT, _SWITCH, _NAMED, _STATE, _BOUNDS = range(9)

_Num = Annotated[Optional[float], _NUM]
_Count = Annotated[Optional[int], _COUNT]
_Pair = Annotated[Union[None, str, Tuple[float, float], Sequence[float]], _PAIR]
_List = Annotated[Union[None, str, float, Sequence[float]], _LIST]
_Text = Annotated[Optional[str], _TEXT]
_Switch = Annotated[Optional[bool], _SWITCH]
_Named = Annotated[Optional[Mapping[str, float]], _NAMED]
_State = Annotated[Union[None, str, Tuple[float, float], Sequence[float]], _STATE]
_Bounds = Annotated[Union[str, Sequence[str], Mapping[str, Sequence[float]]], _BOUNDS]


class _Model(TypedDict, total=False):
    model: _Text


class _Harmonic(TypedDict, total=False):
    roll_deg: _Num
    pitch_deg: _Num
    yaw_deg: _Num
    period: _Num


class _Tree(TypedDict, total=False):
    coordinate: _Text
    q0: _Named
    wave_moment: _Named


class _Tolerances(TypedDict, total=False):
    rtol: _Num
    atol: _Num


class _PtoLaw(TypedDict, total=False):
    c_pto: _Num
    pto_law: _Text
    k_pto: _Num
    max_torque: _Num
    max_power: _Num
    coulomb_torque: _Num
    coulomb_rate: _Num
    latch_hold: _Num
    declutch_time: _Num
    mppt_window: _Num
    mppt_step: _Num
    mppt_shrink: _Num


class _Sea(TypedDict, total=False):
    """A hull's waves in metres (`heading` apart: heading_sweep has `headings`)."""

    waves: _Text
    wave_height: _Num
    hs: _Num
    tp: _Num
    gamma: _Num
    spreading: _Num
    seed: _Count
    components: _Count


class _Steady(TypedDict, total=False):
    transient_periods: _Count
    window_periods: _Count
    lyapunov_periods: _Count


class _Common(_Model, _Tree, _Tolerances, total=False):
    pass


class _SimulateFlags(_Common, _Harmonic, _PtoLaw, _Sea, total=False):
    chirp: _Text
    period_range: _Pair
    sweep: _Text
    c_pto_ramp: _Pair
    duration: _Num
    dt_out: _Num
    eps0: _Num
    eps_dot0: _Num
    heading: _Num
    integrator: _Text
    step: _Num
    max_steps: _Count


class _RegimeFlags(_Common, _Harmonic, _Steady, total=False):
    c_pto: _Num


class _AttractorsFlags(_RegimeFlags, total=False):
    samples: _Count
    seed: _Count
    eps0_range: _Pair
    eps_dot0_range: _Pair


class _ContinuationFlags(_Model, _Harmonic, total=False):
    param: _Text
    c_pto: _Num
    from_state: _State
    from_largest_basin: _Switch
    subharmonic: _Count
    transient_periods: _Count
    max_branches: _Count


class _OptimizeFlags(_Model, _Harmonic, _PtoLaw, _Sea, _Tolerances, total=False):
    objective: _Text
    margin_delta: _Num
    basin_samples: _Count
    basin_seed: _Count
    hs_deg: _Num
    heading: _Num
    seeds: _Count
    first_seed: _Count
    kappa: _Num
    transient_periods: _Count
    window_periods: _Count
    scan: _Count
    max_iters: _Count
    tolerance: _Num


class _HeadingSweepFlags(_Common, _Sea, total=False):
    headings: _List
    pitch_deg: _Num
    period: _Num
    duration: _Num
    transient: _Num
    c_pto: _Num


class _SweepPtoFlags(_Common, _Harmonic, _Steady, total=False):
    c_range: _Pair
    steps: _Count
    ramp: _Switch
    ramp_periods: _Count


class _ChirpMapFlags(_Common, total=False):
    amplitudes_deg: _List
    direction: _Text
    period_range: _Pair
    sweep: _Text
    duration: _Num
    window_cycles: _Count
    c_pto: _Num
    series: _Switch


class _PowerMapFlags(_Common, total=False):
    periods: _List
    amplitudes_deg: _List
    waves: _Text
    wave_heights: _List
    heading: _Num
    c_max: _Num
    ramp_periods: _Count


def _kinds(flags: type) -> Dict[str, int]:
    """The kind of each keyword of a TypedDict of flags (the `Annotated` metadata)."""
    hints = get_type_hints(flags, include_extras=True)
    return {k: h.__metadata__[0] for k, h in hints.items()}


# The keywords `_argv` accepts of each command; the required ones (continuation's range,
# optimize's variables and sea) are the functions' own parameters.
_FLAGS: Dict[str, Dict[str, int]] = {
    "simulate": _kinds(_SimulateFlags),
    "regime": _kinds(_RegimeFlags),
    "attractors": _kinds(_AttractorsFlags),
    "continuation": {**_kinds(_ContinuationFlags), "from_": _NUM, "to": _NUM},
    "optimize": {**_kinds(_OptimizeFlags), "vary": _BOUNDS, "sea": _TEXT},
    "heading-sweep": _kinds(_HeadingSweepFlags),
    "sweep-pto": _kinds(_SweepPtoFlags),
    "chirp-map": _kinds(_ChirpMapFlags),
    "power-map": _kinds(_PowerMapFlags),
}


def _number(keyword: str, v: Any) -> str:
    # The common cases first, by exact type: the ABC checks below cost more than the
    # rest of building a command line.
    t = type(v)
    if t is float:
        return repr(v)
    if t is int or t is str:
        return str(v)
    if isinstance(v, str):
        return v
    if isinstance(v, bool):
        raise TypeError(f"{keyword}: expected a number, found {v!r}")
    if isinstance(v, _numbers.Integral):
        return str(int(v))
    if isinstance(v, _numbers.Real):
        # repr: the shortest text that reads back as the same float.
        return repr(float(v))
    raise TypeError(f"{keyword}: expected a number, found {v!r}")


def _values(keyword: str, kind: int, v: Any) -> List[str]:
    """The flag texts of one keyword's value (several for a repeated flag)."""
    # `from_` is `--from` (`from` is a Python keyword).
    flag = "--" + keyword.rstrip("_").replace("_", "-")
    if kind == _SWITCH:
        if not isinstance(v, bool):
            raise TypeError(f"{keyword}: expected True or False, found {v!r}")
        return [flag] if v else []
    if kind == _NAMED:
        if not isinstance(v, Mapping):
            raise TypeError(f"{keyword}: expected a dict of name to value, found {v!r}")
        return [f"{flag}={k}={_number(keyword, x)}" for k, x in v.items()]
    if kind == _BOUNDS:
        if isinstance(v, Mapping):
            items = []
            for name, b in v.items():
                try:
                    parts = [_number(keyword, x) for x in b]
                except TypeError:
                    raise TypeError(f"{keyword}: expected (lo, hi) or (lo, hi, start) for {name!r}, found {b!r}") from None
                items.append(":".join([str(name)] + parts))
        elif isinstance(v, str):
            items = [v]
        else:
            items = list(v)
        return [f"{flag}={text}" for text in items]
    if kind == _STATE and not isinstance(v, str):
        try:
            a, b = v
        except (TypeError, ValueError):
            raise TypeError(f"{keyword}: expected a state (eps0, eps_dot0), found {v!r}") from None
        text = f"{_number(keyword, a)},{_number(keyword, b)}"
    elif kind == _PAIR and not isinstance(v, str):
        try:
            a, b = v
        except (TypeError, ValueError):
            raise TypeError(f"{keyword}: expected a pair (A, B), found {v!r}") from None
        text = f"{_number(keyword, a)}:{_number(keyword, b)}"
    elif kind == _LIST and not isinstance(v, str):
        if isinstance(v, _numbers.Real):
            v = [v]
        try:
            items = list(v)
        except TypeError:
            raise TypeError(f"{keyword}: expected numbers or a list text like '4:16:1', found {v!r}") from None
        text = ",".join(_number(keyword, x) for x in items)
    elif kind == _TEXT:
        if not isinstance(v, str):
            raise TypeError(f"{keyword}: expected a string, found {v!r}")
        text = v
    elif kind == _COUNT:
        if isinstance(v, bool) or not isinstance(v, (_numbers.Integral, str)):
            raise TypeError(f"{keyword}: expected an integer, found {v!r}")
        text = str(v) if isinstance(v, str) else str(int(v))
    else:
        text = _number(keyword, v)
    return [f"{flag}={text}"]


def _argv(command: str, given: Mapping[str, Any], extra: Sequence[str] = ()) -> List[str]:
    """The gyro-sim command line of ``command`` with the keywords ``given`` (``None``:
    not given, the command's default)."""
    table = _FLAGS[command]
    argv = [_PROG, command]
    for keyword, value in given.items():
        if value is None:
            continue
        if keyword not in table:
            raise TypeError(f"{command.replace('-', '_')}() got an unexpected keyword argument {keyword!r}")
        argv.extend(_values(keyword, table[keyword], value))
    argv.extend(extra)
    return argv


def _study(command: str, spec: _SpecLike, given: Mapping[str, Any]) -> Dict[str, Any]:
    """The dict ``gyro-sim COMMAND --json`` prints."""
    result: Dict[str, Any] = _json.loads(_gyro.study(_spec(spec), _argv(command, given, ["--json"])))
    return result


def _spec(spec: _SpecLike) -> Optional[Spec]:
    if spec is None or isinstance(spec, Spec):
        return spec
    if isinstance(spec, (str, _os.PathLike)):
        return Spec.load(_os.fspath(spec))
    raise TypeError(f"spec: expected a gyro.Spec, a path or None, found {spec!r}")


class Run:
    """One time-domain run: the samples every ``dt_out`` and the summary.

    Every CSV column of ``gyro-sim simulate --out`` is an attribute holding a numpy
    array (``t``, ``eps``, ``eps_dot``, ``power_w``, ``roll``, ``pitch``, ``yaw``,
    ``c_pto``, and for a spec of several coordinates ``q_NAME``, ``q_NAME_dot``,
    ``power_NAME_w``), also by name (``run["eps_dot"]``); ``columns`` lists them in the
    CSV's order. ``summary`` is the dict ``--json`` prints (docs/cli.md §3.3).
    """

    summary: Dict[str, Any]
    columns: Tuple[str, ...]
    # The columns of every run, declared for type checkers (`__getattr__` serves them).
    t: npt.NDArray[np.float64]
    eps: npt.NDArray[np.float64]
    eps_dot: npt.NDArray[np.float64]
    power_w: npt.NDArray[np.float64]
    roll: npt.NDArray[np.float64]
    pitch: npt.NDArray[np.float64]
    yaw: npt.NDArray[np.float64]
    c_pto: npt.NDArray[np.float64]

    def __init__(self, summary: Dict[str, Any], names: Sequence[str], arrays: Sequence[Any]) -> None:
        self.summary = summary
        self.columns = tuple(names)
        self._data: Dict[str, npt.NDArray[np.float64]] = dict(zip(names, arrays))

    def __getattr__(self, name: str) -> npt.NDArray[np.float64]:
        data: Dict[str, npt.NDArray[np.float64]] = self.__dict__.get("_data", {})
        if name in data:
            return data[name]
        raise AttributeError(f"Run has no column {name!r} (columns: {', '.join(self.__dict__.get('columns', ()))})")

    def __getitem__(self, name: str) -> npt.NDArray[np.float64]:
        return self._data[name]

    def __len__(self) -> int:
        return len(self._data["t"]) if self._data else 0

    def __dir__(self) -> List[str]:
        return sorted(set(super().__dir__()) | set(self.columns))

    def __repr__(self) -> str:
        s = self.summary
        return (
            f"gyro.Run({len(self)} samples of {', '.join(self.columns)}; "
            f"mean power {s['mean_power_w']:.6g} W over {s['duration_s']:g} s)"
        )

    def to_pandas(self) -> Any:
        """The samples as a ``pandas.DataFrame``, the columns of the CSV (what
        ``pandas.read_csv`` makes of ``gyro-sim simulate --out``). Needs pandas."""
        import pandas  # type: ignore[import-untyped,unused-ignore]

        return pandas.DataFrame({n: self._data[n] for n in self.columns}, columns=list(self.columns))


class StudyResult(Dict[str, Any]):
    """The dict a study's ``--json`` prints (docs/cli.md §4–§7)."""


class PowerMap(StudyResult):
    """``power_map``'s result: the dict of ``gyro-sim power-map --json``."""

    def to_xarray(self) -> Any:
        """The map as an ``xarray.Dataset`` over ``period_s`` × ``amplitude_deg`` (a hull's:
        × ``wave_height_m``): ``best_mean_power_w`` (W) and ``optimal_c_pto`` (N m s/rad).
        Needs xarray."""
        import numpy
        import xarray

        periods = list(self["periods_s"])
        axis, unit = ("wave_height_m", "m") if "wave_heights_m" in self else ("amplitude_deg", "deg")
        key = "wave_heights_m" if axis == "wave_height_m" else "amplitudes_deg"
        amps = list(self[key])
        shape = (len(periods), len(amps))
        power = numpy.array([p["best_mean_power_w"] for p in self["points"]], dtype=float).reshape(shape)
        c_opt = numpy.array([p["optimal_c_pto"] for p in self["points"]], dtype=float).reshape(shape)
        dims = ("period_s", axis)
        return xarray.Dataset(
            {
                "best_mean_power_w": (dims, power, {"units": "W", "long_name": "best 24-period mean power"}),
                "optimal_c_pto": (dims, c_opt, {"units": "N m s/rad", "long_name": "optimal PTO damping"}),
            },
            coords={
                "period_s": ("period_s", numpy.array(periods, dtype=float), {"units": "s"}),
                axis: (axis, numpy.array(amps, dtype=float), {"units": unit}),
            },
            attrs=_attrs(self, ("points", "periods_s", key)),
        )


class ChirpMap(StudyResult):
    """``chirp_map``'s result: the dict of ``gyro-sim chirp-map --json``."""

    def to_xarray(self) -> Any:
        """The windows as an ``xarray.Dataset`` over ``amplitude_deg`` × ``direction`` ×
        ``window`` (NaN where a chirp has fewer windows): ``frequency_hz``, ``period_s``,
        ``eps_dot_amplitude_max``, ``eps_bar_mean``, ``branches``,
        ``branches_amplitude`` (NaN: chaotic or undetermined), ``chaotic``, ``rotation``
        and ``classification``. Needs xarray."""
        import numpy
        import xarray

        responses = self["responses"]
        amps = sorted({r["amplitude_deg"] for r in responses}, key=[r["amplitude_deg"] for r in responses].index)
        dirs = sorted({r["direction"] for r in responses}, key=[r["direction"] for r in responses].index)
        width = max((len(r["windows"]) for r in responses), default=0)
        shape = (len(amps), len(dirs), width)
        numeric = ["frequency_hz", "period_s", "eps_dot_amplitude_max", "eps_bar_mean", "branches", "branches_amplitude"]
        data = {k: numpy.full(shape, numpy.nan) for k in numeric}
        flags = {k: numpy.zeros(shape, dtype=bool) for k in ("chaotic", "rotation")}
        klass = numpy.full(shape, "", dtype=object)
        for r in responses:
            i, j = amps.index(r["amplitude_deg"]), dirs.index(r["direction"])
            for w, win in enumerate(r["windows"]):
                for k in numeric:
                    if win[k] is not None:
                        data[k][i, j, w] = win[k]
                for k in flags:
                    flags[k][i, j, w] = win[k]
                klass[i, j, w] = win["classification"]
        dims = ("amplitude_deg", "direction", "window")
        units = {"frequency_hz": "Hz", "period_s": "s", "eps_dot_amplitude_max": "rad/s", "eps_bar_mean": "rad/s"}
        variables: Dict[str, Any] = {k: (dims, v, {"units": units[k]} if k in units else {}) for k, v in data.items()}
        variables.update({k: (dims, v) for k, v in flags.items()})
        variables["classification"] = (dims, klass.astype(str))
        return xarray.Dataset(
            variables,
            coords={
                "amplitude_deg": ("amplitude_deg", numpy.array(amps, dtype=float), {"units": "deg"}),
                "direction": ("direction", numpy.array(dirs, dtype=str)),
                "window": ("window", numpy.arange(width)),
            },
            attrs=_attrs(self, ("responses",)),
        )


class SweepPto(StudyResult):
    """``sweep_pto``'s result: the dict of ``gyro-sim sweep-pto --json``."""

    def to_xarray(self) -> Any:
        """The fixed values as an ``xarray.Dataset`` over ``c_pto``: the report fields
        of ``regime`` (NaN for null). Needs xarray."""
        import numpy
        import xarray

        points = self["points"]
        keys = [k for k in points[0] if k not in ("c_pto", "window_s", "classification")] if points else []
        variables = {}
        for k in keys:
            values = [p[k] for p in points]
            if all(isinstance(v, bool) for v in values):
                variables[k] = ("c_pto", numpy.array(values, dtype=bool))
            else:
                variables[k] = ("c_pto", numpy.array([numpy.nan if v is None else v for v in values], dtype=float))
        variables["classification"] = ("c_pto", numpy.array([p["classification"] for p in points], dtype=str))
        return xarray.Dataset(
            variables,
            coords={"c_pto": ("c_pto", numpy.array([p["c_pto"] for p in points], dtype=float), {"units": "N m s/rad"})},
            attrs=_attrs(self, ("points", "ramp", "optimum")),
        )


def _attrs(result: Mapping[str, Any], skip: Sequence[str]) -> Dict[str, Any]:
    """The settings of a result as netCDF-friendly attributes (nested values as JSON)."""
    out = {}
    for k, v in result.items():
        if k in skip:
            continue
        out[k] = v if isinstance(v, (str, int, float)) and not isinstance(v, bool) else _json.dumps(v)
    return out


def simulate(
    spec: _SpecLike = None,
    **flags: Unpack[_SimulateFlags],
) -> Run:
    """One time-domain run, as ``gyro-sim simulate`` (docs/cli.md §3).

    ``spec``: a :class:`Spec`, a path to a spec file, or None for the embedded default.
    Defaults (None): ``roll_deg=0``, ``pitch_deg=8``, ``yaw_deg=0`` (degrees),
    ``period=2π`` (s), ``chirp=None`` (``"up"`` or ``"down"``: sweep the period over the
    run instead), ``period_range=(3, 15)``, ``sweep="frequency"``, ``c_pto`` the spec's
    damping (or ``c_pto_ramp=(C0, C1)``), ``pto_law`` the spec's law or ``"damper"``
    (``"spring-damper"`` with ``k_pto``, ``"saturated"`` with ``max_torque``, ``"rated"``
    with ``max_power``, ``"coulomb"`` with ``coulomb_torque`` and ``coulomb_rate``,
    ``"latching"`` with ``latch_hold``, ``"declutching"`` with ``declutch_time``,
    ``"mppt"`` with ``mppt_window``, ``mppt_step`` and optionally ``mppt_shrink``: docs/pto.md), ``duration=140`` (s),
    ``dt_out=0.01`` (s), ``eps0=0``, ``eps_dot0=0``, ``integrator="dop853"`` (or ``"rk4"``
    with ``step``, or ``"taylor"``: one-coordinate runs of the full model only,
    docs/cli.md §3),
    ``rtol=1e-9``, ``atol=1e-9``, ``max_steps=100000000``, ``model="full"``. For a spec
    of several coordinates (§3.5): ``coordinate`` (default the first joint), ``q0``
    (``{"NAME": angle, "NAME_dot": rate}``) and ``wave_moment`` (``{"pitch": N m}``).
    A spec floating on a hull with BEM data (§3.6) takes waves in metres:
    ``waves="regular"`` with ``wave_height`` and ``period``, or ``waves="jonswap"`` with
    ``hs``, ``tp``, ``gamma``, ``spreading``, ``seed``, ``components``; ``heading`` in
    degrees (on a prescribed platform it splits the wave slope into roll and pitch).

    Returns a :class:`Run`. Raises ``ValueError`` naming the keyword for a bad value,
    :class:`SpecError` for a bad spec file, :class:`RunError` when the run fails.
    """
    summary, names, arrays = _gyro.simulate(_spec(spec), _argv("simulate", flags))
    return Run(_json.loads(summary), names, arrays)


def regime(
    spec: _SpecLike = None,
    **flags: Unpack[_RegimeFlags],
) -> StudyResult:
    """The steady state of one harmonic case, as ``gyro-sim regime --json`` (docs/cli.md
    §4): branches, rotation, mean power, Lyapunov exponent.

    Defaults (None): the harmonic case of :func:`simulate`, ``c_pto`` the spec's damping,
    ``transient_periods=100``, ``window_periods=48``, ``lyapunov_periods=200``,
    ``rtol=atol=1e-9``, ``model="full"``.
    """
    return StudyResult(_study("regime", spec, flags))


def attractors(
    spec: _SpecLike = None,
    **flags: Unpack[_AttractorsFlags],
) -> StudyResult:
    """The coexisting attractors of one harmonic case and their basin fractions, as
    ``gyro-sim attractors --json`` (docs/cli.md §12): the steady state of :func:`regime`
    from ``samples`` quasi-random initial states, grouped into attractors.

    Defaults (None): ``samples=64``, ``seed=0``, ``eps0_range=(-pi, pi)``,
    ``eps_dot0_range=(-3, 3)``, the rest as :func:`regime`.
    """
    return StudyResult(_study("attractors", spec, flags))


def continuation(
    spec: _SpecLike = None,
    *,
    from_: float,
    to: float,
    **flags: Unpack[_ContinuationFlags],
) -> StudyResult:
    """A periodic orbit followed in ``param`` from ``from_`` to ``to``, with its Floquet
    multipliers and bifurcations, as ``gyro-sim continuation --json`` (docs/cli.md §14);
    ``from_`` is the flag ``--from``.

    Defaults (None): ``param="c-pto"`` (or ``"period"``, ``"pitch-deg"``), the start from
    rest (``from_state=(eps0, eps_dot0)``, or ``from_largest_basin=True``),
    ``transient_periods=100``, ``max_branches=3``.
    """
    return StudyResult(_study("continuation", spec, {"from_": from_, "to": to, **flags}))


def optimize(
    spec: _SpecLike = None,
    *,
    vary: Union[str, Sequence[str], Mapping[str, Sequence[float]]],
    sea: Union[None, str, "_os.PathLike[str]"] = None,
    **flags: Unpack[_OptimizeFlags],
) -> StudyResult:
    """The largest mean power of one harmonic case over design variables within bounds,
    as ``gyro-sim optimize --json`` (docs/cli.md §17, docs/pto.md §3).

    ``vary``: ``{"c_pto": (0, 20000), "k_pto": (-1e4, 3e4, 0)}`` (bounds and an optional
    start), or the flag's texts ``["c_pto:0:20000"]``. Defaults (None):
    ``objective="mean-power"`` (or ``"margin"`` with ``margin_delta``, or
    ``"basin-weighted"`` with ``basin_samples`` and ``basin_seed``, or ``"seeds"``, mean −
    ``kappa``·std over ``seeds`` irregular records of the JONSWAP pitch spectrum of
    ``hs_deg``, ``tp``, ``gamma``, from ``first_seed``), the law of
    :func:`simulate`, ``transient_periods=60``, ``window_periods=24``, ``max_iters=200``,
    ``scan=0`` (N: the middle and N Halton points evaluated first, the best the start).
    ``sea``: a scatter diagram (``.csv``, columns ``amplitude_deg,period_s,probability``) or
    a case list (``.json``) of pitch cases instead of the harmonic keywords; the objective is
    then the probability-weighted mean power (docs/pto.md §3).

    A hull with BEM data (``spec="model-spec/specs/iswec-like.toml"``): the total mean power
    of its PTOs, all at the one ``c_pto`` varied (and ``k_pto``, with ``vary``'s
    ``"k_pto"``) under one law (``pto_law``, not a switching one), in the sea of ``waves`` (``"regular"``:
    ``wave_height``, ``period``; ``"jonswap"``: ``hs``, ``tp``, ``gamma``, ``spreading``,
    ``seed``, ``components``; ``heading`` for both), over ``seeds`` records of that sea
    (``objective="seeds"``, from ``first_seed``), or over a scatter diagram ``sea`` of
    JONSWAP sea states (columns ``hs,tp,probability``).
    """
    given = {"vary": vary, "sea": None if sea is None else _os.fspath(sea), **flags}
    return StudyResult(_study("optimize", spec, given))


def heading_sweep(
    spec: _SpecLike = None,
    **flags: Unpack[_HeadingSweepFlags],
) -> StudyResult:
    """The mean PTO power against the waves' heading, as ``gyro-sim heading-sweep --json``
    (docs/cli.md §16): a hull's sea (the wave keywords of :func:`simulate`) turned to each
    heading, or a prescribed platform's wave slope ``pitch_deg`` split into pitch and roll.

    Defaults (None): ``headings="0:90:15"`` (degrees), ``pitch_deg=8``, ``duration=300``,
    ``transient=100`` (s).
    """
    return StudyResult(_study("heading-sweep", spec, flags))


def sweep_pto(
    spec: _SpecLike = None,
    **flags: Unpack[_SweepPtoFlags],
) -> SweepPto:
    """The PTO damping swept over one harmonic case, as ``gyro-sim sweep-pto --json``
    (docs/cli.md §5).

    Defaults (None): ``c_range=(0, 20000)``, ``steps=21``, ``ramp=False`` (True: also
    the slow ramp, ``ramp_periods=2000``), the steady state of :func:`regime`.
    """
    return SweepPto(_study("sweep-pto", spec, flags))


def chirp_map(
    spec: _SpecLike = None,
    **flags: Unpack[_ChirpMapFlags],
) -> ChirpMap:
    """Responses to slow pitch chirps, as ``gyro-sim chirp-map --json`` (docs/cli.md §6).

    Defaults (None): ``amplitudes_deg="4:16:1"`` (a list text, or numbers),
    ``direction="both"``, ``period_range=(3, 15)``, ``sweep="frequency"``,
    ``duration=30000`` (s), ``window_cycles=48``, ``c_pto=0``, ``series=False``.
    """
    return ChirpMap(_study("chirp-map", spec, flags))


def power_map(
    spec: _SpecLike = None,
    **flags: Unpack[_PowerMapFlags],
) -> PowerMap:
    """The best mean power and optimal c_PTO over periods × pitch amplitudes, as
    ``gyro-sim power-map --json`` (docs/cli.md §7).

    Defaults (None): ``periods="3:15:0.5"``, ``amplitudes_deg="4:16:1"`` (list texts, or
    numbers), ``c_max=20000``, ``ramp_periods=2000``. A hull with BEM data takes
    ``waves="regular"``, ``wave_heights`` (m, default ``"0.5:3:0.5"``) and ``heading``
    instead of ``amplitudes_deg``.
    """
    return PowerMap(_study("power-map", spec, flags))


_RESULTS: Dict[str, type[StudyResult]] = {
    "power-map": PowerMap,
    "chirp-map": ChirpMap,
    "sweep-pto": SweepPto,
    "attractors": StudyResult,
}
_STUDIES = "power-map, sweep-pto, chirp-map or attractors"


def cases(study: str, spec: _SpecLike = None, **flags: Any) -> List[Dict[str, Any]]:
    """The cases of a study, as ``gyro-sim cases STUDY`` writes them (docs/cli.md §8):
    one dict per case with its ``id``, ``index``, ``count``, the study's ``flags`` and its
    ``params``.

    ``study`` is ``"power-map"``, ``"sweep-pto"``, ``"chirp-map"`` or ``"attractors"``;
    ``flags`` are the keywords of :func:`power_map`, :func:`sweep_pto`, :func:`chirp_map`
    or :func:`attractors`. A spec must be
    the default or come from a file (the cases name it by its path).
    """
    if study not in _RESULTS:
        raise ValueError(f"study: expected {_STUDIES}, found {study!r}")
    s = _spec(spec)
    extra = []
    if s is not None and s.path != "embedded default":
        if not s.from_file:
            raise ValueError("spec: expected the default spec or one read from a file (Spec.load): cases name it by its path")
        extra = [f"--spec={s.path}"]
    argv = _argv(study, flags)
    argv = [_PROG, "cases", study] + extra + argv[2:]
    return [_json.loads(line) for line in _gyro.case_lines(argv)]


def _spec_texts(case_list: Iterable[Mapping[str, Any]]) -> Dict[str, str]:
    """The text of every spec file the cases name, by the path they give."""
    texts: Dict[str, str] = {}
    for c in case_list:
        for f in c["flags"]:
            if f.startswith("--spec="):
                path = f[len("--spec="):]
                if path not in texts:
                    with open(path, encoding="utf-8") as fh:
                        texts[path] = fh.read()
    return texts


def run_cases(case_list: Iterable[Mapping[str, Any]]) -> List[Dict[str, Any]]:
    """Runs cases (from :func:`cases`) in this process, in parallel: one result dict per
    case, as ``gyro-sim run-cases`` writes them, in the order given."""
    case_list = list(case_list)
    lines = [_json.dumps(c) for c in case_list]
    return [_json.loads(r) for r in _gyro.run_case_lines(lines, _spec_texts(case_list))]


def merge(results: Iterable[Mapping[str, Any]], study: Optional[str] = None) -> StudyResult:
    """The study's ``--json`` output from the results of all its cases, as ``gyro-sim
    merge --as STUDY --json`` prints it; raises ``ValueError`` naming missing ids.
    ``study`` defaults to the results' own."""
    results = list(results)
    if not results:
        raise ValueError("results: expected the results of a study's cases, found none")
    study = study or results[0]["study"]
    if study not in _RESULTS:
        raise ValueError(f"study: expected {_STUDIES}, found {study!r}")
    lines = [_json.dumps(r) for r in results]
    text = _gyro.merge_lines(lines, study, _spec_texts(results))
    return _RESULTS[study](_json.loads(text))
