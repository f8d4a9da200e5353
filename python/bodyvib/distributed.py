"""bodyvib on a Dask cluster (``pip install bodyvib[dask]``): a population
sweep and the evaluation of many records split into tasks, each task a
batch run in Rust on a worker.

The rows are those of the single-process call whatever the partitioning:
variant i draws its factors from its own stream of the seed, so the batch
``start .. start + batch`` computes the same rows wherever it runs. A model
travels to the workers pickled (its text, origin and the values set); one
read from a file re-reads the files it attaches relative to its origin, so
those must be visible to the workers. See docs/distributed.md.

>>> from dask.distributed import Client, LocalCluster          # doctest: +SKIP
>>> client = Client(LocalCluster(n_workers=2, threads_per_worker=1))  # doctest: +SKIP
>>> df = bodyvib.distributed.sweep(client, model, {"k1z": (0.8, 1.2)}, 100_000)  # doctest: +SKIP
"""

from __future__ import annotations

import operator
import os
from typing import Any, Iterable, List, Mapping, Optional, Tuple, Union

import bodyvib

__all__ = ["sweep", "evaluate_files"]

#: Variants per task by default: about 0.1 s of work for a 7-coordinate
#: model on one core, large enough that scheduling costs little.
DEFAULT_BATCH = 10_000

#: The most values (variants × columns) one sweep gathers, as one
#: ``bodyvib.sweep`` returns (2 GiB of float64).
MAX_VALUES = 1 << 28


#: The options of ``bodyvib.sweep`` a cluster's sweep passes to its tasks.
SWEEP_OPTIONS = ("part", "from_mass", "from_stature", "psd", "input_class", "weighting")


def _sweep_batch(model, vary, start, count, seed, points, threads, options):
    return bodyvib.sweep(
        model, vary, count, seed=seed, points=points, start=start, threads=threads, as_frame=True,
        **options,
    )


def _count(value: Any, what: str) -> int:
    """A positive whole number (a numpy integer too), else ValueError."""
    try:
        n = operator.index(value)
    except TypeError:
        n = 0
    if isinstance(value, bool) or n <= 0:
        raise ValueError(f"{what}: {value!r} is not a positive whole number")
    return n


def sweep(
    client: Any,
    model: "bodyvib.Model",
    vary: Mapping[str, Tuple[float, float]],
    samples: int,
    *,
    seed: int = 0,
    points: int = 200,
    start: int = 0,
    batch: int = DEFAULT_BATCH,
    threads: Optional[int] = 1,
    **options: Any,
):
    """``bodyvib.sweep(model, vary, samples, seed=…, points=…, start=…,
    **options)``
    on the cluster of ``client`` (a ``dask.distributed.Client``), in tasks
    of ``batch`` variants, each run with ``threads`` threads on its worker
    (1: the cluster's workers give the parallelism). Returns the same
    pandas DataFrame as the single-process call, row for row: variants
    ``start .. start + samples``, gathered on the client, so at most the
    2²⁸ values (variants × columns) the single-process call returns.
    ``options`` are ``bodyvib.sweep``'s ``part``, ``from_mass``,
    ``from_stature`` (a person's ``body_mass`` and ``stature`` draws),
    ``psd``, ``input_class`` and ``weighting`` (each output's a_w and SEAT);
    the percentile bands are the in-process call's (``percentiles``).

    Raises ``ValueError`` for a batch or a count that is not a positive
    whole number, and the arguments' errors of ``bodyvib.sweep`` before any
    task is sent; a task's error (a variant the model refuses, say) is
    raised here as the single-process call raises it."""
    import pandas as pd  # noqa: PLC0415

    unknown = sorted(set(options) - set(SWEEP_OPTIONS))
    if "percentiles" in unknown:
        raise ValueError(
            "percentiles: the bands are gathered by the in-process bodyvib.sweep; "
            "a cluster's tasks return rows"
        )
    if unknown:
        raise TypeError(f"sweep: unexpected options {', '.join(unknown)} (options: "
                        f"{', '.join(SWEEP_OPTIONS)})")
    batch = _count(batch, "batch")
    samples = _count(samples, "samples")
    vary = dict(vary)
    # One variant here checks the arguments and gives the columns: the
    # rows gathered on the client are held to the in-process call's limit.
    width = len(bodyvib.sweep(model, vary, 1, seed=seed, points=points, start=start,
                              as_frame=False, **options))
    if samples * width > MAX_VALUES:
        raise ValueError(
            f"samples: {samples} variants of {width} columns are more than the {MAX_VALUES} "
            "values one call gathers; sweep in parts (start=…)"
        )
    # A key of its own (hash=False): a key shared with an earlier call's
    # scatter of the same model is released when that call's future is,
    # and the tasks of this one would lose their input.
    shared = client.scatter(model, broadcast=True, hash=False)
    futures = [
        client.submit(
            _sweep_batch, shared, vary, first, min(batch, start + samples - first), seed, points,
            threads, options, pure=False,
        )
        for first in range(start, start + samples, batch)
    ]
    frames = client.gather(futures)
    return pd.concat(frames, ignore_index=True)


def _evaluate_batch(paths, options):
    return [bodyvib.evaluate_file(p, **options) for p in paths]


def evaluate_files(
    client: Any,
    paths: Iterable[Union[str, "os.PathLike[str]"]],
    *,
    batch: int = 1,
    **options: Any,
) -> List["bodyvib.ExposureReport"]:
    """``bodyvib.evaluate_file(path, **options)`` of every path on the
    cluster of ``client``, ``batch`` files per task, in the order given.
    The files must be readable by the workers (a shared file system or
    object store mounted on each). Warnings (a bare-number duration
    shorter than a record) are given on the workers, not here.

    Raises the first failing file's error (``bodyvib.ExposureError``,
    ``ValueError``), as the single-process loop would."""
    batch = _count(batch, "batch")
    paths = [os.fspath(p) for p in paths]
    futures = [
        client.submit(_evaluate_batch, paths[i : i + batch], options, pure=False)
        for i in range(0, len(paths), batch)
    ]
    return [r for part in client.gather(futures) for r in part]
