#!/usr/bin/env python3
"""csgkit mesh against manifold3d and OpenSCAD 2021.01 on the same models, side by side (issue 4,
"Benchmarks"). Not a test: it prints a markdown table of seconds, triangles and volume error,
and the machine it ran on.

  .venv/bin/python bench/mesh_peers.py [--csgkit target/release/csgkit] [--models a,b]
                                       [--error 1e-3] [--openscad-timeout 300] [--quick]
                                       [--repeat 5]

For each model:
* the exact volume: a closed form where there is one, otherwise manifold3d's rebuild at a 1e-5
  target with its rigorous facet bound (tests/reference/manifold_ref.py);
* csgkit: `csgkit mesh MODEL -o x.stl --tolerance T --json`, with and without `--no-simplify`;
  in each mode T is searched (at most six runs, from 1/500 of the diagonal, up while the volume
  error stays within --error and down while it does not) for the coarsest T within the aim; the
  main table shows the faster mode, a second table both;
* manifold3d: the model rebuilt from its primitives with one segment count n for every circle,
  chosen from a run at n = 32 and the 1/n² law so that the volume error is about --error; the
  seconds are for building the solid (primitives, booleans, triangle count);
* OpenSCAD 2021.01: `openscad -o x.stl MODEL` as the model is written (its own $fn), wall
  seconds, with the STL's volume read by manifold3d.

Run it on a quiet machine. The seconds are wall time, the median of --repeat runs (default 5)
of the configuration found (csgkit's tolerance, manifold3d's segment count); OpenSCAD runs once.
Small models take hundredths of a second, where one run's noise on a shared VM is as large as
the figure, so the table also gives the ratio of the medians.
"""

import argparse
import json
import math
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "tests" / "reference"))
import manifold_ref  # noqa: E402

PI = math.pi
# Short name (for --models) → (name in the table, model, closed-form volume or None).
MODELS = {
    "dice": ("dice", "models/dice.scad", None),
    "torus": ("torus", "fixtures/reference-models/torus_R2_r05.scad", 2 * PI**2 * 2 * 0.5**2),
    "holes": (
        "cube with three holes",
        "bench/models/cube_three_holes.scad",
        10 - 1.5 * PI - (2 - math.sqrt(2)),
    ),
    "spheres": ("1,000-sphere grid", "models/sphere-grid.scad", 1000 * 4 / 3 * PI * 0.8**3),
    "menger": (
        "Menger sponge level 3",
        "fixtures/reference-models/menger3.scad",
        (20 / 27) ** 3,
    ),
}
QUICK = ["torus", "holes"]


def machine():
    cpu = platform.processor() or "unknown CPU"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    return f"{os.cpu_count()} cores (nproc), {cpu}, load average {load} at start"


def tree_of(csgkit, model, tmp):
    out = Path(tmp) / "tree.json"
    subprocess.run([csgkit, "tree", "--format", "json", "-o", str(out), str(model)], check=True)
    return json.loads(out.read_text())


def exact_volume(tree, closed_form):
    if closed_form is not None:
        return closed_form, "closed form"
    segments, _, _ = manifold_ref.choose_segments(tree, 1e-5, 1024, 4e6)
    solid, acc = manifold_ref.build(tree, segments)
    v, bound = solid.volume(), acc.rigorous + acc.estimated
    return v, f"manifold3d ± {bound / v:.1e}"


def median(xs):
    xs = sorted(xs)
    return 0.5 * (xs[(len(xs) - 1) // 2] + xs[len(xs) // 2])


def manifold_run(tree, exact, error, repeat=1):
    """Seconds (median of `repeat` runs), triangles, relative error at the segment count that
    gives about `error`, and that count."""

    def timed(n):
        start = time.perf_counter()
        solid, _ = manifold_ref.build(tree, lambda leaf: n)
        triangles = solid.num_tri()  # forces manifold3d's lazy booleans
        return time.perf_counter() - start, triangles, solid.volume() / exact - 1.0

    def repeated(n):
        runs = [timed(n) for _ in range(repeat)]
        return (median([r[0] for r in runs]),) + runs[0][1:]

    if not manifold_ref.has_curves(tree["root"]):
        return repeated(3) + (0,)
    _, _, e32 = timed(32)
    n = 32 if abs(e32) <= error else 4 * math.ceil(32 * math.sqrt(abs(e32) / error) / 4)
    return repeated(n) + (n,)


def csgkit_once(csgkit, model, tolerance, simplify, exact, tmp):
    """(seconds, triangles, relative volume error, tolerance, refined, maximal deviation) of one
    `csgkit mesh` run, or an error.

    The seconds are csgkit's own report: meshing and validating (wall time). They leave out
    reading the model (milliseconds), writing the STL, and the exact volume the command
    computes for its report (`csgkit volume` at 1e-6, up to seconds on the Menger sponge),
    as manifold3d's leave out everything but building the solid.
    """
    stl = Path(tmp) / "csgkit.stl"
    flags = [] if simplify else ["--no-simplify"]
    p = subprocess.run(
        [csgkit, "mesh", str(model), "-o", str(stl), "--tolerance", repr(tolerance), "--json",
         "--quiet"] + flags,
        capture_output=True, text=True,
    )
    if p.returncode != 0:
        return ("error: " + p.stderr.strip().splitlines()[-1]) if p.stderr.strip() else "error"
    r = json.loads(p.stdout)
    # A grid too coarse for the model is refined (csgkit mesh says so): that run is not
    # at this tolerance, and the search must not go coarser through it.
    refined = r["tolerance"] != r.get("tolerance_requested", r["tolerance"])
    return (r["seconds"], r["triangles"], r["mesh_volume"] / exact - 1.0, tolerance, refined,
            r.get("max_deviation") or 0.0)


def csgkit_search(csgkit, model, diagonal, simplify, exact, error, tmp, runs=6):
    """The coarsest tolerance found (at most `runs` runs) whose volume error is at most `error`.

    Starts at 1/500 of the diagonal, then grows the tolerance while the error stays within the
    aim and shrinks it while it does not; each step follows the error's growth with the
    tolerance (squared on smooth parts, linear at edges), by a factor between 1.25 and 3.
    Returns the passing run with the largest tolerance, else the last run. A run whose grid
    csgkit refined (too coarse for the model) counts as beyond the aim.
    """
    tolerance = diagonal / 500
    best, last = None, None
    for _ in range(runs):
        r = csgkit_once(csgkit, model, tolerance, simplify, exact, tmp)
        if isinstance(r, str):
            return best or r
        refined = r[4]
        # (seconds, triangles, error, tolerance, max deviation)
        r = r[:4] + (r[5],)
        last = r
        rel = max(abs(r[2]), 1e-12)
        if refined:
            # Treated as beyond the aim: back off towards the last pass.
            rel = 4 * error
        if rel <= error:
            if best is None or r[3] > best[3]:
                best = r
            step = min(3.0, max(1.25, math.sqrt(error / rel) * 0.9))
            tolerance *= step
        else:
            step = max(1 / 3, min(0.8, math.sqrt(error / rel) * 0.9))
            if best is not None:
                # Between a pass and a failure: bisect geometrically.
                tolerance = math.sqrt(best[3] * tolerance)
                if tolerance / best[3] < 1.1:
                    break
            else:
                tolerance *= step
    return best or last


def csgkit_repeat(csgkit, model, run, simplify, exact, tmp, repeat):
    """`run` (a search result) with its seconds replaced by the median of `repeat` runs at its
    tolerance (the search's own run among them)."""
    if not isinstance(run, tuple) or repeat <= 1:
        return run
    seconds = [run[0]]
    for _ in range(repeat - 1):
        r = csgkit_once(csgkit, model, run[3], simplify, exact, tmp)
        if isinstance(r, tuple):
            seconds.append(r[0])
    return (median(seconds),) + run[1:]


def csgkit_run(csgkit, model, exact, error, tmp, modes=("simplified", "grid"), repeat=1):
    """{"simplified": run, "grid": run}: each mode's coarsest run within `error`, its seconds
    the median of `repeat` runs."""
    help_text = subprocess.run([csgkit, "--help"], capture_output=True, text=True).stdout
    if " mesh " not in help_text:
        return None
    tree = tree_of(csgkit, model, tmp)
    lo, hi = (tree["root"]["bbox"][0], tree["root"]["bbox"][1])
    diagonal = math.dist(lo, hi)
    runs = {}
    for mode in modes:
        simplify = mode == "simplified"
        found = csgkit_search(csgkit, model, diagonal, simplify, exact, error, tmp)
        runs[mode] = csgkit_repeat(csgkit, model, found, simplify, exact, tmp, repeat)
    return runs


def fastest(runs, error):
    """The fastest of the modes' runs that met the aim (else the first mode's)."""
    ok = [(r[0], mode, r) for mode, r in runs.items() if isinstance(r, tuple) and abs(r[2]) <= error]
    if not ok:
        return next(iter(runs.items()))
    _, mode, r = min(ok)
    return mode, r


def openscad_run(model, exact, timeout, tmp):
    exe = shutil.which("openscad")
    if exe is None:
        return "openscad not installed (apt-get install openscad)"
    version = subprocess.run([exe, "--version"], capture_output=True, text=True)
    stl = Path(tmp) / "openscad.stl"
    start = time.perf_counter()
    try:
        p = subprocess.run([exe, "-o", str(stl), str(model)], capture_output=True, text=True,
                           timeout=timeout)
    except subprocess.TimeoutExpired:
        return f"over {timeout} s"
    seconds = time.perf_counter() - start
    if p.returncode != 0 or not stl.exists():
        return f"failed (exit {p.returncode})"
    tris = manifold_ref.read_stl(str(stl))
    v = signed_volume(tris)
    return seconds, len(tris), v / exact - 1.0, (version.stderr or version.stdout).strip()


def signed_volume(tris):
    import numpy as np

    t = tris.astype(np.float64)
    return float(np.einsum("ij,ij->i", t[:, 0], np.cross(t[:, 1], t[:, 2])).sum() / 6.0)


def cell(result, extra=""):
    if result is None:
        return "n/a (no `csgkit mesh`)", "", ""
    if isinstance(result, str):
        return result, "", ""
    seconds, triangles, err = result[:3]
    return f"{seconds:.3g}{extra}", f"{triangles:,}", f"{err:+.2e}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--csgkit", default=str(REPO / "target" / "release" / "csgkit"))
    ap.add_argument("--models", help="comma-separated names: " + ", ".join(MODELS))
    ap.add_argument("--error", type=float, default=1e-3, help="volume error to aim at (0.1 %%)")
    ap.add_argument("--openscad-timeout", type=float, default=300)
    ap.add_argument("--quick", action="store_true", help="only " + ", ".join(QUICK))
    ap.add_argument("--no-openscad", action="store_true")
    ap.add_argument("--repeat", type=int, default=5,
                    help="runs of the configuration found whose median seconds are shown")
    ap.add_argument("--modes", default="simplified,grid",
                    help="csgkit modes to search: simplified (edge collapse) and/or grid "
                         "(--no-simplify)")
    args = ap.parse_args()
    names = QUICK if args.quick else (args.models.split(",") if args.models else list(MODELS))
    print(f"Machine: {machine()}\n")
    rows = []
    openscad_version = ""
    for key in names:
        if key not in MODELS:
            sys.exit(f"unknown model {key!r}; the models are: {', '.join(MODELS)}")
        name, path, closed = MODELS[key]
        model = REPO / path
        with tempfile.TemporaryDirectory() as tmp:
            tree = tree_of(args.csgkit, model, tmp)
            exact, source = exact_volume(tree, closed)
            c = csgkit_run(args.csgkit, model, exact, args.error, tmp, args.modes.split(","),
                           args.repeat)
            m = manifold_run(tree, exact, args.error, args.repeat)
            o = "skipped" if args.no_openscad else openscad_run(model, exact, args.openscad_timeout, tmp)
            if isinstance(o, tuple):
                openscad_version = o[3]
        rows.append((name, exact, source, c, m, o))
        print(f"done: {name}", file=sys.stderr)
    print(f"Aim: volume error {args.error:.0e}. OpenSCAD: {openscad_version or 'n/a'}.\n")
    print(f"Seconds: median of {args.repeat} runs (OpenSCAD: one).\n")
    print("| model | exact volume | csgkit s | csgkit triangles | csgkit error | manifold3d s "
          "| manifold3d triangles | manifold3d error | manifold3d n | csgkit / manifold3d "
          "| OpenSCAD s | OpenSCAD triangles | OpenSCAD error |")
    print("|---" * 13 + "|")
    for name, exact, source, c, m, o in rows:
        mode, best = fastest(c, args.error) if isinstance(c, dict) else ("", c)
        label = ("" if not isinstance(best, tuple)
                 else f" ({mode}, T={best[3]:.3g}, max deviation {best[4]:.2g})")
        cs = cell(best, label)
        ms = cell(m)
        os_ = cell(o)
        ratio = (f"{best[0] / m[0]:.2f}×" if isinstance(best, tuple) and isinstance(m, tuple)
                 and m[0] > 0 else "")
        print(f"| {name} | {exact:.8g} ({source}) | {' | '.join(cs)} | {' | '.join(ms)} | {m[3]} "
              f"| {ratio} | {' | '.join(os_)} |")
    print("\ncsgkit in both modes (simplified: edge collapse on; grid: --no-simplify), coarsest "
          "tolerance found within the aim:\n")
    print("| model | simplified s | triangles | error | T | max deviation | grid s | triangles "
          "| error | T | max deviation |")
    print("|---" * 11 + "|")
    for name, _, _, c, _, _ in rows:
        if not isinstance(c, dict):
            continue
        cols = []
        for mode in ("simplified", "grid"):
            r = c.get(mode, "not run")
            if isinstance(r, tuple):
                cols += [f"{r[0]:.3g}", f"{r[1]:,}", f"{r[2]:+.2e}", f"{r[3]:.3g}", f"{r[4]:.2g}"]
            else:
                cols += [str(r), "", "", "", ""]
        print(f"| {name} | {' | '.join(cols)} |")


if __name__ == "__main__":
    main()
