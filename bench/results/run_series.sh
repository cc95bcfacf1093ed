#!/bin/bash
# Interleaved timing series used for bench/README.md (S1, 200 warm-up + 3000 timed steps per run).
#   OUT=/tmp/series BINS="/tmp/s1_bench_0916d6f" REPS=3 bench/results/run_series.sh
# For each repetition it runs: yade -j1, every sudodem binary of BINS on 1 thread, yade -j2, every
# binary on 2 threads. Before each run it waits until the machine is >= 95 % idle (two 3-s samples);
# after it, it computes the CPU used by *other* processes during the run (busy ticks of /proc/stat
# minus the run's own user+sys) and retries the run (up to MAXTRY) when that exceeds FOREIGN_MAX %
# of one CPU. Copy the sudodem binaries out of target/ first: another build can replace them mid-series.
OUT=${OUT:-/tmp/series}; REPS=${REPS:-3}; MAXTRY=${MAXTRY:-3}; FOREIGN_MAX=${FOREIGN_MAX:-3}
BENCH=${BENCH:-/work/shared/bench}; BINS=${BINS:?set BINS to one or more s1_bench binaries}
mkdir -p "$OUT"
busy_ticks() { read -r _ a b c d e f g h _ < /proc/stat; echo $((a+b+c+f+g+h)); }
idle_pct() {
  read -r _ a b c d e f g h _ < /proc/stat; t1=$((a+b+c+d+e+f+g+h)); i1=$((d+e)); sleep 3
  read -r _ a b c d e f g h _ < /proc/stat; t2=$((a+b+c+d+e+f+g+h)); i2=$((d+e))
  echo $(( 100*(i2-i1)/(t2-t1) ))
}
wait_quiet() { local n=0; while [ $n -lt 2 ]; do if [ "$(idle_pct)" -ge 95 ]; then n=$((n+1)); else n=0; fi; done; }
runone() { # kind threads [binary]
  if [ "$1" = yade ]; then
    (cd "$BENCH" && MODE=time NSTEPS=3000 WARMUP=200 yade -j$2 -n -x yade/s1_spheres.py 2>&1 | grep RESULT)
  else
    "$3" NSTEPS=3000 WARMUP=200 THREADS=$2 | grep RESULT
  fi
}
timed() { # name kind threads [binary]
  local name=$1; shift
  for try in $(seq "$MAXTRY"); do
    wait_quiet
    b0=$(busy_ticks); w0=$(date +%s.%N)
    res=$( ( runone "$@"; times ) 2>&1 )
    b1=$(busy_ticks); w1=$(date +%s.%N)
    line=$(echo "$res" | grep RESULT)
    own=$(echo "$res" | grep -v RESULT | tail -1 | awk '{s=0; for(i=1;i<=2;i++){split($i,a,"m"); sub("s","",a[2]); s+=a[1]*60+a[2]} print s}')
    fpct=$(awk -v b0="$b0" -v b1="$b1" -v own="$own" -v w0="$w0" -v w1="$w1" 'BEGIN{printf "%.1f", 100*((b1-b0)/100-own)/(w1-w0)}')
    echo "$name try=$try foreign_cpu_pct=$fpct $(date -Is)" >> "$OUT/log.txt"
    echo "$line FOREIGN $fpct" >> "$OUT/all_$name.txt"
    if awk -v p="$fpct" -v m="$FOREIGN_MAX" 'BEGIN{exit !(p<=m)}'; then echo "$line" >> "$OUT/ok_$name.txt"; return; fi
  done
}
for rep in $(seq "$REPS"); do
  for t in 1 2; do
    timed "yade$t" yade $t
    for b in $BINS; do timed "$(basename "$b")_$t" sudodem $t "$b"; done
  done
done
echo FINISHED >> "$OUT/log.txt"
