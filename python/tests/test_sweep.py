"""Sweeps: the command line's rows, batches that partition the same rows,
and the errors."""

import io
import os
import pathlib
import subprocess

import numpy as np
import pytest

import bodyvib

VARY = {"k1z": (0.8, 1.2), "c1z": (0.7, 1.3)}


def cli():
    """The bodyvib binary `cargo test` builds (BODYVIB_BIN overrides)."""
    given = os.environ.get("BODYVIB_BIN")
    if given:
        return given
    root = pathlib.Path(__file__).resolve().parents[2]
    for profile in ("debug", "release"):
        p = root / "target" / profile / "bodyvib"
        if p.exists():
            return str(p)
    pytest.skip("no bodyvib binary built (cargo build, or set BODYVIB_BIN)")


def test_sweep_rows_equal_the_command_line(seated7):
    pd = pytest.importorskip("pandas")
    out = subprocess.run(
        [cli(), "sweep", "seated7", "--vary", "k1z=0.8..1.2", "--vary", "c1z=0.7..1.3",
         "--samples", "40", "--seed", "11"],
        check=True, capture_output=True, text=True,
    ).stdout
    expected = pd.read_csv(io.StringIO(out))
    got = bodyvib.sweep(seated7, VARY, 40, seed=11)
    assert list(got.columns) == list(expected.columns)
    # The CSV holds each number in its shortest exact form (ryu).
    pd.testing.assert_frame_equal(got, expected, check_exact=True, check_dtype=False)


def parabola_peak(f, m):
    """The largest of m inside the grid, refined by the parabola through its
    three grid points in ln f (numpy's polyfit), or the grid's end."""
    k = int(np.argmax(m))
    if k == 0 or k == len(m) - 1:
        return f[k], m[k]
    x = np.log(f[k - 1:k + 2])
    a, b, c = np.polyfit(x, m[k - 1:k + 2], 2)
    xv = -b / (2 * a)
    return np.exp(xv), np.polyval([a, b, c], xv)


def test_a_row_against_scipy_and_a_dense_solve(seated7):
    """Each row's frequencies are eigh of (K, M) at its values, its peaks
    those of a dense numpy solve on the same grid, refined by a parabola."""
    import scipy.linalg

    from test_system import dense_frf

    rows = bodyvib.sweep(seated7, VARY, 3, seed=9, as_frame=False)
    f = np.geomspace(0.3, 20.0, 200)
    for i in range(3):
        model = seated7.with_parameters(**{name: rows[name][i] for name in VARY})
        system = model.assemble()
        w2 = scipy.linalg.eigh(system.K, system.M, eigvals_only=True)
        got = [rows[f"f{k + 1}_hz"][i] for k in range(len(w2))]
        np.testing.assert_allclose(got, np.sqrt(w2) / (2 * np.pi), rtol=1e-9)
        y, am = dense_frf(system, f)
        hz, kg = parabola_peak(f, np.abs(am))
        assert rows["apparent_mass_peak_hz"][i] == pytest.approx(hz, rel=1e-9)
        assert rows["apparent_mass_peak_kg"][i] == pytest.approx(kg, rel=1e-8)
        for j, name in enumerate(system.outputs):
            hz, t = parabola_peak(f, np.abs(y[:, j]))
            assert rows[f"{name}_peak_hz"][i] == pytest.approx(hz, rel=1e-9)
            assert rows[f"{name}_peak"][i] == pytest.approx(t, rel=1e-8)


def test_bands_are_the_percentiles_of_the_variants_curves(seated7, tmp_path):
    """`sweep --bands`: each column is numpy's percentile, over the variants
    the same seed gives, of the curves a dense numpy solve gives, within
    the bands' stated 0.39 %."""
    from test_system import dense_frf

    n = 300
    bands = tmp_path / "bands.csv"
    subprocess.run(
        [cli(), "sweep", "seated7", "--vary", "k1z=0.8..1.2", "--vary", "c1z=0.7..1.3",
         "--samples", str(n), "--seed", "4", "--percentiles", "5,50,95",
         "--bands", str(bands), "--output", str(tmp_path / "rows.csv")],
        check=True, capture_output=True, text=True,
    )
    header = bands.read_text().splitlines()[0].split(",")
    table = np.loadtxt(bands, delimiter=",", skiprows=1)
    rows = bodyvib.sweep(seated7, VARY, n, seed=4, as_frame=False)
    f = table[:, 0]
    np.testing.assert_allclose(f, np.geomspace(0.3, 20.0, 200), rtol=1e-12)
    curves = {"apparent_mass": [], "head_vertical": [], "head_pitch": []}
    for i in range(n):
        model = seated7.with_parameters(**{name: rows[name][i] for name in VARY})
        system = model.assemble()
        y, am = dense_frf(system, f)
        curves["apparent_mass"].append(np.abs(am))
        for j, name in enumerate(system.outputs):
            curves[name].append(np.abs(y[:, j]))
    assert header[0] == "f_hz"
    for name, c in curves.items():
        for p in (5, 50, 95):
            want = np.percentile(np.array(c), p, axis=0)
            got = table[:, header.index(f"{name}_p{p}")]
            np.testing.assert_allclose(got, want, rtol=3.95e-3, err_msg=f"{name}_p{p}")


def test_batches_partition_the_same_rows(seated7):
    whole = bodyvib.sweep(seated7, VARY, 30, seed=2, as_frame=False)
    parts = [bodyvib.sweep(seated7, VARY, n, seed=2, start=s, as_frame=False)
             for s, n in ((0, 7), (7, 16), (23, 7))]
    for name, column in whole.items():
        np.testing.assert_array_equal(column, np.concatenate([p[name] for p in parts]))


def test_all_stiffness_and_prefixed_names():
    seat = bodyvib.Model.load("seated7-on-cushion")
    got = bodyvib.sweep(seat, {"occupant.k1z": (0.9, 1.1)}, 5, as_frame=False)
    assert "occupant.k1z" in got
    every = bodyvib.sweep(bodyvib.Model.load("seated7"), {"all-stiffness": (0.9, 1.1)}, 3, as_frame=False)
    assert {"k1z", "k1x"} <= set(every)


def test_factors_as_a_list_or_an_array(seated7):
    a = bodyvib.sweep(seated7, {"k1z": (0.8, 1.2)}, 4, as_frame=False)
    b = bodyvib.sweep(seated7, {"k1z": [0.8, 1.2]}, 4, as_frame=False)
    c = bodyvib.sweep(seated7, {"k1z": np.array([0.8, 1.2])}, 4, as_frame=False)
    np.testing.assert_array_equal(a["k1z"], b["k1z"])
    np.testing.assert_array_equal(a["k1z"], c["k1z"])


def test_sweep_errors(seated7):
    with pytest.raises(ValueError, match="vary: the model has no parameter `k9`"):
        bodyvib.sweep(seated7, {"k9": (0.9, 1.1)}, 5)
    with pytest.raises(ValueError, match="the factors must satisfy 0 < LO <= HI"):
        bodyvib.sweep(seated7, {"k1z": (1.2, 0.8)}, 5)
    with pytest.raises(ValueError, match="vary: k1z: expected a pair of factors"):
        bodyvib.sweep(seated7, {"k1z": 1.1}, 5)
    with pytest.raises(ValueError, match="vary: k1z: `gamma.1, 2.`: no distribution `gamma`"):
        bodyvib.sweep(seated7, {"k1z": "gamma(1, 2)"}, 5)
    with pytest.raises(ValueError, match="use lognormal"):
        bodyvib.sweep(seated7, {"k1z": "normal(1, 0.5)"}, 5)
    with pytest.raises(ValueError, match="samples: ask for at least one variant"):
        bodyvib.sweep(seated7, VARY, 0)
    with pytest.raises(ValueError, match="more than the 268435456 values one call returns"):
        bodyvib.sweep(seated7, VARY, 10**9)
    with pytest.raises(ValueError, match="threads: give 1 to"):
        bodyvib.sweep(seated7, VARY, 5, threads=0)
    with pytest.raises(ValueError, match="vary: parameter `k1z` is varied twice"):
        bodyvib.sweep(seated7, {"k1z": (0.9, 1.1), "all-stiffness": (0.9, 1.1)}, 5)


def test_sweep_takes_distributions(seated7):
    # The factor's own mean and standard deviation (lognormal), within
    # four standard errors of 4000 draws.
    rows = bodyvib.sweep(seated7, {"k1z": "lognormal(1, 0.15)"}, 4000, seed=3, as_frame=False)
    factor = np.asarray(rows["k1z"]) / 121300.0
    assert abs(factor.mean() - 1.0) < 4 * 0.15 / np.sqrt(4000)
    assert abs(factor.std(ddof=1) / 0.15 - 1.0) < 0.05
    assert factor.min() > 0


def test_people_exposure_and_bands_equal_the_command_line(seated7, tmp_path):
    """`body_mass`, `--psd` and `--bands` through Python: the command line's
    rows and bands, exactly."""
    pd = pytest.importorskip("pandas")
    bands = tmp_path / "bands.csv"
    out = subprocess.run(
        [cli(), "sweep", "seated7", "--vary", "body_mass=normal(75,12)", "--vary", "c1z=0.7..1.3",
         "--samples", "50", "--seed", "5", "--psd", "0.5-20:0.1", "--bands", str(bands),
         "--percentiles", "10,90"],
        check=True, capture_output=True, text=True,
    ).stdout
    expected = pd.read_csv(io.StringIO(out))
    rows, got_bands = bodyvib.sweep(
        seated7, {"body_mass": "normal(75,12)", "c1z": (0.7, 1.3)}, 50, seed=5,
        psd=([0.5, 20.0], [0.1, 0.1]), percentiles=[10, 90],
    )
    assert list(rows.columns) == list(expected.columns)
    assert "body_mass" in rows and "head_vertical_a_w" in rows and "head_vertical_seat" in rows
    pd.testing.assert_frame_equal(rows, expected, check_exact=True, check_dtype=False)
    pd.testing.assert_frame_equal(got_bands, pd.read_csv(bands), check_exact=True, check_dtype=False)


def test_a_w_and_seat_are_the_integral_of_a_dense_solve(seated7):
    """a_w = (∫ G |H|² |Wk|² df)^½ by numpy's trapezoid rule on 20 000
    points of a dense solve and the ISO 8041-1 Wk formula (test_exposure's);
    SEAT = that over the input's own."""
    from test_exposure import WK, weighting
    from test_system import dense_frf

    rows = bodyvib.sweep(seated7, {"k1z": (0.7, 1.3)}, 3, seed=2, psd=([0.5, 20.0], [0.1, 0.1]),
                         as_frame=False)
    f = np.geomspace(0.5, 20.0, 20000)
    wk2 = weighting(f, **WK) ** 2
    floor = np.sqrt(np.trapezoid(0.1 * wk2, f))
    for i in range(3):
        system = seated7.with_parameters(k1z=rows["k1z"][i]).assemble()
        y, _ = dense_frf(system, f)
        a_w = np.sqrt(np.trapezoid(0.1 * np.abs(y[:, 0]) ** 2 * wk2, f))
        assert rows["head_vertical_a_w"][i] == pytest.approx(a_w, rel=1e-5)
        assert rows["head_vertical_seat"][i] == pytest.approx(a_w / floor, rel=1e-5)


def test_person_and_exposure_errors(seated7):
    with pytest.raises(ValueError, match="weighting: give the input's PSD too"):
        bodyvib.sweep(seated7, VARY, 2, weighting="Wk")
    with pytest.raises(ValueError, match="weighting: unknown weighting `Wq`"):
        bodyvib.sweep(seated7, VARY, 2, psd=([1, 2], [1, 1]), weighting="Wq")
    with pytest.raises(ValueError, match="psd: 2 frequencies and 1 levels"):
        bodyvib.sweep(seated7, VARY, 2, psd=([1, 2], [1]))
    with pytest.raises(ValueError, match="psd: PSD frequencies must increase"):
        bodyvib.sweep(seated7, VARY, 2, psd=([2, 1], [1, 1]))
    with pytest.raises(ValueError, match="psd, input_class: give one input, not both"):
        bodyvib.sweep(seated7, VARY, 2, psd=([1, 2], [1, 1]), input_class="EM6")
    with pytest.raises(ValueError, match="input_class: no class `EM77`"):
        bodyvib.sweep(seated7, VARY, 2, input_class="EM77")
    with pytest.raises(ValueError, match="percentiles: 150 is not a percentile"):
        bodyvib.sweep(seated7, VARY, 2, percentiles=[5, 150])
    with pytest.raises(ValueError, match="vary: stature: .*does not state the stature"):
        bodyvib.sweep(seated7, {"stature": "normal(1.75, 0.07)"}, 2)
    rows = bodyvib.sweep(seated7, {"stature": "normal(1.75, 0.07)"}, 3, from_stature=1.75,
                         as_frame=False)
    assert len(rows["stature"]) == 3
