#!/usr/bin/env bash
# Reproduces the Housekeep tables of docs/results.md with the shipped weights:
#   out/housekeep/placements-valobjects.md   csg-eval placements on the two val houses, val-split objects only
#   out/housekeep/placements-all.md          the same, every object
#   out/housekeep/orr-val.md, orr-train.md   csg-eval orr on the val / train objects
# (and the JSON of each next to it). About 15 s on 2 cores.
#   scripts/eval-housekeep.sh [build-folder]    CSG_DATA_DIR (default ../shared/data): the public data
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
data="${CSG_DATA_DIR:-../shared/data}"
hk="$data/housekeep"
for f in "$hk/episodes/val_Ihlen_1_int.json.gz" "$hk/episodes/val_Merom_1_int.json.gz" \
  "$hk/human/orm_votes_trainval.json" "$data/procthor/receptacles.json"; do
  [ -e "$f" ] || { echo "eval-housekeep.sh: $f is missing: run scripts/fetch-data.sh" >&2; exit 2; }
done
mkdir -p out/housekeep
# The objects of the val split, one per line, from the votes file.
python3 - "$hk/human/orm_votes_trainval.json" out/housekeep/val-objects.txt <<'PY'
import json, sys
votes = json.load(open(sys.argv[1]))
with open(sys.argv[2], "w") as f:
    f.write("# the val split's objects (splits.val of %s)\n" % sys.argv[1])
    f.write("\n".join(votes["splits"]["val"]) + "\n")
PY
methods=(--methods "statistical,receptacles,csg-tl-nocs,csg-tl" --receptacles "$data/procthor/receptacles.json"
  --threads "$(nproc)")
ihlen="$hk/episodes/val_Ihlen_1_int.json.gz"
merom="$hk/episodes/val_Merom_1_int.json.gz"
scenes=("Ihlen_1=$ihlen" "Merom_1=$merom" "val=$ihlen" "val=$merom")
"$build/tools/csg-eval" placements "${scenes[@]}" "${methods[@]}" --categories out/housekeep/val-objects.txt \
  --json out/housekeep/placements-valobjects.json > out/housekeep/placements-valobjects.md
"$build/tools/csg-eval" placements "${scenes[@]}" "${methods[@]}" --json out/housekeep/placements-all.json \
  > out/housekeep/placements-all.md
for split in val train; do
  "$build/tools/csg-eval" orr --votes "$hk/human/orm_votes_trainval.json" --split "$split" "${methods[@]}" \
    --json "out/housekeep/orr-$split.json" > "out/housekeep/orr-$split.md"
done
grep -h -E '\| val \|' out/housekeep/placements-valobjects.md out/housekeep/placements-all.md
cat out/housekeep/orr-val.md out/housekeep/orr-train.md
echo "eval-housekeep.sh: tables in out/housekeep/"
