"""The ``detect_object`` action server (osmag_llm/DetectObjectAction), a thin binding of
:class:`osmag_llm.detection.search.DetectionSearch` to ROS.  Run by scripts/detection_server.

actionlib states: SUCCESS and NOT_FOUND -> SUCCEEDED (``result.found`` tells which);
PREEMPTED -> PREEMPTED; every error outcome -> ABORTED (docs/detection.md).
"""
import logging
import os

import rospy

from osmag_llm.detection import outcome as oc
from osmag_llm.detection.config import backend_options, load_config
from osmag_llm.detection.debug_draw import draw
from osmag_llm.detection.detector import Detector, create_detector
from osmag_llm.detection.goal_check import goal_error
from osmag_llm.detection.result import DetectionResult
from osmag_llm.detection.search import DetectionSearch
from osmag_llm.detection.verifier import Verifier, create_verifier
from osmag_llm.resources import find_resource
from osmag_llm.ros_logging import RosLogHandler

from .ros_camera import SyncedCamera
from .ros_conversions import image_msg, result_msg
from .ros_ground_truth import VisibleObjectsClient
from .ros_head import FailingHead, make_head
from .ros_tf import Tf2Transformer


class FailingDetector(Detector):
    """Stands in for a detector that could not be created: every goal ends DETECTOR_ERROR."""

    name = 'failed'

    def __init__(self, error):
        super(FailingDetector, self).__init__()
        self.error = error

    def _load(self):
        raise oc.DetectorError(self.error)


class FailingVerifier(Verifier):
    name = 'failed'

    def __init__(self, error):
        self.error = error

    def load(self):
        raise oc.VerifierError(self.error)

    def verify(self, capture, detection, object_name):
        raise oc.VerifierError(self.error)


def prompt_dir():
    """The package's ``config/prompts`` (source tree, install space or rospkg); '' = the verifier's default."""
    return find_resource(os.path.join('config', 'prompts'), 'dir') or ''


class DetectionServer(object):

    def __init__(self, params=None):
        import actionlib
        import tf2_ros
        from osmag_llm.msg import DetectObjectAction
        from sensor_msgs.msg import Image
        self.cfg = load_config(rospy.get_param('~', {}) if params is None else params)
        cfg = self.cfg
        self._log_handler = RosLogHandler()
        core_log = logging.getLogger('osmag_llm')
        core_log.addHandler(self._log_handler)
        core_log.setLevel(logging.INFO)
        self.tf_buffer = tf2_ros.Buffer(rospy.Duration(30.0))
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        pdir = prompt_dir()
        self._gt = {}

        try:
            self.head = make_head(cfg['head'], self.tf_buffer, cfg['base_frame'])
        except oc.DetectionFailure as exc:
            rospy.logerr('detection: head unavailable: %s', exc)
            self.head = FailingHead(str(exc))
        c = cfg['camera']
        self.camera = SyncedCamera(c['rgb_topic'], c['depth_topic'], c['camera_info_topic'], c['sync_slop_s'],
                                   c['queue_size'])

        name, opts = backend_options(cfg, 'detector')
        if name == 'vlm_grounding':
            opts.setdefault('prompt_dir', pdir)
        try:
            self.detector = create_detector(name, opts, ground_truth=self._ground_truth(opts))
        except oc.DetectionFailure as exc:
            self.detector = FailingDetector(str(exc))
        try:
            self.detector.load()
        except oc.DetectionFailure as exc:
            rospy.logerr('detection: detector %s not ready (goals will abort with DETECTOR_ERROR until it loads): %s',
                         name, exc)

        vname, vopts = backend_options(cfg, 'verifier')
        v = cfg['verifier']
        try:
            self.verifier = create_verifier(vname, vopts, ground_truth=self._ground_truth(vopts),
                                            on_unclear=v['on_unclear'], crop_margin=v['crop_margin'], prompt_dir=pdir)
            self.verifier.load()
        except oc.DetectionFailure as exc:
            rospy.logerr('detection: verifier %s not ready: %s', vname, exc)
            self.verifier = FailingVerifier(str(exc))

        self.transformer = Tf2Transformer(self.tf_buffer, cfg['map_frame'])
        self.debug_pub = rospy.Publisher('~debug_image', Image, queue_size=1, latch=True)
        self.search = DetectionSearch(self.head, self.camera, self.detector, self.verifier, self.transformer, cfg,
                                      on_feedback=self._feedback, on_view=self._debug_image)
        from osmag_llm.detection.watch import WatchLoop
        self.watch = WatchLoop(self.search, cfg['on_the_way_rate_hz'])
        self.server = actionlib.SimpleActionServer(cfg['action_name'], DetectObjectAction,
                                                   execute_cb=self._execute, auto_start=False)
        self.server.start()
        rospy.loginfo('detection: action %s ready (head %s, detector %s, verifier %s)',
                      rospy.resolve_name(cfg['action_name']), getattr(self.head, 'name', '?'), self.detector.name,
                      self.verifier.name)

    def _ground_truth(self, opts):
        """The VisibleObjects client for a ground_truth backend (one per service name)."""
        service = opts.get('service', 'visible_objects')
        if service not in self._gt:
            self._gt[service] = VisibleObjectsClient(service, self.tf_buffer, self.cfg['map_frame'],
                                                     opts.get('timeout_s', 2.0))
        return self._gt[service]

    # ------------------------------------------------------------------ callbacks
    def _feedback(self, view, views_total, pan, candidates, state):
        from osmag_llm.msg import DetectObjectFeedback
        if self.server.is_active():
            self.server.publish_feedback(DetectObjectFeedback(view=view, views_total=views_total, pan=pan,
                                                              candidates=candidates, state=state))

    def _debug_image(self, capture, candidates, view):
        d = self.cfg['debug_image']
        if not d['enabled'] or self.debug_pub.get_num_connections() == 0:
            return
        img = draw(capture.rgb, candidates, d['max_side_px'], 'view %d' % view)
        msg = image_msg(img)
        msg.header.stamp = rospy.Time.from_sec(capture.stamp)
        msg.header.frame_id = capture.frame_id
        self.debug_pub.publish(msg)

    def _execute(self, goal):
        bad = self._refuse_bad_goal(goal)
        if bad is not None:
            self.server.set_aborted(result_msg(bad), bad.message)
            return
        if hasattr(self.head, 'begin_goal'):
            self.head.begin_goal()
        hint = None
        if goal.look_hint.header.frame_id:
            p = goal.look_hint.point
            hint = (goal.look_hint.header.frame_id, (p.x, p.y, p.z))
        rospy.loginfo('detection: looking for %r (%d pan angles given, look hint %s)', goal.object,
                      len(goal.pan_angles), hint)

        def should_stop():
            return self.server.is_preempt_requested() or rospy.is_shutdown()

        if goal.mode == 'watch':
            result = self.watch.run(goal.object, goal.timeout_s, should_stop=should_stop)
        else:
            result = self.search.run(goal.object, list(goal.pan_angles), hint, goal.timeout_s,
                                     should_stop=should_stop)
        msg = result_msg(result)
        state = result.action_state
        log = rospy.loginfo if state != oc.ABORTED else rospy.logwarn
        log('detection: %s -> %s (%s): %s', goal.object, oc.name(result.outcome), state, result.message)
        if state == oc.SUCCEEDED:
            self.server.set_succeeded(msg, result.message)
        elif state == oc.PREEMPTED_STATE:
            self.server.set_preempted(msg, result.message)
        else:
            self.server.set_aborted(msg, result.message)

    @staticmethod
    def _refuse_bad_goal(goal):
        """A BAD_GOAL result for an unusable goal (detection/goal_check.py), before anything moves; else None."""
        p = goal.look_hint.point
        err = goal_error(goal.mode, goal.pan_angles, goal.look_hint.header.frame_id, (p.x, p.y, p.z), goal.timeout_s,
                         goal.object)
        if err is None:
            return None
        rospy.logwarn('detection: goal refused (BAD_GOAL): %s', err)
        return DetectionResult(outcome=oc.BAD_GOAL, message='bad goal: ' + err)

    def shutdown(self):
        logging.getLogger('osmag_llm').removeHandler(self._log_handler)
        for part in (self.camera, self.head, self.detector, self.verifier):
            try:
                part.close()
            except Exception:  # noqa: BLE001
                pass
