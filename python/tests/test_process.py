"""What crosses threads and processes: results, models and systems pickle;
heavy calls release the GIL."""

import pickle
import threading
import time

import numpy as np
import pytest

import bodyvib


def roundtrip(x):
    return pickle.loads(pickle.dumps(x))


def test_models_and_systems_pickle(seated7):
    model = seated7.with_parameters(k1z=1.4e5)
    again = roundtrip(model)
    assert again.parameters == model.parameters
    system = model.assemble()
    s2 = roundtrip(system)
    np.testing.assert_array_equal(s2.K, system.K)
    assert s2.model.parameters["k1z"] == 1.4e5
    prefixed = bodyvib.Model.load("seated7-on-cushion").with_parameters(**{"occupant.k1z": 1.3e5})
    assert roundtrip(prefixed).parameters["occupant.k1z"] == 1.3e5


def test_a_model_from_a_relative_path_pickles_with_its_path_made_absolute(tmp_path, monkeypatch):
    # A seat file that attaches a file beside it: found again from elsewhere.
    (tmp_path / "occupant.toml").write_text(bodyvib.Model.load("seated7").text)
    host = bodyvib.Model.load("seated7-on-cushion").text.replace('model = "seated7"', 'model = "occupant.toml"')
    assert 'model = "occupant.toml"' in host
    (tmp_path / "seat.toml").write_text(host)
    monkeypatch.chdir(tmp_path)
    model = bodyvib.Model.load("seat.toml")
    data = pickle.dumps(model)
    monkeypatch.chdir(tmp_path.parent)
    again = pickle.loads(data)
    assert again.origin == str(tmp_path / "seat.toml")
    np.testing.assert_array_equal(again.assemble().K, model.assemble().K)


def test_results_pickle(system, tmp_path):
    f = np.geomspace(0.5, 20, 50)
    x = np.sin(2 * np.pi * 4 * np.arange(3000) / 1000.0)
    results = [
        system.modes(),
        system.damped_modes(),
        system.frf(f),
        system.state_space(),
        system.simulate(1000.0, {"seat": x}),
        bodyvib.evaluate(x, 1000.0, spectrum=True),
    ]
    for r in results:
        back = roundtrip(r)
        assert type(back) is type(r)
        for name, value in vars(r).items():
            other = vars(back)[name]
            if isinstance(value, np.ndarray):
                np.testing.assert_array_equal(other, value)
            elif isinstance(value, dict):
                assert value.keys() == other.keys()
                for key, v in value.items():
                    np.testing.assert_array_equal(np.asarray(other[key]), np.asarray(v))
            else:
                assert other == value or (value != value and other != other)
    path = tmp_path / "r.csv"
    np.savetxt(path, np.column_stack([np.arange(3000) / 1000.0, x]), delimiter=",",
               header="t,z", comments="")
    report = bodyvib.evaluate_file(path)
    assert roundtrip(report).data == report.data


def ticks_during(call):
    """How often another Python thread ran while `call` ran, and for how long
    it ran: with the GIL held the whole time, it could not run at all."""
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())

    inside = {}

    def timed():
        inside["start"] = time.perf_counter()
        call()
        inside["end"] = time.perf_counter()

    counter = threading.Thread(target=count)
    counter.start()
    time.sleep(0.01)
    worker = threading.Thread(target=timed)
    worker.start()
    worker.join()
    stop.set()
    counter.join()
    during = [t for t in ticks if inside["start"] < t < inside["end"]]
    return len(during), inside["end"] - inside["start"]


# The counter appends about a million times a second when it runs; a call
# holding the GIL would allow it one switch interval (5 ms) at most.


def test_frf_releases_the_gil(system):
    f = np.geomspace(0.3, 20.0, 2_000_000)
    n, span = ticks_during(lambda: system.frf(f))
    assert span > 0.05, "the call is too short to tell"
    assert n > 1000, (n, span)


def test_evaluate_and_weight_release_the_gil():
    x = np.sin(np.arange(20_000_000) * 0.03)
    for call in (lambda: bodyvib.evaluate(x, 1000.0), lambda: bodyvib.weight(x, 1000.0, "Wk")):
        n, span = ticks_during(call)
        assert span > 0.05, "the call is too short to tell"
        assert n > 1000, (n, span)
