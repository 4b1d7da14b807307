#!/usr/bin/env bash
# Records the outputs a restructuring must not move, made by one pushbench binary:
#   record-outputs.sh PUSHBENCH OUTDIR [PART...]
# PARTs (all when none is given): table (Fig. 11, 360 + 360 trials), obstacles (the planned
# obstacle sweep, 1,440 trials), learning (Fig. 9), fidelity (the fidelity table), strategies
# (the CSVs the sweeps collected). Each sweep collects its own strategies into OUTDIR/strategies,
# so that collection is compared too. Compare two such folders with
#   compare-outputs.sh OUTDIR_A OUTDIR_B
# Timing fields (the planner's wall time per query) are dropped from the JSON by the comparison,
# not here: the files are kept as the binary wrote them.
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: record-outputs.sh PUSHBENCH OUTDIR [table|obstacles|learning|fidelity...]" >&2
  exit 2
fi
pb=$(realpath "$1")
out=$2
shift 2
parts=("$@")
[ ${#parts[@]} -eq 0 ] && parts=(table obstacles learning fidelity)
mkdir -p "$out"
threads=${THREADS:-2}
for part in "${parts[@]}"; do
  start=$(date +%s)
  case "$part" in
    table)
      "$pb" experiment table --threads "$threads" --strategies "$out/strategies" \
        --out "$out/table" >"$out/table.log" 2>&1 ;;
    obstacles)
      "$pb" experiment obstacles --methods planned --threads "$threads" \
        --strategies "$out/strategies" --out "$out/obstacles" >"$out/obstacles.log" 2>&1 ;;
    learning)
      "$pb" experiment learning --threads "$threads" --strategies "$out/strategies-learning" \
        --out "$out/learning" >"$out/learning.log" 2>&1 ;;
    fidelity)
      "$pb" fidelity --json >"$out/fidelity.json" 2>"$out/fidelity.log"
      "$pb" fidelity --out "$out/fidelity" >"$out/fidelity.txt" 2>>"$out/fidelity.log" ;;
    *)
      echo "record-outputs: unknown part '$part'" >&2
      exit 2 ;;
  esac
  echo "record-outputs: $part in $(($(date +%s) - start)) s"
done
