"""`bodyvib sensitivity` against SALib on the same evaluations: SALib's
`sobol.analyze` of the outputs the command wrote (in SALib's sample order)
gives the same total indices (both Jansen's estimator) and first-order
indices within the intervals (SALib uses Saltelli 2010's estimator, the
command Jansen's). Skipped without SALib."""

import json
import subprocess

import numpy as np
import pytest

from test_sweep import cli


def test_sobol_indices_match_salib_on_the_same_evaluations(tmp_path):
    sobol = pytest.importorskip("SALib.analyze.sobol")
    names = ["k1z", "k4z", "kt3", "c4z", "m3"]
    evals, out = tmp_path / "e.csv", tmp_path / "s.json"
    cmd = [cli(), "sensitivity", "seated7", "--samples", "2048", "--bootstrap", "200",
           "--evaluations", str(evals), "--format", "json", "--output", str(out)]
    for n in names:
        cmd += ["--vary", f"{n}=0.8..1.2"]
    subprocess.run(cmd, check=True, capture_output=True)
    ours = json.loads(out.read_text())
    data = np.genfromtxt(evals, delimiter=",", names=True)
    problem = {"num_vars": len(names), "names": names, "bounds": [[0.0, 1.0]] * len(names)}
    for output in ("apparent_mass_peak_hz", "f4_hz", "head_vertical_peak"):
        y = np.asarray(data[output], float)
        r = sobol.analyze(problem, y, calc_second_order=False, num_resamples=200, seed=1)
        got = ours["outputs"][output]
        for i, g in enumerate(got):
            assert g["input"] == names[i]
            assert g["total"] == pytest.approx(r["ST"][i], rel=1e-9, abs=1e-12), output
            # Two estimators of one index: within their intervals of each other.
            tol = 2 * max(g["first_ci"], r["S1_conf"][i]) + 1e-3
            assert abs(g["first"] - r["S1"][i]) < tol, (output, names[i], g, r["S1"][i])


def test_the_package_gives_the_command_lines_report(tmp_path):
    """`bodyvib.sensitivity` is `bodyvib sensitivity --format json`, number for
    number, for Sobol (with a body-mass draw and an input class) and Morris."""
    import bodyvib

    model = bodyvib.Model.load("seated7-on-cushion")
    cases = [
        ({"kc": (0.7, 1.3), "body_mass": "normal(75,12)"}, dict(samples=64, bootstrap=20,
                                                                 input_class="EM6"),
         ["--vary", "kc=0.7..1.3", "--vary", "body_mass=normal(75,12)", "--samples", "64",
          "--bootstrap", "20", "--input-class", "EM6"]),
        ({"kc": (0.7, 1.3), "occupant.k1z": (0.8, 1.2)}, dict(samples=30, method="morris"),
         ["--vary", "kc=0.7..1.3", "--vary", "occupant.k1z=0.8..1.2", "--samples", "30",
          "--method", "morris"]),
    ]
    for vary, kwargs, flags in cases:
        out = subprocess.run([cli(), "sensitivity", "seated7-on-cushion", *flags, "--format", "json"],
                             check=True, capture_output=True, text=True).stdout
        want = json.loads(out)
        got = bodyvib.sensitivity(model, vary, **kwargs)
        want["model"] = got["model"]  # the preset's name as each was given
        assert got == want


def test_sensitivity_errors():
    import bodyvib

    model = bodyvib.Model.load("seated7")
    with pytest.raises(ValueError, match='method: `sobl` is not "sobol" or "morris"'):
        bodyvib.sensitivity(model, {"k1z": (0.8, 1.2)}, 10, method="sobl")
    with pytest.raises(ValueError, match="curves: per-frequency indices are computed by"):
        bodyvib.sensitivity(model, {"k1z": (0.8, 1.2)}, 10, method="morris", curves=True)
    with pytest.raises(ValueError, match="more than the 8388608 one analysis makes"):
        bodyvib.sensitivity(model, {"k1z": (0.8, 1.2)}, 10**7)
    with pytest.raises(ValueError, match="vary: the model has no parameter `k9`"):
        bodyvib.sensitivity(model, {"k9": (0.8, 1.2)}, 10)
