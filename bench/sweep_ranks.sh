#!/usr/bin/env bash
# 64-point sweep on 1 and 2 MPI ranks, side by side in one run (docs/sweep.md, "Performance").
#   bench/sweep_ranks.sh [build/dev/bin/phm] [repetitions]
# Prints the wall time of each run (mpirun included) and phm's own time (from design read to
# results written), the speed-up, and the overhead per point: wall time × ranks
# minus the points' own run time (times.csv), over the number of points.
set -euo pipefail
phm=${1:-build/dev/bin/phm}
reps=${2:-1}
work=$(mktemp -d /tmp/phm_sweep_ranks.XXXXXX)
trap 'rm -rf "$work"' EXIT
cat > "$work/design.json" <<'JSON'
{"format": "phm.sweep",
 "description": "64 points of the reference scenario (20 s modes) without the LSTM: noise x stiffness.",
 "base": {"lstm": {"enabled": false}},
 "grid": {"scenario.alpha_noise": [1, 1.5, 2, 2.5, 3, 4, 5, 6], "drivetrain.stiffness": [25, 30, 35, 40, 50, 60, 70, 100]}}
JSON
mpi=(mpirun --allow-run-as-root --oversubscribe --bind-to none)
for rep in $(seq "$reps"); do
  for np in 1 2; do
    out="$work/np$np.$rep"
    start=$(date +%s.%N)
    "${mpi[@]}" -np "$np" "$phm" sweep --config "$work/design.json" --out "$out" --threads 1 2> "$work/log"
    grep -o 'failed) in [0-9.]* s' "$work/log" | sed 's/failed) in/  inside phm (after MPI_Init, before exit):/'
    end=$(date +%s.%N)
    python3 - "$np" "$start" "$end" "$out/times.csv" <<'PY'
import csv, sys
np_, start, end, times = int(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
rows = list(csv.DictReader(open(times)))
work = sum(float(r["seconds"]) for r in rows)
wall = end - start
per_rank = {}
for r in rows: per_rank[r["rank"]] = per_rank.get(r["rank"], 0) + 1
print(f"np={np_} wall={wall:.2f} s points={len(rows)} sum(point)={work:.2f} s mean(point)={work/len(rows):.3f} s "
      f"overhead/point={(wall*np_-work)/len(rows)*1e3:.1f} ms ({(wall*np_-work)/work*100:.1f} %) points per rank={per_rank}")
open(times.rsplit("/", 2)[0] + f"/wall.{np_}", "a").write(f"{wall}\n")
PY
  done
  cmp "$work/np1.$rep/results.csv" "$work/np2.$rep/results.csv" && echo "results.csv identical on 1 and 2 ranks"
  python3 -c "a=float(open('$work/wall.1').read().split()[-1]); b=float(open('$work/wall.2').read().split()[-1]); print(f'speed-up 2 ranks / 1 rank: {a/b:.2f}x')"
done
