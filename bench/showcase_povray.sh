#!/usr/bin/env bash
# The CSG showcase (fixtures/showcase/scene.md) in POV-Ray 3.7 and, when it can, csgkit's whitted
# renderer, side by side: one run each, timed, as a markdown table.
#   bench/showcase_povray.sh                 # 640x480
#   WIDTH=320 HEIGHT=240 bench/showcase_povray.sh
# Environment: WIDTH, HEIGHT, OUT (folder for the images; default a new temporary folder),
# CSGKIT (default target/release/csgkit), CSGKIT_ARGS (default "--spp 1 --max-depth 5", to match
# POV-Ray's one ray per pixel without +A and max_trace_level 5).
# Needs povray (Debian: apt-get install -y povray). Seconds are wall-clock of the whole command
# (parsing included); CPU is user+system of the command; POV-Ray's own trace time is shown too.
set -euo pipefail
cd "$(dirname "$0")/.."
REPO=$PWD
WIDTH=${WIDTH:-640}
HEIGHT=${HEIGHT:-480}
OUT=${OUT:-$(mktemp -d -t showcase.XXXXXX)}
CSGKIT=${CSGKIT:-$REPO/target/release/csgkit}
CSGKIT_ARGS=${CSGKIT_ARGS:---spp 1 --max-depth 5}
MODEL=$REPO/models/showcase.scad
mkdir -p "$OUT"

if ! command -v povray >/dev/null; then
    echo "error: povray not found; install POV-Ray 3.7 with: apt-get install -y povray" >&2
    exit 1
fi

# time_command LOG CMD...: runs CMD with its output in LOG, prints "wall cpu".
time_command() {
    local log=$1
    shift
    local TIMEFORMAT='%R %U %S'
    local timing
    timing=$({ time "$@" >"$log" 2>&1; } 2>&1) || {
        echo "failed: $* (see $log)" >&2
        return 1
    }
    awk '{ printf "%.2f %.2f\n", $1, $2 + $3 }' <<<"$timing"
}

# POV-Ray restricts file writes to the current folder, so it runs inside $OUT.
read -r pov_wall pov_cpu < <(cd "$OUT" && time_command povray.log \
    povray "+I$REPO/bench/showcase.pov" +Opovray.png "+W$WIDTH" "+H$HEIGHT" +WT2 -D +FN -GP)
pov_trace=$(sed -n 's/.*Trace Time:.*(\([0-9.]*\) seconds).*/\1/p' "$OUT/povray.log")
pov_version=$(povray --version 2>&1 | sed -n 's/^POV-Ray \([0-9][^ ]*\).*/\1/p' | head -n1)

csgkit_cell="n/a"
if [ ! -f "$MODEL" ]; then
    csgkit_cell="n/a (no models/showcase.scad)"
elif [ ! -x "$CSGKIT" ] || ! "$CSGKIT" render --help >/dev/null 2>&1; then
    csgkit_cell="n/a (no \`csgkit render\` in $CSGKIT)"
else
    # shellcheck disable=SC2086 # CSGKIT_ARGS is a list of flags
    if read -r cs_wall cs_cpu < <(time_command "$OUT/csgkit.log" "$CSGKIT" render "$MODEL" \
        -o "$OUT/csgkit.png" --width "$WIDTH" --height "$HEIGHT" --mode whitted \
        --light-samples 9 $CSGKIT_ARGS); then
        csgkit_cell="$cs_wall s wall, $cs_cpu s CPU"
    else
        csgkit_cell="failed (see $OUT/csgkit.log)"
    fi
fi

echo "CSG showcase, ${WIDTH}x${HEIGHT}, 9x9 area light, 1 camera ray per pixel, depth 5;" \
    "$(nproc) CPUs ($(lscpu | sed -n 's/^Model name: *//p')), $(uptime | sed 's/.*load average/load average/')"
echo
echo "| POV-Ray $pov_version +WT2: wall s | CPU s | its trace time s | csgkit render --mode whitted --light-samples 9 $CSGKIT_ARGS |"
echo "|---|---|---|---|"
echo "| $pov_wall | $pov_cpu | $pov_trace | $csgkit_cell |"
echo
echo "images and logs: $OUT"
