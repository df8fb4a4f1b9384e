#!/bin/sh
# bench_pareto: a Pareto front of 10 points against one cold solve, in one run (issue 12's
# target: the front <= 3 x the cold solve; docs/collocation.md section 17 quotes its
# output).  Run from the source root:
#     bench/bench_pareto.sh [BUILD_DIR] [OUT] [PROBLEM] [RANGE] [OPTION]
# (defaults build, out/bench-pareto, problems/zboinski2021/case02.ini,
# vehicle.speed=22:26.5:0.5; OPTION an option of the front's command, e.g. --predictor,
# section 17.4).  Measures CPU time (user + system, /usr/bin/time), which the
# load of other processes distorts less than wall time, of `railopt solve` (cold, at the
# range's first value: the front's first point) and of `railopt pareto --param RANGE`;
# prints both, their ratio, and each point's iterations (point 1 is cold).
set -u
build=${1:-build}
out=${2:-out/bench-pareto}
problem=${3:-problems/zboinski2021/case02.ini}
range=${4:-vehicle.speed=22:26.5:0.5}
option=${5:-}
exe="$build/src/cli/railopt"
[ -x "$exe" ] || { echo "bench_pareto: $exe not found (build first, or give BUILD_DIR)" >&2; exit 2; }
[ -x /usr/bin/time ] || { echo "bench_pareto: /usr/bin/time not found (apt-get install time)" >&2; exit 2; }
echo "bench_pareto: $(nproc) processors, load average $(cut -d' ' -f1-3 /proc/loadavg)"
mkdir -p "$out" || exit 3
# the cold solve at the first value: a one-point front, cold, so that it is the same solve
first=$(echo "$range" | sed 's/^\([^=]*\)=\([^:]*\):.*$/\1=\2:\2:1/')
/usr/bin/time -f "%U %S" -o "$out/cold.time" "$exe" pareto "$problem" --param "$first" --cold \
  --no-plot --quiet -o "$out/cold" > "$out/cold.txt" 2>&1 || { cat "$out/cold.txt" >&2; exit 1; }
/usr/bin/time -f "%U %S" -o "$out/front.time" "$exe" pareto "$problem" --param "$range" $option \
  --no-plot --quiet -o "$out/front" > "$out/front.txt" 2>&1 || { cat "$out/front.txt" >&2; exit 1; }
cold=$(awk '{ print $1 + $2 }' "$out/cold.time")
front=$(awk '{ print $1 + $2 }' "$out/front.time")
awk -F, 'NR > 1 { printf "  point %2d  %s = %-8s %-10s warm %s  %3d iterations  objective %.10g  CVODES %.10g\n",
                          $1, name, $2, $3, $5, $6, $7, $8 }
         NR == 1 { name = $2 }' "$out/front/pareto.csv"
n=$(awk 'END { print NR - 1 }' "$out/front/pareto.csv")
awk -v c="$cold" -v f="$front" -v n="$n" 'BEGIN {
  printf "cold solve %.2f s CPU; front of %d points %.2f s CPU; ratio %.2f (target <= 3)\n", c, n, f, f / c }'
[ -z "$option" ] || echo "front with $option"
