#!/usr/bin/env python3
"""Scaling of bodyvib.distributed on a LocalCluster (docs/distributed.md):
a sweep of seated7 (three parameters, 200-point apparent mass) and the
evaluation of many records, in process and on 1 and 2 worker processes.
Needs the package with its dask extra (pip install "./python[dask]").

    python bench/dask_scaling.py [--variants 200000] [--records 200]
"""
import argparse
import os
import tempfile
import time

import numpy as np

import bodyvib
from bodyvib import distributed as bvd

VARY = {"k1z": (0.8, 1.2), "c1z": (0.7, 1.3), "m1": (0.9, 1.1)}


def timed(f, repeat=3):
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t)
    return best, out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--variants", type=int, default=200_000)
    ap.add_argument("--records", type=int, default=200)
    args = ap.parse_args()
    model = bodyvib.Model.load("seated7")
    with tempfile.TemporaryDirectory() as tmp:
        run(args, model, tmp)


def run(args, model, tmp):
    from dask.distributed import Client, LocalCluster

    rng = np.random.default_rng(1)
    paths = []
    for i in range(args.records):
        t = np.arange(600_000) / 1000.0  # 10 min at 1 kHz
        z = rng.normal(0, 0.5, t.size)
        path = os.path.join(tmp, f"r{i:03d}.npy")
        np.save(path, z)
        paths.append(path)
    # Records as CSV cost most of their time in parsing text; WAV is what a
    # logger writes: 32-bit float, mono.
    wavs = []
    for i, p in enumerate(paths):
        z = np.load(p).astype("<f4")
        w = os.path.join(tmp, f"r{i:03d}.wav")
        import struct

        with open(w, "wb") as f:
            n = z.size
            f.write(b"RIFF" + struct.pack("<I", 36 + 4 * n) + b"WAVE" + b"fmt "
                    + struct.pack("<IHHIIHH", 16, 3, 1, 1000, 4000, 4, 32) + b"data" + struct.pack("<I", 4 * n))
            z.tofile(f)
        wavs.append(w)
    rows = []
    t1, local = timed(lambda: bodyvib.sweep(model, VARY, args.variants, threads=1))
    t2, _ = timed(lambda: bodyvib.sweep(model, VARY, args.variants, threads=2))
    rows.append(("sweep, in process, 1 thread", t1))
    rows.append(("sweep, in process, 2 threads", t2))
    te1, _ = timed(lambda: [bodyvib.evaluate_file(w, axis="z", columns=["z=1"]) for w in wavs], 1)
    rows.append(("records, in process, one by one", te1))
    for workers in (1, 2):
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                          dashboard_address=None) as cluster, Client(cluster) as client:
            bvd.sweep(client, model, VARY, 20_000)  # warm the workers
            t, remote = timed(lambda: bvd.sweep(client, model, VARY, args.variants))
            assert remote.equals(local)
            rows.append((f"sweep, LocalCluster, {workers} worker(s)", t))
            t, _ = timed(lambda: bvd.evaluate_files(client, wavs, batch=10, axis="z", columns=["z=1"]), 1)
            rows.append((f"records, LocalCluster, {workers} worker(s)", t))
    for name, t in rows:
        what = args.variants if name.startswith("sweep") else args.records
        unit = "variants/s" if name.startswith("sweep") else "records/s"
        print(f"| {name} | {t:.2f} s | {what / t:,.0f} {unit} |")


if __name__ == "__main__":
    main()
