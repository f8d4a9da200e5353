"""bodyvib.distributed on a LocalCluster of two worker processes: the
rows equal the in-process call's, whatever the partitioning."""

import numpy as np
import pytest

import bodyvib

distributed = pytest.importorskip("dask.distributed")
pd = pytest.importorskip("pandas")

from bodyvib import distributed as bvd  # noqa: E402


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None)
    with distributed.Client(cluster) as c:
        yield c
    cluster.close()


VARY = {"k1z": (0.8, 1.2), "c1z": (0.7, 1.3), "m1": (0.9, 1.1)}


def test_a_100000_variant_sweep_equals_the_in_process_sweep(client, seated7):
    local = bodyvib.sweep(seated7, VARY, 100_000, seed=7)
    # An uneven partition, so that batches end anywhere.
    remote = bvd.sweep(client, seated7, VARY, 100_000, seed=7, batch=13_331)
    # variant, 3 varied, 7 frequencies, the apparent-mass peak, 2 outputs' peaks.
    assert remote.shape == local.shape == (100_000, 1 + 3 + 7 + 2 + 2 * 2)
    pd.testing.assert_frame_equal(remote, local, check_exact=True)
    assert (remote["variant"].to_numpy() == np.arange(100_000)).all()


def test_a_part_from_start_and_numpy_counts(client, seated7):
    local = bodyvib.sweep(seated7, VARY, 300, seed=4, start=1000)
    remote = bvd.sweep(client, seated7, VARY, np.int64(300), seed=4, start=1000, batch=np.int32(70))
    pd.testing.assert_frame_equal(remote, local, check_exact=True)
    assert remote["variant"].iloc[0] == 1000


def test_calls_in_a_row_share_no_inputs(client, seated7):
    # Each call scatters the model under a key of its own: one call's
    # release of it does not cancel the next call's tasks.
    for _ in range(3):
        assert len(bvd.sweep(client, seated7, VARY, 2_000, batch=500)) == 2_000


def test_a_model_with_values_set_travels_to_the_workers(client, seated7):
    model = seated7.with_parameters(k1z=1.5e5)
    remote = bvd.sweep(client, model, {"c1z": (0.9, 1.1)}, 50, batch=7)
    local = bodyvib.sweep(model, {"c1z": (0.9, 1.1)}, 50)
    pd.testing.assert_frame_equal(remote, local, check_exact=True)


def test_people_and_exposure_reach_the_tasks(client, seated7):
    """A body-mass draw and an input PSD: the tasks' rows equal the in-process
    call's, the a_w and SEAT columns included."""
    vary = {"body_mass": "normal(75,12)", "c1z": (0.8, 1.2)}
    options = dict(psd=([0.5, 20.0], [0.1, 0.1]), from_mass=70.0)
    local = bodyvib.sweep(seated7, vary, 500, seed=3, **options)
    remote = bvd.sweep(client, seated7, vary, 500, seed=3, batch=77, **options)
    assert {"body_mass", "head_vertical_a_w", "head_vertical_seat"} <= set(remote.columns)
    pd.testing.assert_frame_equal(remote, local, check_exact=True)
    with pytest.raises(ValueError, match="percentiles: the bands are gathered by the in-process"):
        bvd.sweep(client, seated7, vary, 10, percentiles=[5, 95])
    with pytest.raises(TypeError, match="unexpected options bands"):
        bvd.sweep(client, seated7, vary, 10, bands=True)


def test_fifty_records_evaluated_on_the_cluster(client, tmp_path):
    fs = 200.0
    rng = np.random.default_rng(5)
    paths = []
    for i in range(50):
        t = np.arange(2000) / fs
        z = rng.normal(0, 0.3 + 0.01 * i, t.size) + np.sin(2 * np.pi * (2 + 0.1 * i) * t)
        x = rng.normal(0, 0.1, t.size)
        path = tmp_path / f"r{i:02d}.csv"
        np.savetxt(path, np.column_stack([t, x, z]), delimiter=",", header="t,x,z", comments="")
        paths.append(path)
    remote = bvd.evaluate_files(client, paths, batch=4, duration="4h")
    assert len(remote) == 50
    for path, r in zip(paths, remote):
        one = bodyvib.evaluate_file(path, duration="4h")
        assert r.data == one.data


def test_errors_reach_the_caller(client, tmp_path):
    model = bodyvib.Model.load("seated7")
    with pytest.raises(ValueError, match="batch: 0 is not a positive whole number"):
        bvd.sweep(client, model, VARY, 10, batch=0)
    with pytest.raises(ValueError, match="samples: True is not a positive whole number"):
        bvd.sweep(client, model, VARY, True)
    with pytest.raises(ValueError, match="more than the 268435456 values one call gathers"):
        bvd.sweep(client, model, VARY, 10**8)
    with pytest.raises(ValueError, match="vary: the model has no parameter `k9`"):
        bvd.sweep(client, model, {"k9": (0.9, 1.1)}, 10)
    with pytest.raises(ValueError, match="batch: 1.5 is not a positive whole number"):
        bvd.evaluate_files(client, [tmp_path / "missing.csv"], batch=1.5)
    with pytest.raises(bodyvib.ExposureError, match="missing.csv"):
        bvd.evaluate_files(client, [tmp_path / "missing.csv"])
