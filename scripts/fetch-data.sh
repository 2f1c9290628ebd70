#!/usr/bin/env bash
# Fetches the public scene data libcsg's tests and evaluations use, from the original public
# repositories at pinned commits, into one folder laid out as the tests expect:
#   scripts/fetch-data.sh [DEST]         (default: ../shared/data next to the checkout)
# then build with -DCSG_DATA_DIR=DEST or export CSG_DATA_DIR=DEST. Tests that need this data skip,
# with a message naming the missing folder, when it is absent. Nothing here is committed to libcsg.
#
# Sources (licences in brackets):
#   Kajiih/rl_ai2thor @ 5907c985        iTHOR object metadata of the 120 rooms     [MIT; AI2-THOR Apache-2.0]
#   allenai/ai2thor-rearrangement @ 7fcf881b  rearrangement episodes (pickle -> gzip JSON)  [Apache-2.0]
#   zhiyuan-gao/procthor @ 7f073e66, 9c1e5eb0  27 ProcTHOR house JSON files         [Apache-2.0]
#   allenai/procthor @ 53d5bd4c         asset database, receptacle / placement priors [Apache-2.0]
#   askforalfred/alfred @ f91f4c0c      iTHOR reachable-position grids (npy -> JSON)  [MIT]
#   referit3d/referit3d @ 725a5d31      ScanNet metadata (splits, axis alignments)    [MIT]
#   daveredrum/ScanRefer @ 9d748305     scannetv2-labels.combined.tsv, split lists    [CC BY-NC-SA 3.0]
#   yashkant/housekeep @ ff57c791       Housekeep train / val episodes, ORM human votes (npy -> JSON) [MIT]
# ScanNet scans themselves are not public: get them from the ScanNet authors under their terms.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
dest="${1:-$here/../shared/data}"
raw="https://raw.githubusercontent.com"
mkdir -p "$dest"
cd "$dest"

get() {  # get REPO COMMIT PATH OUT
  mkdir -p "$(dirname "$4")"
  [ -s "$4" ] && return 0
  curl -fsSL --retry 3 -o "$4.part" "$raw/$1/$2/$3" && mv "$4.part" "$4"
}

get_binary() {  # get_binary REPO COMMIT PATH OUT: get, following a Git LFS pointer to GitHub's media host
  get "$@" || return 1
  if head -c 64 "$4" | grep -q "^version https://git-lfs"; then
    rm -f "$4"
    curl -fsSL --retry 3 -o "$4.part" "https://media.githubusercontent.com/media/$1/$2/$3" && mv "$4.part" "$4"
  fi
}

echo "iTHOR rooms" >&2
for n in $(seq 1 30) $(seq 201 230) $(seq 301 330) $(seq 401 430); do
  get Kajiih/rl_ai2thor 5907c985 "dev/data/objects_metadata_samples/FloorPlan${n}_physics.json" "ithor/rooms/FloorPlan${n}_physics.json"
done

echo "rearrangement episodes" >&2
for split in train val test; do
  get allenai/ai2thor-rearrangement 7fcf881b "data/2023/${split}.pkl.gz" "ithor_rearrangement/${split}.pkl.gz"
  if [ ! -s "ithor_rearrangement/${split}.json.gz" ]; then
    python3 - "ithor_rearrangement/${split}.pkl.gz" "ithor_rearrangement/${split}.json.gz" <<'PY'
import gzip, json, pickle, sys
with gzip.open(sys.argv[1], "rb") as f:
    data = pickle.load(f)
with gzip.open(sys.argv[2] + ".part", "wt") as f:
    json.dump(data, f, default=float)
import os; os.replace(sys.argv[2] + ".part", sys.argv[2])
PY
  fi
done

echo "ProcTHOR houses and databases" >&2
for n in $(seq 0 19); do
  get zhiyuan-gao/procthor 7f073e665088a96b4b80c268d924d108cd127e0b "procthor/houses_20/house_${n}.json" "procthor/houses/procthor_houses_20_house_${n}.json"
done
for n in 0 8 9 10 11 12; do
  get zhiyuan-gao/procthor 7f073e665088a96b4b80c268d924d108cd127e0b "procthor/klbr/house_${n}.json" "procthor/houses/procthor_klbr_house_${n}.json"
done
get zhiyuan-gao/procthor 9c1e5eb02feb6b2218daed16c4615e7368592d7d "house_100.json" "procthor/houses/house_100.json"
for db in asset-database receptacles placement-annotations object-groups; do
  get allenai/procthor 53d5bd4c "procthor/databases/${db}.json" "procthor/${db}.json"
done

echo "ALFRED navigation grids" >&2
for n in $(seq 1 30) $(seq 201 230) $(seq 301 330) $(seq 401 430); do
  for kind in objects openable; do
    get askforalfred/alfred f91f4c0c "gen/layouts/FloorPlan${n}-${kind}.json" "alfred_layouts/FloorPlan${n}-${kind}.json" || true
  done
  if get askforalfred/alfred f91f4c0c "gen/layouts/FloorPlan${n}-layout.npy" "alfred_layouts/FloorPlan${n}-layout.npy"; then
    python3 - "alfred_layouts/FloorPlan${n}-layout.npy" "alfred_layouts/FloorPlan${n}-layout.json" <<'PY'
import json, sys
import numpy as np
pts = np.load(sys.argv[1])
with open(sys.argv[2], "w") as f:
    json.dump({"grid_size_m": 0.25, "reachable_xz": [[float(x), float(z)] for x, z in pts[:, :2]]}, f)
PY
  fi
done

echo "ScanNet metadata" >&2
get daveredrum/ScanRefer 9d748305 "data/scannet/meta_data/scannetv2-labels.combined.tsv" "scannet_meta/scanrefer/scannetv2-labels.combined.tsv"
for f in scannetv2_train.txt scannetv2_val.txt scans_axis_alignment_matrices.json; do
  get referit3d/referit3d 725a5d31 "referit3d/data/${f}" "scannet_meta/referit3d/${f}" || echo "  (could not fetch ${f}; see data/README.md)" >&2
done
echo "Housekeep episodes and human votes" >&2
# The episode files keep their content; the names get their split: val/Ihlen_1_int.json.gz ->
# housekeep/episodes/val_Ihlen_1_int.json.gz (the test split's houses are not fetched).
hk=data/datasets/cos_eor_v11_pruned
for f in train/Benevolence_2_int train/Pomaria_0_int train/Pomaria_2_int val/Ihlen_1_int val/Merom_1_int; do
  out="housekeep/episodes/${f%%/*}_${f#*/}.json.gz"
  if get_binary yashkant/housekeep ff57c791 "$hk/$f.json.gz" "$out" && ! gzip -t "$out" 2>/dev/null; then
    echo "  ($out is not a gzip file: removed)" >&2
    rm -f "$out"
  fi
done
get yashkant/housekeep ff57c791 LICENSE housekeep/LICENSE || true
amt=cos_eor/scripts/orm/amt_data
for f in data.npy objects.txt room_recep.txt splits.yaml; do
  if [ "$f" = data.npy ]; then get_binary yashkant/housekeep ff57c791 "$amt/$f" "housekeep/amt_data/$f" || true
  else get yashkant/housekeep ff57c791 "$amt/$f" "housekeep/amt_data/$f" || true; fi
done
# The votes per object of the train and val splits, in the JSON csg-eval orr reads (numpy is needed
# when data.npy is a pickled dict, as Housekeep's data_reader.py reads it).
if [ ! -s housekeep/human/orm_votes_trainval.json ] && [ -s housekeep/amt_data/data.npy ] \
  && [ -s housekeep/amt_data/splits.yaml ]; then
  python3 "$here/scripts/housekeep-orm-votes.py" housekeep/amt_data housekeep/human/orm_votes_trainval.json \
    || echo "  (could not convert the ORM votes; see scripts/housekeep-orm-votes.py)" >&2
fi
echo "data in $dest" >&2
