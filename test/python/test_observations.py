"""The observations file (lifelong map): misses and sightings written atomically beside the map, merged on load
(a moved node keeps its stable id and changes room), the retrieval answer following it, refusing a file changed
underneath, write failures, history and revert, the executive's recorder, ``osmag history``.  ROS-free."""
import os
import shutil
import subprocess
import sys

import pytest

from osmag_llm.executive import ResponseNode
from osmag_llm.executive.observe import ObservationRecorder
from osmag_llm.map import MapError, load_map
from osmag_llm.map import observations as O

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
DEMO = os.path.join(REPO, 'maps', 'demo_building.osm')
KETTLE = 'ocf410c'


def centroid(m, name):
    a = [a for a in m.areas.values() if a.name == name][0]
    return (sum(p[0] for p in a.polygon) / len(a.polygon), sum(p[1] for p in a.polygon) / len(a.polygon)), a


@pytest.fixture
def files(tmp_path):
    mp = str(tmp_path / 'demo.osm')
    shutil.copy(DEMO, mp)
    return mp, str(tmp_path / 'obs' / 'demo.observations.osm')


def test_a_moved_node_keeps_its_id_and_changes_room(files):
    mp, op = files
    before = open(mp, 'rb').read()
    ob = O.Observations(mp, op)
    m = ob.merged
    assert m.areas[m.semantic_nodes[KETTLE].room].name == 'kitchen'
    (x, y), lounge = centroid(m, 'lounge')
    assert ob.missed(KETTLE)
    assert ob.seen('kettle', x, y, '1', 0.9, 'test', move_sid=KETTLE) == KETTLE
    assert ob.write() == ''
    assert open(mp, 'rb').read() == before                         # the map itself is never rewritten
    merged = O.load_map_with_observations(mp, op)
    n = merged.semantic_nodes[KETTLE]
    assert merged.areas[n.room].name == 'lounge' and abs(n.x - x) < 0.01 and abs(n.y - y) < 0.01
    assert n.tags[O.MISSED_COUNT] == '0' and n.tags[O.SEEN_BY] == 'test' and n.tags[O.LAST_SEEN].endswith('Z')
    assert n.tags['semantic_osmAG:object_name'] == 'kettle'
    assert merged.content_hash != load_map(mp).content_hash == load_map(DEMO).content_hash
    assert merged.content_hash == O.map_version(mp, op)
    assert len(merged.semantic_nodes) == len(load_map(mp).semantic_nodes)
    # a miss only: counted, the node stays where it is
    ob.missed(KETTLE)
    ob.missed(KETTLE)
    assert ob.write() == ''
    n2 = O.load_map_with_observations(mp, op).semantic_nodes[KETTLE]
    assert n2.tags[O.MISSED_COUNT] == '2' and n2.tags[O.LAST_MISSED] and abs(n2.x - x) < 0.01
    # a new object where the map had none
    sid = ob.seen('measuring cup', x + 0.5, y, '1', 0.8, 'test')
    assert sid == '' and ob.write() == ''
    merged = O.load_map_with_observations(mp, op)
    cups = [s for s, n in merged.semantic_nodes.items() if n.label == 'measuring cup']
    assert len(cups) == 1 and merged.areas[merged.semantic_nodes[cups[0]].room].name == 'lounge'
    assert merged.semantic_nodes[cups[0]].tags['semantic_osmAG:source'] == 'test'
    listed = O.list_observations(merged)
    assert set(d['id'] for d in listed) == {KETTLE, cups[0]}


def test_the_retrieval_answer_follows_an_update(files):
    from osmag_llm.retrieval import RetrievalConfig, Retriever
    mp, op = files
    first = Retriever(O.load_map_with_observations(mp, op), RetrievalConfig(response_cache=False))
    r0 = first.retrieve('find the kettle')
    assert r0.ok and r0.nodes[0].room_name == 'kitchen'
    ob = O.Observations(mp, op)
    (x, y), _ = centroid(ob.merged, 'lounge')
    ob.missed(KETTLE)
    ob.seen('kettle', x, y, '1', 0.9, 'test', move_sid=KETTLE)
    assert ob.write() == ''
    r1 = Retriever(O.load_map_with_observations(mp, op), RetrievalConfig(response_cache=False)).retrieve(
        'find the kettle')
    assert r1.ok and r1.nodes[0].room_name == 'lounge'
    assert KETTLE in [n.node_id for n in r1.nodes if n.room_name == 'lounge']


def test_retrieval_discounts_missed_nodes_and_prefers_seen_ones(files):
    from osmag_llm.retrieval import RetrievalConfig, Retriever
    mp, op = files

    def first_nodes():
        r = Retriever(O.load_map_with_observations(mp, op), RetrievalConfig(response_cache=False)).retrieve(
            'find the kettle')
        assert r.ok
        return [n.node_id for n in r.nodes if n.room_name == 'kitchen']
    before = first_nodes()
    assert before[0] == KETTLE
    ob = O.Observations(mp, op)
    for _ in range(3):
        ob.missed(KETTLE)
    assert ob.write() == ''
    after = first_nodes()
    assert after[0] != KETTLE and KETTLE in after           # missed three times: no longer the first node
    assert O.observation_term({O.MISSED_COUNT: '3'}) == pytest.approx(-3 * O.MISS_PENALTY)
    assert O.observation_term({O.MISSED_COUNT: '9'}) == pytest.approx(-O.MAX_MISSES * O.MISS_PENALTY)
    assert O.observation_term({O.LAST_SEEN: '2026-12-12T05:00:00Z', O.MISSED_COUNT: '0'}) == O.SEEN_BONUS
    assert O.observation_term({O.MISSED_COUNT: 'x'}) == 0.0 and O.observation_term({}) == 0.0


def test_the_llm_prompt_shows_last_seen_and_missed(files):
    from osmag_llm.retrieval.prompt import simplified_map
    mp, op = files
    line = [ln for ln in simplified_map(O.load_map_with_observations(mp, op)).splitlines() if KETTLE in ln]
    assert line and 'missed' not in line[0] and 'last seen' not in line[0]      # nothing observed yet
    ob = O.Observations(mp, op)
    ob.missed(KETTLE, '2026-12-11T08:00:00Z')
    ob.missed(KETTLE, '2026-12-12T09:30:00Z')
    assert ob.write() == ''
    text = simplified_map(O.load_map_with_observations(mp, op))
    line = [ln for ln in text.splitlines() if KETTLE in ln]
    assert len(line) == 1 and line[0].endswith('(missed 2x, last 2026-12-12)'), line
    assert O.observation_note({O.LAST_SEEN: '2026-12-10T01:02:03Z'}) == 'last seen 2026-12-10'
    assert O.observation_note({O.MISSED_COUNT: 'x'}) == '' and O.observation_note({}) == ''


def test_a_file_changed_underneath_is_not_overwritten(files):
    mp, op = files
    ob = O.Observations(mp, op)
    ob.missed(KETTLE)
    assert ob.write() == ''
    other = O.Observations(mp, op)
    other.missed(KETTLE)
    assert other.write() == ''              # another writer
    before = open(op, 'rb').read()
    ob.missed(KETTLE)
    err = ob.write()
    assert 'changed since it was read' in err and open(op, 'rb').read() == before


def test_write_failures_touch_nothing(files, tmp_path):
    mp, op = files
    blocker = tmp_path / 'not_a_dir'
    blocker.write_text('x')
    bad = str(blocker / 'obs.osm')                      # its directory is a file: every write fails
    ob = O.Observations(mp, bad)
    ob.missed(KETTLE)
    err = ob.write()
    assert 'cannot write observations file' in err and blocker.read_text() == 'x'
    assert sorted(os.listdir(str(tmp_path))) == ['demo.osm', 'not_a_dir']
    with pytest.raises(ValueError, match='must not be the map itself'):
        O.Observations(mp, mp)


def test_bad_observation_files_are_named(files):
    mp, op = files
    os.makedirs(os.path.dirname(op))
    with open(op, 'w') as f:
        f.write("<osm><way id='1'/></osm>")
    with pytest.raises(MapError, match='only <node'):
        O.load_map_with_observations(mp, op)
    with open(op, 'w') as f:
        f.write("<osm><node id='1'")
    with pytest.raises(MapError) as e:
        O.load_map_with_observations(mp, op)
    assert op in str(e.value)


def test_history_and_revert(files):
    mp, op = files
    ob = O.Observations(mp, op)
    for _ in range(3):
        ob.missed(KETTLE)
        assert ob.write() == ''
    revs = O.revisions(op)
    assert [n for n, _ in revs] == [1, 2]                   # the versions before the 2nd and 3rd write
    O.revert(op, 1)
    assert O.load_map_with_observations(mp, op).semantic_nodes[KETTLE].tags[O.MISSED_COUNT] == '1'
    assert [n for n, _ in O.revisions(op)] == [1, 2, 3]     # the reverted-from version is kept
    with pytest.raises(ValueError, match='no revision 9'):
        O.revert(op, 9)


def test_the_recorder_moves_the_missed_node_and_reports_failures(files):
    mp, op = files
    versions = []
    rec = ObservationRecorder(mp, op, 0.5, 'exec', on_written=versions.append)
    m = rec.obs.merged
    k = m.semantic_nodes[KETTLE]
    (x, y), lounge = centroid(m, 'lounge')
    stale = ResponseNode(m.areas[k.room].sid, 'kitchen', '1', KETTLE, 'object', 'kettle', k.x, k.y)
    vp = ResponseNode(lounge.sid, 'lounge', '1', lounge.sid, 'room', 'lounge', x, y)
    rec.missed(stale, 'kettle')
    rec.missed(ResponseNode('r', 'kitchen', '1', 'vc5c23a', 'viewpoint', 'electric kettle', 0, 0), 'kettle')
    rec.seen(vp, 'kettle', (x, y, 0.8), '1', 0.9)
    assert rec.commit() == '' and versions == [O.map_version(mp, op)]
    n = O.load_map_with_observations(mp, op).semantic_nodes[KETTLE]
    assert abs(n.x - x) < 0.01 and n.tags[O.SEEN_BY] == 'exec'
    # below the confidence threshold: not recorded
    rec.seen(vp, 'kettle', (x + 1, y, 0.8), '1', 0.3)
    assert rec.commit() == '' and 'record_min_confidence' in rec.last_note
    # a refused write comes back as a message, and the next write works again
    rec.missed(ResponseNode('r', 'lounge', '1', KETTLE, 'object', 'kettle', x, y), 'kettle')
    other = O.Observations(mp, op)
    other.missed(KETTLE)
    assert other.write() == ''
    err = rec.commit()
    assert 'changed since it was read' in err
    rec.missed(ResponseNode('r', 'lounge', '1', KETTLE, 'object', 'kettle', x, y), 'kettle')
    assert rec.commit() == ''
    with pytest.raises(ValueError, match='record_min_confidence'):
        ObservationRecorder(mp, op, 1.5)


def test_the_same_thing_seen_again_from_another_node_updates_its_node(files):
    """The kettle seen again where the map has it, but from another response node (the pantry's water cooler) and
    with no miss of its node in this search: its node is updated (seen, same id), not joined by a new one at the
    same spot, search after search.  Seen farther than SAME_THING_M away, it is another kettle: a new node."""
    from osmag_llm.executive.observe import SAME_THING_M
    mp, op = files
    rec = ObservationRecorder(mp, op, 0.5, 'exec')
    m = rec.obs.merged
    k = m.semantic_nodes[KETTLE]
    kettles = lambda mm: sorted(sid for sid, n in mm.semantic_nodes.items() if n.label == 'kettle')  # noqa: E731
    before = kettles(m)
    cooler = ResponseNode(m.areas[k.room].sid, 'pantry', '1', 'o888e20', 'object', 'water cooler', k.x + 2, k.y)
    for _ in range(3):
        rec.seen(cooler, 'kettle', (k.x + 0.3, k.y, 0.8), '1', 0.9)
        assert rec.commit() == ''
    mm = O.load_map_with_observations(mp, op)
    assert kettles(mm) == before and abs(mm.semantic_nodes[KETTLE].x - (k.x + 0.3)) < 0.01
    assert mm.semantic_nodes[KETTLE].tags[O.SEEN_BY] == 'exec'
    rec.seen(cooler, 'kettle', (k.x + 0.3 + SAME_THING_M + 0.5, k.y, 0.8), '1', 0.9)
    assert rec.commit() == ''
    assert len(kettles(O.load_map_with_observations(mp, op))) == len(before) + 1


def test_names_object():
    assert O.names_object('kettle', 'kettle') and O.names_object('electric kettle', 'kettles')
    assert O.names_object('measuring cup', 'cup') and not O.names_object('cup holder', 'measuring cup')
    assert not O.names_object('', 'cup')
    assert not O.names_object('umbrella stand', 'umbrella') and not O.names_object('cup', 'cup holder')
    for label, obj in (('shelves', 'shelf'), ('cereal boxes', 'cereal box'), ('benches', 'bench'),
                       ('knives', 'knife'), ('batteries', 'battery'), ('wine glasses', 'wine glass'),
                       ('dishes', 'dish'), ('mugs', 'mug'), ('stoves', 'stove'), ('gloves', 'glove'),
                       ('cookies', 'cookie'), ('niches', 'niche'), ('leaves', 'leaf')):
        assert O.names_object(label, obj) and O.names_object(obj, label), (label, obj)
    assert not O.names_object('glass', 'gla') and not O.names_object('boxes', 'bo')


def test_osmag_history_cli(files):
    mp, op = files
    ob = O.Observations(mp, op)
    ob.missed(KETTLE)
    assert ob.write() == ''
    ob.missed(KETTLE)
    assert ob.missed_item('vc5c23a', 'electric kettle') and not ob.missed_item('vc5c23a', 'not listed there')
    assert ob.write() == ''
    cli = [sys.executable, os.path.join(REPO, 'scripts', 'osmag'), 'history']
    r = subprocess.run(cli + [mp, '--observations', op], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert KETTLE in r.stdout and 'missed 2' in r.stdout and 'revision 1' in r.stdout
    assert 'not seen from here: electric kettle' in r.stdout
    r = subprocess.run(cli + [mp, '--observations', op, '--revert', '1'], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, universal_newlines=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert O.load_map_with_observations(mp, op).semantic_nodes[KETTLE].tags[O.MISSED_COUNT] == '1'
    r = subprocess.run(cli + [mp, '--observations', op, '--revert', '7'], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, universal_newlines=True, timeout=120)
    assert r.returncode != 0 and 'no revision 7' in r.stderr and 'Traceback' not in r.stderr
    # map text with a line break stays on its row; a miss count the retrieval ignores is not shown as one
    m = load_map(mp)
    with open(op, 'w') as f:
        f.write("<osm>\n<node id='-99999' lat='%.8f' lon='%.8f'><tag k='semantic_osmAG:object_name' "
                "v='mug&#10;revision 9: /etc/passwd'/><tag k='semantic_osmAG:missed_count' v='-3'/>"
                "<tag k='semantic_osmAG:last_missed' v='2026-12-25'/></node>\n</osm>\n"
                % (m.origin_lat + 1e-5, m.origin_lon + 1e-5))
    r = subprocess.run(cli + [mp, '--observations', op], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert not [ln for ln in r.stdout.splitlines() if ln.startswith('revision 9')], r.stdout
    assert 'mug\\nrevision 9' in r.stdout and 'missed -3' not in r.stdout


LAB_VIEW = 'vb3e72f'        # robotics lab viewpoint: '3D printer', ..., 'lidar sensor', ...


def test_an_item_not_seen_from_its_viewpoint_is_missed_there_only(files):
    """A search looked from a viewpoint whose list names the object and did not see it: that item is missed from
    that viewpoint (its other items keep their weight), the LLM is told, and the next search for the object goes
    where it was seen instead of back to the stale listing."""
    from osmag_llm.retrieval import RetrievalConfig, Retriever
    from osmag_llm.retrieval.prompt import simplified_map
    mp, op = files

    def first(query):
        r = Retriever(O.load_map_with_observations(mp, op), RetrievalConfig(response_cache=False)).retrieve(query)
        assert r.ok, r.message
        return r.nodes[0]
    assert first('find the lidar sensor').node_id == LAB_VIEW
    printer = first('find the 3D printer')
    rec = ObservationRecorder(mp, op, 0.5, 'exec')
    m = rec.obs.merged
    v = m.semantic_nodes[LAB_VIEW]
    lab = m.areas[v.room]
    rec.missed(ResponseNode(lab.sid, lab.name, '1', LAB_VIEW, 'viewpoint', v.label, v.x, v.y), 'lidar sensor')
    assert rec.commit() == ''
    n = O.load_map_with_observations(mp, op).semantic_nodes[LAB_VIEW]
    assert O.missed_items(n.tags) == ['lidar sensor'] and n.tags[O.LAST_MISSED].endswith('Z')
    assert O.MISSED_COUNT not in n.tags and n.observed == v.observed          # the listing itself is kept
    line = [ln for ln in simplified_map(O.load_map_with_observations(mp, op)).splitlines() if LAB_VIEW in ln][0]
    assert 'not seen from here: lidar sensor' in line, line
    again = first('find the 3D printer')                                      # other items: unchanged
    assert (again.node_id, again.room_name) == (printer.node_id, printer.room_name)
    # the lidar sensor seen in the storage room (from the room node): the next search goes there first
    (x, y), store = centroid(m, 'storage room')
    rec.missed(ResponseNode(lab.sid, lab.name, '1', LAB_VIEW, 'viewpoint', v.label, v.x, v.y), 'lidar sensor')
    rec.seen(ResponseNode(store.sid, store.name, '1', store.sid, 'room', store.name, x, y), 'lidar sensor',
             (x, y, 0.5), '1', 0.9)
    assert rec.commit() == ''
    top = first('find the lidar sensor')
    assert top.room_name == 'storage room' and top.kind == 'object', top
    # seen again from the viewpoint itself: no longer missed there
    rec.seen(ResponseNode(lab.sid, lab.name, '1', LAB_VIEW, 'viewpoint', v.label, v.x, v.y), 'lidar sensor',
             (v.x, v.y, 0.5), '1', 0.9)
    assert rec.commit() == ''
    assert O.missed_items(O.load_map_with_observations(mp, op).semantic_nodes[LAB_VIEW].tags) == []


def test_the_executives_map_readers_follow_the_recorder(files):
    """The executive's own readers of the map (the retriever's sweep, views and twins; the map approach poses) get
    the merged map at once and after every commit: a moved kettle is approached where it was seen, not at the
    stale node.  A refused write hands over what the other writer wrote."""
    from osmag_llm.executive.approach import MapApproacher
    from osmag_llm.executive.local import LocalRetriever
    mp, op = files
    base = load_map(mp)
    retriever, approacher = LocalRetriever(object(), base), MapApproacher(base)
    rec = ObservationRecorder(mp, op, 0.5, 'exec')
    rec.follow(retriever, approacher)
    assert retriever.map is rec.merged and approacher.map is rec.merged
    k = base.semantic_nodes[KETTLE]
    (x, y), lounge = centroid(base, 'lounge')
    rec.missed(ResponseNode(base.areas[k.room].sid, 'kitchen', '1', KETTLE, 'object', 'kettle', k.x, k.y), 'kettle')
    rec.seen(ResponseNode(lounge.sid, 'lounge', '1', lounge.sid, 'room', 'lounge', x, y), 'kettle', (x, y, 0.8),
             '1', 0.9)
    assert rec.commit() == ''
    assert retriever.map is rec.merged and approacher.map is rec.merged
    assert retriever.map.areas[retriever.map.semantic_nodes[KETTLE].room].name == 'lounge'
    moved = ResponseNode(lounge.sid, 'lounge', '1', KETTLE, 'object', 'kettle', x, y, 0.8)
    pose = approacher.approach(moved)
    assert 0.5 < ((pose.x - x) ** 2 + (pose.y - y) ** 2) ** 0.5 < 1.6, pose
    stale = MapApproacher(base).approach(moved)                 # what the executive did before it followed
    assert ((stale.x - x) ** 2 + (stale.y - y) ** 2) ** 0.5 > 2.0, stale
    other = O.Observations(mp, op)
    other.missed(KETTLE)
    assert other.write() == ''
    rec.missed(moved, 'kettle')
    assert 'changed since it was read' in rec.commit()
    assert retriever.map.semantic_nodes[KETTLE].tags[O.MISSED_COUNT] == '1'
    assert approacher.map is retriever.map


def test_a_sighting_that_cannot_be_one_is_refused_and_the_misses_are_kept(files):
    """NaN / inf positions, a confidence outside [0, 1] or NaN, a short position, a name with control characters:
    the sighting is not recorded (the search's misses still are), and nothing the map cannot load with is written
    (a position a thousand kilometres away: lat/lon out of range)."""
    mp, op = files
    m = load_map(mp)
    k = m.semantic_nodes[KETTLE]
    stale = ResponseNode(m.areas[k.room].sid, 'kitchen', '1', KETTLE, 'object', 'kettle', k.x, k.y)
    rec = ObservationRecorder(mp, op, 0.5, 'exec')
    for name, pos, conf in (('kettle', (float('nan'), 0.0, 0.0), 0.9), ('kettle', (1.0, float('inf'), 0.0), 0.9),
                            ('kettle', (1.0, 2.0), 0.9), ('kettle', (1.0, 2.0, 0.5), float('nan')),
                            ('kettle', (1.0, 2.0, 0.5), 5.0), ('ket\x07tle', (1.0, 2.0, 0.5), 0.9)):
        rec.missed(stale, 'kettle')
        rec.seen(stale, name, pos, '1', conf)
        assert rec.last_note.startswith('sighting not recorded'), (pos, conf, rec.last_note)
        assert rec.commit() == ''
    n = O.load_map_with_observations(mp, op).semantic_nodes[KETTLE]
    assert n.tags[O.MISSED_COUNT] == '6' and abs(n.x - k.x) < 1e-6        # missed six times, never moved
    # a position far outside the map (a thousand kilometres; five kilometres; just outside the outline), numbers
    # as text or numpy's, a name XML cannot hold: not recorded, the miss still is
    import numpy as np
    cases = (((1e9, 1e9, 0.0), 0.9, 'kettle', 'in no area'), ((5000.0, 5000.0, 0.0), 0.9, 'kettle', 'in no area'),
             ((-3.0, -3.0, 0.0), 0.9, 'kettle', 'in no area'), (('8.5', '2', '0'), 0.9, 'kettle', 'finite numbers'),
             ((k.x, k.y, 0.9), '0.9', 'kettle', 'confidence'), ((k.x, k.y, 0.9), 0.9, 'ket\ufffetle', 'non-XML'))
    for i, (pos, conf, name, why) in enumerate(cases):
        rec.missed(stale, 'kettle')
        rec.seen(stale, name, pos, '1', conf)
        assert rec.commit() == ''
        assert 'sighting not recorded' in rec.last_note and why in rec.last_note, rec.last_note
        n = O.load_map_with_observations(mp, op).semantic_nodes[KETTLE]
        assert n.tags[O.MISSED_COUNT] == str(7 + i) and abs(n.x - k.x) < 1e-6, (pos, n.tags)
    # 0.2 m outside the outermost wall of level 1 (a thing on a shelf in the wall line): in the nearest area
    pts = [(p, a) for a in m.areas.values() if '1' in a.levels for p in a.polygon]
    (px, py), _ = min(pts, key=lambda e: e[0][0])
    assert m.area_at((px - 0.2, py), '1') is None
    ob = O.Observations(mp, op)
    sid = ob.seen('kettle', px - 0.2, py, '1', 0.9, 'exec', move_sid=KETTLE)
    assert sid == KETTLE and ob.tree.getroot().find("node/tag[@k='osmAG:parent']") is not None
    rec.missed(stale, 'kettle')
    rec.seen(stale, 'kettle', (np.float32(k.x), np.float64(k.y), np.float32(0.9)), '1', np.float32(0.9))
    assert rec.commit() == ''
    n = O.load_map_with_observations(mp, op).semantic_nodes[KETTLE]
    assert n.tags.get(O.LAST_SEEN) and n.tags[O.MISSED_COUNT] == '0'     # numpy's numbers are numbers
    with pytest.raises(ValueError, match='not three finite numbers'):
        O.Observations(mp, op).seen('kettle', float('nan'), 0.0, '1', 0.9, 'exec')


def test_an_odd_missed_count_counts_as_no_miss_and_the_next_miss_counts_one(files):
    mp, op = files
    for raw, after in (('2.0', '3'), ('abc', '1'), ('-5', '1'), ('1e3', '1001'), ('nan', '1')):
        ob = O.Observations(mp, op)
        ob.missed(KETTLE)
        el = ob._overlay_of(KETTLE)[1]
        O._set_tag(el, O.MISSED_COUNT, raw)
        assert ob.write() == ''
        assert O.missed_count(O.load_map_with_observations(mp, op).semantic_nodes[KETTLE].tags) == \
            (int(float(raw)) if raw in ('2.0', '1e3') else 0)
        ob = O.Observations(mp, op)
        assert ob.missed(KETTLE) and ob.write() == ''
        assert O.load_map_with_observations(mp, op).semantic_nodes[KETTLE].tags[O.MISSED_COUNT] == after, raw


def test_the_note_of_missed_items_is_bounded():
    tags = {O.MISSED_ITEMS: ', '.join(['mug', 'mug'] + ['item %d' % i for i in range(50)] + ['x' * 100000]),
            O.LAST_MISSED: '2026-12-25T00:00:00Z'}
    assert O.missed_items(tags)[:2] == ['mug', 'item 0'] and len(O.missed_items(tags)) == 52
    note = O.observation_note(tags)
    assert note == 'not seen from here: mug, item 0, item 1, item 2, item 3 and 47 more, last 2026-12-25', note


def test_only_objects_and_viewpoints_of_the_map_can_be_replaced_and_comments_are_kept(files, tmp_path):
    """An overlay node with the id of an area vertex or of the root would move the map's geometry: refused, naming
    the observations file and its line (the C++ model the same: test_map_observations.cpp).  A comment or a
    processing instruction in the file is no error."""
    mp, _ = files
    for nid in ('-1001', '-1000'):
        op = tmp_path / ('vertex%s.osm' % nid)
        op.write_text("<osm>\n<node id='%s' lat='31.1797' lon='121.5912'/>\n</osm>\n" % nid)
        with pytest.raises(MapError, match='is no object or viewpoint') as e:
            O.load_map_with_observations(mp, str(op))
        assert str(op) in str(e.value) and ':2:' in str(e.value), str(e.value)
    op = tmp_path / 'commented.osm'
    op.write_text("<osm><!-- a note --><?pi x?><node id='-99999' lat='31.17959' lon='121.5911'>"
                  "<tag k='semantic_osmAG:object_name' v='mug'/><tag k='level' v='1'/></node></osm>")
    m = O.load_map_with_observations(mp, str(op))
    assert 'mug' in [n.label for n in m.semantic_nodes.values()]


def test_a_symlinked_observations_file_is_written_through_the_link(files, tmp_path):
    mp, _ = files
    target = tmp_path / 'real.observations.osm'
    link = tmp_path / 'link.observations.osm'
    target.write_bytes(O.EMPTY)
    os.symlink(str(target), str(link))
    ob = O.Observations(mp, str(link))
    assert ob.missed(KETTLE) and ob.write() == ''
    assert os.path.islink(str(link)) and O.MISSED_COUNT.encode() in target.read_bytes()
    to_map = tmp_path / 'to_map.osm'
    os.symlink(mp, str(to_map))
    with pytest.raises(ValueError, match='must not be the map itself'):
        O.Observations(mp, str(to_map))


BAD_OVERLAY = """<?xml version='1.0' encoding='UTF-8'?>
<osm version='0.6'>

  <node id='-999999' lat='abc' lon='121.59'>
    <tag k='semantic_osmAG:object_name' v='cup'/>
  </node>
</osm>
"""


def test_errors_and_warnings_of_observation_nodes_name_the_observations_file_and_line(files):
    """An observation node's bad value is an error at its own line of the observations file (it was the map's line
    1); a warning about an observation node names the file and line in its element; the map's own warnings keep
    the map's lines."""
    mp, op = files
    os.makedirs(os.path.dirname(op))
    with open(op, 'w') as f:
        f.write(BAD_OVERLAY)
    with pytest.raises(MapError) as e:
        O.load_map_with_observations(mp, op)
    assert (e.value.path, e.value.line, e.value.element) == (op, 4, 'node -999999'), str(e.value)
    assert str(e.value) == "%s:4: node -999999: lat 'abc' is not a number" % op
    m = load_map(mp)
    lat, lon = m.origin_lat + 0.01, m.origin_lon + 0.01          # about a kilometre outside the building
    with open(op, 'w') as f:
        f.write(BAD_OVERLAY.replace("lat='abc' lon='121.59'", "lat='%.8f' lon='%.8f'" % (lat, lon)))
    merged = O.load_map_with_observations(mp, op)
    mine = [str(w) for w in merged.warnings if 'node -999999' in w.element]
    assert mine and all(s.startswith('%s:4: node -999999' % op) for s in mine), mine
    assert [str(w) for w in merged.warnings if 'node -999999' not in w.element] == [str(w) for w in m.warnings]


def test_a_sighting_on_a_level_the_map_lacks_is_refused_and_the_miss_is_kept(files):
    mp, op = files
    m = load_map(mp)
    k = m.semantic_nodes[KETTLE]
    stale = ResponseNode(m.areas[k.room].sid, 'kitchen', '1', KETTLE, 'object', 'kettle', k.x, k.y)
    rec = ObservationRecorder(mp, op, 0.5, 'exec')
    rec.missed(stale, 'kettle')
    rec.seen(stale, 'kettle', (k.x, k.y, 0.9), '7', 0.9)
    assert 'sighting not recorded' in rec.last_note and "level '7' is not a level of the map" in rec.last_note
    assert rec.commit() == ''
    n = O.load_map_with_observations(mp, op).semantic_nodes[KETTLE]
    assert n.tags[O.MISSED_COUNT] == '1' and n.level == '1' and n.room == k.room
    with pytest.raises(ValueError, match="level '7' is not a level of the map"):
        O.Observations(mp, op).seen('kettle', k.x, k.y, '7', 0.9, 'exec')
    assert O.unknown_level(m, '1.0') == '' and O.unknown_level(m, '') == ''
    # "1.0" is level 1: recorded as the map spells it, in its room (it was a node in no room)
    rec.seen(stale, 'kettle', (k.x, k.y, 0.9), '1.0', 0.9)
    assert rec.commit() == ''
    n = O.load_map_with_observations(mp, op).semantic_nodes[KETTLE]
    assert n.tags[O.K.LEVEL] == '1' and n.room == k.room and n.tags.get(O.LAST_SEEN)


def test_a_revert_that_cannot_be_written_keeps_no_extra_revision(files, monkeypatch, capsys):
    """The observations directory read-only (a write of the file itself fails): the current version stays, no
    revision of it is added, and ``osmag history --revert`` says so in one line (no bare errno)."""
    import argparse
    import errno
    from osmag_llm.executive import history_cli
    mp, op = files
    ob = O.Observations(mp, op)
    for _ in range(2):
        ob.missed(KETTLE)
        assert ob.write() == ''
    before, revs = open(op, 'rb').read(), O.revisions(op)
    real = O.write_atomic

    def read_only(path, data):
        if os.path.dirname(path) == os.path.dirname(op):
            raise OSError(errno.EROFS, os.strerror(errno.EROFS), path)
        return real(path, data)
    monkeypatch.setattr(O, 'write_atomic', read_only)
    rc = history_cli.cmd_history(argparse.Namespace(map=mp, observations=op, revert=1))
    err = capsys.readouterr().err
    assert rc == 1 and err.count('\n') == 1 and 'cannot revert' in err and 'Read-only file system' in err, err
    assert '[Errno' not in err and 'the current version is unchanged' in err
    assert open(op, 'rb').read() == before and O.revisions(op) == revs


def test_overlay_ids_revisions_and_reverts_that_do_not_fit_are_refused(files, tmp_path):
    """Two observations of one node, a revert onto the map itself or of a revision the map no longer loads with
    (its node is now an area vertex): refused, nothing changed.  An id with a space is named in the observations
    file.  Revisions are NNNN.osm files only.  A 20,000-node overlay merges in linear time (it took 28 s)."""
    import time
    mp, op = files
    os.makedirs(os.path.dirname(op))
    node = "<node id='%s' lat='%s' lon='121.5911'><tag k='semantic_osmAG:object_name' v='mug'/></node>\n"
    with open(op, 'w') as f:
        f.write("<osm>\n" + node % ('-99999', '31.17959') + node % ('-99999', '31.17960') + "</osm>\n")
    with pytest.raises(MapError) as e:
        O.load_map_with_observations(mp, op)
    assert (e.value.path, e.value.line) == (op, 3) and 'duplicate node id' in str(e.value)
    with open(op, 'w') as f:
        f.write("<osm>\n" + node % (' -7', 'abc') + "</osm>\n")
    with pytest.raises(MapError) as e:
        O.load_map_with_observations(mp, op)
    assert (e.value.path, e.value.line) == (op, 2), str(e.value)
    # a revision whose node is a vertex of the map now (-1001: the building's outline)
    os.remove(op)
    ob = O.Observations(mp, op)
    ob.missed(KETTLE)
    assert ob.write() == ''
    ob.missed(KETTLE)
    assert ob.write() == ''
    rev1 = O.revisions(op)[0][1]
    good = open(rev1, 'rb').read()
    with open(rev1, 'w') as f:
        f.write("<osm>\n" + node % ('-1001', '31.17959') + "</osm>\n")
    before = open(op, 'rb').read()
    with pytest.raises(MapError, match='revision 1 does not fit the map'):
        O.revert(op, 1, mp)
    assert open(op, 'rb').read() == before and len(O.revisions(op)) == 1
    with open(rev1, 'wb') as f:
        f.write(good)
    with pytest.raises(ValueError, match='must not be the map itself'):
        O.revert(mp, 1, mp)
    assert O.revert(op, 1, mp) == rev1
    # loose names are no revisions
    d = O.history_dir(op)
    os.makedirs(os.path.join(d, '0009.osm'))
    shutil.copy(rev1, os.path.join(d, '1.osm'))
    assert [n for n, _ in O.revisions(op)] == [1, 2]
    # linear merge
    m = load_map(mp)
    lat = [m.origin_lat + 1e-6 * i for i in range(20000)]
    with open(op, 'w') as f:
        f.write("<osm>\n" + ''.join(node % (str(-500000 - i), '%.8f' % lat[i]) for i in range(20000)) + "</osm>\n")
    t = time.monotonic()
    merged = O.load_map_with_observations(mp, op)
    assert time.monotonic() - t < 15.0 and len(merged.semantic_nodes) == len(m.semantic_nodes) + 20000
