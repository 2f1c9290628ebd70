#!/usr/bin/env bash
# Trains the shipped CSG-TL weights from the public data (scripts/fetch-data.sh):
#   data/models/csg-tl.csgm        the default model (commonsense features, map attributes, pair
#                                  priors, bilinear head term, listwise + BCE loss; docs/results.md)
#   data/models/csg-tl-nocs.csgm   the "no commonsense" ablation: the same with category encodings only
#   data/models/csg-tl-paper.csgm  the paper's exact architecture and loss (paper_config, BCE only)
#   data/models/csg-tl-cacheable.csgm  the default's settings with into_target links and no node-input
#                                  priors, so scene states are computed once per scene
#                                  (ModelConfig::scene_cacheable): for many targets per scene
#   data/models/cooccurrence.json  the statistical baseline's counts (csg-eval, csg-search --stat-prior)
# One model serves rooms and houses. Training sources (docs/method.md §4):
#   ithor     iTHOR rooms x01-x20 (x21-x25 validation; x26-x30 are never read)
#   procthor  the ProcTHOR houses of procthor_more/: the train files (single-room ram81-1k and the
#             multi-room roseh-ai2 houses); their val files are the validation set; the test files
#             and the 27 houses of procthor/houses are never read.
#   housekeep Housekeep's 3 train iGibson houses, trained on their acceptable receptacles
#             (--placement); the 2 val houses are never read here (scripts/eval-housekeep.sh).
#   orm       Housekeep's human votes on the 110 train objects, one synthetic room per room type
#             (--orm-votes); the 27 val objects are the ORR validation set, never trained on.
# Every setting below was chosen on those validation sets (docs/results.md, "Training"); none on a test set.
#   scripts/train-models.sh [build-folder]
#   CSG_DATA_DIR (default ../shared/data) is the public data folder; CSG_TRAIN_EPOCHS overrides the epochs.
#   For experiments (scripts/eval-heldout.sh): CSG_MODELS (default "csg-tl csg-tl-nocs csg-tl-paper
#   csg-tl-cacheable") picks the models, CSG_MODELS_OUT (default data/models) their folder, and
#   CSG_EXCLUDE_TARGETS a file of categories never used as a training target (--exclude-targets).
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
data="${CSG_DATA_DIR:-../shared/data}"
more="$data/procthor_more"
for f in "$data/ithor/rooms" "$more/ram81-1k/train.jsonl.gz" "$more/roseh-ai2-tiny/tiny-train.jsonl.gz" \
  "$more/roseh-ai2-objaverse-tiny/train.jsonl.gz" "$data/housekeep/human/orm_votes_trainval.json"; do
  [ -e "$f" ] || { echo "train-models.sh: $f is missing: run scripts/fetch-data.sh" >&2; exit 2; }
done
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$(nproc)" --target csg-train csg-eval >/dev/null
sources=(--train "ithor=$data/ithor/rooms"
  --train "procthor=$more/ram81-1k/train.jsonl.gz" --train "procthor=$more/roseh-ai2-tiny/tiny-train.jsonl.gz"
  --train "procthor=$more/roseh-ai2-objaverse-tiny/train.jsonl.gz"
  --val "procthor=$more/ram81-1k/val.jsonl.gz" --val "procthor=$more/roseh-ai2-tiny/tiny-val.jsonl.gz"
  --val "procthor=$more/roseh-ai2-objaverse-tiny/val.jsonl.gz"
  --train "housekeep=$data/housekeep/episodes/train_Benevolence_2_int.json.gz"
  --train "housekeep=$data/housekeep/episodes/train_Pomaria_0_int.json.gz"
  --train "housekeep=$data/housekeep/episodes/train_Pomaria_2_int.json.gz" --placement housekeep
  --orm-votes "$data/housekeep/human/orm_votes_trainval.json"
  --seed 1 --init-seed 1 --threads "$(nproc)")
[ -z "${CSG_EXCLUDE_TARGETS:-}" ] || sources+=(--exclude-targets "$CSG_EXCLUDE_TARGETS")
models="${CSG_MODELS:-csg-tl csg-tl-nocs csg-tl-paper csg-tl-cacheable}"
dest="${CSG_MODELS_OUT:-data/models}"
logs="out/train"
[ "$dest" = data/models ] || logs="$dest"
want() { [[ " $models " == *" $1 "* ]]; }
# Commonsense that transfers (docs/method.md §2.4, §4.4): room kinds on the map's items, the
# knowledge-match features, and category dropout so that the texts carry the signal.
knowledge=(--knowledge-match lists --category-dropout 0.3)
# Known movable objects are graph nodes (docs/method.md §1.1): each training graph gets a
# random fraction of its scene's other movable objects as known context.
shipped=(--known-context --attributes map_rooms --priors --prior-use node_input+target_edge+head+logit --bilinear 32
  --listwise 1 --bce 0.3 --dropout 0.3 --attention-dropout 0.2 --context-dropout 0.5
  --weight-decay 0.01 --ema 0.99 --lr 1e-3 --schedule cosine --epochs "${CSG_TRAIN_EPOCHS:-12}")
mkdir -p "$dest" "$logs"
[ "$dest" != data/models ] || "$build/tools/csg-eval" links --train "$data/ithor/rooms" --train-rooms 1-20 \
  --test "ithor=$data/ithor/rooms" --save-cooccurrence data/models/cooccurrence.json >/dev/null
! want csg-tl || time "$build/tools/csg-train" "${sources[@]}" "${shipped[@]}" --features commonsense "${knowledge[@]}" \
  --log "$logs/csg-tl.jsonl" --curve "$logs/csg-tl.svg" -o "$dest/csg-tl.csgm"
# The ablation keeps the data and the architecture and drops every knowledge-base feature (texts
# and knowledge matches); category dropout would leave it nothing to rank by.
! want csg-tl-nocs || time "$build/tools/csg-train" "${sources[@]}" "${shipped[@]}" --features category_only \
  --log "$logs/csg-tl-nocs.jsonl" --curve "$logs/csg-tl-nocs.svg" -o "$dest/csg-tl-nocs.csgm"
! want csg-tl-paper || time "$build/tools/csg-train" "${sources[@]}" --features commonsense --epochs "${CSG_TRAIN_EPOCHS:-6}" \
  --patience 3 --log "$logs/csg-tl-paper.jsonl" --curve "$logs/csg-tl-paper.svg" -o "$dest/csg-tl-paper.csgm"
# The default's settings with this model's prior use (CLI11 refuses a second --prior-use) and flow.
cacheable=("${shipped[@]/node_input+target_edge+head+logit/target_edge+head+logit}")
! want csg-tl-cacheable || time "$build/tools/csg-train" "${sources[@]}" "${cacheable[@]}" --flow into_target \
  --features commonsense "${knowledge[@]}" --log "$logs/csg-tl-cacheable.jsonl" --curve "$logs/csg-tl-cacheable.svg" \
  -o "$dest/csg-tl-cacheable.csgm"
