#!/usr/bin/env python3
"""Fake head camera for the detection rostests: renders /fake_world as seen from
head_camera_rgb_optical_frame (tf, latest) and publishes rgb8 + depth (~depth_encoding: 32FC1
metres or 16UC1 millimetres) + camera_info at ~rate Hz, stamped with the pose's stamp.
~silent (read every cycle): publish nothing."""
import numpy as np
import rospy
import tf2_ros
from sensor_msgs.msg import CameraInfo, Image

import detection_fake_world as world


def image(array, encoding, stamp, frame):
    msg = Image()
    msg.header.stamp, msg.header.frame_id = stamp, frame
    msg.height, msg.width = array.shape[:2]
    msg.encoding = encoding
    msg.is_bigendian = 0
    msg.step = array.strides[0]
    msg.data = array.tobytes()
    return msg


def main():
    rospy.init_node('fake_camera')
    frame = 'head_camera_rgb_optical_frame'
    encoding = rospy.get_param('~depth_encoding', '32FC1')
    objects = world.objects_in_map(rospy.get_param('/fake_world', {}))
    buf = tf2_ros.Buffer()
    tf2_ros.TransformListener(buf)
    pub_rgb = rospy.Publisher('/head_camera/rgb/image_raw', Image, queue_size=2)
    pub_depth = rospy.Publisher('/head_camera/depth_registered/image_raw', Image, queue_size=2)
    pub_info = rospy.Publisher('/head_camera/rgb/camera_info', CameraInfo, queue_size=2)
    rate = rospy.Rate(float(rospy.get_param('~rate', 15.0)))
    last = None
    while not rospy.is_shutdown():
        try:
            rate.sleep()
        except rospy.ROSInterruptException:
            break
        if rospy.get_param('~silent', False):
            continue
        try:
            tf = buf.lookup_transform('map', frame, rospy.Time(0))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException):
            continue
        stamp = tf.header.stamp
        if last is not None and stamp <= last:
            continue
        last = stamp
        q, p = tf.transform.rotation, tf.transform.translation
        R = world.quat_to_matrix(q.x, q.y, q.z, q.w)
        rgb, depth, _ = world.render(objects, R, np.array([p.x, p.y, p.z]))
        if encoding == '16UC1':
            d = np.round(depth * 1000.0).astype(np.uint16)
            d[::7, ::5] = 0          # holes, as real sensors have
        else:
            d = depth.astype(np.float32)
            d[::7, ::5] = np.nan
        info = CameraInfo()
        info.header.stamp, info.header.frame_id = stamp, frame
        info.width, info.height = world.WIDTH, world.HEIGHT
        info.distortion_model = 'plumb_bob'
        info.D = [0.0] * 5
        info.K = world.K
        info.R = [1.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0]
        info.P = [world.FX, 0, world.CX, 0, 0, world.FY, world.CY, 0, 0, 0, 1, 0]
        pub_rgb.publish(image(rgb, 'rgb8', stamp, frame))
        pub_depth.publish(image(d, encoding, stamp, frame))
        pub_info.publish(info)


if __name__ == '__main__':
    main()
