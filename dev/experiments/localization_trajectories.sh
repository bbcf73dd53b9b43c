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
# WORLDS (env) picks the worlds as name:style:seed (default the three above); FILTERS (env) the filters, of
#   sl  semantic + laser, semantic resetting      l  laser only      lu  laser, uniform recovery
#   s   semantic only (Eq. 5, lean step)          o  odometry only (p(x | m) alone, lean step)
# (default "sl l lu"). With s and o it also prints semantic only against odometry only.
# e.g. WORLDS="ring_3:ambiguous_ring:3 ring_4:ambiguous_ring:4" FILTERS="sl l lu s o" localization_trajectories.sh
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
# LASER_ALPHA (env): the laser tempering of every filter with a laser (default 0.2, the README's first tables)
common="--runs 1 --particles 10000 --laser-sigma 0.5 --laser-max-corr 1.0 --laser-decimation 20 --alpha 0.5
  --laser-alpha ${LASER_ALPHA:-0.2} --estimate cluster"
rates="--recovery-alpha-slow 0.05 --recovery-alpha-fast 0.5 --recovery-max-fraction 0.1"
worlds=${WORLDS:-"corridor_3:ambiguous_corridor:3 loop_3:ambiguous_loop:3 loop_4:ambiguous_loop:4"}
filters=${FILTERS:-"sl l lu"}
for f in $filters; do
  case $f in sl | l | lu | s | o) ;; *)
    echo "localization_trajectories.sh: unknown filter '$f' in FILTERS (sl l lu s o)" >&2
    exit 2
    ;;
  esac
done
for spec in $worlds; do
  IFS=: read -r w style seed <<< "$spec"
  [ -f "$OUT/$w/map.yaml" ] || "$BIN/generate_world" --config "$cfg" --style "$style" --seed "$seed" --out "$OUT/$w" > /dev/null
  for s in $(seq "$FIRST" "$LAST"); do
    bag="$OUT/${w}_$s.bag"
    [ -f "$bag" ] || "$BIN/simulate_run" --world "$OUT/$w" --out "$bag" --duration 240 --seed "$s" --quiet
    # shellcheck disable=SC2086
    for f in $filters; do
      case $f in
        sl) args="--mode semantic_laser --recovery semantic $rates" ;;
        l) args="--mode laser" ;;
        lu) args="--mode laser --recovery uniform $rates" ;;
        s) args="--mode semantic --fast-path" ;;
        o) args="--mode odometry --fast-path" ;;
      esac
      "$BIN/localization_experiment" --world "$OUT/$w" --bag "$bag" $args $common --json-out "$OUT/${w}_${s}_$f.json"
    done > "$OUT/${w}_$s.log" 2>&1
    echo "localization_trajectories: $w run $s of $FIRST..$LAST done"
  done
done
python3 - "$OUT" "$FIRST" "$LAST" "$worlds" "$filters" <<'PY'
import json, math, sys
out, first, last = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
worlds = [spec.split(":")[0] for spec in sys.argv[4].split()]
filters = sys.argv[5].split()
def median(xs):
    xs = sorted(xs)
    n = len(xs)
    return xs[n // 2] if n % 2 else 0.5 * (xs[n // 2 - 1] + xs[n // 2])
def fmt(x):
    return "never" if math.isinf(x) else "%.1f m" % x
names = {"sl": "semantic + laser, semantic resetting", "l": "laser, no recovery", "lu": "laser, uniform recovery",
         "s": "semantic only (lean step)", "o": "odometry only (lean step)"}
print("| world | filter | success | distance to convergence, median of all runs | per run (m; - = failed) |")
print("|---|---|---|---|---|")
for w in worlds:
    dist = {}
    for k in filters:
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
    for a, b in [("sl", "l"), ("sl", "lu"), ("s", "o")]:
        if a not in m or b not in m:
            continue
        # finite / never = 0; never / never: no ratio
        ratio = "-" if math.isinf(m[a]) else ("%.2f" % (m[a] / m[b]) if m[b] > 0 else "inf")
        half = sum(1 for x, y in zip(dist[a], dist[b]) if not math.isinf(x) and x <= 0.5 * y)
        print("| %s | ratio of the medians, %s against %s | %s | runs with it <= half of it: %d/%d | |" %
              (w, names[a], names[b], ratio, half, len(dist[a])))
    if "s" in dist and "o" in dist:
        only = sum(1 for x, y in zip(dist["s"], dist["o"]) if not math.isinf(x) and math.isinf(y))
        print("| %s | runs where semantic only converges and odometry only does not | %d/%d | | |" %
              (w, only, len(dist["s"])))
PY
