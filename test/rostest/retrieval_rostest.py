#!/usr/bin/env python3
"""rostest of retrieval_server (test/rostest/retrieval.test)."""
import os
import subprocess
import sys
import threading
import unittest

import rospkg
import rospy
import rostest

PKG = 'osmag_llm'


class RetrievalServerTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node('retrieval_rostest')
        rospy.wait_for_service('retrieve_nodes', timeout=90.0)

    def _call(self, query, mode='', max_rooms=0, max_nodes=0, **kw):
        from osmag_llm.srv import RetrieveNodes
        return rospy.ServiceProxy('retrieve_nodes', RetrieveNodes)(query=query, mode=mode, max_rooms=max_rooms,
                                                                   max_nodes_per_room=max_nodes, **kw)

    def test_request_context_notes_and_timeout(self):
        from osmag_llm.srv import RetrieveNodesResponse
        first = self._call('coffee machine').nodes[0]
        r = self._call('coffee machine', exclude_node_ids=[first.node_id], robot_level='1', timeout_s=5.0)
        self.assertEqual(r.outcome, RetrieveNodesResponse.SUCCESS, r.message)
        self.assertNotIn(first.node_id, [n.node_id for n in r.nodes])
        r = self._call('mug in the atrium')
        self.assertTrue(any('atrium' in n for n in r.notes), r.notes)
        r = self._call('sink upstairs', robot_level='1')
        self.assertEqual(r.nodes[0].level.split(';')[0], '2')
        r = self._call('sofa', timeout_s=-1.0)
        self.assertEqual(r.outcome, RetrieveNodesResponse.BAD_QUERY)
        self.assertIn('timeout_s', r.message)

    def test_answers_static_query(self):
        from osmag_llm.msg import ResponseNode
        from osmag_llm.srv import RetrieveNodesResponse
        r = self._call('coffee machine')
        self.assertEqual(r.outcome, RetrieveNodesResponse.SUCCESS, r.message)
        self.assertEqual(r.backend, 'offline')
        self.assertFalse(r.fallback_used)
        self.assertTrue(r.nodes)
        first = r.nodes[0]
        self.assertEqual(first.room_name, 'kitchen')
        self.assertEqual(first.label, 'coffee machine')
        self.assertEqual(first.kind, ResponseNode.OBJECT)
        self.assertEqual(first.position.header.frame_id, 'osmag')
        self.assertEqual(first.level, '1')
        self.assertEqual([n.rank for n in r.nodes], list(range(1, len(r.nodes) + 1)))
        self.assertLessEqual(len(set(n.room_id for n in r.nodes)), 3)

    def test_constraints_and_limits(self):
        r = self._call('chair in the meeting room on floor 2', max_rooms=1, max_nodes=2)
        self.assertEqual(r.outcome, 0, r.message)
        self.assertEqual(set(n.room_name for n in r.nodes), {'small meeting room'})
        self.assertLessEqual(len(r.nodes), 2)

    def test_room_without_nodes_is_returned_as_room(self):
        from osmag_llm.msg import ResponseNode
        r = self._call('server racks in the server room', max_rooms=1)
        self.assertEqual(r.outcome, 0, r.message)
        self.assertEqual(r.nodes[0].kind, ResponseNode.ROOM)
        self.assertEqual(r.nodes[0].node_id, r.nodes[0].room_id)

    def test_bad_query(self):
        from osmag_llm.srv import RetrieveNodesResponse
        r = self._call('   ')
        self.assertEqual(r.outcome, RetrieveNodesResponse.BAD_QUERY)
        self.assertIn('empty', r.message)
        r = self._call('sofa', mode='three_stage')
        self.assertEqual(r.outcome, RetrieveNodesResponse.BAD_QUERY)
        self.assertIn('mode', r.message)

    def test_markers_published(self):
        from visualization_msgs.msg import MarkerArray
        got = []
        ev = threading.Event()

        def cb(msg):  # the topic is latched: the previous answer's markers may arrive first
            if any('sofa' in m.text for m in msg.markers if m.text):
                got.append(msg)
                ev.set()
        sub = rospy.Subscriber('retrieval_server/answer_markers', MarkerArray, cb)
        try:
            self._call('sofa')
            self.assertTrue(ev.wait(20.0), 'no MarkerArray on retrieval_server/answer_markers')
            texts = [m.text for m in got[-1].markers if m.text]
            self.assertTrue(any('sofa' in t for t in texts), texts)
        finally:
            sub.unregister()

    def test_bad_map_exits_with_one_clear_line(self):
        script = os.path.join(rospkg.RosPack().get_path(PKG), 'scripts', 'retrieval_server')
        # ~osmag_file, and ~map_file: its deprecated alias (read, with a warning)
        for param in ('osmag_file', 'map_file'):
            p = subprocess.run([sys.executable, script, '__name:=bad_retrieval_server_' + param,
                                '_%s:=/nonexistent/missing_map.osm' % param, '_cache_dir:=none'],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=60, universal_newlines=True)
            self.assertNotEqual(p.returncode, 0)
            out = p.stdout + p.stderr
            self.assertNotIn('Traceback', out)
            lines = [ln for ln in out.splitlines() if 'FATAL' in ln or 'ERROR' in ln]
            self.assertEqual(len(lines), 1, out)
            self.assertIn('missing_map.osm', lines[0])
            self.assertIn('~osmag_file', lines[0])
            self.assertEqual(param == 'map_file', '~map_file is deprecated' in out, out)


if __name__ == '__main__':
    rostest.rosrun(PKG, 'retrieval_rostest', RetrievalServerTest, sys.argv)
