#!/usr/bin/env bash
# Regenerates the GUI screenshots of docs/gui.md on the real EuRoC V1_01 micro frames:
#   LINELOC_DATA=/path/to/data bash docs/gui/make_screenshots.sh   (from the repository root)
# Detects the 2D lines (FLD), runs docs/gui/screenshots.txt headless, then crops and converts
# the PNGs to JPEG (ImageMagick) into docs/images/gui_*.jpg; the labelling screenshot comes from
# the scripted labelling test (docs/images/labelling.png).
set -euo pipefail
data="${LINELOC_DATA:?set LINELOC_DATA to the data folder (data/README.md)}"
bin="${LINELOC_BIN:-build/bin/lineloc}"
shots=/tmp/lineloc_shots
mkdir -p "$shots" docs/images
"$bin" detect --dataset "$data/euroc_v101_micro" --out "$shots/lines" > /dev/null
"$bin" gui --dataset "$data/euroc_v101_micro" --map "$data/euroc/V1_room/line_3d.txt" \
  --lines "$shots/lines" --backend osmesa --script docs/gui/screenshots.txt > /dev/null
# The image window at 1400x900 is 1016x443 at (384, 0).
for name in layer_gt_projection layer_prediction layer_state_culled layer_matches layer_weights \
  layer_lines2d layer_opacity scrubber scrubber_3; do
  convert "$shots/$name.png" -crop 1016x443+384+0 +repage -quality 85 "docs/images/gui_$name.jpg"
done
for name in overview colors_height colors_never_matched timeline what_if; do
  convert "$shots/$name.png" -resize 1000x -quality 85 "docs/images/gui_$name.jpg"
done
# Labelling (docs/gui.md, Labelling): the scripted session of the real-data test, 1400x1440.
LINELOC_DATA="$data" LINELOC_LABELLING_SCREENSHOT=docs/images/labelling.png \
  "${LINELOC_TESTS:-build/tests/lineloc_app_tests}" \
  --gtest_filter=GuiLabellingReal.SixPointPairsFromSeventyDegreesOff > /dev/null
ls -l docs/images/gui_*.jpg docs/images/labelling.png
