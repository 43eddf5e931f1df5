#!/usr/bin/env bash
# The main job: install, build, then open the debugger on the bundled sample (assets/sample: a
# synthetic room, its simulated line observations and VIO prior). With a display it opens the GUI
# window; without one it writes headless screenshots (OSMesa) to out/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh"
bin="$root/build/bin/lineloc"
sample="$root/assets/sample"
"$bin" info "$sample/room_lines.txt" "$sample/sequence"
if [[ -n "${DISPLAY:-}" ]]; then
  exec "$bin" gui
fi
mkdir -p "$root/out"
echo "no display: headless screenshots in $root/out"
"$bin" gui --frame 60 --screenshot "$root/out/gui_sample.png"
"$bin" track --dataset "$sample/sequence" --map "$sample/room_lines.txt" --out "$root/out/sample_tracked.tum"
"$bin" render --view map --map "$sample/room_lines.txt" --trajectory "$sample/sequence/groundtruth.tum" \
  --trajectory "$root/out/sample_tracked.tum" --camera "$sample/camera.yaml" --out "$root/out/sample_map.png"
"$bin" render --view top --map "$sample/room_lines.txt" --trajectory "$root/out/sample_tracked.tum" \
  --camera "$sample/camera.yaml" --out "$root/out/sample_top.png"
