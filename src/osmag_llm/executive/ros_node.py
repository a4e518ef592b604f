"""``search_executive``: the ``find_object`` action server (osmag_llm/FindObjectAction) around
:class:`osmag_llm.executive.SearchExecutive` (topics, actions and parameters: docs/executive.md).

Steps: ``retrieve_nodes`` (osmag_llm/RetrieveNodes) -> approach pose (``osmag/approach_pose`` when that service
runs, else :class:`~osmag_llm.executive.approach.MapApproacher` on ``~osmag_file``) -> ``move_base``
(move_base_msgs/MoveBaseAction, goal transformed to ``~goal_frame``) -> ``detect_object`` (osmag_llm/DetectObject,
look hint = the node).  actionlib states: SUCCESS -> SUCCEEDED; PREEMPTED -> PREEMPTED; every other outcome ->
ABORTED (``result.outcome`` + ``result.message`` say why).
"""
import copy
import logging
import math
import sys
import time

import rospy

from osmag_llm.log_text import log_text
from osmag_llm.pose import quaternion_from_yaw, yaw_of
from osmag_llm.ros_logging import RosLogHandler

from ..monitoring.colors import status_rgb
from . import types as t
from .approach import MapApproacher, NodeApproacher
from .ros_steps import (RosDetector, RosNavigator, RosPathLengths, RosRetriever, RosSystemCheck, ServiceApproacher,
                        TfOdometer)
from .search import ExecutiveConfig, SearchExecutive

NODE_NAME = 'search_executive'
CONFIG_KEYS = [k for k in ExecutiveConfig().__dict__]

CURRENT_COLOR = status_rgb('current')    # node states: the one colour scheme (docs/monitoring.md)


class _Fatal(Exception):
    pass


def node_msg(n):
    """osmag_llm/ResponseNode of a node the executive made itself (a sweep room)."""
    from osmag_llm.msg import ResponseNode
    m = ResponseNode(room_id=n.room_id, room_name=n.room_name, level=n.level, node_id=n.node_id, kind=n.kind,
                     label=n.label, rank=max(0, min(255, n.rank)))
    m.position.header.frame_id = n.frame_id
    m.position.point.x, m.position.point.y, m.position.point.z = n.x, n.y, n.z
    return m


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

        from osmag_llm.ros_params import osmag_file
        map_file = osmag_file()
        osmag_frame = str(rospy.get_param('~osmag_frame', 'osmag'))
        self.osmag_frame = osmag_frame
        osm_map = None
        if map_file:
            from osmag_llm.map import MapError, load_map
            try:
                osm_map = load_map(map_file)
            except (MapError, OSError) as exc:
                raise _Fatal('cannot load ~osmag_file: %s' % exc)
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
                                      int(rospy.get_param('~max_nodes_per_room', 0)), osm_map, self.cfg.sweep,
                                      str(rospy.get_param('~sweep_model_dir', '') or ''),
                                      str(rospy.get_param('~sweep_cache_dir', '') or ''))
        self.navigator = RosNavigator(str(rospy.get_param('~move_base_action', 'move_base')), self.tf_buffer,
                                      str(rospy.get_param('~goal_frame', self.map_frame)),
                                      float(rospy.get_param('~wait_server_s', 10.0)))
        self.navigator.pose_frame, self.navigator.base_frame = osmag_frame, self.base_frame
        self.detector = RosDetector(str(rospy.get_param('~detect_action', 'detect_object')),
                                    float(rospy.get_param('~wait_server_s', 10.0)))
        self.path_lengths = RosPathLengths(str(rospy.get_param('~path_lengths_service', 'osmag/path_lengths')))
        self.system_check = RosSystemCheck(self.tf_buffer, osmag_frame, self.base_frame, self.retriever.service,
                                           self.navigator.client, self.detector.client,
                                           lambda: bool(self.level) or not self.cfg.skip_other_levels)
        self.operator_goal = False
        from geometry_msgs.msg import PoseStamped
        rospy.Subscriber(str(rospy.get_param('~operator_goal_topic', '/move_base_simple/goal')), PoseStamped,
                         self._on_operator_goal, queue_size=1)
        self.observations = None
        self._make_observations(map_file)
        if self.observations is not None:     # the sweep, views, twins and map approach poses read what it writes
            self.observations.follow(self.retriever, *([fallback] if isinstance(fallback, MapApproacher) else []))
        self.odometer = TfOdometer(self.tf_buffer, self.map_frame, self.base_frame)
        self.level_param = str(rospy.get_param('~level', '') or '')
        self.level = self.level_param
        if not self.level_param:
            rospy.Subscriber(str(rospy.get_param('~level_topic', 'osmag/current_level')), String, self._on_level,
                             queue_size=1)
        self._make_level_changer(osm_map, osmag_frame)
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

    def _make_level_changer(self, osm_map, osmag_frame):
        """The navigator's level changes (``~change_level_action``; '' = none): only where other-level nodes are
        searched (``~skip_other_levels`` false).  A level given by ``~level`` follows the ride's result."""
        if self.cfg.skip_other_levels:
            return
        from .ros_level_steps import level_changer_from_params
        try:
            ch = level_changer_from_params(osm_map, lambda: self.level, self.path_lengths, osmag_frame,
                                           on_level=self._set_level if self.level_param else None)
        except ValueError as exc:
            raise _Fatal(str(exc))
        self.navigator.level_changer = ch
        if ch is None:
            rospy.loginfo('search_executive: ~change_level_action is empty: other-level nodes are not searched')
        else:
            why = ch.unavailable()
            rospy.loginfo('search_executive: level changes through %s%s', ch.client.name,
                          ' (not yet: %s)' % why if why else '')

    def _set_level(self, level):
        self.level = level

    def _on_level(self, msg):
        self.level = msg.data.strip()

    def _on_operator_goal(self, _msg):
        if self.server.is_active():
            rospy.logwarn('search_executive: an operator goal on %s: the search ends',
                          rospy.resolve_name(str(rospy.get_param('~operator_goal_topic', '/move_base_simple/goal'))))
            self.operator_goal = True

    def _make_observations(self, map_file):
        """The observations writer (``~observations_file``: '' = off)."""
        from osmag_llm.map import MapError
        from osmag_llm.map.observations import resolve_path
        path = resolve_path(str(rospy.get_param('~observations_file', '') or ''))
        if not path:
            return
        if not map_file:
            raise _Fatal('~observations_file needs ~osmag_file')
        from .observe import ObservationRecorder
        try:
            self.observations = ObservationRecorder(map_file, path, float(rospy.get_param(
                '~record_min_confidence', 0.5)), str(rospy.get_param('~observer', 'search_executive')),
                on_written=self._publish_map_version, to_map=self._to_osmag)
        except (ValueError, OSError, MapError) as exc:
            raise _Fatal('~observations_file: %s' % exc)
        from std_msgs.msg import String
        self.version_pub = rospy.Publisher(str(rospy.get_param('~map_version_topic', 'osmag/map_version')), String,
                                           queue_size=1, latch=True)
        self._publish_map_version(self.observations.version())
        rospy.loginfo('search_executive: observations in %s', path)

    def _to_osmag(self, frame, xyz):
        """A detection's position in the map's own frame (``~osmag_frame``), None without tf."""
        import tf2_ros
        if not frame or frame == self.osmag_frame:
            return xyz
        try:
            tf = self.tf_buffer.lookup_transform(self.osmag_frame, frame, rospy.Time(0), rospy.Duration(1.0))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException):
            return None
        q, tr = tf.transform.rotation, tf.transform.translation
        yaw = yaw_of(q)
        c, s = math.cos(yaw), math.sin(yaw)
        return (c * xyz[0] - s * xyz[1] + tr.x, s * xyz[0] + c * xyz[1] + tr.y, xyz[2] + tr.z)

    def _publish_map_version(self, version):
        from std_msgs.msg import String
        self.version_pub.publish(String(data=version))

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
            fb.round, fb.level = v.round, n.level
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
            color = CURRENT_COLOR if i == current else status_rgb(v.status)
            marker('search_nodes', i, Marker.SPHERE, n.frame_id, (n.x, n.y, max(0.2, n.z)), color, (0.3, 0.3, 0.3))
            marker('search_labels', i, Marker.TEXT_VIEW_FACING, n.frame_id, (n.x, n.y, max(0.2, n.z) + 0.45),
                   (1.0, 1.0, 1.0), (0.0, 0.0, 0.22), '#%d %s' % (n.rank or i + 1, v.status.replace('_', ' ')))
            if v.pose is not None:
                m = marker('search_approach', i, Marker.ARROW, v.pose.frame_id, (v.pose.x, v.pose.y, 0.05), color,
                           (0.5, 0.08, 0.08))
                o = m.pose.orientation
                o.x, o.y, o.z, o.w = quaternion_from_yaw(v.pose.yaw)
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
        ex = SearchExecutive(self.retriever, self.approacher, self.navigator, self.detector, cfg,
                             odometer=self.odometer, current_level=lambda: self.level, on_progress=self._progress,
                             path_lengths=self.path_lengths, observations=self.observations,
                             system_check=self.system_check)
        rospy.loginfo("search_executive: goal '%s' (mode '%s', object '%s', budget %d rooms / %.1f m)",
                      log_text(goal.query), log_text(goal.mode or self.mode), log_text(goal.object),
                      goal.budget_rooms, goal.budget_distance_m)
        self.operator_goal = False

        def should_stop():
            return self.server.is_preempt_requested() or rospy.is_shutdown() or self.operator_goal

        res = ex.run(goal.query, goal.mode or self.mode, goal.object, should_stop, goal.budget_rooms,
                     goal.budget_distance_m, goal.timeout_s)
        if self.operator_goal and res.outcome == t.PREEMPTED:
            res.message = 'operator goal'
            self._progress(t.DONE, -1, res)
        out = FindObjectResult()
        out.found, out.outcome, out.message = res.found, res.outcome, res.message
        out.object = res.object_name
        out.nodes_visited = res.nodes_visited
        out.nodes_total = len(res.visits)
        out.path_length_m = res.path_length_m
        out.elapsed_s = res.elapsed_s
        out.rounds = [r.line() for r in res.rounds]
        out.rounds_total = len(res.rounds)
        out.rooms_visited = res.rooms_visited
        out.found_on_the_way = res.found_on_the_way
        if res.node is not None:
            out.node = res.node.raw if res.node.raw is not None else node_msg(res.node)
        det = res.detection
        if det is not None and det.position is not None:
            out.position.header.frame_id = det.frame_id
            out.position.header.stamp = rospy.Time.now()
            out.position.point.x, out.position.point.y, out.position.point.z = det.position
            out.confidence = det.confidence
        for i, v in enumerate(res.visits):
            n = v.node
            out.visits.append('r%d #%d %s %s (%s) %s: %s%s' % (v.round, n.rank or i + 1, n.node_id, n.kind,
                                                               n.room_name, n.label[:40], v.status,
                                                           ' - %s' % v.message if v.message else ''))
        log = rospy.loginfo if res.outcome in (t.SUCCESS, t.PREEMPTED) else rospy.logwarn
        log("search_executive: '%s' -> %s in %.1f s, %.1f m, %d/%d nodes visited: %s", log_text(goal.query),
            res.outcome_name, res.elapsed_s, res.path_length_m, res.nodes_visited, len(res.visits),
            log_text(res.message, 2000))
        if res.outcome == t.SUCCESS:
            self.server.set_succeeded(out, res.message)
        elif res.outcome == t.PREEMPTED:
            self.server.set_preempted(out, res.message)
        else:
            self.server.set_aborted(out, res.message)

    def shutdown(self):
        logging.getLogger('osmag_llm.executive').removeHandler(self._log_handler)


def main(argv=None):
    from osmag_llm.llm.venv import add_workspace_venv
    add_workspace_venv()        # the sweep's room typing needs the offline model's packages (.ws/venv)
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
