#!/usr/bin/env python3
"""Writes the bad-input corpus: small model files, CSV and WAV records that a
careless user or an attacker could give bodyvib. Each file's first line (or,
for binary files, its name) says what it tries. The test that runs every
command over it is crates/cli/tests/cli/corpus.rs; inputs too big to keep in
git (sparse files of gigabytes, devices, attachment bombs) are made there.

    python3 tests/corpus/make.py     # rewrites tests/corpus/{models,records}
"""
import os, struct, shutil

HERE = os.path.dirname(os.path.abspath(__file__))
BASE = '''format = "bodyvib-model/1"
coordinates = [ { name = "z1", unit = "m" }, { name = "th1", unit = "rad" } ]
inputs = [ { name = "seat", symbol = "q0" } ]
inertias = [
  { name = "pelvis", value = "m1", motion = "z1 + r1*th1" },
  { name = "pelvis-rot", value = "I1", motion = "th1" },
]
elements = [
  { name = "seat-pelvis", stiffness = "k1", damping = "c1", stretch = "z1 - q0" },
  { name = "hip", stiffness = "kt1", stretch = "th1" },
]
outputs = [ { name = "head", unit = "m", motion = "z1 + l1*th1" } ]
[parameters]
r1 = "l1 / 2"
l1 = 0.4
m1 = 10.0
I1 = 0.5
k1 = 1000.0
c1 = 50.0
kt1 = 200.0
'''

def edit(*pairs):
    t = BASE
    for a, b in pairs:
        assert t.count(a) == 1, a
        t = t.replace(a, b)
    return t

MODELS = {
    # Syntax and structure.
    "empty": "",
    "only-comment": "# nothing\n",
    "not-toml": "this is not toml at all {{{\n",
    "unclosed-string": 'format = "bodyvib-model/1\n',
    "wrong-format": edit(('"bodyvib-model/1"', '"bodyvib-model/99"')),
    "format-number": edit(('"bodyvib-model/1"', '1')),
    "no-coordinates": edit(('coordinates = [ { name = "z1", unit = "m" }, { name = "th1", unit = "rad" } ]\n', '')),
    "coordinates-table": edit(('coordinates = [ { name = "z1", unit = "m" }, { name = "th1", unit = "rad" } ]', 'coordinates = { z1 = "m" }')),
    "duplicate-coordinate": edit(('{ name = "th1", unit = "rad" }', '{ name = "z1", unit = "rad" }')),
    "unknown-key": edit(('format = "bodyvib-model/1"', 'format = "bodyvib-model/1"\nfrobnicate = 3')),
    "misspelt-key": edit(('inertias = [', 'inertia = [')),
    "key-after-table": BASE + 'gravity = 9.81\n',
    "empty-name": edit(('{ name = "z1", unit = "m" }', '{ name = "", unit = "m" }')),
    "unicode-names": edit(('{ name = "z1", unit = "m" }', '{ name = "z\u00e9\u0301\u202e", unit = "m" }')),
    "nul-in-string": edit(('name = "hip"', 'name = "h\\u0000ip"')),
    "bad-unit": edit(('{ name = "z1", unit = "m" }', '{ name = "z1", unit = "furlong" }')),
    # Expressions.
    "sqrt-call": edit(('r1 = "l1 / 2"', 'r1 = "sqrt(l1)"')),
    "division-by-zero": edit(('r1 = "l1 / 2"', 'r1 = "l1 / 0"')),
    "overflowing-power": edit(('r1 = "l1 / 2"', 'r1 = "10^400"')),
    "huge-literal": edit(('m1 = 10.0', 'm1 = 1e308')),
    "300-digit-number": edit(('m1 = 10.0', 'm1 = ' + '9' * 300 + '.0')),
    "300-digit-in-expression": edit(('r1 = "l1 / 2"', 'r1 = "l1 / ' + '7' * 300 + '"')),
    "nan-literal": edit(('m1 = 10.0', 'm1 = nan')),
    "inf-literal": edit(('k1 = 1000.0', 'k1 = inf')),
    "parameter-cycle": edit(('r1 = "l1 / 2"', 'r1 = "l1 / 2 + m1"'), ('m1 = 10.0', 'm1 = "r1 * 3"')),
    "self-reference": edit(('r1 = "l1 / 2"', 'r1 = "r1"')),
    "unknown-name": edit(('r1 = "l1 / 2"', 'r1 = "l9 / 2"')),
    "motion-in-parameter": edit(('r1 = "l1 / 2"', 'r1 = "z1 / 2"')),
    "deep-parentheses": edit(('r1 = "l1 / 2"', 'r1 = "' + '(' * 5000 + 'l1' + ')' * 5000 + '"')),
    "long-expression": edit(('r1 = "l1 / 2"', 'r1 = "' + ' + '.join(['l1'] * 20000) + '"')),
    "nonlinear-stretch": edit(('stretch = "th1"', 'stretch = "th1*z1*z1"')),
    "stretch-of-nothing": edit(('stretch = "th1"', 'stretch = "0"')),
    "trailing-operator": edit(('r1 = "l1 / 2"', 'r1 = "l1 / "')),
    # Physics that cannot be.
    "zero-mass": edit(('m1 = 10.0', 'm1 = 0.0')),
    "negative-mass": edit(('m1 = 10.0', 'm1 = -10.0')),
    "negative-stiffness": edit(('k1 = 1000.0', 'k1 = -1000.0')),
    "negative-damping": edit(('c1 = 50.0', 'c1 = -50.0')),
    "no-springs": edit(('  { name = "seat-pelvis", stiffness = "k1", damping = "c1", stretch = "z1 - q0" },\n  { name = "hip", stiffness = "kt1", stretch = "th1" },\n', '')),
    "unused-coordinate": edit(('{ name = "th1", unit = "rad" } ]', '{ name = "th1", unit = "rad" }, { name = "x9", unit = "m" } ]')),
    "tiny-stiffness": edit(('k1 = 1000.0', 'k1 = 1e-300')),
    "enormous-stiffness": edit(('k1 = 1000.0', 'k1 = 1e300')),
    "mixed-scales": edit(('kt1 = 200.0', 'kt1 = 1e-200'), ('k1 = 1000.0', 'k1 = 1e200')),
    "no-inputs": edit(('inputs = [ { name = "seat", symbol = "q0" } ]', 'inputs = []'), ('stretch = "z1 - q0"', 'stretch = "z1"')),
    "input-named-all": edit(('{ name = "seat", symbol = "q0" }', '{ name = "all", symbol = "q0" }')),
    "output-of-nothing": edit(('motion = "z1 + l1*th1"', 'motion = "0"')),
    # Attachments that must be refused unread.
    "attach-absolute": BASE + '[[attach]]\nmodel = "/etc/passwd"\nprefix = "p"\n',
    "attach-parent": BASE + '[[attach]]\nmodel = "../../../../etc/passwd"\nprefix = "p"\n',
    "attach-proc": BASE + '[[attach]]\nmodel = "/proc/self/environ"\nprefix = "p"\n',
    "attach-dev-zero": BASE + '[[attach]]\nmodel = "/dev/zero"\nprefix = "p"\n',
    "attach-self": BASE + '[[attach]]\nmodel = "attach-self.toml"\nprefix = "p"\n',
    "attach-missing": BASE + '[[attach]]\nmodel = "no-such-file.toml"\nprefix = "p"\n',
    "attach-empty-prefix": BASE + '[[attach]]\nmodel = "seated7"\nprefix = ""\n',
    "attach-unknown-input": BASE + '[[attach]]\nmodel = "seated7"\nprefix = "o"\ninputs = { nope = "q0" }\n',
    "attach-unknown-parameter": BASE + '[[attach]]\nmodel = "seated7"\nprefix = "o"\nparameters = { zz9 = 1.0 }\n',
    "attach-100-seated7": 'format = "bodyvib-model/1"\ninputs = [ { name = "seat", symbol = "q0" } ]\n' + ''.join(
        f'[[attach]]\nmodel = "seated7"\nprefix = "o{i}"\ninputs = {{ seat = "q0" }}\n' for i in range(100)),
    # Bodies and joints.
    "bodies-all-locked": '''format = "bodyvib-model/1"
inputs = [ { name = "seat", symbol = "q0" } ]
[[bodies]]
name = "a"
mass = 1.0
inertia = 0.1
at = [0, 0]
[[joints]]
name = "ground"
bodies = ["ground", "a"]
at = [0, 0]
lock = ["x", "z", "rotation"]
''',
    "body-negative-inertia": '''format = "bodyvib-model/1"
coordinates = [ { name = "z", unit = "m", motion = "a.z" } ]
inputs = [ { name = "seat", symbol = "q0" } ]
elements = [ { name = "s", stiffness = 1000.0, stretch = "z - q0" } ]
[[bodies]]
name = "a"
mass = 1.0
inertia = -0.1
at = [0, 0]
''',
    "body-unknown": '''format = "bodyvib-model/1"
coordinates = [ { name = "z", unit = "m", motion = "b.z" } ]
inputs = [ { name = "seat", symbol = "q0" } ]
[[bodies]]
name = "a"
mass = 1.0
inertia = 0.1
at = [0, 0]
''',
}

CSV = {
    "empty": "",
    "header-only": "t,z\n",
    "no-time-column": "a,b\n1,2\n3,4\n",
    "semicolons": "t;z\n0;0.1\n0.001;0.2\n",
    "tabs": "t\tz\n0\t0.1\n0.001\t0.2\n",
    "words": "t,z\n0,hello\n0.001,world\n",
    "nan": "t,z\n0,0.1\n0.001,NaN\n0.002,0.3\n",
    "inf": "t,z\n0,0.1\n0.001,inf\n0.002,0.3\n",
    "1e78": "t,z\n" + "".join(f"{i/1000},{1e78 if i % 2 else -1e78}\n" for i in range(500)),
    "1e154": "t,z\n" + "".join(f"{i/1000},{1e154 if i % 2 else -1e154}\n" for i in range(500)),
    "1e300": "t,z\n" + "".join(f"{i/1000},1e300\n" for i in range(500)),
    "decreasing-time": "t,z\n0.002,0.1\n0.001,0.2\n0,0.3\n",
    "repeated-time": "t,z\n0,0.1\n0,0.2\n0,0.3\n",
    "irregular-time": "t,z\n0,0.1\n0.001,0.2\n0.005,0.3\n0.006,0.1\n",
    "ragged-rows": "t,z,y\n0,0.1\n0.001,0.2,0.3,0.4\n",
    "unequal-quoted": 't,z\n"0",0.1\n"0.001,0.2\n',
    "300-digits": "t,z\n0," + "9" * 300 + "\n0.001,0.1\n",
    "one-sample": "t,z\n0,0.1\n",
    "binary-garbage": "t,z\n\x00\x01\x02\xff\n",
    "crlf": "t,z\r\n0,0.1\r\n0.001,0.2\r\n0.002,0.3\r\n",
    "bom": "\ufefft,z\n0,0.1\n0.001,0.2\n0.002,0.3\n",
    "many-columns": "t," + ",".join(f"c{i}" for i in range(5000)) + "\n" + "0," + ",".join("0" for _ in range(5000)) + "\n",
    "time-units": "t [s],z\n0,0.1\n0.001,0.2\n0.002,0.3\n",
    "huge-time-step": "t,z\n0,0.1\n1e300,0.2\n2e300,0.3\n",
    "tiny-time-step": "t,z\n0,0.1\n1e-300,0.2\n2e-300,0.3\n",
}

def wav(name, *, channels=1, rate=1000, bits=32, fmt=3, frames=1000, declared=None, truncate=None, value=0.1):
    data = b""
    for k in range(frames):
        for c in range(channels):
            if fmt == 3:
                data += struct.pack("<f", value)
            elif bits == 16:
                data += struct.pack("<h", int(value * 1000))
            else:
                data += struct.pack("<B", 128)
    block = channels * bits // 8
    fmt_chunk = struct.pack("<HHIIHH", fmt, channels, rate, rate * block, block, bits)
    size = len(data) if declared is None else declared
    body = b"WAVE" + b"fmt " + struct.pack("<I", 16) + fmt_chunk + b"data" + struct.pack("<I", size) + data
    blob = b"RIFF" + struct.pack("<I", 4 + len(body)) + body
    if truncate is not None:
        blob = blob[:truncate]
    return name, blob

WAVS = [
    wav("zero-rate", rate=0),
    wav("zero-channels", channels=0),
    wav("eight-bit", bits=8, fmt=1),
    wav("declared-4gb", declared=0xFFFFFFF0),
    wav("truncated-header", truncate=30),
    wav("truncated-data", truncate=200),
    wav("no-frames", frames=0),
    wav("nan-samples", value=float("nan")),
    wav("huge-samples", value=3e38),
    wav("many-channels", channels=64, frames=10),
    wav("rate-4e9", rate=4_000_000_000 // 8),
    ("not-a-wav", b"RIFF\x00\x00\x00\x00JUNKJUNK"),
]

def main():
    for sub in ("models", "records"):
        shutil.rmtree(os.path.join(HERE, sub), ignore_errors=True)
        os.makedirs(os.path.join(HERE, sub))
    for name, text in MODELS.items():
        with open(os.path.join(HERE, "models", name + ".toml"), "w", encoding="utf-8") as f:
            f.write(text)
    for name, text in CSV.items():
        with open(os.path.join(HERE, "records", name + ".csv"), "w", encoding="utf-8", newline="") as f:
            f.write(text)
    for name, blob in WAVS:
        with open(os.path.join(HERE, "records", name + ".wav"), "wb") as f:
            f.write(blob)
    # Not UTF-8.
    with open(os.path.join(HERE, "models", "latin1.toml"), "wb") as f:
        f.write(BASE.replace("pelvis-rot", "pelvis-r\u00f6t").encode("latin-1"))
    with open(os.path.join(HERE, "records", "latin1.csv"), "wb") as f:
        f.write("t,z\u00e9\n0,0.1\n0.001,0.2\n".encode("latin-1"))

main()
