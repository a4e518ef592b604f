#!/usr/bin/env python3
"""VisibleObjects test service (osmag_llm/VisibleObjects) for the detection rostests: the
/fake_world objects a camera at the request's pose sees.  ~fail (read per call): raise."""
import numpy as np
import rospy
from osmag_llm.msg import LabelledBox
from osmag_llm.srv import VisibleObjects, VisibleObjectsResponse
from sensor_msgs.msg import RegionOfInterest

import detection_fake_world as world


def main():
    rospy.init_node('visible_objects')
    objects = world.objects_in_map(rospy.get_param('/fake_world', {}))
    calls = [0]

    def handle(req):
        calls[0] += 1
        rospy.set_param('~calls', calls[0])
        if rospy.get_param('~fail', False):
            raise RuntimeError('fake simulator failure (~fail is set)')
        if req.camera_pose.header.frame_id != 'map':
            raise RuntimeError('expected the camera pose in map, got %r' % req.camera_pose.header.frame_id)
        q, p = req.camera_pose.pose.orientation, req.camera_pose.pose.position
        R = world.quat_to_matrix(q.x, q.y, q.z, q.w)
        info = req.camera_info
        seen = world.visible(objects, R, np.array([p.x, p.y, p.z]), list(info.K), info.width, info.height)
        out = VisibleObjectsResponse()
        for o, (x1, y1, x2, y2), _, _ in seen:
            b = LabelledBox(id=o['id'], label=o['label'], confidence=1.0)
            b.box = RegionOfInterest(x_offset=int(x1), y_offset=int(y1), width=int(round(x2 - x1)),
                                     height=int(round(y2 - y1)))
            b.position.x, b.position.y, b.position.z = o['position']
            out.objects.append(b)
        return out

    rospy.Service('visible_objects', VisibleObjects, handle)
    rospy.spin()


if __name__ == '__main__':
    main()
