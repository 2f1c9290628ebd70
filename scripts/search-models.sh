#!/usr/bin/env bash
# Reproduces the object-search tables of docs/results.md with the shipped weights:
#   out/search/rooms.md    the 20 iTHOR test rooms x26-x30, 20 episodes each (100 per room type)
#   out/search/houses.md   the 27 ProcTHOR houses (zero-shot), 4 episodes each
#   out/search/tiny-test.md  the 20 roseh-ai2-tiny test houses, 4 episodes each
# (one JSON line per episode next to each). A few minutes on 2 cores.
#   scripts/search-models.sh [build-folder]      CSG_DATA_DIR (default ../shared/data): the public data
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
data="${CSG_DATA_DIR:-../shared/data}"
rooms=()
for base in 0 200 300 400; do
  for k in 26 27 28 29 30; do rooms+=("$data/ithor/rooms/FloorPlan$((base + k))_physics.json"); done
done
for f in "${rooms[@]}" "$data/procthor/houses" "$data/procthor_more/roseh-ai2-tiny/tiny-test.jsonl.gz"; do
  [ -e "$f" ] || { echo "search-models.sh: $f is missing: run scripts/fetch-data.sh" >&2; exit 2; }
done
search=("$build/tools/csg-search" --threads "$(nproc)" --quiet --model data/models/csg-tl.csgm
  --model-nocs data/models/csg-tl-nocs.csgm --stat-prior data/models/cooccurrence.json)
mkdir -p out/search
"${search[@]}" "${rooms[@]}" --episodes-per-scene 20 --out out/search/rooms.jsonl --summary out/search/rooms.md >/dev/null
"${search[@]}" "$data/procthor/houses" --episodes-per-scene 4 --out out/search/houses.jsonl \
  --summary out/search/houses.md >/dev/null
"${search[@]}" "$data/procthor_more/roseh-ai2-tiny/tiny-test.jsonl.gz" --episodes-per-scene 4 \
  --out out/search/tiny-test.jsonl --summary out/search/tiny-test.md >/dev/null
# csg-os with the model for many targets per scene, on the same episodes (episodes do not depend
# on the policies run): out/search/cacheable-*.md
cached=("$build/tools/csg-search" --threads "$(nproc)" --quiet --model data/models/csg-tl-cacheable.csgm --policies csg-os)
"${cached[@]}" "${rooms[@]}" --episodes-per-scene 20 --summary out/search/cacheable-rooms.md >/dev/null
"${cached[@]}" "$data/procthor/houses" --episodes-per-scene 4 --summary out/search/cacheable-houses.md >/dev/null
"${cached[@]}" "$data/procthor_more/roseh-ai2-tiny/tiny-test.jsonl.gz" --episodes-per-scene 4 \
  --summary out/search/cacheable-tiny-test.md >/dev/null
cat out/search/rooms.md out/search/houses.md out/search/tiny-test.md out/search/cacheable-*.md
