#!/usr/bin/env bash
# The Cornell box benchmark, csgkit side: renders models/cornell.scad with `csgkit render --mode
# path` at the sample counts Mitsuba was measured at (fixtures/cornell/mitsuba_rmse.json), measures
# each image with the same code and metrics (bench/cornell_mitsuba.py --compare), and prints a
# markdown table beside Mitsuba's figures.
#   bench/cornell_csgkit.sh                  # 512x512 at 4 16 64 spp, seed 1
#   RES=128 SPP="16 64" bench/cornell_csgkit.sh
#   MITSUBA_LIVE=1 bench/cornell_csgkit.sh   # Mitsuba rendered first in the same run, same sizes
# Wall and CPU seconds are of the whole command; csgkit's own --json "seconds" is shown too.
# Environment: RES (128 or 512), SPP, SEED, MODEL, CSGKIT (default target/release/csgkit), OUT
# (images), MITSUBA_LIVE=1 (measure Mitsuba now, seed MITSUBA_SEED, default 1001, instead of
# the fixture's figures; its CPU seconds are of `mi.render` alone, scene loaded), MITSUBA_JSON
# (an earlier live run's OUT/mitsuba_live.json, to put another csgkit build beside it).
# Needs .venv-render (scripts/render-peers-env) and a release build with `csgkit render`.
set -euo pipefail
cd "$(dirname "$0")/.."
RES=${RES:-512}
SPP=${SPP:-4 16 64}
SEED=${SEED:-1}
CSGKIT=${CSGKIT:-target/release/csgkit}
OUT=${OUT:-$(mktemp -d -t cornell.XXXXXX)}
PY=.venv-render/bin/python
MODEL=${MODEL:-models/cornell.scad}
FIXTURE=fixtures/cornell/mitsuba_rmse.json

[ -x "$PY" ] || { echo "error: $PY missing; run scripts/render-peers-env" >&2; exit 1; }
[ -f "$MODEL" ] || { echo "error: $MODEL missing" >&2; exit 1; }
"$CSGKIT" render --help >/dev/null 2>&1 || {
    echo "error: '$CSGKIT render' not available; build with: cargo build --release" >&2
    exit 1
}
mkdir -p "$OUT"
PEER=${MITSUBA_JSON:-$FIXTURE}
if [ "${MITSUBA_LIVE:-0}" = 1 ]; then
    # shellcheck disable=SC2086 # SPP is a list of numbers
    "$PY" bench/cornell_mitsuba.py --res "$RES" --spp $SPP --seeds "${MITSUBA_SEED:-1001}" \
        --json "$OUT/mitsuba_live.json" >"$OUT/mitsuba_live.md"
    PEER="$OUT/mitsuba_live.json"
fi

SOURCE=fixture
[ "$PEER" = "$FIXTURE" ] || SOURCE="measured now, seed ${MITSUBA_SEED:-1001}"
echo "Cornell box ${RES}x${RES}, csgkit path vs Mitsuba 3 scalar_rgb ($SOURCE); $(nproc) CPUs" \
    "($(lscpu | sed -n 's/^Model name: *//p')), $(uptime | sed 's/.*load average/load average/')"
echo
echo "| spp | csgkit wall s | its --json seconds | CPU s | M samples / wall s | M samples / CPU s | rmse_clamped | rmse_masked | bias |" \
    "Mitsuba CPU s | Mitsuba M samples / CPU s | Mitsuba rmse_clamped (mean [min, max]) | Mitsuba rmse_masked max | csgkit / Mitsuba samples per CPU s |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for spp in $SPP; do
    image="$OUT/csgkit_${RES}_${spp}.exr"
    TIMEFORMAT='%R %U %S'
    timing=$({ time "$CSGKIT" render "$MODEL" -o "$image" --width "$RES" --height "$RES" \
        --mode path --spp "$spp" --seed "$SEED" --quiet --json >"$OUT/csgkit_${spp}.json" \
        2>"$OUT/csgkit_${spp}.log"; } 2>&1) || {
        echo "error: csgkit render failed, see $OUT/csgkit_${spp}.log" >&2
        exit 1
    }
    "$PY" bench/cornell_mitsuba.py --compare "$image" >"$OUT/metrics_${spp}.json"
    "$PY" - "$PEER" "$OUT/metrics_${spp}.json" "$RES" "$spp" "$timing" "$OUT/csgkit_${spp}.json" <<'PY'
import json, sys
fixture, metrics, res, spp, timing, report = sys.argv[1:]
try:  # csgkit's own render time (--json "seconds"), without process start and parsing
    own = float(json.loads(open(report).read().strip().splitlines()[-1])["seconds"])
    own_cell = f"{own:.2f}"
except (OSError, ValueError, KeyError, IndexError, TypeError):
    own_cell = "n/a"
m = json.load(open(metrics))
wall, user, system = map(float, timing.split())
wall = max(wall, 1e-3)
cpu = max(user + system, 1e-3)
samples = int(res) ** 2 * int(spp)
doc = json.load(open(fixture))
if "runs" in doc:  # a live run of bench/cornell_mitsuba.py --json: same statistics
    runs = [r for r in doc["runs"] if r["res"] == int(res) and r["spp"] == int(spp)]
    stat = lambda k: {"mean": sum(r[k] for r in runs) / len(runs),
                      "min": min(r[k] for r in runs), "max": max(r[k] for r in runs)}
    peer = {k: stat(k) for k in ("cpu_seconds", "samples_per_cpu_second", "rmse_clamped",
                                 "rmse_masked")} if runs else None
else:
    peer = doc["mitsuba_runs"].get(f"{res}x{res}@{spp}spp")
if peer:
    r = peer["rmse_clamped"]
    peer_cpu = peer.get("cpu_seconds", {}).get("mean")
    ratio = samples / cpu / peer["samples_per_cpu_second"]["mean"]
    peer_cells = (f"{peer_cpu:.2f} | " if peer_cpu else "n/a | ") + (
        f"{peer['samples_per_cpu_second']['mean'] / 1e6:.3f} | {r['mean']:.5f} "
        f"[{r['min']:.5f}, {r['max']:.5f}] | {peer['rmse_masked']['max']:.5f} | {ratio:.2f}×")
else:
    peer_cells = "not measured | | | | "
print(f"| {spp} | {wall:.2f} | {own_cell} | {cpu:.2f} | {samples / wall / 1e6:.3f} | {samples / cpu / 1e6:.3f} | "
      f"{m['rmse_clamped']:.5f} | {m['rmse_masked']:.5f} | {m['bias']:.4f} | {peer_cells} |")
PY
done
echo
echo "images and logs: $OUT"
