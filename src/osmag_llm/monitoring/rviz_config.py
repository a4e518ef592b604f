"""Reading an rviz config (``rviz/*.rviz``, YAML): the displays with their topics and the message types they
need, the tools' topics, the default view's scale, and the marker namespaces a display hides (ROS-free; used
by the display-topic rostest and the text-size test, docs/monitoring.md)."""
from typing import Dict, List, Optional

import yaml

# display class -> (config key of its topic, message type it subscribes)
DISPLAY_TOPICS = {
    'rviz/Map': ('Topic', 'nav_msgs/OccupancyGrid'),
    'rviz/MarkerArray': ('Marker Topic', 'visualization_msgs/MarkerArray'),
    'rviz/Marker': ('Marker Topic', 'visualization_msgs/Marker'),
    'rviz/Path': ('Topic', 'nav_msgs/Path'),
    'rviz/LaserScan': ('Topic', 'sensor_msgs/LaserScan'),
    'rviz/Image': ('Image Topic', 'sensor_msgs/Image'),
    'rviz/Camera': ('Image Topic', 'sensor_msgs/Image'),
    'rviz/PointCloud2': ('Topic', 'sensor_msgs/PointCloud2'),
    'rviz/Polygon': ('Topic', 'geometry_msgs/PolygonStamped'),
    'rviz/PoseArray': ('Topic', 'geometry_msgs/PoseArray'),
    'rviz/Pose': ('Topic', 'geometry_msgs/PoseStamped'),
    'rviz/Odometry': ('Topic', 'nav_msgs/Odometry'),
}
NO_TOPIC = ('rviz/Grid', 'rviz/TF', 'rviz/RobotModel', 'rviz/Axes', 'rviz/Group')
# tool class -> message type it publishes (something must subscribe)
TOOL_TOPICS = {
    'rviz/SetInitialPose': 'geometry_msgs/PoseWithCovarianceStamped',
    'rviz/SetGoal': 'geometry_msgs/PoseStamped',
    'rviz/PublishPoint': 'geometry_msgs/PointStamped',
}


class RvizConfigError(ValueError):
    pass


class Display(object):
    __slots__ = ('cls', 'name', 'enabled', 'topic', 'msg_type', 'namespaces', 'raw')

    def __init__(self, cls, name, enabled, topic, msg_type, namespaces, raw):
        self.cls, self.name, self.enabled, self.topic, self.msg_type = cls, name, enabled, topic, msg_type
        self.namespaces = namespaces     # ns -> shown (MarkerArray "Namespaces"; missing = shown)
        self.raw = raw

    def shows_namespace(self, ns: str) -> bool:
        return bool(self.namespaces.get(ns, True))

    def __repr__(self):
        return 'Display(%s %r %s)' % (self.cls, self.name, self.topic)


class RvizConfig(object):
    def __init__(self, path: str, data: dict):
        self.path = path
        self.data = data
        vm = data.get('Visualization Manager')
        if not isinstance(vm, dict):
            raise RvizConfigError('%s: no "Visualization Manager" section' % path)
        self.vm = vm
        self.displays = []  # type: List[Display]
        self._collect(vm.get('Displays') or [], True)

    def _collect(self, items, parent_enabled):
        for d in items:
            if not isinstance(d, dict) or 'Class' not in d:
                raise RvizConfigError('%s: a display without "Class": %r' % (self.path, d))
            cls = str(d['Class'])
            enabled = parent_enabled and bool(d.get('Enabled', True))
            if cls == 'rviz/Group':
                self._collect(d.get('Displays') or [], enabled)
                continue
            topic, msg_type = '', ''
            if cls in DISPLAY_TOPICS:
                key, msg_type = DISPLAY_TOPICS[cls]
                topic = str(d.get(key, '') or '')
                if not topic:
                    raise RvizConfigError('%s: display %r (%s) has no "%s"' % (self.path, d.get('Name'), cls, key))
            elif cls not in NO_TOPIC:
                raise RvizConfigError('%s: display %r: class %s is not known to osmag_llm.monitoring.rviz_config'
                                      % (self.path, d.get('Name'), cls))
            ns = d.get('Namespaces') or {}
            if not isinstance(ns, dict):
                raise RvizConfigError('%s: display %r: "Namespaces" is not a mapping' % (self.path, d.get('Name')))
            self.displays.append(Display(cls, str(d.get('Name', '')), enabled, topic, msg_type,
                                         dict((str(k), bool(v)) for k, v in ns.items()), d))

    # ---------------------------------------------------------------- queries
    def topic_displays(self, enabled_only: bool = True) -> List[Display]:
        return [d for d in self.displays if d.topic and (d.enabled or not enabled_only)]

    def tools(self) -> List[Dict[str, str]]:
        """[{class, topic, msg_type}] of the tools that publish."""
        out = []
        for t in self.vm.get('Tools') or []:
            cls = str(t.get('Class', ''))
            if cls in TOOL_TOPICS:
                out.append({'class': cls, 'topic': str(t.get('Topic', '')), 'msg_type': TOOL_TOPICS[cls]})
        return out

    def fixed_frame(self) -> str:
        return str((self.vm.get('Global Options') or {}).get('Fixed Frame', ''))

    def view(self) -> dict:
        v = ((self.vm.get('Views') or {}).get('Current')) or {}
        if not isinstance(v, dict):
            raise RvizConfigError('%s: Views/Current is not a mapping' % self.path)
        return v

    def pixels_per_metre(self) -> float:
        """The default view's scale; only a top-down orthographic view has one for the whole map."""
        v = self.view()
        if v.get('Class') != 'rviz/TopDownOrtho':
            raise RvizConfigError('%s: the default view is %s, not rviz/TopDownOrtho (no fixed scale)'
                                  % (self.path, v.get('Class')))
        try:
            s = float(v['Scale'])
        except (KeyError, TypeError, ValueError):
            raise RvizConfigError('%s: Views/Current has no numeric "Scale"' % self.path)
        if not s > 0.0:
            raise RvizConfigError('%s: Views/Current/Scale %r must be > 0' % (self.path, s))
        return s

    def display_for(self, topic: str) -> Optional[Display]:
        for d in self.displays:
            if d.topic == topic or d.topic.lstrip('/') == topic.lstrip('/'):
                return d
        return None


def load_rviz_config(path: str) -> RvizConfig:
    try:
        with open(path, 'r') as f:
            data = yaml.safe_load(f)
    except OSError as e:
        raise RvizConfigError('%s: cannot read: %s' % (path, e.strerror or e))
    except yaml.YAMLError as e:
        raise RvizConfigError('%s: not YAML: %s' % (path, str(e).replace('\n', ' ')))
    if not isinstance(data, dict):
        raise RvizConfigError('%s: not an rviz config (top level is not a mapping)' % path)
    return RvizConfig(path, data)


def text_height_px(marker_scale_z: float, pixels_per_metre: float) -> float:
    """On-screen height of a TEXT_VIEW_FACING marker (scale.z = the height of a capital letter in metres)."""
    return float(marker_scale_z) * float(pixels_per_metre)
