#!/usr/bin/env python3
"""Driver of the performance comparison (run it through scripts/compare.sh).

The paper's closed-loop traction run with the lumped LuGre model (tirelab's default setup = the
fig5 preset, t_end = 0.3 s) is run by

- tirelab (examples/compare_run.rs): ROS2 at the fixed step dt = 1e-4 s, as the app runs it (every
  step recorded) and without the time series (--samples 2); also adaptive ROS2 over a range of rtol;
- the same scheme in plain C (benches/compare/lumped.c), which must agree with tirelab to ~1e-9;
- scipy's solve_ivp, LSODA and Radau, at rtol 1e-3 ... 1e-10 (benches/compare/scipy_run.py).

The error of a run is the largest relative error of (v, omega, x) at t_end against a converged
reference (tirelab adaptive at rtol = 1e-12, checked against tirelab fixed dt = 1e-6). For every
other tool the fastest run whose error is at most tirelab's ("equal accuracy") is compared with
tirelab's time. The N = 1000 cell run is timed too. The tables are printed and written to
target/compare/report.md.
"""

import argparse
import datetime
import json
import math
import os
import platform
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "target" / "compare"
RUST = ROOT / "target" / "release" / "examples" / "compare_run"
C_BIN = OUT / "lumped"
SCIPY = ROOT / "benches" / "compare" / "scipy_run.py"

TOLERANCES = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10]
REFERENCE_RTOL = 1e-12
CHECK_DT = 1e-6
# C and Rust run the same arithmetic: they must agree to this (relative)
AGREE = 1e-9
# the targets
SCIPY_SPEEDUP_TARGET = 100.0
C_RATIO_TARGET = 1.5
STATE = ("v", "omega", "x")


def run_json(cmd):
    """Run a command and return the JSON objects it prints, one a line."""
    cmd = [str(c) for c in cmd]
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        sys.exit(f"compare: {' '.join(cmd)} failed ({proc.returncode}):\n{proc.stderr}")
    return [json.loads(line) for line in proc.stdout.splitlines() if line.strip()]


def rust(*args):
    return run_json([RUST, *args])[0]


def rel_error(run, ref, keys=STATE):
    return max(abs(run[k] - ref[k]) / abs(ref[k]) for k in keys)


def flatten(d, prefix=""):
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(flatten(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out


def check_parameters(setup):
    """The C program hard-codes its parameters: every one must equal the Rust setup's."""
    c = flatten(run_json([C_BIN, "--print-params"])[0])
    rs = flatten(setup)
    bad = [f"{k}: C {v!r} vs tirelab {rs.get(k)!r}" for k, v in c.items() if rs.get(k) != v]
    if bad:
        sys.exit("compare: the C program's parameters differ from tirelab's setup:\n  "
                 + "\n  ".join(bad))
    return len(c)


def fmt_ms(x):
    return f"{x:.3f}" if x < 10 else f"{x:.1f}"


def table(rows, header):
    """A Markdown table."""
    widths = [max(len(str(r[i])) for r in [header, *rows]) for i in range(len(header))]
    line = lambda r: "| " + " | ".join(str(c).ljust(w) for c, w in zip(r, widths)) + " |"
    sep = "|" + "|".join("-" * (w + 2) for w in widths) + "|"
    return "\n".join([line(header), sep, *map(line, rows)])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    ap.add_argument("--repeat", type=int, default=200,
                    help="repeats of the fast runs (tirelab fixed, C); median reported")
    ap.add_argument("--scipy-repeat", type=int, default=5, help="repeats of each scipy run")
    ap.add_argument("--cells-repeat", type=int, default=5, help="repeats of the N = 1000 run")
    ap.add_argument("--strict", action="store_true",
                    help="exit 1 when a target of the issue is not met")
    args = ap.parse_args()
    for exe in (RUST, C_BIN):
        if not exe.exists():
            sys.exit(f"compare: {exe} is missing (run scripts/compare.sh)")
    OUT.mkdir(parents=True, exist_ok=True)
    notes = []

    # the setup, and the C program's copy of it
    setup = json.loads(subprocess.run([RUST, "--print-setup"], cwd=ROOT, capture_output=True,
                                      text=True, check=True).stdout)
    setup_file = OUT / "setup.json"
    setup_file.write_text(json.dumps(setup, indent=2))
    n_params = check_parameters(setup)
    dt = setup["scenario"]["dt"]
    t_end = setup["scenario"]["t_end"]
    print(f"setup: tirelab's default (fig5), lumped, dt = {dt} s, t_end = {t_end} s; "
          f"the C program's {n_params} parameters equal it", file=sys.stderr)

    # the reference, checked against a tiny fixed step
    print("reference runs ...", file=sys.stderr)
    ref = rust("--integrator", "adaptive", "--rtol", REFERENCE_RTOL, "--repeat", 1)
    check = rust("--dt", CHECK_DT, "--repeat", 1)
    ref_gap = rel_error(check, ref)

    # tirelab fixed, C
    print("tirelab and C ...", file=sys.stderr)
    tl = rust("--repeat", args.repeat)
    tl_bare = rust("--repeat", args.repeat, "--samples", 2)
    c = run_json([C_BIN, "--repeat", args.repeat])[0]
    tl_err = rel_error(tl, ref)
    c_err = rel_error(c, ref)
    agree = rel_error(c, tl, ("v", "omega", "x", "z", "F"))
    same_bare = rel_error(tl_bare, tl, ("v", "omega", "x", "z", "F"))
    if ref_gap > 0.05 * tl_err:
        notes.append(f"WARNING: the reference and fixed dt = {CHECK_DT:g} differ by "
                     f"{ref_gap:.1e}, not small against tirelab's error {tl_err:.1e}")

    # tirelab adaptive, scipy
    print("tirelab adaptive ...", file=sys.stderr)
    adaptive = []
    for rtol in TOLERANCES:
        r = rust("--integrator", "adaptive", "--rtol", rtol, "--samples", 2,
                 "--repeat", max(3, args.repeat // 10))
        r["err"] = rel_error(r, ref)
        adaptive.append(r)
    print("scipy (LSODA, Radau) ...", file=sys.stderr)
    scipy = run_json([sys.executable, SCIPY, "--setup", setup_file,
                      "--rtols", ",".join(f"{t:g}" for t in TOLERANCES),
                      "--repeat", args.scipy_repeat])
    for r in scipy:
        r["err"] = rel_error(r, ref) if "v" in r else math.inf

    print("tirelab N = 1000 cells ...", file=sys.stderr)
    cells = rust("--friction", "cells", "--cells", 1000, "--repeat", args.cells_repeat)

    # equal accuracy: the fastest run with an error at most tirelab's
    def fastest(runs):
        ok = [r for r in runs if r["err"] <= tl_err]
        return min(ok, key=lambda r: r["median_ms"]) if ok else None

    t0 = tl["median_ms"]
    rows = [
        ["tirelab (ROS2, every step recorded)", f"fixed dt={dt:g}, {tl['steps']} steps",
         fmt_ms(t0), f"{tl_err:.2e}", "1.00"],
        ["tirelab (ROS2, no time series)", f"fixed dt={dt:g}, --samples 2",
         fmt_ms(tl_bare["median_ms"]), f"{rel_error(tl_bare, ref):.2e}",
         f"{tl_bare['median_ms'] / t0:.2f}"],
        ["C (same ROS2 scheme, gcc -O3)", f"fixed dt={dt:g}, {c['steps']} steps",
         fmt_ms(c["median_ms"]), f"{c_err:.2e}", f"{c['median_ms'] / t0:.2f}"],
    ]
    best = {}
    for label, runs in [("tirelab adaptive ROS2", adaptive),
                        ("scipy LSODA", [r for r in scipy if r["method"] == "LSODA"]),
                        ("scipy Radau", [r for r in scipy if r["method"] == "Radau"])]:
        b = fastest(runs)
        best[label] = b
        if b is None:
            rows.append([label, "no tolerance reached tirelab's error", "-", "-", "-"])
            continue
        work = f"{b['steps']} steps" if label.startswith("tirelab") else \
            f"nfev={b['nfev']}, steps={b['steps']}"
        rows.append([f"{label} (equal accuracy)", f"rtol={b['rtol']:g}, {work}",
                     fmt_ms(b["median_ms"]), f"{b['err']:.2e}", f"{b['median_ms'] / t0:.2f}"])
    rows.append(["tirelab N=1000 cells", f"fixed dt={dt:g}, {cells['steps']} steps",
                 fmt_ms(cells["median_ms"]), "(other model)", f"{cells['median_ms'] / t0:.1f}"])
    main_table = table(rows, ["tool", "settings", "time ms (median)", "error", "ratio to tirelab"])

    sweep = []
    for r in adaptive:
        sweep.append(["tirelab adaptive", f"{r['rtol']:g}", fmt_ms(r["median_ms"]),
                      f"{r['steps']} (+{r['rejected']} rej.)", "-", f"{r['err']:.2e}",
                      f"{r['median_ms'] / t0:.2f}"])
    for r in scipy:
        if "v" not in r:
            sweep.append([f"scipy {r['method']}", f"{r['rtol']:g}", "failed", "-", "-",
                          r.get("error", "?"), "-"])
            continue
        sweep.append([f"scipy {r['method']}", f"{r['rtol']:g}", fmt_ms(r["median_ms"]),
                      str(r["steps"]), f"{r['nfev']} / {r['njev']}", f"{r['err']:.2e}",
                      f"{r['median_ms'] / t0:.2f}"])
    sweep_table = table(sweep, ["tool", "rtol", "time ms", "steps", "nfev / njev", "error",
                                "ratio to tirelab"])

    # targets
    targets = []
    speedups = {k: (b["median_ms"] / t0 if b else math.inf) for k, b in best.items()
                if k.startswith("scipy")}
    for k, s in speedups.items():
        targets.append((f"tirelab ≥ {SCIPY_SPEEDUP_TARGET:g}× faster than {k} at equal accuracy",
                        s >= SCIPY_SPEEDUP_TARGET, f"{s:.1f}×"))
    for label, run in [("tirelab", tl), ("tirelab without the time series", tl_bare)]:
        ratio = run["median_ms"] / c["median_ms"]
        targets.append((f"{label} within {C_RATIO_TARGET:g}× of C", ratio <= C_RATIO_TARGET,
                        f"{ratio:.2f}× C"))
    targets.append((f"C agrees with tirelab to {AGREE:g} (same scheme)", agree <= AGREE,
                    f"max rel. diff {agree:.1e} over v, ω, x, z, F"))

    final = table([[name, f"{r['v']:.15g}", f"{r['omega']:.15g}", f"{r['x']:.15g}",
                    f"{r['F']:.10g}"] for name, r in
                   [("reference (adaptive rtol=1e-12)", ref), (f"tirelab fixed dt={CHECK_DT:g}", check),
                    (f"tirelab fixed dt={dt:g}", tl), (f"C fixed dt={dt:g}", c)]],
                  ["run", "v m/s", "ω rad/s", "x m", "F N"])

    load = os.getloadavg()
    report = "\n".join([
        "# tirelab performance comparison",
        "",
        f"{datetime.datetime.now().isoformat(timespec='seconds')}, {platform.machine()}, "
        f"{os.cpu_count()} cores, load average {load[0]:.2f} (timings are noisy when other work "
        f"runs). The paper's closed-loop traction run (default setup = fig5), lumped LuGre, "
        f"t_end = {t_end} s. Error = largest relative error of (v, ω, x) at t_end against the "
        f"reference (tirelab adaptive ROS2, rtol = {REFERENCE_RTOL:g}; it differs from fixed "
        f"dt = {CHECK_DT:g} by {ref_gap:.1e}). Fast runs: median of {args.repeat}; scipy: median "
        f"of {args.scipy_repeat}. \"Equal accuracy\" = the fastest run whose error ≤ tirelab's "
        f"({tl_err:.2e}).",
        "",
        main_table,
        "",
        "## Targets",
        "",
        *[f"- {'met' if ok else 'NOT met'}: {name} ({detail})" for name, ok, detail in targets],
        *[f"- {n}" for n in notes],
        "",
        "## Every tolerance",
        "",
        sweep_table,
        "",
        "## Final states",
        "",
        final,
        "",
        f"tirelab with time series: {tl['median_ms']:.3f} ms median, {tl['min_ms']:.3f} ms min; "
        f"without: {tl_bare['median_ms']:.3f} / {tl_bare['min_ms']:.3f} ms; C: "
        f"{c['median_ms']:.3f} / {c['min_ms']:.3f} ms. The time series does not change the "
        f"state (difference {same_bare:.1e}).",
        "",
    ])
    (OUT / "report.md").write_text(report)
    (OUT / "results.json").write_text(json.dumps({
        "reference": ref, "check": check, "tirelab": tl, "tirelab_bare": tl_bare, "c": c,
        "adaptive": adaptive, "scipy": scipy, "cells": cells}, indent=1))
    print(report)
    print(f"(written to {(OUT / 'report.md').relative_to(ROOT)})", file=sys.stderr)
    if agree > AGREE:
        sys.exit(f"compare: C and tirelab disagree ({agree:.1e} > {AGREE:g})")
    if args.strict and not all(ok for _, ok, _ in targets):
        sys.exit(1)


if __name__ == "__main__":
    main()
