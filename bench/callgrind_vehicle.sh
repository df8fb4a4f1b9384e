#!/bin/sh
# Instructions per evaluation of the vehicle models under callgrind (deterministic):
# bench_vehicle's count mode with N evaluations minus the same with 0, divided by N.
# Usage (from the source root, after ninja -C build): bench/callgrind_vehicle.sh [N [VEHICLES]]
# (BENCH=path: another build of bench_vehicle, e.g. of an older commit)
n=${1:-500}
vehicles=${2:-"wagon2 wagon2c coach4-soft-cone coach4-stiff-cone coach4-soft"}
bin=${BENCH:-build/bench/bench_vehicle}
count() {
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" count "$1" "$2" "$3" 2>&1 |
    sed -n 's/.*Collected : *//p'
}
printf '%-14s %12s %12s %12s %12s %12s\n' vehicle f fx all hess dyds
for v in $vehicles; do
  printf '%-14s' "$v"
  for w in f fx all hess dyds; do
    if [ "$v.$w" = wagon2.dyds ]; then printf ' %12s' -; continue; fi  # no dyds callback
    a=$(count "$v" "$w" "$n") b=$(count "$v" "$w" 0)
    printf ' %12d' $(( (a - b) / n ))
  done
  printf '\n'
done
