#!/usr/bin/env python3
"""Large models (issue 21): chains of n masses with cross-couplings (energy
form, as the issue measured them) and seated7 attached 100 times to one
seat pan, in bodyvib and numpy/scipy in the same run. Prints a Markdown
table for BENCHMARKS.md. Called by bench/compare (its virtual environment
and release build); alone: `bench/.venv/bin/python bench/scale.py`.

- undamped modes: bodyvib parses, assembles and solves (in process,
  `peer_cases modes`); scipy `eigh(K, M)` (vectors too) on ready matrices.
- damped modes: bodyvib parses, assembles and decomposes the state matrix
  (`peer_cases damped`); numpy forms A = [0, I; −M⁻¹K, −M⁻¹C] and calls
  `numpy.linalg.eig` (vectors too).
- check: the whole `bodyvib check` process (targets: 1000 coordinates
  < 0.5 s, the 100× attachment < 0.2 s).
- frf: apparent mass and the output at 2000 frequencies (bodyvib: its
  plan, the state-space decomposition, and modal superposition; numpy a
  batched `linalg.solve`, timed on fewer points where the batch would not
  fit in memory and scaled to 2000).
"""
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
import scipy.linalg

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BODYVIB = os.path.join(ROOT, "target", "release", "bodyvib")
CASES = os.path.join(ROOT, "target", "release", "examples", "peer_cases")
sys.path.insert(0, os.path.join(ROOT, "bench"))
import peers  # noqa: E402


def chain(n, path):
    lines = ['format = "bodyvib-model/1"', "coordinates = ["]
    lines += [f'  {{ name = "x{i}", unit = "m" }},' for i in range(n)]
    lines += ["]", 'inputs = [ { name = "base", symbol = "q0", unit = "m" } ]', "inertias = ["]
    lines += [f'  {{ name = "m{i}", value = "m*(1 + 0.001*{i})", motion = "x{i}" }},' for i in range(n)]
    lines += ["]", "elements = [", '  { name = "e0", stiffness = "k", damping = "c", stretch = "x0 - q0" },']
    lines += [f'  {{ name = "e{i}", stiffness = "k", damping = "c", stretch = "x{i} - x{i - 1}" }},' for i in range(1, n)]
    lines += [f'  {{ name = "cross{i}", stiffness = "0.1*k", damping = "0.1*c", stretch = "x{i} - 0.5*x{i - 2} - 0.5*q0" }},' for i in range(2, n, 3)]
    lines += ["]", "outputs = [", f'  {{ name = "top", unit = "m", motion = "x{n - 1}" }},', "]",
              "[model]", f'name = "chain{n}"', "[parameters]", "m = 1.0", "k = 1.0e4", "c = 20.0"]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def attached(count, path):
    lines = ['format = "bodyvib-model/1"', 'coordinates = [ { name = "zs", unit = "m" } ]',
             'inputs = [ { name = "floor", symbol = "zf", unit = "m" } ]',
             'inertias = [ { name = "pan", value = "ms", motion = "zs" } ]',
             'elements = [ { name = "cushion", stiffness = "kc", damping = "cc", stretch = "zs - zf" } ]',
             'outputs = [ { name = "seat", unit = "m", motion = "zs" } ]']
    for i in range(count):
        lines += ["[[attach]]", 'model = "seated7"', f'prefix = "p{i}"', 'inputs = { seat = "zs" }']
    lines += ["[model]", f'name = "attach{count}"', "[parameters]", "ms = 4.0", "kc = 60000.0", "cc = 900.0"]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def median_of(f, rounds):
    times = []
    for _ in range(rounds):
        t = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t)
    return statistics.median(times), out


def ours(cmd):
    r = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    return statistics.median(r["times"]), r["check"]


def whole(cmd, rounds):
    def run():
        subprocess.run(cmd, check=True, capture_output=True)
    return median_of(run, rounds)[0]


def rel(a, b):
    a, b = np.sort(np.asarray(a, float)), np.sort(np.asarray(b, float))
    return float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-300)))


def fmt(s):
    return f"{s:.3g} s" if s >= 0.1 else f"{s * 1e3:.3g} ms"


def chain_matrices(n):
    """K and M of `chain(n)` built here from its energies (not read from
    bodyvib): each element adds k·w wᵀ over the coordinates."""
    import scipy.sparse as sp
    rows, cols, vals = [], [], []

    def add(k, w):
        for i, a in w:
            for j, b in w:
                rows.append(i), cols.append(j), vals.append(k * a * b)
    k = 1.0e4
    add(k, [(0, 1.0)])
    for i in range(1, n):
        add(k, [(i, 1.0), (i - 1, -1.0)])
    for i in range(2, n, 3):
        add(0.1 * k, [(i, 1.0), (i - 2, -0.5)])
    K = sp.csc_matrix((vals, (rows, cols)), shape=(n, n))
    M = sp.diags([1.0 * (1 + 0.001 * i) for i in range(n)], format="csc")
    return K, M


def lowest_table(tmp):
    """The 20 lowest modes of large sparse chains: `modes --lowest 20`, the
    whole process (reading the file, assembling, Lanczos, JSON), against
    scipy's ARPACK shift-invert `eigsh(K, 20, M, sigma=0)` on matrices
    already built."""
    import scipy.sparse.linalg as spla
    print("| model | `modes --lowest 20`, whole process | scipy `eigsh(K, 20, M, sigma=0)` | ratio | ω² agree |")
    print("|---|---|---|---|---|")
    for n in (1000, 10000, 50000):
        path = os.path.join(tmp, f"chain{n}.toml")
        chain(n, path)
        cmd = [BODYVIB, "modes", path, "--lowest", "20", "--format", "json"]
        t = whole(cmd, 3)
        out = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
        w2 = [m["omega_rad_s"] ** 2 for m in out["modes"]]
        K, M = chain_matrices(n)
        s, (lam, _) = median_of(lambda: spla.eigsh(K, k=20, M=M, sigma=0, which="LM"), 3)
        print(f"| chain, n = {n} | {fmt(t)} | {fmt(s)} | {s / t:.2f}× | {rel(w2, lam):.0e} |")


def main():
    tmp = tempfile.mkdtemp()
    if "--lowest" in sys.argv:
        lowest_table(tmp)
        return
    models = []
    for n in (7, 200, 400, 1000):
        path = os.path.join(tmp, f"chain{n}.toml")
        chain(n, path)
        models.append((f"chain, n = {n}", path, n))
    path = os.path.join(tmp, "attach100.toml")
    attached(100, path)
    models.append(("seated7 attached 100×, n = 701", path, 701))
    rows = []
    for label, path, n in models:
        show = os.path.join(tmp, os.path.basename(path) + ".json")
        with open(show, "w") as f:
            f.write(subprocess.run([BODYVIB, "show", path, "--format", "json"], check=True, capture_output=True, text=True).stdout)
        sysj = peers.load(show)
        M, K, C = (np.array(sysj[k]) for k in ("mass", "stiffness", "damping"))
        rounds = 3 if n >= 700 else 5
        # Undamped modes.
        t_u, c_u = ours([CASES, "modes", path, str(rounds)])
        s_u, (w2, _) = median_of(lambda: scipy.linalg.eigh(K, M), rounds)
        e_u = rel(c_u["omega_squared"], w2)
        # Damped modes (numpy eig of the state matrix), to n = 1000 once.
        r_d = 1 if n >= 700 else 3
        t_d, c_d = ours([CASES, "damped", path, str(r_d)])

        def state_eig():
            A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
            return np.linalg.eig(A)
        s_d, (lam, _) = median_of(state_eig, r_d)
        # One pole of each conjugate pair, the real ones as they are, by |λ|;
        # where the counts differ (real poles of an overdamped pair, listed
        # once a mode), the distance of each set's magnitudes to the other's.
        peer = np.abs(lam[lam.imag >= 0])
        ours_m = np.asarray(c_d["magnitudes"], float)
        if len(peer) == len(ours_m):
            e_d = rel(ours_m, peer)
        else:
            near = lambda a, b: float(np.max(np.min(np.abs(a[:, None] - b[None, :]), axis=1) / np.maximum(np.abs(a), 1e-300)))  # noqa: E731
            e_d = max(near(ours_m, peer), near(peer, ours_m))
        # check, the whole process.
        t_c = whole([BODYVIB, "check", path], rounds)
        # Frequency responses, per point.
        pts = 2000
        t_f, c_f = ours([CASES, "frf", path, str(pts), "3"])
        p_pts = 2000 if n <= 200 else (200 if n <= 400 else 20)
        p_times, p_check = peers.case_frf(show, p_pts, 2)
        s_f = statistics.median(p_times) / p_pts
        # Simulation, the whole process: 5 s (longer than the hundred
        # occupants' slowest period, 2.8 s) and 60 s at 1 kHz of random base
        # acceleration, one output; 5 s is nearly all set-up (modes, the
        # exponential, the modal basis).
        sim = [BODYVIB, "simulate", path, "--random", "0.5-20:0.1", "--fs", "1000", "--outputs", "top" if label.startswith("chain") else "seat", "-o", os.path.join(tmp, "sim.csv")]
        r_s = 1 if n >= 700 else 3
        t_s1 = whole(sim + ["--duration", "5"], r_s)
        t_s60 = whole(sim + ["--duration", "60"], r_s)
        rows.append((label, n, t_u, s_u, e_u, t_d, s_d, e_d, t_c, t_f, s_f * pts, t_s1, t_s60))
        print(label, "done", file=sys.stderr)
    print("| model | undamped modes: bodyvib | scipy `eigh(K, M)` | ratio | damped: bodyvib | numpy `eig(A)` | ratio | `bodyvib check` (whole process) | FRF, 2000 points: bodyvib | numpy `solve` | ratio | `simulate` 60 s at 1 kHz, whole process (5 s: the set-up and 5 s) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for label, n, t_u, s_u, e_u, t_d, s_d, e_d, t_c, f_b, f_p, t_s1, t_s60 in rows:
        print(f"| {label} | {fmt(t_u)} | {fmt(s_u)} | {s_u / t_u:.2f}× (agree {e_u:.0e}) | {fmt(t_d)} | {fmt(s_d)} | {s_d / t_d:.2f}× (agree {e_d:.0e}) | {fmt(t_c)} | {fmt(f_b)} | {fmt(f_p)} | {f_p / f_b:.0f}× | {fmt(t_s60)} ({fmt(t_s1)}) |")


if __name__ == "__main__":
    main()
