"""Room typing (P(type | room) from name, usage, description, objects, viewpoint items), the soft room-type
constraint, exclusions / searched rooms / the robot's level, viewpoint specificity, osmag rooms, and
room_type_probabilities.  Needs the offline model (skips without)."""
import json
import os
import subprocess
import sys

import pytest

from osmag_llm.map import load_map
from osmag_llm.retrieval import RetrievalConfig, Retriever
from osmag_llm.retrieval.embedder import ModelDirError, check_model_dir, default_model_dir, runtime_missing
from osmag_llm.retrieval.room_typing import described_type, named_type, room_type_probabilities

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
DEMO = os.path.join(REPO, "maps", "demo_building.osm")
HOME = os.path.join(REPO, "test", "data", "retrieval", "small_home.osm")


@pytest.fixture(scope="module")
def model_dir():
    if runtime_missing():
        pytest.skip("offline retriever runtime missing")
    d = default_model_dir()
    try:
        check_model_dir(d)
    except ModelDirError as e:
        pytest.skip("offline model dir absent: %s" % e)
    return d


@pytest.fixture(scope="module")
def rt(model_dir):
    return Retriever(DEMO, RetrievalConfig(model_dir=model_dir, cache_dir="none", response_cache=False))


def _anonymous(path, keep_description):
    """The map with every room's name and usage tag removed (and descriptions unless kept)."""
    m = load_map(path)
    truth = {}
    for a in m.areas.values():
        if a.is_structure:
            continue
        t = named_type(a.usage, a.name, a.area_type)
        if t and t not in ("corridor", "stairs", "elevator", "outside"):
            truth[a.sid] = t
        a.name, a.usage = "room " + a.sid[-3:], ""
        if not keep_description:
            a.description = ""
    return m, truth


def test_named_and_described_types():
    assert named_type("meeting_room", "") == "meeting room"
    assert named_type("", "1F restroom") == "restroom"
    assert named_type("", "room 12") is None
    assert described_type("A narrow pantry behind the kitchen with shelves") == "pantry"
    assert described_type("Bright space with plants") is None


@pytest.mark.parametrize("path,keep_desc,at_least", [(DEMO, True, 0.95), (DEMO, False, 0.8), (HOME, True, 0.9),
                                                     (HOME, False, 0.6)])
def test_types_implied_by_contents(model_dir, path, keep_desc, at_least):
    """Names and usage tags removed: the type comes from the description and the contents alone."""
    m, truth = _anonymous(path, keep_desc)
    off = Retriever(m, RetrievalConfig(model_dir=model_dir, cache_dir="none", response_cache=False)).offline()
    ok = [off.room_type(sid) == t for sid, t in truth.items()]
    print("\n[room typing] %s %s: %d/%d" % (os.path.basename(path), "description+contents" if keep_desc
                                             else "contents only", sum(ok), len(ok)))
    assert sum(ok) >= at_least * len(ok)
    for i in range(len(off.rooms)):
        assert abs(float(off.ptype[i].sum()) - 1.0) < 1e-4


def test_room_type_is_soft_not_a_flat_boost(model_dir):
    """A room wrongly typed still wins with the object in it: the constraint scales with the type probability."""
    m = load_map(DEMO)
    lounge = [a for a in m.areas.values() if a.name == "lounge"][0]
    lounge.name, lounge.usage = "room 7", ""        # now only its contents say lounge
    rt = Retriever(m, RetrievalConfig(model_dir=model_dir, cache_dir="none", response_cache=False))
    p_lounge = rt.offline().ptype[rt.offline().room_pos[lounge.sid], rt.offline().types.index("lounge")]
    res = rt.retrieve("sofa in the living room")
    assert res.room_names()[0] == "room 7", (res.room_names(), float(p_lounge))


def test_exclusions_searched_rooms_and_robot_level(rt):
    base = rt.retrieve("coffee machine")
    first = base.nodes[0]
    res = rt.retrieve("coffee machine", exclude=[first.node_id])
    assert first.node_id not in [n.node_id for n in res.nodes]
    done = [s.sid for s in rt.ix.nodes_in(rt.ix.room_by_sid[first.room_id])]   # searched: its nodes excluded
    res = rt.retrieve("coffee machine", searched=[first.room_id], exclude=done, max_rooms=50)
    assert res.rooms()[0] != first.room_id and first.room_id in res.rooms()   # ranked lower, not dropped
    assert not set(done) & {n.node_id for n in res.nodes}
    # robot on level 2: the chosen level-2 rooms come first, the kitchen (level 1) stays in the answer
    res = rt.retrieve("coffee machine", robot_level="2", max_rooms=6)
    levels = [n.level for n in res.nodes]
    assert levels[0] == "2" and "kitchen" in res.room_names()
    assert levels == sorted(levels, key=lambda lv: lv != "2")
    # a floor in the query wins over the robot's level
    res = rt.retrieve("sink on the ground floor", robot_level="2")
    assert all(n.level.split(";")[0] == "1" for n in res.nodes)
    res = rt.retrieve("sink", robot_level="9")
    assert any("robot level 9" in n for n in res.notes)


def test_long_exclusion_lists_take_linear_time(rt):
    """40,000 unknown exclusions and searched rooms (a hostile or runaway client) took 8 s each, quadratic; now
    the answer is the same as without them, well inside a second."""
    import time
    base = rt.retrieve("coffee machine")
    first = base.nodes[0]
    junk = ["x%d" % i for i in range(40000)]
    t0 = time.monotonic()
    res = rt.retrieve("coffee machine", exclude=junk + [first.node_id] + junk[:100], searched=junk)
    assert time.monotonic() - t0 < 2.0
    assert res.outcome == base.outcome and first.node_id not in [n.node_id for n in res.nodes]


def test_viewpoint_specificity(rt):
    """Viewpoints listing the object: fewer items and the object earlier first."""
    off = rt.offline()
    res = rt.retrieve("paper cups")
    vps = [n for n in res.nodes if n.kind == "viewpoint" and n.room_id == res.nodes[0].room_id]
    if len(vps) < 2:
        pytest.skip("the demo map has fewer than two viewpoints listing paper cups in one room")
    specs = []
    for n in vps:
        items = [x.lower() for x in off.ix.node_by_sid[n.node_id].observed]
        specs.append((len(items), items.index("paper cups") if "paper cups" in items else 99))
    assert specs == sorted(specs, key=lambda s: 0.5 * s[1] / s[0] + 0.5 * min(s[0], 20) / 20.0)


def test_room_type_probabilities(model_dir):
    p = room_type_probabilities(DEMO, "mug in a kitchen", model_dir=model_dir)
    best = max(p, key=p.get)
    m = load_map(DEMO)
    name = {a.sid: a.name for a in m.areas.values()}
    assert name[best] == "kitchen" and 0.5 < p[best] <= 1.0
    q = room_type_probabilities(m, "stapler", model_dir=model_dir)
    assert all(0.0 <= v <= 1.0 for v in q.values())
    top = sorted(q, key=q.get, reverse=True)[:3]
    assert {"copy room", "office 101", "office 201", "office 202", "office 203", "office 204",
            "open office"} & {name[s] for s in top}


def test_osmag_rooms_cli(model_dir):
    env = dict(os.environ, OSMAG_MODEL_DIR=model_dir)
    p = subprocess.run([sys.executable, os.path.join(REPO, "scripts", "osmag"), "rooms", HOME, "--json",
                        "--cache-dir", "none"], capture_output=True, text=True, env=env, timeout=300)
    assert p.returncode == 0, p.stderr
    rows = json.loads(p.stdout)
    assert rows and all(sum(r["types"].values()) <= 1.001 for r in rows)
    assert all(list(r["types"].values()) == sorted(r["types"].values(), reverse=True) for r in rows)
    assert all(len(r["types"]) == 3 and r["room_id"].startswith("r") for r in rows)
    p = subprocess.run([sys.executable, os.path.join(REPO, "scripts", "osmag"), "rooms", HOME, "--top", "0"],
                       capture_output=True, text=True, env=env, timeout=300)
    assert p.returncode == 1 and "--top" in p.stderr and "Traceback" not in p.stderr


def test_osmag_rooms_table_keeps_a_name_with_a_line_break_on_its_row(model_dir, tmp_path):
    text = open(HOME, encoding="utf-8").read()
    assert '<tag k="name" v="Garage" />' in text
    mp = tmp_path / "nl.osm"
    mp.write_text(text.replace('<tag k="name" v="Garage" />', '<tag k="name" v="Garage&#10;r999 FORGED" />'),
                  encoding="utf-8")
    env = dict(os.environ, OSMAG_MODEL_DIR=model_dir)
    p = subprocess.run([sys.executable, os.path.join(REPO, "scripts", "osmag"), "rooms", str(mp), "--cache-dir",
                        "none"], capture_output=True, text=True, env=env, timeout=300)
    assert p.returncode == 0, p.stderr
    assert "FORGED" in p.stdout and not [ln for ln in p.stdout.splitlines() if ln.startswith("r999")]


def test_kin_the_room_type_where_the_map_has_the_object_weighs_in(model_dir):
    """A moved object's stale node says what kind of room holds such things here: the sweep's probabilities and a
    later round's answer (the stale node excluded, its room searched) favour rooms of that type; a thing seen
    only in a corridor says little."""
    from osmag_llm.retrieval.backends.offline_embedding import OfflineParams

    def offline(**kw):
        return Retriever(DEMO, RetrievalConfig(model_dir=model_dir, cache_dir="none", response_cache=False,
                                               offline=OfflineParams(**kw))).offline()
    on, off = offline(), offline(kin_share=0.0, kin_weight=0.0)
    toolbox = [s for s in on.nodes if s.label == "toolbox"]
    assert len(toolbox) == 1
    lab = on.rooms[on.node_room[on.nodes.index(toolbox[0])]]
    assert on.room_type(lab.sid) == "lab"
    p_on, p_off = on.type_probabilities("toolbox"), off.type_probabilities("toolbox")
    assert p_off[lab.sid] < 0.05 and p_on[lab.sid] > 0.4              # plausibility alone: a storage room, a garage
    res = on.retrieve("toolbox", exclude=[toolbox[0].sid], searched=[lab.sid], max_rooms=30)
    ranked = list(dict.fromkeys(n.room_id for n in res.nodes))
    assert ranked[-1] == lab.sid or lab.sid not in ranked[:3]          # the searched room itself goes down
    res_off = off.retrieve("toolbox", exclude=[toolbox[0].sid], searched=[lab.sid], max_rooms=30)
    labs = [a.sid for a in on.rooms if on.room_type(a.sid) == "lab" and a.sid != lab.sid]
    if labs:
        rank = lambda r: min((i for i, n in enumerate(dict.fromkeys(x.room_id for x in r.nodes)) if n in labs),
                             default=99)
        assert rank(res) <= rank(res_off)
    corridor_only = [s.label for s in on.nodes if s.kind == "object" and on.room_type(
        on.rooms[on.node_room[on.nodes.index(s)]].sid) == "corridor" and
        all(on.room_type(on.rooms[on.node_room[k]].sid) == "corridor" for k, t in enumerate(on.nodes)
            if t.label == s.label)]
    assert corridor_only                                              # the fire extinguishers
    p_on, p_off = on.type_probabilities(corridor_only[0]), off.type_probabilities(corridor_only[0])
    assert max(abs(p_on[k] - p_off[k]) for k in p_on) < 0.05                  # the toolbox: > 0.4
