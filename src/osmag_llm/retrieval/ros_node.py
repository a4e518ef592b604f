"""``retrieval_server``: the rospy node serving ``retrieve_nodes`` (``osmag_llm/RetrieveNodes``).

Thin wrapper around :class:`~osmag_llm.retrieval.retriever.Retriever`; parameters and topics are documented in
docs/retrieval.md.  A map / config that cannot be used ends the node with one FATAL line and exit code 1.
"""
import sys

from ..log_text import log_text

NODE_NAME = "retrieval_server"
SETTINGS = ("backend", "mode", "token_budget", "max_rooms", "max_nodes_per_room", "prompt_dir", "model_dir",
            "cache_dir", "response_cache", "fallback", "max_output_tokens", "chat", "offline")
TEXT_SIZE = 0.36  # m: label height (>= 12 px at the rviz default view; docs/monitoring.md)


def to_response(res, frame_id: str, stamp=None):
    """RetrievalResult -> RetrieveNodesResponse."""
    from osmag_llm.msg import ResponseNode
    from osmag_llm.srv import RetrieveNodesResponse
    import rospy
    out = RetrieveNodesResponse()
    stamp = stamp if stamp is not None else rospy.Time.now()
    for n in res.nodes:
        m = ResponseNode()
        m.room_id, m.room_name, m.level = n.room_id, n.room_name, n.level
        m.node_id, m.kind, m.label = n.node_id, n.kind, n.label
        m.position.header.frame_id = frame_id
        m.position.header.stamp = stamp
        m.position.point.x, m.position.point.y, m.position.point.z = n.x, n.y, n.z
        m.rank = max(0, min(255, int(n.rank)))
        out.nodes.append(m)
    out.reasoning = res.reasoning
    out.backend = res.backend
    out.fallback_used = bool(res.fallback_used)
    out.tokens_in = max(0, int(res.tokens_in))
    out.tokens_out = max(0, int(res.tokens_out))
    out.latency_s = float(res.latency_s)
    out.outcome = int(res.outcome)
    out.message = res.message
    out.notes = [str(n) for n in (res.notes or [])]
    return out


def markers(res, frame_id: str, scale: float = 0.4, stamp=None):
    """MarkerArray of an answer: a sphere per node (smaller with rank, one colour per room) + a label."""
    import rospy
    from visualization_msgs.msg import Marker, MarkerArray
    arr = MarkerArray()
    clear = Marker()
    clear.header.frame_id = frame_id
    clear.action = Marker.DELETEALL
    arr.markers.append(clear)
    stamp = stamp if stamp is not None else rospy.Time.now()
    rooms = []  # type: list
    for n in res.nodes:
        if n.room_id not in rooms:
            rooms.append(n.room_id)
        from osmag_llm.monitoring.colors import answer_rgb
        c = answer_rgb(rooms.index(n.room_id))
        s = max(0.15, scale * (1.0 - 0.07 * (n.rank - 1)))
        for kind in ("sphere", "text"):
            m = Marker()
            m.header.frame_id = frame_id
            m.header.stamp = stamp
            m.ns = "retrieval_" + kind
            m.id = n.rank
            m.action = Marker.ADD
            m.pose.position.x, m.pose.position.y = n.x, n.y
            m.pose.orientation.w = 1.0
            m.color.a = 1.0
            if kind == "sphere":
                m.type = Marker.SPHERE
                m.pose.position.z = n.z
                m.scale.x = m.scale.y = m.scale.z = s
                m.color.r, m.color.g, m.color.b = c
            else:
                m.type = Marker.TEXT_VIEW_FACING
                m.pose.position.z = n.z + s + 0.15
                m.scale.z = TEXT_SIZE
                m.color.r = m.color.g = m.color.b = 1.0
                lab = n.label if len(n.label) <= 28 else n.label[:25] + "..."
                m.text = "#%d %s" % (n.rank, lab)
            arr.markers.append(m)
    return arr


class RetrievalServer:
    def __init__(self):
        import rospy
        from osmag_llm.srv import RetrieveNodes
        from visualization_msgs.msg import MarkerArray
        from osmag_llm.map import MapError, load_map
        from osmag_llm.retrieval.config import ConfigError, RetrievalConfig, load_yaml
        from osmag_llm.retrieval.prompt import PromptError
        from osmag_llm.retrieval.retriever import Retriever
        from osmag_llm.retrieval.embedder import ModelDirError
        self.frame_id = str(rospy.get_param("~frame_id", "osmag"))
        self.marker_scale = float(rospy.get_param("~marker_scale", 0.4))
        from osmag_llm.ros_params import osmag_file
        map_file = osmag_file()
        if not map_file:
            raise _Fatal("parameter ~osmag_file is not set (the semantic-osmAG .osm file to search)")
        try:
            d = {}
            cfg_file = str(rospy.get_param("~config_file", "") or "")
            if cfg_file:
                d.update(load_yaml(cfg_file))
            for k in SETTINGS:
                if rospy.has_param("~" + k):
                    v = rospy.get_param("~" + k)
                    if isinstance(v, dict) and isinstance(d.get(k), dict):
                        merged = dict(d[k])
                        merged.update(v)
                        v = merged
                    d[k] = v
            cfg = RetrievalConfig.from_dict(d)
        except ConfigError as e:
            raise _Fatal("bad parameter: %s" % e)
        try:
            m = load_map(map_file, max_bytes=int(float(rospy.get_param("~max_map_mb", 200.0)) * 1024 * 1024))
        except MapError as e:
            raise _Fatal("cannot load ~osmag_file: %s" % e)
        except (OSError, ValueError) as e:
            raise _Fatal("cannot load ~osmag_file %s: %s" % (map_file, e))
        try:
            self.retriever = Retriever(m, cfg)
        except (ConfigError, PromptError) as e:
            raise _Fatal("bad parameter: %s" % e)
        if bool(rospy.get_param("~warm_up", True)) and (cfg.backend == "offline" or cfg.fallback):
            try:
                self.retriever.warm_up()
            except ModelDirError as e:
                if cfg.backend == "offline":
                    raise _Fatal("offline retriever unavailable: %s" % e)
                rospy.logwarn("retrieval_server: no offline fallback: %s", e)
        self._follow_observations(map_file, cfg)     # ~observations_file (docs/executive.md), E's hook
        self.pub = rospy.Publisher("~answer_markers", MarkerArray, queue_size=1, latch=True)
        from std_msgs.msg import String
        self._String = String
        self.answer_pub = rospy.Publisher("~last_answer", String, queue_size=1, latch=True)  # JSON, search_monitor
        self.srv = rospy.Service("retrieve_nodes", RetrieveNodes, self.handle)
        rospy.loginfo("retrieval_server: %s, backend %s, mode %s; %d rooms, %d semantic nodes; serving %s",
                      map_file, cfg.backend, cfg.mode, len(self.retriever.ix.rooms),
                      len(self.retriever.ix.node_by_sid), self.srv.resolved_name)

    def _follow_observations(self, map_file, cfg):
        """With ``~observations_file``: answer on the map merged with the searches' observations, rebuilt when
        ``~map_version_topic`` (osmag/map_version, latched by the observations writer) names a new version."""
        import rospy
        from std_msgs.msg import String
        from osmag_llm.map.observations import load_map_with_observations, resolve_path
        from osmag_llm.retrieval.retriever import Retriever
        obs = resolve_path(str(rospy.get_param("~observations_file", "") or ""))
        if not obs:
            return
        loaded = rospy.Publisher("~map_version", String, queue_size=1, latch=True)

        def load(msg=None):
            m = load_map_with_observations(map_file, obs)
            if msg is not None and m.content_hash == self.retriever.map.content_hash:
                return
            r = Retriever(m, cfg)
            if cfg.backend == "offline":
                r.warm_up()
            self.retriever = r
            loaded.publish(String(data=m.content_hash))
            rospy.loginfo("retrieval_server: map version %s (observations %s)", m.content_hash[:12], obs)

        def on_version(msg):
            try:
                load(msg)
            except Exception as e:  # noqa: BLE001 (keep answering on the previous version)
                rospy.logerr("retrieval_server: observations not reloaded: %s", e)
        try:
            load()
        except Exception as e:  # noqa: BLE001
            raise _Fatal("cannot load ~observations_file %s: %s" % (obs, e))
        rospy.Subscriber(str(rospy.get_param("~map_version_topic", "osmag/map_version")), String, on_version,
                         queue_size=1)

    def handle(self, req):
        import rospy
        from osmag_llm.retrieval.result import BACKEND_ERROR, RetrievalResult
        try:
            res = self.retriever.retrieve(req.query, req.mode, int(req.max_rooms), int(req.max_nodes_per_room),
                                          robot_level=req.robot_level, exclude=list(req.exclude_node_ids),
                                          searched=list(req.searched_room_ids), timeout_s=float(req.timeout_s))
        except Exception as e:  # noqa: BLE001 (the service must answer, whatever happened)
            rospy.logerr("retrieval_server: query '%s' failed: %s: %s", log_text(req.query), type(e).__name__, e)
            res = RetrievalResult(query=req.query, outcome=BACKEND_ERROR, message="%s: %s" % (type(e).__name__, e))
        rospy.loginfo("retrieval_server: '%s' -> %s (%s, %d nodes, %.0f ms%s%s)", log_text(req.query), res.outcome_name,
                      res.backend, len(res.nodes), res.latency_s * 1000.0, ", cached" if res.cached else "",
                      ", FALLBACK" if res.fallback_used else "")
        stamp = rospy.Time.now()
        try:
            self.pub.publish(markers(res, self.frame_id, self.marker_scale, stamp))
            import json
            self.answer_pub.publish(self._String(data=json.dumps(res.to_dict())))
        except Exception as e:  # noqa: BLE001 (visualisation only)
            rospy.logwarn("retrieval_server: cannot publish markers: %s", e)
        return to_response(res, self.frame_id, stamp)


class _Fatal(Exception):
    pass


def main(argv=None) -> int:
    from osmag_llm.llm.venv import add_workspace_venv
    add_workspace_venv()
    import rospy
    rospy.init_node(NODE_NAME)
    try:
        RetrievalServer()
    except _Fatal as e:
        rospy.logfatal("%s: %s", rospy.get_name(), e)
        return 1
    rospy.spin()
    return 0


if __name__ == "__main__":
    sys.exit(main())
