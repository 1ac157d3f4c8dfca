#!/usr/bin/env bash
# Installs dependencies, builds, and runs the paper's experiment with the embedded
# default configuration (configs/paper.toml): S1/S2/S3 x 5 seeds x 25 h, then the report.
# Results go to ./results (or the folder given as first argument).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh noisevsl   # only what the experiment runs; the tests reuse it
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
out=${1:-results}
./build/src/noisevsl experiment --out "$out"
