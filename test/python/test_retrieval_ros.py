"""ROS side of retrieval: result -> RetrieveNodesResponse / MarkerArray conversion (needs the generated messages)."""
import pytest

from osmag_llm.retrieval.result import NO_MATCH, ResponseNode, RetrievalResult

pytestmark = pytest.mark.ros


def _res():
    return RetrievalResult(query="sofa", backend="offline", reasoning="why", tokens_in=5, tokens_out=2,
                           latency_s=0.01, outcome=NO_MATCH, message="m", fallback_used=True,
                           nodes=[ResponseNode("r1", "lounge", "1", "o1", "object", "sofa", 1.0, 2.0, 0.4, 1),
                                  ResponseNode("r2", "server room", "2", "r2", "room", "server room", 3.0, 4.0, 0.0,
                                               2)])


def test_to_response_and_constants():
    pytest.importorskip("rospy")
    srv = pytest.importorskip("osmag_llm.srv", reason="generated messages not on the path (catkin devel space)")
    msg = pytest.importorskip("osmag_llm.msg")
    import rospy
    from osmag_llm.retrieval import result as R
    from osmag_llm.retrieval.ros_node import to_response
    assert (srv.RetrieveNodesResponse.SUCCESS, srv.RetrieveNodesResponse.NO_MATCH,
            srv.RetrieveNodesResponse.BACKEND_ERROR, srv.RetrieveNodesResponse.BAD_QUERY,
            srv.RetrieveNodesResponse.MAP_ERROR) == (R.SUCCESS, R.NO_MATCH, R.BACKEND_ERROR, R.BAD_QUERY,
                                                     R.MAP_ERROR)
    assert (msg.ResponseNode.OBJECT, msg.ResponseNode.VIEWPOINT, msg.ResponseNode.ROOM) == \
        (R.KIND_OBJECT, R.KIND_VIEWPOINT, R.KIND_ROOM)
    out = to_response(_res(), "osmag", rospy.Time(5))
    assert [n.node_id for n in out.nodes] == ["o1", "r2"] and out.nodes[1].kind == "room"
    assert out.nodes[0].position.header.frame_id == "osmag" and out.nodes[0].position.point.z == 0.4
    assert (out.outcome, out.message, out.backend, out.fallback_used, out.tokens_in, out.tokens_out) == \
        (NO_MATCH, "m", "offline", True, 5, 2)


def test_markers():
    pytest.importorskip("rospy")
    pytest.importorskip("visualization_msgs.msg")
    import rospy
    from visualization_msgs.msg import Marker
    from osmag_llm.retrieval.ros_node import markers
    arr = markers(_res(), "osmag", 0.4, rospy.Time(5))
    assert arr.markers[0].action == Marker.DELETEALL
    spheres = [m for m in arr.markers if m.type == Marker.SPHERE]
    texts = [m for m in arr.markers if m.type == Marker.TEXT_VIEW_FACING]
    assert len(spheres) == 2 and len(texts) == 2 and spheres[0].scale.x > spheres[1].scale.x
    assert texts[0].text == "#1 sofa" and spheres[0].header.frame_id == "osmag"
