#!/usr/bin/env bash
# Installs dependencies, builds with warnings as errors, runs every test (fast + sumo) but
# the scale-out tests of label `cluster` (they install Slurm and start daemons; run them with
# `ctest --test-dir build -L cluster`, as root).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
ctest --test-dir build --output-on-failure --parallel "$(nproc)" -LE cluster "$@"
