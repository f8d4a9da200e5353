"""bodyvib: the vibration of a seated person — models in TOML files,
modes, frequency and time responses, and ISO 2631-1 exposure — from
Python, numpy in and numpy out.

>>> import bodyvib
>>> system = bodyvib.Model.load("seated7").assemble()
>>> modes = system.modes()
>>> round(float(modes.frequency_hz[0]), 3)
0.433

See docs/python.md for a walk-through. Units are SI throughout.
"""

from __future__ import annotations

import json as _json
import os as _os
from typing import Any, Dict, Mapping, Optional, Sequence, Tuple, Union

from . import _native
from ._native import (
    AnalysisError,
    Error,
    ExposureError,
    Model,
    ModelError,
    System,
    presets,
    spinal_response,
    weight,
)
from ._results import (
    DampedModes,
    Evaluation,
    ExposureReport,
    FitResult,
    FrequencyResponse,
    LowestModes,
    Modes,
    SeatTestResult,
    ShockResult,
    StateSpace,
    TimeResponse,
)

__version__ = _native.__version__

__all__ = [
    "AnalysisError",
    "DampedModes",
    "Error",
    "Evaluation",
    "ExposureError",
    "ExposureReport",
    "FitResult",
    "FrequencyResponse",
    "LowestModes",
    "Model",
    "ModelError",
    "Modes",
    "SeatTestResult",
    "ShockResult",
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
    "sensitivity",
    "sweep",
    "weight",
]


def evaluate(
    x: Any,
    fs: float,
    axis: str = "z",
    context: str = "health",
    *,
    tau: float = 1.0,
    spectrum: bool = False,
    threads: int = 1,
) -> Evaluation:
    """Evaluates the signal ``x`` (m/s², or rad/s² for a rotational axis)
    sampled at ``fs`` Hz as ``axis`` (x, y, z, rx, ry, rz) of ``context``
    (health, comfort, backrest, feet, rotational) by ISO 2631-1: its
    weighting and k, a_w, VDV, MSDV, MTVV over ``tau`` s, peak and crest
    factor, and with ``spectrum=True`` its one-third-octave bands. With
    ``threads`` above 1, a long signal is evaluated in stretches side by
    side, which agree with one pass to rounding.

    Raises ``ValueError`` for an axis the context does not weight, a
    sampling rate too low for the weighting, no samples, a sample that is
    not finite, or ``threads`` 0 or beyond four a core."""
    return Evaluation.from_json(
        _json.loads(_native.evaluate(x, fs, axis, context, tau, spectrum, threads))
    )


def shock(
    x: Any,
    fs: float,
    *,
    person: str = "male",
    mass: Optional[float] = None,
    mz: Optional[float] = None,
    age_start: float = 20.0,
    years: int = 20,
    days_per_year: float = 120.0,
    exposure: Union[None, float, str] = None,
    method: str = "digital",
    remove_mean: bool = True,
    list_peaks: int = 1000,
) -> ShockResult:
    """ISO 2631-5:2018 (multiple shocks) of the vertical seat acceleration
    ``x`` (m/s²) sampled at ``fs`` Hz (160 Hz or more), as ``bodyvib
    evaluate --context shock`` gives it: the spinal response through the
    seat-to-spine transfer function (``method`` ``digital``, ``annex-d``
    for 256 Hz, or ``fft``), the dose D_z, the daily dose D_zd for a daily
    ``exposure`` (seconds or text such as ``"8h"``; default the record's
    length), and Annex C's S_ed, R and injury probability for ``person``
    (``male`` or ``female``) exposed from ``age_start`` for ``years`` of
    ``days_per_year``. The mean is removed first unless ``remove_mean`` is
    false; ``mz`` overrides Annex C's m_z; ``mass`` (kg) is noted when it
    is not the one m_z is stated for.

    Raises ``ValueError`` for arguments out of range, a rate below 160 Hz,
    a sample that is not finite, or a history beyond Annex C's model."""
    return ShockResult.from_json(
        _json.loads(
            _native.shock(
                x, fs, person, mass, mz, age_start, years, days_per_year, exposure,
                method, remove_mean, list_peaks,
            )
        )
    )


def evaluate_file(
    path: Union[str, "_os.PathLike[str]"],
    context: str = "health",
    *,
    duration: Union[None, float, str] = None,
    fs: Optional[float] = None,
    sensitivity: Optional[float] = None,
    columns: Optional[Sequence[str]] = None,
    axis: Optional[str] = None,
    weighting: Optional[str] = None,
    tau: float = 1.0,
    spectrum: bool = True,
    threads: int = 1,
) -> ExposureReport:
    """Evaluates a record file (CSV with a time column or ``fs``; WAV) as
    ``bodyvib evaluate FILE`` does: the axes its columns name (or
    ``columns``, ``axis``, ``weighting`` as on the command line), and for
    health the day's exposure A(8) and VDV against the EU directive, for
    a daily ``duration`` (seconds, or text such as ``"2h"``, ``"1h30m"``;
    default: the record's own length). With ``threads`` above 1, a long WAV
    record is read in stretches side by side (as ``--threads`` does).

    Raises ``bodyvib.ExposureError`` for a file that cannot be read or
    holds values that cannot be evaluated, ``ValueError`` for arguments."""
    text = _native.evaluate_file(
        _os.fspath(path),
        context,
        duration,
        fs,
        sensitivity,
        list(columns) if columns is not None else None,
        axis,
        weighting,
        tau,
        spectrum,
        threads,
    )
    report = ExposureReport.from_json(_json.loads(text))
    _warn_bare_duration(path, duration, report)
    return report


def _warn_bare_duration(path: Any, duration: Any, report: ExposureReport) -> None:
    """A bare number in a duration text is seconds (as on the command
    line); one shorter than the record was most likely meant in hours."""
    if not isinstance(duration, str):
        return
    try:
        seconds = float(duration.strip())
    except ValueError:
        return
    measured = max((a.duration_s for a in report.axes), default=0.0)
    if seconds < measured:
        import warnings  # noqa: PLC0415

        warnings.warn(
            f"{_os.fspath(path)}: duration {duration!r} is {duration} s (a bare number is "
            f"seconds), shorter than the record's {measured:.4g} s: for hours write '{duration}h'",
            stacklevel=3,
        )


def _psd_points(psd):
    """A PSD given as a pair of sequences (frequencies in Hz, levels) as two
    lists of floats for the native call; None stays None."""
    if psd is None:
        return None
    frequency_hz, level = psd
    return ([float(x) for x in frequency_hz], [float(x) for x in level])


def sweep(
    model: Model,
    vary: Mapping[str, Union[Tuple[float, float], str]],
    samples: int,
    *,
    seed: int = 0,
    points: int = 200,
    start: int = 0,
    threads: Optional[int] = None,
    part: Optional[str] = None,
    from_mass: Optional[float] = None,
    from_stature: Optional[float] = None,
    psd: Optional[Tuple[Any, Any]] = None,
    input_class: Optional[str] = None,
    weighting: Optional[str] = None,
    percentiles: Optional[Sequence[float]] = None,
    as_frame: Optional[bool] = None,
):
    """Variants ``start .. start + samples`` of ``model``, each varied
    parameter (by name, an attached model's by prefix, or
    ``"all-stiffness"`` / ``"all-damping"``) multiplied by a random factor:
    uniform in ``(lo, hi)`` for a pair, or any distribution the command line
    takes, as a string (``"normal(1, 0.1)"``, ``"lognormal(1, 0.15)"`` with
    the factor's mean and standard deviation, ``"truncnormal(1, 0.2, 0.8,
    1.4)"``, ``"0.8..1.2"``). ``"body_mass"`` (kg) and ``"stature"`` (m)
    vary the person the model (its ``occupant``, or ``part``) stands for, as
    ``bodyvib scale`` scales it: ``{"body_mass": "normal(75, 12)"}``; the
    model's own body mass and stature come from its file's ``[subject]``,
    or ``from_mass`` / ``from_stature``.

    Per variant: the varied values, the elastic natural frequencies
    ``f1_hz`` …, the apparent-mass peak and each output's transmissibility
    peak (interpolated between the ``points``-point log grid's points over
    0.3–20 Hz) — the columns of ``bodyvib sweep``. With an input ``psd``
    (a pair of arrays: frequencies in Hz and acceleration PSD in
    (m/s²)²/Hz, log–log interpolated) or an ``input_class`` (``"EM6"``):
    each output's ``<output>_a_w`` (weighted by ``weighting``, default Wk
    along an axis and We about one) and, for one of the input's own
    motion, ``<output>_seat``. Variant i draws from its own stream of
    ``seed``, so any partition into batches (``start``) gives the same rows.

    Returns a pandas DataFrame when pandas is installed (or
    ``as_frame=True``), else a dict of numpy arrays. With ``percentiles``
    (``(5, 50, 95)``) it returns ``(rows, bands)``: the bands are the
    percentiles of each response magnitude per frequency, columns ``f_hz``,
    ``apparent_mass_p5`` … and ``<output>_p5`` … as ``sweep --bands``
    writes them (each within 0.39 % of the exact order statistic)."""
    psd = _psd_points(psd)
    columns, bands = _native.sweep(
        model, dict(vary), samples, seed, points, start, threads, part, from_mass,
        from_stature, psd, input_class, weighting,
        None if percentiles is None else [float(p) for p in percentiles],
    )
    if as_frame is None:
        try:
            import pandas  # noqa: F401, PLC0415
        except ImportError:
            as_frame = False
        else:
            as_frame = True
    if as_frame:
        import pandas as pd  # noqa: PLC0415

        columns = pd.DataFrame(columns)
        bands = None if bands is None else pd.DataFrame(bands)
    return columns if percentiles is None else (columns, bands)


def sensitivity(
    model: Model,
    vary: Mapping[str, Union[Tuple[float, float], str]],
    samples: int,
    *,
    method: str = "sobol",
    bootstrap: int = 100,
    levels: int = 4,
    seed: int = 1,
    points: int = 200,
    curves: bool = False,
    threads: Optional[int] = None,
    part: Optional[str] = None,
    from_mass: Optional[float] = None,
    from_stature: Optional[float] = None,
    psd: Optional[Tuple[Any, Any]] = None,
    input_class: Optional[str] = None,
    weighting: Optional[str] = None,
) -> Dict[str, Any]:
    """Global sensitivity of ``model``'s per-variant results (natural
    frequencies, peaks and, with ``psd`` or ``input_class``, each output's
    a_w and SEAT) to the draws ``vary`` makes, each draw one input, as
    ``bodyvib sensitivity`` computes it: ``method="sobol"`` (Saltelli's
    design of ``samples`` base samples, Jansen's first-order and total
    indices, ``bootstrap`` resamples for 95 % intervals; with ``curves``
    the indices of every curve at every frequency too) or ``"morris"``
    (``samples`` trajectories on a ``levels``-level grid: μ, μ*, σ).
    ``vary`` is as for ``sweep`` (``"body_mass"`` and ``"stature"``
    included). Returns the dict of ``bodyvib sensitivity --format json``:
    ``outputs[name]`` is a list of ``{"input", "first", "first_ci",
    "total", "total_ci"}`` (Sobol; ``None`` for an output that does not
    vary) or ``{"input", "mu", "mu_star", "sigma"}`` (Morris)."""
    psd = _psd_points(psd)
    return _json.loads(_native.sensitivity(
        model, dict(vary), samples, method, bootstrap, levels, seed, points, curves, threads,
        part, from_mass, from_stature, psd, input_class, weighting,
    ))


def fit(
    model: Model,
    targets: Sequence[Any],
    free: Union[Sequence[str], Mapping[str, Tuple[float, float]]],
    *,
    input: Optional[str] = None,
    starts: int = 12,
    seed: int = 1,
) -> FitResult:
    """Fits the ``free`` parameters of ``model`` (names, with factors in
    0.1–10 of their values, or a dict of factor bounds ``(lo, hi)``; an
    attached model's by prefix, or ``"all-stiffness"`` / ``"all-damping"``)
    to ``targets``, each a built-in reference (``"iso5982-stht"``, or
    ``"iso5982-stht:OUTPUT"``), a target CSV file (as ``bodyvib fit
    --target`` reads), or a dict of arrays: ``quantity``
    (``"apparent_mass"`` or an output's name), ``frequency_hz``,
    ``magnitude``, optionally ``phase_deg``, ``sd`` (standard deviations
    of the magnitude) or ``weight``, and ``name``. Multi-start
    Levenberg–Marquardt from ``starts`` Latin-hypercube starts of ``seed``,
    as ``bodyvib fit`` runs it. Returns a ``bodyvib.FitResult`` with the
    fitted model.

    Raises ``ValueError`` for targets, free parameters or bounds that are
    not what the call takes, ``bodyvib.AnalysisError`` when the response
    cannot be computed."""
    text = _native.fit(model, list(targets), free, input, starts, seed)
    return FitResult.from_json(model, _json.loads(text))


def seat_test(
    model: Model,
    input_class: str,
    *,
    persons: Sequence[Union[str, float]] = ("light", "heavy"),
    runs: int = 3,
    duration: float = 180.0,
    fs: float = 500.0,
    seed: int = 1,
    occupant: str = "occupant",
    occupant_mass: Optional[float] = None,
    platform: Optional[str] = None,
    seat_output: str = "seat_vertical",
    inert_mass: float = 75.0,
    damping_band: Tuple[float, float] = (0.5, 5.0),
    damping_amplitude: Optional[float] = None,
    tolerance: Optional[float] = None,
    max_seat: Optional[float] = None,
    max_transmissibility: Optional[float] = None,
) -> SeatTestResult:
    """The ISO 10326-1 seat test of ``model`` (a seat carrying an attached
    occupant) on ``input_class`` (EN ISO 7096 EM1–EM9, EN 13490 IT1–IT4,
    ISO 5007 AG1–AG3), as ``bodyvib seat-test``: each test person
    (``"light"`` 55 kg, ``"heavy"`` 98 kg, or a body mass in kg) the
    occupant scaled to it, ``runs`` runs of ``duration`` s at ``fs`` Hz,
    SEAT and the ±5 % check, and the damping test with an ``inert_mass``
    (kg) in place of the occupant; limits are yours (``max_seat``,
    ``max_transmissibility``). Runs with the GIL released, on all cores.
    Raises ValueError, ModelError, AnalysisError."""
    names = [p if isinstance(p, str) else f"{float(p)}kg" for p in persons]
    band = tuple(float(f) for f in damping_band)
    if len(band) != 2:
        raise ValueError("damping_band: give (f1, f2) in Hz")
    text = _native.seat_test(
        model,
        input_class,
        names,
        runs,
        float(duration),
        float(fs),
        seed,
        occupant,
        occupant_mass,
        platform,
        seat_output,
        float(inert_mass),
        band,
        damping_amplitude,
        tolerance,
        max_seat,
        max_transmissibility,
    )
    return SeatTestResult.from_json(_json.loads(text))
