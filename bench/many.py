#!/usr/bin/env python3
"""Many records (issue 21): N one-hour records at 1 kHz (float WAV, each
its own file) evaluated by `bodyvib evaluate DIR --per-file --format jsonl
--no-spectrum` on every core, against the cores' combined single-file
throughput: one record alone with `--threads 1`, times N, over the cores.
Prints a Markdown table for BENCHMARKS.md. The records are copies of one
(with its first sample changed, so that no two files are the same bytes),
written to a temporary folder and removed at the end: N · 14.4 MB of disk
(14.4 GB for the issue's 1000).

    bench/.venv/bin/python bench/many.py [--records 1000]
"""
import argparse
import json
import os
import shutil
import statistics
import struct
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BODYVIB = os.path.join(ROOT, "target", "release", "bodyvib")
sys.path.insert(0, os.path.join(ROOT, "bench"))
import compare  # noqa: E402


def timed(cmd):
    t = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"many: {cmd[:3]} failed: {p.stderr.strip()[:500]}")
    return time.perf_counter() - t, p.stdout


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--records", type=int, default=1000)
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args()
    tmp = tempfile.mkdtemp()
    try:
        logs = os.path.join(tmp, "logs")
        os.mkdir(logs)
        first = os.path.join(logs, "r0000.wav")
        compare.wav_f32(first, 3600 * 1000, 1000)
        for i in range(1, args.records):
            path = os.path.join(logs, f"r{i:04d}.wav")
            shutil.copyfile(first, path)
            with open(path, "r+b") as f:
                f.seek(44)
                f.write(struct.pack("<f", 0.001 * i))
        cores = os.cpu_count()
        # Alternated: one record alone on one thread, then all of them.
        single, many = [], []
        for _ in range(args.rounds):
            single.append(statistics.median(timed([BODYVIB, "evaluate", first, "--no-spectrum", "--threads", "1", "--format", "json"])[0] for _ in range(5)))
            dt, out = timed([BODYVIB, "evaluate", logs, "--per-file", "--no-spectrum", "--format", "jsonl"])
            lines = [json.loads(line) for line in out.splitlines()]
            if len(lines) != args.records or any("error" in line for line in lines):
                sys.exit("many: not every record was evaluated")
            many.append(dt)
        one, all_ = statistics.median(single), statistics.median(many)
        combined = args.records * one / cores
        print("| case | time | against the cores' combined single-file throughput |")
        print("|---|---|---|")
        print(f"| one 1 h record, `--threads 1` (whole process) | {one * 1e3:.1f} ms | |")
        print(f"| {args.records} such records, `evaluate DIR --per-file --format jsonl` on {cores} cores | {all_:.2f} s | {combined / all_:.0%} (ideal {combined:.2f} s) |")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
