"""Weighting and evaluation against a numpy implementation of the ISO
8041-1 weighting formulas, the ISO 8041-1 Annex B values, closed forms of
a sine, and the file route against the array route."""

import numpy as np
import pytest

import bodyvib

# ISO 2631-1:1997 Table A.2 (ISO 8041-1:2017 Table 3): Wk and Wd, f in Hz.
WK = dict(f1=0.4, f2=100.0, f3=12.5, f4=12.5, q4=0.63, f5=2.37, q5=0.91, f6=3.35, q6=0.91)
WD = dict(f1=0.4, f2=100.0, f3=2.0, f4=2.0, q4=0.63, f5=None, q5=None, f6=None, q6=None)


def weighting(f, f1, f2, f3, f4, q4, f5, q5, f6, q6):
    """|W(f)| = |Hh Hl Ht Hs| of ISO 8041-1:2017 5.6, in numpy."""
    s = 2j * np.pi * np.asarray(f, dtype=float)
    w = lambda x: 2 * np.pi * x  # noqa: E731
    hh = s**2 / (s**2 + w(f1) / np.sqrt(0.5) * s + w(f1) ** 2)
    hl = w(f2) ** 2 / (s**2 + w(f2) / np.sqrt(0.5) * s + w(f2) ** 2)
    ht = (1 + s / w(f3)) / (1 + s / (q4 * w(f4)) + (s / w(f4)) ** 2)
    hs = 1.0
    if f5 is not None:
        hs = (1 + s / (q5 * w(f5)) + (s / w(f5)) ** 2) / (1 + s / (q6 * w(f6)) + (s / w(f6)) ** 2) * (w(f5) / w(f6)) ** 2
    return np.abs(hh * hl * ht * hs)


def test_the_numpy_weighting_reproduces_annex_b():
    # ISO 8041-1:2017 Annex B, at 10^(n/10) Hz.
    assert abs(weighting(10**0.6, **WK) - 0.9648) < 5e-4
    assert abs(weighting(10**0.8, **WK) - 1.054) < 5e-4
    assert abs(weighting(1.0, **WD) - 1.011) < 5e-4


def sine(fs, seconds, f_hz, rms=1.0):
    t = np.arange(int(fs * seconds)) / fs
    return np.sqrt(2) * rms * np.sin(2 * np.pi * f_hz * t)


@pytest.mark.parametrize("f_hz", [0.5, 1.0, 2.5, 6.3, 16.0, 40.0])
def test_weight_of_a_sine_is_its_weighting(f_hz):
    fs = 1000.0
    x = sine(fs, 40.0, f_hz)
    y = bodyvib.weight(x, fs, "Wk")
    assert y.shape == x.shape
    settled = y[len(y) // 2 :]
    rms = np.sqrt(np.mean(settled**2))
    assert abs(rms / weighting(f_hz, **WK) - 1) < 5e-3


def test_evaluate_of_a_sine():
    fs, seconds = 1000.0, 60.0
    x = sine(fs, seconds, 10**0.8)
    e = bodyvib.evaluate(x, fs, axis="z", context="health")
    assert (e.weighting, e.k, e.axis) == ("Wk", 1.0, "z")
    assert abs(e.a_w - 1.054) < 5e-3
    # A steady sine: VDV = a_w (1.5 T)^¼ (mean of sin⁴ 3/8, of sin² 1/2).
    assert abs(e.vdv / (e.a_w * (1.5 * seconds) ** 0.25) - 1) < 5e-3
    assert not e.basic_method_may_underestimate
    assert abs(e.unweighted_rms - 1) < 1e-3
    # Fore-aft for health: Wd and k = 1.4.
    ex = bodyvib.evaluate(sine(fs, seconds, 1.0), fs, axis="x", context="health")
    assert (ex.weighting, ex.k) == ("Wd", 1.4) and abs(ex.a_w - 1.011) < 1e-2


def test_evaluate_spectrum_on_request():
    fs = 1000.0
    e = bodyvib.evaluate(sine(fs, 60.0, 1.0), fs, axis="x", spectrum=True)
    band = list(e.spectrum["nominal_hz"]).index(1.0)
    assert abs(e.spectrum["rms"][band] - 1) < 0.01
    assert bodyvib.evaluate(sine(fs, 10.0, 1.0), fs).spectrum["nominal_hz"].size == 0


def test_evaluate_file_equals_evaluate(tmp_path):
    fs = 500.0
    z = sine(fs, 20.0, 5.0, rms=0.7)
    x = sine(fs, 20.0, 1.6, rms=0.2)
    t = np.arange(len(z)) / fs
    path = tmp_path / "record.csv"
    np.savetxt(path, np.column_stack([t, x, z]), delimiter=",", header="t,x,z", comments="")
    report = bodyvib.evaluate_file(path, duration="2h")
    assert [a.axis for a in report.axes] == ["x", "z"]
    for name, signal in (("x", x), ("z", z)):
        direct = bodyvib.evaluate(signal, fs, axis=name)
        got = report.axis(name)
        assert abs(got.a_w / direct.a_w - 1) < 1e-9
        assert abs(got.vdv / direct.vdv - 1) < 1e-9
    # A(8) = k·a_w of the worst axis × √(2 h / 8 h) (ISO 2631-1 Eq. B.3).
    worst = max(a.k * a.a_w for a in report.axes)
    assert abs(report.a8 - worst * 0.5) < 1e-9
    assert report.directive["a8"]["action_value"] == 0.5
    assert report.context == "health" and report.axes[0].file == str(path)


def test_exposure_errors(tmp_path):
    x = sine(1000.0, 1.0, 5.0)
    with pytest.raises(ValueError, match="axis `w`: expected x, y, z, rx, ry or rz"):
        bodyvib.evaluate(x, 1000.0, axis="w")
    with pytest.raises(ValueError, match="context: "):
        bodyvib.evaluate(x, 1000.0, context="leisure")
    with pytest.raises(ValueError, match="rx"):
        bodyvib.evaluate(x, 1000.0, axis="rx", context="health")
    with pytest.raises(ValueError):
        bodyvib.evaluate(x, -1.0)
    with pytest.raises(ValueError, match="weighting: "):
        bodyvib.weight(x, 1000.0, "Wz")
    with pytest.raises(ValueError, match="x: sample 3 is not finite"):
        bodyvib.weight(np.array([0.0, 0.0, 0.0, np.inf]), 1000.0, "Wk")
    with pytest.raises(ValueError, match="x: sample 1 is not finite"):
        bodyvib.evaluate(np.array([0.0, np.nan]), 1000.0)
    with pytest.raises(bodyvib.ExposureError, match="missing.csv: "):
        bodyvib.evaluate_file(tmp_path / "missing.csv")
    bad = tmp_path / "bad.csv"
    bad.write_text("t,z\n0,1\n0.001,oops\n")
    with pytest.raises(bodyvib.ExposureError, match="bad.csv"):
        bodyvib.evaluate_file(bad)
    with pytest.raises(ValueError, match="duration: "):
        bodyvib.evaluate_file(bad, duration="two hours")
    good = tmp_path / "good.csv"
    good.write_text("t,z\n" + "".join(f"{k / 100},{(-1) ** k}\n" for k in range(1000)))
    with pytest.raises(ValueError, match="no column `az`"):
        bodyvib.evaluate_file(good, columns=["z=az"])


def test_a_bare_number_shorter_than_the_record_warns(tmp_path):
    path = tmp_path / "r.csv"
    t = np.arange(20_000) / 1000.0
    np.savetxt(path, np.column_stack([t, np.sin(2 * np.pi * 4 * t)]), delimiter=",", header="t,z", comments="")
    with pytest.warns(UserWarning, match=r"duration '8' is 8 s \(a bare number is seconds\), shorter than the record's 20 s"):
        report = bodyvib.evaluate_file(path, duration="8")
    assert report.exposure_s == 8.0


def test_rail_comfort_from_a_file(tmp_path):
    """EN 12299 from Python: steady sines of known weighted r.m.s. (ISO
    8041-1 Annex B: |Wd(1 Hz)| = 1.011, |Wb(6.31 Hz)| = 1.054) give
    N_MV = 6 sqrt(a_x² + a_y² + a_z²)."""
    fs = 250.0
    t = np.arange(int(fs * 301)) / fs
    x, y, z = sine(fs, 301, 1.0, rms=0.1), sine(fs, 301, 1.0, rms=0.2), sine(fs, 301, 10**0.8, rms=0.3)
    path = tmp_path / "ride.csv"
    np.savetxt(path, np.column_stack([t, x, y, z]), delimiter=",", header="t,x,y,z", comments="")
    report = bodyvib.evaluate_file(path, context="rail-comfort", spectrum=False)
    n_mv = 6 * np.sqrt((0.1 * 1.011) ** 2 + (0.2 * 1.011) ** 2 + (0.3 * 1.054) ** 2)
    assert report.en12299["n_mv"] == pytest.approx(n_mv, rel=1e-3)
    assert report.en12299["n_va"] is None
    assert len(report.en12299["continuous"]["cc_z"]) == 297


def test_a_long_signal_in_stretches_is_the_one_pass_result():
    # Two stretches of 2^18 samples at 200 Hz (44 min): noise on gravity
    # with a shock near the join.
    fs = 200.0
    rng = np.random.default_rng(7)
    x = 9.81 + np.convolve(rng.standard_normal(1 << 19), np.ones(4) / 4, mode="same")
    x[(1 << 18) + 100 : (1 << 18) + 140] += 15.0
    one = bodyvib.evaluate(x, fs, spectrum=True)
    two = bodyvib.evaluate(x, fs, spectrum=True, threads=2)
    for key in ("a_w", "vdv", "mtvv", "mtvv_exponential", "peak", "unweighted_rms"):
        a, b = getattr(one, key), getattr(two, key)
        assert abs(a - b) <= 1e-12 * abs(a), key
    assert (one.peak_time_s, one.mtvv_time_s) == (two.peak_time_s, two.mtvv_time_s)
    np.testing.assert_allclose(two.spectrum["rms"], one.spectrum["rms"], rtol=1e-12)
    with pytest.raises(ValueError, match="threads 0: give 1 to"):
        bodyvib.evaluate(x[:1000], fs, threads=0)
    with pytest.raises(ValueError, match="threads -1: give 1 to"):
        bodyvib.evaluate(x[:1000], fs, threads=-1)
