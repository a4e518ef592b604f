"""``search_executive``: the ``find_object`` action server (osmag_llm/FindObjectAction) around
:class:`osmag_llm.executive.SearchExecutive` (topics, actions and parameters: docs/executive.md).

Steps: ``retrieve_nodes`` (osmag_llm/RetrieveNodes) -> approach pose (``osmag/approach_pose`` when that service
runs, else :class:`~osmag_llm.executive.approach.MapApproacher` on ``~map_file``) -> ``move_base``
(move_base_msgs/MoveBaseAction, goal transformed to ``~goal_frame``) -> ``detect_object`` (osmag_llm/DetectObject,
look hint = the node).  actionlib states: SUCCESS -> SUCCEEDED; PREEMPTED -> PREEMPTED; every other outcome ->
ABORTED (``result.outcome`` + ``result.message`` say why).
"""
import copy
import logging
import math
import sys
import threading
import time

import rospy

from . import types as t
from .approach import MapApproacher, NodeApproacher
from .interfaces import Approacher, Detector, Navigator, Retriever
from .search import ExecutiveConfig, SearchExecutive

NODE_NAME = 'search_executive'
CONFIG_KEYS = [k for k in ExecutiveConfig().__dict__]

STATUS_COLORS = {t.PENDING: (0.6, 0.6, 0.6), t.FOUND: (0.1, 0.9, 0.1), t.SEARCHED: (0.9, 0.15, 0.1),
                 t.NAV_FAILED: (1.0, 0.5, 0.0), t.APPROACH_FAILED: (1.0, 0.5, 0.0), t.DETECT_FAILED: (0.8, 0.0, 0.8),
                 t.SKIPPED_LEVEL: (0.3, 0.3, 0.8), t.SKIPPED_REVISIT: (0.5, 0.3, 0.3),
                 t.INTERRUPTED: (0.4, 0.4, 0.4)}
CURRENT_COLOR = (1.0, 0.9, 0.0)


class _Fatal(Exception):
    pass


class RosLogHandler(logging.Handler):
    def emit(self, record):
        try:
            msg = self.format(record)
        except Exception:  # noqa: BLE001
            return
        (rospy.logerr if record.levelno >= logging.ERROR else
         rospy.logwarn if record.levelno >= logging.WARNING else
         rospy.loginfo if record.levelno >= logging.INFO else rospy.logdebug)(msg)


def _wait(fn_done, timeout_s, should_stop, poll=0.02):
    """Poll until fn_done() or the timeout / stop; returns 'done' | 'timeout' | 'stopped'."""
    end = time.monotonic() + timeout_s
    while True:
        if fn_done():
            return 'done'
        if should_stop() or rospy.is_shutdown():
            return 'stopped'
        if time.monotonic() >= end:
            return 'timeout'
        time.sleep(poll)


def _yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def node_from_msg(m):
    p = m.position
    return t.ResponseNode(m.room_id, m.room_name, m.level, m.node_id, m.kind, m.label, p.point.x, p.point.y,
                          p.point.z, int(m.rank), p.header.frame_id or 'osmag', m)


# ---------------------------------------------------------------------------------------------- step adapters
class RosRetriever(Retriever):

    def __init__(self, service='retrieve_nodes', max_rooms=0, max_nodes_per_room=0):
        from osmag_llm.srv import RetrieveNodes
        self.service = service
        self.max_rooms, self.max_nodes_per_room = int(max_rooms), int(max_nodes_per_room)
        self.proxy = rospy.ServiceProxy(service, RetrieveNodes)

    def retrieve(self, query, mode, timeout_s, should_stop):
        from osmag_llm.srv import RetrieveNodesRequest, RetrieveNodesResponse
        end = time.monotonic() + timeout_s
        name = rospy.resolve_name(self.service)
        while True:
            try:
                rospy.wait_for_service(self.service, timeout=0.2)
                break
            except rospy.ROSException:
                if should_stop():
                    raise t.Preempted('while waiting for %s' % name)
                if time.monotonic() >= end or rospy.is_shutdown():
                    raise t.RetrievalError('service %s is not available (waited %.1f s)' % (name, timeout_s))
        box = {}

        def call():
            try:
                box['resp'] = self.proxy(RetrieveNodesRequest(query=query, mode=mode, max_rooms=self.max_rooms,
                                                              max_nodes_per_room=self.max_nodes_per_room))
            except Exception as exc:  # noqa: BLE001 - service errors become a retrieval failure
                box['error'] = exc
        th = threading.Thread(target=call, name='retrieve_nodes_call')
        th.daemon = True
        th.start()
        state = _wait(lambda: not th.is_alive(), max(0.0, end - time.monotonic()), should_stop)
        if state == 'stopped':
            raise t.Preempted('during retrieval')
        if state == 'timeout':
            raise t.RetrievalError('%s did not answer within %.1f s' % (name, timeout_s))
        if 'error' in box:
            raise t.RetrievalError('%s failed: %s' % (name, box['error']))
        resp = box['resp']
        R = RetrieveNodesResponse
        if resp.outcome == R.BAD_QUERY:
            raise t.BadQuery(resp.message or 'bad query')
        if resp.outcome not in (R.SUCCESS, R.NO_MATCH):
            raise t.RetrievalError('outcome %d: %s' % (resp.outcome, resp.message))
        nodes = [node_from_msg(m) for m in resp.nodes]
        msg = resp.message or resp.reasoning
        return t.Answer(nodes, True, msg, resp.backend, bool(resp.fallback_used))


class ServiceApproacher(Approacher):
    """``osmag/approach_pose`` (osmag_llm/ApproachPose, served by osmag_navigator) when it runs; ``fallback`` (the
    map-based approach poses) when it does not.  The request names the node by its stable id (rooms, which are not
    semantic nodes, by their position) and asks for reachability from the robot's current pose."""

    def __init__(self, service, fallback, from_robot=True):
        self.service = service
        self.fallback = fallback
        self.from_robot = bool(from_robot)
        try:
            from osmag_llm.srv import ApproachPose
            self.proxy = rospy.ServiceProxy(service, ApproachPose)
        except ImportError:        # a build without the navigator's service definition
            self.proxy = None
        self.source = None

    def available(self):
        if self.proxy is None:
            return False
        try:
            rospy.wait_for_service(self.service, timeout=0.05)
            return True
        except rospy.ROSException:
            return False

    def approach(self, node, timeout_s=0.0):
        if not self.available():
            if self.source != 'fallback':
                rospy.loginfo('search_executive: %s is not available: approach poses from the map (%s)',
                              rospy.resolve_name(self.service), type(self.fallback).__name__)
                self.source = 'fallback'
            return self.fallback.approach(node, timeout_s)
        if self.source != 'service':
            rospy.loginfo('search_executive: approach poses from %s', rospy.resolve_name(self.service))
            self.source = 'service'
        from osmag_llm.srv import ApproachPoseRequest
        req = ApproachPoseRequest()
        if node.kind in ('object', 'viewpoint'):
            req.node_id = node.node_id
        req.target.header.frame_id = node.frame_id
        req.target.point.x, req.target.point.y, req.target.point.z = node.x, node.y, node.z
        req.from_robot = self.from_robot
        box = {}

        def call():
            try:
                box['resp'] = self.proxy(req)
            except Exception as exc:  # noqa: BLE001
                box['error'] = exc
        th = threading.Thread(target=call, name='approach_pose_call')
        th.daemon = True
        th.start()
        th.join(max(0.1, timeout_s))
        if th.is_alive():
            raise t.StepError('%s did not answer within %.1f s' % (self.service, timeout_s))
        if 'error' in box:
            raise t.StepError('%s failed: %s' % (self.service, box['error']))
        resp = box['resp']
        if not resp.success:
            raise t.StepError(resp.message or 'no approach pose')
        ps = resp.pose
        return t.Pose2D(ps.pose.position.x, ps.pose.position.y, _yaw_of(ps.pose.orientation),
                        ps.header.frame_id or node.frame_id, 'service', resp.message)


class RosNavigator(Navigator):

    def __init__(self, action, tf_buffer, goal_frame='map', wait_server_s=10.0):
        import actionlib
        from move_base_msgs.msg import MoveBaseAction
        self.action = action
        self.client = actionlib.SimpleActionClient(action, MoveBaseAction)
        self.tf_buffer = tf_buffer
        self.goal_frame = goal_frame
        self.wait_server_s = float(wait_server_s)

    def to_goal_frame(self, pose):
        """(frame, x, y, yaw) of the pose in ``goal_frame`` (unchanged when tf cannot tell)."""
        if not self.goal_frame or pose.frame_id == self.goal_frame:
            return pose.frame_id, pose.x, pose.y, pose.yaw
        import tf2_ros
        try:
            tf = self.tf_buffer.lookup_transform(self.goal_frame, pose.frame_id, rospy.Time(0), rospy.Duration(1.0))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException) as exc:
            rospy.logwarn_throttle(10.0, 'search_executive: no tf %s -> %s (%s): goals stay in %s'
                                   % (pose.frame_id, self.goal_frame, exc, pose.frame_id))
            return pose.frame_id, pose.x, pose.y, pose.yaw
        yaw_t = _yaw_of(tf.transform.rotation)
        c, s = math.cos(yaw_t), math.sin(yaw_t)
        tr = tf.transform.translation
        return (self.goal_frame, c * pose.x - s * pose.y + tr.x, s * pose.x + c * pose.y + tr.y,
                math.atan2(math.sin(pose.yaw + yaw_t), math.cos(pose.yaw + yaw_t)))

    def navigate(self, pose, timeout_s, should_stop):
        import actionlib
        from move_base_msgs.msg import MoveBaseGoal
        name = rospy.resolve_name(self.action)
        state = _wait(lambda: self.client.wait_for_server(rospy.Duration(0.1)), min(timeout_s, self.wait_server_s),
                      should_stop, poll=0.0)
        if state == 'stopped':
            raise t.Preempted('while waiting for %s' % name)
        if state == 'timeout':
            return t.NavResult(False, 'no %s action server (waited %.1f s)' % (name, min(timeout_s,
                                                                                      self.wait_server_s)))
        frame, x, y, yaw = self.to_goal_frame(pose)
        goal = MoveBaseGoal()
        goal.target_pose.header.frame_id = frame
        goal.target_pose.header.stamp = rospy.Time.now()
        goal.target_pose.pose.position.x, goal.target_pose.pose.position.y = x, y
        goal.target_pose.pose.orientation.z = math.sin(yaw / 2.0)
        goal.target_pose.pose.orientation.w = math.cos(yaw / 2.0)
        self.client.send_goal(goal)
        done = (actionlib.GoalStatus.SUCCEEDED, actionlib.GoalStatus.ABORTED, actionlib.GoalStatus.REJECTED,
                actionlib.GoalStatus.PREEMPTED, actionlib.GoalStatus.RECALLED, actionlib.GoalStatus.LOST)
        state = _wait(lambda: self.client.get_state() in done, timeout_s, should_stop)
        if state != 'done':
            self.client.cancel_goal()
            if state == 'stopped':
                raise t.Preempted('while driving to (%.2f, %.2f) in %s' % (x, y, frame))
            return t.NavResult(False, 'move_base did not arrive within %.0f s' % timeout_s)
        st = self.client.get_state()
        text = self.client.get_goal_status_text()
        if st == actionlib.GoalStatus.SUCCEEDED:
            return t.NavResult(True, text)
        return t.NavResult(False, 'move_base %s%s' % (actionlib.GoalStatus.to_string(st),
                                                      ': %s' % text if text else ''))


class RosDetector(Detector):

    def __init__(self, action, wait_server_s=10.0):
        import actionlib
        from osmag_llm.msg import DetectObjectAction
        self.action = action
        self.client = actionlib.SimpleActionClient(action, DetectObjectAction)
        self.wait_server_s = float(wait_server_s)

    def detect(self, object_name, look_hint, timeout_s, should_stop):
        import actionlib
        from osmag_llm.msg import DetectObjectGoal, DetectObjectResult
        name = rospy.resolve_name(self.action)
        state = _wait(lambda: self.client.wait_for_server(rospy.Duration(0.1)), min(timeout_s, self.wait_server_s),
                      should_stop, poll=0.0)
        if state == 'stopped':
            raise t.Preempted('while waiting for %s' % name)
        if state == 'timeout':
            return t.DetectResult(False, False, 'NO_SERVER', 'no %s action server' % name)
        goal = DetectObjectGoal(object=object_name, timeout_s=float(timeout_s))
        if look_hint is not None:
            frame, (x, y, z) = look_hint
            goal.look_hint.header.frame_id = frame
            goal.look_hint.point.x, goal.look_hint.point.y, goal.look_hint.point.z = x, y, z
        self.client.send_goal(goal)
        done = (actionlib.GoalStatus.SUCCEEDED, actionlib.GoalStatus.ABORTED, actionlib.GoalStatus.REJECTED,
                actionlib.GoalStatus.PREEMPTED, actionlib.GoalStatus.RECALLED, actionlib.GoalStatus.LOST)
        state = _wait(lambda: self.client.get_state() in done, timeout_s + 5.0, should_stop)
        if state != 'done':
            self.client.cancel_goal()
            if state == 'stopped':
                raise t.Preempted('while detecting')
            return t.DetectResult(False, False, 'TIMEOUT', 'detect_object did not answer within %.0f s' % timeout_s)
        st = self.client.get_state()
        r = self.client.get_result()
        if r is None:
            return t.DetectResult(False, False, actionlib.GoalStatus.to_string(st), self.client.get_goal_status_text())
        names = {v: k for k, v in DetectObjectResult.__dict__.items() if k.isupper() and isinstance(v, int)}
        oname = names.get(r.outcome, str(r.outcome))
        pos = None
        if r.found and r.position.header.frame_id:
            pos = (r.position.point.x, r.position.point.y, r.position.point.z)
        ok = st == actionlib.GoalStatus.SUCCEEDED
        return t.DetectResult(bool(r.found), ok, oname, r.message, pos, r.position.header.frame_id,
                              float(r.confidence), int(r.views_checked), r)


class TfOdometer(object):
    """Distance driven: ``base_frame`` in ``map_frame`` sampled at ``rate`` Hz (jumps over ``max_jump`` m, e.g. a
    re-localization, are not counted)."""

    def __init__(self, tf_buffer, map_frame='map', base_frame='base_link', rate=5.0, max_jump=2.0):
        self.tf_buffer, self.map_frame, self.base_frame = tf_buffer, map_frame, base_frame
        self.max_jump = max_jump
        self.total = 0.0
        self.last = None
        self.position = None
        self.timer = rospy.Timer(rospy.Duration(1.0 / rate), self._tick)

    def _tick(self, _evt):
        import tf2_ros
        try:
            tf = self.tf_buffer.lookup_transform(self.map_frame, self.base_frame, rospy.Time(0))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException):
            return
        p = (tf.transform.translation.x, tf.transform.translation.y)
        if self.last is not None:
            d = math.hypot(p[0] - self.last[0], p[1] - self.last[1])
            if d <= self.max_jump:
                self.total += d
        self.last = p
        self.position = p

    def __call__(self):
        return self.total


# ---------------------------------------------------------------------------------------------- the node
class ExecutiveNode(object):

    def __init__(self):
        import actionlib
        import tf2_ros
        from std_msgs.msg import String
        from visualization_msgs.msg import MarkerArray
        from osmag_llm.msg import FindObjectAction

        self._log_handler = RosLogHandler()
        core_log = logging.getLogger('osmag_llm.executive')
        core_log.addHandler(self._log_handler)
        core_log.setLevel(logging.INFO)

        d = {}
        for k in CONFIG_KEYS:
            if rospy.has_param('~' + k):
                d[k] = rospy.get_param('~' + k)
        try:
            self.cfg = ExecutiveConfig.from_dict(d)
        except ValueError as exc:
            raise _Fatal(str(exc))
        self.mode = str(rospy.get_param('~mode', '') or '')
        self.map_frame = str(rospy.get_param('~map_frame', 'map'))
        self.base_frame = str(rospy.get_param('~base_frame', 'base_link'))
        self.marker_frame = str(rospy.get_param('~marker_frame', 'osmag'))
        self.tf_buffer = tf2_ros.Buffer(rospy.Duration(30.0))
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)

        map_file = str(rospy.get_param('~map_file', '') or '')
        osmag_frame = str(rospy.get_param('~osmag_frame', 'osmag'))
        if map_file:
            from osmag_llm.map import MapError, load_map
            try:
                osm_map = load_map(map_file)
            except (MapError, OSError) as exc:
                raise _Fatal('cannot load ~map_file: %s' % exc)
            a = rospy.get_param('~approach', {}) or {}
            fallback = MapApproacher(osm_map, float(a.get('distance', 1.0)), float(a.get('min_distance', 0.6)),
                                     float(a.get('max_distance', 1.5)), float(a.get('clearance', 0.4)),
                                     float(a.get('object_clearance', 0.35)), osmag_frame)
        else:
            fallback = NodeApproacher()
        self.approacher = ServiceApproacher(str(rospy.get_param('~approach_pose_service', 'osmag/approach_pose')),
                                            fallback, bool(rospy.get_param('~approach_from_robot', True)))
        self.retriever = RosRetriever(str(rospy.get_param('~retrieve_service', 'retrieve_nodes')),
                                      int(rospy.get_param('~max_rooms', 0)),
                                      int(rospy.get_param('~max_nodes_per_room', 0)))
        self.navigator = RosNavigator(str(rospy.get_param('~move_base_action', 'move_base')), self.tf_buffer,
                                      str(rospy.get_param('~goal_frame', self.map_frame)),
                                      float(rospy.get_param('~wait_server_s', 10.0)))
        self.detector = RosDetector(str(rospy.get_param('~detect_action', 'detect_object')),
                                    float(rospy.get_param('~wait_server_s', 10.0)))
        self.odometer = TfOdometer(self.tf_buffer, self.map_frame, self.base_frame)
        self.level_param = str(rospy.get_param('~level', '') or '')
        self.level = self.level_param
        if not self.level_param:
            rospy.Subscriber(str(rospy.get_param('~level_topic', 'osmag/current_level')), String, self._on_level,
                             queue_size=1)
        self.marker_pub = rospy.Publisher('~markers', MarkerArray, queue_size=2, latch=True)
        self.state_pub = rospy.Publisher('~state', String, queue_size=5, latch=True)
        self._goal_start = 0.0
        self.server = actionlib.SimpleActionServer(str(rospy.get_param('~action_name', 'find_object')),
                                                   FindObjectAction, execute_cb=self._execute, auto_start=False)
        self.server.start()
        rospy.loginfo('search_executive: action %s ready (retrieval %s, approach %s or %s, navigation %s, '
                      'detection %s)', rospy.resolve_name(str(rospy.get_param('~action_name', 'find_object'))),
                      rospy.resolve_name(self.retriever.service), rospy.resolve_name(self.approacher.service),
                      type(fallback).__name__, rospy.resolve_name(self.navigator.action),
                      rospy.resolve_name(self.detector.action))

    def _on_level(self, msg):
        self.level = msg.data.strip()

    # ------------------------------------------------------------------ progress
    def _progress(self, state, index, res):
        from std_msgs.msg import String
        from osmag_llm.msg import FindObjectFeedback
        fb = FindObjectFeedback(state=state, nodes_total=len(res.visits), nodes_visited=res.nodes_visited)
        fb.elapsed_s = time.monotonic() - self._goal_start
        if 0 <= index < len(res.visits):
            v = res.visits[index]
            n = v.node
            fb.rank = max(0, min(255, n.rank or index + 1))
            fb.room_id, fb.room_name, fb.node_id, fb.node_kind = n.room_id, n.room_name, n.node_id, n.kind
            fb.node_label = n.label
            fb.message = '%s %s #%d %s (%s, %s)' % (state.lower(), res.object_name or '', fb.rank, n.node_id,
                                                    n.kind, n.room_name)
        elif state == t.DONE:
            fb.message = '%s: %s' % (res.outcome_name, res.message)
        else:
            fb.message = state.lower()
        if self.server.is_active():
            self.server.publish_feedback(fb)
        self.state_pub.publish(String(data='%s %s' % (state, fb.message)))
        self._markers(res, index if state != t.DONE else -1)

    def _markers(self, res, current):
        from visualization_msgs.msg import Marker, MarkerArray
        arr = MarkerArray()
        clear = Marker()
        clear.header.frame_id = self.marker_frame
        clear.action = Marker.DELETEALL
        arr.markers.append(clear)
        now = rospy.Time.now()

        def marker(ns, mid, mtype, frame, xyz, color, scale, text=''):
            m = Marker()
            m.header.frame_id, m.header.stamp = frame, now
            m.ns, m.id, m.type, m.action = ns, mid, mtype, Marker.ADD
            m.pose.position.x, m.pose.position.y, m.pose.position.z = xyz
            m.pose.orientation.w = 1.0
            m.scale.x, m.scale.y, m.scale.z = scale
            m.color.r, m.color.g, m.color.b = color
            m.color.a = 1.0
            m.text = text
            arr.markers.append(m)
            return m

        for i, v in enumerate(res.visits):
            n = v.node
            color = CURRENT_COLOR if i == current else STATUS_COLORS.get(v.status, (0.6, 0.6, 0.6))
            marker('search_nodes', i, Marker.SPHERE, n.frame_id, (n.x, n.y, max(0.2, n.z)), color, (0.3, 0.3, 0.3))
            marker('search_labels', i, Marker.TEXT_VIEW_FACING, n.frame_id, (n.x, n.y, max(0.2, n.z) + 0.45),
                   (1.0, 1.0, 1.0), (0.0, 0.0, 0.22), '#%d %s' % (n.rank or i + 1, v.status.replace('_', ' ')))
            if v.pose is not None:
                m = marker('search_approach', i, Marker.ARROW, v.pose.frame_id, (v.pose.x, v.pose.y, 0.05), color,
                           (0.5, 0.08, 0.08))
                m.pose.orientation.z, m.pose.orientation.w = math.sin(v.pose.yaw / 2), math.cos(v.pose.yaw / 2)
        det = res.detection
        if res.found and det is not None and det.position is not None:
            marker('search_found', 0, Marker.SPHERE, det.frame_id or self.map_frame, det.position, (0.1, 1.0, 0.1),
                   (0.35, 0.35, 0.35))
            marker('search_found', 1, Marker.TEXT_VIEW_FACING, det.frame_id or self.map_frame,
                   (det.position[0], det.position[1], det.position[2] + 0.5), (0.1, 1.0, 0.1), (0.0, 0.0, 0.3),
                   'found: %s' % res.object_name)
        self.marker_pub.publish(arr)

    # ------------------------------------------------------------------ goals
    def _execute(self, goal):
        from osmag_llm.msg import FindObjectResult
        self._goal_start = time.monotonic()
        cfg = copy.copy(self.cfg)
        if goal.timeout_s > 0:
            cfg.total_timeout_s = float(goal.timeout_s)
        ex = SearchExecutive(self.retriever, self.approacher, self.navigator, self.detector, cfg,
                             odometer=self.odometer, current_level=lambda: self.level, on_progress=self._progress)
        rospy.loginfo('search_executive: goal %r (mode %r, object %r)', goal.query, goal.mode or self.mode,
                      goal.object)

        def should_stop():
            return self.server.is_preempt_requested() or rospy.is_shutdown()

        res = ex.run(goal.query, goal.mode or self.mode, goal.object, should_stop)
        out = FindObjectResult()
        out.found, out.outcome, out.message = res.found, res.outcome, res.message
        out.object = res.object_name
        out.nodes_visited = res.nodes_visited
        out.nodes_total = len(res.visits)
        out.path_length_m = res.path_length_m
        out.elapsed_s = res.elapsed_s
        if res.node is not None and res.node.raw is not None:
            out.node = res.node.raw
        det = res.detection
        if det is not None and det.position is not None:
            out.position.header.frame_id = det.frame_id
            out.position.header.stamp = rospy.Time.now()
            out.position.point.x, out.position.point.y, out.position.point.z = det.position
            out.confidence = det.confidence
        for i, v in enumerate(res.visits):
            n = v.node
            out.visits.append('#%d %s %s (%s) %s: %s%s' % (n.rank or i + 1, n.node_id, n.kind, n.room_name,
                                                           n.label[:40], v.status,
                                                           ' - %s' % v.message if v.message else ''))
        log = rospy.loginfo if res.outcome in (t.SUCCESS, t.PREEMPTED) else rospy.logwarn
        log('search_executive: %r -> %s in %.1f s, %.1f m, %d/%d nodes visited: %s', goal.query, res.outcome_name,
            res.elapsed_s, res.path_length_m, res.nodes_visited, len(res.visits), res.message)
        if res.outcome == t.SUCCESS:
            self.server.set_succeeded(out, res.message)
        elif res.outcome == t.PREEMPTED:
            self.server.set_preempted(out, res.message)
        else:
            self.server.set_aborted(out, res.message)

    def shutdown(self):
        logging.getLogger('osmag_llm.executive').removeHandler(self._log_handler)


def main(argv=None):
    rospy.init_node(NODE_NAME)
    try:
        node = ExecutiveNode()
    except _Fatal as exc:
        rospy.logfatal('search_executive: %s', exc)
        return 1
    rospy.on_shutdown(node.shutdown)
    rospy.spin()
    return 0


if __name__ == '__main__':
    sys.exit(main())
