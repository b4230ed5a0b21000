#!/bin/sh
# Regenerates tests/data/golden/: a few simulator frames (replay folder + expected.csv with the
# ground-truth LED pixels) for the pipeline's golden tests. Usage:
#   scripts/make-golden.sh [BUILD_DIR]      (default: build; needs the irpos-sim target built)
set -eu

repo=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-"$repo/build"}
sim="$build/bin/irpos-sim"
out="$repo/tests/data/golden"
seed=1

if [ ! -x "$sim" ]; then
  echo "make-golden.sh: $sim not found; build the irpos-sim target first" >&2
  exit 2
fi

mkdir -p "$out"
rm -f "$out"/frame_*.png "$out/frames.csv" "$out/expected.csv" "$out/calibration.yaml"

# scenario first_frame: distance_sweep groups are 150 frames per distance (1, 2, 4, 6, 8, 10, 12,
# 15 m), so 160 = 2 m, 460 = 6 m, 760 = 10 m, 1060 = 15 m; roll 30 = about 65 deg of roll;
# distractors 130 = 4 m with window, lamps and floor reflections.
while read -r scenario frame; do
  "$sim" --scenario "$scenario" --first "$frame" --frames 1 --seed "$seed" --out "$out" \
    --append --expected >/dev/null
done <<LIST
distance_sweep 160
distance_sweep 460
distance_sweep 760
distance_sweep 1060
roll 30
distractors 130
LIST

echo "make-golden.sh: wrote $(ls "$out"/frame_*.png | wc -l) frames to $out ($(du -sh "$out" | cut -f1))"
