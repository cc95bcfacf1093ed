#!/usr/bin/env bash
# P1 series: both shape families at 1 and 2 threads with the release (fat LTO) wheel.
# Usage: bench/results/run_p1.sh PYTHON > bench/results/p1_series.txt
PY=${1:-python3}
for eps in "1 1" "0.4 1.5"; do
  for t in 1 2; do
    echo "# $(date -u +%H:%M:%S) eps=$eps threads=$t load=$(cut -d' ' -f1 /proc/loadavg)"
    SETTLE=50000 STEPS=5000 $PY bench/p1_psuper.py $eps $t 2>&1 | grep RESULT
  done
done
