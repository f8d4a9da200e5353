"""Result classes of bodyvib's analyses: plain dataclasses of numpy arrays,
so that they print, compare and pickle as Python objects do (and cross
process boundaries, e.g. to Dask workers). Units are SI and named in the
fields (``_hz``, ``_rad_s``, ``_s``) or in a ``units`` mapping."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

__all__ = [
    "StateSpace",
    "Modes",
    "DampedModes",
    "FrequencyResponse",
    "TimeResponse",
    "Evaluation",
    "ExposureReport",
    "FitResult",
]


@dataclass(eq=False)
class StateSpace:
    """x' = A x + B a, y = C x + D a, driven by the inputs' accelerations
    ``a`` (m/s² or rad/s²), as ``System.simulate`` integrates it."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: List[str]
    state_units: List[str]
    inputs: List[str]
    input_units: List[str]
    outputs: List[str]
    output_units: List[str]

    def to_control(self):
        """A ``control.StateSpace`` (python-control) with the names of
        states, inputs and outputs. Raises ImportError without
        python-control (``pip install control``)."""
        import control  # noqa: PLC0415 (optional dependency)

        return control.ss(
            self.A,
            self.B,
            self.C,
            self.D,
            states=list(self.states),
            inputs=[f"{u}_acc" for u in self.inputs],
            outputs=list(self.outputs),
        )

    def output(self, name: str) -> int:
        """The row of output ``name`` in C and D."""
        return self.outputs.index(name)


@dataclass(eq=False)
class Modes:
    """Undamped modes, ascending: K φ = ω² M φ with φᵀ M φ = 1.

    ``shapes[:, k]`` is mode k over ``coordinates``; ``kind[k]`` is
    ``"elastic"``, ``"rigid"`` or ``"unstable"`` (then ``omega_rad_s`` is
    the growth rate √|ω²|); ``effective_mass[input][k]`` (kg) and
    ``static_mass[input]`` are per input (NaN where undefined);
    ``residual`` is the eigen-solution's largest relative residual."""

    frequency_hz: np.ndarray
    omega_rad_s: np.ndarray
    kind: List[str]
    shapes: np.ndarray
    energy_shares: np.ndarray
    dominant: List[str]
    effective_mass: Dict[str, np.ndarray]
    static_mass: Dict[str, float]
    coordinates: List[str]
    residual: float

    def __len__(self) -> int:
        return len(self.kind)

    @property
    def elastic(self) -> np.ndarray:
        """Mask of the elastic modes (ω > 0)."""
        return np.array([k == "elastic" for k in self.kind], dtype=bool)


@dataclass(eq=False)
class LowestModes:
    """The lowest undamped modes of a model found sparse
    (``Model.lowest_modes``), ascending, as in :class:`Modes` without the
    static mass (it needs every mode). ``count_below`` eigenvalues lie below
    ``checked_below_rad2_s2`` by Sylvester's law of inertia, and all were
    found; ``shift_rad2_s2`` is the Lanczos shift, ``steps`` its steps."""

    frequency_hz: np.ndarray
    omega_rad_s: np.ndarray
    kind: List[str]
    shapes: np.ndarray
    energy_shares: np.ndarray
    dominant: List[str]
    effective_mass: Dict[str, np.ndarray]
    coordinates: List[str]
    residual: float
    shift_rad2_s2: float
    checked_below_rad2_s2: float
    count_below: int
    steps: int

    def __len__(self) -> int:
        return len(self.kind)


@dataclass(eq=False)
class DampedModes:
    """Poles of the state-space form, ascending in |λ| (1/s): for an
    ``"underdamped"`` pair the pole with positive imaginary part, its
    natural frequency ωₙ/2π, damped frequency |Im λ|/2π (Hz) and damping
    ratio ζ = −Re λ/|λ|; an ``"overdamped"`` real pole (frequencies and ζ
    NaN); a ``"rigid"`` zero pole."""

    kind: List[str]
    poles: np.ndarray
    frequency_hz: np.ndarray
    damped_frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    unstable: List[bool]
    residual: float

    def __len__(self) -> int:
        return len(self.kind)

    @property
    def stable(self) -> bool:
        """True when no pole has a positive real part (beyond rounding)."""
        return not any(self.unstable)


@dataclass(eq=False)
class FrequencyResponse:
    """The response to base motion of ``input`` (or ``"all"`` inputs
    together) at ``frequency_hz``, time dependence e^{jωt}: each output's
    complex transmissibility (output / input acceleration, units in
    ``output_units``), the apparent mass (force / input acceleration, kg)
    and the impedance (force / input velocity, N·s/m)."""

    frequency_hz: np.ndarray
    model: str
    input: str
    input_unit: str
    outputs: Dict[str, np.ndarray]
    output_units: Dict[str, str]
    apparent_mass: np.ndarray
    impedance: np.ndarray
    apparent_mass_unit: str
    impedance_unit: str
    method: str

    def transmissibility(self, output: str) -> np.ndarray:
        """Output ``output``'s complex transmissibility."""
        try:
            return self.outputs[output]
        except KeyError:
            raise KeyError(
                f"no output `{output}` (outputs: {', '.join(self.outputs)})"
            ) from None

    def to_pandas(self):
        """A DataFrame indexed by ``f_hz``: magnitude and phase (degrees) of
        the apparent mass and of every output. Needs pandas."""
        import pandas as pd  # noqa: PLC0415

        columns: Dict[str, np.ndarray] = {
            "apparent_mass_mag": np.abs(self.apparent_mass),
            "apparent_mass_phase_deg": np.angle(self.apparent_mass, deg=True),
        }
        for name, h in self.outputs.items():
            columns[f"{name}_mag"] = np.abs(h)
            columns[f"{name}_phase_deg"] = np.angle(h, deg=True)
        return pd.DataFrame(columns, index=pd.Index(self.frequency_hz, name="f_hz"))


@dataclass(eq=False)
class TimeResponse:
    """A simulation's channels, sample k at t = k / fs_hz: each output's
    displacement, velocity and acceleration and each input's force (and,
    if asked, each coordinate's), by channel name (``head_vertical_acc``),
    with ``units``, and what each is ``of`` and its ``quantity``."""

    fs_hz: float
    samples: int
    channels: Dict[str, np.ndarray]
    units: Dict[str, str]
    of: List[str]
    quantity: List[str]
    drift_free: bool
    #: What each nonlinear element did: ``name``, ``kind``, ``engagements``
    #: (an end-stop's impacts, a friction's sticks), ``engaged_s``,
    #: ``min_stretch``, ``max_stretch`` (m or rad), ``peak_force`` (N or N·m);
    #: empty for a linear model.
    nonlinear: List[Dict[str, Any]] = field(default_factory=list)

    @property
    def t(self) -> np.ndarray:
        """Time of each sample (s)."""
        return np.arange(self.samples) / self.fs_hz

    def __getitem__(self, channel: str) -> np.ndarray:
        try:
            return self.channels[channel]
        except KeyError:
            raise KeyError(
                f"no channel `{channel}` (channels: {', '.join(self.channels)})"
            ) from None

    def _get(self, of: str, quantity: str) -> np.ndarray:
        for name, o, q in zip(self.channels, self.of, self.quantity):
            if o == of and q == quantity:
                return self.channels[name]
        there = [o for o, q in zip(self.of, self.quantity) if q == quantity]
        raise KeyError(f"no {quantity} channel of `{of}` (those there are: {', '.join(there)})")

    def displacement(self, of: str) -> np.ndarray:
        """Displacement of an output or coordinate (m or rad)."""
        return self._get(of, "displacement")

    def velocity(self, of: str) -> np.ndarray:
        """Velocity of an output or coordinate (m/s or rad/s)."""
        return self._get(of, "velocity")

    def acceleration(self, of: str) -> np.ndarray:
        """Acceleration of an output or coordinate (m/s² or rad/s²)."""
        return self._get(of, "acceleration")

    def force(self, input: str) -> np.ndarray:
        """Force of an input on the body (N or N·m)."""
        return self._get(input, "force")

    def to_pandas(self):
        """A DataFrame of every channel indexed by ``t_s``. Needs pandas."""
        import pandas as pd  # noqa: PLC0415

        return pd.DataFrame(self.channels, index=pd.Index(self.t, name="t_s"))


_SUMMARY = (
    "samples",
    "duration_s",
    "tau_s",
    "a_w",
    "vdv",
    "msdv",
    "mtvv",
    "mtvv_time_s",
    "mtvv_exponential",
    "peak",
    "peak_time_s",
    "crest_factor",
    "mtvv_ratio",
    "vdv_ratio",
    "basic_method_may_underestimate",
)


def _number(v: Any) -> Any:
    # The JSON writes a value that is not finite as null.
    return float("nan") if v is None else v


@dataclass(eq=False)
class Evaluation:
    """One axis evaluated by ISO 2631-1: its weighting and factor k, the
    weighted r.m.s. ``a_w`` (m/s²), ``vdv`` (m/s^1.75), ``msdv`` (m/s^1.5),
    ``mtvv`` (m/s², running r.m.s. over ``tau_s``), peak, crest factor and
    the ratios of ISO 2631-1 6.3, the unweighted r.m.s. and peak, and the
    one-third-octave ``spectrum`` (columns ``nominal_hz``, ``centre_hz``,
    ``rms``, ``weighted_rms``; empty unless asked for). The fields are the
    keys of ``bodyvib evaluate --format json``."""

    axis: str
    channel: str
    weighting: str
    k: float
    fs_hz: float
    samples: int
    duration_s: float
    tau_s: float
    a_w: float
    vdv: float
    msdv: float
    mtvv: float
    mtvv_time_s: float
    mtvv_exponential: float
    peak: float
    peak_time_s: float
    crest_factor: float
    mtvv_ratio: float
    vdv_ratio: float
    basic_method_may_underestimate: bool
    unweighted_rms: float
    unweighted_peak: float
    spectrum: Dict[str, np.ndarray] = field(default_factory=dict)
    file: Optional[str] = None

    @classmethod
    def from_json(cls, d: Dict[str, Any]) -> "Evaluation":
        """From one axis of the JSON `bodyvib evaluate` writes."""
        kw = {k: _number(d[k]) for k in _SUMMARY}
        for k in ("axis", "channel", "weighting", "k", "fs_hz", "unweighted_rms", "unweighted_peak"):
            kw[k] = _number(d[k])
        spectrum = {
            k: np.array([_number(x) for x in v], dtype=float)
            for k, v in d.get("spectrum", {}).items()
        }
        return cls(spectrum=spectrum, file=d.get("file"), **kw)


@dataclass(eq=False)
class ExposureReport:
    """A record's (or a day's) exposure as ``bodyvib evaluate --format
    json`` reports it: ``axes`` evaluated, the vibration total value
    ``a_v`` (m/s²), and for health the daily exposure (``a8`` m/s²,
    ``vdv_daily`` m/s^1.75, the EU directive's ``directive`` verdicts and
    the ISO 2631-1 Annex B ``health_guidance``), for comfort ``comfort``.
    ``data`` holds the whole JSON document."""

    context: str
    axes: List[Evaluation]
    a_v: float
    data: Dict[str, Any]

    @classmethod
    def from_json(cls, d: Dict[str, Any]) -> "ExposureReport":
        """From the JSON `bodyvib evaluate` writes."""
        return cls(
            context=d["context"],
            axes=[Evaluation.from_json(a) for a in d["axes"]],
            a_v=_number(d["a_v"]),
            data=d,
        )

    def axis(self, name: str) -> Evaluation:
        """The evaluation of axis ``name`` (x, y, z, …)."""
        for a in self.axes:
            if a.axis == name:
                return a
        raise KeyError(f"no axis `{name}` (axes: {', '.join(a.axis for a in self.axes)})")

    def __getattr__(self, name: str) -> Any:
        # a8, vdv_daily, directive, comfort, health_guidance, … as in the JSON.
        data = self.__dict__.get("data", {})
        if name in data:
            return data[name]
        raise AttributeError(name)


def _correlation(rows: List[List[Any]], p: int) -> np.ndarray:
    # Empty when the fit cannot say (as many residuals as free parameters,
    # or a parameter the targets do not depend on): NaN, not a failure.
    if not rows:
        return np.full((p, p), np.nan)
    return np.array([[_number(x) for x in row] for row in rows], dtype=float)


@dataclass(eq=False)
class FitResult:
    """A fit's report as ``bodyvib fit --format json`` gives it, and the
    fitted model. ``parameters`` maps each free parameter to its fitted
    value (SI); ``std_error`` and ``ci95`` (NaN where the fit cannot say),
    ``correlation`` (free × free), ``cost``, ``residual_rms``,
    ``converged``, per-target errors in ``targets`` and ``warnings``;
    ``data`` holds the whole JSON document."""

    model: Any
    parameters: Dict[str, float]
    std_error: Dict[str, float]
    ci95: Dict[str, Tuple[float, float]]
    correlation: np.ndarray
    cost: float
    residual_rms: float
    converged: bool
    targets: List[Dict[str, Any]]
    warnings: List[str]
    data: Dict[str, Any]

    @classmethod
    def from_json(cls, model: Any, d: Dict[str, Any]) -> "FitResult":
        """From the JSON of `bodyvib fit --format json` and the model fitted."""
        params = d["parameters"]
        values = {p["name"]: p["value"] for p in params}
        nan = float("nan")
        return cls(
            model=model.with_parameters(**values),
            parameters=values,
            std_error={p["name"]: _number(p.get("std_error")) for p in params},
            ci95={
                p["name"]: tuple(p["ci95"]) if p.get("ci95") else (nan, nan) for p in params
            },
            correlation=_correlation(d.get("correlation") or [], len(params)),
            cost=_number(d["cost"]),
            residual_rms=_number(d["residual_rms"]),
            converged=bool(d["converged"]),
            targets=list(d["targets"]),
            warnings=list(d.get("warnings", [])),
            data=d,
        )


@dataclass(eq=False)
class SeatTestResult:
    """An ISO 10326-1 seat test as ``bodyvib seat-test --format json``
    gives it: ``seat_mean`` (the larger of the test persons' mean SEAT),
    ``within_5_percent``, ``runs`` and ``persons`` (lists of dicts),
    the damping test's ``resonance_hz`` and ``transmissibility`` with its
    curve as arrays ``damping_f_hz`` and ``damping_transmissibility``,
    ``end_stop_hits``, ``travel`` and ``acceptance``; ``data`` holds the
    whole JSON document (docs/seat-test.md)."""

    input_class: str
    seat_mean: float
    within_5_percent: bool
    runs: List[Dict[str, Any]]
    persons: List[Dict[str, Any]]
    resonance_hz: float
    transmissibility: float
    damping_f_hz: np.ndarray
    damping_transmissibility: np.ndarray
    end_stop_hits: int
    travel: List[Dict[str, Any]]
    acceptance: Dict[str, Any]
    data: Dict[str, Any]

    @classmethod
    def from_json(cls, d: Dict[str, Any]) -> "SeatTestResult":
        """From the JSON of `bodyvib seat-test --format json`."""
        damping = d["damping_test"]
        curve = damping["curve"]
        return cls(
            input_class=d["class"],
            seat_mean=_number(d["seat_mean"]),
            within_5_percent=bool(d["within_5_percent"]),
            runs=list(d["runs"]),
            persons=list(d["persons"]),
            resonance_hz=_number(damping["resonance_hz"]),
            transmissibility=_number(damping["transmissibility"]),
            damping_f_hz=np.array([p["f_hz"] for p in curve], dtype=float),
            damping_transmissibility=np.array([p["transmissibility"] for p in curve], dtype=float),
            end_stop_hits=int(d["end_stop_hits"]),
            travel=list(d["travel"]),
            acceptance=dict(d["acceptance"]),
            data=d,
        )


@dataclass(eq=False)
class ShockResult:
    """An ISO 2631-5:2018 assessment (multiple shocks, z) as the
    ``iso2631_5`` entry of ``bodyvib evaluate --context shock --format
    json``: the dose ``d_z`` and daily dose ``d_zd`` (m/s²), the daily
    compressive stress ``s_ed_mpa`` (MPa), the stress variable ``r`` and
    ``injury_probability`` (0–1), the risk ``band`` among Table C.2's
    levels, the listed response peaks as arrays ``peaks_time_s`` and
    ``peaks_value`` (m/s²), ``peaks_count`` (all found) and ``warnings``;
    ``data`` holds the whole JSON entry (docs/shock.md)."""

    d_z: float
    d_zd: float
    s_ed_mpa: float
    r: float
    injury_probability: float
    band: str
    peaks_time_s: np.ndarray
    peaks_value: np.ndarray
    peaks_count: int
    warnings: List[str]
    data: Dict[str, Any]

    @classmethod
    def from_json(cls, d: Dict[str, Any]) -> "ShockResult":
        """From the ``iso2631_5`` entry of `bodyvib evaluate --format json`."""
        return cls(
            d_z=_number(d["d_z"]),
            d_zd=_number(d["d_zd"]),
            s_ed_mpa=_number(d["s_ed_mpa"]),
            r=_number(d["r"]),
            injury_probability=_number(d["injury_probability"]),
            band=str(d["risk"]["band"]),
            peaks_time_s=np.array([p["time_s"] for p in d["peaks"]], dtype=float),
            peaks_value=np.array([p["value"] for p in d["peaks"]], dtype=float),
            peaks_count=sum(int(r["peaks_count"]) for r in d["records"]),
            warnings=list(d.get("warnings", [])),
            data=d,
        )
