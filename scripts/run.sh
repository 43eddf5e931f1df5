#!/usr/bin/env bash
# The main job: install, build, then run lineloc on the bundled sample (assets/sample).
# With a display it opens the GUI; without one it writes headless screenshots to out/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh"
bin="$root/build/bin/lineloc"
sample="$root/assets/sample"
"$bin" --help
"$bin" info "$sample/room_lines.txt" "$sample/trajectory.tum" "$sample/camera.yaml"
# Headless screenshots of the sample (OSMesa; no display needed): the map from an orbit and from
# above, with the trajectory and camera frustums.
if [ -z "${DISPLAY:-}" ]; then
  mkdir -p "$root/out"
  "$bin" render --view map --map "$sample/room_lines.txt" --trajectory "$sample/trajectory.tum" \
    --camera "$sample/camera.yaml" --out "$root/out/sample_map.png"
  "$bin" render --view top --map "$sample/room_lines.txt" --trajectory "$sample/trajectory.tum" \
    --camera "$sample/camera.yaml" --out "$root/out/sample_top.png"
fi
