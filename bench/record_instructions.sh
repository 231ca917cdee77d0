#!/usr/bin/env bash
# Instructions executed by `soty-record sim --games 4 --minutes 5 --seed 7` (issue 25), counted
# by valgrind's callgrind: unlike CPU seconds they do not move with the machine's load, so two
# builds compare on a busy machine. Under callgrind a game takes seconds of wall time, which
# would make the game log's writer flush (every 0.5 s of wall time) and rewrite the log at
# Close, work a normal run does not do; so the run sees a monotonic clock slowed 1,000 times
# (an LD_PRELOAD shim built here from six lines of C) and never flushes. Each COMMAND is
# soty-record's path.
#   bash bench/record_instructions.sh COMMAND...
# Used for docs/speed.md, "Speed" (against a build of 6e81199 in a second worktree).
set -euo pipefail
(($# >= 1)) || { echo "usage: bash bench/record_instructions.sh COMMAND..." >&2; exit 2; }
command -v valgrind >/dev/null || { echo "record_instructions.sh: needs valgrind" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat >"$tmp/slowclock.c" <<'C'
#define _GNU_SOURCE
#include <dlfcn.h>
#include <time.h>
int clock_gettime(clockid_t c, struct timespec* ts) {
  static int (*real)(clockid_t, struct timespec*);
  if (!real) real = (int (*)(clockid_t, struct timespec*))dlsym(RTLD_NEXT, "clock_gettime");
  const int r = real(c, ts);
  if (r == 0 && (c == CLOCK_MONOTONIC || c == CLOCK_MONOTONIC_RAW)) {
    const long double t = (ts->tv_sec + ts->tv_nsec * 1e-9L) / 1000.0L;
    ts->tv_sec = (time_t)t;
    ts->tv_nsec = (long)((t - (long double)ts->tv_sec) * 1e9L);
  }
  return r;
}
C
gcc -O2 -shared -fPIC "$tmp/slowclock.c" -o "$tmp/slowclock.so" -ldl
for cmd in "$@"; do
  rm -rf "$tmp/out"
  LD_PRELOAD="$tmp/slowclock.so" valgrind --tool=callgrind --callgrind-out-file="$tmp/cg" \
    "$cmd" -q sim --games 4 --minutes 5 --seed 7 --out "$tmp/out" 2>"$tmp/err" >/dev/null
  ir=$(sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$tmp/err")
  printf '%-60s %s instructions\n' "$cmd" "$ir"
done
