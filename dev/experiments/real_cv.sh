#!/bin/bash
# SEPARATE experiment (not the transfer figure): train on REAL Intel scans, K-fold cross-validation over contiguous
# blocks of the sequence (neighbouring scans are nearly identical, so random folds would leak). Gives an upper bound
# of what the features and the classifier can do on real scans of this building.
# usage: real_cv.sh K [train options...]
set -euo pipefail
K=$1; shift
BIN=${BIN:-/work/main/.ws/devel/lib/semantic_places}
DATA=${DATA:-/work/shared/data}
OUT=${OUT:-/tmp/acc/cv}
RM="office=room,kitchen=room,toilet=room,lab=room,meeting=room,printer=room,stairs=corridor"
mkdir -p "$OUT"
if [ -f "$BIN/libsemantic_places_core.so" ]; then export LD_LIBRARY_PATH="$BIN${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"; fi
python3 - "$DATA/scans/intel.scans.jsonl" "$OUT" "$K" <<'PY'
import sys
src, out, k = sys.argv[1], sys.argv[2], int(sys.argv[3])
lines = open(src).read().splitlines()
n = len(lines)
for f in range(k):
    lo, hi = f * n // k, (f + 1) * n // k
    open(f"{out}/test{f}.jsonl", "w").write("\n".join(lines[lo:hi]) + "\n")
    open(f"{out}/train{f}.jsonl", "w").write("\n".join(lines[:lo] + lines[hi:]) + "\n")
PY
for f in $(seq 0 $((K - 1))); do
  "$BIN/train" --scans "$OUT/train$f.jsonl" --class-map "$RM" --classes corridor,doorway,room "$@" \
    --out "$OUT/m$f.yaml" > "$OUT/train$f.log" 2>&1
  "$BIN/evaluate" --model "$OUT/m$f.yaml" --scans "$OUT/test$f.jsonl" --class-map "$RM" --json-out "$OUT/e$f.json" \
    > "$OUT/e$f.log" 2>&1
done
python3 - "$OUT" "$K" <<'PY'
import json, sys, re
out, k = sys.argv[1], int(sys.argv[2])
conf = {}
for f in range(k):
    log = open(f"{out}/e{f}.log").read()
    rows = log.split("confusion (rows truth, columns predicted):")[1].strip().splitlines()
    cols = rows[0].split()
    for r in rows[1:]:
        p = r.split()
        if len(p) != len(cols) + 1 or p[0] not in cols: break
        for c, v in zip(cols, p[1:]): conf[(p[0], c)] = conf.get((p[0], c), 0) + int(v)
cls = sorted({a for a, _ in conf})
tot = sum(conf.values()); ok = sum(conf.get((c, c), 0) for c in cls)
print(f"pooled {k}-fold accuracy {100*ok/tot:.1f} %", " ".join(f"{c} recall {conf.get((c,c),0)/max(1,sum(conf.get((c,d),0) for d in cls)):.3f}" for c in cls))
PY
