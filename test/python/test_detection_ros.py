"""ROS side of the detection (osmag_llm.detection.ros_*) without a master: message conversions,
result messages, the action's outcome constants, image_geometry deprojection."""
import math

import numpy as np
import pytest

pytestmark = pytest.mark.ros

rospy = pytest.importorskip('rospy')
pytest.importorskip('cv_bridge')
msgs = pytest.importorskip('osmag_llm.msg')

from osmag_llm.detection import outcome as oc  # noqa: E402
from osmag_llm.detection.boxes import Box  # noqa: E402
from osmag_llm.detection.result import DetectionResult  # noqa: E402


def image_msg(array, encoding):
    from cv_bridge import CvBridge
    return CvBridge().cv2_to_imgmsg(np.ascontiguousarray(array), encoding=encoding)


def camera_info(w=8, h=6, D=None):
    from sensor_msgs.msg import CameraInfo
    info = CameraInfo(width=w, height=h)
    info.K = [10.0, 0, w / 2.0, 0, 10.0, h / 2.0, 0, 0, 1]
    info.P = [10.0, 0, w / 2.0, 0, 0, 10.0, h / 2.0, 0, 0, 0, 1, 0]
    info.R = [1.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0]
    info.D = D or [0.0] * 5
    info.distortion_model = 'plumb_bob'
    return info


def test_outcome_constants_equal_the_action_result():
    from osmag_llm.msg import DetectObjectResult
    for code, name in oc.NAMES.items():
        assert getattr(DetectObjectResult, name) == code


def test_rgb_of_converts_common_encodings():
    from osmag_llm.detection.ros_conversions import rgb_of
    rgb = np.zeros((6, 8, 3), np.uint8)
    rgb[:, :, 0] = 200
    assert rgb_of(image_msg(rgb, 'rgb8'))[0, 0].tolist() == [200, 0, 0]
    assert rgb_of(image_msg(rgb[:, :, ::-1], 'bgr8'))[0, 0].tolist() == [200, 0, 0]
    assert rgb_of(image_msg(np.full((6, 8), 7, np.uint8), 'mono8'))[0, 0].tolist() == [7, 7, 7]


def test_depth_of_both_encodings_and_bad_ones():
    from osmag_llm.detection.ros_conversions import depth_of
    mm = np.full((6, 8), 1234, np.uint16)
    mm[0, 0] = 0
    d = depth_of(image_msg(mm, '16UC1'))
    assert d.dtype == np.float32 and d[1, 1] == pytest.approx(1.234) and math.isnan(d[0, 0])
    m = np.full((6, 8), 2.5, np.float32)
    m[0, 0] = np.nan
    d = depth_of(image_msg(m, '32FC1'))
    assert d[1, 1] == pytest.approx(2.5) and math.isnan(d[0, 0])
    with pytest.raises(oc.CameraError, match='8UC3'):
        depth_of(image_msg(np.zeros((6, 8, 3), np.uint8), '8UC3'))


def test_capture_of_checks_camera_info():
    from osmag_llm.detection.ros_conversions import capture_of
    rgb = image_msg(np.zeros((6, 8, 3), np.uint8), 'rgb8')
    rgb.header.frame_id = 'cam'
    rgb.header.stamp = rospy.Time(12, 500000000)
    depth = image_msg(np.ones((6, 8), np.float32), '32FC1')
    cap = capture_of(rgb, depth, camera_info())
    assert (cap.width, cap.height, cap.frame_id, cap.stamp) == (8, 6, 'cam', 12.5)
    assert cap.K[0] == 10.0 and cap.raw[0] is rgb
    with pytest.raises(oc.CameraError, match='camera_info is for 16x6'):
        capture_of(rgb, depth, camera_info(w=16))
    info = camera_info()
    info.K = [0.0] * 9
    with pytest.raises(oc.CameraError, match='no intrinsics'):
        capture_of(rgb, depth, info)


def test_result_msg():
    from osmag_llm.detection.ros_conversions import result_msg
    r = DetectionResult(oc.SUCCESS, 'found cup', True, 'cup', 0.8, Box(1, 2, 3, 4), np.zeros((4, 5, 3), np.uint8),
                        (1.0, 2.0, 0.5), 'map', (0.1, 0.0, 1.0), 'cam', 3.25, 'yes', 3, 3, 3, 1.4)
    m = result_msg(r)
    assert m.found and m.outcome == 0 and m.message == 'found cup' and m.verifier_answer == 'yes'
    assert (m.box.x_offset, m.box.y_offset, m.box.width, m.box.height) == (1, 2, 3, 4)
    assert (m.crop.width, m.crop.height, m.crop.encoding, m.crop.header.frame_id) == (5, 4, 'rgb8', 'cam')
    assert m.position.header.frame_id == 'map' and m.position.point.y == 2.0
    assert m.position.header.stamp.to_sec() == pytest.approx(3.25) and m.views_checked == 3
    n = result_msg(DetectionResult(oc.NOT_FOUND, 'cup not found', views_checked=5))
    assert not n.found and n.outcome == 1 and n.position.header.frame_id == '' and n.crop.width == 0


def test_deproject_undistorts_with_image_geometry():
    pytest.importorskip('image_geometry')
    from osmag_llm.detection.interfaces import Capture
    from osmag_llm.detection.ros_camera import SyncedCamera
    cam = object.__new__(SyncedCamera)          # no subscribers: only the math
    plain = Capture(np.zeros((6, 8, 3), np.uint8), None, camera_info().K, 'cam', 0.0, D=[0.0] * 5,
                    raw=(None, None, camera_info()))
    assert cam.deproject(6.0, 3.0, 2.0, plain) == pytest.approx((0.4, 0.0, 2.0))
    info = camera_info(D=[-0.3, 0.1, 0.0, 0.0, 0.0])
    dist = Capture(np.zeros((6, 8, 3), np.uint8), None, info.K, 'cam', 0.0, D=list(info.D), raw=(None, None, info))
    x, y, z = cam.deproject(7.0, 3.0, 2.0, dist)
    assert z == pytest.approx(2.0) and y == pytest.approx(0.0, abs=1e-6)
    assert x != pytest.approx(0.6, abs=1e-4)      # barrel distortion moved the pixel
    assert abs(x - 0.6) < 0.2


def test_failing_parts_report_their_error():
    from osmag_llm.detection.ros_head import FailingHead
    from osmag_llm.detection.ros_node import FailingDetector, FailingVerifier
    with pytest.raises(oc.HeadError, match='control_msgs'):
        FailingHead('needs control_msgs').move_to(None, 1.0, lambda: False)
    with pytest.raises(oc.DetectorError, match='torch'):
        FailingDetector('needs torch').load()
    with pytest.raises(oc.VerifierError, match='prompt'):
        FailingVerifier('no prompt file').load()
