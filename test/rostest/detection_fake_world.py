"""Shared by the detection rostest nodes: a world of box-shaped objects (parameter
``/fake_world``), seen by a pinhole camera at a pose.

``/fake_world``:  robot: {x, y, yaw}  (base_link in map)
                  objects: [{id, label, bearing, distance, z, size}]  (bearing / distance from the
                  robot, z above the floor; size = edge length, m)
"""
import math

import numpy as np

WIDTH, HEIGHT = 320, 240
FX = FY = 300.0
CX, CY = (WIDTH - 1) / 2.0, (HEIGHT - 1) / 2.0
K = [FX, 0.0, CX, 0.0, FY, CY, 0.0, 0.0, 1.0]
BACKGROUND_M = 5.0


def quat_to_matrix(x, y, z, w):
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def objects_in_map(world):
    """[{id, label, position (map xyz), size}] of the world parameter."""
    r = world.get('robot', {})
    rx, ry, ryaw = float(r.get('x', 0.0)), float(r.get('y', 0.0)), float(r.get('yaw', 0.0))
    out = []
    for o in world.get('objects', []):
        a = ryaw + float(o['bearing'])
        d = float(o['distance'])
        out.append({'id': o.get('id', o['label']), 'label': o['label'], 'size': float(o.get('size', 0.12)),
                    'position': (rx + d * math.cos(a), ry + d * math.sin(a), float(o.get('z', 0.75)))})
    return out


def visible(objects, R, t, K=K, width=WIDTH, height=HEIGHT):
    """[(object, (x1, y1, x2, y2), front depth, centre in camera frame)] for a camera whose
    optical frame has rotation R and origin t in the map."""
    fx, cx, fy, cy = K[0], K[2], K[4], K[5]
    out = []
    for o in objects:
        c = np.array(o['position'], float)
        h = o['size'] / 2.0
        corners = [c + np.array([sx, sy, sz]) * h for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
        cam = [R.T.dot(p - t) for p in corners]
        if min(p[2] for p in cam) <= 0.05:
            continue
        us = [fx * p[0] / p[2] + cx for p in cam]
        vs = [fy * p[1] / p[2] + cy for p in cam]
        x1, x2 = max(0.0, min(us)), min(float(width), max(us))
        y1, y2 = max(0.0, min(vs)), min(float(height), max(vs))
        if x2 - x1 < 2 or y2 - y1 < 2:
            continue
        centre = R.T.dot(c - t)
        out.append((o, (x1, y1, x2, y2), float(centre[2] - h), tuple(float(v) for v in centre)))
    return out


def render(objects, R, t):
    """(rgb uint8, depth float32 metres, visible list) of the view."""
    rgb = np.full((HEIGHT, WIDTH, 3), 110, np.uint8)
    rgb[:, :, 2] = 90
    depth = np.full((HEIGHT, WIDTH), BACKGROUND_M, np.float32)
    seen = visible(objects, R, t)
    for o, (x1, y1, x2, y2), z, _ in sorted(seen, key=lambda s: -s[2]):
        xa, ya, xb, yb = int(math.floor(x1)), int(math.floor(y1)), int(math.ceil(x2)), int(math.ceil(y2))
        rgb[ya:yb, xa:xb] = (200, 40, 30)
        depth[ya:yb, xa:xb] = z
    return rgb, depth, seen
