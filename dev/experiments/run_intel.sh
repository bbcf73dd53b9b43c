#!/bin/bash
# Sim-to-real transfer experiment: train on simulated scans of labelled maps, evaluate on the real Intel scans.
# usage: run_intel.sh NAME [train options...]   (maps default to every map; pass --maps to override)
# Env: BIN (folder with train/evaluate, default the catkin devel folder), OUT (results folder), DATA.
# Appends one row to $OUT/results.tsv: name, sim validation accuracy, real accuracy, per-class recall, args.
set -euo pipefail
NAME=$1; shift
BIN=${BIN:-/work/main/.ws/devel/lib/semantic_places}
DATA=${DATA:-/work/shared/data}
OUT=${OUT:-/tmp/acc/runs}
RM="office=room,kitchen=room,toilet=room,lab=room,meeting=room,printer=room,stairs=corridor"
mkdir -p "$OUT"
# A snapshot folder that also holds the core library is used as a whole (the binaries' RUNPATH points to the
# catkin devel folder, which may be rebuilt while experiments run).
if [ -f "$BIN/libsemantic_places_core.so" ]; then export LD_LIBRARY_PATH="$BIN${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"; fi
ARGS=("$@")
if ! printf '%s\n' "${ARGS[@]}" | grep -q -- '^--maps$'; then ARGS=(--maps "$DATA"/maps/*/map.yaml "${ARGS[@]}"); fi
t0=$(date +%s)
"$BIN/train" --class-map "$RM" --classes corridor,doorway,room "${ARGS[@]}" --out "$OUT/$NAME.yaml" > "$OUT/$NAME.train.log" 2>&1
"$BIN/evaluate" --model "$OUT/$NAME.yaml" --scans "$DATA/scans/intel.scans.jsonl" --class-map "$RM" \
  --json-out "$OUT/$NAME.eval.json" > "$OUT/$NAME.eval.log" 2>&1
t1=$(date +%s)
python3 - "$OUT" "$NAME" "$((t1 - t0))" "${ARGS[*]}" <<'PY'
import json, re, sys
out, name, secs, args = sys.argv[1:5]
log = open(f"{out}/{name}.train.log").read()
m = re.search(r"validation accuracy ([0-9.]+) %", log)
order = re.search(r"decision list ([a-z ]+);", log)
j = json.load(open(f"{out}/{name}.eval.json"))
print(json.dumps(j)[:0], end="")
def find(d, key):
    if isinstance(d, dict):
        if key in d: return d[key]
        for v in d.values():
            r = find(v, key)
            if r is not None: return r
    return None
acc = find(j, "accuracy")
pc = find(j, "per_class") or find(j, "classes")
rec = {}
if isinstance(pc, dict):
    for k, v in pc.items(): rec[k] = v.get("recall")
elif isinstance(pc, list):
    for v in pc: rec[v.get("name", v.get("class"))] = v.get("recall")
row = [name, m.group(1) if m else "?", f"{100*acc:.1f}" if acc is not None else "?",
       *(f"{rec.get(c, float('nan')):.3f}" for c in ("corridor", "doorway", "room")),
       order.group(1).strip() if order else "?", secs, args.replace("/work/shared/data/maps/", "").replace("/map.yaml", "")]
line = "\t".join(str(x) for x in row)
open(f"{out}/results.tsv", "a").write(line + "\n")
print(line)
PY
