#!/usr/bin/env bash
# Builds the libFuzzer harnesses (fuzz/*_fuzz.cpp) with clang-14, ASan and UBSan in
# build-fuzz/ (or $SOTY_FUZZ_BUILD_DIR) and runs each for --seconds N (default 10) from its
# committed seed corpus fuzz/corpus/<name>/ (read only; new inputs go to build-fuzz/corpus/).
# Prints executions per second, coverage (cov: edges) and features (ft:) per harness; exits 1
# if any harness crashed, leaked or timed out (the input is kept in build-fuzz/artifacts/).
# Usage: bash scripts/fuzz.sh [--seconds N] [HARNESS...]   (docs/development.md, "Fuzzing")
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=10
only=()
while (($#)); do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --seconds=*) seconds="${1#*=}"; shift ;;
    -h|--help) sed -n '2,7p' "$0"; exit 0 ;;
    *) only+=("$1"); shift ;;
  esac
done
bash scripts/install-deps.sh
dir=${SOTY_FUZZ_BUILD_DIR:-build-fuzz}
cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DSOTY_FUZZ=ON -DSOTY_SANITIZE=ON -DSOTY_WERROR=OFF \
  -DSOTY_BUILD_TESTS=OFF -DSOTY_BUILD_BENCH=OFF >/dev/null
harnesses=()
for f in fuzz/*_fuzz.cpp; do
  name=$(basename "$f" .cpp)
  if ((${#only[@]})) && [[ ! " ${only[*]} " == *" $name "* && ! " ${only[*]} " == *" ${name%_fuzz} "* ]]; then
    continue
  fi
  harnesses+=("$name")
done
cmake --build "$dir" -j "${SOTY_JOBS:-2}" --target "${harnesses[@]}"

status=0
printf '%-16s %8s %12s %8s %8s %8s  %s\n' harness seconds execs/s cov ft corpus result
for name in "${harnesses[@]}"; do
  seeds="fuzz/corpus/${name%_fuzz}"
  work="$dir/corpus/${name%_fuzz}"
  art="$dir/artifacts/${name%_fuzz}/"
  mkdir -p "$work" "$art"
  [[ -d $seeds ]] || seeds=""  # seeds are optional; a harness without them starts empty
  log="$dir/${name}.log"
  rc=0
  # HDF5 and the harness's own allocations stay far below 2 GB; a bigger one is a finding.
  ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0 \
  LSAN_OPTIONS=suppressions=$PWD/fuzz/lsan.supp:print_suppressions=0 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$dir/bin/$name" -max_total_time="$seconds" -print_final_stats=1 -timeout=10 \
      -rss_limit_mb=2048 -artifact_prefix="$art" "$work" ${seeds:+"$seeds"} >"$log" 2>&1 || rc=$?
  execs=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)
  line=$(grep -E '^#[0-9]+' "$log" | tail -1 || true)
  cov=$(grep -o 'cov: [0-9]*' <<<"$line" | grep -o '[0-9]*' || true)
  ft=$(grep -o 'ft: [0-9]*' <<<"$line" | grep -o '[0-9]*' || true)
  corpus=$(grep -o 'corp: [0-9]*' <<<"$line" | grep -o '[0-9]*' || true)
  result=ok
  if ((rc != 0)); then
    # Where did it stop? The first stack frame that is not the sanitizer's, libFuzzer's or
    # libc's. Inside libhdf5 (a known bug of Debian's 1.10.8 that soty cannot avoid, listed
    # in docs/errors.md) it is reported but does not fail the run; anywhere else, OpenCV's
    # YAML parser included (soty checks a calibration file's outline before OpenCV parses
    # it, so a stop there is a new finding), it does.
    first=$(grep -E '^ *#[0-9]+ 0x' "$log" |
            grep -vE '__sanitizer|__interceptor|__asan|__ubsan|fuzzer::|libc\.so|AlarmCallback|CrashCallback|DeathCallback|StaticCrashSignalCallback|MallocHook| in malloc | in calloc | in realloc | in operator new' |
            head -1 || true)
    if [[ $first == *libhdf5* ]]; then
      # The innermost named libhdf5 function (the first frames may have no symbol).
      func=$(grep -E '^ *#[0-9]+ 0x' "$log" | grep libhdf5 | grep -oE 'in H5[A-Za-z0-9_]+' |
             head -1 || true)
      result="stopped inside libhdf5 (${func#in }; known, docs/errors.md; input in $art)"
    else
      result="FAILED (exit $rc; see $log and $art)"
      status=1
    fi
  fi
  printf '%-16s %8s %12s %8s %8s %8s  %s\n' "$name" "$seconds" "${execs:--}" "${cov:--}" \
    "${ft:--}" "${corpus:--}" "$result"
done
exit $status
