#!/usr/bin/env bash
# Categories held out from training (issue 24's transfer goal): trains csg-tl and csg-tl-nocs with
# the shipped settings (scripts/train-models.sh) but never a category of fold K as a target, then
# compares the fold's categories with the seen ones on the validation sets:
#   out/heldout/fold-K/held-out.md   the fold's categories only (csg-eval links --targets)
#   out/heldout/fold-K/seen.md       every other category (--exclude-targets)
# (and the JSON of each, and both models, next to them). About 12 minutes per fold on 2 cores.
#   scripts/eval-heldout.sh [fold (default 2)] [build-folder]   CSG_DATA_DIR: the public data
# The folds (scripts/heldout-folds.py) depend on the category names only; no test set is read.
set -euo pipefail
cd "$(dirname "$0")/.."
fold="${1:-2}"
build="${2:-build}"
data="${CSG_DATA_DIR:-../shared/data}"
more="$data/procthor_more"
out="out/heldout/fold-$fold"
python3 scripts/heldout-folds.py --out out/folds >/dev/null
[ -s "out/folds/fold-$fold.txt" ] || { echo "eval-heldout.sh: no fold $fold (0-4)" >&2; exit 2; }
CSG_MODELS="csg-tl csg-tl-nocs" CSG_MODELS_OUT="$out" CSG_EXCLUDE_TARGETS="out/folds/fold-$fold.txt" \
  scripts/train-models.sh "$build"
val=(--test "ithor-val=$data/ithor/rooms" --test-rooms 21-25 --test "ram81-val=$more/ram81-1k/val.jsonl.gz"
  --test "tiny-val=$more/roseh-ai2-tiny/tiny-val.jsonl.gz"
  --test "objaverse-val=$more/roseh-ai2-objaverse-tiny/val.jsonl.gz"
  --model "$out/csg-tl.csgm" --model-nocs "$out/csg-tl-nocs.csgm" --threads "$(nproc)")
"$build/tools/csg-eval" links "${val[@]}" --targets "out/folds/fold-$fold.txt" --json "$out/held-out.json" \
  > "$out/held-out.md"
"$build/tools/csg-eval" links "${val[@]}" --exclude-targets "out/folds/fold-$fold.txt" --json "$out/seen.json" \
  > "$out/seen.md"
for f in held-out seen; do
  echo "== $f"
  grep -E '\| (all|house) \| csg-tl' "$out/$f.md"
done
echo "eval-heldout.sh: tables in $out/"
