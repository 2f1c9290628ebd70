#!/usr/bin/env python3
"""Writes data/scenes/apartment.json, the example scene libcsg ships.

A four-room apartment (kitchen, living room, bedroom, bathroom) designed by the libcsg developers:
furniture and fixtures as stationary items, everyday objects as movable ones resting on / in them.
Library frame: metres, z up, floor plane (x, y). Objects that rest on a parent get their height from
the parent's top, so the geometry is consistent by construction.

    python3 scripts/make-example-scene.py            # rewrites data/scenes/apartment.json
"""
import json
import os
import sys

ROOMS = [
    ("kitchen", "kitchen", [[0, 0], [4, 0], [4, 3.5], [0, 3.5]]),
    ("living", "living_room", [[4, 0], [9, 0], [9, 5], [4, 5]]),
    ("bedroom", "bedroom", [[0, 3.5], [4, 3.5], [4, 8], [0, 8]]),
    ("bathroom", "bathroom", [[4, 5], [6.5, 5], [6.5, 8], [4, 8]]),
]

# id, category, role, room, (x, y), size (sx, sy, sz), parent, relation, extra
# z: floor-standing items stand on z = 0; "on" items sit on the parent's top; "in" items sit on the
# parent's bottom + 0.05; wall-mounted items give their z centre in extra["z"].
S, M = "stationary", "movable"
OBJECTS = [
    # kitchen
    ("counter_1", "CounterTop", S, "kitchen", (2.0, 0.3), (3.6, 0.6, 0.9), None, None, {}),
    ("sink_1", "Sink", S, "kitchen", (1.2, 0.3), (0.6, 0.45, 0.05), "counter_1", "on", {}),
    ("stove_1", "StoveBurner", S, "kitchen", (2.8, 0.3), (0.6, 0.55, 0.04), "counter_1", "on", {}),
    ("coffee_machine_1", "CoffeeMachine", S, "kitchen", (0.45, 0.3), (0.3, 0.35, 0.4), "counter_1", "on", {}),
    ("microwave_1", "Microwave", S, "kitchen", (3.5, 0.3), (0.5, 0.4, 0.3), "counter_1", "on", {}),
    ("cabinet_1", "Cabinet", S, "kitchen", (2.0, 0.18), (1.6, 0.35, 0.7), None, None, {"z": 1.85, "openable": True}),
    ("fridge_1", "Fridge", S, "kitchen", (0.45, 3.05), (0.75, 0.7, 1.8), None, None, {"openable": True}),
    ("dining_table_1", "DiningTable", S, "kitchen", (2.1, 2.1), (1.2, 0.8, 0.76), None, None, {}),
    ("chair_1", "Chair", S, "kitchen", (1.25, 2.1), (0.45, 0.45, 0.9), None, None, {}),
    ("chair_2", "Chair", S, "kitchen", (2.95, 2.1), (0.45, 0.45, 0.9), None, None, {}),
    ("garbage_can_1", "GarbageCan", S, "kitchen", (3.75, 1.3), (0.35, 0.35, 0.6), None, None, {}),
    ("mug_1", "Mug", M, "kitchen", (0.72, 0.35), (0.1, 0.1, 0.11), "counter_1", "on", {}),
    ("knife_1", "Knife", M, "kitchen", (2.2, 0.4), (0.3, 0.04, 0.02), "counter_1", "on", {}),
    ("bowl_1", "Bowl", M, "kitchen", (2.3, 2.0), (0.2, 0.2, 0.08), "dining_table_1", "on", {}),
    ("apple_1", "Apple", M, "kitchen", (2.3, 2.0), (0.08, 0.08, 0.08), "bowl_1", "in", {}),
    ("egg_1", "Egg", M, "kitchen", (0.45, 3.0), (0.05, 0.05, 0.06), "fridge_1", "in", {}),
    ("plate_1", "Plate", M, "kitchen", (1.8, 0.2), (0.25, 0.25, 0.02), "cabinet_1", "in", {}),
    # living room
    ("sofa_1", "Sofa", S, "living", (6.5, 4.5), (2.0, 0.9, 0.8), None, None, {}),
    ("coffee_table_1", "CoffeeTable", S, "living", (6.5, 3.3), (1.1, 0.6, 0.45), None, None, {}),
    ("tv_stand_1", "TVStand", S, "living", (6.5, 0.3), (1.6, 0.45, 0.6), None, None, {}),
    ("television_1", "Television", S, "living", (6.5, 0.3), (1.2, 0.1, 0.7), "tv_stand_1", "on", {}),
    ("armchair_1", "ArmChair", S, "living", (8.4, 2.6), (0.9, 0.9, 0.9), None, None, {}),
    ("floor_lamp_1", "FloorLamp", S, "living", (8.6, 4.6), (0.4, 0.4, 1.6), None, None, {}),
    ("side_table_1", "SideTable", S, "living", (5.15, 4.5), (0.5, 0.5, 0.6), None, None, {}),
    ("shelving_unit_1", "ShelvingUnit", S, "living", (4.25, 2.5), (0.4, 1.2, 2.0), None, None, {}),
    ("house_plant_1", "HousePlant", S, "living", (8.6, 0.4), (0.5, 0.5, 0.9), None, None, {}),
    ("remote_1", "RemoteControl", M, "living", (6.7, 3.3), (0.05, 0.18, 0.03), "coffee_table_1", "on", {}),
    ("laptop_1", "Laptop", M, "living", (6.3, 3.35), (0.34, 0.24, 0.03), "coffee_table_1", "on", {}),
    ("pillow_1", "Pillow", M, "living", (5.9, 4.6), (0.45, 0.2, 0.45), "sofa_1", "on", {}),
    ("book_1", "Book", M, "living", (4.25, 2.3), (0.2, 0.05, 0.28), "shelving_unit_1", "in", {}),
    ("key_chain_1", "KeyChain", M, "living", (5.15, 4.5), (0.06, 0.04, 0.02), "side_table_1", "on", {}),
    ("cell_phone_1", "CellPhone", M, "living", (8.4, 2.5), (0.08, 0.15, 0.01), "armchair_1", "on", {}),
    # bedroom
    ("bed_1", "Bed", S, "bedroom", (1.2, 6.8), (1.6, 2.0, 0.6), None, None, {}),
    ("nightstand_1", "SideTable", S, "bedroom", (2.35, 7.6), (0.5, 0.45, 0.55), None, None, {}),
    ("dresser_1", "Dresser", S, "bedroom", (3.7, 5.2), (0.5, 1.2, 1.0), None, None, {"openable": True}),
    ("desk_1", "Desk", S, "bedroom", (0.35, 4.3), (0.6, 1.2, 0.76), None, None, {}),
    ("desk_chair_1", "Chair", S, "bedroom", (0.95, 4.3), (0.45, 0.45, 0.9), None, None, {}),
    ("desk_lamp_1", "DeskLamp", S, "bedroom", (0.3, 4.75), (0.2, 0.2, 0.45), "desk_1", "on", {}),
    ("alarm_clock_1", "AlarmClock", M, "bedroom", (2.35, 7.65), (0.15, 0.08, 0.1), "nightstand_1", "on", {}),
    ("pillow_2", "Pillow", M, "bedroom", (1.2, 7.6), (0.5, 0.3, 0.15), "bed_1", "on", {}),
    ("book_2", "Book", M, "bedroom", (0.4, 4.0), (0.2, 0.28, 0.04), "desk_1", "on", {}),
    ("cd_1", "CD", M, "bedroom", (3.7, 5.0), (0.14, 0.12, 0.01), "dresser_1", "on", {}),
    # bathroom
    ("toilet_1", "Toilet", S, "bathroom", (4.4, 7.55), (0.4, 0.7, 0.8), None, None, {}),
    ("sink_2", "Sink", S, "bathroom", (5.35, 7.7), (0.6, 0.5, 0.9), None, None, {}),
    ("bathtub_1", "Bathtub", S, "bathroom", (6.1, 6.0), (0.75, 1.7, 0.6), None, None, {}),
    ("towel_holder_1", "TowelHolder", S, "bathroom", (4.08, 6.2), (0.1, 0.6, 0.1), None, None, {"z": 1.1}),
    ("mirror_1", "Mirror", S, "bathroom", (5.35, 7.97), (0.6, 0.04, 0.8), None, None, {"z": 1.5}),
    ("garbage_can_2", "GarbageCan", S, "bathroom", (4.3, 5.3), (0.25, 0.25, 0.35), None, None, {}),
    ("soap_bar_1", "SoapBar", M, "bathroom", (5.55, 7.75), (0.08, 0.05, 0.03), "sink_2", "on", {}),
    ("spray_bottle_1", "SprayBottle", M, "bathroom", (4.4, 7.8), (0.08, 0.08, 0.22), "toilet_1", "on", {}),
    ("towel_1", "Towel", M, "bathroom", (4.08, 6.2), (0.05, 0.5, 0.4), "towel_holder_1", "on", {}),
    ("toilet_paper_1", "ToiletPaper", M, "bathroom", (4.75, 5.3), (0.11, 0.11, 0.1), None, None, {}),
]


def build():
    boxes = {}
    objects = []
    for oid, cat, role, room, (x, y), (sx, sy, sz), parent, rel, extra in OBJECTS:
        if "z" in extra:
            z = extra["z"]
        elif parent is None:
            z = sz / 2
        else:
            pz, psz = boxes[parent]
            z = (pz + psz / 2 + sz / 2) if rel == "on" else (pz - psz / 2 + 0.05 + sz / 2)
        z = round(z, 4)
        boxes[oid] = (z, sz)
        o = {"id": oid, "category": cat, "role": role, "position": [x, y, z],
             "box": {"center": [x, y, z], "size": [sx, sy, sz]}}
        if parent:
            o["parent"] = parent
            o["relation"] = rel
        o["room"] = room
        if extra.get("openable"):
            o["openable"] = True
            o["open"] = False
        objects.append(o)
    return {
        "header": {"format": "csg-scene", "version": 1, "units": "m", "up_axis": "z", "floor_plane": "xy",
                   "generator": "scripts/make-example-scene.py"},
        "scene": {"id": "apartment", "source": "libcsg example"},
        "rooms": [{"id": i, "type": t, "polygon": p} for i, t, p in ROOMS],
        "objects": objects,
        "robot": {"position": [6.0, 2.0], "yaw": 0.0},
    }


if __name__ == "__main__":
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    out = os.path.join(root, "data", "scenes", "apartment.json")
    os.makedirs(os.path.dirname(out), exist_ok=True)
    with open(out + ".tmp", "w") as f:
        json.dump(build(), f, indent=2)
        f.write("\n")
    os.replace(out + ".tmp", out)
    print(out, file=sys.stderr)
