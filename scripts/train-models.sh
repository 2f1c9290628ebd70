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
#   CSG_TRAIN_JOBS: how many train at once (default 2 with 2 cores and 15 GiB free, else 1).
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
# Two trainings at once when the machine has the cores and the memory (each holds its examples,
# about 6.4 GB at its peak): a trainer's second thread gains about 1.5x, a second process nearly 2x.
# Each keeps --threads $(nproc), so the one left running alone uses every core; the weights are
# the same bits for any thread count (docs/method.md §4.3). CSG_TRAIN_JOBS=1 runs them one by one.
mem_kb=$(awk '/^MemAvailable:/ {print $2}' /proc/meminfo 2>/dev/null || echo 0)
jobs_max=1
[ "$(nproc)" -lt 2 ] || [ "${mem_kb:-0}" -lt $((15 * 1024 * 1024)) ] || jobs_max=2
jobs_max="${CSG_TRAIN_JOBS:-$jobs_max}"
[[ "$jobs_max" =~ ^[1-9][0-9]*$ ]] || { echo "train-models.sh: CSG_TRAIN_JOBS must be a positive integer" >&2; exit 2; }
mkdir -p "$dest" "$logs"
[ "$dest" != data/models ] || "$build/tools/csg-eval" links --train "$data/ithor/rooms" --train-rooms 1-20 \
  --test "ithor=$data/ithor/rooms" --save-cooccurrence data/models/cooccurrence.json >/dev/null
t0=$(date +%s%N)
running=0 failed=0
# Runs one training (its output in $logs/NAME.out when others run beside it) and prints its time.
train_one() {
  local name=$1 start rc=0
  shift
  start=$(date +%s%N)
  if [ "$jobs_max" -eq 1 ]; then "$@" || rc=$?; else "$@" >"$logs/$name.out" 2>&1 || rc=$?; fi
  local secs=$(( ($(date +%s%N) - start) / 1000000 ))
  if [ "$rc" -ne 0 ]; then
    echo "train-models.sh: $name failed (exit $rc)$([ "$jobs_max" -eq 1 ] || echo "; its output: $logs/$name.out")" >&2
  else
    [ "$jobs_max" -eq 1 ] || tail -n 1 "$logs/$name.out"
    printf '%s: %d.%03d s\n' "$name" $((secs / 1000)) $((secs % 1000))
  fi
  return "$rc"
}
reap() { if wait -n; then :; else failed=1; fi; running=$((running - 1)); }
launch() {
  want "$1" || return 0
  if [ "$jobs_max" -eq 1 ]; then train_one "$@" || failed=1; return 0; fi
  while [ "$running" -ge "$jobs_max" ]; do reap; done
  train_one "$@" &
  running=$((running + 1))
}
# The longest first, so that the short one fills the gap at the end.
launch csg-tl "$build/tools/csg-train" "${sources[@]}" "${shipped[@]}" --features commonsense "${knowledge[@]}" \
  --log "$logs/csg-tl.jsonl" --curve "$logs/csg-tl.svg" -o "$dest/csg-tl.csgm"
# The default's settings with this model's prior use (CLI11 refuses a second --prior-use) and flow.
cacheable=("${shipped[@]/node_input+target_edge+head+logit/target_edge+head+logit}")
launch csg-tl-cacheable "$build/tools/csg-train" "${sources[@]}" "${cacheable[@]}" --flow into_target \
  --features commonsense "${knowledge[@]}" --log "$logs/csg-tl-cacheable.jsonl" --curve "$logs/csg-tl-cacheable.svg" \
  -o "$dest/csg-tl-cacheable.csgm"
# The ablation keeps the data and the architecture and drops every knowledge-base feature (texts
# and knowledge matches); category dropout would leave it nothing to rank by.
launch csg-tl-nocs "$build/tools/csg-train" "${sources[@]}" "${shipped[@]}" --features category_only \
  --log "$logs/csg-tl-nocs.jsonl" --curve "$logs/csg-tl-nocs.svg" -o "$dest/csg-tl-nocs.csgm"
launch csg-tl-paper "$build/tools/csg-train" "${sources[@]}" --features commonsense --epochs "${CSG_TRAIN_EPOCHS:-6}" \
  --patience 3 --log "$logs/csg-tl-paper.jsonl" --curve "$logs/csg-tl-paper.svg" -o "$dest/csg-tl-paper.csgm"
while [ "$running" -gt 0 ]; do reap; done
total=$(( ($(date +%s%N) - t0) / 1000000 ))
printf 'train-models.sh: %d job(s) at a time, %d.%03d s in all\n' "$jobs_max" $((total / 1000)) $((total % 1000))
[ "$failed" -eq 0 ] || exit 1
