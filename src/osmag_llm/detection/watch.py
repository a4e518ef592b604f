"""Detection on the way (``DetectObject`` mode WATCH), without ROS: while the robot drives, check the forward
camera stream at ``on_the_way_rate_hz`` for the object, the head held forward (on the Fetch the head camera is also
the obstacle sensor: no panning while moving).  Each check: the newest frame -> detector -> the verifier on the
most confident box -> its position from depth, in the map frame.  The first confirmed box ends the goal SUCCESS
(``found``); the executive then stops the robot and confirms with a normal LOOK detection at that pose.
Preemption ends it PREEMPTED, the goal's time TIMEOUT (``found`` false: nothing was seen on the way).

The head is pointed forward once at the start (pan 0, the configured tilt), and only when it is not already
within ``FORWARD_TOLERANCE`` of it; a head that turns the base (interface ``base``) is never moved.
"""
import logging
import time

from . import outcome as oc
from .boxes import crop_with_margin
from .result import Candidate, DetectionResult
from .schedule import View
from .search import _Budget, _guarded, call_interruptible

log = logging.getLogger('osmag_llm.detection.watch')
FORWARD_TOLERANCE = 0.05     # rad


class WatchLoop(object):
    """``run`` per WATCH goal; the parts are those of :class:`~.search.DetectionSearch` (``search`` gives the
    depth localisation and the config)."""

    def __init__(self, search, rate_hz):
        if not rate_hz > 0:
            raise ValueError('on_the_way_rate_hz must be > 0, got %r' % rate_hz)
        self.search = search
        self.rate_hz = float(rate_hz)

    def _forward(self, budget):
        s = self.search
        head = s.head
        if getattr(head, 'name', '') in ('base', 'none', 'failed'):
            return
        if abs(head.current_pan()) <= FORWARD_TOLERANCE:
            return
        hc = s.cfg['head']
        tilt = hc['tilt'] if hc['fixed_tilt'] else getattr(head, 'default_tilt', lambda: hc['tilt'])()
        _guarded(budget, 'turning the head forward', lambda: head.move_to(
            View(0.0, tilt), budget.remaining(hc['move_timeout_s']), budget.should_stop))

    def run(self, object_name, timeout_s=0.0, should_stop=None):
        s = self.search
        cfg = s.cfg
        budget = _Budget(timeout_s if timeout_s and timeout_s > 0 else cfg['timeout_s'], should_stop)
        result = DetectionResult(oc.NOT_FOUND)
        checks = 0
        try:
            if not object_name or not object_name.strip():
                raise oc.DetectorError('the goal has no object name')
            object_name = object_name.strip()
            s.detector.load()
            s.verifier.load()
            self._forward(budget)
            period = 1.0 / self.rate_hz
            while True:
                t0 = time.monotonic()
                budget.check('watching')
                capture = _guarded(budget, 'capturing', lambda: s.camera.capture(
                    0.0, budget.remaining(cfg['camera']['timeout_s']), budget.should_stop))
                checks += 1
                result.views_checked = checks
                if self._check(object_name, capture, budget, result):
                    return self._done(result, budget, checks)
                rest = period - (time.monotonic() - t0)
                while rest > 0:
                    budget.check('watching')
                    time.sleep(min(0.02, rest))
                    rest = period - (time.monotonic() - t0)
        except oc.SearchTimeout as exc:
            result.outcome, result.found = oc.TIMEOUT, False
            result.message = 'not seen on the way in %d check(s) (%s)' % (checks, exc)
        except oc.DetectionFailure as exc:
            result.outcome, result.found = exc.outcome, False
            result.message = str(exc)
        except Exception as exc:  # noqa: BLE001 - report, do not crash the server
            log.exception('watch failed')
            result.outcome, result.found = oc.DETECTOR_ERROR, False
            result.message = 'unexpected error: %s: %s' % (type(exc).__name__, exc)
        return self._done(result, budget, checks)

    @staticmethod
    def _done(result, budget, checks):
        result.elapsed_s = budget.elapsed()
        result.views_total = checks
        return result

    def _check(self, object_name, capture, budget, result):
        """One frame: True when a box was confirmed (``result`` filled)."""
        s = self.search
        cfg = s.cfg
        dets = call_interruptible(lambda: s.detector.detect(capture, object_name), budget, 'detecting')
        dets = sorted((d for d in (dets or []) if d.confidence >= cfg['detector']['min_confidence']
                       and d.box.area > 0), key=lambda d: -d.confidence)
        for det in dets[:1]:
            cand = Candidate(result.views_checked, det)
            pos_cam = s._position(capture, det)
            if pos_cam is None:
                cand.status = 'no_depth'
                result.candidates.append(cand)
                continue
            verdict = call_interruptible(lambda: s.verifier.verify(capture, det, object_name), budget, 'verifying')
            cand.answer = verdict.answer
            cand.status = 'accepted' if verdict.accepted else 'rejected'
            result.candidates.append(cand)
            if not verdict.accepted:
                continue
            position = s.transformer.to_target(pos_cam, capture.frame_id, capture.stamp)
            crop, _ = crop_with_margin(capture.rgb, det.box, cfg['verifier']['crop_margin'])
            result.outcome, result.found = oc.SUCCESS, True
            result.label, result.confidence, result.box, result.crop = det.label, float(det.confidence), det.box, crop
            result.verifier_answer = cand.answer
            result.view, result.pan, result.stamp = result.views_checked, 0.0, capture.stamp
            result.camera_frame, result.position_camera, result.position = capture.frame_id, pos_cam, position
            result.position_frame = s.transformer.target_frame
            result.message = 'seen on the way: %s (confidence %.2f) at (%.2f, %.2f, %.2f) in %s, check %d' % (
                (object_name, det.confidence) + tuple(position) + (result.position_frame, result.views_checked))
            return True
        return False
