#!/usr/bin/env bash
# The habits CI enforces (issue #12): clang-format (.clang-format, no change allowed) on
# every C++ file of the repository, and clang-tidy (.clang-tidy, every warning an error)
# on every source of the libraries and the CLI, with build/compile_commands.json.
#   bash scripts/lint.sh            both (builds nothing; run scripts/build.sh first)
#   bash scripts/lint.sh format     clang-format only      bash scripts/lint.sh fix: reformat
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files '*.cc' '*.h')
case "${1:-all}" in
  fix)
    clang-format -i "${files[@]}"
    exit 0
    ;;
  format | all)
    clang-format --dry-run -Werror "${files[@]}"
    echo "lint: clang-format clean (${#files[@]} files)"
    ;;
esac
if [ "${1:-all}" = all ]; then
  [ -f build/compile_commands.json ] || { echo "lint: run scripts/build.sh first" >&2; exit 2; }
  # run-clang-tidy exits non-zero when any file has a finding (WarningsAsErrors: '*').
  # Without a database clang-tidy "runs without flags" and every include fails: -p absolute.
  run-clang-tidy -quiet -p "$(pwd)/build" -j "$(nproc)" "$(pwd)/src/" >build/clang-tidy.log 2>&1 || {
    sed 's/\x1b\[[0-9;]*m//g' build/clang-tidy.log | grep -E "error:|warning:" | sort -u | head -50
    echo "lint: clang-tidy found problems (full log: build/clang-tidy.log)" >&2
    exit 1
  }
  echo "lint: clang-tidy clean"
fi
