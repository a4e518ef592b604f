"""The step adapters of ``search_executive`` (rospy): ``retrieve_nodes`` (rounds with exclusions; the sweep and the
twins from the room-type probabilities of ``~osmag_file`` with its observations), ``osmag/approach_pose``,
``move_base`` (+ the robot's pose from tf and ``change_level``), ``detect_object`` (LOOK at a node, WATCH on the
way), ``osmag/path_lengths``, the cold-start check and the tf odometer.  docs/executive.md describes the topics,
services and parameters.
"""
import logging
import math
import threading
import time

import rospy

from osmag_llm.pose import quaternion_from_yaw, wrap_angle, yaw_of

from . import types as t
from .interfaces import Approacher, Detector, Navigator, PathLengths, Retriever, SystemCheck, first_rooms

log = logging.getLogger('osmag_llm.executive')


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


class _ServerWatch(object):
    """``done()`` for :func:`_wait` on an action goal that also notices the server going away: its connections are
    checked once a second (actionlib's ``wait_for_server``), and ``lost`` is set once they were gone for
    ``lost_after_s`` (a dead navigator used to cost the whole ``navigation_timeout_s``, 120 s, per node)."""

    def __init__(self, client, done_states, lost_after_s):
        self.client, self.done_states, self.lost_after_s = client, done_states, max(1.0, float(lost_after_s))
        self.lost = False
        self._next = time.monotonic() + 1.0
        self._gone_since = None

    def __call__(self):
        if self.client.get_state() in self.done_states:
            return True
        now = time.monotonic()
        if now >= self._next:
            self._next = now + 1.0
            if self.client.wait_for_server(rospy.Duration(0.01)):
                self._gone_since = None
            else:
                self._gone_since = self._gone_since or now
                self.lost = now - self._gone_since >= self.lost_after_s
        return self.lost


def _yaw_of(q):
    return yaw_of(q)


def call_bounded(proxy, req, timeout_s, service, error):
    """``proxy(req)`` in a daemon thread, waited for at most ``timeout_s``: a hung service costs the step its time,
    never the executive. A timeout or a service error raises ``error`` naming ``service``."""
    box = {}

    def call():
        try:
            box['resp'] = proxy(req)
        except Exception as exc:  # noqa: BLE001 - a failed call is the step's error
            box['error'] = exc
    th = threading.Thread(target=call, name='%s_call' % service.strip('/').replace('/', '_'))
    th.daemon = True
    th.start()
    th.join(max(0.1, timeout_s))
    if th.is_alive():
        raise error('%s did not answer within %.1f s' % (service, timeout_s))
    if 'error' in box:
        raise error('%s failed: %s' % (service, box['error']))
    return box['resp']


def node_from_msg(m):
    p = m.position
    return t.ResponseNode(m.room_id, m.room_name, m.level, m.node_id, m.kind, m.label, p.point.x, p.point.y,
                          p.point.z, int(m.rank), p.header.frame_id or 'osmag', m)



# ---------------------------------------------------------------------------------------------- step adapters
class RosRetriever(Retriever):

    def __init__(self, service='retrieve_nodes', max_rooms=0, max_nodes_per_room=0, osm_map=None, sweep=True,
                 model_dir='', cache_dir=''):
        from osmag_llm.srv import RetrieveNodes
        self.service = service
        self.max_rooms, self.max_nodes_per_room = int(max_rooms), int(max_nodes_per_room)
        self.proxy = rospy.ServiceProxy(service, RetrieveNodes)
        self.map, self.sweep, self.model_dir, self.cache_dir = osm_map, bool(sweep), model_dir, cache_dir
        if self.sweep and osm_map is None:
            rospy.logwarn('search_executive: no sweep: no ~osmag_file')

    def retrieve(self, query, mode, timeout_s, should_stop):
        from .interfaces import RetrieveRequest
        return self.retrieve_round(RetrieveRequest(query, mode, timeout_s), should_stop)

    def typing_model(self):
        """``~sweep_model_dir`` and ``~sweep_cache_dir`` (its embeddings on disk: the typing of a map the
        observations changed reuses those of the unchanged nodes)."""
        from osmag_llm.retrieval import RetrievalConfig
        return self.model_dir, RetrievalConfig(cache_dir=self.cache_dir).resolved_cache_dir() or 'none'

    def retrieve_round(self, request, should_stop):
        """One round.  A server that ignores the exclusions (it answers searched nodes) is asked once more for
        more rooms; the searched nodes are dropped here and the searched rooms go last."""
        from .interfaces import drop_excluded
        end = time.monotonic() + request.timeout_s
        base = request.max_rooms or self.max_rooms or 3
        ans = self._ask(request, request.max_rooms or self.max_rooms, end, should_stop)
        ex = set(request.exclude_node_ids)
        if ex and any(n.node_id in ex for n in ans.nodes):
            more = min(50, base + len(set(request.searched_room_ids)) + 1)
            ans = drop_excluded(self._ask(request, more, end, should_stop), request.exclude_node_ids)
            ans.nodes = first_rooms(ans.nodes, request.searched_room_ids, base)
        return ans

    def _ask(self, request, max_rooms, end, should_stop):
        from osmag_llm.srv import RetrieveNodesRequest, RetrieveNodesResponse
        timeout_s = max(0.05, end - time.monotonic())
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
        req = RetrieveNodesRequest(
            query=request.query, mode=request.mode, max_rooms=min(255, max_rooms),
            max_nodes_per_room=min(255, request.max_nodes_per_room or self.max_nodes_per_room),
            robot_level=request.robot_level, exclude_node_ids=list(request.exclude_node_ids),
            searched_room_ids=list(request.searched_room_ids), timeout_s=float(timeout_s))

        def call():
            try:
                box['resp'] = self.proxy(req)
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
        return t.Answer(nodes, True, resp.message or resp.reasoning, resp.backend, bool(resp.fallback_used))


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
        resp = call_bounded(self.proxy, req, timeout_s, self.service, t.StepError)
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
        self.pose_frame, self.base_frame = 'osmag', 'base_link'
        self.level_changer = None       # a LevelChanger when ~change_level_action runs

    def robot_pose(self):
        """The robot in the map's coordinates frame (``pose_frame``), None without tf."""
        import tf2_ros
        try:
            tf = self.tf_buffer.lookup_transform(self.pose_frame, self.base_frame, rospy.Time(0))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException):
            return None
        tr = tf.transform.translation
        return t.Pose2D(tr.x, tr.y, _yaw_of(tf.transform.rotation), self.pose_frame, 'tf')

    def _settle(self, done, max_s=1.0):
        """After a cancel: until move_base confirms and the robot stands still (< 1 cm in 0.2 s), at most
        ``max_s`` -- a detection right after a stop on the way must not see a rolling robot."""
        end = time.monotonic() + max_s
        _wait(lambda: self.client.get_state() in done, max_s, lambda: False)
        last = self.robot_pose()
        while last is not None and time.monotonic() < end and not rospy.is_shutdown():
            time.sleep(0.2)
            now = self.robot_pose()
            if now is None or math.hypot(now.x - last.x, now.y - last.y) < 0.01:
                return
            last = now

    def can_change_level(self):
        return self.level_changer is not None and self.level_changer.available()

    def change_level(self, to_level, timeout_s, should_stop):
        if self.level_changer is None:
            return t.NavResult(False, 'no change_level action configured')
        return self.level_changer.change(self, to_level, timeout_s, should_stop)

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
                wrap_angle(pose.yaw + yaw_t))

    def navigate(self, pose, timeout_s, should_stop):
        import actionlib
        from move_base_msgs.msg import MoveBaseGoal
        name = rospy.resolve_name(self.action)
        state = _wait(lambda: self.client.wait_for_server(rospy.Duration(0.1)), min(timeout_s, self.wait_server_s),
                      should_stop, poll=0.0)
        if state == 'stopped':
            raise t.Preempted('while waiting for %s' % name)
        if state == 'timeout':
            raise t.SystemUnavailable('no %s action server (waited %.1f s)' % (name, min(timeout_s,
                                                                                       self.wait_server_s)))
        frame, x, y, yaw = self.to_goal_frame(pose)
        goal = MoveBaseGoal()
        goal.target_pose.header.frame_id = frame
        goal.target_pose.header.stamp = rospy.Time.now()
        goal.target_pose.pose.position.x, goal.target_pose.pose.position.y = x, y
        q = goal.target_pose.pose.orientation
        q.x, q.y, q.z, q.w = quaternion_from_yaw(yaw)
        self.client.send_goal(goal)
        done = (actionlib.GoalStatus.SUCCEEDED, actionlib.GoalStatus.ABORTED, actionlib.GoalStatus.REJECTED,
                actionlib.GoalStatus.PREEMPTED, actionlib.GoalStatus.RECALLED, actionlib.GoalStatus.LOST)
        watch = _ServerWatch(self.client, done, self.wait_server_s)
        state = _wait(watch, timeout_s, should_stop)
        if state != 'done' or watch.lost:
            self.client.cancel_goal()
            if state == 'stopped':
                self._settle(done)
                raise t.Preempted('while driving to (%.2f, %.2f) in %s' % (x, y, frame))
            if watch.lost:
                raise t.SystemUnavailable('the %s action server went away while driving (no connection for %.0f s)'
                                          % (name, watch.lost_after_s))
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
        self.watcher = actionlib.SimpleActionClient(action, DetectObjectAction)   # WATCH goals (own goal handles)
        self.wait_server_s = float(wait_server_s)
        self._watching = False

    # ---- WATCH on the way: the same action, mode 'watch'; a LOOK goal first ends the watch
    def watch_start(self, object_name, timeout_s):
        from osmag_llm.msg import DetectObjectGoal
        if not self.watcher.wait_for_server(rospy.Duration(0.05)):
            return False
        self.watcher.send_goal(DetectObjectGoal(mode='watch', object=object_name, timeout_s=float(timeout_s)))
        self._watching = True
        return True

    def watch_hit(self):
        import actionlib
        if not self._watching or self.watcher.get_state() != actionlib.GoalStatus.SUCCEEDED:
            return None
        r = self.watcher.get_result()
        if r is None or not r.found:
            return None
        pos = (r.position.point.x, r.position.point.y, r.position.point.z) if r.position.header.frame_id else None
        return t.DetectResult(True, True, 'SUCCESS', r.message, pos, r.position.header.frame_id,
                              float(r.confidence), int(r.views_checked), r)

    def watch_stop(self):
        import actionlib
        if not self._watching:
            return
        self._watching = False
        active = (actionlib.GoalStatus.PENDING, actionlib.GoalStatus.ACTIVE)
        if self.watcher.get_state() in active:
            self.watcher.cancel_goal()
            _wait(lambda: self.watcher.get_state() not in active, 1.0, lambda: False)

    def detect(self, object_name, look_hint, timeout_s, should_stop):
        import actionlib
        from osmag_llm.msg import DetectObjectGoal, DetectObjectResult
        name = rospy.resolve_name(self.action)
        state = _wait(lambda: self.client.wait_for_server(rospy.Duration(0.1)), min(timeout_s, self.wait_server_s),
                      should_stop, poll=0.0)
        if state == 'stopped':
            raise t.Preempted('while waiting for %s' % name)
        if state == 'timeout':
            raise t.SystemUnavailable('no %s action server (waited %.1f s)' % (name, min(timeout_s,
                                                                                       self.wait_server_s)))
        self.watch_stop()
        goal = DetectObjectGoal(mode='look', object=object_name, timeout_s=float(timeout_s))
        if look_hint is not None:
            frame, (x, y, z) = look_hint
            goal.look_hint.header.frame_id = frame
            goal.look_hint.point.x, goal.look_hint.point.y, goal.look_hint.point.z = x, y, z
        self.client.send_goal(goal)
        done = (actionlib.GoalStatus.SUCCEEDED, actionlib.GoalStatus.ABORTED, actionlib.GoalStatus.REJECTED,
                actionlib.GoalStatus.PREEMPTED, actionlib.GoalStatus.RECALLED, actionlib.GoalStatus.LOST)
        watch = _ServerWatch(self.client, done, self.wait_server_s)
        state = _wait(watch, timeout_s + 5.0, should_stop)
        if state != 'done' or watch.lost:
            self.client.cancel_goal()
            if state == 'stopped':
                raise t.Preempted('while detecting')
            if watch.lost:
                raise t.SystemUnavailable('the %s action server went away while detecting (no connection for %.0f s)'
                                          % (name, watch.lost_after_s))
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


PATH_LENGTHS_BATCH = 256     # goals per osmag/path_lengths call (the navigator's ~path_lengths_max_goals default)


class RosPathLengths(PathLengths):
    """``osmag/path_lengths`` (osmag_llm/PathLengths, served by osmag_navigator); raises when it does not run
    (the cost order then uses straight lines and says so once)."""

    def __init__(self, service='osmag/path_lengths'):
        self.service = service
        try:
            from osmag_llm.srv import PathLengths as Srv
            self.proxy = rospy.ServiceProxy(service, Srv)
        except ImportError:
            self.proxy = None

    def lengths(self, start, goals, start_level='', goal_levels=None, timeout_s=5.0):
        from geometry_msgs.msg import PoseStamped
        from osmag_llm.srv import PathLengthsRequest
        if self.proxy is None:
            raise RuntimeError('no PathLengths service type in this build')
        try:
            rospy.wait_for_service(self.service, timeout=0.05)
        except rospy.ROSException:
            raise RuntimeError('%s is not available' % rospy.resolve_name(self.service))

        def ps(p):
            m = PoseStamped()
            m.header.frame_id = p.frame_id
            m.pose.position.x, m.pose.position.y = p.x, p.y
            o = m.pose.orientation
            o.x, o.y, o.z, o.w = quaternion_from_yaw(p.yaw)
            return m
        levels = [lv or '' for lv in (goal_levels or [])]
        out = []  # type: list
        end = time.monotonic() + timeout_s
        for k in range(0, max(1, len(goals)), PATH_LENGTHS_BATCH):   # the navigator's ~path_lengths_max_goals
            req = PathLengthsRequest(start=ps(start), start_level=start_level or '',
                                     goals=[ps(g) for g in goals[k:k + PATH_LENGTHS_BATCH]],
                                     goal_levels=levels[k:k + PATH_LENGTHS_BATCH])
            resp = call_bounded(self.proxy, req, max(0.05, end - time.monotonic()), self.service, RuntimeError)
            if not resp.success:
                raise RuntimeError('%s: %s' % (self.service, resp.message))
            out += [float(v) for v in resp.lengths]
        return out


class RosSystemCheck(SystemCheck):
    """Before a search: tf ``pose_frame`` <-> ``base_frame``, the map (a level on ``osmag/current_level`` unless
    the level is a parameter), the retrieval service and the move_base / detect_object servers; waits at most
    ``timeout_s`` in total, logging what it waits for every few seconds."""

    def __init__(self, tf_buffer, pose_frame, base_frame, retrieve_service, nav_client, det_client,
                 level_known=lambda: True):
        self.tf_buffer, self.pose_frame, self.base_frame = tf_buffer, pose_frame, base_frame
        self.retrieve_service, self.nav_client, self.det_client = retrieve_service, nav_client, det_client
        self.level_known = level_known
        self.ready_once = False

    def missing(self):
        import tf2_ros
        out = []
        try:
            self.tf_buffer.lookup_transform(self.pose_frame, self.base_frame, rospy.Time(0))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException):
            out.append('tf %s -> %s' % (self.pose_frame, self.base_frame))
        if not self.level_known():
            out.append('the map (no level on osmag/current_level)')
        try:
            rospy.wait_for_service(self.retrieve_service, timeout=0.02)
        except rospy.ROSException:
            out.append('service %s' % rospy.resolve_name(self.retrieve_service))
        if not self.nav_client.wait_for_server(rospy.Duration(0.02)):
            out.append('action %s' % rospy.resolve_name(self.nav_client.action_client.ns))
        if not self.det_client.wait_for_server(rospy.Duration(0.02)):
            out.append('action %s' % rospy.resolve_name(self.det_client.action_client.ns))
        return out

    def wait_ready(self, timeout_s, should_stop):
        t0 = time.monotonic()
        last_log = t0
        while True:
            miss = self.missing()
            if not miss:
                if not self.ready_once:
                    rospy.loginfo('search_executive: system ready after %.1f s', time.monotonic() - t0)
                self.ready_once = True
                return ''
            now = time.monotonic()
            if should_stop() or rospy.is_shutdown():
                return 'stopped while waiting for %s' % ', '.join(miss)
            if now - t0 >= timeout_s:
                return 'not ready after %.1f s: waiting for %s' % (now - t0, ', '.join(miss))
            if now - last_log >= 3.0 or now == t0:
                rospy.loginfo('search_executive: waiting for %s (%.0f of %.0f s)', ', '.join(miss), now - t0,
                              timeout_s)
                last_log = now
            time.sleep(0.1)
