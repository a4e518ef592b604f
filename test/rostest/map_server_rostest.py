#!/usr/bin/env python3
"""rostest of osmag_map_server on test/data/render/two_levels.osm (see its make_fixtures.py for the geometry):
static_map size / origin / cells, identical to the osmag_render CLI; latched osmag/map, osmag/current_level,
osmag/closed_passages, osmag/markers; set_level republishes; set_passage_state shuts and opens a door; reload of a
bad file keeps the previous map and returns the error; the static tf map -> osmag from ~map_to_osmag."""
import math
import os
import subprocess
import tempfile
import threading
import unittest

import rospy
import rostest

PKG = 'osmag_llm'
NODE = '/osmag_map_server'


def cell(grid, x, y):
    info = grid.info
    i = int(math.floor((x - info.origin.position.x) / info.resolution))
    j = int(math.floor((y - info.origin.position.y) / info.resolution))
    assert 0 <= i < info.width and 0 <= j < info.height, (x, y)
    return grid.data[j * info.width + i]


def read_map_server(yaml_path):
    """(width, height, resolution, origin_x, origin_y, data bottom row first) of a map_server PGM + YAML pair."""
    meta = {}
    with open(yaml_path) as f:
        for line in f:
            if ':' in line:
                k, v = line.split(':', 1)
                meta[k.strip()] = v.strip()
    origin = [float(t) for t in meta['origin'].strip('[]').split(',')]
    with open(os.path.join(os.path.dirname(yaml_path), meta['image']), 'rb') as f:
        raw = f.read()
    fields, pos = [], 0
    while len(fields) < 4:
        while raw[pos:pos + 1].isspace():
            pos += 1
        if raw[pos:pos + 1] == b'#':
            pos = raw.index(b'\n', pos) + 1
            continue
        end = pos
        while not raw[end:end + 1].isspace():
            end += 1
        fields.append(raw[pos:end])
        pos = end
    pos += 1
    w, h = int(fields[1]), int(fields[2])
    pix = raw[pos:pos + w * h]
    data = []
    for j in range(h):
        row = pix[(h - 1 - j) * w:(h - j) * w]
        for v in row:
            occ = (255 - v) / 255.0
            data.append(100 if occ > 0.65 else (0 if occ < 0.196 else -1))
    return w, h, float(meta['resolution']), origin[0], origin[1], data


class Latest(object):
    """Keeps the messages of a topic; wait_for(pred) returns the first one that satisfies pred."""

    def __init__(self, topic, cls):
        self.msgs = []
        self.cv = threading.Condition()
        self.sub = rospy.Subscriber(topic, cls, self._cb)

    def _cb(self, msg):
        with self.cv:
            self.msgs.append(msg)
            self.cv.notify_all()

    def wait_for(self, pred=lambda m: True, timeout=20.0, start=0):
        deadline = rospy.get_time() + timeout
        with self.cv:
            while not rospy.is_shutdown():
                for m in self.msgs[start:]:
                    if pred(m):
                        return m
                left = deadline - rospy.get_time()
                if left <= 0:
                    return None
                self.cv.wait(min(left, 0.2))
        return None


class MapServerTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        from nav_msgs.srv import GetMap
        from osmag_llm.srv import SetLevel, SetPassageState
        from std_srvs.srv import Trigger
        for s in ('osmag/static_map', 'osmag/set_level', 'osmag/set_passage_state', 'osmag/reload'):
            rospy.wait_for_service(s, timeout=60.0)
        cls.get_map = rospy.ServiceProxy('osmag/static_map', GetMap)
        cls.set_level = rospy.ServiceProxy('osmag/set_level', SetLevel)
        cls.set_passage = rospy.ServiceProxy('osmag/set_passage_state', SetPassageState)
        cls.reload = rospy.ServiceProxy('osmag/reload', Trigger)
        cls.fixture = rospy.get_param('~fixture')
        cls.broken = rospy.get_param('~broken')

    def setUp(self):
        self.assertTrue(self.set_level('1').success)
        for p in ('D1', 'D2'):
            self.assertTrue(self.set_passage(p, False).success)

    def test_static_map_size_origin_cells(self):
        g = self.get_map().map
        self.assertEqual(g.header.frame_id, 'osmag')
        self.assertEqual((g.info.width, g.info.height), (221, 81))
        self.assertAlmostEqual(g.info.resolution, 0.05, places=6)
        self.assertAlmostEqual(g.info.origin.position.x, -0.5, places=6)
        self.assertAlmostEqual(g.info.origin.position.y, -0.5, places=6)
        self.assertAlmostEqual(g.info.origin.orientation.w, 1.0)
        self.assertEqual(cell(g, -0.3, -0.3), -1, 'outside every area: unknown')
        self.assertEqual(cell(g, 3.0, 2.5), 0, 'inside west')
        self.assertEqual(cell(g, 6.0, 1.5), 0, 'inside east')
        self.assertEqual(cell(g, 1.5, 1.5), 100, 'the table')
        self.assertEqual(cell(g, 4.0, 0.5), 100, 'wall west / east')
        self.assertEqual(cell(g, 4.04, 2.5), 100, 'wall west / east')
        self.assertEqual(cell(g, 4.0, 1.47), 0, 'door D1')
        self.assertEqual(cell(g, 0.0, 1.5), 100, 'outer wall')
        self.assertEqual(cell(g, 9.0, 1.5), -1, 'office is on level 2 only')
        counts = {v: g.data.count(v) for v in (-1, 0, 100)}
        self.assertEqual(sum(counts.values()), 221 * 81)

    def test_static_map_equals_the_cli(self):
        import roslib.packages
        exe = roslib.packages.find_node(PKG, 'osmag_render')
        self.assertTrue(exe, 'osmag_render not found')
        out = os.path.join(tempfile.mkdtemp(), 'lvl1')
        subprocess.check_call([exe[0], self.fixture, '--level', '1', '--out', out], stdout=subprocess.DEVNULL)
        w, h, r, ox, oy, data = read_map_server(out + '.yaml')
        g = self.get_map().map
        self.assertEqual((w, h), (g.info.width, g.info.height))
        self.assertAlmostEqual(ox, g.info.origin.position.x, places=6)
        self.assertAlmostEqual(oy, g.info.origin.position.y, places=6)
        self.assertTrue(list(g.data) == data, 'osmag/static_map differs from osmag_render --level 1')

    def test_latched_topics(self):
        from nav_msgs.msg import OccupancyGrid
        from osmag_llm.msg import ClosedPassages
        from std_msgs.msg import String
        from visualization_msgs.msg import MarkerArray
        grid = Latest('osmag/map', OccupancyGrid).wait_for()
        self.assertIsNotNone(grid, 'nothing latched on osmag/map')
        self.assertTrue(grid.data == self.get_map().map.data, 'osmag/map differs from osmag/static_map')
        level = Latest('osmag/current_level', String).wait_for()
        self.assertEqual(level.data, '1')
        closed = Latest('osmag/closed_passages', ClosedPassages).wait_for()
        self.assertEqual(list(closed.ids), [])
        self.assertTrue(closed.osmag_file.endswith('two_levels.osm'))
        markers = Latest('osmag/markers', MarkerArray).wait_for()
        self.assertIsNotNone(markers)
        self.assertEqual(markers.markers[0].action, 3, 'first a DELETEALL')
        ns = set(m.ns for m in markers.markers[1:])
        for want in ('areas/room', 'area_names', 'passages/open', 'objects', 'object_labels'):
            self.assertIn(want, ns)
        self.assertNotIn('viewpoints', ns, 'the viewpoint is on level 2')
        names = set(m.text for m in markers.markers if m.ns == 'area_names')
        self.assertEqual(names, {'west', 'east'})
        labels = [m.text for m in markers.markers if m.ns == 'object_labels']
        self.assertEqual(len(labels), 1)
        self.assertTrue(labels[0].endswith(' cup') and labels[0].startswith('o'), labels[0])
        self.assertTrue(all(m.header.frame_id == 'osmag' for m in markers.markers))

    def test_level_switch_republishes(self):
        from nav_msgs.msg import OccupancyGrid
        from std_msgs.msg import String
        from visualization_msgs.msg import MarkerArray
        grids = Latest('osmag/map', OccupancyGrid)
        levels = Latest('osmag/current_level', String)
        markers = Latest('osmag/markers', MarkerArray)
        self.assertIsNotNone(grids.wait_for())
        n = len(grids.msgs)
        res = self.set_level('2')
        self.assertTrue(res.success, res.message)
        self.assertEqual(list(res.levels), ['1', '2'])
        self.assertIsNotNone(levels.wait_for(lambda m: m.data == '2'))
        g = grids.wait_for(lambda m: cell(m, 9.0, 1.5) == 0, start=n)
        self.assertIsNotNone(g, 'no level-2 grid republished on osmag/map')
        self.assertEqual(cell(g, 4.0, 0.5), 0, 'no wall at x = 4 on level 2')
        self.assertEqual(cell(g, 8.02, 0.5), 100)
        self.assertEqual(cell(g, 8.02, 1.5), 0, 'door D2')
        self.assertEqual((g.info.width, g.info.height), (221, 81), 'every level gets the same grid')
        self.assertTrue(self.get_map().map.data == g.data, 'static_map is not the republished grid')
        m = markers.wait_for(lambda a: any(x.ns == 'viewpoints' for x in a.markers))
        self.assertIsNotNone(m)
        self.assertEqual(set(x.text for x in m.markers if x.ns == 'area_names'), {'hall', 'office'})
        self.assertFalse(any(x.ns == 'objects' for x in m.markers))
        # "1.0" is level "1"; an unknown level changes nothing
        bad = self.set_level('7')
        self.assertFalse(bad.success)
        self.assertIn('levels: 1;2', bad.message)
        self.assertEqual(cell(self.get_map().map, 9.0, 1.5), 0, 'still level 2')
        n = len(levels.msgs)
        self.assertTrue(self.set_level('1.0').success)
        self.assertIsNotNone(levels.wait_for(lambda m: m.data == '1', start=n), 'level "1.0" is level "1"')
        self.assertEqual(cell(self.get_map().map, 9.0, 1.5), -1)

    def test_passage_close_and_open(self):
        from osmag_llm.msg import ClosedPassages
        closed = Latest('osmag/closed_passages', ClosedPassages)
        res = self.set_passage('D1', True)
        self.assertTrue(res.success, res.message)
        self.assertEqual(len(res.closed_passages), 1)
        door_id = res.closed_passages[0]
        self.assertIsNotNone(closed.wait_for(lambda m: list(m.ids) == [door_id]))
        g = self.get_map().map
        for y in (1.1, 1.47, 1.85):
            self.assertEqual(cell(g, 4.0, y), 100, 'door D1 shut at y %.2f' % y)
        res = self.set_passage(door_id, False)  # by id this time
        self.assertTrue(res.success)
        self.assertEqual(list(res.closed_passages), [])
        self.assertEqual(cell(self.get_map().map, 4.0, 1.47), 0)
        res = self.set_passage('no such door', True)
        self.assertFalse(res.success)
        self.assertIn('no passage', res.message)

    def test_reload_bad_file_keeps_map(self):
        before = self.get_map().map
        rospy.set_param(NODE + '/osmag_file', self.broken)
        try:
            res = self.reload()
            self.assertFalse(res.success)
            self.assertIn('broken.osm', res.message)
            self.assertIn('kept', res.message)
            after = self.get_map().map
            self.assertTrue(after.data == before.data, 'the previous map is not kept')
            self.assertEqual(after.info.width, before.info.width)
        finally:
            rospy.set_param(NODE + '/osmag_file', self.fixture)
        res = self.reload()
        self.assertTrue(res.success, res.message)
        self.assertTrue(self.get_map().map.data == before.data)

    def test_static_tf_map_to_osmag(self):
        import tf2_ros
        from geometry_msgs.msg import PointStamped
        import tf2_geometry_msgs  # noqa: F401  (registers PointStamped)
        buf = tf2_ros.Buffer()
        tf2_ros.TransformListener(buf)
        t = buf.lookup_transform('map', 'osmag', rospy.Time(0), rospy.Duration(20.0))
        self.assertEqual(t.child_frame_id, 'osmag')
        # p_osmag = R(0.5) p_map + (1, 2): the osmag point (1, 2) is the map origin
        p = PointStamped()
        p.header.frame_id = 'osmag'
        p.point.x, p.point.y = 1.0, 2.0
        q = buf.transform(p, 'map', rospy.Duration(5.0))
        self.assertAlmostEqual(q.point.x, 0.0, places=6)
        self.assertAlmostEqual(q.point.y, 0.0, places=6)
        p.point.x, p.point.y = 1.0 + math.cos(0.5), 2.0 + math.sin(0.5)
        q = buf.transform(p, 'map', rospy.Duration(5.0))
        self.assertAlmostEqual(q.point.x, 1.0, places=6)
        self.assertAlmostEqual(q.point.y, 0.0, places=6)


if __name__ == '__main__':
    rospy.init_node('map_server_rostest')
    rostest.rosrun(PKG, 'map_server_rostest', MapServerTest)
