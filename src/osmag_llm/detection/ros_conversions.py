"""sensor_msgs <-> numpy and search results -> osmag_llm/DetectObjectResult."""
import numpy as np

from osmag_llm.detection.boxes import Box
from osmag_llm.detection.depth3d import to_metres
from osmag_llm.detection.interfaces import Capture
from osmag_llm.detection.outcome import CameraError

_bridge = None


def bridge():
    global _bridge
    if _bridge is None:
        from cv_bridge import CvBridge
        _bridge = CvBridge()
    return _bridge


def rgb_of(msg):
    """An H x W x 3 uint8 RGB array of a sensor_msgs/Image (rgb8, bgr8, mono8, rgba8, ...)."""
    from cv_bridge import CvBridgeError
    try:
        return np.ascontiguousarray(bridge().imgmsg_to_cv2(msg, desired_encoding='rgb8'))
    except (CvBridgeError, TypeError, ValueError) as exc:
        raise CameraError('cannot convert the %s image (%dx%d) to rgb8: %s'
                          % (msg.encoding, msg.width, msg.height, exc))


def depth_of(msg):
    """Metres (float32, NaN invalid) of a 32FC1 (metres) or 16UC1 / mono16 (millimetres) image."""
    from cv_bridge import CvBridgeError
    try:
        raw = bridge().imgmsg_to_cv2(msg, desired_encoding='passthrough')
        return to_metres(raw, msg.encoding)
    except (CvBridgeError, TypeError, ValueError) as exc:
        raise CameraError('cannot use the depth image (%s, %dx%d): %s' % (msg.encoding, msg.width, msg.height, exc))


def capture_of(rgb_msg, depth_msg, info_msg):
    rgb = rgb_of(rgb_msg)
    depth = depth_of(depth_msg) if depth_msg is not None else None
    if info_msg.width and info_msg.height and (info_msg.width, info_msg.height) != (rgb.shape[1], rgb.shape[0]):
        raise CameraError('camera_info is for %dx%d images but the RGB image is %dx%d'
                          % (info_msg.width, info_msg.height, rgb.shape[1], rgb.shape[0]))
    if not any(info_msg.K):
        raise CameraError('camera_info has no intrinsics (K is all zero)')
    frame = rgb_msg.header.frame_id or info_msg.header.frame_id
    return Capture(rgb, depth, list(info_msg.K), frame, rgb_msg.header.stamp.to_sec(), D=list(info_msg.D),
                   raw=(rgb_msg, depth_msg, info_msg))


def image_msg(rgb, header=None):
    msg = bridge().cv2_to_imgmsg(np.ascontiguousarray(rgb), encoding='rgb8')
    if header is not None:
        msg.header = header
    return msg


def roi_of(box):
    from sensor_msgs.msg import RegionOfInterest
    if box is None:
        return RegionOfInterest()
    return RegionOfInterest(x_offset=max(0, int(box.x)), y_offset=max(0, int(box.y)), width=max(0, int(box.width)),
                            height=max(0, int(box.height)), do_rectify=False)


def box_of(roi):
    return Box(int(roi.x_offset), int(roi.y_offset), int(roi.width), int(roi.height))


def result_msg(result):
    """osmag_llm/DetectObjectResult of a :class:`osmag_llm.detection.result.DetectionResult`."""
    import rospy
    from osmag_llm.msg import DetectObjectResult
    msg = DetectObjectResult()
    msg.found = bool(result.found)
    msg.confidence = float(result.confidence)
    msg.box = roi_of(result.box)
    if result.crop is not None and result.crop.size:
        msg.crop = image_msg(result.crop)
        msg.crop.header.frame_id = result.camera_frame
        msg.crop.header.stamp = rospy.Time.from_sec(result.stamp)
    if result.position is not None:
        msg.position.header.frame_id = result.position_frame
        msg.position.header.stamp = rospy.Time.from_sec(result.stamp)
        msg.position.point.x, msg.position.point.y, msg.position.point.z = [float(c) for c in result.position]
    msg.verifier_answer = result.verifier_answer
    msg.views_checked = int(result.views_checked)
    msg.outcome = int(result.outcome)
    msg.message = result.message
    return msg
