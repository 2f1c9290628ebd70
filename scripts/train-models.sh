#!/usr/bin/env bash
# Trains the shipped CSG-TL weights from the public data (scripts/fetch-data.sh):
#   data/models/csg-tl.csgm       full commonsense features (the default model)
#   data/models/csg-tl-nocs.csgm  the "no commonsense" ablation (category encodings only)
#   data/models/cooccurrence.json the statistical baseline's counts (csg-eval, csg-search --stat-prior)
# Training graphs: iTHOR rooms x01-x20 plus the rearrangement placements of those rooms; validation
# x21-x25 (and their placements); x26-x30 are never read. data/README.md records the figures.
#   scripts/train-models.sh [build-folder] [--both-flows]   (--both-flows: also the into_target models, in out/)
#   CSG_DATA_DIR (default ../shared/data) is the public data folder.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
data="${CSG_DATA_DIR:-../shared/data}"
both=0
[ "${2:-}" = "--both-flows" ] && both=1
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$(nproc)" --target csg-train csg-eval >/dev/null
common=("$data/ithor/rooms"
  --rearrangement "$data/ithor_rearrangement/train.json.gz" "$data/ithor_rearrangement/val.json.gz"
  --ithor-rooms "$data/ithor/rooms" --episodes "${CSG_TRAIN_EPISODES:-1}"
  --epochs "${CSG_TRAIN_EPOCHS:-16}" --patience 5 --lr 3e-3 --seed 1 --init-seed 1 --threads "$(nproc)")
mkdir -p data/models out
"$build/tools/csg-eval" links --train "$data/ithor/rooms" --train-rooms 1-20 --test "ithor=$data/ithor/rooms" \
  --save-cooccurrence data/models/cooccurrence.json >/dev/null
# both_ways is the shipped default: it validated better than into_target (README, "CSG-TL").
time "$build/tools/csg-train" "${common[@]}" --features commonsense --flow both_ways -o data/models/csg-tl.csgm
time "$build/tools/csg-train" "${common[@]}" --features category_only --flow both_ways -o data/models/csg-tl-nocs.csgm
if [ "$both" = 1 ]; then
  time "$build/tools/csg-train" "${common[@]}" --features commonsense --flow into_target -o out/csg-tl-into-target.csgm
  time "$build/tools/csg-train" "${common[@]}" --features category_only --flow into_target -o out/csg-tl-nocs-into-target.csgm
fi
