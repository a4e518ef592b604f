#!/usr/bin/env python3
"""rostest of osmag_map_server on the demo map, with the Python map model (osmag_llm.map) as the reference:
the grid covers the whole-map box + 0.5 m on cell boundaries that are multiples of 0.05 m, every room interior and
every open passage midpoint of the current level is free, every closed one (~closed_passages D1-05) is lethal,
every level republishes grid, level and markers, and the semantic markers are those of the level."""
import math
import threading
import unittest

import rospy
import rostest

PKG = 'osmag_llm'


def cell(grid, x, y):
    info = grid.info
    i = int(math.floor((x - info.origin.position.x) / info.resolution))
    j = int(math.floor((y - info.origin.position.y) / info.resolution))
    return grid.data[j * info.width + i]


class Collector(object):
    def __init__(self, topic, cls):
        self.msgs = []
        self.cv = threading.Condition()
        rospy.Subscriber(topic, cls, self._cb)

    def _cb(self, m):
        with self.cv:
            self.msgs.append(m)
            self.cv.notify_all()

    def wait_for(self, pred, start=0, timeout=20.0):
        end = rospy.get_time() + timeout
        with self.cv:
            while rospy.get_time() < end and not rospy.is_shutdown():
                for m in self.msgs[start:]:
                    if pred(m):
                        return m
                self.cv.wait(0.2)
        return None


class MapServerLevelsTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        from nav_msgs.srv import GetMap
        from osmag_llm.srv import SetLevel
        from osmag_llm.map import load_map
        rospy.wait_for_service('osmag/static_map', timeout=60.0)
        cls.get_map = rospy.ServiceProxy('osmag/static_map', GetMap)
        cls.set_level = rospy.ServiceProxy('osmag/set_level', SetLevel)
        cls.model = load_map(rospy.get_param('~osmag_file'))

    def test_size_and_origin(self):
        g = self.get_map().map
        x0, y0, x1, y1 = self.model.bbox()
        r = 0.05
        i0, j0 = math.floor((x0 - 0.5) / r), math.floor((y0 - 0.5) / r)
        i1, j1 = math.ceil((x1 + 0.5) / r), math.ceil((y1 + 0.5) / r)
        self.assertEqual(g.info.width, i1 - i0)
        self.assertEqual(g.info.height, j1 - j0)
        self.assertAlmostEqual(g.info.origin.position.x, i0 * r, places=6)
        self.assertAlmostEqual(g.info.origin.position.y, j0 * r, places=6)
        self.assertAlmostEqual(g.info.resolution, r, places=6)
        self.assertEqual(len(g.data), g.info.width * g.info.height)

    def test_every_level_cells_and_republish(self):
        from nav_msgs.msg import OccupancyGrid
        from std_msgs.msg import String
        from visualization_msgs.msg import MarkerArray
        from osmag_llm.map.geometry import interior_point
        grids = Collector('osmag/map', OccupancyGrid)
        levels = Collector('osmag/current_level', String)
        markers = Collector('osmag/markers', MarkerArray)
        self.assertEqual(self.model.levels(), ['1', '2'])
        # the latched messages of the start first (they may arrive after the subscription returns)
        for c in (grids, levels, markers):
            self.assertIsNotNone(c.wait_for(lambda m: True), 'nothing latched')
        for level in reversed(self.model.levels()):  # "2" first: the server starts on "1"
            n_g, n_l, n_m = len(grids.msgs), len(levels.msgs), len(markers.msgs)
            res = self.set_level(level)
            self.assertTrue(res.success, res.message)
            self.assertIsNotNone(levels.wait_for(lambda m: m.data == level, n_l), 'osmag/current_level ' + level)
            want = self.get_map().map
            g = grids.wait_for(lambda m: m.data == want.data, n_g)
            self.assertIsNotNone(g, 'no grid of level %s republished on osmag/map' % level)
            for a in self.model.areas_on_level(level):
                if a.is_structure:
                    continue
                x, y = interior_point(a.polygon)
                self.assertEqual(cell(g, x, y), 0, 'level %s: %s interior (%.2f, %.2f)' % (level, a.name, x, y))
            checked = 0
            for p in self.model.passages_on_level(level):
                x, y = p.midpoint
                want = 100 if p.name == 'D1-05' else 0
                self.assertEqual(cell(g, x, y), want, 'level %s passage %s' % (level, p.name))
                checked += 1
            self.assertGreater(checked, 10)
            self.assertEqual(cell(g, self.model.bbox()[0] - 0.3, self.model.bbox()[1] - 0.3), -1)
            m = markers.wait_for(lambda m: True, n_m)
            self.assertIsNotNone(m, 'no markers republished for level ' + level)
            objects = [x for x in m.markers if x.ns == 'objects']
            views = [x for x in m.markers if x.ns == 'viewpoints']
            want_o = [s for s in self.model.semantic_nodes.values() if s.level == level and s.kind == 'object']
            want_v = [s for s in self.model.semantic_nodes.values() if s.level == level and s.kind == 'viewpoint']
            self.assertEqual(len(objects), len(want_o), 'level ' + level)
            self.assertEqual(len(views), len(want_v), 'level ' + level)
            labels = set(x.text for x in m.markers if x.ns in ('object_labels', 'viewpoint_labels'))
            for s in want_o + want_v:
                self.assertTrue(any(t.startswith(s.sid + ' ') for t in labels), s.sid)
            closed = [x for x in m.markers if x.ns == 'passages/closed']
            self.assertEqual(len(closed), 1 if level == '1' else 0)


if __name__ == '__main__':
    rospy.init_node('map_server_levels_rostest')
    rostest.rosrun(PKG, 'map_server_levels_rostest', MapServerLevelsTest)
