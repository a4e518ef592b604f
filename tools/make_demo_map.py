#!/usr/bin/env python3
"""Generate the project's demo semantic-osmAG map (maps/demo_building.osm) from a declarative layout in metres.

The layout below (areas as corner lists, doors as wall segments, object nodes, viewpoints) is written in a
building-local frame (u east, v north, metres, building south-west outer corner at (0, 0)).  The osmAG metric
frame is the ENU tangent plane at the node tagged ``name=root``; the building's south-west corner sits at
(BUILDING_OFFSET) in that frame, so osmAG x = u + 2, y = v + 2.

What the generator does, deterministically (same bytes on every run):
  * deduplicates every wall vertex by position (one node per position, shared across levels, as JOSM maps of
    real stacked floors do), builds each area ring from its corners plus every corner of another area on the
    same level(s) lying on its walls plus the end nodes of its own passages, so adjacent areas share nodes and
    each passage's two nodes are consecutive vertices of both its areas' rings;
  * converts metres to WGS84 lat/lon with an exact inverse of the ENU tangent plane (Newton iteration on the
    exact geodetic -> ECEF -> ENU forward map, h = 0) and asserts the round trip is < 1 mm;
  * self-checks the layout (closed rings, partition of each floor by its rooms, passages on shared walls,
    semantic nodes inside their rooms, viewpoint clearance, reachability, unique names, query ground truth)
    and exits with status 1 and a clear message on the first failure;
  * writes the OSM file (JOSM style) atomically; optionally the retrieval ground truth JSON and the Markdown
    description (both generated from the same data, so they cannot drift).

Python 3.8 compatible; standard library only.

    tools/make_demo_map.py                      # writes maps/demo_building.osm
    tools/make_demo_map.py --all                # also maps/demo_building_queries.json and maps/demo_building.md
    tools/make_demo_map.py --check              # exit 1 if any committed file differs from what would be written
    tools/make_demo_map.py --out /tmp/x.osm     # elsewhere
"""
import argparse
import json
import math
import os
import re
import sys
import tempfile
from typing import Dict, List, Optional, Sequence, Set, Tuple

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
DEFAULT_OSM = os.path.join(REPO, "maps", "demo_building.osm")
DEFAULT_QUERIES = os.path.join(REPO, "maps", "demo_building_queries.json")
DEFAULT_DOC = os.path.join(REPO, "maps", "demo_building.md")

# --------------------------------------------------------------------------------------------------------------
# Geodesy: WGS84, ENU tangent plane at the root (GeographicLib LocalCartesian with all heights 0, up dropped)
# --------------------------------------------------------------------------------------------------------------
WGS84_A = 6378137.0
WGS84_F = 1.0 / 298.257223563
WGS84_E2 = WGS84_F * (2.0 - WGS84_F)

ROOT_LAT = 31.1795          # ShanghaiTech University, Pudong
ROOT_LON = 121.591
BUILDING_OFFSET = (2.0, 2.0)  # building-local (0, 0) in the osmAG frame (root at the origin, outside the building)


def geodetic_to_ecef(lat_deg, lon_deg, h=0.0):
    # type: (float, float, float) -> Tuple[float, float, float]
    phi, lam = math.radians(lat_deg), math.radians(lon_deg)
    s = math.sin(phi)
    n = WGS84_A / math.sqrt(1.0 - WGS84_E2 * s * s)
    return ((n + h) * math.cos(phi) * math.cos(lam), (n + h) * math.cos(phi) * math.sin(lam),
            (n * (1.0 - WGS84_E2) + h) * s)


class Enu(object):
    """ENU frame at (lat0, lon0, h=0).  forward() is exact; inverse() is its Newton inverse on the ellipsoid."""

    def __init__(self, lat0, lon0):
        # type: (float, float) -> None
        self.lat0, self.lon0 = lat0, lon0
        self.o = geodetic_to_ecef(lat0, lon0)
        phi, lam = math.radians(lat0), math.radians(lon0)
        self.sp, self.cp, self.sl, self.cl = math.sin(phi), math.cos(phi), math.sin(lam), math.cos(lam)

    def forward(self, lat, lon):
        # type: (float, float) -> Tuple[float, float, float]
        x, y, z = geodetic_to_ecef(lat, lon)
        dx, dy, dz = x - self.o[0], y - self.o[1], z - self.o[2]
        e = -self.sl * dx + self.cl * dy
        n = -self.sp * self.cl * dx - self.sp * self.sl * dy + self.cp * dz
        u = self.cp * self.cl * dx + self.cp * self.sl * dy + self.sp * dz
        return e, n, u

    @staticmethod
    def radii(lat_deg):
        # type: (float) -> Tuple[float, float]
        """Meridian (M) and prime-vertical (N) radii of curvature."""
        s = math.sin(math.radians(lat_deg))
        w = 1.0 - WGS84_E2 * s * s
        return WGS84_A * (1.0 - WGS84_E2) / (w * math.sqrt(w)), WGS84_A / math.sqrt(w)

    def inverse(self, x, y):
        # type: (float, float) -> Tuple[float, float]
        """(east, north) metres -> (lat, lon) on the ellipsoid whose forward() east/north equal (x, y)."""
        lat, lon = self.lat0, self.lon0
        for _ in range(30):
            e, n, _u = self.forward(lat, lon)
            rx, ry = x - e, y - n
            if abs(rx) < 1e-8 and abs(ry) < 1e-8:  # 10 nm: ECEF doubles resolve ~1 nm at Earth radius
                return lat, lon
            m, nn = self.radii(lat)
            lat += math.degrees(ry / m)
            lon += math.degrees(rx / (nn * math.cos(math.radians(lat))))
        raise AssertionError("ENU inverse did not converge at (%.3f, %.3f)" % (x, y))


def fmt_deg(v):
    # type: (float) -> str
    """JOSM writes 11 decimals with trailing zeros dropped."""
    s = "%.11f" % v
    s = s.rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def fmt_num(v, nd=3):
    # type: (float, int) -> str
    s = ("%." + str(nd) + "f") % v
    s = s.rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


# --------------------------------------------------------------------------------------------------------------
# Layout (building-local metres).  Building 30 m x 16 m, two levels of 3.2 m; corridor 2 m wide at v 7..9.
# --------------------------------------------------------------------------------------------------------------
def R(u0, v0, u1, v1):
    # type: (float, float, float, float) -> List[Tuple[float, float]]
    return [(u0, v0), (u1, v0), (u1, v1), (u0, v1)]


FLOOR_H = 3.2
BUILDING = "demo_building"
L_RESTROOM = [(5.5, 9), (9, 9), (9, 16), (3, 16), (3, 11.5), (5.5, 11.5)]      # wraps around the elevator
L_KITCHEN = [(9, 9), (15, 9), (15, 16), (12, 16), (12, 12.5), (9, 12.5)]       # wraps around the pantry
T_CORRIDOR_2 = [(0, 7), (30, 7), (30, 9), (17, 9), (17, 16), (15, 16), (15, 9), (0, 9)]  # with a north branch

# name, areaType, level, corners, parent, usage, height, code (ASCII plan), label point or None, description
AREAS = [
    (BUILDING, "structure", "1;2", R(0, 0, 30, 16), None, None, 2 * FLOOR_H, "", None, None),
    ("floor_1", "structure", "1", R(0, 0, 30, 16), BUILDING, None, FLOOR_H, "", None, None),
    ("floor_2", "structure", "2", R(0, 0, 30, 16), BUILDING, None, FLOOR_H, "", None, None),
    # --- spanning both levels (parent: the building) ---
    ("stairs", "room", "1;2", R(0, 9, 3, 16), BUILDING, "stairs", 2 * FLOOR_H, "ST", None,
     "A switchback concrete staircase with handrails between floor 1 and floor 2; a fire door opens onto the "
     "corridor of each floor."),
    ("elevator", "room", "1;2", R(3, 9, 5.5, 11.5), BUILDING, "elevator", 2 * FLOOR_H, "EL", None,
     "A small passenger elevator car with brushed steel walls and a button panel, serving floor 1 and floor 2."),
    # --- level 1 ---
    ("1F corridor", "room", "1", R(0, 7, 30, 9), "floor_1", "corridor", FLOOR_H, "1F corridor", (20.0, 8.0),
     "A long, brightly lit corridor running the length of floor 1 with doors to the lobby, kitchen, lounge, "
     "lab and offices; a fire extinguisher and a vending machine stand along the walls."),
    ("1F restroom", "room", "1", L_RESTROOM, "floor_1", "restroom", FLOOR_H, "WC", (7.25, 13.0),
     "A tiled restroom with toilet stalls, a sink under a wide mirror, a hand dryer and a paper towel "
     "dispenser."),
    ("kitchen", "room", "1", L_KITCHEN, "floor_1", "kitchen", FLOOR_H, "KITCHEN", (12.0, 10.8),
     "A staff kitchen with a sink, fridge, microwave and coffee machine on the counters and a small dining "
     "table with chairs; people prepare drinks and lunch here."),
    ("pantry", "room", "1", R(9, 12.5, 12, 16), "floor_1", "pantry", FLOOR_H, "PANTRY", None,
     "A narrow pantry behind the kitchen with shelves of dry food and drinks, a chest freezer and a water "
     "cooler."),
    ("lounge", "room", "1", R(15, 9, 22, 16), "floor_1", "lounge", FLOOR_H, "LOUNGE", None,
     "A relaxed lounge with a sofa, an armchair and a coffee table facing a wall-mounted TV; staff take "
     "breaks and chat here."),
    ("meeting room", "room", "1", R(22, 9, 30, 16), "floor_1", "meeting_room", FLOOR_H, "MEETING", None,
     "A large meeting room with a long conference table surrounded by chairs, a ceiling projector with a "
     "screen and a whiteboard."),
    ("lobby", "room", "1", R(0, 0, 9, 7), "floor_1", "lobby", FLOOR_H, "LOBBY", None,
     "The entrance lobby behind automatic glass doors, with a reception desk, a bench for visitors and a "
     "potted plant; it opens wide onto the corridor."),
    ("copy room", "room", "1", R(9, 0, 12, 7), "floor_1", "copy_room", FLOOR_H, "COPY", None,
     "A narrow copy room with a large photocopier, a printer, a paper shredder and a shelf of office "
     "supplies."),
    ("storage room", "room", "1", R(12, 0, 15, 7), "floor_1", "storage", FLOOR_H, "STORE", None,
     "A storage room lined with metal shelves holding cardboard boxes and cleaning supplies; a vacuum cleaner "
     "and a ladder stand in the corners."),
    ("office 101", "room", "1", R(15, 0, 19, 7), "floor_1", "office", FLOOR_H, "101", None,
     "The facility manager's office with a desk and monitor, an office chair, a bookshelf and a potted "
     "plant by the window."),
    ("robotics lab", "room", "1", R(19, 0, 30, 7), "floor_1", "lab", FLOOR_H, "ROBOTICS LAB", None,
     "A spacious robotics lab with a robot arm on a table, a mobile robot, a workbench with a soldering "
     "station and an oscilloscope, and a 3D printer in the corner."),
    ("forecourt", "outside", "1", R(2, -4, 7, 0), None, None, None, "FORECOURT", None,
     "The paved forecourt in front of the main entrance, under a glass canopy."),
    # --- level 2 ---
    ("2F corridor", "room", "2", T_CORRIDOR_2, "floor_2", "corridor", FLOOR_H, "2F corridor", (23.0, 8.0),
     "A T-shaped corridor on floor 2 with a short branch to the north; doors lead to the offices, the "
     "library, the seminar room and the open office."),
    ("2F restroom", "room", "2", L_RESTROOM, "floor_2", "restroom", FLOOR_H, "WC", (7.25, 13.0),
     "A tiled restroom on floor 2 with toilet stalls, a sink and a paper towel dispenser."),
    ("office 201", "room", "2", R(9, 9, 12, 13), "floor_2", "office", FLOOR_H, "201", None,
     "A small office with a desk facing the wall, a monitor, an office chair and a tall bookshelf full of "
     "binders."),
    ("office 202", "room", "2", R(12, 9, 15, 13), "floor_2", "office", FLOOR_H, "202", None,
     "A small windowless office with a desk and monitor, an office chair and a potted plant."),
    ("2F storage room", "room", "2", R(9, 13, 15, 16), "floor_2", "storage", FLOOR_H, "STORE 2", None,
     "A windowless storage room with metal shelving for spare chairs, archived document boxes and office "
     "supplies."),
    ("office 203", "room", "2", R(17, 9, 20, 13), "floor_2", "office", FLOOR_H, "203", None,
     "A small office with a desk, a laptop, an office chair and a grey filing cabinet."),
    ("server room", "room", "2", R(17, 13, 20, 16), "floor_2", "server_room", FLOOR_H, "SRV", None,
     "A cooled server room with two racks of servers and network switches, cable trays overhead and a "
     "constant hum of fans."),
    ("small meeting room", "room", "2", R(20, 9, 25, 16), "floor_2", "meeting_room", FLOOR_H, "SMALL MTG", None,
     "A small meeting room with a conference table and chairs, a wall-mounted TV for video calls and a "
     "whiteboard."),
    ("office 204", "room", "2", R(25, 9, 30, 16), "floor_2", "office", FLOOR_H, "204", None,
     "A corner office with a desk and monitor, an office chair, a bookshelf and a round table for small "
     "meetings; a potted plant stands by the window."),
    ("seminar room", "room", "2", R(0, 0, 11, 7), "floor_2", "seminar_room", FLOOR_H, "SEMINAR", None,
     "A seminar room with rows of chairs facing a projector screen, a lectern at the front and a ceiling "
     "projector."),
    ("library", "room", "2", R(11, 0, 19, 7), "floor_2", "library", FLOOR_H, "LIBRARY", None,
     "A quiet library with tall bookshelves along the walls, a reading table with chairs and an armchair in "
     "the corner."),
    ("open office", "room", "2", R(19, 0, 30, 7), "floor_2", "office", FLOOR_H, "OPEN OFFICE", None,
     "An open-plan office with rows of desks, monitors and office chairs, a shared printer and a water "
     "dispenser."),
]

# level, from (the room), to, (u0, v0), (u1, v1) on the shared wall, passage_type.  Names are D<level>-<nn>.
PASSAGES = [
    ("1", "stairs", "1F corridor", (0.4, 9), (1.3, 9), "handle"),
    ("1", "elevator", "1F corridor", (3.8, 9), (4.7, 9), "automatic"),
    ("1", "1F restroom", "1F corridor", (6.8, 9), (7.7, 9), "handle"),
    ("1", "kitchen", "1F corridor", (13.0, 9), (13.9, 9), "handle"),
    ("1", "pantry", "kitchen", (10.5, 12.5), (11.4, 12.5), "handle"),
    ("1", "lounge", "kitchen", (15, 9.6), (15, 10.5), "sliding_door"),
    ("1", "lounge", "1F corridor", (17.0, 9), (18.6, 9), "handle"),        # double door
    ("1", "meeting room", "1F corridor", (23.0, 9), (23.9, 9), "handle"),
    ("1", "meeting room", "1F corridor", (28.6, 9), (29.5, 9), "handle"),
    ("1", "lobby", "1F corridor", (3.0, 7), (7.0, 7), "open"),             # 4 m opening
    ("1", "lobby", "forecourt", (3.7, 0), (5.3, 0), "automatic"),          # main entrance, sliding glass
    ("1", "copy room", "1F corridor", (10.0, 7), (10.9, 7), "handle"),
    ("1", "storage room", "1F corridor", (13.6, 7), (14.5, 7), "handle"),
    ("1", "office 101", "1F corridor", (15.5, 7), (16.4, 7), "handle"),
    ("1", "robotics lab", "1F corridor", (21.0, 7), (22.6, 7), "sliding_door"),  # double
    ("1", "robotics lab", "1F corridor", (28.0, 7), (28.9, 7), "handle"),
    ("2", "stairs", "2F corridor", (1.7, 9), (2.6, 9), "handle"),          # switchback: other end of the wall
    ("2", "elevator", "2F corridor", (3.8, 9), (4.7, 9), "automatic"),     # same door nodes as on level 1
    ("2", "2F restroom", "2F corridor", (7.0, 9), (7.9, 9), "handle"),
    ("2", "office 201", "2F corridor", (11.0, 9), (11.9, 9), "handle"),
    ("2", "office 202", "2F corridor", (14.0, 9), (14.9, 9), "handle"),
    ("2", "2F storage room", "2F corridor", (15, 14.0), (15, 14.9), "handle"),
    ("2", "office 203", "2F corridor", (18.0, 9), (18.9, 9), "handle"),
    ("2", "server room", "2F corridor", (17, 14.0), (17, 14.9), "handle"),
    ("2", "small meeting room", "2F corridor", (21.0, 9), (21.9, 9), "handle"),
    ("2", "office 204", "2F corridor", (25.5, 9), (26.4, 9), "handle"),
    ("2", "seminar room", "2F corridor", (1.5, 7), (3.1, 7), "handle"),    # double
    ("2", "seminar room", "2F corridor", (9.0, 7), (9.9, 7), "handle"),
    ("2", "library", "2F corridor", (14.2, 7), (15.8, 7), "handle"),       # double
    ("2", "open office", "2F corridor", (20.0, 7), (20.9, 7), "handle"),
    ("2", "open office", "2F corridor", (28.0, 7), (28.9, 7), "handle"),
]

# room, object name, u, v, z (centroid height above the floor of the room's level, m)
OBJECTS = [
    # lobby
    ("lobby", "reception desk", 6.5, 4.5, 0.55),
    ("lobby", "chair", 6.5, 5.3, 0.5),
    ("lobby", "bench", 0.4, 3.5, 0.45),
    ("lobby", "potted plant", 8.5, 0.5, 0.5),
    # kitchen
    ("kitchen", "fridge", 14.6, 15.55, 0.9),
    ("kitchen", "microwave", 13.7, 15.7, 1.1),
    ("kitchen", "sink", 12.8, 15.7, 0.9),
    ("kitchen", "dish rack", 12.35, 15.65, 0.95),
    ("kitchen", "coffee machine", 14.7, 11.8, 1.0),
    ("kitchen", "kettle", 14.7, 12.4, 1.0),
    ("kitchen", "dining table", 10.5, 10.8, 0.75),
    ("kitchen", "chair", 10.5, 11.6, 0.45),
    # pantry
    ("pantry", "shelf", 9.3, 14.3, 1.0),
    ("pantry", "chest freezer", 11.5, 15.5, 0.45),
    ("pantry", "water cooler", 11.65, 13.3, 0.6),
    # lounge
    ("lounge", "TV", 15.15, 12.5, 1.3),
    ("lounge", "sofa", 21.4, 12.5, 0.45),
    ("lounge", "coffee table", 19.6, 12.5, 0.35),
    ("lounge", "armchair", 18.0, 14.9, 0.45),
    ("lounge", "magazine rack", 21.5, 15.5, 0.4),
    ("lounge", "potted plant", 15.5, 15.5, 0.5),
    # meeting room
    ("meeting room", "conference table", 26.5, 12.5, 0.75),
    ("meeting room", "chair", 26.5, 11.5, 0.45),
    ("meeting room", "chair", 26.5, 13.5, 0.45),
    ("meeting room", "projector", 25.0, 12.5, 2.8),
    ("meeting room", "projector screen", 29.85, 12.5, 1.8),
    ("meeting room", "whiteboard", 26.0, 15.85, 1.4),
    # robotics lab
    ("robotics lab", "workbench", 25.0, 0.6, 0.45),
    ("robotics lab", "soldering station", 24.3, 0.55, 0.95),
    ("robotics lab", "oscilloscope", 25.7, 0.55, 1.05),
    ("robotics lab", "robot arm", 22.0, 3.5, 0.9),
    ("robotics lab", "mobile robot", 23.2, 5.6, 0.25),
    ("robotics lab", "3D printer", 29.4, 1.0, 0.9),
    ("robotics lab", "toolbox", 29.5, 5.4, 0.3),
    ("robotics lab", "chair", 25.0, 1.4, 0.45),
    # storage room
    ("storage room", "shelf", 12.35, 3.5, 1.0),
    ("storage room", "cardboard box", 14.5, 1.0, 0.3),
    ("storage room", "vacuum cleaner", 14.6, 5.6, 0.35),
    ("storage room", "ladder", 12.4, 6.3, 1.0),
    # copy room
    ("copy room", "photocopier", 10.5, 0.6, 0.6),
    ("copy room", "printer", 11.6, 3.5, 0.95),
    ("copy room", "shelf", 9.35, 3.5, 1.0),
    ("copy room", "paper shredder", 11.6, 5.5, 0.35),
    # office 101
    ("office 101", "desk", 17.0, 0.8, 0.75),
    ("office 101", "monitor", 17.0, 0.55, 1.05),
    ("office 101", "office chair", 17.0, 1.6, 0.5),
    ("office 101", "bookshelf", 18.65, 4.5, 1.0),
    ("office 101", "potted plant", 15.45, 6.0, 0.5),
    # 1F restroom
    ("1F restroom", "sink", 8.6, 13.0, 0.85),
    ("1F restroom", "hand dryer", 8.85, 14.5, 1.3),
    ("1F restroom", "paper towel dispenser", 8.85, 11.8, 1.3),
    ("1F restroom", "toilet", 4.0, 15.4, 0.4),
    # 1F corridor
    ("1F corridor", "fire extinguisher", 8.6, 8.8, 0.5),
    ("1F corridor", "vending machine", 24.5, 7.4, 0.9),
    # 2F corridor
    ("2F corridor", "fire extinguisher", 16.0, 15.6, 0.5),
    # 2F restroom
    ("2F restroom", "sink", 8.6, 13.0, 0.85),
    ("2F restroom", "paper towel dispenser", 8.85, 14.2, 1.3),
    ("2F restroom", "toilet", 4.0, 15.4, 0.4),
    # office 201
    ("office 201", "desk", 10.5, 12.55, 0.75),
    ("office 201", "monitor", 10.5, 12.75, 1.05),
    ("office 201", "office chair", 10.5, 11.8, 0.5),
    ("office 201", "bookshelf", 9.3, 10.6, 1.0),
    # office 202
    ("office 202", "desk", 14.55, 11.2, 0.75),
    ("office 202", "monitor", 14.75, 11.2, 1.05),
    ("office 202", "office chair", 13.8, 11.2, 0.5),
    ("office 202", "potted plant", 12.4, 12.6, 0.5),
    # office 203
    ("office 203", "desk", 19.6, 11.5, 0.75),
    ("office 203", "laptop", 19.6, 11.7, 0.8),
    ("office 203", "office chair", 18.9, 11.5, 0.5),
    ("office 203", "filing cabinet", 17.35, 12.6, 0.65),
    # small meeting room
    ("small meeting room", "conference table", 22.5, 13.0, 0.75),
    ("small meeting room", "chair", 22.5, 12.1, 0.45),
    ("small meeting room", "chair", 22.5, 13.9, 0.45),
    ("small meeting room", "whiteboard", 24.85, 13.0, 1.4),
    ("small meeting room", "TV", 22.5, 15.85, 1.4),
    # office 204
    ("office 204", "desk", 27.5, 15.2, 0.75),
    ("office 204", "monitor", 27.5, 15.45, 1.05),
    ("office 204", "office chair", 27.5, 14.4, 0.5),
    ("office 204", "bookshelf", 29.65, 12.5, 1.0),
    ("office 204", "round table", 26.5, 11.0, 0.72),
    ("office 204", "potted plant", 25.4, 15.6, 0.5),
    # seminar room
    ("seminar room", "lectern", 1.5, 2.0, 1.0),
    ("seminar room", "projector screen", 0.15, 3.5, 1.8),
    ("seminar room", "projector", 5.5, 3.5, 2.8),
    ("seminar room", "chair", 6.5, 2.5, 0.45),
    ("seminar room", "chair", 6.5, 4.5, 0.45),
    # library
    ("library", "bookshelf", 13.0, 0.35, 1.0),
    ("library", "bookshelf", 17.0, 0.35, 1.0),
    ("library", "reading table", 15.0, 3.5, 0.75),
    ("library", "chair", 15.0, 4.3, 0.45),
    ("library", "armchair", 18.3, 5.8, 0.45),
    # open office
    ("open office", "desk", 21.0, 0.8, 0.75),
    ("open office", "monitor", 21.0, 0.6, 1.05),
    ("open office", "office chair", 21.0, 1.6, 0.5),
    ("open office", "desk", 24.0, 0.8, 0.75),
    ("open office", "monitor", 24.0, 0.6, 1.05),
    ("open office", "office chair", 24.0, 1.6, 0.5),
    ("open office", "printer", 29.55, 5.0, 0.95),
    ("open office", "water dispenser", 29.55, 3.0, 0.6),
    ("open office", "potted plant", 19.45, 6.5, 0.5),
]

CAMERA_Z = 1.2  # camera height of every viewpoint above the floor, m

# room, u, v, look-at u, look-at v (the yaw points there), VLM answer to "What objects are in this image?"
VIEWPOINTS = [
    ("lobby", 2.5, 2.0, 6.5, 4.5,
     "reception desk, computer monitor, chair, potted plant, bench, umbrella stand, visitor logbook, "
     "pen holder, wall clock, brochure stand, floor mat, glass doors, ceiling lights"),
    ("kitchen", 13.5, 13.5, 13.5, 15.7,
     "refrigerator, microwave oven, sink, faucet, dish rack, plates, mugs, cutting board, toaster, "
     "paper towel roll, spice jars, kitchen cabinets, fruit bowl, power outlet"),
    ("kitchen", 12.8, 10.5, 14.7, 12.1,
     "coffee machine, electric kettle, mugs, coffee beans, sugar jar, tea bags, paper cups, kitchen counter, "
     "water filter pitcher, trash can, wall calendar, spoons"),
    ("pantry", 10.3, 13.3, 10.0, 15.5,
     "shelves, cereal boxes, canned food, instant noodles, paper cups, paper plates, rice bag, bottled water, "
     "snack boxes, chest freezer, tea boxes, coffee pods, plastic containers, napkins"),
    ("lounge", 16.8, 11.0, 21.4, 12.5,
     "sofa, cushions, coffee table, armchair, magazine rack, magazines, floor lamp, rug, board games, "
     "remote control, blanket, side table, wall painting, window blinds"),
    ("lounge", 20.3, 14.3, 15.15, 12.5,
     "television, TV stand, game console, potted plant, wall clock, speaker, rug, coffee table, "
     "window, ceiling light"),
    ("meeting room", 23.2, 12.5, 29.85, 12.5,
     "conference table, office chairs, projector screen, ceiling projector, whiteboard, whiteboard markers, "
     "eraser, speakerphone, laptop, HDMI cable, water bottles, notepads, wall clock, window"),
    ("robotics lab", 24.8, 3.0, 25.0, 0.6,
     "workbench, soldering station, oscilloscope, multimeter, screwdriver set, pliers, wire spools, "
     "breadboard, cable ties, helping hands, magnifying lamp, bench power supply, electrical tape, stool"),
    ("robotics lab", 27.0, 4.2, 29.4, 1.0,
     "3D printer, filament spools, printed parts, toolbox, cordless drill, safety glasses, storage bins, "
     "spare wheels, lidar sensor, cardboard box, rolling cart, extension cord"),
    ("robotics lab", 20.5, 5.8, 22.0, 3.5,
     "robot arm, mobile robot, emergency stop button, laptop, calibration checkerboard, gripper, cables, "
     "camera tripod, robot controller, safety fence, floor markings"),
    ("storage room", 13.5, 4.5, 13.5, 0.5,
     "metal shelves, cardboard boxes, storage bins, mop, bucket, broom, paper towel rolls, toilet paper, "
     "cleaning spray, packing tape, extension cord, light bulbs, step stool"),
    ("copy room", 10.5, 4.8, 10.5, 0.6,
     "photocopier, printer, paper shredder, shelf, stapler, hole punch, envelopes, folders, toner cartridges, "
     "paper cutter, scissors, recycling bin, label maker, rubber stamps"),
    ("office 101", 17.0, 4.2, 17.0, 0.7,
     "desk, monitor, keyboard, computer mouse, office chair, desk lamp, desk phone, sticky notes, pen holder, "
     "stapler, coffee mug, document tray, calendar, potted plant"),
    ("office 201", 11.3, 10.0, 10.5, 12.6,
     "desk, monitor, keyboard, office chair, bookshelf, binders, textbooks, backpack, water bottle, "
     "headphones, desk lamp, sticky notes"),
    ("office 204", 27.5, 11.8, 27.5, 15.2,
     "desk, monitor, office chair, bookshelf, books, framed diploma, potted plant, round table, visitor chair, "
     "coat rack, filing boxes, window blinds"),
    ("small meeting room", 22.5, 10.0, 22.5, 15.85,
     "TV screen, conference table, chairs, whiteboard, markers, video conference camera, speakerphone, "
     "HDMI cable, notebook, water glasses, wall clock"),
    ("seminar room", 9.5, 3.5, 0.15, 3.5,
     "projector screen, lectern, rows of chairs, ceiling projector, microphone, laptop, loudspeakers, "
     "whiteboard, clock, exit sign, window blinds"),
    ("library", 15.0, 5.6, 15.0, 0.35,
     "bookshelves, books, reading table, chairs, armchair, reading lamp, globe, magazines, laptop, notebook, "
     "pencil cup, encyclopedias, wall map, window"),
    ("open office", 22.5, 4.0, 22.5, 0.7,
     "desks, monitors, office chairs, keyboards, laptop, desk lamps, headphones, coffee mugs, sticky notes, "
     "cable organizer, potted plant, monitor arms, notebooks, phone charger"),
    ("open office", 27.0, 4.0, 29.55, 4.0,
     "printer, water dispenser, paper cups, recycling bin, filing cabinet, desk, office chair, window, "
     "ceiling light, notice board"),
]

# Retrieval ground truth.  rooms: acceptable room names, best first.  Checked against the data above.
QUERIES = [
    # --- static: objects mapped as object nodes (rooms = every room holding such a node) ---
    ("coffee machine", "static", "coffee machine", ["kitchen"], None),
    ("where is the 3D printer?", "static", "3D printer", ["robotics lab"], None),
    ("fridge", "static", "fridge", ["kitchen"], None),
    ("I need to heat my lunch in a microwave", "static", "microwave", ["kitchen"], None),
    ("find the robot arm", "static", "robot arm", ["robotics lab"], None),
    ("oscilloscope", "static", "oscilloscope", ["robotics lab"], None),
    ("soldering station", "static", "soldering station", ["robotics lab"], None),
    ("sofa", "static", "sofa", ["lounge"], None),
    ("magazine rack", "static", "magazine rack", ["lounge"], None),
    ("where is the vacuum cleaner?", "static", "vacuum cleaner", ["storage room"], None),
    ("ladder", "static", "ladder", ["storage room"], None),
    ("cardboard box", "static", "cardboard box", ["storage room"], None),
    ("photocopier", "static", "photocopier", ["copy room"], None),
    ("paper shredder", "static", "paper shredder", ["copy room"], None),
    ("hand dryer", "static", "hand dryer", ["1F restroom"], None),
    ("reception desk", "static", "reception desk", ["lobby"], None),
    ("water cooler", "static", "water cooler", ["pantry"], None),
    ("chest freezer", "static", "chest freezer", ["pantry"], None),
    ("kettle", "static", "kettle", ["kitchen"], None),
    ("dish rack", "static", "dish rack", ["kitchen"], None),
    ("lectern", "static", "lectern", ["seminar room"], None),
    ("mobile robot", "static", "mobile robot", ["robotics lab"], None),
    ("vending machine", "static", "vending machine", ["1F corridor"], None),
    ("filing cabinet", "static", "filing cabinet", ["office 203"], None),
    ("find a laptop", "static", "laptop", ["office 203"], None),
    ("toolbox", "static", "toolbox", ["robotics lab"], None),
    ("sink", "static", "sink", ["kitchen", "1F restroom", "2F restroom"], None),
    ("projector", "static", "projector", ["meeting room", "seminar room"], None),
    ("whiteboard", "static", "whiteboard", ["meeting room", "small meeting room"], None),
    ("TV", "static", "TV", ["lounge", "small meeting room"], None),
    ("printer", "static", "printer", ["copy room", "open office"], None),
    ("bookshelf", "static", "bookshelf", ["library", "office 201", "office 204", "office 101"], None),
    ("fire extinguisher", "static", "fire extinguisher", ["1F corridor", "2F corridor"], None),
    # --- constrained: object + room and/or floor; rooms = the one right room ---
    ("monitor in the office on floor 1", "constrained", "monitor", ["office 101"], "1"),
    ("sink in the restroom on level 1", "constrained", "sink", ["1F restroom"], "1"),
    ("sink in the restroom on floor 2", "constrained", "sink", ["2F restroom"], "2"),
    ("chair in the meeting room on floor 1", "constrained", "chair", ["meeting room"], "1"),
    ("chair in the meeting room on floor 2", "constrained", "chair", ["small meeting room"], "2"),
    ("TV in the meeting room on level 2", "constrained", "TV", ["small meeting room"], "2"),
    ("TV in the lounge", "constrained", "TV", ["lounge"], "1"),
    ("projector in the seminar room", "constrained", "projector", ["seminar room"], "2"),
    ("projector on floor 1", "constrained", "projector", ["meeting room"], "1"),
    ("bookshelf in office 204", "constrained", "bookshelf", ["office 204"], "2"),
    ("monitor in the open office", "constrained", "monitor", ["open office"], "2"),
    ("potted plant in the lobby", "constrained", "potted plant", ["lobby"], "1"),
    ("printer on floor 2", "constrained", "printer", ["open office"], "2"),
    ("fire extinguisher on level 2", "constrained", "fire extinguisher", ["2F corridor"], "2"),
    ("whiteboard on floor 1", "constrained", "whiteboard", ["meeting room"], "1"),
    ("shelf in the pantry", "constrained", "shelf", ["pantry"], "1"),
    ("chair in the kitchen", "constrained", "chair", ["kitchen"], "1"),
    ("desk in office 202", "constrained", "desk", ["office 202"], "2"),
    # --- viewpoint_only: named only in viewpoint lists (rooms = rooms whose viewpoints list it) ---
    ("stapler", "viewpoint_only", "stapler", ["copy room", "office 101"], None),
    ("I need a screwdriver", "viewpoint_only", "screwdriver", ["robotics lab"], None),
    ("find a mug", "viewpoint_only", "mug", ["kitchen", "office 101", "open office"], None),
    ("umbrella stand", "viewpoint_only", "umbrella stand", ["lobby"], None),
    ("multimeter", "viewpoint_only", "multimeter", ["robotics lab"], None),
    ("where is the mop?", "viewpoint_only", "mop", ["storage room"], None),
    ("cereal", "viewpoint_only", "cereal", ["pantry"], None),
    ("TV remote control", "viewpoint_only", "remote control", ["lounge"], None),
    ("hole punch", "viewpoint_only", "hole punch", ["copy room"], None),
    ("toaster", "viewpoint_only", "toaster", ["kitchen"], None),
    ("speakerphone", "viewpoint_only", "speakerphone", ["meeting room", "small meeting room"], None),
    ("broom", "viewpoint_only", "broom", ["storage room"], None),
    ("globe", "viewpoint_only", "globe", ["library"], None),
    ("microphone", "viewpoint_only", "microphone", ["seminar room"], None),
    ("3D printer filament", "viewpoint_only", "filament", ["robotics lab"], None),
    # --- unmapped: named nowhere in the map; rooms by common sense ---
    ("find the measuring cup", "unmapped", "measuring cup", ["kitchen", "pantry"], None),
    ("pillow", "unmapped", "pillow", ["lounge"], None),
    ("soap", "unmapped", "soap", ["1F restroom", "2F restroom", "kitchen"], None),
    ("printer paper", "unmapped", "printer paper",
     ["copy room", "storage room", "2F storage room", "open office"], None),
    ("can opener", "unmapped", "can opener", ["kitchen", "pantry"], None),
    ("allen key", "unmapped", "allen key", ["robotics lab", "storage room"], None),
    ("first aid kit", "unmapped", "first aid kit", ["lobby", "robotics lab", "kitchen"], None),
    ("wine glass", "unmapped", "wine glass", ["kitchen", "pantry", "lounge"], None),
    ("laser pointer", "unmapped", "laser pointer", ["meeting room", "seminar room", "small meeting room"], None),
    ("ethernet cable", "unmapped", "ethernet cable", ["server room", "robotics lab", "2F storage room"], None),
    ("blender", "unmapped", "blender", ["kitchen"], None),
    ("dictionary", "unmapped", "dictionary", ["library", "office 204"], None),
    ("external hard drive", "unmapped", "hard drive", ["server room", "robotics lab"], None),
]

# One room per kind of checked property (self-check asserts them).
THROUGH_ROOM = ("pantry", "kitchen")   # reachable only through the kitchen
ENTRY_ROOM = "lobby"


# --------------------------------------------------------------------------------------------------------------
# Model built from the layout
# --------------------------------------------------------------------------------------------------------------
class LayoutError(Exception):
    pass


def fail(msg):
    # type: (str) -> None
    raise LayoutError(msg)


Key = Tuple[int, int]  # a position in integer millimetres, building-local frame


def mm(p):
    # type: (Tuple[float, float]) -> Key
    return (int(round(p[0] * 1000.0)), int(round(p[1] * 1000.0)))


def levels_of(raw):
    # type: (str) -> List[str]
    return [x for x in raw.split(";") if x]


def signed_area(pts):
    # type: (Sequence[Key]) -> float
    s = 0
    for i in range(len(pts)):
        x0, y0 = pts[i]
        x1, y1 = pts[(i + 1) % len(pts)]
        s += x0 * y1 - x1 * y0
    return s / 2.0


def on_segment_interior(p, a, b):
    # type: (Key, Key, Key) -> bool
    """Exact (integer) test: p lies on segment a-b, strictly between the ends."""
    if p == a or p == b:
        return False
    cross = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
    if cross != 0:
        return False
    return min(a[0], b[0]) <= p[0] <= max(a[0], b[0]) and min(a[1], b[1]) <= p[1] <= max(a[1], b[1])


def point_in_polygon(x, y, poly):
    # type: (float, float, Sequence[Tuple[float, float]]) -> bool
    inside = False
    n = len(poly)
    for i in range(n):
        x0, y0 = poly[i]
        x1, y1 = poly[(i + 1) % n]
        if (y0 > y) != (y1 > y):
            xc = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
            if x < xc:
                inside = not inside
    return inside


def dist_to_boundary(x, y, poly):
    # type: (float, float, Sequence[Tuple[float, float]]) -> float
    best = float("inf")
    n = len(poly)
    for i in range(n):
        (x0, y0), (x1, y1) = poly[i], poly[(i + 1) % n]
        dx, dy = x1 - x0, y1 - y0
        t = ((x - x0) * dx + (y - y0) * dy) / (dx * dx + dy * dy)
        t = max(0.0, min(1.0, t))
        best = min(best, math.hypot(x - (x0 + t * dx), y - (y0 + t * dy)))
    return best


class Area(object):
    def __init__(self, name, area_type, level, corners, parent, usage, height, code, label, desc):
        self.name = name
        self.area_type = area_type
        self.level = level
        self.levels = levels_of(level)
        self.corners = [mm(c) for c in corners]            # type: List[Key]
        if signed_area(self.corners) < 0:
            self.corners = [self.corners[0]] + list(reversed(self.corners[1:]))
        self.poly = [(k[0] / 1000.0, k[1] / 1000.0) for k in self.corners]
        self.parent = parent
        self.usage = usage
        self.height = height
        self.code = code
        self.label = label
        self.desc = desc
        self.ring = []                                     # type: List[Key]
        self.way_id = 0

    @property
    def is_room(self):
        return self.area_type == "room"

    def area_m2(self):
        return signed_area(self.corners) / 1e6


class PassageDef(object):
    def __init__(self, idx, level, frm, to, a, b, ptype):
        self.level, self.frm, self.to, self.ptype = level, frm, to, ptype
        self.a, self.b = mm(a), mm(b)
        self.name = ""
        self.way_id = 0
        self.idx = idx

    def width(self):
        return math.hypot(self.b[0] - self.a[0], self.b[1] - self.a[1]) / 1000.0


class Semantic(object):
    def __init__(self, kind, room, u, v, tags, level):
        self.kind, self.room, self.u, self.v, self.tags, self.level = kind, room, u, v, tags, level
        self.node_id = 0


class DemoMap(object):
    def __init__(self):
        self.enu = Enu(ROOT_LAT, ROOT_LON)
        self.areas = [Area(*a) for a in AREAS]
        self.by_name = {}  # type: Dict[Tuple[str, str], Area]
        for a in self.areas:
            for lv in a.levels:
                if (a.name, lv) in self.by_name:
                    fail("area name %r is used twice on level %s" % (a.name, lv))
                self.by_name[(a.name, lv)] = a
        self.area_named = {}  # type: Dict[str, Area]
        for a in self.areas:
            self.area_named.setdefault(a.name, a)
        self.passages = [PassageDef(i, *p) for i, p in enumerate(PASSAGES)]
        counters = {}  # type: Dict[str, int]
        for p in self.passages:
            counters[p.level] = counters.get(p.level, 0) + 1
            p.name = "D%s-%02d" % (p.level, counters[p.level])
        self.semantics = []  # type: List[Semantic]
        self.node_ids = {}   # type: Dict[Key, int]
        self.node_order = []  # type: List[Key]

    # ---- helpers ----
    def area(self, name, level):
        # type: (str, str) -> Area
        a = self.by_name.get((name, level))
        if a is None:
            fail("no area %r on level %s" % (name, level))
        return a

    def frame_xy(self, u, v):
        # type: (float, float) -> Tuple[float, float]
        return u + BUILDING_OFFSET[0], v + BUILDING_OFFSET[1]

    # ---- rings ----
    def build_rings(self):
        for a in self.areas:
            cand = set()  # type: Set[Key]
            for b in self.areas:
                if b is a or not set(a.levels) & set(b.levels):
                    continue
                cand.update(b.corners)
            if a.area_type != "structure":
                for p in self.passages:
                    if a.name in (p.frm, p.to) and p.level in a.levels:
                        cand.update((p.a, p.b))
            ring = []  # type: List[Key]
            n = len(a.corners)
            for i in range(n):
                c0, c1 = a.corners[i], a.corners[(i + 1) % n]
                ring.append(c0)
                inner = [k for k in cand if on_segment_interior(k, c0, c1)]
                inner.sort(key=lambda k: (k[0] - c0[0]) ** 2 + (k[1] - c0[1]) ** 2)
                ring.extend(inner)
            ring.append(ring[0])
            a.ring = ring

    # ---- semantic nodes ----
    def build_semantics(self):
        for room, name, u, v, z in OBJECTS:
            a = self._room_for(room)
            self.semantics.append(Semantic("object", room, u, v, {
                "level": a.level, "osmAG:parent": room, "semantic_osmAG:object_name": name,
                "semantic_osmAG:z": fmt_num(z)}, a.level))
        for room, u, v, lu, lv, observed in VIEWPOINTS:
            a = self._room_for(room)
            yaw = math.atan2(lv - v, lu - u)
            self.semantics.append(Semantic("viewpoint", room, u, v, {
                "level": a.level, "osmAG:parent": room, "semantic_osmAG:observed_object": observed,
                "semantic_osmAG:yaw": fmt_num(yaw, 4), "semantic_osmAG:z": fmt_num(CAMERA_Z)}, a.level))

    def _room_for(self, room):
        # type: (str) -> Area
        a = self.area_named.get(room)
        if a is None or not a.is_room or len(a.levels) != 1:
            fail("semantic node parent %r is not a single-level room" % room)
        return a

    # ---- ids ----
    def assign_ids(self):
        nid = -1000
        self.root_id = nid
        for a in self.areas:
            for k in a.ring:
                if k not in self.node_ids:
                    nid -= 1
                    self.node_ids[k] = nid
                    self.node_order.append(k)
        for p in self.passages:
            for k in (p.a, p.b):
                if k not in self.node_ids:
                    fail("passage %s node %s is in no area ring" % (p.name, k))
        for s in self.semantics:
            nid -= 1
            s.node_id = nid
        wid = -5000
        for a in self.areas:
            wid -= 1
            a.way_id = wid
        for p in self.passages:
            wid -= 1
            p.way_id = wid

    # ---- checks ----
    def check(self):
        self._check_rings()
        self._check_passages()
        self._check_partition()
        self._check_hierarchy()
        self._check_semantics()
        self._check_reachability()
        self._check_geodesy()
        self._check_queries()

    def _check_rings(self):
        for a in self.areas:
            if a.ring[0] != a.ring[-1]:
                fail("ring of %r is not closed" % a.name)
            distinct = a.ring[:-1]
            if len(set(distinct)) != len(distinct):
                fail("ring of %r repeats a vertex" % a.name)
            if len(set(distinct)) < 3:
                fail("ring of %r has fewer than 3 distinct points" % a.name)
            for i in range(len(a.corners)):
                c0, c1 = a.corners[i], a.corners[(i + 1) % len(a.corners)]
                if c0[0] != c1[0] and c0[1] != c1[1]:
                    fail("wall %s-%s of %r is not axis-aligned (the layout uses orthogonal walls)" % (c0, c1, a.name))
            if a.is_room and not a.desc:
                fail("room %r has no description" % a.name)
            # T-junction freedom: every corner of another area on a shared level lying on a's wall is a vertex.
            for b in self.areas:
                if b is a or not set(a.levels) & set(b.levels):
                    continue
                for k in b.corners:
                    for i in range(len(distinct)):
                        if on_segment_interior(k, a.ring[i], a.ring[i + 1]):
                            fail("corner %s of %r lies inside a wall of %r without being its vertex" % (k, b.name, a.name))

    def _check_passages(self):
        names = set()  # type: Set[Tuple[str, str]]
        for p in self.passages:
            if (p.name, p.level) in names:
                fail("passage name %s repeats on level %s" % (p.name, p.level))
            names.add((p.name, p.level))
            if len(levels_of(p.level)) != 1:
                fail("passage %s must be on exactly one level" % p.name)
            w = p.width()
            if p.ptype != "open" and not 0.8 <= w <= 1.7:
                fail("door %s is %.2f m wide (doors are 0.8-1.7 m)" % (p.name, w))
            if p.ptype == "open" and w < 0.8:
                fail("opening %s is too narrow (%.2f m)" % (p.name, w))
            for end in (p.frm, p.to):
                a = self.area(end, p.level)
                if a.area_type == "structure":
                    fail("passage %s connects structure %r" % (p.name, end))
                # both nodes on one wall (edge) of the area's corner polygon, and consecutive in its ring
                on_wall = False
                for i in range(len(a.corners)):
                    c0, c1 = a.corners[i], a.corners[(i + 1) % len(a.corners)]
                    if all(k in (c0, c1) or on_segment_interior(k, c0, c1) for k in (p.a, p.b)):
                        on_wall = True
                if not on_wall:
                    fail("passage %s does not lie on a wall of %r" % (p.name, end))
                ring = a.ring[:-1]
                if p.a not in ring or p.b not in ring:
                    fail("passage %s nodes are not vertices of %r" % (p.name, end))
                i, j = ring.index(p.a), ring.index(p.b)
                if (i - j) % len(ring) not in (1, len(ring) - 1):
                    fail("passage %s nodes are not consecutive in the ring of %r" % (p.name, end))
            if p.frm == p.to:
                fail("passage %s connects %r to itself" % (p.name, p.frm))

    def _check_partition(self):
        """On each level, the level's rooms (incl. multi-level ones) tile the floor outline exactly."""
        for lv in ("1", "2"):
            floor = self.area("floor_%s" % lv, lv)
            rooms = [a for a in self.areas if a.is_room and lv in a.levels]
            outside = [a for a in self.areas if a.area_type == "outside" and lv in a.levels]
            total = sum(r.area_m2() for r in rooms)
            if abs(total - floor.area_m2()) > 1e-6:
                fail("rooms on level %s cover %.3f m2, the floor %.3f m2" % (lv, total, floor.area_m2()))
            x = -5.875
            while x < 35.0:
                y = -5.875
                while y < 20.0:
                    hits = [r.name for r in rooms if point_in_polygon(x, y, r.poly)]
                    in_floor = point_in_polygon(x, y, floor.poly)
                    if in_floor and len(hits) != 1:
                        fail("level %s point (%.3f, %.3f) lies in %d rooms %s" % (lv, x, y, len(hits), hits))
                    if not in_floor and hits:
                        fail("level %s point (%.3f, %.3f) is in %s but outside the floor" % (lv, x, y, hits))
                    if in_floor and any(point_in_polygon(x, y, o.poly) for o in outside):
                        fail("an outside area overlaps floor %s" % lv)
                    y += 0.25
                x += 0.25

    def _check_hierarchy(self):
        for a in self.areas:
            if a.parent is None:
                if a.area_type == "room":
                    fail("room %r has no parent" % a.name)
                continue
            parents = [self.by_name.get((a.parent, lv)) for lv in a.levels]
            if any(p is None for p in parents):
                fail("parent %r of %r is missing on one of its levels" % (a.parent, a.name))
            for p in parents:
                if p.area_type != "structure":
                    fail("parent %r of %r is not a structure" % (a.parent, a.name))
                if not all(point_in_polygon(x, y, p.poly) or dist_to_boundary(x, y, p.poly) < 1e-9
                           for x, y in a.poly):
                    fail("%r is not inside its parent %r" % (a.name, a.parent))
            if a.is_room and len(a.levels) == 1 and a.parent != "floor_%s" % a.level:
                fail("room %r on level %s must have parent floor_%s" % (a.name, a.level, a.level))
            if a.is_room and len(a.levels) > 1 and a.parent != BUILDING:
                fail("multi-level room %r must have parent %s" % (a.name, BUILDING))

    def _check_semantics(self):
        seen = {}  # type: Dict[Tuple[str, int, int], str]
        n_obj = n_vp = 0
        vp_rooms = set()  # type: Set[str]
        obj_rooms = set()  # type: Set[str]
        for s in self.semantics:
            a = self._room_for(s.room)
            d = dist_to_boundary(s.u, s.v, a.poly)
            if not point_in_polygon(s.u, s.v, a.poly):
                fail("%s at (%.2f, %.2f) lies outside its room %r" % (s.kind, s.u, s.v, s.room))
            key = (s.level, int(round(s.u * 1000)), int(round(s.v * 1000)))
            if key in seen:
                fail("two semantic nodes at (%.2f, %.2f) on level %s" % (s.u, s.v, s.level))
            seen[key] = s.room
            if s.kind == "object":
                n_obj += 1
                obj_rooms.add(s.room)
                if d < 0.1:
                    fail("object %r is %.2f m from a wall of %r (>= 0.1 m)" % (
                        s.tags["semantic_osmAG:object_name"], d, s.room))
            else:
                n_vp += 1
                vp_rooms.add(s.room)
                if d < 0.5:
                    fail("viewpoint at (%.2f, %.2f) is %.2f m from a wall of %r (>= 0.5 m)" % (s.u, s.v, d, s.room))
                items = [x.strip() for x in s.tags["semantic_osmAG:observed_object"].split(",")]
                if not 8 <= len(items) <= 20 or any(not x for x in items) or len(set(items)) != len(items):
                    fail("viewpoint in %r lists %d items (8-20, distinct, non-empty)" % (s.room, len(items)))
        for room, u, v, lu, lv, _ in VIEWPOINTS:
            if math.hypot(lu - u, lv - v) < 0.5:
                fail("viewpoint in %r looks at a point too close to it" % room)
        if n_obj < 40 or n_vp < 15:
            fail("need >= 40 object nodes and >= 15 viewpoints (have %d, %d)" % (n_obj, n_vp))
        rooms = [a for a in self.areas if a.is_room]
        if not any(r.name not in obj_rooms and r.name not in vp_rooms and len(r.levels) == 1
                   and r.usage != "corridor" for r in rooms):
            fail("need one room without semantic nodes")

    def _check_reachability(self):
        rooms = [a for a in self.areas if a.is_room]
        adj = {}  # type: Dict[str, Set[str]]
        doors = {}  # type: Dict[str, int]
        for p in self.passages:
            adj.setdefault(p.frm, set()).add(p.to)
            adj.setdefault(p.to, set()).add(p.frm)
            doors[p.frm] = doors.get(p.frm, 0) + 1
            doors[p.to] = doors.get(p.to, 0) + 1
        seen = {ENTRY_ROOM}
        todo = [ENTRY_ROOM]
        while todo:
            cur = todo.pop()
            for nxt in sorted(adj.get(cur, ())):
                if nxt not in seen:
                    seen.add(nxt)
                    todo.append(nxt)
        for r in rooms:
            if r.name not in seen:
                fail("room %r is not reachable from the %s" % (r.name, ENTRY_ROOM))
        # per level through that level's passages only: every room reaches its level's corridor
        for lv in ("1", "2"):
            corridor = "%sF corridor" % lv
            ladj = {}  # type: Dict[str, Set[str]]
            for p in self.passages:
                if p.level == lv:
                    ladj.setdefault(p.frm, set()).add(p.to)
                    ladj.setdefault(p.to, set()).add(p.frm)
            seen = {corridor}
            todo = [corridor]
            while todo:
                cur = todo.pop()
                for nxt in sorted(ladj.get(cur, ())):
                    if nxt not in seen:
                        seen.add(nxt)
                        todo.append(nxt)
            for r in rooms:
                if lv in r.levels and r.name not in seen:
                    fail("room %r does not reach %s on level %s" % (r.name, corridor, lv))
        if not any(doors.get(r.name, 0) >= 2 and len(r.levels) == 1 for r in rooms):
            fail("need a room with two doors")
        inner, via = THROUGH_ROOM
        if adj.get(inner) != {via}:
            fail("%r must be reachable only through %r" % (inner, via))
        for name in ("stairs", "elevator"):
            for lv in ("1", "2"):
                if not any(p.level == lv and name in (p.frm, p.to) and "%sF corridor" % lv in (p.frm, p.to)
                           for p in self.passages):
                    fail("%s has no passage to the corridor on level %s" % (name, lv))

    def _check_geodesy(self):
        worst = 0.0
        for k in self.node_order + [None]:  # None = root
            x, y = (0.0, 0.0) if k is None else self.frame_xy(k[0] / 1000.0, k[1] / 1000.0)
            lat, lon = self.latlon(x, y)
            e, n, _ = self.enu.forward(float(lat), float(lon))
            worst = max(worst, math.hypot(e - x, n - y))
        for s in self.semantics:
            x, y = self.frame_xy(s.u, s.v)
            lat, lon = self.latlon(x, y)
            e, n, _ = self.enu.forward(float(lat), float(lon))
            worst = max(worst, math.hypot(e - x, n - y))
        if worst >= 1e-3:
            fail("lat/lon round trip error %.6f m >= 1 mm" % worst)
        self.geo_worst = worst
        # and the inverse is more than a spherical approximation: compare against one at the far corner
        x, y = self.frame_xy(30.0, 16.0)
        lat, lon = self.enu.inverse(x, y)
        e, n, _ = self.enu.forward(lat, lon)
        if math.hypot(e - x, n - y) > 1e-6:
            fail("ENU inverse is inaccurate")

    def latlon(self, x, y):
        # type: (float, float) -> Tuple[str, str]
        lat, lon = self.enu.inverse(x, y)
        return fmt_deg(lat), fmt_deg(lon)

    def all_text(self):
        # type: () -> List[str]
        out = []
        for a in self.areas:
            out += [a.name, a.desc or "", a.usage or ""]
        for p in self.passages:
            out.append(p.name)
        for s in self.semantics:
            out += [v for k, v in s.tags.items() if k in ("semantic_osmAG:object_name",
                                                          "semantic_osmAG:observed_object")]
        return [t.lower() for t in out]

    def _check_queries(self):
        objects_in = {}  # type: Dict[str, Set[str]]
        for s in self.semantics:
            if s.kind == "object":
                objects_in.setdefault(s.tags["semantic_osmAG:object_name"], set()).add(s.room)
        vp_lists = [(s.room, s.tags["semantic_osmAG:observed_object"].lower()) for s in self.semantics
                    if s.kind == "viewpoint"]
        texts = self.all_text()
        non_vp_text = [a.name.lower() for a in self.areas] + [(a.desc or "").lower() for a in self.areas] + \
            [o.lower() for o in objects_in]
        kinds = {}  # type: Dict[str, int]
        seen_q = set()  # type: Set[str]
        for q, kind, obj, rooms, level in QUERIES:
            kinds[kind] = kinds.get(kind, 0) + 1
            if q in seen_q:
                fail("query %r repeats" % q)
            seen_q.add(q)
            if not rooms or len(set(rooms)) != len(rooms):
                fail("query %r: rooms must be non-empty and distinct" % q)
            for r in rooms:
                a = self.area_named.get(r)
                if a is None or not a.is_room:
                    fail("query %r names unknown room %r" % (q, r))
            if level is not None and level not in ("1", "2"):
                fail("query %r: bad level %r" % (q, level))
            pat = re.compile(r"\b" + re.escape(obj.lower()) + r"(s|es)?\b")
            if kind == "static":
                if set(rooms) != objects_in.get(obj, set()):
                    fail("static query %r: rooms %s != rooms holding %r %s" % (
                        q, rooms, obj, sorted(objects_in.get(obj, set()))))
            elif kind == "constrained":
                if len(rooms) != 1 or rooms[0] not in objects_in.get(obj, set()):
                    fail("constrained query %r: %r is not in %s" % (q, obj, rooms))
                if level is None or self.area_named[rooms[0]].level != level:
                    fail("constrained query %r: level must be the room's level" % q)
                same = [r for r in objects_in[obj] if self.area_named[r].level == level]
                if ("floor" in q or "level" in q) and "room" not in q and "office" not in q and same != rooms:
                    fail("constrained query %r: %r is on level %s in %s" % (q, obj, level, sorted(same)))
            elif kind == "viewpoint_only":
                if any(obj.lower() in t for t in non_vp_text):
                    fail("viewpoint_only %r appears outside viewpoint lists" % obj)
                listed = {r for r, t in vp_lists if pat.search(t)}
                if set(rooms) != listed:
                    fail("viewpoint_only %r: rooms %s != rooms whose viewpoints list it %s" % (
                        obj, rooms, sorted(listed)))
            elif kind == "unmapped":
                if any(obj.lower() in t for t in texts):
                    fail("unmapped %r appears in the map" % obj)
            else:
                fail("query %r has unknown kind %r" % (q, kind))
        need = {"static": 20, "constrained": 10, "viewpoint_only": 10, "unmapped": 10}
        for k, n in need.items():
            if kinds.get(k, 0) < n:
                fail("need >= %d %s queries (have %d)" % (n, k, kinds.get(k, 0)))

    # ---- output ----
    def to_osm(self):
        # type: () -> str
        lines = ["<?xml version='1.0' encoding='UTF-8'?>", "<osm version='0.6' generator='JOSM'>"]
        lat, lon = self.latlon(0.0, 0.0)
        lines += node_xml(self.root_id, lat, lon, {"name": "root"})
        for k in self.node_order:
            lat, lon = self.latlon(*self.frame_xy(k[0] / 1000.0, k[1] / 1000.0))
            lines += node_xml(self.node_ids[k], lat, lon, {})
        for s in self.semantics:
            lat, lon = self.latlon(*self.frame_xy(s.u, s.v))
            lines += node_xml(s.node_id, lat, lon, s.tags)
        for a in self.areas:
            tags = {"osmAG:type": "area", "osmAG:areaType": a.area_type, "name": a.name, "level": a.level}
            if a.height is not None:
                tags["height"] = fmt_num(a.height)
            if a.area_type == "room":
                tags["indoor"] = "room"
            elif a.area_type == "structure":
                tags["indoor"] = "area"
            if a.parent:
                tags["osmAG:parent"] = a.parent
            if a.usage:
                tags["osmAG:area_usage"] = a.usage
            if a.desc:
                tags["semantic_osmAG:description"] = a.desc
            lines += way_xml(a.way_id, [self.node_ids[k] for k in a.ring], tags)
        for p in self.passages:
            tags = {"osmAG:type": "passage", "osmAG:from": p.frm, "osmAG:to": p.to, "level": p.level,
                    "osmAG:passage_type": p.ptype, "name": p.name}
            lines += way_xml(p.way_id, [self.node_ids[p.a], self.node_ids[p.b]], tags)
        lines.append("</osm>")
        return "\n".join(lines) + "\n"

    def queries_json(self):
        # type: () -> str
        out = []
        for q, kind, obj, rooms, level in QUERIES:
            d = {"query": q, "kind": kind, "object": obj, "rooms": list(rooms)}
            if level is not None:
                d["level"] = level
            out.append(d)
        # one query per line: readable, and diffs stay small
        return "[\n" + ",\n".join("  " + json.dumps(d, ensure_ascii=False) for d in out) + "\n]\n"


def esc(s):
    # type: (str) -> str
    return (s.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;").replace('"', "&quot;")
            .replace("'", "&apos;"))


def node_xml(nid, lat, lon, tags):
    # type: (int, str, str, Dict[str, str]) -> List[str]
    head = "  <node id='%d' action='modify' visible='true' lat='%s' lon='%s'" % (nid, lat, lon)
    if not tags:
        return [head + " />"]
    return [head + ">"] + ["    <tag k='%s' v='%s' />" % (esc(k), esc(tags[k])) for k in sorted(tags)] + ["  </node>"]


def way_xml(wid, refs, tags):
    # type: (int, List[int], Dict[str, str]) -> List[str]
    return (["  <way id='%d' action='modify' visible='true'>" % wid] + ["    <nd ref='%d' />" % r for r in refs] +
            ["    <tag k='%s' v='%s' />" % (esc(k), esc(tags[k])) for k in sorted(tags)] + ["  </way>"])


# --------------------------------------------------------------------------------------------------------------
# Markdown description with ASCII floor plans
# --------------------------------------------------------------------------------------------------------------
def ascii_plan(m, lv):
    # type: (DemoMap, str) -> str
    sx, sy = 0.25, 0.5          # metres per column / per row (a character cell is about twice as tall as wide)
    u_min, u_max = 0.0, 30.0
    v_min = -4.0 if lv == "1" else 0.0
    v_max = 16.0
    cols = int(round((u_max - u_min) / sx)) + 1
    rows = int(round((v_max - v_min) / sy)) + 1
    g = [[" "] * cols for _ in range(rows)]

    def cell(u, v):
        return int(round((v_max - v) / sy)), int(round((u - u_min) / sx))

    shown = [a for a in m.areas if a.area_type != "structure" and lv in a.levels]
    for a in shown:
        for i in range(len(a.corners)):
            (u0, v0), (u1, v1) = a.poly[i], a.poly[(i + 1) % len(a.poly)]
            r0, c0 = cell(u0, v0)
            r1, c1 = cell(u1, v1)
            if r0 == r1:
                for c in range(min(c0, c1), max(c0, c1) + 1):
                    if g[r0][c] in (" ", "-"):
                        g[r0][c] = "-"
                    elif g[r0][c] == "|":
                        g[r0][c] = "+"
            else:
                for r in range(min(r0, r1), max(r0, r1) + 1):
                    if g[r][c0] in (" ", "|"):
                        g[r][c0] = "|"
                    elif g[r][c0] == "-":
                        g[r][c0] = "+"
        for (u, v) in a.poly:
            r, c = cell(u, v)
            g[r][c] = "+"
    for p in m.passages:
        if p.level != lv:
            continue
        (ua, va), (ub, vb) = (p.a[0] / 1000.0, p.a[1] / 1000.0), (p.b[0] / 1000.0, p.b[1] / 1000.0)
        ra, ca = cell(ua, va)
        rb, cb = cell(ub, vb)
        if ra == rb:
            for c in range(min(ca, cb), max(ca, cb) + 1):
                g[ra][c] = " "
        else:
            for r in range(min(ra, rb), max(ra, rb) + 1):
                g[r][ca] = " "
    for s in m.semantics:
        if s.level != lv:
            continue
        r, c = cell(s.u, s.v)
        if g[r][c] == " ":
            g[r][c] = "o" if s.kind == "object" else "V"
    for a in shown:
        if not a.code:
            continue
        if a.label:
            lu, lv_ = a.label
        else:
            lu = sum(p[0] for p in a.poly) / len(a.poly)
            lv_ = sum(p[1] for p in a.poly) / len(a.poly)
        r, c = cell(lu, lv_)
        text = a.code
        c0 = max(1, c - len(text) // 2)
        for i, ch in enumerate(text):
            if 0 < c0 + i < cols - 1:
                g[r][c0 + i] = ch
    body = ["".join(row).rstrip() for row in g]
    return "\n".join(body)


DOC_HEAD = """# demo_building.osm: the project's demo semantic-osmAG map

`maps/demo_building.osm` is a synthetic two-storey office building in osmAG (OpenStreetMap XML 0.6, JOSM
style) with this project's `semantic_osmAG:*` tags: object nodes, VLM viewpoints and room descriptions.
It is the one fixture the map model, the LLM prompt builder, the offline retriever, the planners and the
ROS nodes are tested against. `maps/demo_building_queries.json` is retrieval ground truth over it.

**Generated, do not edit by hand.** All three files (`.osm`, `_queries.json`, this `.md`) come from the
declarative layout in `tools/make_demo_map.py`:

    /usr/bin/python3 tools/make_demo_map.py --all     # rewrite maps/demo_building{.osm,_queries.json,.md}
    /usr/bin/python3 tools/make_demo_map.py --check   # exit 1 when a committed file is stale

The generator is deterministic (byte-identical output), writes atomically and fails with a message if the
layout breaks one of its self-checks (listed at the end).

## Frame and geometry

* Root node `name=root` at lat %(lat)s, lon %(lon)s (ShanghaiTech University). The osmAG metric frame is the
  WGS84 ENU tangent plane at the root (x east, y north, metres), every height 0 (GeographicLib
  `LocalCartesian`, as `osmag_llm.map.geo`). Lat/lon were computed with an exact Newton inverse of that
  forward map; worst round-trip error over all nodes: %(geo).1e m.
* The building is 30 m x 16 m, its south-west outer corner at (%(ox)g, %(oy)g) in the osmAG frame, so the
  building spans x %(ox)g..%(x1)g, y %(oy)g..%(y1)g. The root lies outside the building, 2.8 m south-west of
  that corner. All coordinates below are in the osmAG frame.
* Two levels, `level` "1" and "2" (floor numbers), each %(fh)g m high. `semantic_osmAG:z` is the height
  above the floor of the node's own level (object centroid, or camera height %(cz)g m for viewpoints).
* Walls are axis-aligned. Areas share wall nodes: one node per position, **shared across levels** where
  positions coincide (as in the real ShanghaiTech maps, whose stacked floors reuse nodes). An area ring holds
  its corners, every corner of another area on one of its levels that lies on its walls, and the two nodes of
  each of its own passages. So floor_1 and floor_2 have the same outline but different vertex lists, and the
  two elevator passages (level 1 and level 2) use the same two nodes.
* Area names are unique in the whole map (so ground truth can name rooms without a level); passage names
  `D<level>-<nn>` are unique per level. `osmAG:parent`, `osmAG:from`, `osmAG:to` hold area **names**.

## Hierarchy

    demo_building (structure, level 1;2, outline of the building)
    |- floor_1 (structure, level 1)  -> the level-1 rooms
    |- floor_2 (structure, level 2)  -> the level-2 rooms
    |- stairs  (room, usage stairs,   level 1;2)
    `- elevator (room, usage elevator, level 1;2)
    forecourt (outside, level 1, no parent): in front of the main entrance

## Counts

| what | count |
|---|---|
%(counts)s
"""

DOC_CHECKS = """## Features worth testing against

* non-convex areas: the restrooms and the kitchen are L-shaped, `2F corridor` is T-shaped (a semantic node
  near the inner corner of an L is inside it, its bounding box would mislead);
* rooms spanning both levels (`stairs`, `elevator`, `level=1;2`, parent the building); the stairs' door is at
  the west end of the shared wall on level 1 and at the east end on level 2 (switchback); the elevator's two
  passages (D1-02, D2-02) share both nodes;
* the pantry is reachable only through the kitchen; the kitchen has three doors, the lounge, meeting room,
  robotics lab, seminar room and open office two each; the lobby has a 4 m open passage to the corridor and an
  automatic door to the `forecourt` (areaType outside, no parent);
* rooms without any semantic node, known only by their description: `server room`, `2F storage room`
  (plus the stairs, elevator and forecourt);
* repeated object names across rooms and floors (`sink` in the kitchen and both restrooms, `chair` in seven
  rooms, `monitor` in office 101 on level 1 and four rooms on level 2, `printer` in the copy room and the open
  office) and within one room (two `chair`s in each meeting room, two `bookshelf`s in the library, two
  `desk`/`monitor`/`office chair` in the open office);
* the restrooms are stacked: their sink and toilet nodes have the same x, y on both levels (distinct nodes,
  different `level`);
* a description with an apostrophe (office 101), written as `&apos;` in the XML;
* viewpoint lists use VLM wording that differs from the object node names (`refrigerator` vs `fridge`,
  `television` vs `TV`, `ceiling projector`, plurals).

## What the generator checks before writing

* every ring closed, >= 3 distinct points, no repeated vertex, axis-aligned walls;
* no T-junctions: a corner of another area on a shared level that lies on a wall is a vertex of that wall;
* on each level the rooms (with stairs and elevator) tile the floor outline exactly (area sum, and a 0.25 m
  sample grid where every point inside the floor is in exactly one room); the forecourt is outside the floor;
* parents exist on every level of the child, are structures and contain it; single-level rooms are children
  of their floor, the stairs and elevator of the building;
* each passage is on one level, lies on a wall of both its areas, and its two nodes are consecutive vertices
  of both rings; door widths 0.8-1.7 m (openings wider);
* every room is reachable from the lobby; on each level every room reaches that level's corridor through that
  level's passages; the pantry is reachable only through the kitchen; a room has two doors; stairs and
  elevator have a passage to the corridor on both levels;
* semantic nodes lie strictly inside their room (objects >= 0.1 m from its walls, viewpoints >= 0.5 m), no two
  on the same spot; viewpoint lists have 8-20 distinct items; >= 40 objects, >= 15 viewpoints; one
  single-level non-corridor room has no semantic node; every room has a description;
* lat/lon round trip through the exact ENU forward map < 1 mm;
* ground truth: `static` rooms are exactly the rooms with an object node of that name; `constrained` names
  one room holding the object on the given level (and, for a floor-only constraint, the only one there);
  `viewpoint_only` objects occur in no object name, area name or description, and `rooms` are exactly the
  rooms whose viewpoint lists name them (word match, plural allowed); `unmapped` objects occur nowhere in the
  map's text (substring match over names, descriptions, usages, object names and viewpoint lists).

## Ground truth file

`maps/demo_building_queries.json`: a list of `{"query", "kind", "object", "rooms", "level"?}`; `rooms` are
acceptable room names, best first; `level` (a string) is given on `constrained` queries only: the level of
the one right room (stated in the query, or implied by the room it names).

| kind | meaning | count |
|---|---|---|
%(qcounts)s
"""


def doc_markdown(m):
    # type: (DemoMap) -> str
    n_obj = sum(1 for s in m.semantics if s.kind == "object")
    n_vp = len(m.semantics) - n_obj
    rooms = [a for a in m.areas if a.is_room]
    n_nodes = 1 + len(m.node_order) + len(m.semantics)
    counts = [
        ("areas (ways with osmAG:type=area)", len(m.areas)),
        ("  of which structure (building, 2 floors)", sum(1 for a in m.areas if a.area_type == "structure")),
        ("  of which room (incl. corridors, stairs, elevator)", len(rooms)),
        ("  of which outside", sum(1 for a in m.areas if a.area_type == "outside")),
        ("passages", len(m.passages)),
        ("  on level 1 / level 2", "%d / %d" % (sum(1 for p in m.passages if p.level == "1"),
                                                sum(1 for p in m.passages if p.level == "2"))),
        ("object nodes", n_obj),
        ("viewpoint nodes", n_vp),
        ("nodes in total (root + wall/door nodes + semantic)", n_nodes),
        ("distinct object names", len({s.tags["semantic_osmAG:object_name"] for s in m.semantics
                                       if s.kind == "object"})),
    ]
    lat, lon = m.latlon(0.0, 0.0)
    head = DOC_HEAD % {
        "lat": lat, "lon": lon, "geo": max(m.geo_worst, 1e-12), "ox": BUILDING_OFFSET[0], "oy": BUILDING_OFFSET[1],
        "x1": BUILDING_OFFSET[0] + 30, "y1": BUILDING_OFFSET[1] + 16, "fh": FLOOR_H, "cz": CAMERA_Z,
        "counts": "\n".join("| %s | %s |" % (k.replace("  ", "&nbsp;&nbsp;"), v) for k, v in counts)}
    out = [head]

    def xy(u, v):
        x, y = m.frame_xy(u, v)
        return "(%s, %s)" % (fmt_num(x, 2), fmt_num(y, 2))

    doors_of = {}  # type: Dict[str, List[str]]
    for p in m.passages:
        doors_of.setdefault(p.frm, []).append(p.name)
        doors_of.setdefault(p.to, []).append(p.name)
    for lv in ("1", "2"):
        out.append("## Level %s\n" % lv)
        out.append("Legend: walls `-|+`, doors are gaps, `o` object node, `V` viewpoint (a node hidden under a "
                   "label is not drawn); 1 column = 0.25 m, 1 row = 0.5 m; north is up.\n")
        out.append("```\n" + ascii_plan(m, lv) + "\n```\n")
        out.append("| room | usage | corners (x..x, y..y or polygon) | m2 | doors | objects | viewpoints | "
                   "description |")
        out.append("|---|---|---|---|---|---|---|---|")
        for a in m.areas:
            if a.area_type == "structure" or lv not in a.levels:
                continue
            xs = [p[0] for p in a.poly]
            ys = [p[1] for p in a.poly]
            if len(a.poly) == 4:
                geom = "x %s..%s, y %s..%s" % (fmt_num(min(xs) + BUILDING_OFFSET[0], 2),
                                               fmt_num(max(xs) + BUILDING_OFFSET[0], 2),
                                               fmt_num(min(ys) + BUILDING_OFFSET[1], 2),
                                               fmt_num(max(ys) + BUILDING_OFFSET[1], 2))
            else:
                geom = " ".join(xy(*p) for p in a.poly)
            objs = [s.tags["semantic_osmAG:object_name"] for s in m.semantics if s.room == a.name
                    and s.kind == "object"]
            nvp = sum(1 for s in m.semantics if s.room == a.name and s.kind == "viewpoint")
            kind = a.usage or a.area_type
            if len(a.levels) > 1:
                kind += " (levels %s)" % a.level
            out.append("| %s | %s | %s | %s | %s | %s | %d | %s |" % (
                a.name, kind, geom, fmt_num(a.area_m2(), 2), ", ".join(sorted(set(doors_of.get(a.name, []))))
                or "-", ", ".join(objs) or "-", nvp, a.desc or "-"))
        out.append("")
        out.append("Passages on level %s:\n" % lv)
        out.append("| name | from | to | type | width m | nodes (x, y) |")
        out.append("|---|---|---|---|---|---|")
        for p in m.passages:
            if p.level != lv:
                continue
            out.append("| %s | %s | %s | %s | %s | %s %s |" % (
                p.name, p.frm, p.to, p.ptype, fmt_num(p.width(), 2), xy(p.a[0] / 1000.0, p.a[1] / 1000.0),
                xy(p.b[0] / 1000.0, p.b[1] / 1000.0)))
        out.append("")
        out.append("Object nodes on level %s (x, y in the osmAG frame; z above this level's floor):\n" % lv)
        out.append("| room | object | x | y | z |")
        out.append("|---|---|---|---|---|")
        for s in m.semantics:
            if s.level == lv and s.kind == "object":
                x, y = m.frame_xy(s.u, s.v)
                out.append("| %s | %s | %s | %s | %s |" % (s.room, s.tags["semantic_osmAG:object_name"],
                                                           fmt_num(x, 2), fmt_num(y, 2), s.tags["semantic_osmAG:z"]))
        out.append("")
        out.append("Viewpoints on level %s (yaw: rad, CCW from east):\n" % lv)
        out.append("| room | x | y | yaw | observed objects |")
        out.append("|---|---|---|---|---|")
        for s in m.semantics:
            if s.level == lv and s.kind == "viewpoint":
                x, y = m.frame_xy(s.u, s.v)
                out.append("| %s | %s | %s | %s | %s |" % (s.room, fmt_num(x, 2), fmt_num(y, 2),
                                                           s.tags["semantic_osmAG:yaw"],
                                                           s.tags["semantic_osmAG:observed_object"]))
        out.append("")
    qk = {}  # type: Dict[str, int]
    for q in QUERIES:
        qk[q[1]] = qk.get(q[1], 0) + 1
    meaning = {"static": "object mapped as object node(s); rooms = the rooms holding it",
               "constrained": "object + room and/or floor; rooms = the one right room",
               "viewpoint_only": "named only in viewpoint lists; rooms = rooms of those viewpoints",
               "unmapped": "named nowhere in the map; rooms chosen by common sense"}
    out.append(DOC_CHECKS % {"qcounts": "\n".join("| %s | %s | %d |" % (k, meaning[k], qk.get(k, 0))
                                                  for k in ("static", "constrained", "viewpoint_only", "unmapped"))})
    return "\n".join(out).rstrip("\n") + "\n"


# --------------------------------------------------------------------------------------------------------------
def build():
    # type: () -> DemoMap
    m = DemoMap()
    m.build_rings()
    m.build_semantics()
    m.assign_ids()
    m.check()
    return m


def write_atomic(path, text):
    # type: (str, str) -> None
    d = os.path.dirname(os.path.abspath(path)) or "."
    if not os.path.isdir(d):
        os.makedirs(d)
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", suffix=".tmp", dir=d)
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def main(argv=None):
    # type: (Optional[List[str]]) -> int
    ap = argparse.ArgumentParser(
        description="Generate the demo semantic-osmAG map (two-storey office building) from the declarative "
                    "layout in this script, self-check it, and write it atomically.")
    ap.add_argument("--out", default=None, help="OSM output path (default: maps/demo_building.osm)")
    ap.add_argument("--queries-out", default=None, help="also write the retrieval ground truth JSON here")
    ap.add_argument("--doc-out", default=None, help="also write the Markdown description here")
    ap.add_argument("--all", action="store_true",
                    help="write all three files to their default paths under maps/ (unless given)")
    ap.add_argument("--check", action="store_true",
                    help="write nothing; exit 1 if the committed files differ from the generated ones")
    ap.add_argument("--stdout", action="store_true", help="print the OSM to standard output instead")
    args = ap.parse_args(argv)
    try:
        m = build()
    except LayoutError as e:
        sys.stderr.write("make_demo_map: layout check failed: %s\n" % e)
        return 1
    osm, queries, doc = m.to_osm(), m.queries_json(), doc_markdown(m)
    if args.check:
        stale = []
        for path, text in ((args.out or DEFAULT_OSM, osm), (args.queries_out or DEFAULT_QUERIES, queries),
                           (args.doc_out or DEFAULT_DOC, doc)):
            try:
                with open(path, encoding="utf-8") as f:
                    if f.read() != text:
                        stale.append(path)
            except IOError:
                stale.append(path)
        for p in stale:
            sys.stderr.write("make_demo_map: %s is stale or missing; run tools/make_demo_map.py --all\n" % p)
        return 1 if stale else 0
    if args.stdout:
        sys.stdout.write(osm)
        return 0
    outputs = [(args.out or DEFAULT_OSM, osm)]
    qpath = args.queries_out or (DEFAULT_QUERIES if args.all else None)
    dpath = args.doc_out or (DEFAULT_DOC if args.all else None)
    if qpath:
        outputs.append((qpath, queries))
    if dpath:
        outputs.append((dpath, doc))
    for path, text in outputs:
        write_atomic(path, text)
    n_obj = sum(1 for s in m.semantics if s.kind == "object")
    sys.stderr.write("make_demo_map: %d areas, %d passages, %d object nodes, %d viewpoints -> %s\n" % (
        len(m.areas), len(m.passages), n_obj, len(m.semantics) - n_obj, ", ".join(p for p, _ in outputs)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
