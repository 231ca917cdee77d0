#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs every test with CTest.
# Pass -L unit (or -LE slow) to run a subset.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
dir=${SOTY_BUILD_DIR:-build}
ctest --test-dir "$dir" --output-on-failure -j "$(nproc)" "$@"
