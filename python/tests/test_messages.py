"""Every message the package raises that the other test files do not
reach: each one's class and text."""

import pickle

import numpy as np
import pytest

import bodyvib
from conftest import sdof_text


@pytest.fixture(scope="module")
def undamped():
    return bodyvib.Model.from_toml(sdof_text(zeta=0.0), "undamped.toml")


def test_array_arguments(system):
    with pytest.raises(ValueError, match="x: expected real numbers, not complex ones"):
        bodyvib.evaluate(np.ones(10) * 1j, 1000.0)
    with pytest.raises(ValueError, match="x: expected a one-dimensional array"):
        bodyvib.weight(3.0, 1000.0, "Wk")
    with pytest.raises(ValueError, match="x: expected an array of numbers"):
        bodyvib.weight(["a"], 1000.0, "Wk")
    with pytest.raises(ValueError, match="frequencies_hz: expected real numbers, not complex ones"):
        system.frf(np.array([1.0 + 1j]))
    with pytest.raises(ValueError, match="frequency 1e10 Hz|1e10|10000000000"):
        system.frf([1e10])


def test_model_text_too_large():
    text = "# " + "x" * (16 << 20)
    with pytest.raises(bodyvib.ModelError, match=r"big.toml: cannot read the file: \d+ bytes, more than the 16777216 a model file may have"):
        bodyvib.Model.from_toml(text, "big.toml")


def test_model_errors_pickle():
    with pytest.raises(bodyvib.ModelError) as info:
        bodyvib.Model.from_toml('format = "x"', "a.toml")
    again = pickle.loads(pickle.dumps(info.value))
    assert isinstance(again, bodyvib.ModelError)
    assert (again.file, again.line, again.column, again.reason) == ("a.toml", 1, 10, info.value.reason)
    assert str(again) == str(info.value)


def test_simulate_arguments(system):
    a = np.zeros(100)
    with pytest.raises(ValueError, match="kind: expected a string or a dict of strings by input name"):
        system.simulate(1000.0, {"seat": a}, kind=5)
    with pytest.raises(ValueError, match="inputs: the keys must be input names"):
        system.simulate(1000.0, {1: a})


def test_a_response_too_long_to_keep(system):
    n = (1 << 28) // 28 + 1  # 28 channels with the coordinates'
    with pytest.raises(ValueError, match=r"values are more than a response kept in memory may hold \(268435456\): simulate the record in parts"):
        system.simulate(1000.0, {"seat": np.zeros(n)}, coordinates=True)


def test_evaluate_file_arguments(tmp_path):
    path = tmp_path / "r.csv"
    t = np.arange(5000) / 1000.0
    np.savetxt(path, np.column_stack([t, np.sin(2 * np.pi * 5 * t)]), delimiter=",", header="t,z", comments="")
    with pytest.raises(ValueError, match="duration: -5 s is not a positive time"):
        bodyvib.evaluate_file(path, duration=-5.0)
    with pytest.raises(ValueError, match="weighting: "):
        bodyvib.evaluate_file(path, weighting="Wz")
    with pytest.raises(ValueError, match="τ|tau"):
        bodyvib.evaluate_file(path, tau=0.0)
    with pytest.raises(ValueError, match="threads 1000000: give 1 to"):
        bodyvib.evaluate_file(path, threads=1_000_000)
    empty = tmp_path / "empty.csv"
    empty.write_text("t,z\n")
    with pytest.raises(bodyvib.ExposureError, match="empty.csv: "):
        bodyvib.evaluate_file(empty)


def test_sweep_arguments(seated7, undamped):
    with pytest.raises(ValueError, match="vary: all-damping: no parameter of the model is a damping"):
        bodyvib.sweep(undamped, {"all-damping": (0.9, 1.1)}, 2)
    with pytest.raises(ValueError, match="vary: the keys must be parameter names"):
        bodyvib.sweep(seated7, {1: (0.9, 1.1)}, 2)
    with pytest.raises(ValueError, match=r"start \+ samples: beyond the variants' numbering \(2\^63\)"):
        bodyvib.sweep(seated7, {"k1z": (0.9, 1.1)}, 2, start=2**63)
    with pytest.raises(ValueError, match="points: "):
        bodyvib.sweep(seated7, {"k1z": (0.9, 1.1)}, 2, points=0)


def test_fit_reference_names(seated7):
    text = (
        'format = "bodyvib-model/1"\n'
        'coordinates = [{ name = "z", unit = "m" }]\n'
        'inputs = [{ name = "seat", symbol = "u", unit = "m" }]\n'
        'inertias = [{ value = 55, motion = "z" }]\n'
        'elements = [{ stiffness = "k", damping = 900, stretch = "z - u" }]\n'
        'outputs = [{ name = "mass", motion = "z" }]\n'
        "[parameters]\nk = 5.4e4\n"
    )
    sdof = bodyvib.Model.from_toml(text, "sdof.toml")
    assert sdof.parameters == {"k": 5.4e4}
    with pytest.raises(ValueError, match="target iso5982-stht: the model has no one output `head_vertical`"):
        bodyvib.fit(sdof, ["iso5982-stht"], ["k"])
    with pytest.raises(ValueError, match=r"target iso5982-stht:knee: the model has no output `knee` \(outputs: head_vertical, head_pitch\)"):
        bodyvib.fit(seated7, ["iso5982-stht:knee"], ["k1z"])


def test_fit_target_files(seated7, tmp_path):
    knee = tmp_path / "knee.csv"
    knee.write_text("f_hz,knee\n1,2\n")
    with pytest.raises(ValueError, match="knee.csv: line 1: column: `knee` is no output of the model"):
        bodyvib.fit(seated7, [knee], ["k1z"])
    with pytest.raises(ValueError, match="not a regular file"):
        bodyvib.fit(seated7, [tmp_path], ["k1z"])
    big = tmp_path / "big.csv"
    big.write_bytes(b"#" * ((16 << 20) + 1))
    with pytest.raises(ValueError, match="big.csv: more than the 16777216 bytes a target file may have"):
        bodyvib.fit(seated7, [big], ["k1z"])
    bad = tmp_path / "bad.csv"
    bad.write_text("f_hz,apparent_mass\n1,oops\n")
    with pytest.raises(ValueError, match="bad.csv: line 2: "):
        bodyvib.fit(seated7, [bad], ["k1z"])
    none = tmp_path / "none.csv"
    none.write_text("f_hz,apparent_mass,head_vertical\n1,,2\n2,,3\n")
    with pytest.raises(ValueError, match="none.csv: column `apparent_mass` has no values"):
        bodyvib.fit(seated7, [none], ["k1z"])


def test_fit_array_targets(seated7):
    f = np.array([1.0, 2.0, 4.0])
    good = {"quantity": "apparent_mass", "frequency_hz": f, "magnitude": np.array([80.0, 60.0, 40.0])}
    cases = [
        ({"frequency_hz": f, "magnitude": f}, r"targets\[0\]: `quantity` is missing"),
        (dict(good, frequency_hz=[], magnitude=[]), r"targets\[0\]: no points"),
        (dict(good, magnitude=[80.0, -1.0, 40.0]), r"targets\[0\]: frequencies and magnitudes must be positive and finite"),
        (dict(good, phase_deg=[0.0, np.nan, 0.0]), r"targets\[0\]: phase_deg must be finite"),
        (dict(good, sd=[1.0, 0.0, 1.0]), r"targets\[0\]: sd and weight must be positive and finite"),
        (dict(good, frequency_hz=[1.0, 2.0, 2e9]), r"targets\[0\] \(apparent_mass\): "),
    ]
    for target, message in cases:
        with pytest.raises(ValueError, match=message):
            bodyvib.fit(seated7, [target], ["k1z"])
    with pytest.raises(ValueError, match=r"targets: 1000002 points in all, more than the 1000000 one fit takes"):
        n = 500_001
        many = dict(good, frequency_hz=np.linspace(1, 10, n), magnitude=np.ones(n))
        bodyvib.fit(seated7, [many, many], ["k1z"])
    with pytest.raises(ValueError, match=r"targets\[0\]: expected a reference name, a target file or a dict of arrays"):
        bodyvib.fit(seated7, [5], ["k1z"])
    with pytest.raises(ValueError, match=r"free: k1z: expected a pair of factors \(lo, hi\)"):
        bodyvib.fit(seated7, [good], {"k1z": 2.0})
    with pytest.raises(ValueError, match="free: name at least one parameter"):
        bodyvib.fit(seated7, [good], {})


def test_a_fit_that_cannot_say_its_correlations(seated7):
    # Two points and two parameters: no residual left to estimate the spread.
    f = np.array([2.0, 5.0])
    am = np.abs(seated7.assemble().frf(f).apparent_mass)
    r = bodyvib.fit(seated7, [{"quantity": "apparent_mass", "frequency_hz": f, "magnitude": am}],
                    ["k1z", "c1z"], starts=2)
    assert r.correlation.shape == (2, 2)


def test_result_lookups(system):
    r = system.frf([1.0])
    with pytest.raises(KeyError, match=r"no output `knee` \(outputs: head_vertical, head_pitch\)"):
        r.transmissibility("knee")
    t = system.simulate(1000.0, {"seat": np.zeros(10)})
    with pytest.raises(KeyError, match="no channel `knee` "):
        t["knee"]
    e = bodyvib.evaluate(np.sin(np.arange(5000) / 10.0), 1000.0)
    report = bodyvib.ExposureReport(context="health", axes=[e], a_v=e.a_w, data={})
    with pytest.raises(KeyError, match=r"no axis `x` \(axes: z\)"):
        report.axis("x")
