"""tf2: points to the map frame at the frame's stamp, poses of the camera, points into the
robot's base frame (look hints)."""
import rospy

from osmag_llm.detection.interfaces import Transformer
from osmag_llm.detection.outcome import TfError


def _tf2():
    import tf2_ros
    return tf2_ros


def lookup(buffer, target, source, stamp, timeout_s):
    """The transform ``source -> target`` at ``stamp`` (float s; 0 = latest), or TfError."""
    tf2_ros = _tf2()
    t = rospy.Time.from_sec(stamp) if stamp else rospy.Time(0)
    try:
        return buffer.lookup_transform(target, source, t, rospy.Duration(timeout_s))
    except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException,
            tf2_ros.TransformException) as exc:
        raise TfError('no transform %s -> %s at %.3f: %s' % (source, target, stamp, str(exc).strip()))


def transform_point(tf, xyz):
    from geometry_msgs.msg import PointStamped
    from tf2_geometry_msgs import do_transform_point
    p = PointStamped()
    p.point.x, p.point.y, p.point.z = [float(c) for c in xyz]
    out = do_transform_point(p, tf)
    return (out.point.x, out.point.y, out.point.z)


def pose_of(tf):
    """geometry_msgs/PoseStamped of the source frame's origin in the target frame."""
    from geometry_msgs.msg import PoseStamped
    ps = PoseStamped()
    ps.header = tf.header
    t, r = tf.transform.translation, tf.transform.rotation
    ps.pose.position.x, ps.pose.position.y, ps.pose.position.z = t.x, t.y, t.z
    ps.pose.orientation = r
    return ps


class Tf2Transformer(Transformer):

    def __init__(self, buffer, target_frame='map', timeout_s=0.5):
        self.buffer = buffer
        self.target_frame = target_frame
        self.timeout_s = timeout_s

    def to_target(self, xyz, frame_id, stamp, timeout_s=None):
        tf = lookup(self.buffer, self.target_frame, frame_id, stamp, self.timeout_s if timeout_s is None else timeout_s)
        return transform_point(tf, xyz)
