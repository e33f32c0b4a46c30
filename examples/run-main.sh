#!/usr/bin/env bash
# The main job until `hullopt study run` exists: generate the V and U tanker parents, report their
# hydrostatics, draw their body plans, export meshes, and run the 10/10 zigzag of each from its
# geometry (the second objective of the paper's study) — the pipeline as far as it exists.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
hullopt="$root/build/bin/hullopt"
out="$root/out/main"
mkdir -p "$out"
for stern in V U; do
  "$hullopt" hull generate --stern "$stern" -o "$out/tanker_$stern.igs"
  "$hullopt" hull info "$out/tanker_$stern.igs" --json > "$out/tanker_$stern.json"
  "$hullopt" hull info "$out/tanker_$stern.igs"
  "$hullopt" hull plot "$out/tanker_$stern.igs" -o "$out/tanker_${stern}_bodyplan.svg"
  "$hullopt" hull export "$out/tanker_$stern.igs" -o "$out/tanker_$stern.stl"
  "$hullopt" zigzag --hull "$out/tanker_$stern.igs" --test 10/10 --json -o "$out/zigzag_$stern" \
    > "$out/zigzag_$stern.json"
  echo "10/10 zigzag of the $stern parent: $(grep -E '"(first|second)_overshoot_deg"' "$out/zigzag_$stern.json" | tr -d ' \n')"
done
"$hullopt" hull compare "$out/tanker_V.igs" "$out/tanker_U.igs" -o "$out/compare_V_U.svg"
echo "main job done: results in $out"
