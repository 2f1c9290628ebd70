#!/usr/bin/env python3
"""Writes the bad-input catalogue (tests/data/bad/): malformed inputs of every format libcsg reads
and catalogue.json, the manifest tests/functional/test_bad_inputs.cpp walks.

Every file is derived from small handmade documents written here or from the project's own
fixture tests/data/scannet/scene0999_00; nothing comes from ../shared. Binary inputs that cannot be
committed as text (csg-vectors and csg-model files) are described by a "generate" recipe and made
by the test itself in a temporary folder.

Manifest entry: file (relative to this folder, or the name of a generated file), tool (a csg-*
tool, or "lib:<loader>" for a format no tool reads yet), args ({file} = the input, {dir} = this
folder), exit (expected exit code = csg::ErrorCode), message (substrings the error must contain:
the file name, the field, the problem).

Run: python3 tests/data/bad/make-catalogue.py   (rewrites every file; deterministic)
"""
import copy
import json
import os
import shutil
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
FIXTURE = os.path.join(HERE, "..", "scannet")
entries = []


def write(rel, data):
    path = os.path.join(HERE, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode("utf-8"))


def add(rel, tool, args, code, message, data=None, generate=None):
    if data is not None:
        write(rel, data)
    e = {"file": rel, "tool": tool, "args": args, "exit": code, "message": message}
    if generate:
        e["generate"] = generate
    entries.append(e)


def dumps(doc):
    return json.dumps(doc, indent=1) + "\n"


# ---- csg-scene ------------------------------------------------------------------------------
GOOD = {
    "header": {"format": "csg-scene", "version": 1},
    "rooms": [{"id": "kitchen", "type": "kitchen", "polygon": [[-2, -2], [3, -2], [3, 3], [-2, 3]]}],
    "objects": [
        {"id": "table", "category": "DiningTable", "role": "stationary", "room": "kitchen",
         "box": {"center": [0, 0, 0.4], "size": [1, 1, 0.8]}},
        {"id": "chair", "category": "Chair", "role": "stationary", "room": "kitchen",
         "box": {"center": [0.8, 0, 0.45], "size": [0.4, 0.4, 0.9]}},
        {"id": "mug", "category": "Mug", "role": "movable", "parent": "table", "relation": "on", "room": "kitchen",
         "box": {"center": [0, 0, 0.85], "size": [0.1, 0.1, 0.1]}},
    ],
}


def scene(mutate):
    d = copy.deepcopy(GOOD)
    mutate(d)
    return d


def scene_entry(name, code, message, doc=None, text=None, args=("{file}",)):
    rel = "scene/" + name
    data = text if text is not None else dumps(doc)
    add(rel, "csg-build", list(args), code, [name] + message, data=data)


good_text = dumps(GOOD)
scene_entry("truncated.json", 4, ["syntax error"], text=good_text[: len(good_text) // 2])
scene_entry("empty-file.json", 4, ["malformed JSON", "empty"], text="")
scene_entry("not-json.json", 4, ["syntax error"], text="this is not JSON\n")
scene_entry("top-level-array.json", 10, ["not a known scene format", "--format"], text="[1, 2, 3]\n")
bad_utf8 = good_text.replace('"Chair"', '"Ch\udcffair"').encode("utf-8", "surrogateescape")
scene_entry("non-utf8.json", 4, ["UTF-8"], text=bad_utf8)
# Without a header a document is not recognised as csg-scene (it looks like a ProcTHOR house).
scene_entry("no-header.json", 2, ["ProcTHOR house", "--asset-db"], doc=scene(lambda d: d.pop("header")))
scene_entry("no-header-forced.json", 6, ["header", "not a csg-scene file"], doc=scene(lambda d: d.pop("header")),
            args=("--format", "csg-scene", "{file}"))
scene_entry("other-format.json", 6, ["header.format", "csg-graph"],
            doc=scene(lambda d: d["header"].update(format="csg-graph")), args=("--format", "csg-scene", "{file}"))
scene_entry("newer-version.json", 6, ["header.version", "upgrade"], doc=scene(lambda d: d["header"].update(version=2)))
scene_entry("version-string.json", 4, ["header.version", "got a string"],
            doc=scene(lambda d: d["header"].update(version="1")))
scene_entry("units-cm.json", 5, ["header.units", "cm"], doc=scene(lambda d: d["header"].update(units="cm")))
scene_entry("objects-object.json", 4, ["objects", "expected an array"], doc=scene(lambda d: d.update(objects={})))
scene_entry("size-string.json", 4, ["objects[0].box.size", "got a string"],
            doc=scene(lambda d: d["objects"][0]["box"].update(size="big")))
scene_entry("size-two-numbers.json", 4, ["objects[0].box.size", "3 numbers"],
            doc=scene(lambda d: d["objects"][0]["box"].update(size=[1, 1])))
scene_entry("center-nan-string.json", 4, ["objects[1].box.center[0]", "got a string"],
            doc=scene(lambda d: d["objects"][1]["box"].update(center=["NaN", 0, 0])))
scene_entry("center-inf-literal.json", 5, ["1e400"],
            text=dumps(scene(lambda d: d["objects"][1]["box"].update(center=["@INF@", 0, 0.45]))).replace('"@INF@"', "1e400"))
scene_entry("center-1e308.json", 5, ["objects[1].box.center", "beyond 1e5 m"],
            doc=scene(lambda d: d["objects"][1]["box"].update(center=[1e308, 0, 0.45])))
scene_entry("position-huge.json", 5, ["objects[2].position"],
            doc=scene(lambda d: d["objects"][2].update(position=[0, -1e300, 0.8])))
scene_entry("negative-size.json", 5, ["objects[0].box.size", ">= 0"],
            doc=scene(lambda d: d["objects"][0]["box"].update(size=[1, -1, 0.8])))
scene_entry("yaw-string.json", 4, ["objects[0].yaw", "got a string"], doc=scene(lambda d: d["objects"][0].update(yaw="north")))
scene_entry("duplicate-object-id.json", 5, ["objects[1].id", "duplicate", "table"],
            doc=scene(lambda d: d["objects"][1].update(id="table")))
scene_entry("missing-object-id.json", 4, ["objects[1]", "id"], doc=scene(lambda d: d["objects"][1].pop("id")))
scene_entry("empty-object-id.json", 5, ["objects[1].id", "empty"], doc=scene(lambda d: d["objects"][1].update(id="")))
scene_entry("empty-category.json", 5, ["objects[0].category", "empty"],
            doc=scene(lambda d: d["objects"][0].update(category="")))
scene_entry("bad-role.json", 5, ["objects[0].role", "'stationary' or 'movable'"], doc=scene(lambda d: d["objects"][0].update(role="floating")))
scene_entry("missing-parent.json", 5, ["objects[2].parent", "sideboard", "does not exist"],
            doc=scene(lambda d: d["objects"][2].update(parent="sideboard")))
scene_entry("self-parent.json", 5, ["objects[2].parent", "own parent"], doc=scene(lambda d: d["objects"][2].update(parent="mug")))


def cycle(d):
    d["objects"][0].update(parent="chair", relation="on")
    d["objects"][1].update(parent="table", relation="on")


scene_entry("parent-cycle.json", 5, [".parent", "cycle"], doc=scene(cycle))
scene_entry("parent-without-relation.json", 4, ["objects[2].relation", "missing"], doc=scene(lambda d: d["objects"][2].pop("relation")))
scene_entry("bad-relation.json", 5, ["objects[2].relation", "'on' or 'in'"],
            doc=scene(lambda d: d["objects"][2].update(relation="under")))
scene_entry("unknown-room.json", 5, ["objects[0].room", "garage", "does not exist"],
            doc=scene(lambda d: d["objects"][0].update(room="garage")))
scene_entry("duplicate-room.json", 5, ["rooms[1].id", "duplicate"], doc=scene(lambda d: d["rooms"].append(copy.deepcopy(d["rooms"][0]))))
scene_entry("polygon-two-vertices.json", 5, ["rooms[0].polygon", "3 vertices"],
            doc=scene(lambda d: d["rooms"][0].update(polygon=[[0, 0], [1, 0]])))
scene_entry("robot-position-string.json", 4, ["robot.position", "got a string"],
            doc=scene(lambda d: d.update(robot={"position": "door"})))
scene_entry("id-too-long.json", 7, ["objects[0].id", "65536"], doc=scene(lambda d: d["objects"][0].update(id="x" * 70000)))
scene_entry("empty-scene.json", 5, ["objects", "no objects"], doc=scene(lambda d: d.update(objects=[])))
scene_entry("no-stationary-item.json", 5, ["objects", "no stationary item"],
            doc=scene(lambda d: d.update(objects=[{"id": "mug", "category": "Mug", "role": "movable",
                                                   "box": {"center": [0, 0, 0.05], "size": [0.1, 0.1, 0.1]}}])))

# ---- AI2-THOR metadata (iTHOR rooms) ---------------------------------------------------------


def thor_object(oid, otype, center, size, pickupable=False, parents=None):
    c = {"x": center[0], "y": center[1], "z": center[2]}
    return {"objectId": oid, "objectType": otype, "name": otype + "_a1", "position": dict(c),
            "rotation": {"x": 0, "y": 0, "z": 0},
            "axisAlignedBoundingBox": {"center": c, "size": {"x": size[0], "y": size[1], "z": size[2]}},
            "pickupable": pickupable, "openable": False, "isOpen": False, "parentReceptacles": parents}


def ithor_room():
    return [thor_object("Floor|+00.00|+00.00|+00.00", "Floor", [0, 0, 0], [6, 0.02, 6]),
            thor_object("CounterTop|+01.00|+00.45|+00.00", "CounterTop", [1, 0.45, 0], [2, 0.9, 0.6],
                        parents=["Floor|+00.00|+00.00|+00.00"]),
            thor_object("Mug|+01.00|+00.95|+00.00", "Mug", [1, 0.95, 0], [0.1, 0.1, 0.1], pickupable=True,
                        parents=["CounterTop|+01.00|+00.45|+00.00"])]


def ithor_entry(name, code, message, objs=None, text=None):
    rel = "ithor/" + name
    add(rel, "csg-build", ["--format", "ithor", "{file}"], code, [name] + message,
        data=text if text is not None else dumps(objs))


r = ithor_room()
r[2]["objectId"] = r[1]["objectId"]
ithor_entry("FloorPlan1_duplicate-id_physics.json", 5, ["objectId", "duplicate"], r)
r = ithor_room()
r[2]["parentReceptacles"] = ["Shelf|+09.00|+00.00|+00.00"]
ithor_entry("FloorPlan2_unknown-parent_physics.json", 5, ["[2].parentReceptacles[0]", "Shelf|+09.00"], r)
r = ithor_room()
r[1]["axisAlignedBoundingBox"]["size"]["y"] = -0.9
ithor_entry("FloorPlan3_negative-size_physics.json", 5, ["[1].axisAlignedBoundingBox.size"], r)
r = ithor_room()
r[2]["position"]["x"] = "1.0"
ithor_entry("FloorPlan4_position-string_physics.json", 4, ["[2].position.x", "got a string"], r)
ithor_entry("FloorPlan5_number_physics.json", 4, ["expected"], text="42\n")
r = ithor_room()
r[1]["axisAlignedBoundingBox"]["center"]["z"] = 1e308
ithor_entry("FloorPlan6_huge-center_physics.json", 5, ["box.center", "beyond 1e5 m"], r)

# ---- ProcTHOR houses + asset database --------------------------------------------------------
DB = {"Dresser": [{"assetId": "Dresser_1", "objectType": "Dresser", "primaryProperty": "Moveable",
                   "boundingBox": {"x": 2.0, "y": 0.8, "z": 0.5}, "secondaryProperties": ["Receptacle", "CanOpen"]}],
      "ToiletPaper": [{"assetId": "TP_1", "objectType": "ToiletPaper", "primaryProperty": "CanPickup",
                       "boundingBox": {"x": 0.1, "y": 0.12, "z": 0.1}}]}
write("procthor/asset-database.json", dumps(DB))


def house(objects, rooms=None):
    return {"rooms": rooms if rooms is not None else [
        {"id": "room|1", "roomType": "Bedroom",
         "floorPolygon": [{"x": 0, "y": 0, "z": 0}, {"x": 4, "y": 0, "z": 0}, {"x": 4, "y": 0, "z": 3}, {"x": 0, "y": 0, "z": 3}]}],
        "objects": objects}


def pobj(oid, asset, x, z, children=None):
    o = {"id": oid, "assetId": asset, "position": {"x": x, "y": 0.4, "z": z}, "rotation": {"x": 0, "y": 0, "z": 0}}
    if children:
        o["children"] = children
    return o


def procthor_entry(name, code, message, doc=None, text=None, db="{dir}/procthor/asset-database.json", named=True):
    rel = "procthor/" + name
    add(rel, "csg-build", ["--format", "procthor", "--asset-db", db, "{file}"], code, ([name] if named else []) + message,
        data=text if text is not None else dumps(doc))


procthor_entry("house_unknown-asset.json", 5, ["objects[0].children[0].assetId", "Lamp_9"],
               house([pobj("d", "Dresser_1", 1, 1, [pobj("l", "Lamp_9", 1, 1)])]))
procthor_entry("house_one-vertex-room.json", 5, ["rooms[0]", "floorPolygon"],
               house([], rooms=[{"id": "room|1", "roomType": "Bedroom", "floorPolygon": [{"x": 0, "y": 0, "z": 0}]}]))
procthor_entry("house_objects-number.json", 4, ["objects", "expected an array"], {"rooms": [], "objects": 3})
procthor_entry("house_position-null.json", 4, ["objects[0].position"], house([dict(pobj("d", "Dresser_1", 1, 1), position=None)]))
procthor_entry("house_duplicate-id.json", 5, ["objects[1]", "duplicate"],
               house([pobj("d", "Dresser_1", 1, 1), pobj("d", "Dresser_1", 3, 1)]))
procthor_entry("house_outside-every-room.json", 5, ["objects[0]", "room"], house([pobj("d", "Dresser_1", 40, 40)]))
bad_db = copy.deepcopy(DB)
bad_db["Dresser"][0]["boundingBox"] = "2x0.8x0.5"
write("procthor/asset-database-bad.json", dumps(bad_db))
procthor_entry("house_ok-for-bad-db.json", 4, ["asset-database-bad.json", "Dresser[0].boundingBox", "got a string"],
               house([pobj("d", "Dresser_1", 1, 1)]), db="{dir}/procthor/asset-database-bad.json",
               named=False)  # the error is in the database, and names it

# ---- rearrangement episodes (base rooms: rearrangement/rooms/) ----------------------------------
write("rearrangement/rooms/FloorPlan1_physics.json", dumps(ithor_room()))


def pose(name, x, y, z, yaw=0):
    return {"name": name, "position": {"x": x, "y": y, "z": z}, "rotation": {"x": 0, "y": yaw, "z": 0}}


def rearr_entry(name, code, message, doc=None, text=None):
    rel = "rearrangement/" + name
    add(rel, "csg-build", ["--format", "rearrangement", "--ithor-rooms", "{dir}/rearrangement/rooms", "{file}"], code,
        [name] + message, data=text if text is not None else dumps(doc))


rearr_entry("val-position-string.json", 4, ["FloorPlan1[0].starting_poses[0].position.x", "got a string"],
            {"FloorPlan1": [{"starting_poses": [dict(pose("Mug_a1", 1, 0.95, 0), position={"x": "1", "y": 0.95, "z": 0})],
                             "target_poses": [pose("Mug_a1", 1.5, 0.95, 0)]}]})
rearr_entry("val-unknown-object.json", 5, ["Teapot_zz"],
            {"FloorPlan1": [{"starting_poses": [pose("Teapot_zz", 1, 0.95, 0)], "target_poses": [pose("Teapot_zz", 1, 0.95, 0)]}]})
rearr_entry("val-list.json", 4, ["expected an object"], text="[]\n")
rearr_entry("val-missing-target.json", 4, ["FloorPlan1[0]", "target_poses"],
            {"FloorPlan1": [{"starting_poses": [pose("Mug_a1", 1, 0.95, 0)]}]})

# ---- ScanNet scans (copies of the fixture scene0999_00 with one file broken) --------------------
LABELS = "{dir}/../scannet/scannetv2-labels.fixture.tsv"


def scan(scan_id, code, message, mutate):
    src = os.path.join(FIXTURE, "scene0999_00")
    dst = os.path.join(HERE, "scannet", scan_id)
    if os.path.isdir(dst):
        shutil.rmtree(dst)
    os.makedirs(dst)
    files = {}
    for f in os.listdir(src):
        with open(os.path.join(src, f), "rb") as fh:
            files[f.replace("scene0999_00", scan_id)] = fh.read()
    mutate(files, scan_id)
    for name, data in files.items():
        if data is not None:
            write(os.path.join("scannet", scan_id, name), data)
    add("scannet/" + scan_id, "csg-build", ["--format", "scannet", "--scannet-labels", LABELS, "{file}"], code, message)


def agg(files, s):
    return json.loads(files[s + ".aggregation.json"])


def set_json(files, name, doc):
    files[name] = dumps(doc).encode()


def m_segs_short(files, s):
    n = s + "_vh_clean_2.0.010000.segs.json"
    d = json.loads(files[n])
    d["segIndices"] = d["segIndices"][:-5]
    set_json(files, n, d)


def m_unknown_segment(files, s):
    d = agg(files, s)
    d["segGroups"][1]["segments"].append(777777)
    set_json(files, s + ".aggregation.json", d)


def m_seggroups_object(files, s):
    d = agg(files, s)
    d["segGroups"] = {"0": d["segGroups"][0]}
    set_json(files, s + ".aggregation.json", d)


def m_duplicate_object(files, s):
    d = agg(files, s)
    d["segGroups"][2]["objectId"] = 1
    set_json(files, s + ".aggregation.json", d)


def ply_header(files, s, vertex_count):
    n = s + "_vh_clean_2.ply"
    data = files[n]
    head, _, body = data.partition(b"end_header\n")
    head = head.replace(b"element vertex 80", b"element vertex " + str(vertex_count).encode())
    files[n] = head + b"end_header\n" + body


def m_ply_huge(files, s):
    ply_header(files, s, 10**12)


def m_ply_truncated(files, s):
    n = s + "_vh_clean_2.ply"
    files[n] = files[n][: len(files[n]) // 2]


def m_ply_nan(files, s):
    n = s + "_vh_clean_2.ply"
    data = files[n]
    at = data.index(b"end_header\n") + len(b"end_header\n")
    files[n] = data[:at] + struct.pack("<f", float("nan")) + data[at + 4:]


def m_ply_no_magic(files, s):
    n = s + "_vh_clean_2.ply"
    files[n] = b"plx" + files[n][3:]


def m_no_ply(files, s):
    files[s + "_vh_clean_2.ply"] = None


def m_bad_alignment(files, s):
    files[s + ".txt"] = b"axisAlignment = 1 0 0 0 0 1 0 0 0 0 1\nsceneType = Kitchen\n"


def m_segs_string(files, s):
    n = s + "_vh_clean_2.0.010000.segs.json"
    d = json.loads(files[n])
    d["segIndices"][3] = "92"
    set_json(files, n, d)


scan("scene0901_00", 5, ["scene0901_00_vh_clean_2.0.010000.segs.json", "segIndices", "vertices"], m_segs_short)
scan("scene0902_00", 5, ["scene0902_00.aggregation.json", "segGroups[1].segments", "777777"], m_unknown_segment)
scan("scene0903_00", 4, ["scene0903_00.aggregation.json", "segGroups", "expected an array"], m_seggroups_object)
scan("scene0904_00", 5, ["scene0904_00.aggregation.json", "segGroups[2].objectId", "duplicate"], m_duplicate_object)
scan("scene0905_00", 7, ["scene0905_00_vh_clean_2.ply", "element vertex", "1000000000000"], m_ply_huge)
scan("scene0906_00", 4, ["scene0906_00_vh_clean_2.ply", "truncated"], m_ply_truncated)
scan("scene0907_00", 5, ["scene0907_00_vh_clean_2.ply", "vertex[0].x", "finite"], m_ply_nan)
scan("scene0908_00", 4, ["scene0908_00_vh_clean_2.ply", "ply"], m_ply_no_magic)
scan("scene0909_00", 3, ["scene0909_00_vh_clean_2.ply"], m_no_ply)
scan("scene0910_00", 4, ["scene0910_00.txt", "axisAlignment", "16"], m_bad_alignment)
scan("scene0911_00", 4, ["scene0911_00_vh_clean_2.0.010000.segs.json", "segIndices[3]", "got a string"], m_segs_string)

# ---- JSON Lines of ProcTHOR houses (one house per line; the asset database of procthor/) ----------
GOOD_HOUSE = house([pobj("d", "Dresser_1", 1, 1, [pobj("tp", "TP_1", 1, 1)])])


def jsonl_entry(name, code, message, lines, extra=()):
    rel = "jsonl/" + name
    add(rel, "csg-build", list(extra) + ["--asset-db", "{dir}/procthor/asset-database.json", "{file}"], code,
        message, data="".join(line + "\n" for line in lines))


bad_house = copy.deepcopy(GOOD_HOUSE)
bad_house["objects"][0]["position"]["x"] = "1.0"
# In a batch only the bad house fails: exit 1, the other house is built.
jsonl_entry("bad-line.jsonl", 1, ["bad-line.jsonl:2", "objects[0].position.x", "got a string", "1 of 2 inputs failed"],
            [json.dumps(GOOD_HOUSE), json.dumps(bad_house)])
jsonl_entry("bad-line-fail-fast.jsonl", 4, ["bad-line-fail-fast.jsonl:2", "objects[0].position.x", "got a string"],
            [json.dumps(GOOD_HOUSE), json.dumps(bad_house)], extra=["--fail-fast"])
jsonl_entry("truncated-line.jsonl", 4, ["truncated-line.jsonl:1", "malformed JSON"], [json.dumps(GOOD_HOUSE)[:60]])
no_type = house([pobj("d", "Dresser_1", 1, 1, [pobj("x", "0123456789abcdef0123456789abcdef", 1, 1)])])
jsonl_entry("unknown-asset-no-type.jsonl", 5,
            ["unknown-asset-no-type.jsonl:1", "objects[0].children[0].assetId", "no objectType"], [json.dumps(no_type)])

# ---- Spark-DSG graphs and label files ------------------------------------------------------------
O, P, R = ord("O") << 56, ord("p") << 56, ord("R") << 56


def dsg_node(nid, layer, attrs):
    return {"id": nid, "layer": layer, "partition": 0, "attributes": attrs}


def dsg_box(dims, centre):
    return {"type": "AABB", "dimensions": dims, "world_P_center": centre,
            "world_R_center": {"w": 1.0, "x": 0.0, "y": 0.0, "z": 0.0}}


DSG = {"SPARK_DSG_header": {"project_name": "main", "version": {"major": 1, "minor": 1, "patch": 3}},
       "directed": False, "multigraph": False,
       "layer_keys": [{"layer": 2, "partition": 0}, {"layer": 3, "partition": 0}, {"layer": 4, "partition": 0}],
       "metadata": {"labelspaces": {"_l2p0": [[1, "table"], [2, "mug"]], "_l4p0": [[0, "kitchen"]]}},
       "nodes": [dsg_node(P + 0, 3, {"type": "PlaceNodeAttributes", "position": [0, 0, 1]}),
                 dsg_node(P + 1, 3, {"type": "PlaceNodeAttributes", "position": [3, 0, 1]}),
                 dsg_node(P + 2, 3, {"type": "PlaceNodeAttributes", "position": [3, 3, 1]}),
                 dsg_node(R + 0, 4, {"type": "RoomNodeAttributes", "name": "kitchen", "position": [1.5, 1, 1.5],
                                     "semantic_label": 0}),
                 dsg_node(O + 0, 2, {"type": "ObjectNodeAttributes", "name": "table", "position": [2, 1, 0.4],
                                     "semantic_label": 1, "bounding_box": dsg_box([1, 1, 0.8], [2, 1, 0.4])}),
                 dsg_node(O + 1, 2, {"type": "ObjectNodeAttributes", "name": "mug", "position": [2, 1, 0.85],
                                     "semantic_label": 2, "bounding_box": dsg_box([0.1, 0.1, 0.1], [2, 1, 0.85])})],
       "edges": [{"source": R + 0, "target": P + k, "info": {"type": "EdgeAttributes"}} for k in range(3)] +
                [{"source": O + k, "target": P + 0, "info": {"type": "EdgeAttributes"}} for k in range(2)]}
write("spark_dsg/ok_dsg.json", dumps(DSG))


def dsg_entry(name, code, message, mutate):
    d = copy.deepcopy(DSG)
    mutate(d)
    add("spark_dsg/" + name, "csg-build", ["{file}"], code, [name] + message, data=dumps(d))


dsg_entry("no-objects-layer.json", 5, ["layer_keys", "no objects layer"],
          lambda d: d.update(layer_keys=[{"layer": 3, "partition": 0}, {"layer": 4, "partition": 0}]))
dsg_entry("no-layers.json", 4, ["layer_keys", "required field is missing"], lambda d: d.pop("layer_keys"))
dsg_entry("undeclared-layer.json", 5, ["nodes[0].layer", "not one of the graph's layers"],
          lambda d: d["nodes"][0].update(layer=7))
dsg_entry("negative-box.json", 5, ["nodes[4].attributes.bounding_box.dimensions", ">= 0"],
          lambda d: d["nodes"][4]["attributes"]["bounding_box"].update(dimensions=[1, -1, 0.8]))
dsg_entry("box-string.json", 4, ["nodes[5].attributes.bounding_box.dimensions", "expected an array of 3 numbers"],
          lambda d: d["nodes"][5]["attributes"]["bounding_box"].update(dimensions="0.1x0.1x0.1"))
dsg_entry("box-type.json", 5, ["nodes[4].attributes.bounding_box.type", "SPHERE"],
          lambda d: d["nodes"][4]["attributes"]["bounding_box"].update(type="SPHERE"))
dsg_entry("newer-major.json", 6, ["SPARK_DSG_header.version", "newer"],
          lambda d: d["SPARK_DSG_header"]["version"].update(major=2))


def labels_entry(name, code, message, text):
    add("spark_dsg/" + name, "csg-build", ["--labels", "{file}", "{dir}/spark_dsg/ok_dsg.json"], code, [name] + message,
        data=text)


labels_entry("labels-bad-line.yaml", 4, ["line 4.label", "not an integer"],
             "total_semantic_labels: 3\nlabel_names:\n  - {label: 1, name: table}\n  - {label: two, name: mug}\n")
labels_entry("labels-conflict.yaml", 5, ["line 3.label", "named twice"],
             "label_names:\n  - {label: 1, name: table}\n  - {label: 1, name: desk}\n")
labels_entry("labels-bad-line.csv", 4, ["line 3", "two comma-separated fields"], "label,name\n1,table\n2;mug\n")

# ---- knowledge base (no tool reads it alone yet: the test calls KnowledgeBase::load) -------------
KB = {"format": "csg-knowledge", "version": 1, "provenance": "bad-input catalogue",
      "categories": {"mug": {"aliases": ["coffee mug"], "location": "Kitchen counters.", "usage": "Drinking."},
                     "table": {"location": "Dining rooms.", "usage": "Eating at."}},
      "pairs": [{"a": "mug", "b": "table", "geometric": "On it.", "functional": "Drinks are served on it."}]}


def kb(name, code, message, mutate=None, text=None):
    d = copy.deepcopy(KB)
    if mutate:
        mutate(d)
    add("knowledge/" + name, "lib:knowledge", ["{file}"], code, [name] + message,
        data=text if text is not None else dumps(d))


kb("other-format.json", 6, ["format", "not a csg-knowledge file"], lambda d: d.update(format="csg-scene"))
kb("newer-version.json", 6, ["version", "upgrade"], lambda d: d.update(version=3))
kb("location-number.json", 4, ["categories.mug.location", "expected a string"],
   lambda d: d["categories"]["mug"].update(location=3))
kb("unknown-endpoint.json", 5, ["pairs[0]", "sofa"], lambda d: d["pairs"][0].update(b="sofa"))
kb("duplicate-alias.json", 5, ["categories.table.aliases[0]", "coffee mug"],
   lambda d: d["categories"]["table"].update(aliases=["coffee mug"]))
kb("empty-usage.json", 5, ["categories.table.usage", "empty"], lambda d: d["categories"]["table"].update(usage=""))
kb("non-utf8.json", 4, ["UTF-8"], text=dumps(KB).replace("Drinking.", "Drink\udce9ing.").encode("utf-8", "surrogateescape"))
kb("truncated.json", 4, ["syntax error"], text=dumps(KB)[:100])

# ---- csg-vectors (binary: generated by the test from a small table) ------------------------------
for name, gen, code, msg in [
        ("other-magic.csgv", "vectors:magic", 6, ["magic", "not a csg-vectors file"]),
        ("version-3.csgv", "vectors:version=3", 6, ["version", "make-vectors.sh"]),
        ("truncated.csgv", "vectors:truncate", 4, ["truncated"]),
        ("flipped-byte.csgv", "vectors:flip-body", 8, ["checksum"]),
        # The codes of a word are checked when it is first decoded: "mug" is the first word.
        ("flipped-code.csgv", "vectors:flip-code", 8, ["vectors[0]", "checksum mismatch"]),
        ("empty.csgv", "vectors:empty", 4, ["header", "truncated"])]:
    add("vectors/" + name, "csg-vectors", ["similar", "{file}", "mug"], code, [name] + msg, generate=gen)

# ---- csg-model weights (binary: generated by the test; no tool loads a model yet) ------------------
for name, gen, code, msg in [
        ("wrong-shape.csgm", "weights:shape", 5, ["tensors[0].shape", "the architecture needs"]),
        ("wrong-hash.csgm", "weights:flip-data", 8, ["trailer", "checksum mismatch"]),
        ("flipped-header.csgm", "weights:flip-header", 8, ["trailer", "checksum mismatch"]),
        ("version-9.csgm", "weights:version=9", 6, ["version", "format version 9"]),
        ("truncated.csgm", "weights:truncate", 4, ["trailer", "missing or damaged"]),
        ("huge-architecture.csgm", "weights:huge-architecture", 4, ["data", "for this architecture"]),
        ("not-a-model.csgm", "weights:magic", 6, ["magic", "not a csg-model weights file"])]:
    add("weights/" + name, "lib:load_model", ["{file}"], code, [name] + msg, generate=gen)

# ---- csg-localize (the shipped model, knowledge and vectors) --------------------------------------
GOOD_SCENE = dumps(scene(lambda d: None))
add("localize/unknown-target.json", "csg-localize", ["{file}", "-t", "zorblax"], 5,
    ["unknown-target.json", "target", "zorblax", "says nothing"], data=GOOD_SCENE)
add("localize/huge-coordinate.json", "csg-localize", ["{file}", "-t", "mug"], 5,
    ["huge-coordinate.json", "objects[0].box.center"],
    data=dumps(scene(lambda d: d["objects"][0]["box"].update(center=[0, 0, 1e308]))))
add("localize/list-bad-scene.jsonl", "csg-localize", ["{file}", "-t", "mug"], 4,
    ["list-bad-scene.jsonl", "line 1.scene", "expected an object"], data='{"scene": 5}\n')
add("localize/list-bad-robot.jsonl", "csg-localize", ["{file}", "-t", "mug"], 4,
    ["list-bad-robot.jsonl", "line 1.robot", "expected [x, y]"], data='{"scene": "unknown-target.json", "robot": [1]}\n')

# ---- WordNet database folders (csg-localize --wordnet; handmade, not WordNet data) ---------------
def wordnet_files(synsets, exceptions="gizmos gizmo\n", header="  1 WordNet-format test database (handmade)\n",
                  break_pointer=None):
    """index.noun, data.noun, noun.exc for (id, lexfile, words, [(symbol, target id)], gloss) tuples."""
    def line(s, off, offs):
        words = " ".join(w + " 0" for w in s[2])
        ptrs = ""
        for sym, target in s[3]:
            o = "%08d" % offs.get(target, 0)
            if break_pointer == s[0]:
                o = o[:5]  # a pointer offset of five digits: the line is damaged
            ptrs += " %s %s n 0000" % (sym, o)
        return "%08d %02d n %02x %s %03d%s | %s  " % (off, s[1], len(s[2]), words, len(s[3]), ptrs, s[4])
    offs, pos = {}, len(header)
    for s in synsets:
        offs[s[0]] = pos
        pos += len(line(s, 0, {})) + 1
    data = header + "".join(line(s, offs[s[0]], offs) + "\n" for s in synsets)
    lemmas = {}
    for s in synsets:
        for w in s[2]:
            lemmas.setdefault(w.lower(), []).append(offs[s[0]])
    index = header + "".join("%s n %d 1 @ %d 0 %s  \n" % (l, len(o), len(o), " ".join("%08d" % x for x in o))
                             for l, o in sorted(lemmas.items()))
    return {"index.noun": index, "data.noun": data, "noun.exc": exceptions}


WN = [("thing", 3, ["thing"], [], "a made-up root"),
      ("gizmo", 6, ["gizmo", "widget"], [("@", "thing")], "a made-up device")]
for rel, files in [("wordnet/bad-data-line", wordnet_files(WN, break_pointer="gizmo")),
                   ("wordnet/no-header", dict(wordnet_files(WN), **{"index.noun": wordnet_files(WN)["index.noun"].split("\n", 1)[1]}))]:
    for name, text in files.items():
        write(rel + "/" + name, text)
# A knowledge base that pins no sense, so that the damaged line is the first thing read.
write("wordnet/kb.json", dumps({"format": "csg-knowledge", "version": 1, "categories": {
    "mug": {"role": "movable", "location": "In kitchens on the counter.", "usage": "A cup with a handle."},
    "table": {"role": "stationary", "location": "In kitchens and dining rooms.", "usage": "A flat top on legs."}}}))
add("wordnet/bad-data-line", "csg-localize",
    ["{dir}/localize/unknown-target.json", "-t", "gizmo", "--wordnet", "{file}", "--knowledge", "{dir}/wordnet/kb.json"], 4,
    ["bad-data-line/data.noun", "pointers[0]", "expected an 8-digit synset offset"])
for name, text in wordnet_files(WN).items():
    write("wordnet/other-database/" + name, text)
# The shipped knowledge base pins WordNet 3.0 senses; a database without them is refused on first use.
add("wordnet/other-database", "csg-localize", ["{dir}/localize/unknown-target.json", "-t", "gizmo", "--wordnet", "{file}"], 5,
    ["categories.json", "wordnet[0]", "is not a noun sense of the WordNet database"])
add("wordnet/no-header", "csg-localize", ["{dir}/localize/unknown-target.json", "-t", "mug", "--wordnet", "{file}"], 6,
    ["no-header/index.noun", "header", "not a WordNet index"])
write("wordnet/no-data/index.noun", wordnet_files(WN)["index.noun"])
add("wordnet/no-data", "csg-localize", ["{dir}/localize/unknown-target.json", "-t", "mug", "--wordnet", "{file}"], 3,
    ["no-data", "--wordnet", "no WordNet database here"])

# ---- hostile and unlucky inputs, round two ------------------------------------------------------
# Deep nesting: every JSON document goes through one parser entry point with a depth limit, so a
# document of 200,000 brackets is refused (exit 7) instead of overflowing the stack. Generated by
# the test ("json:deep..."), not committed: each is 400 kB of brackets.
add("scene/deep-nesting.json", "csg-build", ["{file}"], 7, ["deep-nesting.json", "nested more than 512 levels"],
    generate="json:deep-scene")
add("vectors/deep-words.json", "csg-vectors", ["words", "{file}"], 7, ["deep-words.json", "nested more than 512 levels"],
    generate="json:deep")
add("vectors/deep-include.json", "csg-vectors", ["convert", "--input", "{dir}/vectors/no-such-package.tgz",
                                                 "--output", "/dev/null", "--include", "{file}"], 7,
    ["deep-include.json", "nested more than 512 levels"], generate="json:deep")
add("weights/deep-shape.csgm", "lib:load_model", ["{file}"], 7, ["deep-shape.csgm", "nested more than 512 levels"],
    generate="weights:deep-shape")
# The header is covered by the version-2 trailer: one bit of features.text_scale (1 -> 3, still a
# valid number the loader would accept) is a checksum mismatch.
add("weights/flipped-text-scale.csgm", "lib:load_model", ["{file}"], 8, ["flipped-text-scale.csgm", "trailer", "checksum mismatch"],
    generate="weights:flip-text-scale")
# A 1 MB gzip stream of zeros inflating to 100 MB: refused at 100x its size (64 MiB), not at 1 GiB.
add("scene/gzip-bomb.json.gz", "csg-build", ["{file}"], 7, ["gzip-bomb.json.gz", "times its compressed size", "gzip bomb"],
    generate="gzip:bomb")
# 3,000 stationary items at one point: 9 M directed edges. Scoring them would take ~6 GB; the
# work estimate (edges x the model's per-edge width) refuses it first.
add("localize/crowded-point.json", "csg-localize", ["{file}", "-t", "mug", "-q"], 7,
    ["crowded-point", "edges", "max_work_bytes"], generate="scene:crowded=3000")
# Rearrangement keys name base room files: a key that is a path is refused.
rearr_entry("val-key-path.json", 5, ["../../x", "is not a room name"],
            {"../../x": [{"starting_poses": [pose("Mug_a1", 1, 0.95, 0)], "target_poses": [pose("Mug_a1", 1, 0.95, 0)]}]})
scene_entry("zero-area-room.json", 5, ["rooms[0].polygon", "encloses no area"],
            doc=scene(lambda d: d["rooms"][0].update(polygon=[[0, 0], [1, 1], [2, 2]])))


def localize_option(name, args, code, message, mutate=lambda d: None):
    add("localize/" + name, "csg-localize", ["{file}", "-t", "mug", "-q"] + args, code, message,
        data=dumps(scene(mutate)))


localize_option("radius-tiny.json", ["--radius", "1e-9"], 2, ["--radius", "[0.05, 100]"])
localize_option("radius-huge.json", ["--radius", "1e300"], 2, ["--radius", "[0.05, 100]"])
localize_option("room-hint-negative.json", ["--room-hint-factor", "-5"], 2, ["--room-hint-factor", "[0, 1]"])
localize_option("top-negative.json", ["--top", "-1"], 2, ["--top", "positive count"])
localize_option("robot-far-away.json", ["--robot", "5000,0"], 5, ["robot", "outside the map"])
localize_option("scene-robot-far-away.json", [], 5, ["robot.position", "outside the map"],
                mutate=lambda d: d.update(robot={"position": [0, 9000]}))

# ---- Housekeep episodes ({"episodes": [...]}, Habitat frame; detected from the content) ----------
HK = {"episodes": [{
    "episode_id": 0, "start_position": [1.0, 0.1, -2.0], "start_rotation": [0, 0, 0, 1],
    "recs_keys": ["kitchen_0-counter_1_0.urdf", "kitchen_0-fridge_2_0.urdf"], "recs_cats": ["counter", "fridge"],
    "recs_pos": [[1.0, 0.45, -1.0], [3.0, 0.9, -1.0]],
    "recs_packers": {"kitchen_0-counter_1_0.urdf": {"bottom_left": [0.5, -1.3], "size": [1.0, 0.6]},
                     "kitchen_0-fridge_2_0.urdf": {"bottom_left": [2.6, -1.4], "size": [0.8, 0.8]}},
    "objs_keys": ["milk_1"], "objs_cats": ["milk"], "objs_pos": [[1.0, 0.95, -1.0]],
    "start_matrix": [[1.0], [0.0]], "end_matrix": [[0.0], [1.0]]}]}


def housekeep(mutate):
    d = copy.deepcopy(HK)
    mutate(d["episodes"][0])
    return d


def housekeep_entry(name, code, message, doc=None, text=None, args=("{file}",)):
    add("housekeep/" + name, "csg-build", list(args), code, [name] + message,
        data=text if text is not None else dumps(doc))


housekeep_entry("val_rows_int.json", 5, ["episodes[0].start_matrix", "has 1 rows; recs_keys has 2 receptacles"],
                housekeep(lambda e: e.update(start_matrix=[[1.0]])))
housekeep_entry("val_columns_int.json", 5, ["episodes[0].end_matrix[1]", "has 2 entries; objs_keys has 1 objects"],
                housekeep(lambda e: e.update(end_matrix=[[0.0], [1.0, 0.0]])))
housekeep_entry("val_entry_int.json", 5, ["episodes[0].end_matrix[0][0]", "expected 0 or 1"],
                housekeep(lambda e: e.update(end_matrix=[[2.0], [1.0]])))
housekeep_entry("val_two-starts_int.json", 5, ["episodes[0].start_matrix", "'milk_1' (column 0) has 2 start receptacles"],
                housekeep(lambda e: e.update(start_matrix=[[1.0], [1.0]])))
housekeep_entry("val_missing-packer_int.json", 4,
                ["episodes[0].recs_packers.kitchen_0-fridge_2_0.urdf", "required field is missing"],
                housekeep(lambda e: e["recs_packers"].pop("kitchen_0-fridge_2_0.urdf")))
housekeep_entry("val_missing-cats_int.json", 4, ["episodes[0].objs_cats", "required field is missing"],
                housekeep(lambda e: e.pop("objs_cats")))
housekeep_entry("val_short-pos_int.json", 5, ["episodes[0].recs_pos", "has 1 entries; recs_keys has 2 receptacles"],
                housekeep(lambda e: e.update(recs_pos=[[1.0, 0.45, -1.0]])))
housekeep_entry("val_inf-literal_int.json", 5, ["1e400"],
                text=dumps(housekeep(lambda e: e["objs_pos"][0].__setitem__(1, "@INF@"))).replace('"@INF@"', "1e400"))
housekeep_entry("val_key_int.json", 5, ["episodes[0].recs_keys[1]", "is not ROOM-NAME"],
                housekeep(lambda e: e["recs_keys"].__setitem__(1, "fridge_2_0.urdf")))
housekeep_entry("val_forced_int.json", 4, ["episodes", "required field is missing"], doc=GOOD,
                args=("--format", "housekeep", "{file}"))


# ---- hostile and unlucky inputs, round three -----------------------------------------
GOOD_LINE = json.dumps(GOOD) + "\n"
# JSON Lines of no scene: an error, not a run with nothing to do.
add("jsonl/empty.jsonl", "csg-build", ["{file}"], 4, ["empty.jsonl", "empty", "no scene lines"], data="")
add("jsonl/blank.jsonl", "csg-build", ["{file}"], 4, ["blank.jsonl", "only blank lines"], data="\n  \n\t\r\n")
add("jsonl/zero-bytes.jsonl.gz", "csg-build", ["{file}"], 4, ["zero-bytes.jsonl.gz", "empty (0 bytes)", "not a gzip"],
    data=b"")
# gzip members: every one is read; a corrupt one, or trailing bytes that are no member, fail (the
# lines before them stay); the inflated size is capped as for every .gz input.
add("jsonl/second-member-corrupt.jsonl.gz", "csg-build", ["{file}", "--summary", "none"], 1,
    ["second-member-corrupt.jsonl.gz", "corrupt gzip stream (member 2", "1 of 2 inputs failed"],
    generate="gzip:second-member-corrupt")
add("jsonl/trailing-garbage.jsonl.gz", "csg-build", ["{file}", "--summary", "none"], 1,
    ["trailing-garbage.jsonl.gz", "trailing data after gzip member 1"], generate="gzip:trailing-garbage")
add("jsonl/line-bomb.jsonl.gz", "csg-build", ["{file}"], 7,
    ["line-bomb.jsonl.gz", "times its compressed size", "gzip bomb"], generate="gzip:line-bomb")
# csg-search counts a failed line as csg-build does: one of the file's inputs.
add("jsonl/search-bad-line.jsonl", "csg-search", ["{file}", "--policies", "frontier", "--episodes-per-scene", "1",
                                                  "--quiet"], 1,
    ["search-bad-line.jsonl:2", "1 of 2 inputs failed"], data=GOOD_LINE + '{"header": {"format": "csg-scene"\n')

# Spark-DSG: a place far away (1e300 emptied the room polygon, 1e7 m passed and then no grid
# could hold the floor), a label named twice in the graph's own label space (the last won), and
# label files that name no label or hold a second list (both fell back or were ignored silently).
dsg_entry("place-far-away.json", 5, ["nodes[1].attributes.position", "beyond 1e5 m"],
          lambda d: d["nodes"][1]["attributes"].update(position=[1e7, 0, 1]))
dsg_entry("place-1e300.json", 5, ["nodes[2].attributes.position", "beyond 1e5 m"],
          lambda d: d["nodes"][2]["attributes"].update(position=[3, 1e300, 1]))
dsg_entry("labelspace-twice.json", 5, ["metadata.labelspaces._l2p0[2]", "label 1 is named twice"],
          lambda d: d["metadata"]["labelspaces"]["_l2p0"].append([1, "desk"]))
labels_entry("labels-empty-list.yaml", 5, ["label_names", "no entries"], "label_names:\nother: 3\n")
labels_entry("labels-header-only.csv", 5, ["no 'label,name' rows"], "label,name\n")
labels_entry("labels-two-lists.yaml", 5, ["line 4", "a second top-level 'label_names:'"],
             "label_names:\n  - {label: 1, name: table}\nother: 3\nlabel_names:\n  - {label: 2, name: mug}\n")

# ScanNet: an all-zero axisAlignment collapsed every object to one point (exit 0); a label map of
# a header alone mapped nothing without a word.
def m_zero_alignment(files, s):
    files[s + ".txt"] = b"axisAlignment = 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 1\nsceneType = Kitchen\n"


scan("scene0912_00", 5, ["scene0912_00.txt", "axisAlignment", "not a rotation"], m_zero_alignment)
write("scannet/labels-header-only.tsv", "id\traw_category\tcategory\tcount\tnyu40id\tnyu40class\n")
add("scannet/labels-header-only.tsv", "csg-build", ["{dir}/../scannet/scene0999_00", "--scannet-labels", "{file}"], 5,
    ["labels-header-only.tsv", "line 2", "no label rows"])

# A floor far larger than any grid (90 km): exit 7 that asks whether a coordinate is wrong, not
# for a --cell-size csg-localize does not have.
localize_option("huge-floor.json", [], 7, ["huge-floor.json", "rooms", "is a coordinate wrong"],
                mutate=lambda d: d["rooms"][0].update(polygon=[[-2, -2], [90000, -2], [90000, 90000], [-2, 90000]]))
# A truncated index.noun was blamed on categories.json (every lemma after the cut unknown).
_wn = wordnet_files(WN)
for name, text in dict(_wn, **{"index.noun": _wn["index.noun"][:-7]}).items():
    write("wordnet/truncated-index/" + name, text)
add("wordnet/truncated-index", "csg-localize", ["{dir}/localize/unknown-target.json", "-t", "mug", "--wordnet", "{file}"],
    4, ["truncated-index/index.noun", "truncated"])

# A folder given to a file option: exit 3 naming it ("is a folder"), not "file size
# 9223372036854775807" (exit 7). Each folder holds only a README, so that git keeps it.
SCENE_IN = "{dir}/localize/unknown-target.json"
FOLDER_README = "A folder given where a file is expected (make-catalogue.py, round three).\n"
for name, tool, args in [
        ("labels", "csg-build", ["{dir}/spark_dsg/ok_dsg.json", "--labels", "{file}"]),
        ("asset-db", "csg-build", ["--format", "procthor", "--asset-db", "{file}", "{dir}/procthor/house_duplicate-id.json"]),
        ("scannet-labels", "csg-build", ["{dir}/../scannet/scene0999_00", "--scannet-labels", "{file}"]),
        ("knowledge", "csg-localize", [SCENE_IN, "-t", "mug", "-q", "--knowledge", "{file}"]),
        ("model", "csg-localize", [SCENE_IN, "-t", "mug", "-q", "--model", "{file}"]),
        ("vectors", "csg-localize", [SCENE_IN, "-t", "mug", "-q", "--vectors", "{file}"]),
        ("llm-config", "csg-localize", [SCENE_IN, "-t", "mug", "-q", "--llm-config", "{file}"]),
        ("stat-prior", "csg-search", [SCENE_IN, "--policies", "statistical", "--stat-prior", "{file}", "--quiet"]),
        ("summarize", "csg-search", ["--summarize", "{file}"])]:
    write("folders/" + name + "/README.md", FOLDER_README)
    add("folders/" + name, tool, args, 3, ["folders/" + name, "is a folder"])

# Word vectors of the model's width that are not the ones it was trained with (6 made-up words):
# every width check passes, so the vocabulary is checked against the knowledge base's names.
add("vectors/six-random-words.csgv", "csg-localize", [SCENE_IN, "-t", "mug", "-q", "--vectors", "{file}"], 5,
    ["word vectors", "cover only 0 of the", "glove-wink-100d-q8.csgv"], generate="vectors:six-random-words")

with open(os.path.join(HERE, "catalogue.json"), "w") as f:
    json.dump({"format": "csg-bad-inputs", "version": 1,
               "about": "Malformed inputs and the error each must give; made by make-catalogue.py, walked by "
                        "tests/functional/test_bad_inputs.cpp.",
               "entries": entries}, f, indent=1)
    f.write("\n")
print(f"{len(entries)} entries")
