#!/usr/bin/env bash
# Reproduces the link-prediction tables of docs/results.md with the shipped weights:
#   out/eval/test.md       test sets: iTHOR rooms x26-x30, the 27 ProcTHOR houses (zero-shot), the
#                          procthor_more test houses (roseh-ai2-tiny, roseh-ai2-objaverse-tiny)
#   out/eval/train.md      iTHOR training rooms x01-x20 and the rearrangement test placements
#   out/eval/paper.md      the paper preset on the test sets
#   out/eval/cacheable-test.md, cacheable-train.md   csg-tl-cacheable on the same sets
#   out/eval/known.md      evaluation with context: iTHOR test rooms, the 27 houses and tiny-test
#                          with 0, 25, 50 and 100 % of each target's other movable objects known
# (and the JSON of each next to it). A few minutes on 2 cores.
#   scripts/eval-models.sh [build-folder]       CSG_DATA_DIR (default ../shared/data): the public data
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
data="${CSG_DATA_DIR:-../shared/data}"
more="$data/procthor_more"
for f in "$data/ithor/rooms" "$data/procthor/houses" "$more/roseh-ai2-tiny/tiny-test.jsonl.gz" \
  "$more/roseh-ai2-objaverse-tiny/test.jsonl.gz" "$data/ithor_rearrangement/test.json.gz"; do
  [ -e "$f" ] || { echo "eval-models.sh: $f is missing: run scripts/fetch-data.sh" >&2; exit 2; }
done
eval=("$build/tools/csg-eval" --threads "$(nproc)" links)
tests=(--test "ithor-test=$data/ithor/rooms" --test "procthor-houses=$data/procthor/houses"
  --test "tiny-test=$more/roseh-ai2-tiny/tiny-test.jsonl.gz"
  --test "objaverse-test=$more/roseh-ai2-objaverse-tiny/test.jsonl.gz"
  --receptacles "$data/procthor/receptacles.json")
mkdir -p out/eval
"${eval[@]}" --train "$data/ithor/rooms" "${tests[@]}" --model data/models/csg-tl.csgm \
  --model-nocs data/models/csg-tl-nocs.csgm --json out/eval/test.json > out/eval/test.md
# The training rooms are in the counts on purpose here (how well each method fits what it saw), so
# the counts come from the saved file rather than --train, which refuses a test scene it trained on.
"${eval[@]}" --cooccurrence data/models/cooccurrence.json --test "ithor-train=$data/ithor/rooms" --test-rooms 1-20 \
  --test "rearrangement-test=$data/ithor_rearrangement/test.json.gz" --model data/models/csg-tl.csgm \
  --model-nocs data/models/csg-tl-nocs.csgm --json out/eval/train.json > out/eval/train.md
"${eval[@]}" --train "$data/ithor/rooms" "${tests[@]}" --model data/models/csg-tl-paper.csgm \
  --json out/eval/paper.json > out/eval/paper.md
# The model for many targets per scene (data/models/csg-tl-cacheable.csgm), on the same sets; its
# rows are named csg-tl in these two files.
"${eval[@]}" --train "$data/ithor/rooms" "${tests[@]}" --model data/models/csg-tl-cacheable.csgm \
  --json out/eval/cacheable-test.json > out/eval/cacheable-test.md
"${eval[@]}" --cooccurrence data/models/cooccurrence.json --test "ithor-train=$data/ithor/rooms" --test-rooms 1-20 \
  --test "rearrangement-test=$data/ithor_rearrangement/test.json.gz" --model data/models/csg-tl-cacheable.csgm \
  --json out/eval/cacheable-train.json > out/eval/cacheable-train.md
# Evaluation with context: a row per fraction of each target's other movable objects known
# (docs/method.md §1.1); the statistical method does not read them and repeats its row.
"${eval[@]}" --train "$data/ithor/rooms" --test "ithor-test=$data/ithor/rooms" \
  --test "procthor-houses=$data/procthor/houses" --test "tiny-test=$more/roseh-ai2-tiny/tiny-test.jsonl.gz" \
  --model data/models/csg-tl.csgm --model-nocs data/models/csg-tl-nocs.csgm --known-fraction 0,0.25,0.5,1 \
  --json out/eval/known.json > out/eval/known.md
grep -h -E '\| all \||\| house \|' out/eval/test.md out/eval/train.md
echo "eval-models.sh: tables in out/eval/ (paper preset: out/eval/paper.md, its csg-tl rows; known objects: out/eval/known.md)"
