#!/usr/bin/env python3
"""The Python package's own cases (issue 16), in one process, A B A B:

    python_cases.py frf MODEL POINTS REPEAT
        bodyvib.System.frf at POINTS log-spaced frequencies (0.3–20 Hz):
        the per-call times; compared by bench/compare.py with the Rust
        library's own (`peer_cases frf`), the binding's overhead.
    python_cases.py evaluate SECONDS REPEAT
        bodyvib.evaluate of a numpy array of SECONDS at 1 kHz (Wk, a_w,
        VDV, MTVV) against phonometry's apply_weighting, VDV and MTVV on
        the same array, alternately.

Prints JSON: {"ours": [s…], "peer": [s…], "check": {…}}.
"""
import json
import sys
import time

import numpy as np

import bodyvib


def frf(model, points, repeat):
    system = bodyvib.Model.load(model).assemble()
    f = np.geomspace(0.3, 20.0, points)
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        r = system.frf(f)
        times.append(time.perf_counter() - t)
    step = points // 10
    check = {"apparent_mass": np.abs(r.apparent_mass[::step]).tolist()}
    return {"ours": times, "peer": [], "check": check}


def record(seconds, fs=1000):
    """A seat-like record: band-limited Gaussian noise (as bench/compare's WAV)."""
    import scipy.signal

    rng = np.random.default_rng(5)
    x = scipy.signal.lfilter([0.2, 0.2], [1.0, -0.6], rng.standard_normal(int(seconds * fs)))
    return 2.0 * x


def evaluate(seconds, repeat):
    import phonometry

    fs = 1000
    x = record(seconds, fs)
    ours, peer = [], []
    for _ in range(repeat):
        t = time.perf_counter()
        e = bodyvib.evaluate(x, float(fs), axis="z", context="comfort")
        ours.append(time.perf_counter() - t)
        t = time.perf_counter()
        aw = phonometry.apply_weighting(x, fs, "Wk")
        a_w = float(np.sqrt(np.mean(aw * aw)))
        vdv = float(phonometry.vibration_dose_value(aw, fs))
        m = float(phonometry.mtvv(aw, fs))
        peer.append(time.perf_counter() - t)
    check = {"ours": [e.a_w, e.vdv, e.mtvv], "peer": [a_w, vdv, m]}
    return {"ours": ours, "peer": peer, "check": check}


def main():
    a = sys.argv[1:]
    if a[0] == "frf":
        out = frf(a[1], int(a[2]), int(a[3]))
    elif a[0] == "evaluate":
        out = evaluate(float(a[1]), int(a[2]))
    else:
        sys.exit(f"python_cases: unknown case {a[0]}")
    print(json.dumps(out))


if __name__ == "__main__":
    main()
