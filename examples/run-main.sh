#!/usr/bin/env bash
# The main job until `hullopt study run` exists: generate the V and U tanker parents, report their
# hydrostatics, draw their body plans, and export meshes — the geometry pipeline end to end.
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
done
echo "main job done: results in $out"
