#!/bin/sh
# bench_sweep: wall time of the full sweep of the seed's 24 cases with 2 worker processes
# (docs/study.md quotes its output).  Run from the source root:
#     bench/bench_sweep.sh [BUILD_DIR] [OUT] [JOBS]
# (defaults build, out/bench-sweep, 2).  Prints the sweep's progress, the wall time, the
# sum of the per-case wall times (timings.csv: each case's solve and simulations) and
# their ratio, the parallel speed-up actually obtained.  The machine's load is printed
# first: other processes on the cores slow every case down.
set -u
build=${1:-build}
out=${2:-out/bench-sweep}
jobs=${3:-2}
exe="$build/src/cli/railopt"
[ -x "$exe" ] || { echo "bench_sweep: $exe not found (build first, or give BUILD_DIR)" >&2; exit 2; }
echo "bench_sweep: $(nproc) processors, load average $(cut -d' ' -f1-3 /proc/loadavg), -j $jobs"
t0=$(date +%s.%N)
"$exe" sweep problems/zboinski2021 -j "$jobs" -o "$out"
rc=$?
t1=$(date +%s.%N)
awk -F, -v t0="$t0" -v t1="$t1" -v rc="$rc" '
  NR > 1 { sum += $5; n++; if ($5 > max) { max = $5; worst = $2 } }
  END {
    wall = t1 - t0
    printf "wall %.1f s for %d cases (exit status %d); per-case sum %.1f s, longest %.1f s (%s)\n",
           wall, n, rc, sum, max, worst
    printf "speed-up (per-case sum / wall) %.2f\n", sum / wall
  }' "$out/timings.csv"
exit $rc
