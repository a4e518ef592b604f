"""Depth images to metres, a robust depth inside a box, and pinhole deprojection.

Encodings: ``32FC1`` (metres; Fetch, depth_image_proc) and ``16UC1`` / ``mono16`` (millimetres;
RealSense, openni).  Invalid pixels (0, NaN, inf, negative, outside ``[min_m, max_m]``) are
ignored.  The box is in RGB pixels; a depth image of another resolution (registered to the RGB
image) is sampled at the scaled box.
"""
import math

import numpy as np

from .boxes import Box

METRES = ('32FC1',)
MILLIMETRES = ('16UC1', 'mono16')


def to_metres(depth, encoding):
    """A float32 copy of ``depth`` in metres with NaN where invalid; ValueError for an encoding
    that is neither 32FC1 nor 16UC1 / mono16."""
    arr = np.asarray(depth)
    if encoding in METRES:
        out = arr.astype(np.float32, copy=True)
    elif encoding in MILLIMETRES:
        out = arr.astype(np.float32) / 1000.0
        out[arr == 0] = np.nan
    else:
        raise ValueError('unsupported depth encoding %r (32FC1 metres or 16UC1 millimetres)' % (encoding,))
    if out.ndim == 3 and out.shape[2] == 1:
        out = out[:, :, 0]
    bad = ~np.isfinite(out) | (out <= 0.0)
    out[bad] = np.nan
    return out


def depth_box(box, rgb_size, depth_shape):
    """``box`` (RGB pixels, ``rgb_size`` = (width, height)) in the depth image's pixels."""
    dh, dw = int(depth_shape[0]), int(depth_shape[1])
    rw, rh = rgb_size
    if (rw, rh) == (dw, dh) or not rw or not rh:
        return box.clipped(dw, dh)
    return box.scaled(float(dw) / rw, float(dh) / rh).clipped(dw, dh)


def median_depth(depth_m, box, rgb_size=None, fraction=0.5, min_valid_fraction=0.05,
                 min_m=0.1, max_m=20.0):
    """Median of the valid depths (metres) in the central ``fraction`` of ``box`` (less
    background at the box edges), or None when fewer than ``min_valid_fraction`` of those
    pixels are valid.  ``rgb_size`` = (width, height) of the image the box refers to (default:
    the depth image's)."""
    if depth_m is None:
        return None
    if rgb_size is None:
        rgb_size = (depth_m.shape[1], depth_m.shape[0])
    region = depth_box(box.shrunk_to(fraction), rgb_size, depth_m.shape)
    if region.area <= 0:
        return None
    patch = depth_m[region.y:region.y2, region.x:region.x2]
    valid = patch[np.isfinite(patch) & (patch >= min_m) & (patch <= max_m)]
    if valid.size == 0 or valid.size < min_valid_fraction * patch.size:
        return None
    return float(np.median(valid))


def deproject(u, v, z, K):
    """Pixel ``(u, v)`` at depth ``z`` (along the optical axis) to ``(x, y, z)`` in the optical
    frame, with the pinhole intrinsics ``K`` (row-major 3 x 3: fx 0 cx / 0 fy cy / 0 0 1)."""
    fx, cx, fy, cy = float(K[0]), float(K[2]), float(K[4]), float(K[5])
    if fx == 0.0 or fy == 0.0:
        raise ValueError('camera intrinsics K have fx = %g, fy = %g' % (fx, fy))
    return ((u - cx) * z / fx, (v - cy) * z / fy, float(z))


def project(xyz, K):
    """Optical-frame point to pixel ``(u, v)``; None behind the camera."""
    x, y, z = xyz
    if z <= 1e-9:
        return None
    return (float(K[0]) * x / z + float(K[2]), float(K[4]) * y / z + float(K[5]))


def box_position(depth_m, box, K, rgb_size=None, deproject_fn=None, **median_kw):
    """The optical-frame 3D point of the box centre at the box's median depth, or None when the
    box has no valid depth.  ``deproject_fn(u, v, z)`` replaces the pinhole model if given."""
    z = median_depth(depth_m, box, rgb_size=rgb_size, **median_kw)
    if z is None or not math.isfinite(z):
        return None
    u, v = box.center
    if deproject_fn is not None:
        return tuple(float(c) for c in deproject_fn(u, v, z))
    return deproject(u, v, z, K)


__all__ = ['to_metres', 'median_depth', 'deproject', 'project', 'box_position', 'depth_box', 'Box']
