#!/usr/bin/env bash
# Compares two folders written by record-outputs.sh, file by file:
#   compare-outputs.sh OUTDIR_A OUTDIR_B
# JSON files are compared after dropping the fields that are wall-clock time by nature
# (plan_ms, wall_time, sim_per_wall) and Markdown after dropping the text that reports them
# (the obstacle tables' planning-time column, simulated s per wall s); every other byte must be
# the same. Exits 1 on any
# difference, naming the file and the first differing line.
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: compare-outputs.sh OUTDIR_A OUTDIR_B" >&2
  exit 2
fi
exec python3 - "$1" "$2" <<'EOF'
import json, os, re, sys

a_dir, b_dir = sys.argv[1], sys.argv[2]
TIMING_KEYS = {"plan_ms", "wall_time", "sim_per_wall"}

def strip(j):
    if isinstance(j, dict):
        return {k: strip(v) for k, v in j.items() if k not in TIMING_KEYS}
    if isinstance(j, list):
        return [strip(v) for v in j]
    return j

def md_lines(text):
    out = []
    timing_table = False
    for line in text.splitlines():
        # The obstacle tables once ended in a column of the planner's wall time: dropped, as the
        # column is now; fidelity's last sentence names its stepping speed.
        if line.endswith("planning p50 / p95 / max (ms) |"):
            timing_table = True
        if not line.startswith("|"):
            timing_table = False
        if timing_table:
            line = line[: line.rstrip("|").rstrip().rfind("|") + 1]
        line = re.sub(r"pushbench ran [0-9]+ simulated s per wall s", "pushbench ran (timing)", line)
        out.append(line)
    return out

def files(d):
    found = set()
    for root, _, names in os.walk(d):
        for n in names:
            if n.endswith((".json", ".md", ".csv", ".txt")):
                found.add(os.path.relpath(os.path.join(root, n), d))
    return found

fa, fb = files(a_dir), files(b_dir)
bad = 0
for rel in sorted(fa ^ fb):
    print(f"only in {'A' if rel in fa else 'B'}: {rel}")
    bad += 1
same = 0
for rel in sorted(fa & fb):
    pa, pb = os.path.join(a_dir, rel), os.path.join(b_dir, rel)
    ta, tb = open(pa).read(), open(pb).read()
    if rel.endswith(".json"):
        ja, jb = strip(json.loads(ta)), strip(json.loads(tb))
        la = json.dumps(ja, indent=1, sort_keys=False).splitlines()
        lb = json.dumps(jb, indent=1, sort_keys=False).splitlines()
    elif rel.endswith((".md", ".txt")):
        la, lb = md_lines(ta), md_lines(tb)
    else:
        la, lb = ta.splitlines(), tb.splitlines()
    if la == lb:
        same += 1
        print(f"same: {rel} ({len(ta)} bytes)")
        continue
    bad += 1
    for i, (x, y) in enumerate(zip(la + [""] * len(lb), lb + [""] * len(la))):
        if x != y:
            print(f"DIFFERS: {rel} line {i + 1}:\n  A: {x[:200]}\n  B: {y[:200]}")
            break
print(f"compare-outputs: {same} files the same, {bad} differ or are missing")
sys.exit(1 if bad else 0)
EOF
