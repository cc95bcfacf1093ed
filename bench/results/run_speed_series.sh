#!/usr/bin/env bash
# One interleaved series of the speed issue's scenes on this machine, with the yardsticks run in
# the same session: YADE S1 (also the machine-speed calibration of the SudoDEM P1 figures, which
# were measured on a day YADE S1 took 1.16 µs/particle-step), LIGGGHTS S1, sudodem S1 (Rust
# example), P1 both families, S2 against YADE. 1 and 2 threads.
# Usage: bench/results/run_speed_series.sh PYTHON S1_BINARY > bench/results/speed_series_<date>.txt
# (PYTHON: a venv with the release wheel; S1_BINARY: a copy of target/release/examples/s1_bench.)
set -u
PY=${1:?python of a venv with the release wheel}
S1=${2:?s1_bench binary}
HERE=$(cd "$(dirname "$0")/../.." && pwd)
BENCH=$(cd "$HERE/../shared/bench" && pwd)
LIG=$(mktemp -d)
cp -r "$BENCH/liggghts" "$LIG/" && mkdir -p "$LIG/data" && gunzip -c "$BENCH/data/s3_settled.restart.gz" > "$LIG/data/s3_settled.restart"
note() { echo "# $(date -u +%T) $1 load=$(cut -d' ' -f1 /proc/loadavg)"; }
for t in 1 2; do
  note "yade S1 threads=$t"
  (cd "$BENCH" && MODE=time NSTEPS=2000 WARMUP=200 yade -j$t -n -x yade/s1_spheres.py 2>/dev/null | grep RESULT)
  note "sudodem-rs S1 threads=$t"
  "$S1" NSTEPS=2000 THREADS=$t | grep RESULT
  if [ "$t" = 1 ] && command -v liggghts > /dev/null; then
    note "liggghts S1 threads=1"
    (cd "$LIG/liggghts" && liggghts -in s3_time.in -var nsteps 2000 -log none | grep "Loop time" | tail -1)
  fi
done
for eps in "1 1" "0.4 1.5"; do
  for t in 1 2; do
    note "yade S1 threads=1 (calibration)"
    (cd "$BENCH" && MODE=time NSTEPS=1000 WARMUP=200 yade -j1 -n -x yade/s1_spheres.py 2>/dev/null | grep RESULT)
    note "sudodem P1 eps=$eps threads=$t"
    SETTLE=50000 STEPS=5000 "$PY" "$HERE/bench/p1_psuper.py" $eps $t 2>&1 | grep RESULT
  done
done
for t in 1 2; do
  note "yade S2 threads=$t"
  (cd "$BENCH" && MODE=time NSTEPS=20 WARMUP=5 yade -j$t -n -x yade/s2_polyhedra.py 2>/dev/null | grep RESULT)
  note "sudodem S2 threads=$t"
  BENCH="$BENCH" "$PY" "$HERE/bench/s2_polyhedra.py" "$t" | grep RESULT
done
rm -rf "$LIG"
