"""``search_monitor``: the rospy node around :class:`~osmag_llm.monitoring.panel.SearchPanel` (docs/monitoring.md).

Subscribes the ``find_object`` action's goal / feedback / result topics, ``retrieval_server/last_answer`` (JSON)
and ``osmag/current_level``; publishes ``~text_markers`` (visualization_msgs/MarkerArray, latched): the query, the
answer, the reasoning, the current step and node labels, one namespace per kind.  With ``~robot_body: true`` (the
simulator) it also publishes ``~robot_markers``: the robot's disc and heading, frame-locked to ``~robot_frame``.
A bad parameter ends the node with one FATAL line and exit code 1.
"""
import json
import sys
import threading

NODE_NAME = 'search_monitor'


class _Fatal(Exception):
    pass


def _msg_dict(msg) -> dict:
    """A (flat-enough) message as a dict; nested messages become dicts, lists of strings stay lists."""
    out = {}
    for slot in getattr(msg, '__slots__', []):
        v = getattr(msg, slot)
        if hasattr(v, '__slots__') and not isinstance(v, (str, bytes)):
            v = _msg_dict(v)
        elif isinstance(v, (list, tuple)):
            v = [_msg_dict(i) if hasattr(i, '__slots__') else i for i in v]
        out[slot] = v
    return out


def outcome_names() -> dict:
    from osmag_llm.msg import FindObjectResult
    return dict((getattr(FindObjectResult, k), k) for k in dir(FindObjectResult)
                if k.isupper() and isinstance(getattr(FindObjectResult, k), int))


def text_marker(item, frame_id, stamp):
    from visualization_msgs.msg import Marker
    from .colors import rgb
    m = Marker()
    m.header.frame_id, m.header.stamp = frame_id, stamp
    m.ns, m.id, m.type, m.action = item.ns, item.id, Marker.TEXT_VIEW_FACING, Marker.ADD
    m.pose.position.x, m.pose.position.y, m.pose.position.z = item.x, item.y, item.z
    m.pose.orientation.w = 1.0
    m.scale.z = item.size
    m.color.r, m.color.g, m.color.b = rgb(item.color)
    m.color.a = 1.0
    m.text = item.text
    return m


def robot_markers(frame_id, radius, stamp):
    """MarkerArray of the robot body (disc + heading wedge) in the robot's frame, frame-locked."""
    from geometry_msgs.msg import Point
    from visualization_msgs.msg import Marker, MarkerArray
    from .colors import rgb
    from .footprint import disc, heading_wedge
    arr = MarkerArray()
    body = Marker()
    body.header.frame_id, body.header.stamp = frame_id, stamp
    body.ns, body.id, body.type, body.action = 'robot_body', 0, Marker.CYLINDER, Marker.ADD
    body.pose.position.z = 0.2
    body.pose.orientation.w = 1.0
    body.scale.x = body.scale.y = 2.0 * radius
    body.scale.z = 0.4
    body.color.r, body.color.g, body.color.b = rgb('robot')
    body.color.a = 0.95
    body.frame_locked = True
    outline = Marker()
    outline.header = body.header
    outline.ns, outline.id, outline.type, outline.action = 'robot_outline', 0, Marker.LINE_STRIP, Marker.ADD
    outline.pose.orientation.w = 1.0
    outline.scale.x = 0.04
    outline.color.r, outline.color.g, outline.color.b = rgb('robot_heading')
    outline.color.a = 1.0
    outline.frame_locked = True
    outline.points = [Point(x=x, y=y, z=0.42) for x, y in disc(radius)]
    wedge = Marker()
    wedge.header = body.header
    wedge.ns, wedge.id, wedge.type, wedge.action = 'robot_heading', 0, Marker.TRIANGLE_LIST, Marker.ADD
    wedge.pose.orientation.w = 1.0
    wedge.scale.x = wedge.scale.y = wedge.scale.z = 1.0
    wedge.color.r, wedge.color.g, wedge.color.b = rgb('robot_heading')
    wedge.color.a = 1.0
    wedge.frame_locked = True
    wedge.points = [Point(x=x, y=y, z=0.43) for x, y in heading_wedge(radius)]
    arr.markers = [body, outline, wedge]
    return arr


class SearchMonitor(object):

    def __init__(self):
        import rospy
        from std_msgs.msg import String
        from visualization_msgs.msg import MarkerArray
        from osmag_llm.msg import FindObjectActionFeedback, FindObjectActionGoal, FindObjectActionResult
        from osmag_llm.map import MapError, load_map
        from .panel import MapInfo, PanelConfig, PanelError, SearchPanel

        def p(name, default):
            return rospy.get_param('~' + name, default)

        from osmag_llm.ros_params import osmag_file
        map_file = osmag_file()
        if not map_file:
            raise _Fatal('parameter ~osmag_file is not set (the semantic-osmAG map the search runs on)')
        try:
            info = MapInfo.from_map(load_map(map_file))
        except MapError as e:
            raise _Fatal('cannot load ~osmag_file: %s' % e)
        except (OSError, ValueError) as e:
            raise _Fatal('cannot load ~osmag_file %s: %s' % (map_file, e))
        try:
            xy = p('panel_xy', [])
            if xy not in (None, '', []) and (not isinstance(xy, (list, tuple)) or len(xy) != 2):
                raise PanelError('~panel_xy %r: must be [x, y] (m, map frame) or []' % (xy,))
            cfg = PanelConfig(text_size=p('text_size', 0.36), label_size=p('label_size', 0.32),
                              line_spacing=p('line_spacing', 1.4), width_chars=p('width_chars', 95),
                              max_rooms=p('max_rooms', 3), reasoning_chars=p('reasoning_chars', 420),
                              reasoning_lines=p('reasoning_lines', 3), labels=p('labels', 'current_room'),
                              label_chars=p('label_chars', 28), viewpoint_items=p('viewpoint_items', 3),
                              margin=p('margin', 0.8), panel_xy=xy)
        except (PanelError, TypeError, ValueError) as e:
            raise _Fatal('bad parameter: %s' % e)
        self.frame_id = str(p('frame_id', 'osmag'))
        self.panel = SearchPanel(info, cfg)
        self.outcomes = outcome_names()
        self.lock = threading.Lock()
        self.pub = rospy.Publisher('~text_markers', MarkerArray, queue_size=2, latch=True)
        if bool(p('robot_body', False)):
            radius = float(p('robot_radius', 0.25))
            if not 0.05 <= radius <= 2.0:
                raise _Fatal('bad parameter: ~robot_radius %r: must be in [0.05, 2] m' % radius)
            self.robot_pub = rospy.Publisher('~robot_markers', MarkerArray, queue_size=1, latch=True)
            self.robot_pub.publish(robot_markers(str(p('robot_frame', 'base_link')), radius, rospy.Time(0)))
        ns = str(p('action_ns', 'find_object')).rstrip('/')
        rospy.Subscriber(ns + '/goal', FindObjectActionGoal, self._on_goal, queue_size=5)
        rospy.Subscriber(ns + '/feedback', FindObjectActionFeedback, self._on_feedback, queue_size=20)
        rospy.Subscriber(ns + '/result', FindObjectActionResult, self._on_result, queue_size=5)
        rospy.Subscriber(str(p('answer_topic', 'retrieval_server/last_answer')), String, self._on_answer,
                         queue_size=2)
        rospy.Subscriber(str(p('level_topic', 'osmag/current_level')), String, self._on_level, queue_size=2)
        self.publish()
        rospy.loginfo('search_monitor: %s, labels %s, publishing %s', map_file, cfg.labels, self.pub.resolved_name)

    # ---------------------------------------------------------------- callbacks
    def _on_goal(self, msg):
        with self.lock:
            self.panel.on_goal(msg.goal.query, msg.goal.object)
        self.publish()

    def _on_answer(self, msg):
        import rospy
        from .panel import PanelError
        try:
            d = json.loads(msg.data)
            with self.lock:
                self.panel.on_answer(d)
        except (ValueError, PanelError) as e:
            rospy.logwarn_throttle(10.0, 'search_monitor: unusable retrieval answer: %s' % e)
            return
        self.publish()

    def _on_feedback(self, msg):
        with self.lock:
            self.panel.on_feedback(_msg_dict(msg.feedback))
        self.publish()

    def _on_result(self, msg):
        d = _msg_dict(msg.result)
        d['outcome_name'] = self.outcomes.get(d.get('outcome'), str(d.get('outcome')))
        with self.lock:
            if self.panel.goal is None:
                self.panel.on_goal('(started before the monitor)')
            self.panel.on_result(d)
        self.publish()

    def _on_level(self, msg):
        with self.lock:
            self.panel.on_level(msg.data)
        self.publish()

    def publish(self):
        import rospy
        from visualization_msgs.msg import Marker, MarkerArray
        with self.lock:
            items = self.panel.items()
        arr = MarkerArray()
        clear = Marker()
        clear.header.frame_id = self.frame_id
        clear.action = Marker.DELETEALL
        arr.markers.append(clear)
        stamp = rospy.Time.now()
        arr.markers.extend(text_marker(i, self.frame_id, stamp) for i in items)
        self.pub.publish(arr)


def main(argv=None) -> int:
    import rospy
    rospy.init_node(NODE_NAME)
    try:
        SearchMonitor()
    except _Fatal as e:
        rospy.logfatal('%s: %s', rospy.get_name(), e)
        return 1
    rospy.spin()
    return 0


if __name__ == '__main__':
    sys.exit(main())
