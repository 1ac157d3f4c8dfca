#!/usr/bin/env bash
# Configures and builds noisevsl in build/ (Release, warnings as errors).
#   bash scripts/build.sh [TARGET...]      (no target: everything; e.g. `noisevsl` alone)
# Both README commands use this one configuration, so the test command reuses every object
# the experiment command built (issue #12: a newcomer no longer builds everything twice).
# Extra CMake options: NOISEVSL_CMAKE_ARGS="-DNOISEVSL_BUILD_BENCH=OFF ...".
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck disable=SC2086  # word splitting of the extra options is intended
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DNOISEVSL_WERROR=ON ${NOISEVSL_CMAKE_ARGS:-} >/dev/null
if [ $# -eq 0 ]; then
  cmake --build build --parallel "$(nproc)"
else
  cmake --build build --parallel "$(nproc)" --target "$@"
fi
