"""Fitting: parameters recovered from curves the model itself gives at
known values; the command line's result on a built-in reference; errors."""

import json
import subprocess

import numpy as np
import pytest

import bodyvib
from test_sweep import cli


def curves_at(model, f):
    r = model.assemble().frf(f)
    return [
        {"quantity": "apparent_mass", "frequency_hz": f, "magnitude": np.abs(r.apparent_mass),
         "phase_deg": np.angle(r.apparent_mass, deg=True)},
        {"quantity": "head_vertical", "frequency_hz": f,
         "magnitude": np.abs(r.transmissibility("head_vertical")), "name": "synthetic"},
    ]


def test_fit_recovers_known_values(seated7):
    p = seated7.parameters
    truth = {"k1z": 1.3 * p["k1z"], "c1z": 0.8 * p["c1z"]}
    f = np.geomspace(0.5, 20.0, 40)
    targets = curves_at(seated7.with_parameters(**truth), f)
    result = bodyvib.fit(seated7, targets, {"k1z": (0.5, 2.0), "c1z": (0.5, 2.0)}, starts=4)
    assert result.converged
    for name, value in truth.items():
        assert abs(result.parameters[name] / value - 1) < 1e-6, name
    assert result.residual_rms < 1e-8
    assert result.model.parameters["k1z"] == result.parameters["k1z"]
    assert [t["column"] for t in result.targets] == ["apparent_mass", "head_vertical"]
    assert result.correlation.shape == (2, 2)


def test_fit_equals_the_command_line(seated7):
    out = subprocess.run(
        [cli(), "fit", "seated7", "--target", "iso5982-stht", "--free", "k1z,c1z",
         "--starts", "3", "--seed", "5", "--format", "json"],
        check=True, capture_output=True, text=True,
    ).stdout
    expected = json.loads(out)
    got = bodyvib.fit(seated7, ["iso5982-stht"], ["k1z", "c1z"], starts=3, seed=5)
    assert got.data["parameters"] == expected["parameters"]
    assert got.cost == expected["cost"]


def test_fit_reads_a_target_file(seated7, tmp_path):
    f = np.geomspace(1.0, 10.0, 12)
    am = np.abs(seated7.with_parameters(k1z=1.2 * seated7.parameters["k1z"]).assemble().frf(f).apparent_mass)
    path = tmp_path / "am.csv"
    np.savetxt(path, np.column_stack([f, am]), delimiter=",", header="f_hz,apparent_mass", comments="")
    result = bodyvib.fit(seated7, [path], ["k1z"], starts=2)
    assert abs(result.parameters["k1z"] / (1.2 * seated7.parameters["k1z"]) - 1) < 1e-6
    assert result.targets[0]["name"] == str(path)


def test_fit_errors(seated7, tmp_path):
    f = np.geomspace(0.5, 20.0, 10)
    good = curves_at(seated7, f)[:1]
    with pytest.raises(ValueError, match="free: the model has no parameter `k9`"):
        bodyvib.fit(seated7, good, ["k9"])
    with pytest.raises(ValueError, match="free: k1z: the factors must satisfy 0 < lo <= hi"):
        bodyvib.fit(seated7, good, {"k1z": (2.0, 1.0)})
    with pytest.raises(ValueError, match="free: expected a list of names"):
        bodyvib.fit(seated7, good, "k1z")
    with pytest.raises(ValueError, match="starts: give 1 to 10000"):
        bodyvib.fit(seated7, good, ["k1z"], starts=0)
    with pytest.raises(ValueError, match=r"input: the model has no input `floor` \(inputs: seat, or all\)"):
        bodyvib.fit(seated7, good, ["k1z"], input="floor")
    with pytest.raises(ValueError, match=r"targets\[0\]: `magnitude` is missing"):
        bodyvib.fit(seated7, [{"quantity": "apparent_mass", "frequency_hz": f}], ["k1z"])
    with pytest.raises(ValueError, match=r"targets\[0\]: phase_deg has 3 values for 10 frequencies"):
        bodyvib.fit(seated7, [dict(good[0], phase_deg=[0, 0, 0])], ["k1z"])
    with pytest.raises(ValueError, match=r"targets\[0\]: quantity: `knee` is no output of the model"):
        bodyvib.fit(seated7, [dict(good[0], quantity="knee")], ["k1z"])
    with pytest.raises(ValueError, match=r"targets\[0\]: give sd or weight, not both"):
        bodyvib.fit(seated7, [dict(good[0], sd=np.ones(10), weight=np.ones(10))], ["k1z"])
    with pytest.raises(ValueError, match="missing.csv: cannot read"):
        bodyvib.fit(seated7, [str(tmp_path / "missing.csv")], ["k1z"])
    with pytest.raises(ValueError, match="targets: give at least one target"):
        bodyvib.fit(seated7, [], ["k1z"])
    with pytest.raises(ValueError, match="free: parameter `k1z` is free twice"):
        bodyvib.fit(seated7, good, {"k1z": (0.5, 2), "all-stiffness": (0.5, 2)})
    with pytest.raises(ValueError, match="cannot determine"):
        bodyvib.fit(seated7, [dict(good[0], frequency_hz=f[:1], magnitude=good[0]["magnitude"][:1],
                                   phase_deg=None)], ["k1z", "c1z"])
