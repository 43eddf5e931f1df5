#!/usr/bin/env bash
# The main job: install, build, then open the debugger on the bundled sample: a rendered room
# sequence (camera images, VIO prior, its true edges as the map) generated on first use from
# assets/sample/synth.yaml into ~/.cache/lineloc and reused; lines are detected live (FLD). With a
# display it opens the GUI window; without one it writes headless screenshots (OSMesa) to out/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh"
bin="$root/build/bin/lineloc"
sample="$("$bin" synth --sample)"
"$bin" info "$sample/true_lines.txt" "$sample"
if [[ -n "${DISPLAY:-}" ]]; then
  exec "$bin" gui
fi
mkdir -p "$root/out"
echo "no display: headless screenshots in $root/out"
"$bin" gui --frame 60 --screenshot "$root/out/gui_sample.png"
"$bin" track --dataset "$sample" --map "$sample/true_lines.txt" --detector fld --out "$root/out/sample_tracked.tum"
camera="$sample/mav0/cam0/sensor.yaml"
"$bin" render --view image --dataset "$sample" --frame 60 --map "$sample/true_lines.txt" --pose-from gt \
  --out "$root/out/sample_frame60.png"
"$bin" render --view map --map "$sample/true_lines.txt" --trajectory "$sample/groundtruth.tum" \
  --trajectory "$root/out/sample_tracked.tum" --camera "$camera" --out "$root/out/sample_map.png"
"$bin" render --view top --map "$sample/true_lines.txt" --trajectory "$root/out/sample_tracked.tum" \
  --camera "$camera" --out "$root/out/sample_top.png"
