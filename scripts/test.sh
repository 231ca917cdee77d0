#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs every test with CTest.
# Pass -L unit (or -LE slow) to run a subset.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
dir=${SOTY_BUILD_DIR:-build}
ctest --test-dir "$dir" --output-on-failure -j "$(nproc)" "$@"
# The fuzzed readers, briefly (10 s a harness; docs/development.md, "Fuzzing").
# SOTY_SKIP_FUZZ=1 leaves them out.
if [[ -z ${SOTY_SKIP_FUZZ:-} ]]; then
  bash scripts/fuzz.sh --seconds "${SOTY_FUZZ_SECONDS:-10}"
fi
