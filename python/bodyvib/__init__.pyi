"""bodyvib: the vibration of a seated person — models in TOML files, modes,
frequency and time responses, and ISO 2631-1 exposure. Units are SI."""

from __future__ import annotations

import os
from typing import Any, Literal, Mapping, Sequence, overload

import control
import numpy as np
import numpy.typing as npt
import pandas as pd

from ._results import DampedModes as DampedModes
from ._results import Evaluation as Evaluation
from ._results import ExposureReport as ExposureReport
from ._results import FitResult as FitResult
from ._results import SeatTestResult as SeatTestResult
from ._results import ShockResult as ShockResult
from ._results import FrequencyResponse as FrequencyResponse
from ._results import LowestModes as LowestModes
from ._results import Modes as Modes
from ._results import StateSpace as StateSpace
from ._results import TimeResponse as TimeResponse

__version__: str

__all__ = [
    "AnalysisError",
    "DampedModes",
    "Error",
    "Evaluation",
    "ExposureError",
    "ExposureReport",
    "FitResult",
    "SeatTestResult",
    "ShockResult",
    "FrequencyResponse",
    "Model",
    "ModelError",
    "LowestModes",
    "Modes",
    "StateSpace",
    "System",
    "TimeResponse",
    "evaluate",
    "evaluate_file",
    "fit",
    "presets",
    "seat_test",
    "shock",
    "spinal_response",
    "sweep",
    "weight",
]

_Matrix = npt.NDArray[np.float64]
_InputKind = Literal["acceleration", "velocity", "displacement"]
_Start = Literal["consistent", "rest"]
_Axis = Literal["x", "y", "z", "rx", "ry", "rz"]
_Context = Literal["health", "comfort", "backrest", "feet", "rotational", "rail-comfort"]

# Exceptions

class Error(Exception):
    """The base of bodyvib's own exceptions."""

class ModelError(Error):
    """A model file that cannot be read, or is not a valid model (or values
    that make it invalid). The message is ``file:line:column: entry: reason``."""

    file: str
    """The file's path, the preset's name, or the ``origin`` given to ``from_toml``."""
    line: int | None
    """The line in ``file`` (1-based), or None where no place applies."""
    column: int | None
    """The column in ``file`` (1-based, in characters), or None."""
    entry: str | None
    """The entry at fault, such as ``inertias[1] `body`.value``, or None."""
    reason: str
    """What is wrong, without the place."""

class AnalysisError(Error):
    """An analysis the numbers defeat: a singular response (an undamped
    resonance hit exactly), an eigen-solution that fails or is inaccurate,
    an unstable model in a simulation."""

class ExposureError(Error):
    """A record that cannot be read or evaluated: its file, its format, a
    missing column or time column, a sample that is not finite."""

# Models and systems

class Model:
    """A model read from a ``bodyvib-model/1`` TOML file or a preset.
    Immutable: ``with_parameters`` returns a new model. Parameter values are
    SI (kg, kg·m², N/m, N·s/m, m, …). Pickles as its text, origin and the values set."""

    @staticmethod
    def load(spec: str | os.PathLike[str]) -> Model:
        """A preset by name, else a model file by path (a str is tried as a
        preset first; an ``os.PathLike`` is always a path).
        Raises ModelError (with ``file``, ``line``, ``column``)."""
    @staticmethod
    def from_toml(text: str, origin: str = "<string>") -> Model:
        """A model parsed from TOML text. ``origin`` names it in messages and, as
        a path, is where attached files are found from. Raises ModelError."""
    @property
    def name(self) -> str:
        """The model's short name (``[model] name``)."""
    @property
    def title(self) -> str:
        """The model's title (``[model] title``)."""
    @property
    def origin(self) -> str:
        """Where the model came from: a file path (as given) or ``preset NAME``."""
    @property
    def text(self) -> str:
        """The model file's TOML text, as written (values set from Python are not in it)."""
    @property
    def parameters(self) -> dict[str, float]:
        """The values (SI) of this file's parameters by name, in file order, with those set
        by ``with_parameters`` (and those defined from them) applied; an attached model's
        appear by prefix once set. Raises ModelError."""
    @property
    def parameter_names(self) -> list[str]:
        """Every name ``with_parameters``, ``sweep`` and ``fit`` take: this file's, then
        each attached model's with its prefix (``occupant.k1z``)."""
    def lowest_modes(self, count: int) -> LowestModes:
        """The ``count`` lowest undamped modes, found sparse (shift-invert Lanczos,
        checked by Sylvester's inertia) without dense matrices: for models of up to
        200 000 coordinates. Raises ValueError (count below 1), ModelError,
        AnalysisError (a count above the coordinates or 1000, a failed solution)."""
    def with_parameters(self, **values: float) -> Model:
        """A new model with parameters set by name (SI); a parameter defined from
        another follows it. An attached model's by prefix: ``**{"occupant.k1z": 1.3e5}``.
        Raises ValueError (unknown name, a value not a finite number), ModelError."""
    @property
    def coordinates(self) -> list[str]:
        """The generalized coordinates' names."""
    def assemble(self) -> System:
        """The equations of motion (M, C, K and the input terms) about the reference
        configuration. Raises ModelError (a singular mass matrix, a negative stiffness…)."""

class System:
    """M q̈ + C q̇ + K q = −(M_qu ü + C_qu u̇ + K_qu u): q the coordinates (m, rad),
    u the inputs' base motions. Immutable; pickles as its model (assembled again
    when unpickled)."""

    @property
    def name(self) -> str:
        """The model's name."""
    @property
    def model(self) -> Model:
        """The model this system was assembled from."""
    @property
    def n(self) -> int:
        """The number of coordinates."""
    @property
    def M(self) -> _Matrix:
        """Mass matrix, n × n (kg, kg·m²)."""
    @property
    def C(self) -> _Matrix:
        """Damping matrix, n × n (N·s/m, N·m·s/rad)."""
    @property
    def K(self) -> _Matrix:
        """Stiffness matrix, n × n (N/m, N·m/rad)."""
    @property
    def M_qu(self) -> _Matrix:
        """Coupling of the coordinates to the inputs' accelerations, n × m (kg and its
        rotational forms)."""
    @property
    def C_qu(self) -> _Matrix:
        """Coupling to the inputs' velocities, n × m (N·s/m and its rotational forms)."""
    @property
    def K_qu(self) -> _Matrix:
        """Coupling to the inputs' displacements, n × m (N/m and its rotational forms)."""
    @property
    def M_uu(self) -> _Matrix:
        """The inputs' own mass terms, m × m (kg, kg·m²): with C_uu and K_uu and the ``*_qu``
        blocks they give the force of the inputs on the body."""
    @property
    def C_uu(self) -> _Matrix:
        """The inputs' own damping terms, m × m (N·s/m, N·m·s/rad)."""
    @property
    def K_uu(self) -> _Matrix:
        """The inputs' own stiffness terms, m × m (N/m, N·m/rad)."""
    @property
    def output_gains(self) -> _Matrix:
        """G in each output's motion y = G q + G_u u, outputs × n (output unit per coordinate unit)."""
    @property
    def output_input_gains(self) -> _Matrix:
        """G_u in y = G q + G_u u, outputs × m: the inputs' share of each output's motion."""
    @property
    def coordinates(self) -> list[str]:
        """The coordinates' names, in the matrices' order."""
    @property
    def coordinate_units(self) -> list[str]:
        """The coordinates' units (``m``, ``rad``)."""
    @property
    def inputs(self) -> list[str]:
        """The inputs' names (base motions), in the column order of the ``*_qu`` matrices."""
    @property
    def outputs(self) -> list[str]:
        """The outputs' names."""
    def state_space(self, coordinates: bool = False) -> StateSpace:
        """ẋ = A x + B a, y = C x + D a, driven by the inputs' accelerations a (m/s², rad/s²):
        the form ``simulate`` discretises. Outputs: each output's displacement, velocity,
        acceleration and each input's force (N, N·m); ``coordinates=True`` adds the coordinates'."""
    def to_control(self, coordinates: bool = False) -> control.StateSpace:
        """``state_space(coordinates).to_control()``: a python-control ``StateSpace``
        with named states, inputs (``<input>_acc``) and outputs. Raises ImportError without it."""
    def modes(self) -> Modes:
        """Undamped modes, K φ = ω² M φ, ascending, shapes mass-normalised (φᵀ M φ = 1).
        Raises AnalysisError when the eigen-solution fails or is inaccurate."""
    def damped_modes(self) -> DampedModes:
        """The poles (1/s) of the state-space form: frequencies (Hz) and damping ratios of
        the underdamped pairs, and the real poles. Raises AnalysisError."""
    def frf(self, frequencies_hz: npt.ArrayLike, input: str | None = None) -> FrequencyResponse:
        """The response at ``frequencies_hz`` (Hz, a 1-D array, each > 0) to ``input``
        (default: the only input, else ``"all"``). Raises ValueError (a frequency, an
        unknown input), AnalysisError (an undamped resonance hit exactly)."""
    def simulate(
        self,
        fs: float,
        inputs: dict[str, npt.ArrayLike],
        kind: _InputKind | dict[str, _InputKind] | None = None,
        start: _Start = "consistent",
        coordinates: bool = False,
    ) -> TimeResponse:
        """The time response to records of equal length sampled at ``fs`` Hz, by input name
        (others still); ``kind`` (default acceleration, m/s²; velocity m/s; displacement m).
        Raises ValueError (an argument, ``fs`` below twice the highest mode), AnalysisError."""

# Functions

def presets() -> list[str]:
    """The built-in models' names, each loadable with ``Model.load(name)``."""

def weight(x: npt.ArrayLike, fs: float, weighting: str) -> npt.NDArray[np.float64]:
    """``x`` (m/s² or rad/s², sampled at ``fs`` Hz) weighted by ISO 8041-1 ``weighting``
    (Wb, Wc, Wd, We, Wf, Wh, Wj, Wk, Wm; any case), same length. Raises ValueError
    (an unknown weighting, ``fs`` too low for it, a sample not finite)."""

def evaluate(
    x: npt.ArrayLike,
    fs: float,
    axis: _Axis = "z",
    context: _Context = "health",
    *,
    tau: float = 1.0,
    spectrum: bool = False,
    threads: int = 1,
) -> Evaluation:
    """ISO 2631-1 evaluation of ``x`` (m/s², rad/s² for rx, ry, rz) at ``fs`` Hz as ``axis``
    of ``context``: a_w, VDV, MSDV, MTVV over ``tau`` s, crest factor, and one-third-octave
    bands if ``spectrum``; a long signal in stretches on ``threads``. Raises ValueError
    (arguments, no samples, a sample not finite), ExposureError (values too large)."""

def spinal_response(
    x: npt.ArrayLike, fs: float, method: Literal["digital", "annex-d", "fft"] = "digital"
) -> npt.NDArray[np.float64]:
    """The spinal response A_z(t) (m/s²) of the seat acceleration ``x`` at ``fs`` Hz through
    ISO 2631-5's seat-to-spine transfer function, same length. Raises ValueError (a rate below
    160 Hz, Annex D at a rate but 256 Hz, a sample not finite)."""

def shock(
    x: npt.ArrayLike,
    fs: float,
    *,
    person: Literal["male", "female"] = "male",
    mass: float | None = None,
    mz: float | None = None,
    age_start: float = 20.0,
    years: int = 20,
    days_per_year: float = 120.0,
    exposure: float | str | None = None,
    method: Literal["digital", "annex-d", "fft"] = "digital",
    remove_mean: bool = True,
    list_peaks: int = 1000,
) -> ShockResult:
    """ISO 2631-5:2018 of the vertical seat acceleration ``x`` (m/s²) at ``fs`` Hz: D_z, D_zd
    for a daily ``exposure``, and Annex C's S_ed, R and injury probability for the person and
    history. Raises ValueError (arguments, a rate below 160 Hz, a sample not finite)."""

def evaluate_file(
    path: str | os.PathLike[str],
    context: _Context = "health",
    *,
    duration: float | str | None = None,
    fs: float | None = None,
    sensitivity: float | None = None,
    columns: Sequence[str] | None = None,
    axis: str | None = None,
    weighting: str | None = None,
    tau: float = 1.0,
    spectrum: bool = True,
    threads: int = 1,
) -> ExposureReport:
    """A CSV or WAV record evaluated as ``bodyvib evaluate FILE`` does, with the day's A(8)
    and VDV for health over ``duration`` (s, or ``"8h"``; default the record's length).
    Raises ExposureError (the file, its columns and values), ValueError (arguments)."""

@overload
def sweep(
    model: Model,
    vary: Mapping[str, tuple[float, float] | str],
    samples: int,
    *,
    seed: int = 0,
    points: int = 200,
    start: int = 0,
    threads: int | None = None,
    part: str | None = None,
    from_mass: float | None = None,
    from_stature: float | None = None,
    psd: tuple[npt.ArrayLike, npt.ArrayLike] | None = None,
    input_class: str | None = None,
    weighting: str | None = None,
    percentiles: None = None,
    as_frame: bool | None = None,
) -> pd.DataFrame | dict[str, npt.NDArray[Any]]:
    """Variants ``start .. start + samples`` of ``model``, each varied parameter (or a person's
    ``body_mass`` / ``stature``) times a factor of a pair ``(lo, hi)`` or a distribution string:
    values (SI), natural frequencies ``f1_hz`` …, apparent-mass and output peaks, and with ``psd``
    or ``input_class`` each output's ``_a_w`` and ``_seat``. With ``percentiles``, ``(rows, bands)``.
    A DataFrame with pandas, else a dict of arrays. Raises ValueError, ModelError, AnalysisError."""
@overload
def sweep(
    model: Model,
    vary: Mapping[str, tuple[float, float] | str],
    samples: int,
    *,
    seed: int = 0,
    points: int = 200,
    start: int = 0,
    threads: int | None = None,
    part: str | None = None,
    from_mass: float | None = None,
    from_stature: float | None = None,
    psd: tuple[npt.ArrayLike, npt.ArrayLike] | None = None,
    input_class: str | None = None,
    weighting: str | None = None,
    percentiles: Sequence[float],
    as_frame: bool | None = None,
) -> tuple[pd.DataFrame | dict[str, npt.NDArray[Any]], pd.DataFrame | dict[str, npt.NDArray[Any]]]:
    """Variants ``start .. start + samples`` of ``model``, each varied parameter (or a person's
    ``body_mass`` / ``stature``) times a factor of a pair ``(lo, hi)`` or a distribution string:
    values (SI), natural frequencies ``f1_hz`` …, apparent-mass and output peaks, and with ``psd``
    or ``input_class`` each output's ``_a_w`` and ``_seat``. With ``percentiles``, ``(rows, bands)``.
    A DataFrame with pandas, else a dict of arrays. Raises ValueError, ModelError, AnalysisError."""
def sensitivity(
    model: Model,
    vary: Mapping[str, tuple[float, float] | str],
    samples: int,
    *,
    method: Literal["sobol", "morris"] = "sobol",
    bootstrap: int = 100,
    levels: int = 4,
    seed: int = 1,
    points: int = 200,
    curves: bool = False,
    threads: int | None = None,
    part: str | None = None,
    from_mass: float | None = None,
    from_stature: float | None = None,
    psd: tuple[npt.ArrayLike, npt.ArrayLike] | None = None,
    input_class: str | None = None,
    weighting: str | None = None,
) -> dict[str, Any]:
    """Sobol indices (Saltelli design, Jansen estimators, bootstrap intervals) or Morris effects
    of the per-variant results, as ``bodyvib sensitivity --format json``. Raises ValueError,
    ModelError, AnalysisError."""
def fit(
    model: Model,
    targets: Sequence[str | os.PathLike[str] | Mapping[str, Any]],
    free: Sequence[str] | Mapping[str, tuple[float, float]],
    *,
    input: str | None = None,
    starts: int = 12,
    seed: int = 1,
) -> FitResult:
    """The ``free`` parameters (factor bounds, default 0.1–10) fitted to ``targets``:
    reference names (``"iso5982-stht[:OUTPUT]"``), target CSV files, or dicts of arrays
    (``quantity``, ``frequency_hz``, ``magnitude`` [, ``phase_deg``, ``sd`` | ``weight``,
    ``name``]). Raises ValueError, AnalysisError, ModelError."""

def seat_test(
    model: Model,
    input_class: str,
    *,
    persons: Sequence[str | float] = ("light", "heavy"),
    runs: int = 3,
    duration: float = 180.0,
    fs: float = 500.0,
    seed: int = 1,
    occupant: str = "occupant",
    occupant_mass: float | None = None,
    platform: str | None = None,
    seat_output: str = "seat_vertical",
    inert_mass: float = 75.0,
    damping_band: tuple[float, float] = (0.5, 5.0),
    damping_amplitude: float | None = None,
    tolerance: float | None = None,
    max_seat: float | None = None,
    max_transmissibility: float | None = None,
) -> SeatTestResult:
    """The ISO 10326-1 seat test (``bodyvib seat-test``): test persons by scaling the attached
    occupant, SEAT of each run and the ±5 % check, the damping test with an inert mass.
    Raises ValueError, ModelError, AnalysisError."""
