#!/usr/bin/env python3
"""Runs each case in bodyvib and in its Python peer, alternating A B A B,
and writes the medians, the ratios, the agreement checks and each case's
fraction of a physical bound to BENCHMARKS.md. Called by bench/compare,
which prepares the virtual environment and the release build.

Cases (issue 7): 1 modes of seated7 from the file, 2 frequency responses at
10 000 points, 3 a population sweep of 10 000 variants (one and two cores),
4 one hour at 1 kHz through seated7-on-cushion, 5 ISO 2631-1 evaluation of
a 1 h and a 24 h record against phonometry, with peak memory; (issue 15)
6 a fit of 8 parameters of seated7 against scipy.optimize.least_squares;
(issue 16) 7 the Python package's System.frf against the Rust library's
own time, 8 bodyvib.evaluate of a numpy array against phonometry in the
same process (bench/python_cases.py); (issue 18) 10 bodyvib.shock against
phonometry's ISO 2631-5.
"""
import argparse
import datetime
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BODYVIB = os.path.join(ROOT, "target", "release", "bodyvib")
CASES = os.path.join(ROOT, "target", "release", "examples", "peer_cases")
PEERS = os.path.join(ROOT, "bench", "peers.py")

# This core's clock and peak FMA rate, measured at the start of the run by
# `peer_cases machine` (see main); the bounds divide each case's work as
# counted from the code by them.
CLOCK_HZ = None
PEAK_FLOPS = None
# Copying a file from the page cache (measured with dd, 1 MiB blocks, on this
# machine: 3.3 GB/s), the bound of reading a record.
PAGE_CACHE_BYTES_S = 3.3e9


def run_json(cmd):
    out = subprocess.run(cmd, check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def alternate(a_cmd, b_cmd, rounds):
    """A B A B …: the median per-repetition time of each, and their last checks."""
    ta, tb, ca, cb = [], [], None, None
    for _ in range(rounds):
        ra = run_json(a_cmd)
        rb = run_json(b_cmd)
        ta += ra["times"][1:] or ra["times"]
        tb += rb["times"][1:] or rb["times"]
        ca, cb = ra["check"], rb["check"]
    return statistics.median(ta), statistics.median(tb), ca, cb


def agree(a, b, rtol, what):
    a, b = np.asarray(a, float), np.asarray(b, float)
    err = np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-300))
    if not err <= rtol:
        sys.exit(f"compare: {what}: bodyvib and the peer disagree (relative {err:.2e} > {rtol:.0e})")
    return err


def machine():
    model = "unknown"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{model}, {os.cpu_count()} cores, {platform.system()} {platform.release()}, Python {platform.python_version()}, numpy {np.__version__}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--python", default=sys.executable)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--hours", type=float, default=1.0)
    ap.add_argument("--samples", type=int, default=10000)
    ap.add_argument("--exposure-hours", type=float, nargs="*", default=[1.0, 24.0])
    ap.add_argument("--out", default=os.path.join(ROOT, "BENCHMARKS.md"))
    args = ap.parse_args()
    tmp = tempfile.mkdtemp()
    rows = []
    global CLOCK_HZ, PEAK_FLOPS
    m = run_json([CASES, "machine"])
    CLOCK_HZ, PEAK_FLOPS = m["clock_ghz"] * 1e9, m["peak_gflops"] * 1e9

    def show(model):
        path = os.path.join(tmp, f"{model}.json")
        with open(path, "w") as f:
            f.write(subprocess.run([BODYVIB, "show", model, "--format", "json"], check=True, capture_output=True, text=True).stdout)
        return path

    s7 = show("seated7")
    # 1. Modes of seated7, from the file each time.
    toml = os.path.join(ROOT, "models", "seated7.toml")
    a, b, ca, cb = alternate([CASES, "modes", toml, "200"], [args.python, PEERS, "modes", s7, "200"], args.rounds)
    err = agree(sorted(ca["omega_squared"]), sorted(cb["omega_squared"]), 1e-9, "modes")
    # Bound: Cholesky n³/3, L⁻¹KL⁻ᵀ 2n³, tridiagonalisation 4n³/3, QR ~30n²,
    # shapes and residuals ~6n³ (the file's parsing is not floating-point work).
    n7 = 7
    modes_flops = (1 / 3 + 2 + 4 / 3 + 6) * n7**3 + 30 * n7**2
    rows.append(("1. modes of `seated7` (bodyvib: parse the TOML file, assemble, eigensolve; numpy: read the matrices' JSON, `scipy.linalg.eigh`)", b, a, err, modes_flops / PEAK_FLOPS / a))
    # 1b. The same from the same file in Python: Lagrange's equations with sympy.
    a, b, ca, cb = alternate([CASES, "modes", toml, "20"], [args.python, PEERS, "modes-sympy", toml, "3"], max(2, args.rounds // 2))
    err = agree(sorted(ca["omega_squared"]), sorted(cb["omega_squared"]), 1e-9, "modes (sympy)")
    rows.append(("1b. the same from the same model file in Python (tomllib, sympy: T and U, M and K as Hessians, `scipy.linalg.eigh`)", b, a, err, modes_flops / PEAK_FLOPS / a))
    # 2. Frequency responses at 10 000 points.
    a, b, ca, cb = alternate([CASES, "frf", "seated7", "10000", "20"], [args.python, PEERS, "frf", s7, "10000", "20"], args.rounds)
    err = max(agree(ca["apparent_mass"], cb["apparent_mass"], 1e-9, "apparent mass"), agree(ca["first_output"], cb["first_output"], 1e-9, "transmissibility"))
    # Bound: the plan's 14×14 complex eigendecomposition (~25·14³ complex,
    # ×4 real flops) and, a point, 14 poles × (drive 8 + division 11 +
    # force 8 + two outputs 16) flops.
    frf_flops = 100 * 14**3 + 10000 * 14 * 43
    rows.append(("2. `seated7` frequency response, 10 000 points, apparent mass and both outputs (numpy: batched `numpy.linalg.solve`)", b, a, err, frf_flops / PEAK_FLOPS / a))
    # 3. Population sweep: 10 000 variants, every stiffness and damping × U(0.8, 1.2).
    samples, seed = args.samples, 11
    factors = os.path.join(tmp, "factors.f64")
    setup = os.path.join(tmp, "setup.json")
    with open(setup, "w") as f:
        f.write(subprocess.run([CASES, "sweep-setup", "seated7", str(samples), str(seed), factors], check=True, capture_output=True, text=True).stdout)
    csv = os.path.join(tmp, "sweep.csv")
    bands_csv = os.path.join(tmp, "bands.csv")

    def sweep(threads):
        t = time.perf_counter()
        subprocess.run([BODYVIB, "sweep", "seated7", "--vary", "all-stiffness=0.8..1.2", "--vary", "all-damping=0.8..1.2",
                        "--samples", str(samples), "--seed", str(seed), "--threads", str(threads), "--output", csv,
                        "--bands", bands_csv], check=True)
        return time.perf_counter() - t

    t1, t2, tp = [], [], []
    for _ in range(max(2, args.rounds // 2)):
        t1.append(sweep(1))
        t2.append(sweep(2))
        rb = run_json([args.python, PEERS, "sweep", setup, factors, "200", str(samples)])
        tp.append(rb["times"][0])
    ours = np.loadtxt(csv, delimiter=",", skiprows=1)
    theirs = np.array(rb["check"]["f_hz"])
    err = agree(ours[:, 17:24].ravel(), theirs.ravel(), 1e-8, "sweep frequencies")
    peaks = np.array(rb["check"]["peaks"])  # variants × (am, outputs) × (Hz, value)
    err = max(err, agree(ours[:, 24:30:2].ravel(), peaks[:, :, 0].ravel(), 1e-6, "sweep peak frequencies"))
    err = max(err, agree(ours[:, 25:30:2].ravel(), peaks[:, :, 1].ravel(), 1e-6, "sweep peak values"))
    # The bands: bodyvib's histogram percentiles within a bin (0.39 %) of numpy's.
    ours_b = np.loadtxt(bands_csv, delimiter=",", skiprows=1)[:, 1:]  # curve-major, p5 p50 p95
    theirs_b = np.array(rb["check"]["bands"])  # (3, curves × points), curve-major
    nf = ours_b.shape[0]
    theirs_b = theirs_b.reshape(3, -1, nf).transpose(2, 1, 0).reshape(nf, -1)
    agree(ours_b.ravel(), theirs_b.ravel(), 4e-3, "sweep percentile bands")
    a1, a2, b = statistics.median(t1), statistics.median(t2), statistics.median(tp)
    # Bound: the work of bodyvib's fast path, counted from the code. seated7
    # splits into groups of 6 and 1 coordinates; a point of the 6-group is the
    # complex LDLᵀ (35 multiply–subtracts of 8 flops, 15 products of 6), the
    # two substitutions (2·15·8 + 2·6·6), the force (6·8), 6 reciprocals (~5)
    # and D itself (21·3): ~820 flops, the 1-group ~20; the modes ~4·(6³ + 1).
    work = samples * (200 * (820 + 20) + 4 * (6**3 + 1))
    rows.append((f"3. population sweep of `seated7`: {samples} variants, every stiffness and damping × U(0.8, 1.2), modes + 200-point apparent mass and both transmissibilities, their refined peaks and 5/50/95 % bands (bodyvib `sweep --bands`, one core; numpy loop of `eigh` + batched solve, `numpy.percentile` of the kept curves)", b, a1, err, work / PEAK_FLOPS / a1))
    rows.append((f"3b. the same on two cores (bodyvib `--threads 2`: {a1 / a2:.2f}× its one-core speed)", b, a2, err, work / PEAK_FLOPS / a2 / 2))
    # 3c. A million variants with the bands, two cores (bodyvib alone: the
    # numpy loop's time per variant of case 3, × 10⁶, in the peer column).
    t = time.perf_counter()
    subprocess.run([BODYVIB, "sweep", "seated7", "--vary", "all-stiffness=0.8..1.2", "--vary", "all-damping=0.8..1.2",
                    "--samples", "1000000", "--output", os.devnull, "--bands", bands_csv], check=True)
    a = time.perf_counter() - t
    rows.append(("3c. the same, 1 000 000 variants on two cores, bands streaming in constant memory (target < 15 s; peer column: the numpy loop's time per variant × 10⁶, not run)", b / samples * 1e6, a, err, work / samples * 1e6 / PEAK_FLOPS / a / 2))
    # 3d. Sobol indices of the apparent-mass peak for 8 parameters.
    eight = ["k1z", "k4z", "kt1", "kt2", "kt3", "kt4", "c1z", "c4z"]
    evals = os.path.join(tmp, "sobol.csv")
    sens = os.path.join(tmp, "sobol.json")

    def sobol(n):
        cmd = [BODYVIB, "sensitivity", "seated7", "--samples", str(n), "--format", "json", "--output", sens, "--evaluations", evals]
        for p in eight:
            cmd += ["--vary", f"{p}=0.8..1.2"]
        t = time.perf_counter()
        subprocess.run(cmd, check=True)
        return time.perf_counter() - t

    big = sobol(8192)
    ts, tp = [], []
    for _ in range(max(1, args.rounds // 3)):
        ts.append(sobol(1024))
        rs = run_json([args.python, PEERS, "sobol", setup, evals, ",".join(eight)])
        tp.append(rs["times"][0])
    ours_s = json.load(open(sens))["outputs"]["apparent_mass_peak_hz"]
    # The same evaluations, the same total (Jansen) estimator.
    col = np.genfromtxt(evals, delimiter=",", names=True)["apparent_mass_peak_hz"]
    err = agree(col, rs["check"]["y"], 1e-6, "Sobol evaluations")
    err = max(err, agree([i["total"] for i in ours_s], rs["check"]["total"], 1e-6, "Sobol total indices"))
    rows.append((f"3d. Sobol indices of the apparent-mass peak frequency, 8 parameters, N = 1024 (10 240 evaluations; bodyvib `sensitivity`, Jansen, 100 bootstrap resamples; peer: numpy loop + {rs['check']['how']} `sobol.analyze`); N = 8192 (81 920 evaluations) took {big:.2f} s (target < 2 s)", statistics.median(tp), statistics.median(ts), err, 1024 * 10 * 200 * 840 / PEAK_FLOPS / statistics.median(ts) / 2))
    # 4. One hour (or --hours) at 1 kHz through seated7-on-cushion.
    n = int(args.hours * 3600 * 1000)
    rng = np.random.default_rng(4)
    spec = np.fft.rfft(rng.standard_normal(n))
    f = np.fft.rfftfreq(n, 1e-3)
    spec[(f < 1) | (f > 20)] = 0
    acc = np.fft.irfft(spec, n)
    acc *= 1.0 / np.sqrt(np.mean(acc * acc))
    record = os.path.join(tmp, "floor.f64")
    acc.astype("<f8").tofile(record)
    cushion = show("seated7-on-cushion")
    a, b, ca, cb = alternate(
        [CASES, "simulate", "seated7-on-cushion", record, "1000", "occupant.head_vertical", "1"],
        [args.python, PEERS, "simulate", cushion, record, "1000", "occupant.head_vertical", "1"],
        max(2, args.rounds // 2),
    )
    # The equaliser and lsim's plain first-order hold differ by O((f/fs)²).
    err = agree([ca["acc_rms"]], [cb["acc_rms"]], 5e-3, "head acceleration r.m.s.")
    # Bound: 18 states, ~(2·18 + 4·18 + 8) flops a sample, or the recursion's
    # latency, two dependent FMAs (8 cycles) a sample, whichever is longer.
    sim_bound = max(n * (2 * 18 + 4 * 18 + 8) / PEAK_FLOPS, n * 8 / CLOCK_HZ)
    rows.append((f"4. {args.hours:g} h at 1 kHz of floor acceleration through `seated7-on-cushion`, head acceleration (scipy: `scipy.signal.lsim`)", b, a, err, sim_bound / a))
    # 5. ISO 2631-1 evaluation of a 1 h and a 24 h record at 1 kHz (float WAV), with peak memory.
    for hours in args.exposure_hours:
        n = int(hours * 3600 * 1000)
        wav = os.path.join(tmp, f"seat-{hours:g}h.wav")
        wav_f32(wav, n, 1000)
        tb, ta, t1, mb, ma = [], [], [], 0, 0
        for _ in range(max(1, args.rounds // 2)):
            # Every core (the default --threads: stretches side by side), then one.
            dt, rss, out = timed_rss([BODYVIB, "evaluate", wav, "--no-spectrum", "--format", "json"])
            ours = json.loads(out)["axes"][0]
            ta.append(dt)
            ma = max(ma, rss)
            dt, _, out = timed_rss([BODYVIB, "evaluate", wav, "--no-spectrum", "--threads", "1", "--format", "json"])
            one = json.loads(out)["axes"][0]
            t1.append(dt)
            dt, rss, out = timed_rss([args.python, PEERS, "exposure", wav, "1"])
            peer = json.loads(out)
            tb.append(peer["times"][0])
            mb = max(mb, rss)
        c = peer["check"]
        # phonometry weights in the frequency domain, bodyvib with a digital filter
        # whose error is 0.013 % in magnitude at fs = 10·f2: the quantities agree
        # to a fraction of a per cent.
        err = max(agree([ours["a_w"]], [c["a_w"]], 2e-3, "a_w"), agree([ours["vdv"]], [c["vdv"]], 5e-3, "VDV"), agree([ours["mtvv"]], [c["mtvv"]], 5e-3, "MTVV"))
        # The stretches are the one pass to rounding.
        agree([ours[k] for k in ("a_w", "vdv", "mtvv")], [one[k] for k in ("a_w", "vdv", "mtvv")], 1e-12, "stretches against one pass")
        a, b = statistics.median(ta), statistics.median(tb)
        # Bound: the weighting is a recursion, each biquad's feedback one FMA
        # (4 cycles) a sample, the four sections pipelined; reading 4 bytes a
        # sample from the page cache; whichever is longer.
        exposure_bound = max(n * 4 / CLOCK_HZ, 4 * n / PAGE_CACHE_BYTES_S)
        cores = os.cpu_count()
        rows.append((f"5. ISO 2631-1 of a {hours:g} h record at 1 kHz (Wk, a_w, VDV, MTVV; float WAV) — peak memory: bodyvib {ma / 2**20:.0f} MiB, phonometry {mb / 2**20:.0f} MiB (bodyvib: whole process, stretches on its {cores} cores, the default `--threads`; phonometry: `apply_weighting`, `vibration_dose_value`, `mtvv`)", b, a, err, exposure_bound / cores / a))
        rows.append((f"5b. the same {hours:g} h with `--threads 1` (one pass)", b, statistics.median(t1), err, exposure_bound / statistics.median(t1)))
    # 6. Identification: 8 parameters of seated7 fitted to its apparent mass
    # and both transmissibilities (magnitude and phase, 60 points each) of
    # known factors, 12 starts, against scipy.optimize.least_squares.
    truth = "k1z=1.3,c1z=0.7,k4z=1.2,c4z=0.8,kt1=1.5,kt2=0.7,ct1=1.2,ct2=0.9"
    target = os.path.join(tmp, "fit-target.csv")
    setup = os.path.join(tmp, "fit-setup.json")
    with open(setup, "w") as f:
        f.write(subprocess.run([CASES, "fit-setup", "seated7", truth, "12", "1", target], check=True, capture_output=True, text=True).stdout)
    free = ",".join(f"{kv.split('=')[0]}=0.2..5" for kv in truth.split(","))
    ta, tb = [], []
    for _ in range(args.rounds):
        t = time.perf_counter()
        out = subprocess.run([BODYVIB, "fit", "seated7", "--target", target, "--free", free, "--starts", "12", "--seed", "1", "--format", "json"], check=True, capture_output=True, text=True).stdout
        ta.append(time.perf_counter() - t)
        ours = json.loads(out)
        rb = run_json([args.python, PEERS, "fit", setup, target, "1"])
        tb.append(rb["times"][0])
    want = [float(kv.split("=")[1]) for kv in truth.split(",")]
    err = max(agree([p["factor"] for p in ours["parameters"]], rb["check"]["factors"], 1e-6, "fit factors"),
              agree([p["factor"] for p in ours["parameters"]], want, 1e-6, "fit against the truth"))
    a, b = statistics.median(ta), statistics.median(tb)
    # Bound: a point of a residual-and-Jacobian evaluation is the 7×7 complex
    # LU (~4·n³/3·... ≈ 460 real flops·4) and 9 right-hand sides (9·2n²·4),
    # ~4 000 flops; 60 points an evaluation, as many evaluations as the run took.
    fit_bound = ours["total_evaluations"] * 60 * 4000 / PEAK_FLOPS
    rows.append(("6. fit of 8 parameters of `seated7` to apparent mass and two transmissibilities (magnitude and phase, 60 points each), 12 starts (bodyvib `fit`, whole process, analytic Jacobian; scipy: `least_squares` 'trf', bounded, finite differences, numpy responses, the same starts)", b, a, err, fit_bound / a))
    # 7–8. The Python package (issue 16), in one Python process. 7: the
    # binding's overhead on `System.frf` at 10 000 points against the Rust
    # library's own time for the same call (case 2's `peer_cases frf`).
    pycases = os.path.join(ROOT, "bench", "python_cases.py")
    tp, tr = [], []
    for _ in range(args.rounds):
        rp = run_json([args.python, pycases, "frf", "seated7", "10000", "20"])
        rr = run_json([CASES, "frf", "seated7", "10000", "20"])
        tp += rp["ours"][1:]
        tr += rr["times"][1:]
    err = agree(rp["check"]["apparent_mass"], rr["check"]["apparent_mass"], 1e-12, "Python frf")
    a, b = statistics.median(tp), statistics.median(tr)
    rows.append(("7. Python `bodyvib.System.frf`, `seated7`, 10 000 points (peer: the Rust library's `frequency_response`, the same call without Python; the ratio is the binding's overhead, target ≥ 1/1.5)", b, a, err, frf_flops / PEAK_FLOPS / a))
    # 8. `bodyvib.evaluate` of a one-hour 1 kHz numpy array against
    # phonometry on the same array in the same process.
    rp = run_json([args.python, pycases, "evaluate", str(3600 * args.hours), str(args.rounds)])
    c = rp["check"]
    err = max(agree([c["ours"][0]], [c["peer"][0]], 2e-3, "Python a_w"),
              agree(c["ours"][1:], c["peer"][1:], 5e-3, "Python VDV, MTVV"))
    a, b = statistics.median(rp["ours"]), statistics.median(rp["peer"])
    n = int(3600 * args.hours * 1000)
    rows.append((f"8. Python `bodyvib.evaluate` of a {args.hours:g} h numpy array at 1 kHz (Wk, a_w, VDV, MTVV) against phonometry on the same array in the same process (target ≥ 20×)", b, a, err, n * 4 / CLOCK_HZ / a))
    # 9. The GIL released: eight `System.frf` calls of 200 000 points on
    # one thread, then on two threads of the same process.
    tone, ttwo = [], []
    for _ in range(max(2, args.rounds // 2)):
        r = run_json([args.python, pycases, "threads", "200000", "8"])
        tone.append(r["peer"][0])
        ttwo.append(r["ours"][0])
    a, b = statistics.median(ttwo), statistics.median(tone)
    rows.append(("9. eight Python `System.frf` calls of 200 000 points: on two threads (bodyvib column) against one after the other (peer column); the ratio is what the released GIL gives on two cores", b, a, 0.0, 8 * 20 * frf_flops / PEAK_FLOPS / a / 2))
    # 10. ISO 2631-5 (issue 18): bodyvib.shock of a one-hour 1 kHz array
    # with shocks against phonometry's multiple_shock_assessment.
    rp = run_json([args.python, pycases, "shock", str(3600 * args.hours), str(args.rounds)])
    c = rp["check"]
    err = agree(c["ours"], c["peer"], 1e-5, "ISO 2631-5 D_z, R")
    a, b = statistics.median(rp["ours"]), statistics.median(rp["peer"])
    # Bound: the 12-state recursion, ~170 flops a sample.
    rows.append((f"10. Python `bodyvib.shock` (ISO 2631-5:2018: spinal response, D_z, R) of a {args.hours:g} h numpy array at 1 kHz with shocks, against phonometry's `multiple_shock_assessment` (FFT, Formula 2) on the same array", b, a, err, n * 170 / PEAK_FLOPS / a))
    write(args.out, rows)


def wav_f32(path, n, fs):
    """A seat-like record: band-limited Gaussian noise, 1 m/s² r.m.s., written in blocks."""
    import struct
    rng = np.random.default_rng(5)
    with open(path, "wb") as f:
        f.write(b"RIFF" + struct.pack("<I", 36 + 4 * n) + b"WAVE" + b"fmt " + struct.pack("<IHHIIHH", 16, 3, 1, fs, fs * 4, 4, 32) + b"data" + struct.pack("<I", 4 * n))
        block = 1 << 22
        b, a = np.array([0.2, 0.2]), np.array([1.0, -0.6])
        import scipy.signal
        zi = np.zeros(1)
        done = 0
        while done < n:
            m = min(block, n - done)
            x, zi = scipy.signal.lfilter(b, a, rng.standard_normal(m), zi=zi)
            (x * 2.0).astype("<f4").tofile(f)
            done += m


def timed_rss(cmd):
    """Wall time, peak resident memory (bytes) and standard output of one
    process, measured by GNU time (the rusage of a child forked from this
    Python process would count the parent's pages before the exec)."""
    t = time.perf_counter()
    p = subprocess.run(["/usr/bin/time", "-f", "%M", *cmd], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"compare: {cmd[0]} failed: {p.stderr.strip()}")
    kib = int(p.stderr.strip().splitlines()[-1])
    return time.perf_counter() - t, kib * 1024, p.stdout


def write(path, rows):
    today = datetime.date.today().isoformat()
    lines = [
        "# Benchmarks",
        "",
        f"Measured by `bench/compare` on {today}; machine: {machine()}.",
        "Each case runs in bodyvib and in its Python peer alternately (A B A B), several",
        "repetitions each; the table gives the median time of one repetition. The results",
        "are checked against each other inside the run (the largest relative difference is",
        "given) and the script fails if they disagree. The bound is the work the case",
        "needs, counted from the code (comments in `bench/compare.py`), over this core's",
        f"measured peak ({PEAK_FLOPS / 1e9:.0f} Gflop/s of FMAs, clock {CLOCK_HZ / 1e9:.2f} GHz; `peer_cases machine`),",
        "or the latency of a recursion, or reading the file, whichever is longer: the",
        "last column says how far from that limit bodyvib is.",
        "",
        "| case | peer | bodyvib | ratio | agreement | fraction of the bound |",
        "|---|---|---|---|---|---|",
    ]
    for name, peer, ours, err, frac in rows:
        lines.append(f"| {name} | {fmt(peer)} | {fmt(ours)} | {peer / ours:.1f}× | {err:.1e} | {frac:.2%} |")
    lines += [
        "",
        "bodyvib's sweep and exposure times are whole process runs (start-up, reading",
        "and writing included); the peers' are in-process (Python start-up excluded).",
        "Peak memory is GNU time's maximum resident set of each process (for the peer,",
        "the Python interpreter with numpy, scipy and phonometry loaded).",
        "",
    ]
    # The notes (why a target is missed, what was done) are written by hand:
    # kept from the file being replaced.
    notes = ""
    if os.path.exists(path):
        old = open(path).read()
        at = old.find("\n## ")
        if at >= 0:
            notes = old[at + 1:]
    with open(path, "w") as f:
        f.write("\n".join(lines) + ("\n" + notes if notes else ""))
    print("\n".join(lines))


def fmt(s):
    if s >= 1:
        return f"{s:.2f} s"
    if s >= 1e-3:
        return f"{s * 1e3:.2f} ms"
    return f"{s * 1e6:.1f} µs"


if __name__ == "__main__":
    main()
