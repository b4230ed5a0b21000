#!/bin/sh
# Regenerates tests/data/golden-hard/: simulator frames of the mechanisms of issue #11 (close LED
# pairs, window panes, stray LEDs with all three LEDs visible and with one hidden), with the
# camera ground truth (frames.csv: pose, fix_expected) and expected.csv (LED pixels). Usage:
#   scripts/make-golden-hard.sh [BUILD_DIR]   (default: build; needs the irpos-sim target built)
set -eu

repo=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-"$repo/build"}
sim="$build/bin/irpos-sim"
out="$repo/tests/data/golden-hard"
seed=1

if [ ! -x "$sim" ]; then
  echo "make-golden-hard.sh: $sim not found; build the irpos-sim target first" >&2
  exit 2
fi

mkdir -p "$out"
rm -f "$out"/frame_*.png "$out/frames.csv" "$out/expected.csv" "$out/calibration.yaml"

# scenario frame (seed 1): see tests/data/golden-hard/README.md for what each one shows.
while read -r scenario frame; do
  "$sim" --scenario "$scenario" --first "$frame" --frames 1 --seed "$seed" --out "$out" \
    --append --expected >/dev/null
done <<LIST
distance_sweep 764
distance_sweep 1063
distance_sweep 601
window_panes 380
window_panes 490
window_panes 23
stray_leds 250
stray_leds 370
stray_leds_hidden 250
stray_leds_hidden 11
LIST

echo "make-golden-hard.sh: wrote $(ls "$out"/frame_*.png | wc -l) frames to $out ($(du -sh "$out" | cut -f1))"
