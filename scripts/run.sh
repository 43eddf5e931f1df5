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
