#!/usr/bin/env bash
# Quick start 1: installs the dependencies, builds, and runs the main job on the built-in
# simulator (no hardware): every scenario through the full vision pipeline, with the accuracy,
# reliability and time-per-frame table. Extra arguments go to irpos-eval (e.g. --json).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
exec build/bin/irpos-eval --progress "$@"
