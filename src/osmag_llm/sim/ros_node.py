"""``osmag_sim``: the rospy node around :class:`osmag_llm.sim.Simulator` (topics, services and parameters:
docs/simulator.md).

One loop at ``~rate`` Hz integrates ``cmd_vel`` and the head, then publishes ``odom``, ``joint_states`` and the
dynamic tf (``odom -> base_link``, ``base_link -> head_pan_link -> head_tilt_link``) with one stamp; a camera
thread renders RGB + depth of the state of the latest loop stamp and publishes it with that same stamp, so the
tf at an image's stamp is exactly the pose it was rendered from.  ``visible_objects`` answers from the world truth.
"""
import math
import sys
import threading

import numpy as np
import rospy

from osmag_llm.pose import quaternion_from_yaw as _quat_yaw, yaw_of as _yaw_of

from . import camera as cam
from .simulator import SimParams, Simulator, Transform2D
from .world import WorldError, load_world

NODE_NAME = 'osmag_sim'


class _Fatal(Exception):
    pass


def _tf(parent, child, xyz, q, stamp):
    from geometry_msgs.msg import TransformStamped
    t = TransformStamped()
    t.header.stamp = stamp
    t.header.frame_id = parent
    t.child_frame_id = child
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = xyz
    t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z, t.transform.rotation.w = q
    return t


def _p(name, default):
    return rospy.get_param('~' + name, default)


def read_params():
    """SimParams from the private namespace (defaults in config/sim/sim.yaml and SimParams)."""
    d = SimParams()
    p = SimParams(
        width=int(_p('camera/width', d.width)), height=int(_p('camera/height', d.height)),
        hfov=float(_p('camera/hfov', d.hfov)), max_depth=float(_p('camera/max_depth', d.max_depth)),
        ceiling=float(_p('camera/ceiling', d.ceiling)),
        pan_joint=str(_p('head/pan_joint', d.pan_joint)), tilt_joint=str(_p('head/tilt_joint', d.tilt_joint)),
        pan_limits=tuple(float(v) for v in _p('head/pan_limits', list(d.pan_limits))),
        tilt_limits=tuple(float(v) for v in _p('head/tilt_limits', list(d.tilt_limits))),
        head_max_velocity=float(_p('head/max_velocity', d.head_max_velocity)),
        initial_tilt=float(_p('head/initial_tilt', d.initial_tilt)),
        laser_x=float(_p('laser/x', d.laser_x)), laser_height=float(_p('laser/z', d.laser_height)))
    v = p.visibility
    v.max_range = float(_p('visibility/max_range', v.max_range))
    v.min_range = float(_p('visibility/min_range', v.min_range))
    v.min_box_px = int(_p('visibility/min_box_px', v.min_box_px))
    v.wall_margin = float(_p('visibility/wall_margin', v.wall_margin))
    h = p.head
    h.pan_x = float(_p('head/pan_x', h.pan_x))
    h.pan_z = float(_p('head/pan_z', h.pan_z))
    h.tilt_x = float(_p('head/tilt_x', h.tilt_x))
    h.tilt_z = float(_p('head/tilt_z', h.tilt_z))
    h.camera_x = float(_p('head/camera_x', h.camera_x))
    b = p.base
    b.max_v = float(_p('base/max_v', b.max_v))
    b.max_w = float(_p('base/max_w', b.max_w))
    b.max_acc_v = float(_p('base/max_acc_v', b.max_acc_v))
    b.max_acc_w = float(_p('base/max_acc_w', b.max_acc_w))
    b.cmd_timeout = float(_p('base/cmd_timeout', b.cmd_timeout))
    b.radius = float(_p('base/radius', b.radius))
    b.collide = bool(_p('base/collide', b.collide))
    if p.width <= 0 or p.height <= 0 or not 0.05 < p.hfov < 3.0:
        raise _Fatal('bad camera parameters: %dx%d, hfov %.3f rad' % (p.width, p.height, p.hfov))
    return p


def read_transform(value, where):
    if value is None or value == '':
        return Transform2D()
    if isinstance(value, dict):
        bad = [k for k in value if k not in ('x', 'y', 'yaw', 'scale')]
        if bad:
            raise _Fatal('%s: unknown key(s) %s (keys: x, y, yaw, scale)' % (where, ', '.join(bad)))
        vals = [value.get('x', 0.0), value.get('y', 0.0), value.get('yaw', 0.0), value.get('scale', 1.0)]
    elif isinstance(value, (list, tuple)) and len(value) in (3, 4):
        vals = list(value) + [1.0] * (4 - len(value))
    else:
        raise _Fatal('%s must be {x, y, yaw, scale} or [x, y, yaw(, scale)]' % where)
    try:
        x, y, yaw, scale = [float(v) for v in vals]
    except (TypeError, ValueError):
        raise _Fatal('%s: not numbers: %r' % (where, value))
    if abs(scale - 1.0) > 1e-9:
        raise _Fatal('%s/scale %.6f: the simulator supports scale 1 only' % (where, scale))
    return Transform2D(x, y, yaw)


class SimNode(object):

    def __init__(self):
        import tf2_ros
        from geometry_msgs.msg import PoseWithCovarianceStamped, Twist
        from nav_msgs.msg import Odometry
        from sensor_msgs.msg import CameraInfo, Image, JointState, LaserScan
        from std_msgs.msg import String
        from trajectory_msgs.msg import JointTrajectory
        from visualization_msgs.msg import MarkerArray
        from osmag_llm.srv import VisibleObjects

        world_file = str(_p('world_file', '') or '')
        from osmag_llm.ros_params import osmag_file
        map_file = osmag_file()
        try:
            self.world = load_world(world_file, map_file)
        except WorldError as exc:
            raise _Fatal(str(exc))
        except Exception as exc:  # noqa: BLE001 - MapError and friends: one line, not a traceback
            raise _Fatal('cannot load the world (%s, map %s): %s' % (world_file or '-', map_file or '-', exc))
        self.params = read_params()
        self.sim = Simulator(self.world, self.params)
        level = str(_p('level', '') or '')
        if level and not self.sim.set_level(level):
            raise _Fatal('~level %r is not a level of %s (%s)' % (level, self.world.map_path,
                                                                 ', '.join(self.world.levels())))
        start = _p('start', None)
        if isinstance(start, dict):
            s = self.world.start
            self.sim.base.teleport(float(start.get('x', s.x)), float(start.get('y', s.y)),
                                   float(start.get('yaw', s.yaw)))
        self.m2o = read_transform(_p('map_to_osmag', None), rospy.resolve_name('~map_to_osmag'))
        self.o2m = self.m2o.inverse()

        self.map_frame = str(_p('map_frame', 'map'))
        self.odom_frame = str(_p('odom_frame', 'odom'))
        self.base_frame = str(_p('base_frame', 'base_link'))
        self.osmag_frame = str(_p('osmag_frame', 'osmag'))
        self.camera_frame = str(_p('camera_frame', 'head_camera_rgb_optical_frame'))
        self.pan_frame = str(_p('head/pan_frame', 'head_pan_link'))
        self.tilt_frame = str(_p('head/tilt_frame', 'head_tilt_link'))
        self.laser_frame = str(_p('laser/frame', 'laser_link'))
        self.rate = float(_p('rate', 30.0))
        self.camera_rate = float(_p('camera/rate', 2.0))
        self.laser_rate = float(_p('laser/rate', 10.0))
        self.laser_count = int(_p('laser/count', 361))
        self.laser_fov = float(_p('laser/fov', 3.84))
        self.laser_range = float(_p('laser/max_range', 25.0))
        self.follow_level = bool(_p('follow_level', True))
        self.follow_doors = bool(_p('follow_doors', True))

        self.lock = threading.Lock()
        self.snapshot = None        # (stamp, x, y, yaw, pan, tilt) of the last published tf
        self.last_step = None

        # odom starts where the robot starts: map -> odom is the start pose (static)
        mx, my, myaw = self.o2m.apply_pose(self.sim.base.x, self.sim.base.y, self.sim.base.yaw)
        self.odom_origin = Transform2D(mx, my, myaw)          # p_map = odom_origin(p_odom)
        self.map_to_odom_inv = self.odom_origin.inverse()

        self.tfb = tf2_ros.TransformBroadcaster()
        self.static_tfb = tf2_ros.StaticTransformBroadcaster()
        self._send_static()

        self.odom_pub = rospy.Publisher(str(_p('odom_topic', 'odom')), Odometry, queue_size=5)
        self.js_pub = rospy.Publisher(str(_p('joint_states_topic', '/joint_states')), JointState, queue_size=5)
        self.rgb_pub = rospy.Publisher(str(_p('camera/rgb_topic', '/head_camera/rgb/image_raw')), Image,
                                       queue_size=2)
        self.depth_pub = rospy.Publisher(str(_p('camera/depth_topic', '/head_camera/depth_registered/image_raw')),
                                         Image, queue_size=2)
        self.info_pub = rospy.Publisher(str(_p('camera/camera_info_topic', '/head_camera/rgb/camera_info')),
                                        CameraInfo, queue_size=2)
        self.depth_info_pub = rospy.Publisher(
            str(_p('camera/depth_camera_info_topic', '/head_camera/depth_registered/camera_info')), CameraInfo,
            queue_size=2)
        self.scan_pub = rospy.Publisher(str(_p('laser/topic', 'base_scan')), LaserScan, queue_size=2) \
            if self.laser_rate > 0 else None
        self.marker_pub = rospy.Publisher('~world_markers', MarkerArray, queue_size=1, latch=True)
        self.level_pub = rospy.Publisher('~level', String, queue_size=1, latch=True)

        rospy.Subscriber(str(_p('cmd_vel_topic', 'cmd_vel')), Twist, self._on_cmd_vel, queue_size=5)
        rospy.Subscriber(str(_p('head/command_topic', '/head_controller/command')), JointTrajectory,
                         self._on_head, queue_size=5)
        rospy.Subscriber('initialpose', PoseWithCovarianceStamped, self._on_initialpose, queue_size=1)
        if self.follow_level:
            rospy.Subscriber(str(_p('level_topic', 'osmag/current_level')), String, self._on_level, queue_size=1)
        if self.follow_doors:
            from osmag_llm.msg import ClosedPassages
            rospy.Subscriber(str(_p('closed_passages_topic', 'osmag/closed_passages')), ClosedPassages,
                             self._on_closed, queue_size=1)
        self.srv = rospy.Service(str(_p('visible_objects_service', 'visible_objects')), VisibleObjects,
                                 self._on_visible)
        self._tf_buffer = None
        from .ros_level_change import LevelChangeServer
        try:
            self.level_change = LevelChangeServer(self)     # the change_level action (ChangeLevel)
        except ValueError as exc:
            raise _Fatal(str(exc))
        self._publish_markers()
        self.level_pub.publish(String(data=self.sim.level))
        n_added = sum(1 for o in self.world.objects if o.source == 'added')
        n_moved = sum(1 for o in self.world.objects if o.source == 'moved')
        rospy.loginfo('osmag_sim: %s (world %s): %d objects (%d not in the map, %d moved), level %s, robot at '
                      '(%.2f, %.2f, yaw %.2f) in %s; camera %dx%d at %.1f Hz; serving %s', self.world.map_path,
                      world_file or '-', len(self.world.objects), n_added, n_moved, self.sim.level,
                      self.sim.base.x, self.sim.base.y, self.sim.base.yaw, self.osmag_frame, self.params.width,
                      self.params.height, self.camera_rate, self.srv.resolved_name)

    # ------------------------------------------------------------------ tf
    def _send_static(self):
        now = rospy.Time.now()
        h = self.params.head
        o = self.odom_origin
        ts = [_tf(self.map_frame, self.odom_frame, (o.x, o.y, 0.0), _quat_yaw(o.yaw), now),
              _tf(self.tilt_frame, self.camera_frame, (h.camera_x, 0.0, h.camera_z),
                  cam.matrix_to_quat(cam.R_LINK_OPTICAL), now),
              _tf(self.base_frame, self.laser_frame, (self.params.laser_x, 0.0, self.params.laser_height),
                  (0.0, 0.0, 0.0, 1.0), now)]
        if bool(_p('publish_map_to_osmag', True)):
            # pose of the osmag frame in map (as osmag_map_server publishes it)
            ts.append(_tf(self.map_frame, self.osmag_frame, (self.o2m.x, self.o2m.y, 0.0), _quat_yaw(self.o2m.yaw),
                          now))
        self.static_tfb.sendTransform(ts)

    def _publish_state(self, stamp):
        from nav_msgs.msg import Odometry
        from sensor_msgs.msg import JointState
        b, hd, h = self.sim.base, self.sim.head, self.params.head
        mx, my, myaw = self.o2m.apply_pose(b.x, b.y, b.yaw)
        ox, oy, oyaw = self.map_to_odom_inv.apply_pose(mx, my, myaw)
        pan, tilt = hd.pan, hd.tilt
        self.tfb.sendTransform([
            _tf(self.odom_frame, self.base_frame, (ox, oy, 0.0), _quat_yaw(oyaw), stamp),
            _tf(self.base_frame, self.pan_frame, (h.pan_x, 0.0, h.pan_z), _quat_yaw(pan), stamp),
            _tf(self.pan_frame, self.tilt_frame, (h.tilt_x, 0.0, h.tilt_z),
                (0.0, math.sin(tilt / 2.0), 0.0, math.cos(tilt / 2.0)), stamp)])
        od = Odometry()
        od.header.stamp = stamp
        od.header.frame_id = self.odom_frame
        od.child_frame_id = self.base_frame
        od.pose.pose.position.x, od.pose.pose.position.y = ox, oy
        q = _quat_yaw(oyaw)
        od.pose.pose.orientation.x, od.pose.pose.orientation.y = q[0], q[1]
        od.pose.pose.orientation.z, od.pose.pose.orientation.w = q[2], q[3]
        od.twist.twist.linear.x = b.v
        od.twist.twist.angular.z = b.w
        self.odom_pub.publish(od)
        js = JointState()
        js.header.stamp = stamp
        st = hd.state()
        js.name = list(st)
        js.position = [st[n][0] for n in js.name]
        js.velocity = [st[n][1] for n in js.name]
        js.effort = []
        self.js_pub.publish(js)
        with self.lock:
            self.snapshot = (stamp, b.x, b.y, b.yaw, pan, tilt)

    # ------------------------------------------------------------------ callbacks
    def _on_cmd_vel(self, msg):
        with self.lock:
            self.sim.base.command(msg.linear.x, msg.angular.z, rospy.get_time())

    def _on_head(self, msg):
        if not msg.points:
            return
        pt = msg.points[-1]
        with self.lock:
            unknown = self.sim.head.command(msg.joint_names, list(pt.positions), pt.time_from_start.to_sec())
        if unknown:
            rospy.logwarn_throttle(10.0, 'osmag_sim: head command for unknown joint(s) %s ignored (head joints: %s)'
                                   % (', '.join(unknown), ', '.join(self.sim.head.joints)))

    def _on_initialpose(self, msg):
        p = msg.pose.pose
        frame = msg.header.frame_id or self.map_frame
        x, y, yaw = p.position.x, p.position.y, _yaw_of(p.orientation)
        if frame == self.map_frame:
            x, y, yaw = self.m2o.apply_pose(x, y, yaw)
        elif frame != self.osmag_frame:
            rospy.logwarn('osmag_sim: initialpose in frame %r ignored (use %s or %s)', frame, self.map_frame,
                          self.osmag_frame)
            return
        with self.lock:
            self.sim.base.teleport(x, y, yaw)
        rospy.loginfo('osmag_sim: robot moved to (%.2f, %.2f, yaw %.2f) in %s', x, y, yaw, self.osmag_frame)

    def _on_level(self, msg):
        self.apply_level(msg.data.strip())

    def apply_level(self, lv):
        if not lv or lv == self.sim.level:
            return
        with self.lock:
            ok = self.sim.set_level(lv)
        if ok:
            rospy.loginfo('osmag_sim: now on level %s', lv)
            self._publish_markers()
            from std_msgs.msg import String
            self.level_pub.publish(String(data=lv))
        else:
            rospy.logwarn('osmag_sim: level %r from the map server is not a level of the world', lv)

    def _on_closed(self, msg):
        with self.lock:
            self.sim.set_closed(list(msg.ids))
        rospy.loginfo('osmag_sim: %d passage(s) closed', len(msg.ids))

    def _frame_to_world(self, frame, stamp):
        """Transform2D-like callables mapping points / rotations of ``frame`` into the world (osmag) frame."""
        if frame in ('', self.osmag_frame):
            return Transform2D()
        if frame == self.map_frame:
            return self.m2o
        if frame == self.odom_frame:
            o = self.odom_origin
            c = Transform2D(*self.m2o.apply_pose(o.x, o.y, o.yaw))
            return c
        raise ValueError('camera_pose frame %r: use %s, %s or %s' % (frame, self.map_frame, self.osmag_frame,
                                                                     self.odom_frame))

    def _on_visible(self, req):
        from osmag_llm.msg import LabelledBox
        from osmag_llm.srv import VisibleObjectsResponse
        resp = VisibleObjectsResponse()
        try:
            t = self._frame_to_world(req.camera_pose.header.frame_id, req.camera_pose.header.stamp)
        except ValueError as exc:
            resp.message = str(exc)
            return resp
        p, q = req.camera_pose.pose.position, req.camera_pose.pose.orientation
        R = t.rotation() @ cam.quat_to_matrix(q.x, q.y, q.z, q.w)
        position = t.apply3((p.x, p.y, p.z))
        info = req.camera_info
        intr = self.sim.intr
        if info.width > 0 and info.height > 0 and info.K[0] > 0 and info.K[4] > 0:
            intr = cam.Intrinsics.from_k(info.width, info.height, info.K)
        with self.lock:
            seen = self.sim.visible(position, R, intr)
        inv = t.inverse()
        for s in seen:
            o = s.obj
            b = LabelledBox()
            b.id, b.label, b.confidence = o.id, o.label, 1.0
            b.box.x_offset, b.box.y_offset, b.box.width, b.box.height = [int(v) for v in s.box]
            px, py = inv.apply(o.x, o.y)
            b.position.x, b.position.y, b.position.z = px, py, o.z
            resp.objects.append(b)
        if not seen:
            resp.message = 'nothing visible (level %s, %d objects on it)' % (self.sim.level, len(self.sim.objects()))
        return resp

    # ------------------------------------------------------------------ markers
    def _publish_markers(self):
        from visualization_msgs.msg import Marker, MarkerArray
        arr = MarkerArray()
        clear = Marker()
        clear.header.frame_id = self.osmag_frame
        clear.action = Marker.DELETEALL
        arr.markers.append(clear)
        now = rospy.Time.now()
        from osmag_llm.monitoring.colors import rgb
        world_label_rgb = rgb('world_label')   # dark: readable on the light grid (docs/monitoring.md)
        for i, o in enumerate(self.sim.objects()):
            for kind in ('box', 'text'):
                m = Marker()
                m.header.frame_id, m.header.stamp = self.osmag_frame, now
                m.ns = 'world_' + kind
                m.id = i
                m.action = Marker.ADD
                m.pose.position.x, m.pose.position.y, m.pose.position.z = o.x, o.y, o.z
                qz = _quat_yaw(o.yaw)
                m.pose.orientation.z, m.pose.orientation.w = qz[2], qz[3]
                m.color.a = 1.0 if o.source != 'map' else 0.6
                if kind == 'box':
                    m.type = Marker.CUBE
                    m.scale.x, m.scale.y, m.scale.z = o.size
                    m.color.r, m.color.g, m.color.b = [c / 255.0 for c in o.color]
                else:
                    m.type = Marker.TEXT_VIEW_FACING
                    m.pose.position.z = o.z + o.size[2] / 2.0 + 0.15
                    m.scale.z = 0.32  # m: >= 12 px at the rviz default view (docs/monitoring.md)
                    m.color.r, m.color.g, m.color.b = world_label_rgb
                    m.text = o.label + {'added': ' (not in the map)', 'moved': ' (moved)'}.get(o.source, '')
                arr.markers.append(m)
        self.marker_pub.publish(arr)

    # ------------------------------------------------------------------ loops
    def _camera_loop(self):
        from sensor_msgs.msg import CameraInfo, Image
        rate = rospy.Rate(self.camera_rate)
        last = None
        while not rospy.is_shutdown():
            try:
                rate.sleep()
            except rospy.ROSInterruptException:
                break
            with self.lock:
                snap = self.snapshot
            if snap is None or snap[0] == last:
                continue
            last = snap[0]
            stamp, x, y, yaw, pan, tilt = snap
            with self.lock:
                pose = self.sim.camera_pose(x, y, yaw, pan, tilt)
                walls, objects = self.sim.walls(), self.sim.objects()
            rgb, depth = self.sim.renderer.render(walls, objects, pose[0], pose[1])
            intr = self.sim.intr
            info = CameraInfo()
            info.header.stamp, info.header.frame_id = stamp, self.camera_frame
            info.width, info.height = intr.width, intr.height
            info.distortion_model = 'plumb_bob'
            info.D = [0.0] * 5
            info.K = intr.K
            info.R = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
            info.P = intr.P
            for pub, arr, enc in ((self.rgb_pub, rgb, 'rgb8'), (self.depth_pub, depth, '32FC1')):
                img = Image()
                img.header.stamp, img.header.frame_id = stamp, self.camera_frame
                img.height, img.width = arr.shape[:2]
                img.encoding = enc
                img.is_bigendian = 0
                img.step = arr.strides[0]
                img.data = np.ascontiguousarray(arr).tobytes()
                pub.publish(img)
            self.info_pub.publish(info)
            self.depth_info_pub.publish(info)

    def _scan(self, stamp):
        from sensor_msgs.msg import LaserScan
        half = self.laser_fov / 2.0
        with self.lock:
            ranges = self.sim.laser(-half, half, self.laser_count, self.laser_range)
        s = LaserScan()
        s.header.stamp, s.header.frame_id = stamp, self.laser_frame
        s.angle_min, s.angle_max = -half, half
        s.angle_increment = self.laser_fov / max(1, self.laser_count - 1)
        s.scan_time = 1.0 / self.laser_rate
        s.range_min, s.range_max = 0.05, self.laser_range
        s.ranges = [float(r) if r < self.laser_range else float('inf') for r in ranges]
        self.scan_pub.publish(s)

    def spin(self):
        if self.camera_rate > 0:
            th = threading.Thread(target=self._camera_loop, name='osmag_sim_camera')
            th.daemon = True
            th.start()
        rate = rospy.Rate(self.rate)
        last_scan = 0.0
        bumps = 0
        while not rospy.is_shutdown():
            now = rospy.Time.now()
            t = now.to_sec()
            with self.lock:
                dt = 0.0 if self.last_step is None else min(0.2, t - self.last_step)
                self.last_step = t
                self.sim.step(dt, t)
                nb = self.sim.base.bumps
            if nb != bumps:
                rospy.logwarn_throttle(2.0, 'osmag_sim: the robot touched a wall (%d refused steps); it only turns '
                                       'until it is commanded away from it' % nb)
                bumps = nb
            self._publish_state(now)
            if self.scan_pub is not None and t - last_scan >= 1.0 / self.laser_rate:
                last_scan = t
                self._scan(now)
            try:
                rate.sleep()
            except rospy.ROSInterruptException:
                break


def main(argv=None):
    rospy.init_node(NODE_NAME)
    try:
        node = SimNode()
    except _Fatal as exc:
        rospy.logfatal('osmag_sim: %s', exc)
        return 1
    node.spin()
    return 0


if __name__ == '__main__':
    sys.exit(main())
