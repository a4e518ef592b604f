#!/usr/bin/env python3
"""Smoke-test helper node: republishes osmag_llm/ResponseNode from ~in to ~out (rank + 1)
and answers ~retrieve (osmag_llm/RetrieveNodes) with one node labelled with the query."""
import rospy

from osmag_llm.msg import ResponseNode
from osmag_llm.srv import RetrieveNodes, RetrieveNodesResponse


def main():
    rospy.init_node('smoke_echo')
    pub = rospy.Publisher('~out', ResponseNode, queue_size=10)

    def on_node(msg):
        msg.rank += 1
        pub.publish(msg)

    def on_retrieve(req):
        node = ResponseNode(node_id='echo', label=req.query, rank=1)
        node.position.header.frame_id = 'osmag'
        return RetrieveNodesResponse(nodes=[node], message='echo: ' + req.query)

    rospy.Subscriber('~in', ResponseNode, on_node)
    rospy.Service('~retrieve', RetrieveNodes, on_retrieve)
    rospy.spin()


if __name__ == '__main__':
    main()
