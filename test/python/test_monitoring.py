"""Monitoring core (ROS-free): colour scheme, text escaping / wrapping, the search panel on the demo map, the
robot footprint, and reading rviz configs."""
import json
import os

import pytest

from conftest import DEMO_MAP, REPO
from osmag_llm.map import load_map
from osmag_llm.monitoring import colors, footprint
from osmag_llm.monitoring.panel import MapInfo, PanelConfig, PanelError, SearchPanel, visit_statuses
from osmag_llm.monitoring.rviz_config import RvizConfigError, load_rviz_config
from osmag_llm.monitoring.text import escape, shorten, shorten_list, wrap

SIM_RVIZ = os.path.join(REPO, "rviz", "osmag.rviz")


# ---------------------------------------------------------------- colours
def test_scheme_colours_are_distinct_and_green_means_found_only():
    assert colors.clashes() == {}
    greens = [n for n, c in colors.SCHEME.items() if c[1] > 0.6 and c[0] < 0.4 and c[2] < 0.4]
    assert greens == ["found"]
    assert colors.rviz_color("plan") == "0; 191; 255"
    with pytest.raises(KeyError, match="no colour 'plum'"):
        colors.rgb("plum")


def test_every_executive_status_has_a_colour():
    from osmag_llm.executive import types as t
    statuses = [getattr(t, k) for k in dir(t) if k.isupper() and isinstance(getattr(t, k), str)
                and k in ("FOUND", "SEARCHED", "APPROACH_FAILED", "NAV_FAILED", "DETECT_FAILED", "SKIPPED_LEVEL",
                          "SKIPPED_REVISIT", "PENDING", "INTERRUPTED", "SKIPPED_BUDGET", "SKIPPED_MOVED")]
    assert len(statuses) == 11
    for s in statuses:
        assert s in colors.STATUS, s
    assert colors.status_rgb(t.FOUND) == colors.rgb("found")
    assert colors.status_rgb(t.SEARCHED) != colors.rgb("laser")


# ---------------------------------------------------------------- text
def test_escape_removes_control_characters_and_collapses_space():
    assert escape("a\tb\n\nc\x00d\u200be") == "a b c?de"
    assert escape("  kitchen   counter ") == "kitchen counter"


def test_shorten_and_wrap_limit_length_and_lines():
    s = shorten("x" * 100, 20)
    assert len(s) == 20 and s.endswith("...")
    assert shorten("short", 20) == "short"
    lines = wrap("word " * 100, 30, 3)
    assert len(lines) == 3 and all(len(ln) <= 30 for ln in lines) and lines[-1].endswith("...")
    assert wrap("", 30, 3) == [""]
    assert wrap("one two", 30, 3) == ["one two"]


def test_viewpoint_lists_are_shortened():
    assert shorten_list("sofa, tv, lamp, plant, rug", 3) == "sofa, tv, lamp +2"
    assert shorten_list("a-very-long-item-name-here", 1, item_chars=10) == "a-very-..."


# ---------------------------------------------------------------- panel
@pytest.fixture(scope="module")
def info():
    return MapInfo.from_map(load_map(DEMO_MAP))


def _answer(info, n=4):
    nodes = sorted(info.nodes.values(), key=lambda s: s.sid)[:n]
    return {"query": "find the kettle", "reasoning": "Kettles are in kitchens.\nThe pantry\tstores them " + "x" * 900,
            "backend": "offline", "outcome_name": "SUCCESS",
            "nodes": [{"rank": i + 1, "room_id": s.room, "room_name": info.room_names.get(s.room, s.room),
                       "node_id": s.sid, "kind": s.kind, "label": s.label, "x": s.x, "y": s.y, "z": 0.5,
                       "level": s.level} for i, s in enumerate(nodes)]}


def _by_ns(items):
    out = {}
    for it in items:
        out.setdefault(it.ns, []).append(it)
    return out


def test_panel_waits_then_shows_query_answer_reasoning_and_step(info):
    p = SearchPanel(info)
    first = p.items()
    assert [i.ns for i in first] == ["query"] and "waiting" in first[0].text
    p.on_goal("find the kettle", "kettle")
    p.on_answer(json.loads(json.dumps(_answer(info))))
    a = _answer(info)["nodes"]
    p.on_feedback({"state": "NAVIGATING", "rank": 2, "nodes_total": 4, "node_id": a[1]["node_id"],
                   "node_kind": a[1]["kind"], "node_label": a[1]["label"], "room_id": a[1]["room_id"],
                   "room_name": a[1]["room_name"], "nodes_visited": 1, "elapsed_s": 12.4, "round": 1,
                   "level": "1", "message": "driving"})
    ns = _by_ns(p.items())
    assert set(ns) >= {"query", "step", "answer", "reasoning", "answer_labels"}
    assert 'query: "find the kettle"' in ns["query"][0].text and "kettle" in ns["query"][0].text
    assert ns["step"][0].text.startswith("step: NAVIGATING #2/4 " + a[1]["node_id"])
    assert ns["step"][1].text == "driving"
    assert ns["answer"][0].text.startswith("1. " + a[0]["room_name"])
    assert "#1 " + a[0]["node_id"] in ns["answer"][0].text
    # reasoning: escaped, truncated, wrapped
    r = ns["reasoning"]
    assert 1 <= len(r) <= 3 and r[0].text.startswith("reasoning (offline): Kettles are in kitchens. The pantry")
    assert r[-1].text.endswith("...") and all("\n" not in i.text and "\t" not in i.text for i in r)
    assert all(len(i.text) <= p.cfg.width_chars for i in p.items() if i.ns in ("query", "step", "answer",
                                                                                "reasoning"))
    # the current node's label is marked; labels sit near their nodes
    cur = [i for i in ns["answer_labels"] if i.text.startswith(">> ")]
    assert len(cur) == 1 and a[1]["node_id"] in cur[0].text and cur[0].color == "label_current"
    assert abs(cur[0].x - a[1]["x"]) < 1e-9 and 0 < cur[0].y - a[1]["y"] < 1.5
    # panel lines stack top to bottom above the map
    lines = [i for i in p.items() if i.ns in ("query", "step", "answer", "reasoning")]
    ys = [i.y for i in lines]
    assert ys == sorted(ys, reverse=True) and min(ys) > info.bbox[3]


def test_panel_result_colours_the_found_node(info):
    p = SearchPanel(info)
    p.on_goal("find the kettle")
    ans = _answer(info)
    p.on_answer(ans)
    n0, n1 = ans["nodes"][0], ans["nodes"][1]
    p.on_result({"outcome": 0, "outcome_name": "SUCCESS", "found": True, "object": "kettle",
                 "node": {"rank": 2, "node_id": n1["node_id"], "room_name": n1["room_name"]},
                 "nodes_visited": 2, "nodes_total": 4, "path_length_m": 9.5, "elapsed_s": 31.0,
                 "message": "found", "visits": ["#1 %s object (%s) %s: not_found" % (n0["node_id"], n0["room_name"],
                                                                                     n0["label"]),
                                                "#2 %s object (%s) %s: found - conf 0.9" % (
                                                    n1["node_id"], n1["room_name"], n1["label"])]})
    ns = _by_ns(p.items())
    assert ns["step"][0].text.startswith("done: SUCCESS - kettle at #2 %s" % n1["node_id"])
    assert ns["step"][0].color == "found"
    labels = dict((i.text.split(" ")[1], i) for i in ns["answer_labels"])
    assert labels[n1["node_id"]].color == "label_found" and labels[n1["node_id"]].text.endswith("(found)")
    assert labels[n0["node_id"]].text.endswith("(not found)")


def test_visit_lines_parse():
    assert visit_statuses(["#3 o12 object (Kitchen) kettle: a: b: navigation_failed - no path",
                           "r2 #1 v7 viewpoint (Lab) desk, pc: found - seen: conf 0.9", "junk"]) == {
        "o12": "navigation_failed", "v7": "found"}


def test_node_labels_by_mode(info):
    room = next(iter(set(n.room for n in info.nodes.values() if n.room)))
    in_room = [n for n in info.nodes.values() if n.room == room]
    fb = {"state": "DETECTING", "rank": 1, "room_id": room, "node_id": in_room[0].sid, "level": "1"}
    counts = {}
    for mode in ("current_room", "all", "none"):
        p = SearchPanel(info, PanelConfig(labels=mode))
        p.on_goal("q")
        p.on_feedback(fb)
        counts[mode] = [i for i in p.items() if i.ns == "node_labels"]
    assert len(counts["current_room"]) == len(in_room)
    on_level = len([n for n in info.nodes.values() if "1" in n.level.split(";")])
    assert on_level - 5 <= len(counts["all"]) <= on_level     # a few without a free spot are left out
    assert len(counts["all"]) > len(counts["current_room"]) and counts["none"] == []
    assert all(len(i.text) <= 8 + 28 for i in counts["all"])


def test_panel_rejects_bad_config_and_answers(info):
    with pytest.raises(PanelError, match="~labels 'some'"):
        PanelConfig(labels="some")
    with pytest.raises(PanelError, match="~text_size"):
        PanelConfig(text_size=0)
    with pytest.raises(PanelError, match='"nodes" list'):
        SearchPanel(info).on_answer({"nodes": "o1"})


def test_empty_answer_says_why(info):
    p = SearchPanel(info)
    p.on_goal("find the unicorn")
    p.on_answer({"nodes": [], "outcome_name": "NO_MATCH", "message": "nothing like it"})
    ans = [i for i in p.items() if i.ns == "answer"]
    assert len(ans) == 1 and "NO_MATCH" in ans[0].text and "nothing like it" in ans[0].text


# ---------------------------------------------------------------- footprint
def test_footprint_geometry():
    d = footprint.disc(0.25)
    assert d[0] == d[-1] and len(d) == 33
    assert all(abs((x * x + y * y) ** 0.5 - 0.25) < 1e-9 for x, y in d)
    tip = footprint.heading_wedge(0.25)[0]
    assert tip[0] > 0.2 and tip[1] == 0.0
    with pytest.raises(ValueError, match="radius"):
        footprint.disc(0.0)


# ---------------------------------------------------------------- rviz configs and text height
def test_sim_config_displays_and_tools():
    cfg = load_rviz_config(SIM_RVIZ)
    topics = dict((d.topic, d.msg_type) for d in cfg.topic_displays())
    assert topics["/retrieval_server/answer_markers"] == "visualization_msgs/MarkerArray"
    assert "/retrieval_server/markers" not in topics
    assert topics["/search_monitor/text_markers"] == "visualization_msgs/MarkerArray"
    assert topics["/search_monitor/robot_markers"] == "visualization_msgs/MarkerArray"
    assert [t["topic"] for t in cfg.tools()] == ["/initialpose", "/move_base_simple/goal"]
    plan = [d for d in cfg.displays if d.cls == "rviz/Path"][0]
    assert plan.raw["Color"] == colors.rviz_color("plan")
    laser = [d for d in cfg.displays if d.cls == "rviz/LaserScan"][0]
    assert laser.raw["Color"] == colors.rviz_color("laser")


def test_rviz_config_errors(tmp_path):
    p = tmp_path / "x.rviz"
    p.write_text("Visualization Manager:\n  Displays:\n    - Class: rviz/Path\n      Name: plan\n")
    with pytest.raises(RvizConfigError, match='display .plan. \\(rviz/Path\\) has no "Topic"'):
        load_rviz_config(str(p))
    p.write_text("[1, 2")
    with pytest.raises(RvizConfigError, match="not YAML"):
        load_rviz_config(str(p))
    with pytest.raises(RvizConfigError, match="cannot read"):
        load_rviz_config(str(tmp_path / "none.rviz"))


def test_panel_text_is_at_least_12_px_at_the_default_view(info):
    scale = load_rviz_config(SIM_RVIZ).pixels_per_metre()
    p = SearchPanel(info, PanelConfig(labels="all"))
    p.on_goal("find the kettle")
    ans = _answer(info, 9)
    p.on_answer(ans)
    n = ans["nodes"][0]
    p.on_feedback({"state": "DETECTING", "rank": 1, "node_id": n["node_id"], "room_id": n["room_id"],
                   "level": "1"})
    items = p.items()
    assert {i.ns for i in items} >= {"query", "step", "answer", "reasoning", "answer_labels", "node_labels"}
    small = ["%s %r %.1f px" % (i.ns, i.text, i.size * scale) for i in items if i.size * scale < 12.0]
    assert small == []


@pytest.mark.ros
def test_retrieval_answer_labels_are_at_least_12_px():
    from osmag_llm.retrieval.result import ResponseNode, RetrievalResult
    from osmag_llm.retrieval.ros_node import markers
    import rospy
    scale = load_rviz_config(SIM_RVIZ).pixels_per_metre()
    res = RetrievalResult(query="q", nodes=[ResponseNode("r1", "Kitchen", "1", "o1", "object", "kettle", 1.0, 2.0,
                                                         rank=1)])
    arr = markers(res, "osmag", stamp=rospy.Time(0))
    texts = [m for m in arr.markers if m.type == m.TEXT_VIEW_FACING]
    assert texts and all(m.scale.z * scale >= 12.0 for m in texts)
    assert tuple(round(c, 3) for c in (texts[0].color.r,)) == (1.0,)


# what the Fetch stack publishes (fetch_nav.launch + retrieval / detection / search_executive / monitor launches and
# the Fetch's own drivers); CI cannot start it, so the Fetch config is checked against this table
FETCH_TOPICS = {
    "/osmag/map": "nav_msgs/OccupancyGrid",                        # osmag_map_server
    "/osmag/markers": "visualization_msgs/MarkerArray",            # osmag_map_server
    "/retrieval_server/answer_markers": "visualization_msgs/MarkerArray",
    "/search_executive/markers": "visualization_msgs/MarkerArray",
    "/search_monitor/text_markers": "visualization_msgs/MarkerArray",
    "/move_base/OsmagGlobalPlanner/plan": "nav_msgs/Path",         # src/plugins/osmag_global_planner.cpp
    "/osmag_navigator/plan": "nav_msgs/Path",
    "/base_scan": "sensor_msgs/LaserScan",                         # the Fetch's laser
    "/head_camera/rgb/image_raw": "sensor_msgs/Image",             # the Fetch's head camera
    "/detection_server/debug_image": "sensor_msgs/Image",
}


def test_fetch_config_topics_and_robot_model():
    sim = load_rviz_config(SIM_RVIZ)
    cfg = load_rviz_config(os.path.join(REPO, "rviz", "fetch.rviz"))
    shown = cfg.topic_displays(enabled_only=False)
    assert shown
    for d in shown:
        assert FETCH_TOPICS.get(d.topic) == d.msg_type, (d.name, d.topic)
    robot = [d for d in cfg.displays if d.cls == "rviz/RobotModel"]
    assert len(robot) == 1 and robot[0].enabled and robot[0].raw["Robot Description"] == "robot_description"
    assert not any("osmag_sim" in d.topic or "robot_markers" in d.topic for d in cfg.displays)
    assert cfg.pixels_per_metre() == sim.pixels_per_metre()
    for d in cfg.displays:   # the same label namespaces hidden as in the sim config
        s = sim.display_for(d.topic) if d.topic else None
        if s is not None:
            assert d.namespaces == s.namespaces, d.name


def test_labels_do_not_overlap_and_answer_labels_are_kept(info):
    from osmag_llm.monitoring.panel import TextItem, label_box, place_labels
    same = [TextItem("node_labels", i, 5.0, 5.0, 2.0, 0.32, "label", "o%d kettle" % i) for i in range(12)]
    answer = TextItem("answer_labels", 0, 5.0, 5.0, 2.5, 0.32, "label", "#1 o99 kettle")
    out = place_labels([answer] + same, keep=lambda t: t.ns == "answer_labels")
    assert out[0] is answer and answer.y == 5.0
    assert 1 < len(out) <= 7           # one spot per offset, the rest left out
    boxes = [label_box(t) for t in out]
    for i, a in enumerate(boxes):
        for b in boxes[i + 1:]:
            assert min(a[3], b[3]) <= max(a[1], b[1]) + 1e-9   # no vertical overlap at the same x
    # kept labels are never dropped, even when every spot is taken
    many = [TextItem("answer_labels", i, 0.0, 0.0, 2.5, 0.32, "label", "#%d o1" % i) for i in range(10)]
    assert len(place_labels(many, keep=lambda t: True)) == 10
    # the panel's labels on the demo map: all mode labels a level without overlaps, none over the panel
    p = SearchPanel(info, PanelConfig(labels="all"))
    p.on_goal("q")
    labels = [label_box(t) for t in p.items() if t.ns == "node_labels"]
    assert labels
    panel = p.panel_box()
    assert all(not (min(a[2], panel[2]) > max(a[0], panel[0]) and min(a[3], panel[3]) > max(a[1], panel[1]))
               for a in labels)
    assert all(sum(1 for b in labels if min(a[2], b[2]) > max(a[0], b[0]) and min(a[3], b[3]) > max(a[1], b[1]))
               == 1 for a in labels)


@pytest.mark.ros
def test_node_conversions():
    import rospy
    from osmag_llm.msg import FindObjectFeedback, FindObjectResult
    from osmag_llm.monitoring.panel import TextItem
    from osmag_llm.monitoring.ros_node import _msg_dict, outcome_names, robot_markers, text_marker
    fb = FindObjectFeedback(state="DETECTING", rank=2, node_id="o1", room_id="r2", nodes_total=5, level="1")
    d = _msg_dict(fb)
    assert d["state"] == "DETECTING" and d["rank"] == 2 and d["room_id"] == "r2"
    res = FindObjectResult(found=True, visits=["#1 o1 object (K) cup: found"])
    res.node.node_id = "o1"
    d = _msg_dict(res)
    assert d["node"]["node_id"] == "o1" and d["visits"] == ["#1 o1 object (K) cup: found"]
    names = outcome_names()
    assert names[FindObjectResult.SUCCESS] == "SUCCESS" and names[FindObjectResult.PREEMPTED] == "PREEMPTED"
    m = text_marker(TextItem("step", 1, 1.0, 2.0, 2.0, 0.36, "step", "step: x"), "osmag", rospy.Time(0))
    assert (m.ns, m.id, m.text, m.header.frame_id) == ("step", 1, "step: x", "osmag")
    assert (m.color.r, m.color.g, m.color.b) == colors.rgb("step") and m.scale.z == 0.36
    arr = robot_markers("base_link", 0.25, rospy.Time(0))
    assert [x.ns for x in arr.markers] == ["robot_body", "robot_outline", "robot_heading"]
    assert all(x.frame_locked and x.header.frame_id == "base_link" for x in arr.markers)
    assert abs(arr.markers[0].scale.x - 0.5) < 1e-9 and len(arr.markers[2].points) == 3
