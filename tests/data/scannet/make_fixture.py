#!/usr/bin/env python3
"""Writes the tiny ScanNet scan fixture of libcsg's ScanNet importer tests.

No real ScanNet scan may be shipped, so this script makes one in exactly ScanNet's export
formats (ScanNet README / BenchmarkScripts):

  scene0999_00/scene0999_00_vh_clean_2.ply               binary_little_endian 1.0 mesh:
      vertex x y z (float) red green blue alpha (uchar); face list (uchar count, int indices)
  scene0999_00/scene0999_00_vh_clean_2.0.010000.segs.json  {"params", "sceneId", "segIndices"}
  scene0999_00/scene0999_00.aggregation.json               {"sceneId", "appId", "segGroups", "segmentsFile"}
  scene0999_00/scene0999_00.txt                            axisAlignment = 16 numbers, sceneType = ...
  scannetv2-labels.fixture.tsv                             the label map's 17 columns, 7 hand-written rows, CRLF

The scene is authored in the *aligned* frame (metres, z up): a floor slab, a table (top +
pedestal), a cup on the table, an office chair (seat + back), a nightstand with books on it,
and a small unannotated box (a segment no instance uses). Every part is an axis-aligned box:
8 vertices, 12 triangles and one over-segmentation segment. The stored vertices are in the
*raw* scan frame, raw = A^-1 * aligned, with A the non-identity axisAlignment written to the
.txt (rotation by atan2(0.6, 0.8) about z, then a translation), so an importer that forgets the
alignment, or applies it after taking boxes, gets different boxes.

tests/unit/io/test_scannet.cpp repeats the PARTS table below and computes the expected
centroids and boxes from it independently of the importer.

Python 3 standard library only; the output is byte-for-byte deterministic. Run from anywhere:
    python3 tests/data/scannet/make_fixture.py
"""
import json
import os
import struct

SCAN = "scene0999_00"
HERE = os.path.dirname(os.path.abspath(__file__))

# Row-major 4x4: aligned = A * raw. c = 0.8, s = 0.6 are exact in decimal, so A^-1 = [R^T, -R^T t].
A = [0.8, -0.6, 0.0, -2.5,
     0.6, 0.8, 0.0, 1.25,
     0.0, 0.0, 1.0, 0.1,
     0.0, 0.0, 0.0, 1.0]

# (segment id, objectId or None, (lo), (hi)) in the aligned frame. Segment ids are arbitrary
# and non-contiguous, as in ScanNet; the parts are listed out of object order on purpose.
PARTS = [
    (92, 1, (1.50, 1.30, 0.00), (1.70, 1.50, 0.70)),   # table pedestal
    (3, 0, (0.00, 0.00, -0.05), (2.00, 3.00, 0.00)),   # floor, west half
    (35, 2, (1.40, 1.20, 0.75), (1.48, 1.28, 0.85)),   # cup
    (14, 0, (2.00, 0.00, -0.05), (4.00, 3.00, 0.00)),  # floor, east half
    (65, 1, (1.00, 1.00, 0.70), (2.20, 1.80, 0.75)),   # table top
    (89, 3, (2.50, 1.00, 0.00), (3.00, 1.50, 0.45)),   # chair seat
    (323, None, (0.20, 2.50, 0.00), (0.40, 2.70, 0.30)),  # unannotated clutter
    (79, 3, (2.95, 1.00, 0.45), (3.00, 1.50, 0.95)),   # chair back
    (15, 4, (3.30, 2.20, 0.00), (3.80, 2.70, 0.55)),   # nightstand
    (41, 5, (3.40, 2.30, 0.55), (3.60, 2.55, 0.60)),   # books
]

# objectId -> raw label (what annotators typed; the label map turns "books" into "book").
LABELS = {0: "floor", 1: "table", 2: "cup", 3: "office chair", 4: "nightstand", 5: "books"}

COLORS = {0: (128, 128, 128), 1: (139, 90, 43), 2: (250, 250, 250), 3: (30, 30, 160),
          4: (160, 120, 60), 5: (200, 30, 30), None: (0, 200, 0)}

# The label map's 17 header columns and hand-written rows for the fixture's labels. Only the
# columns the importer reads carry values (raw_category, category, nyu40id, nyu40class); ids and
# counts are the fixture's own, and nothing is copied from ScanNet's (CC BY-NC-SA) map.
TSV_HEADER = ["id", "raw_category", "category", "count", "nyu40id", "eigen13id", "nyuClass", "nyu40class",
              "eigen13class", "ModelNet40", "ModelNet10", "ShapeNetCore55", "synsetoffset", "wnsynsetid",
              "wnsynsetkey", "mpcat40", "mpcat40index"]
TSV_ROWS = [
    # id, raw_category, category, count, nyu40id, nyu40class
    ("1", "floor", "floor", "1", "2", "floor"),
    ("2", "table", "table", "1", "7", "table"),
    ("3", "cup", "cup", "1", "40", "otherprop"),
    ("4", "office chair", "office chair", "1", "5", "chair"),
    ("5", "nightstand", "nightstand", "1", "32", "night stand"),
    ("6", "books", "book", "1", "23", "books"),
    ("7", "chair", "chair", "0", "5", "chair"),
]

TSV_V1_HEADER = ["id", "category", "count", "nyuId", "nyu40id", "eigen13id", "nyuClass", "nyu40class", "eigen13class",
                 "ModelNet40", "ModelNet10", "ShapeNetCore55", "synsetoffset", "wnsynsetid", "wnsynsetkey"]
TSV_V1_ROWS = [
    # id, category (the raw label), count, nyuId, nyu40id, eigen13id, nyuClass, nyu40class
    ("1", "floor", "1", "11", "2", "5", "floor", "floor"),
    ("2", "table", "1", "19", "7", "9", "table", "table"),
    ("3", "coffee table with drawers", "0"),  # no NYU mapping: the ids and classes are empty
    ("4", "cup", "1", "35", "40", "7", "cup", "otherprop"),
    ("5", "office chair", "1", "5", "5", "4", "chair", "chair"),
    ("6", "nightstand", "1", "158", "32", "6", "night stand", "night stand"),
    ("7", "books", "1", "1", "23", "2", "book", "books"),
    ("8", "sock pile", "0", "", "", "", "", ""),
]


def inverse_apply(p):
    """raw = R^T (p - t) for the rigid A above."""
    d = [p[0] - A[3], p[1] - A[7], p[2] - A[11]]
    return (A[0] * d[0] + A[4] * d[1] + A[8] * d[2],
            A[1] * d[0] + A[5] * d[1] + A[9] * d[2],
            A[2] * d[0] + A[6] * d[1] + A[10] * d[2])


def box_mesh(lo, hi):
    """8 corners (index bit 0 = x, bit 1 = y, bit 2 = z picks hi) and 12 outward triangles."""
    corners = [(hi[0] if i & 1 else lo[0], hi[1] if i & 2 else lo[1], hi[2] if i & 4 else lo[2]) for i in range(8)]
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    tris = []
    for a, b, c, d in quads:
        tris += [(a, b, c), (a, c, d)]
    return corners, tris


def main():
    scan_dir = os.path.join(HERE, SCAN)
    os.makedirs(scan_dir, exist_ok=True)

    vertices, faces, seg_indices = [], [], []
    for seg, obj, lo, hi in PARTS:
        corners, tris = box_mesh(lo, hi)
        base = len(vertices)
        for c in corners:
            vertices.append((inverse_apply(c), COLORS[obj]))
            seg_indices.append(seg)
        faces += [(base + a, base + b, base + c) for a, b, c in tris]

    header = ("ply\n"
              "format binary_little_endian 1.0\n"
              "comment libcsg test fixture, made by tests/data/scannet/make_fixture.py\n"
              f"element vertex {len(vertices)}\n"
              "property float x\nproperty float y\nproperty float z\n"
              "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n"
              f"element face {len(faces)}\n"
              "property list uchar int vertex_indices\n"
              "end_header\n")
    body = bytearray(header.encode("ascii"))
    for (x, y, z), (r, g, b) in vertices:
        body += struct.pack("<fffBBBB", x, y, z, r, g, b, 255)
    for f in faces:
        body += struct.pack("<Biii", 3, *f)
    with open(os.path.join(scan_dir, f"{SCAN}_vh_clean_2.ply"), "wb") as fh:
        fh.write(bytes(body))

    segs = {
        "params": {"kThresh": "0.0001", "segMinVerts": "20", "minPoints": "750", "maxPoints": "5000",
                   "thinThresh": "0.05", "flatThresh": "0.001", "minLength": "0.02", "maxLength": "1"},
        "sceneId": SCAN,
        "segIndices": seg_indices,
    }
    with open(os.path.join(scan_dir, f"{SCAN}_vh_clean_2.0.010000.segs.json"), "w", newline="\n") as fh:
        json.dump(segs, fh)

    groups = []
    for obj in sorted(LABELS):
        segments = [seg for seg, o, _, _ in PARTS if o == obj]
        groups.append({"id": obj, "objectId": obj, "segments": segments, "label": LABELS[obj]})
    agg = {"sceneId": f"scannet.{SCAN}", "appId": "Aggregator.v2", "segGroups": groups,
           "segmentsFile": f"scannet.{SCAN}_vh_clean_2.0.010000.segs.json"}
    with open(os.path.join(scan_dir, f"{SCAN}.aggregation.json"), "w", newline="\n") as fh:
        json.dump(agg, fh, indent=1)

    def num(v):
        return ("%.6f" % v)

    info = [
        "axisAlignment = " + " ".join(num(v) for v in A),
        "colorHeight = 968",
        "colorWidth = 1296",
        "depthHeight = 480",
        "depthWidth = 640",
        "fx_color = 1170.187988",
        "fx_depth = 571.623718",
        "numColorFrames = 0",
        "numDepthFrames = 0",
        "sceneType = Living room / Lounge",
    ]
    with open(os.path.join(scan_dir, f"{SCAN}.txt"), "w", newline="\n") as fh:
        fh.write("\r\n".join(info) + "\r\n")

    with open(os.path.join(HERE, "scannetv2-labels.fixture.tsv"), "w", newline="") as fh:
        fh.write("\t".join(TSV_HEADER) + "\r\n")
        for rid, raw, cat, count, nyu40id, nyu40class in TSV_ROWS:
            fields = [rid, raw, cat, count, nyu40id, "", "", nyu40class] + [""] * (len(TSV_HEADER) - 8)
            fh.write("\t".join(fields) + "\r\n")

    # The same labels in the shape of ScanNet v1's map (scannet-labels.combined.tsv, 2017 release):
    # no raw_category column, the annotators' label in `category`, and, as in the real map, rows
    # whose NYU ids and classes are empty (labels no NYU class was assigned to). Hand-written
    # rows again, nothing copied from the real map.
    with open(os.path.join(HERE, "scannet-labels.v1-fixture.tsv"), "w", newline="") as fh:
        fh.write("\t".join(TSV_V1_HEADER) + "\n")
        for row in TSV_V1_ROWS:
            fh.write("\t".join(row + ("",) * (len(TSV_V1_HEADER) - len(row))) + "\n")


if __name__ == "__main__":
    main()
