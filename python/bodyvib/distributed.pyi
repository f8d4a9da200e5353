"""bodyvib on a Dask cluster: sweeps and many records in batches run in Rust."""

from __future__ import annotations

import os
from typing import Any, Iterable, Mapping

import pandas as pd

from . import ExposureReport, Model

DEFAULT_BATCH: int

def sweep(
    client: Any,
    model: Model,
    vary: Mapping[str, tuple[float, float]],
    samples: int,
    *,
    seed: int = 0,
    points: int = 200,
    batch: int = ...,
    threads: int | None = 1,
    **options: Any,
) -> pd.DataFrame:
    """``bodyvib.sweep`` on the cluster of ``client`` in tasks of ``batch`` variants (options:
    part, from_mass, from_stature, psd, input_class, weighting); the same rows as the in-process
    call. Raises ValueError and the tasks' errors."""

def evaluate_files(
    client: Any,
    paths: Iterable[str | os.PathLike[str]],
    *,
    batch: int = 1,
    **options: Any,
) -> list[ExposureReport]:
    """``bodyvib.evaluate_file(path, **options)`` of every path on the cluster, in order.
    Raises the first failing file's error."""
