"""The search loop of one goal, without ROS: for each view (look hint first, then the schedule
nearest first) point the head, capture a frame stamped after the head settled, detect, verify
the candidates in confidence order (at most ``max_crops_per_view``), localize the confirmed box
from depth and transform it to the map frame; stop at the first confirmed box
(``selection: first``) or check every view and keep the most confident one (``best``).

Preemption (``should_stop``) and the goal timeout are checked before every step, the head and
camera poll them while waiting, and the detector / verifier calls run in a worker thread so a
slow backend cannot delay a preempt.  Every failure ends the goal with its outcome
(:mod:`.outcome`); nothing raises out of :meth:`DetectionSearch.run`.
"""
import logging
import threading
import time

from . import outcome as oc
from .boxes import crop_with_margin
from .depth3d import box_position
from .result import Candidate, DetectionResult
from .schedule import build_schedule

log = logging.getLogger('osmag_llm.detection.search')


def _never():
    return False


class _Budget(object):
    """The goal's deadline and stop flag; :meth:`check` raises Preempted / SearchTimeout."""

    def __init__(self, timeout_s, should_stop):
        self.start = time.monotonic()
        self.deadline = self.start + timeout_s if timeout_s and timeout_s > 0 else float('inf')
        self.timeout_s = timeout_s
        self._should_stop = should_stop or _never

    def stop_requested(self):
        return bool(self._should_stop())

    def expired(self):
        return time.monotonic() >= self.deadline

    def should_stop(self):
        """For the head / camera: stop waiting (preempt or timeout)."""
        return self.stop_requested() or self.expired()

    def check(self, step=''):
        if self.stop_requested():
            raise oc.Preempted('preempted%s' % (' while %s' % step if step else ''))
        if self.expired():
            raise oc.SearchTimeout('goal timeout of %.1f s reached%s' % (self.timeout_s,
                                                                        ' while %s' % step if step else ''))

    def remaining(self, cap):
        return max(0.0, min(cap, self.deadline - time.monotonic()))

    def elapsed(self):
        return time.monotonic() - self.start


def call_interruptible(fn, budget, step, poll_s=0.02):
    """``fn()`` in a worker thread; returns its value or re-raises its exception, unless the goal
    is preempted / times out first (then Preempted / SearchTimeout; the worker is abandoned)."""
    box = {}
    done = threading.Event()

    def work():
        try:
            box['value'] = fn()
        except BaseException as exc:  # noqa: BLE001 - re-raised in the caller's thread
            box['error'] = exc
        finally:
            done.set()

    t = threading.Thread(target=work, name='detection-%s' % step.replace(' ', '-'))
    t.daemon = True
    t.start()
    while not done.wait(poll_s):
        budget.check(step)
    if 'error' in box:
        raise box['error']
    return box.get('value')


def _guarded(budget, step, fn):
    """``fn()``; when it fails because the goal was preempted or timed out (the head and camera
    stop waiting then), the failure is reported as Preempted / SearchTimeout."""
    try:
        value = fn()
    except oc.DetectionFailure:
        budget.check(step)
        raise
    budget.check(step)
    return value


class DetectionSearch(object):
    """One configured search; :meth:`run` per goal.  ``config`` is a dict from
    :func:`~.config.load_config`.  ``on_feedback(view, views_total, pan, candidates, state)`` and
    ``on_view(capture, candidates, view)`` (debug image) are optional callbacks."""

    def __init__(self, head, camera, detector, verifier, transformer, config, on_feedback=None, on_view=None):
        self.head = head
        self.camera = camera
        self.detector = detector
        self.verifier = verifier
        self.transformer = transformer
        self.cfg = config
        self.on_feedback = on_feedback
        self.on_view = on_view

    # ------------------------------------------------------------------ helpers
    def _feedback(self, view, total, pan, candidates, state):
        if self.on_feedback is not None:
            try:
                self.on_feedback(view, total, pan, candidates, state)
            except Exception:  # noqa: BLE001 - feedback must not end the goal
                log.exception('feedback callback failed')

    def _views(self, pan_angles, look_hint, messages):
        head_cfg = self.cfg['head']
        sched = self.cfg['schedule']
        pans = list(pan_angles) if pan_angles else list(sched['pan_angles'])
        hint_view = None
        if look_hint is not None:
            frame_id, xyz = look_hint
            try:
                hint_view = self.head.view_for_point(frame_id, xyz)
            except oc.DetectionFailure as exc:
                messages.append('look hint ignored: %s' % exc)
                log.warning('look hint ignored: %s', exc)
        tilt = head_cfg['tilt'] if head_cfg['fixed_tilt'] else None
        return build_schedule(pans, current_pan=self.head.current_pan(), limits=self.head.limits(),
                              order=sched['order'], tilt=tilt, look_hint=hint_view,
                              merge_tolerance=sched['merge_tolerance'])

    def _position(self, capture, detection):
        d = self.cfg['depth']
        return box_position(capture.depth, detection.box, capture.K, rgb_size=(capture.width, capture.height),
                            deproject_fn=lambda u, v, z: self.camera.deproject(u, v, z, capture),
                            fraction=d['box_fraction'], min_valid_fraction=d['min_valid_fraction'],
                            min_m=d['min_m'], max_m=d['max_m'])

    # ------------------------------------------------------------------ one goal
    def run(self, object_name, pan_angles=None, look_hint=None, timeout_s=0.0, should_stop=None):
        """Search for ``object_name``.  ``pan_angles`` (rad; empty = the configured schedule),
        ``look_hint`` = ``(frame_id, (x, y, z))`` or None, ``timeout_s`` (<= 0: the configured
        ``timeout_s``).  Returns a :class:`~.result.DetectionResult`."""
        budget = _Budget(timeout_s if timeout_s and timeout_s > 0 else self.cfg['timeout_s'], should_stop)
        result = DetectionResult(oc.NOT_FOUND)
        notes = []
        try:
            if not object_name or not object_name.strip():
                raise oc.DetectorError('the goal has no object name')
            object_name = object_name.strip()
            budget.check('starting')
            views = self._views(pan_angles, look_hint, notes)
            result.views_total = len(views)
            self._search(object_name, views, budget, result, notes)
        except oc.DetectionFailure as exc:
            result.outcome = exc.outcome
            result.found = False
            result.message = str(exc)
        except Exception as exc:  # noqa: BLE001 - a bug or an unexpected library error: report, do not crash
            log.exception('detection search failed')
            result.outcome = oc.DETECTOR_ERROR
            result.found = False
            result.message = 'unexpected error: %s: %s' % (type(exc).__name__, exc)
        if notes and result.outcome not in (oc.PREEMPTED,):
            result.message = '; '.join([m for m in [result.message] + notes if m])
        result.elapsed_s = budget.elapsed()
        self._feedback(result.view or result.views_checked, result.views_total, result.pan, 0,
                       'done: %s' % oc.name(result.outcome))
        return result

    def _search(self, object_name, views, budget, result, notes):
        cfg = self.cfg
        ver_cfg = cfg['verifier']
        best = None      # (confidence, Candidate, capture, view index, view)
        total = len(views)
        try:
            self.detector.load()
        except oc.DetectionFailure:
            raise
        except Exception as exc:  # noqa: BLE001
            raise oc.DetectorError('loading the detector failed: %s: %s' % (type(exc).__name__, exc))
        self.verifier.load()
        for index, view in enumerate(views, 1):
            budget.check('moving the head')
            self._feedback(index, total, view.pan, 0, 'moving')
            settled_at = _guarded(budget, 'moving the head', lambda: self.head.move_to(
                view, budget.remaining(cfg['head']['move_timeout_s']), budget.should_stop))
            self._feedback(index, total, view.pan, 0, 'capturing')
            capture = _guarded(budget, 'capturing', lambda: self.camera.capture(
                settled_at + cfg['camera']['capture_delay_s'], budget.remaining(cfg['camera']['timeout_s']),
                budget.should_stop))
            self._feedback(index, total, view.pan, 0, 'detecting')
            try:
                dets = call_interruptible(lambda: self.detector.detect(capture, object_name), budget, 'detecting')
            except oc.DetectionFailure:
                raise
            except Exception as exc:  # noqa: BLE001
                raise oc.DetectorError('detector %s failed: %s: %s' % (self.detector.name, type(exc).__name__, exc))
            result.views_checked = index
            dets = sorted((d for d in (dets or []) if d.confidence >= cfg['detector']['min_confidence']
                           and d.box.area > 0), key=lambda d: -d.confidence)
            cands = [Candidate(index, d) for d in dets]
            self._feedback(index, total, view.pan, len(cands), 'verifying' if cands else 'no candidates')
            crops = 0
            for cand in cands:
                if best is not None and ver_cfg['selection'] == 'best' and cand.detection.confidence <= best[0]:
                    break   # cannot beat the best one found so far
                if crops >= ver_cfg['max_crops_per_view']:
                    break
                budget.check('verifying')
                pos_cam = self._position(capture, cand.detection)
                if pos_cam is None and cfg['depth']['require']:
                    cand.status = 'no_depth'
                    continue
                cand.position_camera = pos_cam
                crops += 1
                try:
                    verdict = call_interruptible(
                        lambda c=cand: self.verifier.verify(capture, c.detection, object_name), budget, 'verifying')
                except oc.VerifierError as exc:
                    if ver_cfg['on_error'] != 'reject':
                        raise
                    cand.status, cand.answer = 'error', str(exc)
                    log.warning('verifier error (rejecting the box): %s', exc)
                    continue
                except oc.DetectionFailure:
                    raise
                except Exception as exc:  # noqa: BLE001
                    raise oc.VerifierError('verifier %s failed: %s: %s' % (self.verifier.name, type(exc).__name__, exc))
                cand.answer = verdict.answer
                if not verdict.accepted:
                    cand.status = 'rejected'
                    continue
                cand.status = 'accepted'
                if pos_cam is not None:
                    budget.check('localizing')
                    self._feedback(index, total, view.pan, len(cands), 'localizing')
                    cand.position = self.transformer.to_target(pos_cam, capture.frame_id, capture.stamp)
                if best is None or cand.detection.confidence > best[0]:
                    best = (cand.detection.confidence, cand, capture, index, view)
                if ver_cfg['selection'] == 'first':
                    break
            result.candidates.extend(cands)
            if self.on_view is not None:
                try:
                    self.on_view(capture, cands, index)
                except Exception:  # noqa: BLE001
                    log.exception('debug image callback failed')
            if best is not None and ver_cfg['selection'] == 'first':
                break
        if best is None:
            no_depth = sum(1 for c in result.candidates if c.status == 'no_depth')
            msg = '%s not found in %d view%s (%d candidate%s' % (
                object_name, result.views_checked, '' if result.views_checked == 1 else 's',
                len(result.candidates), '' if len(result.candidates) == 1 else 's')
            rejected = sum(1 for c in result.candidates if c.status in ('rejected', 'error'))
            msg += ', %d rejected by the verifier' % rejected if rejected else ''
            msg += ', %d without valid depth' % no_depth if no_depth else ''
            result.outcome = oc.NOT_FOUND
            result.message = msg + ')'
            return
        _, cand, capture, index, view = best
        det = cand.detection
        crop, _ = crop_with_margin(capture.rgb, det.box, ver_cfg['crop_margin'])
        result.outcome = oc.SUCCESS
        result.found = True
        result.label = det.label
        result.confidence = float(det.confidence)
        result.box = det.box
        result.crop = crop
        result.verifier_answer = cand.answer
        result.view = index
        result.pan = view.pan
        result.stamp = capture.stamp
        result.camera_frame = capture.frame_id
        result.position_camera = cand.position_camera
        result.position = cand.position
        result.position_frame = self.transformer.target_frame if cand.position is not None else ''
        where = ('at (%.2f, %.2f, %.2f) in %s' % (cand.position + (result.position_frame,))
                 if cand.position is not None else 'without a 3D position (no valid depth in the box)')
        result.message = 'found %s (confidence %.2f) in view %d of %d, pan %.2f rad, %s' % (
            object_name, det.confidence, index, len(views), view.pan, where)
