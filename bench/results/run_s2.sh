#!/usr/bin/env bash
# Interleaved S2 series: YADE (its volumetric Polyhedra law) and sudodem (GJK particles, linear law)
# on the same dense bed, 1 and 2 threads. Usage: bench/results/run_s2.sh PYTHON [rounds]
set -u
PY=${1:?python of a venv with the release wheel}
ROUNDS=${2:-2}
HERE=$(cd "$(dirname "$0")/../.." && pwd)
BENCH=$(cd "$HERE/../shared/bench" && pwd)
for r in $(seq "$ROUNDS"); do
  for t in 1 2; do
    echo "# $(date +%T) yade threads=$t load=$(cut -d' ' -f1 /proc/loadavg)"
    (cd "$BENCH" && MODE=time NSTEPS=20 WARMUP=5 yade -j$t -n -x yade/s2_polyhedra.py 2>/dev/null | grep RESULT)
    echo "# $(date +%T) sudodem threads=$t load=$(cut -d' ' -f1 /proc/loadavg)"
    BENCH="$BENCH" "$PY" "$HERE/bench/s2_polyhedra.py" "$t" | grep RESULT
  done
done
