#!/usr/bin/env python3
"""Checks dobcsim::formats' outputs with readers dobcsim did not write (ctest drives it: tests/formats/CMakeLists.txt).

  check_formats.py npm-ci --source DIR --node-dir DIR --cache DIR
      Installs the npm packages pinned by DIR/package-lock.json into --node-dir (npm ci; npm's cache in --cache), once:
      a second run with the same lock file does nothing. Exit 77 (ctest: skipped) if node or npm is missing or npm
      cannot reach the registry.
  check_formats.py mcap --compression zstd|lz4|none --convert EXE --source DIR --node-dir DIR --work DIR
      Writes a recording CSV by hand, converts it with EXE (formats_convert) and reads the MCAP with node
      (read_mcap.mjs: @mcap/core's McapIndexedReader and McapStreamReader), which compares every value with the CSV.
      Exit 77 if the npm packages are not installed (formats.npm_ci skipped).
  check_formats.py mat --convert EXE --work DIR
      The same recording as .mat, read with scipy.io.loadmat: every value must equal the CSV's (NaN where the cell
      is empty, bit for bit otherwise), units and meta present. Exit 77 if scipy is not installed.
  check_formats.py run --mode in-process|distributed --run EXE --components EXE,… --scenario-include FILE
                       --source DIR --node-dir DIR --work DIR [--domain N]
      End to end: writes a short scenario (FILE included, 2 s) and runs it with EXE (dobcsim-run) --record
      csv,mcap,mat, then reads the run's recording.mcap with read_mcap.mjs (@mcap/core: channels, units from
      run.json's signals, metadata from the scenario, scenario.yaml attached, zstd, every value = the CSV's) and its
      recording.mat with scipy.io.loadmat (every number = the CSV's bit for bit, units = run.json's signals).
      in-process: also a second run must give byte-identical .mcap and .mat, and --record csv,xls must exit 2
      naming 'xls' and the formats expected. distributed: a run in processes over DDS (--domain N) is checked the
      same way and must give the .mcap and .mat of an in-process run, byte for byte. Last, a negative control: a
      copy of the CSV with one value changed by one ulp must make both readers' checks fail.
      Exit 77 only if @mcap/core is not installed (formats.npm_ci skipped: no npm registry) and all else passed.
"""
import argparse
import base64
import hashlib
import json
import math
import os
import re
import shutil
import struct
import subprocess
import sys

SKIP = 77
STEPS = 200
ESO_ENDS = 150  # eso's cells are empty from this step on

HEADER = ("step,t,x1,x2,x3,x4,y1,y2,u1,ucmd1,controller,d1,w1,w2,"
          "dob.dhat1,dob.what1,dob.what2,eso.dhat1,eso.what1,eso.what2")
SCENARIO = "pitch hold (\u03bb)"
MAT_NAME = "pitch_hold____"  # the scenario's name made a MATLAB identifier
UNITS = {"t": "s", "x1": "ft/s", "x2": "rad", "x3": "\u00b0/s", "y1": "ft/s", "u1": "deg", "ucmd1": "deg",
         "d1": "deg", "w1": "deg", "eso.dhat1": "rad"}
METADATA = {"git_sha": "0123abc", "run.id": "r-42", "operator": "Zo\u00eb", "2nd key": "v"}
ATTACHMENTS = {"scenario.yaml": "name: pitch hold (\u03bb)\ntime: {step: 0.01, steps: 200}\n".encode(),
               "blob.bin": bytes(range(256))}


def cell(v):
    """A CSV cell: the shortest text that reads back to the same double (Python's repr), or '' for None."""
    return "" if v is None else repr(float(v))


def make_recording(work):
    """A recording by hand: 200 steps, 4 states, 2 outputs, 1 input, d and 2 w; observers dob and eso (eso has
    no model of w, so its what cells are empty, and it ends at step 150). Odd doubles on purpose."""
    rows = [HEADER]
    for k in range(STEPS):
        t = k * 0.01
        x = [math.sin(0.05 * k * (j + 1)) * 10.0 ** (j - 2) + k * 1e-3 for j in range(4)]
        y = [x[0] * 0.5, x[1] - x[2] / 3.0]
        if k == 3:
            x = [5e-324, -0.0, 1.7976931348623157e308, 2.2250738585072014e-308]
        if k == 4:
            x = [0.1, 1.0 / 3.0, -1e-300, 123456789.12345679]
        if k == 5:
            y = [1e16, 1e-05]
        u = [-0.3 * x[0] + 0.01 * k] if k != 3 else [-0.0]
        ucmd = [u[0] * 1.5]
        controller = "lqr" if k < 50 else "dobc-\u03bb"
        if k == 10:
            controller = ""
        if k == 7:
            controller = 'with"quote\\'
        if k == STEPS - 1:
            u, ucmd = [None], [None]  # no input at the last step: no control message there
        d = [0.2 * math.cos(0.1 * k)]
        w = [math.cos(0.1 * k), -math.sin(0.1 * k)]
        dob = [d[0] + 1e-4 * k, w[0] * 0.99, w[1] * 0.99 if k != 20 else None]
        eso = [d[0] - 1e-4 * k, None, None] if k < ESO_ENDS else [None, None, None]
        cells = [str(k), cell(t)] + [cell(v) for v in x + y + u + ucmd] + [controller] + \
                [cell(v) for v in d + w + dob + eso]
        rows.append(",".join(cells))
    os.makedirs(work, exist_ok=True)
    csv = os.path.join(work, "recording.csv")
    with open(csv, "w", encoding="utf-8", newline="\n") as f:
        f.write("\n".join(rows) + "\n")
    for name, data in ATTACHMENTS.items():
        with open(os.path.join(work, name), "wb") as f:
            f.write(data)
    return csv


def convert(exe, work, csv, extra):
    args = [exe, csv, "--scenario", SCENARIO, "--step", "0.01"]
    for k, v in UNITS.items():
        args += ["--unit", f"{k}={v}"]
    for k, v in METADATA.items():
        args += ["--meta", f"{k}={v}"]
    for name in ATTACHMENTS:
        args += ["--attach", f"{name}={os.path.join(work, name)}"]
    print("+", " ".join(args + extra), flush=True)
    subprocess.run(args + extra, check=True)


def fresh(work):
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)


# ---------------------------------------------------------------------------------------------------- npm ci
NETWORK_ERRORS = ("ENOTFOUND", "EAI_AGAIN", "ETIMEDOUT", "ECONNREFUSED", "ECONNRESET", "ENETUNREACH",
                  "EHOSTUNREACH", "socket hang up", "network")


def npm_ci(a):
    npm, node = shutil.which("npm"), shutil.which("node")
    if not npm or not node:
        print("SKIP: node or npm is not installed (the MCAP tests need node 18+ and npm)")
        return SKIP
    os.makedirs(a.node_dir, exist_ok=True)
    lock_src = os.path.join(a.source, "package-lock.json")
    with open(lock_src, "rb") as f:
        lock = f.read()
    stamp = os.path.join(a.node_dir, ".installed-package-lock.json")
    if os.path.exists(os.path.join(a.node_dir, "node_modules", ".package-lock.json")) and os.path.exists(stamp):
        with open(stamp, "rb") as f:
            if f.read() == lock:
                print(f"the packages of {lock_src} are installed in {a.node_dir}")
                return 0
    for name in ("package.json", "package-lock.json"):
        shutil.copyfile(os.path.join(a.source, name), os.path.join(a.node_dir, name))
    cmd = [npm, "ci", "--cache", a.cache, "--no-audit", "--no-fund", "--ignore-scripts", "--fetch-retries=1",
           "--fetch-retry-maxtimeout=20000", "--fetch-timeout=60000"]
    print("+", " ".join(cmd), f"(in {a.node_dir})", flush=True)
    p = subprocess.run(cmd, cwd=a.node_dir, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print(p.stdout)
    if p.returncode != 0:
        if any(e in p.stdout for e in NETWORK_ERRORS):
            print("SKIP: npm cannot reach the registry; the MCAP tests with @mcap/core are skipped")
            return SKIP
        print(f"npm ci failed (exit {p.returncode})")
        return 1
    with open(stamp, "wb") as f:
        f.write(lock)
    return 0


# ---------------------------------------------------------------------------------------------------- MCAP
def check_mcap(a):
    if not os.path.exists(os.path.join(a.node_dir, "node_modules", "@mcap", "core", "package.json")):
        print(f"SKIP: @mcap/core is not installed in {a.node_dir} (formats.npm_ci was skipped or has not run)")
        return SKIP
    fresh(a.work)
    csv = make_recording(a.work)
    out = os.path.join(a.work, f"recording-{a.compression}.mcap")
    extra = ["--mcap", out, "--compression", a.compression]
    if a.compression != "none":
        extra += ["--chunk-bytes", "4096"]  # many chunks; uncompressed: one chunk of the default 1 MiB
    convert(a.convert, a.work, csv, extra)
    expect = {
        "compression": "" if a.compression == "none" else a.compression,
        "scenario": SCENARIO,
        "step_seconds": "0.01",
        "units": UNITS,
        "metadata": METADATA,
        "attachments": {k: base64.b64encode(v).decode() for k, v in ATTACHMENTS.items()},
        "min_chunks": 2 if a.compression != "none" else 1,
    }
    expect_path = os.path.join(a.work, "expect.json")
    with open(expect_path, "w", encoding="utf-8") as f:
        json.dump(expect, f, ensure_ascii=False, indent=1)
    script = os.path.join(a.node_dir, "read_mcap.mjs")  # beside node_modules, where node resolves its imports
    shutil.copyfile(os.path.join(a.source, "read_mcap.mjs"), script)
    cmd = ["node", script, "--mcap", out, "--csv", csv, "--expect", expect_path]
    print("+", " ".join(cmd), flush=True)
    return subprocess.run(cmd).returncode


# ---------------------------------------------------------------------------------------------------- MAT
class Failures:
    def __init__(self):
        self.list = []

    def check(self, ok, what):
        if not ok:
            self.list.append(what)
            if len(self.list) <= 30:
                print("FAIL:", what)


def same_double(a, b):
    """Equal as doubles, bit for bit (so -0 differs from 0); NaN equals NaN."""
    a, b = float(a), float(b)
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return struct.pack("<d", a) == struct.pack("<d", b)


def read_csv(csv):
    with open(csv, encoding="utf-8") as f:
        lines = f.read().split("\n")
    assert lines[-1] == ""
    header = lines[0].split(",")
    rows = [line.split(",") for line in lines[1:-1]]
    return header, rows


def mat_text(v):
    """A char cell or field as loadmat gives it: str, or an empty array for ''."""
    import numpy as np
    if isinstance(v, str):
        return v
    v = np.asarray(v)
    if v.size == 0:
        return ""
    return str(v.reshape(-1)[0])


MATLAB_KEYWORDS = {"break", "case", "catch", "classdef", "continue", "else", "elseif", "end", "for", "function",
                   "global", "if", "otherwise", "parfor", "persistent", "return", "spmd", "switch", "try", "while"}


def mat_identifier(name, prefix, taken=()):
    """A name made a MATLAB identifier as mat.h states it: [^A-Za-z0-9_] → '_', `prefix` if it does not start with a
    letter or is a keyword, 63 characters at most, "_2", "_3", … where it clashes with one in `taken`."""
    ident = "".join(c if (c.isascii() and (c.isalnum() or c == "_")) else "_" for c in name)
    if not ident or not ident[0].isalpha() or ident in MATLAB_KEYWORDS:
        ident = prefix + ident
    ident = ident[:63]
    base, i = ident, 2
    while ident in taken:
        ident, i = f"{base[:63 - len(str(i)) - 1]}_{i}", i + 1
    return ident


class MatSpec:
    """What a recording's .mat must hold, beside the CSV's numbers: its variable's name, the scenario's name and step,
    the units (CSV column → unit, the known ones; observers' estimates fall back to d, w as recording_meta.h says) and
    meta ([(field, key, value)] in key order). The groups and observers come from the CSV's header."""

    def __init__(self, header, variable, scenario, step_seconds, units, meta):
        self.variable, self.scenario, self.step_seconds, self.units = variable, scenario, step_seconds, units
        self.meta = meta
        self.groups = {g: [c for c in header if re.fullmatch(rf"{g}\d+", c)] for g in ("x", "y", "u", "ucmd", "d", "w")}
        names = []
        for c in header:
            m = re.fullmatch(r"(.+)\.(dhat|what)\d+", c)
            if m and m.group(1) not in names:
                names.append(m.group(1))
        fixed = ["scenario", "step_seconds", "step", "t", "x", "y", "u", "ucmd", "d", "w", "controller", "observers",
                 "units", "meta", "meta_keys"]
        self.observers = []  # (name, field, dhat columns, what columns)
        taken = set(fixed)
        for o in names:
            field = mat_identifier(o, "obs_", taken)
            taken.add(field)
            self.observers.append((o, field, [c for c in header if re.fullmatch(rf"{re.escape(o)}\.dhat\d+", c)],
                                   [c for c in header if re.fullmatch(rf"{re.escape(o)}\.what\d+", c)]))
        self.fields = fixed[:12] + [o[1] for o in self.observers] + fixed[12:]

    def unit(self, column, observer=None):
        if column in self.units:
            return self.units[column]
        if observer is not None:
            m = re.fullmatch(rf"{re.escape(observer)}\.(dhat|what)(\d+)", column)
            return self.units.get({"dhat": "d", "what": "w"}[m.group(1)] + m.group(2), "")
        return ""


def check_loaded(f, m, header, rows, spec, ascii_only):
    """Checks one loadmat() result against the CSV and `spec` (MatSpec); with ascii_only, text that is not ASCII is
    not compared."""
    import numpy as np
    n = len(rows)
    col = {name: i for i, name in enumerate(header)}
    label = "loadmat()" if ascii_only else "loadmat(uint16_codec='utf-16')"

    def text(got, want, what):
        if not (ascii_only and not want.isascii()):
            f.check(mat_text(got) == want, f"{label} {what}: {got!r} != {want!r}")

    def texts(got, want, what):
        got = list(np.asarray(got).reshape(-1))
        f.check(len(got) == len(want), f"{label} {what}: {len(got)} entries, expected {len(want)}")
        for i, (g, w) in enumerate(zip(got, want)):
            text(g, w, f"{what}[{i}]")

    def matrix(arr, names, what):
        arr = np.asarray(arr)
        f.check(arr.shape == (n, len(names)) and arr.dtype == np.float64, f"{label} {what}: {arr.shape} {arr.dtype}")
        if arr.shape != (n, len(names)):
            return
        for j, name in enumerate(names):
            for k in range(n):
                cell_text = rows[k][col[name]]
                want = float("nan") if cell_text == "" else float(cell_text)
                f.check(same_double(arr[k, j], want),
                        f"{label} {what}[{k},{j}] (CSV {name}, line {k + 2}): {arr[k, j]!r} != {cell_text!r}")

    f.check(m["__header__"].startswith(b"MATLAB 5.0 MAT-file, Platform: dobcsim, Created by: dobcsim::formats"),
            f"{label} header {m['__header__']!r}")
    f.check(sorted(k for k in m if not k.startswith("__")) == [spec.variable], f"{label} variables {list(m)}")
    if spec.variable not in m:
        return
    s = m[spec.variable][0, 0]
    f.check(list(s.dtype.names) == spec.fields, f"{label} fields {s.dtype.names}, expected {spec.fields}")
    if list(s.dtype.names) != spec.fields:
        return
    text(s["scenario"], spec.scenario, "scenario")
    f.check(same_double(s["step_seconds"][0, 0], spec.step_seconds), f"{label} step_seconds {s['step_seconds']!r}")

    matrix(s["step"], ["step"], "step")
    matrix(s["t"], ["t"], "t")
    for g, names in spec.groups.items():
        matrix(s[g], names, g)
    for name, field, dhat, what in spec.observers:
        o = s[field][0, 0]
        f.check(list(o.dtype.names) == ["dhat", "what"], f"{label} {field} fields {o.dtype.names}")
        matrix(o["dhat"], dhat, f"{field}.dhat")
        matrix(o["what"], what, f"{field}.what")

    f.check(s["controller"].shape == (n, 1), f"{label} controller shape {s['controller'].shape}")
    texts(s["controller"], [r[col["controller"]] for r in rows], "controller")
    texts(s["observers"], [o[0] for o in spec.observers], "observers")

    units = s["units"][0, 0]
    unit_fields = ["t", *spec.groups, *(o[1] for o in spec.observers)]
    f.check(list(units.dtype.names) == unit_fields, f"{label} units fields {units.dtype.names}, expected {unit_fields}")
    if list(units.dtype.names) == unit_fields:
        text(units["t"], spec.units.get("t", "s"), "units.t")
        for g, names in spec.groups.items():
            texts(units[g], [spec.unit(c) for c in names], f"units.{g}")
        for name, field, dhat, what in spec.observers:
            texts(units[field][0, 0]["dhat"], [spec.unit(c, name) for c in dhat], f"units.{field}.dhat")
            texts(units[field][0, 0]["what"], [spec.unit(c, name) for c in what], f"units.{field}.what")

    meta = s["meta"][0, 0]
    texts(s["meta_keys"], [key for _, key, _ in spec.meta], "meta_keys")
    f.check(list(meta.dtype.names or ()) == [field for field, _, _ in spec.meta], f"{label} meta fields {meta.dtype.names}")
    for field, key, value in spec.meta:
        if field in (meta.dtype.names or ()):
            text(meta[field], value, f"meta.{field}")


def check_mat_file(f, out, header, rows, spec):
    """whosmat, then loadmat with the default codec (numbers and ASCII text) and with utf-16 (all text)."""
    import scipy.io
    info = scipy.io.whosmat(out)
    f.check([(i[0], i[2]) for i in info] == [(spec.variable, "struct")], f"whosmat: {info}")
    # Text is UTF-16 (miUINT16 char data, as MATLAB keeps char): scipy decodes it with the system codec unless told
    # uint16_codec='utf-16'. Default options: every number and every ASCII text; with utf-16: all text.
    loaded = None
    for ascii_only in (True, False):
        loaded = scipy.io.loadmat(out) if ascii_only else scipy.io.loadmat(out, uint16_codec="utf-16")
        check_loaded(f, loaded, header, rows, spec, ascii_only)
    return loaded


def check_mat(a):
    try:
        import numpy as np
        import scipy
        import scipy.io
    except ImportError as e:
        print(f"SKIP: scipy is not installed ({e}); Debian: apt-get install python3-scipy")
        return SKIP
    print("scipy", scipy.__version__, "numpy", np.__version__)
    fresh(a.work)
    csv = make_recording(a.work)
    out = os.path.join(a.work, "recording.mat")
    convert(a.convert, a.work, csv, ["--mat", out])
    header, rows = read_csv(csv)
    n = len(rows)
    f = Failures()
    # The meta fields by hand (not by mat_identifier): "2nd key" starts with a digit, "run.id" has a dot.
    meta = [("meta_2nd_key", "2nd key"), ("git_sha", "git_sha"), ("operator", "operator"), ("run_id", "run.id")]
    spec = MatSpec(header, MAT_NAME, SCENARIO, 0.01, UNITS, [(fd, k, METADATA[k]) for fd, k in meta])
    assert spec.fields[12:14] == ["dob", "eso"] and spec.unit("dob.dhat1", "dob") == "deg"  # d1's unit: none of its own
    m = check_mat_file(f, out, header, rows, spec)
    s = m[MAT_NAME][0, 0] if MAT_NAME in m else None
    f.check(s is not None and bool(np.isnan(s["eso"][0, 0]["dhat"][ESO_ENDS:, 0]).all()),
            "eso.dhat is not NaN after it ended")
    if f.list:
        print(f"{len(f.list)} checks failed")
        return 1
    print(f"{out}: every value of {n} rows equals the CSV's; units, meta, controller and observers as written")
    return 0


# ---------------------------------------------------------------------------------------------------- real runs
RUN_FORMATS = ("recording.mcap", "recording.mat")


def write_run_scenario(work, include):
    path = os.path.join(work, "a4d-short.yaml")
    with open(path, "w", encoding="utf-8") as f:
        f.write(f"# formats.run: a short A4D run (tests/formats/check_formats.py)\ninclude: {include}\n"
                "time: {duration: 2}\nmetrics: {window_start: 1, estimate_window: 0.5}\n")
    return path


def dobcsim_run(a, scenario, out, mode, record="csv,mcap,mat"):
    """Runs dobcsim-run; returns (exit code, stdout + stderr)."""
    cmd = [a.run, scenario, "--out", out, "--no-plots", "-q"] + (["--record", record] if record is not None else [])
    cmd += ["--in-process"] if mode == "in-process" else ["--domain", str(a.domain)]
    print("+", " ".join(cmd), flush=True)
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=240)
    if p.stdout:
        print(p.stdout.rstrip())
    return p.returncode, p.stdout


def sha256(path):
    with open(path, "rb") as fh:
        return hashlib.sha256(fh.read()).hexdigest()


def same_bytes(f, what, dir_a, dir_b, names=RUN_FORMATS):
    for name in names:
        pa, pb = os.path.join(dir_a, name), os.path.join(dir_b, name)
        if not (os.path.exists(pa) and os.path.exists(pb)):
            f.check(False, f"{what}: {name} missing")
            continue
        ha, hb = sha256(pa), sha256(pb)
        f.check(ha == hb, f"{what}: {name} differs: {pa} ({os.path.getsize(pa)} bytes, sha256 {ha}) vs {pb} "
                          f"({os.path.getsize(pb)} bytes, sha256 {hb})")
        if ha == hb:
            print(f"{what}: {name} byte-identical ({os.path.getsize(pa)} bytes, sha256 {ha[:16]}…)")


def run_expectations(out):
    """What the run's .mcap and .mat must carry, from the run's own files (not from the converter): run.json's
    signals (CSV column → {name, unit}) and the resolved scenario.yaml, the attachment."""
    import yaml
    with open(os.path.join(out, "run.json"), encoding="utf-8") as fh:
        run = json.load(fh)
    with open(os.path.join(out, "scenario.yaml"), "rb") as fh:
        scenario_bytes = fh.read()
    sc = yaml.safe_load(scenario_bytes.decode("utf-8"))
    step = float(sc["time"]["step"])
    signals = run["signals"]
    units = {c: s["unit"] for c, s in signals.items() if isinstance(s, dict) and s.get("unit")}
    metadata = {"scenario": sc["name"], "description": sc.get("description", ""), "step": repr(step),
                "steps": str(run["steps"])}
    if isinstance(sc.get("plant"), dict) and sc["plant"].get("fmu"):
        fmu = sc["plant"]["fmu"]
        metadata["plant.fmu"] = os.path.basename(fmu["path"] if isinstance(fmu, dict) else fmu)
    observers = list((sc.get("observers") or {}).keys())
    return {"run": run, "signals": signals, "units": units, "metadata": metadata, "step": step,
            "scenario": sc["name"], "scenario_bytes": scenario_bytes, "observers": observers}


def check_run_mcap(a, f, out, csv, e, label):
    """read_mcap.mjs on the run's recording.mcap (against `csv`). Returns None if @mcap/core is not installed."""
    if not os.path.exists(os.path.join(a.node_dir, "node_modules", "@mcap", "core", "package.json")):
        print(f"NOTE: @mcap/core is not installed in {a.node_dir} (formats.npm_ci skipped): {label} .mcap not read")
        return None
    expect = {
        "compression": "zstd",  # dobcsim-run's default (McapOptions)
        "scenario": e["scenario"],
        "step_seconds": repr(e["step"]),
        "units": e["units"],
        "metadata": e["metadata"],
        "attachments": {"scenario.yaml": base64.b64encode(e["scenario_bytes"]).decode()},
        "min_chunks": 1,
        "channels": ["dobcsim/plant/output", "dobcsim/control", "dobcsim/disturbance",
                     *(f"dobcsim/estimate/{o}" for o in e["observers"])],
    }
    expect_path = os.path.join(a.work, f"expect-{label.replace(' ', '-')}.json")
    with open(expect_path, "w", encoding="utf-8") as fh:
        json.dump(expect, fh, ensure_ascii=False, indent=1)
    script = os.path.join(a.node_dir, "read_mcap.mjs")
    shutil.copyfile(os.path.join(a.source, "read_mcap.mjs"), script)
    cmd = ["node", script, "--mcap", os.path.join(out, "recording.mcap"), "--csv", csv, "--expect", expect_path]
    print("+", " ".join(cmd), flush=True)
    rc = subprocess.run(cmd).returncode
    f.check(rc == 0, f"{label}: read_mcap.mjs exit {rc}")
    return rc == 0


def check_run_mat(f, out, csv, e, label):
    import numpy as np
    header, rows = read_csv(csv)
    meta = []
    taken = set()
    for key in sorted(e["metadata"]):
        field = mat_identifier(key, "meta_", taken)
        taken.add(field)
        meta.append((field, key, e["metadata"][key]))
    spec = MatSpec(header, mat_identifier(e["scenario"], "dobcsim_") if e["scenario"] else "dobcsim",
                   e["scenario"], e["step"], e["units"], meta)
    before = len(f.list)
    m = check_mat_file(f, os.path.join(out, "recording.mat"), header, rows, spec)
    # The units as run.json states them, column by column, straight from its signals.
    s = m.get(spec.variable, None) if m is not None else None
    if s is not None and "units" in s.dtype.names:
        u = s[0, 0]["units"][0, 0]
        for g, names in spec.groups.items():
            got = [mat_text(v) for v in np.asarray(u[g]).reshape(-1)]
            want = [e["signals"].get(c, {}).get("unit", "") for c in names]
            f.check(got == want, f"{label} .mat units.{g} {got} != run.json signals {want}")
        f.check(mat_text(u["t"]) == e["signals"].get("t", {}).get("unit", "s"), f"{label} .mat units.t")
    ok = len(f.list) == before
    if ok:
        print(f"{label}: recording.mat: every value of {len(rows)} rows × {len(header)} columns equals the CSV's bit "
              f"for bit; units = run.json's signals, meta {sorted(e['metadata'])}")
    return ok


def check_run_output(a, f, out, label):
    """Both readers on one run's output. Returns False if the .mcap was not read (no @mcap/core)."""
    missing = [n for n in ("recording.csv", "run.json", "scenario.yaml", *RUN_FORMATS)
               if not os.path.exists(os.path.join(out, n))]
    f.check(not missing, f"{label}: {out} lacks {missing}")
    if missing:
        return True
    csv = os.path.join(out, "recording.csv")
    e = run_expectations(out)
    header, rows = read_csv(csv)
    f.check(len(rows) == e["run"]["rows"] and len(rows) > 1000, f"{label}: {len(rows)} CSV rows, run.json rows "
                                                                 f"{e['run']['rows']}")
    f.check(all(c in header for c in e["signals"]), f"{label}: run.json signals {list(e['signals'])} not all CSV "
                                                    f"columns {header}")
    f.check(e["observers"] == ["dob"], f"{label}: observers {e['observers']}")
    read = check_run_mcap(a, f, out, csv, e, label)
    check_run_mat(f, out, csv, e, label)
    return read is not None


def negative_control(a, out):
    """A copy of the run's CSV with one value one ulp off must fail both readers' checks (so they can fail)."""
    header, rows = read_csv(os.path.join(out, "recording.csv"))
    k, c = len(rows) // 2, header.index("x2")
    bad = os.path.join(a.work, "tampered")
    fresh(bad)
    old = rows[k][c]
    rows[k][c] = repr(math.nextafter(float(old), math.inf))
    csv = os.path.join(bad, "recording.csv")
    with open(csv, "w", encoding="utf-8", newline="\n") as fh:
        fh.write("\n".join([",".join(header)] + [",".join(r) for r in rows]) + "\n")
    print(f"negative control: {csv} has x2 = {rows[k][c]} at line {k + 2} (the run's: {old}); its checks must FAIL:",
          flush=True)
    e = run_expectations(out)
    results = []
    f = Failures()
    mcap = check_run_mcap(a, f, out, csv, e, "negative control")
    if mcap is not None:
        results.append(("read_mcap.mjs", not mcap))
    before = len(f.list)
    check_run_mat(f, out, csv, e, "negative control")
    results.append(("scipy", len(f.list) > before))
    for reader, failed in results:
        print(f"negative control: the {reader} check {'failed, as it must' if failed else 'PASSED: it cannot fail'}")
    return all(failed for _, failed in results)


def check_run(a):
    try:
        import numpy  # noqa: F401
        import scipy.io  # noqa: F401
        import yaml  # noqa: F401
    except ImportError as e:
        print(f"FAIL: {e}: this test needs scipy and PyYAML (Debian: apt-get install python3-scipy python3-yaml)")
        return 1
    missing = [p for p in [a.run, *a.components.split(",")] if not os.access(p, os.X_OK)]
    if missing:
        print(f"FAIL: not built: {' '.join(missing)} (cmake --build BUILD --target dobcsim-run dobcsim-plant "
              "dobcsim-disturbance dobcsim-observer dobcsim-controller)")
        return 1
    fresh(a.work)
    scenario = write_run_scenario(a.work, a.scenario_include)
    f = Failures()
    read_all = True

    first = os.path.join(a.work, "in-process")
    rc, _ = dobcsim_run(a, scenario, first, "in-process")
    f.check(rc == 0, f"dobcsim-run --in-process exit {rc}")
    if a.mode == "in-process":
        if rc == 0:
            read_all &= check_run_output(a, f, first, "in-process")
        # Determinism: a second run, the same bytes.
        second = os.path.join(a.work, "in-process-2")
        rc, _ = dobcsim_run(a, scenario, second, "in-process")
        f.check(rc == 0, f"second dobcsim-run --in-process exit {rc}")
        same_bytes(f, "two in-process runs", first, second, ("recording.csv", *RUN_FORMATS))
        # A format that is none: exit 2 (usage), naming it and the formats expected, nothing recorded.
        bad = os.path.join(a.work, "xls")
        rc, text = dobcsim_run(a, scenario, bad, "in-process", record="csv,xls")
        f.check(rc == 2, f"--record csv,xls: exit {rc}, expected 2")
        f.check("'xls'" in text and "expected csv, mcap or mat" in text,
                f"--record csv,xls: the message does not name 'xls' and the formats expected: {text!r}")
        f.check(not any(os.path.exists(os.path.join(bad, n)) for n in ("recording.csv", *RUN_FORMATS)),
                f"--record csv,xls recorded something in {bad}")
        # The scenario's run.record chooses the formats; --record overrides it.
        with open(scenario, encoding="utf-8") as fh:
            text = fh.read()
        keyed = os.path.join(a.work, "a4d-short-record.yaml")
        with open(keyed, "w", encoding="utf-8") as fh:
            fh.write(text + "run: {record: [csv, mat]}\n")
        by_key = os.path.join(a.work, "run-record")
        rc, _ = dobcsim_run(a, keyed, by_key, "in-process", record=None)
        f.check(rc == 0, f"run.record [csv, mat]: exit {rc}")
        f.check(os.path.exists(os.path.join(by_key, "recording.mat")) and not os.path.exists(os.path.join(by_key, "recording.mcap")),
                f"run.record [csv, mat]: expected recording.mat and no recording.mcap in {by_key}")
        same_bytes(f, "run.record [csv, mat] vs --record csv,mcap,mat", first, by_key, ("recording.csv", "recording.mat"))
        overridden = os.path.join(a.work, "run-record-overridden")
        rc, _ = dobcsim_run(a, keyed, overridden, "in-process", record="csv")
        f.check(rc == 0 and not os.path.exists(os.path.join(overridden, "recording.mat")),
                f"--record csv over run.record [csv, mat]: exit {rc}, or a recording.mat in {overridden}")
    else:
        dist = os.path.join(a.work, "distributed")
        rc, _ = dobcsim_run(a, scenario, dist, "distributed")
        f.check(rc == 0, f"dobcsim-run --domain {a.domain} exit {rc}")
        if rc == 0:
            with open(os.path.join(dist, "run.json"), encoding="utf-8") as fh:
                f.check(json.load(fh).get("domain") == a.domain, "run.json: not the domain asked for")
            read_all &= check_run_output(a, f, dist, "distributed")
        same_bytes(f, "in-process vs distributed", first, dist, ("recording.csv", *RUN_FORMATS))

    if f.list:
        print(f"{len(f.list)} checks failed")
        return 1
    if not negative_control(a, first):
        print("FAIL: the negative control: a changed value went unnoticed")
        return 1
    if not read_all:
        print("SKIP: every other check passed, but the .mcap was not read with @mcap/core (formats.npm_ci skipped)")
        return SKIP
    print(f"{a.mode}: the run's .mcap and .mat read by @mcap/core and scipy equal its CSV; all checks passed")
    return 0


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    n = sub.add_parser("npm-ci")
    n.add_argument("--source", required=True)
    n.add_argument("--node-dir", required=True)
    n.add_argument("--cache", required=True)
    mc = sub.add_parser("mcap")
    mc.add_argument("--compression", choices=["zstd", "lz4", "none"], required=True)
    mc.add_argument("--convert", required=True)
    mc.add_argument("--source", required=True)
    mc.add_argument("--node-dir", required=True)
    mc.add_argument("--work", required=True)
    mt = sub.add_parser("mat")
    mt.add_argument("--convert", required=True)
    mt.add_argument("--work", required=True)
    r = sub.add_parser("run")
    r.add_argument("--mode", choices=["in-process", "distributed"], required=True)
    r.add_argument("--run", required=True, help="dobcsim-run")
    r.add_argument("--components", required=True, help="the service executables it starts, comma-separated")
    r.add_argument("--scenario-include", required=True, help="the scenario the test's short one includes")
    r.add_argument("--source", required=True)
    r.add_argument("--node-dir", required=True)
    r.add_argument("--work", required=True)
    r.add_argument("--domain", type=int, default=214)
    a = p.parse_args()
    return {"npm-ci": npm_ci, "mcap": check_mcap, "mat": check_mat, "run": check_run}[a.cmd](a)


if __name__ == "__main__":
    sys.exit(main())
