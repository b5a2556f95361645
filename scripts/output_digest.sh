#!/usr/bin/env bash
# Runs a fixed set of loom commands on fixed seeds and prints one digest per output file,
# so that a refactor that must not change behaviour can be checked: run it with the loom
# of the old commit and of the new one, and diff the two listings.
#
#   scripts/output_digest.sh [--quick] LOOM OUTDIR > digests.txt
#
#   LOOM     the loom binary to run (e.g. build/loom, or a copy kept from the old commit)
#   OUTDIR   scratch directory for the outputs (emptied first)
#   --quick  leave out `loom predict` on the default capture (minutes of inversion)
#
# The commands: `loom render` of the example scenes in scenes/ (small spp and size),
# `loom weave` of a built-in pattern and of scenes/twill_2_2.wif, `loom sim2d` and
# `loom sim3d` (few rays), `loom fit` of the sim2d result, `loom invert` (few iterations),
# `loom predict --synthesize` and `loom predict` on the default capture. JSON outputs are
# digested with the keys that hold wall-clock times removed ("seconds", "*_seconds",
# "time*") and OUTDIR written as "OUT"; images and other files as they are. Exit 1 if a
# command fails.
set -euo pipefail

quick=0
if [[ "${1:-}" == --quick ]]; then quick=1; shift; fi
[[ $# -eq 2 ]] || { sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//' >&2; exit 2; }
loom="$(realpath "$1")"
out="$(realpath -m "$2")"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
rm -rf "$out"
mkdir -p "$out"
cd "$root"

run() {
    echo "output_digest: $*" >&2
    "$loom" "$@" >"$out/last.log" 2>&1 || { cat "$out/last.log" >&2; exit 1; }
}

# Example scenes (the .xml files in scenes/ that are whole scenes).
for scene in scenes/fabric_cylinder.xml scenes/hairball.xml scenes/yarn_patch.xml \
    scenes/yarn_plane/brute_force.xml scenes/yarn_plane/two_scale.xml; do
    name="$(echo "${scene#scenes/}" | tr / _)"
    run render "$scene" --spp 4 --seed 3 -D res=48 --out "$out/render_${name%.xml}.exr" \
        --no-preview
done

# Weaving.
run weave --pattern twill:2/1 --iterations 200 --out "$out/weave_twill.json" \
    --curves "$out/weave_twill.txt"
run weave --pattern scenes/twill_2_2.wif --iterations 200 --out "$out/weave_wif.json"

# Thread simulations and fits.
run sim2d --fibers random --configs 3 --rays 4000 --fiber-radius 1,2 --sigma-a 0,0.05 \
    --theta-i 0,30 --bins 72 --seed 5 --out "$out/sim2d.json"
run sim3d --fibers random --configs 2 --rays 3000 --bins 36 --theta-bins 18 --seed 6 \
    --out "$out/sim3d.json"
run fit --target "$out/sim2d.json" --iterations 60 --restarts 1 --heights 64 --seed 2 \
    --out "$out/fit_thread.json"
run fit --target "$out/sim2d.json" --model zhu-improved --joint --iterations 40 \
    --restarts 1 --heights 64 --out "$out/fit_zhu.json"

# Inversion and prediction.
run predict --synthesize "$out/synth" --photo-size 32
run invert scenes/capture/capture.json --iterations 3 --refinements 2 --seed 1 \
    --out "$out/invert.json"
if ((!quick)); then
    run predict --out "$out/predict" --spp 4 --res 48
fi
rm -f "$out/last.log"

# Digests, sorted by path.
cd "$out"
find . -type f | LC_ALL=C sort | while read -r f; do
    if [[ "$f" == *.json ]]; then
        digest=$(python3 - "$f" "$out" <<'EOF'
import hashlib, json, re, sys
def strip(v):
    if isinstance(v, dict):
        return {k: strip(x) for k, x in v.items()
                if not re.fullmatch(r"(.*_)?seconds|time.*", k)}
    if isinstance(v, list):
        return [strip(x) for x in v]
    if isinstance(v, str):
        return v.replace(sys.argv[2], "OUT")
    return v
with open(sys.argv[1]) as f:
    text = json.dumps(strip(json.load(f)), sort_keys=True)
print(hashlib.sha256(text.encode()).hexdigest())
EOF
)
    else
        digest=$(sha256sum "$f" | cut -d' ' -f1)
    fi
    echo "$digest  ${f#./}"
done
