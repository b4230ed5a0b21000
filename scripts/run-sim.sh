#!/usr/bin/env bash
# Quick start 1: installs the dependencies, builds, and runs the main job on the built-in
# simulator (no hardware): irpos-service on sim:figure_eight, publishing the pose on DDS
# (rt/irpos/fix, rt/irpos/pose, rt/irpos/pose_cov, rt/irpos/status) until Ctrl-C.
# Extra arguments go to irpos-service (e.g. --source sim:distractors, --vehicle v1).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
exec build/bin/irpos-service "$@"
