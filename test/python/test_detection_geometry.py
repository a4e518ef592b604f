"""Schedule (views nearest first, look hint first), boxes / crops, depth in a box and
deprojection (osmag_llm.detection.schedule, .boxes, .depth3d)."""
import math

import numpy as np
import pytest

from osmag_llm.detection.boxes import Box, crop_with_margin, iou, label_matches, normalize_label
from osmag_llm.detection.depth3d import box_position, deproject, median_depth, project, to_metres
from osmag_llm.detection.schedule import View, build_schedule, order_nearest, order_sweep

FETCH = (-1.57, 1.57)


# ------------------------------------------------------------------ schedule
def pans(views):
    return [round(v.pan, 3) for v in views]


def test_default_schedule_nearest_first_from_zero():
    v = build_schedule([0.0, 0.785, -0.785, 1.5708, -1.5708], 0.0, FETCH)
    assert pans(v) == [0.0, 0.785, -0.785, 1.57, -1.57]   # +-90 deg clamped to the Fetch limits
    assert all(x.source == 'schedule' and x.tilt is None for x in v)


def test_nearest_first_from_the_current_pan():
    assert pans(build_schedule([0.0, 0.785, -0.785, 1.57, -1.57], -1.0, FETCH)) == [-0.785, -1.57, 0.0, 0.785, 1.57]
    assert pans(build_schedule([0.0, 0.785, -0.785], 0.5, FETCH)) == [0.785, 0.0, -0.785]


def test_sweep_order_travels_less():
    v = build_schedule([0.0, 0.785, -0.785, 1.57, -1.57], 0.0, FETCH, order='sweep')
    assert pans(v) == [0.0, 0.785, 1.57, -0.785, -1.57]
    assert order_sweep([0.0, 1.0, -0.4], 0.0) == [0.0, -0.4, 1.0]


def test_ties_go_left_deterministically():
    assert order_nearest([-0.5, 0.5], 0.0) == [0.5, -0.5]
    assert order_sweep([-0.5, 0.5], 0.0) == [0.5, -0.5]


def test_given_order_clamps_and_drops_duplicates():
    v = build_schedule([0.3, 2.0, 0.3, -0.3], 0.0, FETCH, order='given', tilt=0.4)
    assert pans(v) == [0.3, 1.57, -0.3]
    assert all(x.tilt == 0.4 for x in v)


def test_look_hint_first_then_nearest_from_it():
    hint = View(1.0, 0.3, ('map', (1.0, 2.0, 0.7)))
    v = build_schedule([0.0, 0.785, -0.785, 1.57, -1.57], 0.0, FETCH, look_hint=hint, merge_tolerance=0.3)
    assert v[0].source == 'look_hint' and v[0].target == ('map', (1.0, 2.0, 0.7)) and v[0].tilt == 0.3
    assert pans(v) == [1.0, 1.57, 0.0, -0.785, -1.57]    # 0.785 merged into the hint; nearest to 1.0


def test_look_hint_is_clamped():
    v = build_schedule([0.0], 0.0, FETCH, look_hint=View(3.0))
    assert pans(v) == [1.57, 0.0]


@pytest.mark.parametrize('bad', [dict(order='random'), dict(limits=(1.0, -1.0)), dict(pan_angles=[float('nan')])])
def test_schedule_rejects_bad_input(bad):
    kw = dict(pan_angles=[0.0], current_pan=0.0, limits=FETCH)
    kw.update(bad)
    with pytest.raises(ValueError):
        build_schedule(**kw)


# ------------------------------------------------------------------ boxes
def test_box_geometry():
    b = Box.from_xyxy(10.2, 20.7, 30.1, 40.0)
    assert (b.x, b.y, b.x2, b.y2) == (10, 20, 31, 40)
    assert Box.from_xyxy(30, 40, 10, 20) == Box(10, 20, 20, 20)
    assert b.center == (20.5, 30.0)
    assert Box(-5, -5, 20, 20).clipped(10, 10) == Box(0, 0, 10, 10)
    assert Box(20, 20, 5, 5).clipped(10, 10).area == 0
    assert Box(10, 10, 20, 10).expanded(0.5) == Box(0, 5, 40, 20)
    assert Box(10, 10, 20, 10).scaled(0.5, 0.5) == Box(5, 5, 10, 5)
    assert Box(0, 0, 100, 50).shrunk_to(0.5) == Box(25, 12, 50, 25)
    assert iou(Box(0, 0, 10, 10), Box(0, 0, 10, 10)) == 1.0
    assert iou(Box(0, 0, 10, 10), Box(5, 0, 10, 10)) == pytest.approx(50 / 150.0)
    assert iou(Box(0, 0, 10, 10), Box(20, 20, 5, 5)) == 0.0


def test_crop_with_margin_is_clipped_and_a_copy():
    img = np.arange(100 * 200 * 3, dtype=np.uint32).reshape(100, 200, 3).astype(np.uint8)
    crop, cb = crop_with_margin(img, Box(10, 10, 40, 20), 0.25)
    assert cb == Box(0, 5, 60, 30) and crop.shape == (30, 60, 3)
    crop[:] = 0
    assert img[10, 10].any()
    crop, cb = crop_with_margin(img, Box(190, 90, 10, 10), 0.0, min_size_px=64)
    assert crop.shape == (64, 64, 3) and cb.x2 == 200 and cb.y2 == 100
    crop, cb = crop_with_margin(img, Box(300, 300, 10, 10), 0.1)
    assert crop is None and cb.area == 0


def test_label_matching():
    assert label_matches('cup', 'Measuring Cup')
    assert label_matches('cups', 'cup')
    assert label_matches('the red mug', 'red mug')
    assert not label_matches('measuring cup', 'cup')
    assert not label_matches('', 'cup')
    assert normalize_label('Boxes of glasses!') == 'box of glass'


# ------------------------------------------------------------------ depth
def test_to_metres_both_encodings():
    mm = np.array([[0, 1500], [65535, 250]], np.uint16)
    m = to_metres(mm, '16UC1')
    assert np.isnan(m[0, 0]) and m[0, 1] == pytest.approx(1.5) and m[1, 1] == pytest.approx(0.25)
    f = to_metres(np.array([[np.nan, 1.5], [np.inf, -1.0]], np.float32), '32FC1')
    assert np.isnan(f[0, 0]) and f[0, 1] == pytest.approx(1.5) and np.isnan(f[1, 0]) and np.isnan(f[1, 1])
    assert to_metres(np.zeros((2, 2, 1), np.float32), '32FC1').shape == (2, 2)
    with pytest.raises(ValueError, match='8UC1'):
        to_metres(mm, '8UC1')


def test_median_depth_ignores_invalid_and_background_edges():
    d = np.full((100, 100), 3.0, np.float32)
    d[20:80, 20:80] = 1.2           # the object
    d[40:45, 40:45] = np.nan        # holes
    d[50:52, 50:60] = 0.0
    box = Box(10, 10, 80, 80)       # a loose box: edges show background
    d_m = to_metres(d, '32FC1')
    assert median_depth(d_m, box, fraction=0.5) == pytest.approx(1.2)
    assert median_depth(np.full((10, 10), np.nan, np.float32), Box(0, 0, 10, 10)) is None
    assert median_depth(d_m, Box(200, 200, 5, 5)) is None
    assert median_depth(None, box) is None


def test_median_depth_needs_enough_valid_pixels():
    d = np.full((100, 100), np.nan, np.float32)
    d[50, 50] = 1.0
    assert median_depth(d, Box(0, 0, 100, 100), fraction=1.0, min_valid_fraction=0.05) is None
    assert median_depth(d, Box(0, 0, 100, 100), fraction=1.0, min_valid_fraction=0.0) == pytest.approx(1.0)


def test_depth_of_another_resolution_is_sampled_at_the_scaled_box():
    d = np.full((50, 80), 3.0, np.float32)
    d[10:20, 40:60] = 0.9
    box_rgb = Box(80, 20, 40, 20)    # in a 160 x 100 RGB image
    assert median_depth(d, box_rgb, rgb_size=(160, 100), fraction=0.8) == pytest.approx(0.9)


def test_deproject_and_project_roundtrip():
    K = [525.0, 0, 319.5, 0, 525.0, 239.5, 0, 0, 1]
    x, y, z = deproject(400.0, 100.0, 2.0, K)
    assert z == 2.0 and x == pytest.approx((400 - 319.5) * 2 / 525.0) and y == pytest.approx((100 - 239.5) * 2 / 525)
    u, v = project((x, y, z), K)
    assert (u, v) == pytest.approx((400.0, 100.0))
    assert project((0, 0, -1), K) is None
    with pytest.raises(ValueError):
        deproject(1, 1, 1, [0] * 9)


def test_box_position():
    K = [500.0, 0, 50.0, 0, 500.0, 50.0, 0, 0, 1]
    d = np.full((100, 100), 2.5, np.float32)
    p = box_position(d, Box(60, 40, 20, 20), K)
    assert p == pytest.approx(((70 - 50) * 2.5 / 500, 0.0, 2.5))
    p = box_position(d, Box(60, 40, 20, 20), K, deproject_fn=lambda u, v, z: (u, v, z))
    assert p == (70.0, 50.0, 2.5)
    assert box_position(np.full((100, 100), np.nan, np.float32), Box(0, 0, 10, 10), K) is None
    assert math.isfinite(p[2])


# ------------------------------------------------------------------ settling
def test_settle_needs_near_slow_and_held():
    from osmag_llm.detection.settle import SettleDetector
    s = SettleDetector(tolerance=0.05, max_velocity=0.1, hold_s=0.2)
    assert not s.update(0.0, [0.5], [1.0])
    assert not s.update(0.1, [0.01], [0.5])        # near but fast
    assert not s.update(0.2, [0.01], [0.0])        # starts holding
    assert not s.update(0.3, [0.01], [0.0])
    assert s.update(0.4, [0.01], [0.0]) and s.settled_at == 0.4
    s.reset()
    # velocity from positions when joint_states carry none; a jitter never settles
    t, settled = 0.0, False
    for i in range(40):
        t += 0.05
        settled = settled or s.update(t, [0.04 if i % 2 else -0.04])
    assert not settled
    s.reset()
    assert not s.update(0.0, [0.0, 0.0])
    assert not s.update(0.1, [0.0, 0.0])
    assert s.update(0.3, [0.001, 0.0])


def test_debug_image_draws_boxes_by_status():
    from osmag_llm.detection.boxes import Detection
    from osmag_llm.detection.debug_draw import COLOURS, draw
    from osmag_llm.detection.result import Candidate
    img = np.zeros((200, 400, 3), np.uint8)
    cands = [Candidate(1, Detection('cup', 0.9, Box(10, 10, 100, 50)), 'accepted'),
             Candidate(1, Detection('cup', 0.5, Box(200, 100, 50, 50)), 'rejected')]
    out = draw(img, cands, max_side_px=200, title='view 1')
    assert out.shape == (100, 200, 3) and not img.any()
    assert tuple(out[20, 5]) == COLOURS['accepted']          # left edge of the first box (scaled by 0.5)
    assert tuple(out[60, 100]) == COLOURS['rejected']
