#!/usr/bin/env bash
# CPU time of the whole `soty-record sim --games 4 --minutes 5 --seed 7` (issue 25): user + sys
# seconds from /usr/bin/time, the median and minimum of N runs of each command, the commands'
# runs interleaved so that they share the machine's load; x_real_time = 1,200 game seconds
# per CPU second of the median. Each COMMAND is soty-record's path, with anything to put
# before it (e.g. "env FOO=1 build/bin/soty-record").
#   bash bench/record_cpu.sh [-n N] COMMAND...
# Used for docs/speed.md, "Speed" (against a build of 6e81199 in a second worktree).
set -euo pipefail
n=11
if [[ "${1:-}" == "-n" ]]; then
  n=$2
  shift 2
fi
(($# >= 1)) || { echo "usage: bash bench/record_cpu.sh [-n N] COMMAND..." >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for ((i = 0; i < n; ++i)); do
  for ((c = 1; c <= $#; ++c)); do
    rm -rf "$tmp/out"
    /usr/bin/time -f "%U %S" -o "$tmp/time" bash -c "exec ${!c} -q sim --games 4 --minutes 5 --seed 7 --out '$tmp/out'" >/dev/null
    awk '{print $1 + $2}' "$tmp/time" >>"$tmp/cpu.$c"
  done
done
for ((c = 1; c <= $#; ++c)); do
  sort -n "$tmp/cpu.$c" | awk -v cmd="${!c}" '{a[NR] = $1}
    END {m = a[int((NR + 1) / 2)];
         printf "%-60s median %.2f s  min %.2f s  x_real_time %.0f  (n=%d)\n", cmd, m, a[1], 1200 / m, NR}'
done
