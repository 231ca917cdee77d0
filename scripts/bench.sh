#!/usr/bin/env bash
# Builds the benchmarks (bench/*_bench.cpp, Google Benchmark) and runs them, one after the
# other, each pinned to one core when taskset exists. Extra arguments go to every benchmark
# (e.g. --benchmark_filter=Game --benchmark_repetitions=5). Results are read as CPU time:
# docs/simulator.md (sim_bench, gamelog_bench), docs/nn.md (nn_bench, fann_bench).
#
#   scripts/bench.sh [BENCHMARK_ARGS...]          # all of them
#   SOTY_BENCH=sim_bench scripts/bench.sh         # only the named ones (space separated)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh -DSOTY_BUILD_BENCH=ON
dir=${SOTY_BUILD_DIR:-build}
names=${SOTY_BENCH:-$(cd bench && ls *_bench.cpp | sed 's/\.cpp$//')}
pin=()
if command -v taskset >/dev/null; then pin=(taskset -c "$(( $(nproc) - 1 ))"); fi
for b in $names; do
  [[ -x "$dir/bin/$b" ]] || { echo "bench.sh: $dir/bin/$b not built" >&2; exit 2; }
  echo "== $b"
  "${pin[@]}" "$dir/bin/$b" "$@"
done
