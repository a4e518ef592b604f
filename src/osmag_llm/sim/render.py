"""Synthetic RGB + depth images of the simulated world (numpy only, a few ms per 320 x 240 frame).

Per pixel the camera ray is intersected with the floor (z = 0), the ceiling (z = ``ceiling``) and the walls of the
level, which are full height: the wall distance along the ray's azimuth comes from a table of 2D ray casts
(``azimuth_samples`` rays across the field of view), divided by the ray's horizontal length.  Objects are drawn as
flat rectangles (their projected boxes) at the optical depth of their centre, z-buffered against the room, so the
depth image holds exactly the depth the detector's median finds there, and a wall in front hides them.

Colours: floor grey with a 1 m checker, walls beige shaded with distance, ceiling light grey, objects in their
label's colour with a dark outline.  Depth: 32FC1 metres, NaN beyond ``max_depth``.
"""
import math
from typing import Optional, Tuple

import numpy as np

from .camera import Intrinsics, project_box
from osmag_llm.map.walls import raycast


class Renderer(object):

    def __init__(self, intr: Intrinsics, ceiling: float = 3.0, max_depth: float = 10.0, azimuth_samples: int = 0,
                 object_range: float = 12.0):
        self.intr = intr
        self.ceiling = float(ceiling)
        self.max_depth = float(max_depth)
        self.object_range = float(object_range)
        self.samples = int(azimuth_samples) or 2 * intr.width
        u = np.arange(intr.width) + 0.5
        v = np.arange(intr.height) + 0.5
        uu, vv = np.meshgrid(u, v)
        # rays in the optical frame with unit z: depth along the optical axis = ray parameter
        self.rays = np.stack([(uu - intr.cx) / intr.fx, (vv - intr.cy) / intr.fy, np.ones_like(uu)], axis=-1)

    def render(self, walls: np.ndarray, objects, position: np.ndarray, R: np.ndarray,
               yaw_hint: Optional[float] = None) -> Tuple[np.ndarray, np.ndarray]:
        """``(rgb uint8 HxWx3, depth float32 HxW)`` seen from optical pose (position, R)."""
        intr = self.intr
        H, W = intr.height, intr.width
        D = self.rays @ R.T                       # world directions, (H, W, 3)
        dx, dy, dz = D[..., 0], D[..., 1], D[..., 2]
        hlen = np.hypot(dx, dy)
        az = np.arctan2(dy, dx)
        fwd = math.atan2(R[1, 2], R[0, 2]) if yaw_hint is None else yaw_hint
        rel = np.angle(np.exp(1j * (az - fwd)))   # azimuth relative to the optical axis, no wrap-around
        lo, hi = float(rel.min()), float(rel.max())
        if hi - lo < 1e-9:
            hi = lo + 1e-9
        table_angles = fwd + np.linspace(lo, hi, self.samples)
        dist = raycast(walls, (position[0], position[1]), table_angles, self.max_depth * 2.0)
        idx = np.clip(np.rint((rel - lo) / (hi - lo) * (self.samples - 1)).astype(int), 0, self.samples - 1)
        with np.errstate(divide='ignore', invalid='ignore'):
            s_wall = np.where(hlen > 1e-9, dist[idx] / hlen, np.inf)
            s_floor = np.where(dz < -1e-9, -position[2] / dz, np.inf)
            s_ceil = np.where(dz > 1e-9, (self.ceiling - position[2]) / dz, np.inf)
        depth = np.minimum(np.minimum(s_wall, s_floor), s_ceil)

        rgb = np.empty((H, W, 3), dtype=np.float32)
        shade = (1.0 / (1.0 + 0.12 * np.minimum(depth, 50.0)))[..., None]
        wall = (s_wall <= np.minimum(s_floor, s_ceil))
        floor = ~wall & (s_floor <= s_ceil)
        ceil = ~wall & ~floor
        rgb[wall] = (np.array([225.0, 205.0, 170.0]) * (0.45 + 0.55 * shade[wall]))
        sf = np.where(np.isfinite(s_floor), np.minimum(s_floor, 1e3), 0.0)
        checker = ((np.floor(position[0] + sf * dx) + np.floor(position[1] + sf * dy)) % 2 == 0)
        base_floor = np.where(checker[..., None], np.array([120.0, 120.0, 125.0]), np.array([100.0, 100.0, 105.0]))
        rgb[floor] = base_floor[floor] * (0.6 + 0.4 * shade[floor])
        rgb[ceil] = np.array([235.0, 235.0, 235.0])

        for o in objects:
            if math.hypot(o.x - position[0], o.y - position[1]) > self.object_range:
                continue
            pb = project_box(o, position, R, intr)
            if pb is None:
                continue
            x, y, w, h, z, _ = pb
            region = depth[y:y + h, x:x + w]
            mask = z < region
            if not mask.any():
                continue
            region[mask] = z
            col = np.array(o.color, dtype=np.float32)
            patch = rgb[y:y + h, x:x + w]
            patch[mask] = col
            if w > 4 and h > 4:        # outline, so neighbouring boxes of one colour stay apart
                edge = np.zeros_like(mask)
                edge[0, :] = edge[-1, :] = True
                edge[:, 0] = edge[:, -1] = True
                patch[mask & edge] = col * 0.5

        depth = depth.astype(np.float32)
        depth[~np.isfinite(depth) | (depth > self.max_depth)] = np.nan
        return np.clip(rgb, 0, 255).astype(np.uint8), depth
