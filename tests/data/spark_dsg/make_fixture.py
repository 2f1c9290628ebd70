#!/usr/bin/env python3
"""Writes office_dsg.json: a small Spark-DSG scene graph in the current JSON format (header 1.1.3,
layer_keys, layer_names, metadata.labelspaces), made by hand from the format's definition
(../../../docs/importers.md, "Spark-DSG"), for tests/unit/io/test_spark_dsg.cpp.

Two rooms side by side (kitchen x 0..4, office x 4..8, y 0..3; places at their corners and
centres), seven objects and one agent pose:
  table_1 (AABB 1.2 x 0.8 x 0.75 at (2, 1.5)) with mug_1 standing on it (bottom = table top 0.75);
  chair_1 at (4.15, 1.5), linked to a kitchen place but sticking 0.4 m out of the kitchen's places;
  shelf_1, an OBB 1.0 x 0.4 x 1.8 turned 45 degrees about z at (6, 2.5);
  book_1, whose box (z 1.65..1.95) reaches 15 cm into the shelf's top (1.8): perception noise;
  lamp_1, linked only to a place outside both rooms that is linked to office places;
  plant_1, linked only to an isolated place (no room reachable);
  thing_1, whose label 99 the label space does not name.
Deterministic; rerun to regenerate:  python3 tests/data/spark_dsg/make_fixture.py
"""
import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def sym(c, i):
    return (ord(c) << 56) | i


def attrs(kind, name, pos, label=0, box=None):
    a = {"type": kind, "position": pos, "last_update_time_ns": 0, "is_active": False, "is_predicted": False,
         "name": name, "color": {"r": 0, "g": 0, "b": 0, "a": 255}, "semantic_label": label,
         "semantic_feature": {"rows": 0, "cols": 0, "data": []}}
    a["bounding_box"] = box or {"type": "INVALID", "dimensions": [0, 0, 0], "world_P_center": [0, 0, 0],
                                "world_R_center": {"w": 1.0, "x": 0.0, "y": 0.0, "z": 0.0}}
    return a


def aabb(dims, centre):
    return {"type": "AABB", "dimensions": dims, "world_P_center": centre,
            "world_R_center": {"w": 1.0, "x": 0.0, "y": 0.0, "z": 0.0}}


def node(nid, layer, a, partition=0):
    return {"id": nid, "layer": layer, "partition": partition, "attributes": a}


def edge(a, b):
    return {"source": a, "target": b, "info": {"type": "EdgeAttributes", "weighted": False, "weight": 1.0}}


nodes, edges = [], []
places = {0: (0, 0), 1: (4, 0), 2: (4, 3), 3: (0, 3), 4: (2, 1.5),          # kitchen
          10: (4, 0), 11: (8, 0), 12: (8, 3), 13: (4, 3), 14: (6, 1.5),     # office
          20: (9, 1.5), 30: (10, 5)}                                        # outside: linked to the office; isolated
for i, (x, y) in places.items():
    a = attrs("PlaceNodeAttributes", "", [x, y, 1.0])
    a.pop("bounding_box")
    a.update(distance=0.5, num_basis_points=2)
    nodes.append(node(sym("p", i), 3, a))
for r, (name, label, ps) in enumerate([("kitchen_room", 0, [0, 1, 2, 3, 4]), ("office_room", 1, [10, 11, 12, 13, 14])]):
    cx = sum(places[p][0] for p in ps) / len(ps)
    cy = sum(places[p][1] for p in ps) / len(ps)
    nodes.append(node(sym("R", r), 4, attrs("RoomNodeAttributes", name, [cx, cy, 1.5], label)))
    for p in ps:
        edges.append(edge(sym("R", r), sym("p", p)))
edges += [edge(sym("p", a), sym("p", b)) for a, b in [(0, 1), (1, 2), (2, 3), (3, 0), (10, 11), (11, 12), (12, 13),
                                                      (13, 10), (20, 11), (20, 12), (2, 13)]]
nodes.append(node(sym("B", 0), 5, attrs("SemanticNodeAttributes", "B(0)", [4, 1.5, 2.0], 0)))
edges += [edge(sym("B", 0), sym("R", 0)), edge(sym("B", 0), sym("R", 1))]

s = math.sqrt(0.5) * math.sqrt(2 - math.sqrt(2))  # sin(22.5°)
c = math.sqrt(0.5) * math.sqrt(2 + math.sqrt(2))  # cos(22.5°): a 45° turn about z
objects = [
    ("table_1", 1, [2, 1.5, 0.375], aabb([1.2, 0.8, 0.75], [2, 1.5, 0.375]), 4),
    ("mug_1", 2, [2.1, 1.5, 0.8], aabb([0.1, 0.1, 0.1], [2.1, 1.5, 0.8]), 4),
    ("chair_1", 5, [4.15, 1.5, 0.45], aabb([0.5, 0.5, 0.9], [4.15, 1.5, 0.45]), 1),
    ("shelf_1", 3, [6, 2.5, 0.9], {"type": "OBB", "dimensions": [1.0, 0.4, 1.8], "world_P_center": [6, 2.5, 0.9],
                                   "world_R_center": {"w": c, "x": 0.0, "y": 0.0, "z": s}}, 12),
    ("book_1", 4, [6, 2.5, 1.8], aabb([0.2, 0.15, 0.3], [6, 2.5, 1.8]), 12),
    ("lamp_1", 6, [7.5, 0.5, 0.8], aabb([0.3, 0.3, 1.6], [7.5, 0.5, 0.8]), 20),
    ("plant_1", 7, [10, 5, 0.3], aabb([0.4, 0.4, 0.6], [10, 5, 0.3]), 30),
    ("thing_1", 99, [6, 1.5, 0.2], aabb([0.3, 0.3, 0.4], [6, 1.5, 0.2]), 14),
]
for k, (name, label, pos, box, place) in enumerate(objects):
    a = attrs("ObjectNodeAttributes", name, pos, label, box)
    a.update(registered=False, world_R_object={"w": 1.0, "x": 0.0, "y": 0.0, "z": 0.0}, mesh_connections=[])
    nodes.append(node(sym("O", k), 2, a))
    edges.append(edge(sym("O", k), sym("p", place)))
# The robot's pose: agents share the objects layer in their own partition.
agent = {"type": "AgentNodeAttributes", "position": [1, 1, 0.5], "last_update_time_ns": 5, "is_active": True,
         "is_predicted": False, "world_R_body": {"w": 1.0, "x": 0.0, "y": 0.0, "z": 0.0}, "external_key": 0,
         "dbow_ids": None, "dbow_values": None}
nodes.append(node(sym("a", 0), 2, agent, partition=ord("a")))

doc = {
    "SPARK_DSG_header": {"project_name": "main", "version": {"major": 1, "minor": 1, "patch": 3}},
    "directed": False,
    "multigraph": False,
    "layer_keys": [{"layer": 2, "partition": 0}, {"layer": 3, "partition": 0}, {"layer": 4, "partition": 0},
                   {"layer": 5, "partition": 0}],
    "layer_names": {"OBJECTS": {"layer": 2, "partition": 0}, "AGENTS": {"layer": 2, "partition": 97},
                    "PLACES": {"layer": 3, "partition": 0}, "ROOMS": {"layer": 4, "partition": 0},
                    "BUILDINGS": {"layer": 5, "partition": 0}},
    # Objects as Spark-DSG writes a label space ([label, name] pairs); rooms as {"label": name}.
    "metadata": {"labelspaces": {"_l2p0": [[1, "table"], [2, "mug"], [3, "shelf"], [4, "book"], [5, "chair"],
                                           [6, "lamp"], [7, "plant"]],
                                 "_l4p0": {"0": "kitchen", "1": "office"}}},
    "nodes": nodes,
    "edges": edges,
}
with open(os.path.join(HERE, "office_dsg.json"), "w") as f:
    json.dump(doc, f, indent=1)
    f.write("\n")
