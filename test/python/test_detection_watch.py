"""Detection on the way (DetectObject mode WATCH, osmag_llm.detection.watch) with the fake head / camera /
detector / verifier: the head turned forward once and never panned, a hit at the check rate ends SUCCESS with the
map position, nothing seen ends TIMEOUT, preemption, a rejected box, a bad rate, the config key."""
import threading
import time

import pytest

from detection_fakes import FakeCamera, FakeDetector, FakeHead, FakeVerifier, FakeWorld, ShiftTransformer
from osmag_llm.detection import outcome as oc
from osmag_llm.detection.config import load_config
from osmag_llm.detection.search import DetectionSearch
from osmag_llm.detection.watch import WatchLoop

AHEAD = dict(label='cup', bearing=0.0, distance=2.0, size=0.2, confidence=0.8)


class MovingWorld(FakeWorld):
    """The object comes into view after ``after`` frames (the robot drives towards it)."""

    def __init__(self, objects, after):
        FakeWorld.__init__(self, objects)
        self.after, self.frames = after, 0

    def visible(self, pan):
        self.frames += 1
        return FakeWorld.visible(self, pan) if self.frames > self.after else []


def make(world, head=None, verifier=None, rate=20.0):
    cfg = load_config({'timeout_s': 10.0, 'camera': {'timeout_s': 0.5, 'capture_delay_s': 0.0},
                       'head': {'move_timeout_s': 0.5}, 'on_the_way_rate_hz': rate})
    head = head or FakeHead(start_pan=0.7)
    cam = FakeCamera(world, head)
    det = FakeDetector()
    s = DetectionSearch(head, cam, det, verifier or FakeVerifier(), ShiftTransformer(), cfg)
    return WatchLoop(s, cfg['on_the_way_rate_hz']), head, cam, det


def test_a_hit_on_the_way_ends_success_with_the_position():
    w, head, cam, det = make(MovingWorld([AHEAD], after=3))
    t0 = time.monotonic()
    r = w.run('cup', timeout_s=5.0)
    assert r.outcome == oc.SUCCESS and r.found and r.action_state == 'SUCCEEDED'
    assert r.views_checked == 4 and det.calls == 4
    assert head.visited == [0.0]                        # turned forward once, never panned
    assert r.position == pytest.approx((10.0, 20.0, 2.0), abs=0.02) and r.position_frame == 'map'
    assert 'seen on the way' in r.message and 'check 4' in r.message
    assert time.monotonic() - t0 >= 3 * 0.05 - 0.01      # 20 Hz: checks are paced


def test_nothing_on_the_way_times_out_and_a_forward_head_is_not_moved():
    w, head, cam, det = make(FakeWorld([]), head=FakeHead(start_pan=0.0))
    r = w.run('cup', timeout_s=0.3)
    assert r.outcome == oc.TIMEOUT and not r.found and r.action_state == 'ABORTED'
    assert head.visited == [] and 3 <= det.calls <= 8 and 'not seen on the way' in r.message


def test_preempted_and_rejected():
    stop = threading.Event()
    w, head, cam, det = make(FakeWorld([AHEAD]), verifier=FakeVerifier(accept=lambda d: False))
    threading.Timer(0.2, stop.set).start()
    r = w.run('cup', timeout_s=5.0, should_stop=stop.is_set)
    assert r.outcome == oc.PREEMPTED and not r.found
    assert r.candidates and all(c.status == 'rejected' for c in r.candidates)


def test_bad_rate_and_config():
    with pytest.raises(ValueError, match='on_the_way_rate_hz'):
        load_config({'on_the_way_rate_hz': 0.0})
    w, _, _, _ = make(FakeWorld([]))
    with pytest.raises(ValueError, match='on_the_way_rate_hz'):
        WatchLoop(w.search, -1.0)
    r = w.run('  ', timeout_s=1.0)
    assert r.outcome == oc.DETECTOR_ERROR and 'no object name' in r.message
