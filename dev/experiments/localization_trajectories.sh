#!/bin/bash
# Global localization over many trajectories (issue 5, "half the distance of laser only").
# README "Semantic localization" reports 10 filter seeds on ONE simulated run per world: they share the start pose,
# so the distance to convergence mostly measures where that one run meets its first informative place (corridor seed
# 3: its first doorway label after 0.95 m). Here each untuned world gets runs of simulate_run seeds FIRST..LAST (own start
# pose and route), one filter seed each, and three filters per run: semantic + laser with semantic resetting, laser
# only without recovery, laser only with uniform recovery (augmented MCL, amcl's). Settings are the README's
# (tuned on corridor seed 1 and loop seed 2 only). Prints per world the success, the median distance to convergence
# over all runs (a failed run counts as infinite), the ratio and the runs in which semantic + laser needed at most
# half of laser's distance.
# usage: localization_trajectories.sh [FIRST [LAST]]   (default 101 110; about 9 min on one core)
set -euo pipefail
FIRST=${1:-101}
LAST=${2:-110}
root=$(cd "$(dirname "$0")/../.." && pwd)
BIN=${BIN:-$root/.ws/devel/lib/semantic_places}
OUT=${OUT:-/tmp/semantic_places_trajectories}
if [ ! -x "$BIN/localization_experiment" ]; then
  echo "localization_trajectories.sh: no $BIN/localization_experiment (run make build first, or set BIN)" >&2
  exit 2
fi
mkdir -p "$OUT"
cfg="$root/config/ambiguous_worlds.yaml"
common="--runs 1 --particles 10000 --laser-sigma 0.5 --laser-max-corr 1.0 --laser-decimation 20 --alpha 0.5
  --laser-alpha 0.2 --estimate cluster"
rates="--recovery-alpha-slow 0.05 --recovery-alpha-fast 0.5 --recovery-max-fraction 0.1"
worlds="corridor_3:ambiguous_corridor:3 loop_3:ambiguous_loop:3 loop_4:ambiguous_loop:4"
for spec in $worlds; do
  IFS=: read -r w style seed <<< "$spec"
  [ -f "$OUT/$w/map.yaml" ] || "$BIN/generate_world" --config "$cfg" --style "$style" --seed "$seed" --out "$OUT/$w" > /dev/null
  for s in $(seq "$FIRST" "$LAST"); do
    bag="$OUT/${w}_$s.bag"
    [ -f "$bag" ] || "$BIN/simulate_run" --world "$OUT/$w" --out "$bag" --duration 240 --seed "$s" --quiet
    # shellcheck disable=SC2086
    {
      "$BIN/localization_experiment" --world "$OUT/$w" --bag "$bag" --mode semantic_laser $common --recovery semantic \
        $rates --json-out "$OUT/${w}_${s}_sl.json"
      "$BIN/localization_experiment" --world "$OUT/$w" --bag "$bag" --mode laser $common --json-out "$OUT/${w}_${s}_l.json"
      "$BIN/localization_experiment" --world "$OUT/$w" --bag "$bag" --mode laser $common --recovery uniform $rates \
        --json-out "$OUT/${w}_${s}_lu.json"
    } > "$OUT/${w}_$s.log" 2>&1
    echo "localization_trajectories: $w run $s of $FIRST..$LAST done"
  done
done
python3 - "$OUT" "$FIRST" "$LAST" <<'PY'
import json, math, sys
out, first, last = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
def median(xs):
    xs = sorted(xs)
    n = len(xs)
    return xs[n // 2] if n % 2 else 0.5 * (xs[n // 2 - 1] + xs[n // 2])
def fmt(x):
    return "never" if math.isinf(x) else "%.1f m" % x
names = {"sl": "semantic + laser, semantic resetting", "l": "laser, no recovery", "lu": "laser, uniform recovery"}
print("| world | filter | success | distance to convergence, median of all runs | per run (m; - = failed) |")
print("|---|---|---|---|---|")
for w in ["corridor_3", "loop_3", "loop_4"]:
    dist = {}
    for k in names:
        d = []
        for s in range(first, last + 1):
            j = json.load(open("%s/%s_%d_%s.json" % (out, w, s, k)))
            r = list(j["modes"].values())[0]["runs"][0]
            d.append(r["distance_to_convergence"] if r["success"] else math.inf)
        dist[k] = d
        ok = sum(1 for x in d if not math.isinf(x))
        print("| %s | %s | %d/%d | %s | %s |" % (w, names[k], ok, len(d), fmt(median(d)),
              " ".join("-" if math.isinf(x) else "%.1f" % x for x in d)))
    m = {k: median(v) for k, v in dist.items()}
    for k in ["l", "lu"]:
        # finite / never = 0; never / never: no ratio
        ratio = "-" if math.isinf(m["sl"]) else ("%.2f" % (m["sl"] / m[k]) if m[k] > 0 else "inf")
        half = sum(1 for a, b in zip(dist["sl"], dist[k]) if not math.isinf(a) and a <= 0.5 * b)
        print("| %s | ratio of the medians against %s | %s | runs with semantic + laser <= half of it: %d/%d | |" %
              (w, names[k], ratio, half, len(dist["sl"])))
PY
