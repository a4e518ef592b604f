"""The search loop (osmag_llm.detection.search) with fake head / camera / detector / verifier."""
import math
import time

import pytest

from detection_fakes import (CX, FakeCamera, FakeDetector, FakeHead, FakeVerifier, FakeWorld,
                             ShiftTransformer)
from osmag_llm.detection import outcome as oc
from osmag_llm.detection.boxes import Box, Detection
from osmag_llm.detection.config import load_config
from osmag_llm.detection.search import DetectionSearch

CUP = dict(label='cup', bearing=1.2, distance=2.0, size=0.2, confidence=0.8)
PANS = [0.0, 0.6, 1.2]


def make(world_objects=(CUP,), head=None, camera_kw=None, detector=None, verifier=None, transformer=None, **cfg):
    over = {'timeout_s': 10.0, 'camera': {'timeout_s': 0.5, 'capture_delay_s': 0.0},
            'head': {'move_timeout_s': 0.5}}
    for k, v in cfg.items():
        section, _, key = k.partition('__')
        if key:
            over.setdefault(section, {})[key] = v
        else:
            over[section] = v
    config = load_config(over)
    world = FakeWorld(world_objects)
    head = head or FakeHead()
    camera = FakeCamera(world, head, **(camera_kw or {}))
    feedback = []
    search = DetectionSearch(head, camera, detector or FakeDetector(), verifier or FakeVerifier(),
                             transformer or ShiftTransformer(), config,
                             on_feedback=lambda *a: feedback.append(a))
    search.feedback_log = feedback
    return search


def test_found_in_third_view_with_position():
    s = make()
    r = s.run('cup', PANS)
    assert r.outcome == oc.SUCCESS and r.found and r.action_state == 'SUCCEEDED'
    assert r.view == 3 and r.views_checked == 3 and r.views_total == 3
    assert s.head.visited == PANS
    assert r.pan == pytest.approx(1.2)
    # the cup is straight ahead at 2 m: optical (0, 0, 2), shifted by the fake transform
    x, y, z = r.position
    assert (x, y, z) == pytest.approx((10.0, 20.0, 2.0), abs=0.02)
    assert r.position_frame == 'map' and r.camera_frame == 'camera_optical'
    assert r.position_camera[2] == pytest.approx(2.0, abs=0.01)
    assert r.crop is not None and r.crop.shape[2] == 3
    assert r.verifier_answer == 'yes' and r.label == 'cup' and r.confidence == pytest.approx(0.8)
    assert 'view 3 of 3' in r.message
    states = [f[4] for f in s.feedback_log]
    assert states[:4] == ['moving', 'capturing', 'detecting', 'no candidates']
    assert 'verifying' in states and 'localizing' in states and states[-1] == 'done: SUCCESS'
    assert [f[0] for f in s.feedback_log if f[4] == 'moving'] == [1, 2, 3]


def test_object_off_centre_deprojects():
    obj = dict(CUP, bearing=1.2 - 0.2)    # 0.2 rad to the right of the view at 1.2
    r = make([obj]).run('cup', [1.2])
    assert r.found
    x, y, z = r.position_camera
    assert z == pytest.approx(2.0 * math.cos(0.2), abs=0.02)
    assert x == pytest.approx(2.0 * math.sin(0.2), abs=0.03)
    assert r.box.center[0] > CX


def test_default_schedule_nearest_first():
    s = make([])
    r = s.run('cup')
    assert r.outcome == oc.NOT_FOUND and not r.found and r.action_state == 'SUCCEEDED'
    assert s.head.visited == pytest.approx([0.0, 0.785, -0.785, 1.57, -1.57])
    assert r.views_checked == 5 and r.views_total == 5
    assert 'not found in 5 views' in r.message


def test_look_hint_first():
    s = make()
    r = s.run('cup', PANS, look_hint=('base_link', (0.7, 1.8, 0.7)))
    assert r.found and r.view == 1
    assert s.head.visited[0] == pytest.approx(1.2, abs=0.05)


def test_bad_look_hint_is_ignored_with_a_note():
    s = make()
    r = s.run('cup', PANS, look_hint=('nowhere', (1.0, 0.0, 0.0)))
    assert r.found and r.view == 3 and 'look hint ignored' in r.message


def test_camera_silent_is_camera_timeout():
    s = make(camera_kw={'silent': True})
    t0 = time.monotonic()
    r = s.run('cup', PANS)
    assert r.outcome == oc.CAMERA_TIMEOUT and r.action_state == 'ABORTED' and not r.found
    assert time.monotonic() - t0 < 2.0
    assert r.views_checked == 0


def test_camera_waits_for_a_frame_after_the_head_settled():
    s = make(camera__capture_delay_s=0.25)
    before = time.time()
    s.run('cup', [0.0])
    assert s.camera.not_before[0] >= before + 0.25


def test_head_never_settles_is_head_error():
    r = make(head=FakeHead(mode='stuck')).run('cup', PANS)
    assert r.outcome == oc.HEAD_ERROR and r.action_state == 'ABORTED'
    assert 'settle' in r.message


def test_detector_raises_is_detector_error():
    r = make(detector=FakeDetector(error=RuntimeError('CUDA out of memory'))).run('cup', PANS)
    assert r.outcome == oc.DETECTOR_ERROR and r.action_state == 'ABORTED'
    assert 'CUDA out of memory' in r.message and 'RuntimeError' in r.message


def test_detector_error_message_is_kept():
    r = make(detector=FakeDetector(error=oc.DetectorError("needs the Python package 'ultralytics'"))).run('cup')
    assert r.outcome == oc.DETECTOR_ERROR and 'ultralytics' in r.message


def test_verifier_rejects_every_box_is_not_found():
    ver = FakeVerifier(accept=lambda d: False)
    r = make(verifier=ver).run('cup', PANS)
    assert r.outcome == oc.NOT_FOUND and r.action_state == 'SUCCEEDED' and not r.found
    assert r.views_checked == 3 and len(ver.calls) == 1
    assert '1 rejected by the verifier' in r.message
    assert [c.status for c in r.candidates] == ['rejected']


def test_verifier_error_aborts_or_rejects():
    r = make(verifier=FakeVerifier(error=oc.VerifierError('verifier request failed: ChatTimeout'))).run('cup', PANS)
    assert r.outcome == oc.VERIFIER_ERROR and r.action_state == 'ABORTED' and 'ChatTimeout' in r.message
    r = make(verifier=FakeVerifier(error=oc.VerifierError('HTTP 500')), verifier__on_error='reject').run('cup', PANS)
    assert r.outcome == oc.NOT_FOUND and r.candidates[0].status == 'error'


def test_crops_per_view_are_capped_in_confidence_order():
    extra = [Detection('cup', c, Box(10 + 20 * i, 10, 15, 15)) for i, c in enumerate([0.3, 0.9, 0.5, 0.7, 0.6])]
    ver = FakeVerifier(accept=lambda d: False)
    r = make([], detector=FakeDetector(extra=extra), verifier=ver, verifier__max_crops_per_view=3).run('cup', [0.0])
    assert [d.confidence for d in ver.calls] == [0.9, 0.7, 0.6]
    assert r.outcome == oc.NOT_FOUND
    assert sorted(c.status for c in r.candidates) == ['rejected'] * 3 + ['skipped'] * 2


def test_min_confidence_drops_weak_boxes():
    ver = FakeVerifier()
    extra = [Detection('cup', 0.01, Box(10, 10, 15, 15))]
    r = make([], detector=FakeDetector(extra=extra), verifier=ver, detector__min_confidence=0.05).run('cup', [0.0])
    assert r.outcome == oc.NOT_FOUND and not ver.calls and not r.candidates


def test_first_stops_at_the_first_view_best_keeps_looking():
    weak = dict(CUP, bearing=0.0, confidence=0.4)
    strong = dict(CUP, bearing=1.2, confidence=0.9)
    r = make([weak, strong]).run('cup', PANS)
    assert r.found and r.view == 1 and r.confidence == pytest.approx(0.4)
    s = make([weak, strong], verifier__selection='best')
    r = s.run('cup', PANS)
    assert r.found and r.view == 3 and r.confidence == pytest.approx(0.9) and r.views_checked == 3
    assert r.position[2] == pytest.approx(2.0, abs=0.02)


def test_box_without_depth_is_skipped_or_found_without_position():
    r = make(camera_kw={'depth_valid': False}).run('cup', PANS)
    assert r.outcome == oc.NOT_FOUND and '1 without valid depth' in r.message
    r = make(camera_kw={'depth_valid': False}, depth__require=False).run('cup', PANS)
    assert r.found and r.position is None and r.position_frame == '' and 'without a 3D position' in r.message


def test_tf_error():
    r = make(transformer=ShiftTransformer(error=oc.TfError('map -> camera_optical: extrapolation'))).run('cup', PANS)
    assert r.outcome == oc.TF_ERROR and r.action_state == 'ABORTED' and 'extrapolation' in r.message


class StopAfter(object):
    """should_stop() that turns True ``seconds`` after creation; remembers when."""

    def __init__(self, seconds):
        self.at = time.monotonic() + seconds

    def __call__(self):
        return time.monotonic() >= self.at


def test_preempt_mid_pan_within_one_second():
    s = make(head=FakeHead(move_s=3.0), head__move_timeout_s=10.0)
    stop = StopAfter(0.3)
    r = s.run('cup', PANS, should_stop=stop)
    took = time.monotonic() - stop.at
    assert r.outcome == oc.PREEMPTED and r.action_state == 'PREEMPTED' and not r.found
    assert took < 1.0, took
    assert s.head.visited == []


def test_preempt_during_a_slow_verifier_call():
    s = make(verifier=FakeVerifier(delay_s=5.0))
    stop = StopAfter(0.3)
    r = s.run('cup', [1.2], should_stop=stop)
    assert r.outcome == oc.PREEMPTED and 'verifying' in r.message
    assert time.monotonic() - stop.at < 1.0


def test_goal_timeout():
    s = make(head=FakeHead(move_s=0.4), head__move_timeout_s=5.0)
    t0 = time.monotonic()
    r = s.run('cup', PANS, timeout_s=0.6)
    assert r.outcome == oc.TIMEOUT and r.action_state == 'ABORTED'
    assert time.monotonic() - t0 < 1.5
    assert 'timeout' in r.message


def test_empty_object_name():
    r = make().run('  ', PANS)
    assert r.outcome == oc.DETECTOR_ERROR and 'object name' in r.message


def test_unexpected_exception_is_reported_not_raised():
    class Broken(FakeDetector):
        def load(self):
            raise KeyError('boom')
    r = make(detector=Broken()).run('cup', PANS)
    assert r.outcome == oc.DETECTOR_ERROR and 'boom' in r.message
