#!/usr/bin/env python3
"""rostest (rviz_topics.test): rviz/osmag.rviz against the running simulated stack (sim_demo.launch).

Cases: every enabled display topic is published with the display's message type (a display on a topic nobody
publishes says "Status OK" in rviz and shows nothing); every tool topic has a subscriber; every text marker shown
(display enabled, namespace not hidden) is >= ~min_text_px at the default view; search_monitor's text markers show
the query, the ranked answer with names, the reasoning and the step of a search.

Displays of nodes this launch left out (navigator:=false, map_server:=false when they are not built) are skipped
with the reason.
"""
import sys
import threading
import time
import unittest

import rosgraph
import rospy

PKG = 'osmag_llm'
NAME = 'rviz_topics_rostest'
# display topic -> the node that publishes it when it was launched (for the skip message)
OPTIONAL = {'/osmag/map': 'map_server', '/osmag/markers': 'map_server', '/osmag_navigator/plan': 'navigator'}
QUERY = 'find the measuring cup'
GOAL_XY = (20.0, 10.0)     # a clicked 2D Nav Goal in the corridor, away from the start


class RvizTopics(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        from osmag_llm.monitoring.rviz_config import load_rviz_config
        rospy.init_node(NAME)
        cls.cfg = load_rviz_config(rospy.get_param('~rviz_config'))
        cls.min_px = float(rospy.get_param('~min_text_px', 12.0))
        cls.launched = {'navigator': bool(rospy.get_param('~navigator_launched', True)),
                        'map_server': bool(rospy.get_param('~map_server_launched', True))}
        cls.scale = cls.cfg.pixels_per_metre()

    def expected_topics(self):
        out = []
        for d in self.cfg.topic_displays():
            who = OPTIONAL.get(d.topic)
            if who and not self.launched[who]:
                print('[%s] display %r (%s): skipped, %s not launched' % (NAME, d.name, d.topic, who))
                continue
            out.append(d)
        return out

    def test_a_every_display_topic_is_published_with_its_type(self):
        wanted = self.expected_topics()
        self.assertGreater(len(wanted), 5)
        deadline = time.time() + 60.0
        missing = []
        while time.time() < deadline:
            published = dict(rospy.get_published_topics())
            missing = ['%s %r: %s (%s) %s' % (d.cls, d.name, d.topic, d.msg_type,
                                              'published as %s' % published[d.topic] if d.topic in published
                                              else 'has no publisher')
                       for d in wanted if published.get(d.topic) != d.msg_type]
            if not missing:
                break
            time.sleep(1.0)
        self.assertEqual(missing, [], 'displays without a matching publisher:\n  ' + '\n  '.join(missing))

    def test_b_every_tool_topic_has_a_subscriber(self):
        master = rosgraph.Master(NAME)
        deadline = time.time() + 30.0
        bad = []
        while time.time() < deadline:
            _, subs, _ = master.getSystemState()
            subscribed = dict((t, n) for t, n in subs)
            types = dict(master.getTopicTypes())
            bad = []
            for t in self.cfg.tools():
                if not subscribed.get(t['topic']):
                    bad.append('%s: nothing subscribes %s' % (t['class'], t['topic']))
                elif types.get(t['topic']) not in (None, t['msg_type']):
                    bad.append('%s: %s is %s, the tool sends %s' % (t['class'], t['topic'], types[t['topic']],
                                                                    t['msg_type']))
            if not bad:
                break
            time.sleep(1.0)
        self.assertEqual(bad, [], '\n  '.join(bad))

    def _collect(self, topics, seconds, until=None):
        """topic -> {(ns, id): marker} of the MarkerArrays received within ``seconds`` (DELETEALL honoured)."""
        from visualization_msgs.msg import Marker, MarkerArray
        got = dict((t, {}) for t in topics)
        lock = threading.Lock()

        def cb(msg, topic):
            with lock:
                for m in msg.markers:
                    if m.action == Marker.DELETEALL:
                        got[topic].clear()
                    elif m.action == Marker.DELETE:
                        got[topic].pop((m.ns, m.id), None)
                    else:
                        got[topic][(m.ns, m.id)] = m
        subs = [rospy.Subscriber(t, MarkerArray, cb, callback_args=t, queue_size=50) for t in topics]
        deadline = time.time() + seconds
        while time.time() < deadline:
            with lock:
                if until is not None and until(got):
                    break
            time.sleep(0.2)
        for s in subs:
            s.unregister()
        with lock:
            return dict((t, dict(v)) for t, v in got.items())

    def _texts(self, markers):
        from visualization_msgs.msg import Marker
        return [m.text for m in markers.values() if m.type == Marker.TEXT_VIEW_FACING]

    def test_c_monitor_shows_query_answer_reasoning_and_step_and_every_text_is_readable(self):
        import actionlib
        from visualization_msgs.msg import Marker
        from osmag_llm.msg import FindObjectAction, FindObjectGoal
        client = actionlib.SimpleActionClient('find_object', FindObjectAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(60.0)), 'find_object did not come up')
        mon = '/search_monitor/text_markers'
        before = self._collect([mon], 10.0, until=lambda g: bool(g[mon]))[mon]
        self.assertTrue(any('waiting for a find_object goal' in t for t in self._texts(before)), before)
        client.send_goal(FindObjectGoal(query=QUERY))

        def monitor_has_step(g):
            ns = set(k[0] for k in g[mon])
            return {'query', 'answer', 'reasoning', 'step'} <= ns
        topics = [d.topic for d in self.cfg.topic_displays() if d.msg_type == 'visualization_msgs/MarkerArray']
        got = self._collect(topics, 60.0, until=monitor_has_step)
        client.cancel_all_goals()
        client.wait_for_result(rospy.Duration(20.0))
        shown = got[mon]
        by_ns = {}
        for (ns, _), m in shown.items():
            by_ns.setdefault(ns, []).append(m.text)
        self.assertIn('query', by_ns, 'no query line: %s' % sorted(by_ns))
        self.assertIn(QUERY, by_ns['query'][0])
        self.assertIn('answer', by_ns, 'no answer lines: %s' % sorted(by_ns))
        self.assertTrue(any('Kitchen' in t or 'kitchen' in t for t in by_ns['answer']), by_ns['answer'])
        self.assertTrue(any(t.startswith('reasoning') for t in by_ns.get('reasoning', [])), by_ns)
        self.assertTrue(any(t.startswith('step:') or t.startswith('done:') for t in by_ns.get('step', [])), by_ns)
        self.assertIn('answer_labels', by_ns)
        # every text that rviz shows at the default view is readable
        small = []
        count = 0
        for topic, markers in got.items():
            d = self.cfg.display_for(topic)
            for (ns, mid), m in markers.items():
                if m.type != Marker.TEXT_VIEW_FACING or not d.shows_namespace(ns):
                    continue
                count += 1
                px = m.scale.z * self.scale
                if px < self.min_px:
                    small.append('%s %s/%d %r: %.3f m = %.1f px' % (topic, ns, mid, m.text[:30], m.scale.z, px))
        self.assertGreater(count, 10)
        self.assertEqual(small, [], 'text markers under %.0f px at %.0f px/m:\n  ' % (self.min_px, self.scale)
                         + '\n  '.join(small))

    def test_d_a_clicked_nav_goal_ends_the_search_with_operator_goal(self):
        """rviz's 2D Nav Goal during a search: PREEMPTED with "operator goal" (no tug-of-war)."""
        import actionlib
        from actionlib_msgs.msg import GoalStatus
        from geometry_msgs.msg import PoseStamped
        from osmag_llm.msg import FindObjectAction, FindObjectGoal, FindObjectResult
        tool = [t for t in self.cfg.tools() if t['class'] == 'rviz/SetGoal']
        self.assertEqual(len(tool), 1)
        client = actionlib.SimpleActionClient('find_object', FindObjectAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(60.0)))
        pub = rospy.Publisher(tool[0]['topic'], PoseStamped, queue_size=1, latch=True)
        fb = []
        client.send_goal(FindObjectGoal(query='kettle'), feedback_cb=fb.append)
        deadline = time.time() + 40.0
        while time.time() < deadline and not any(f.state == 'NAVIGATING' for f in fb):
            time.sleep(0.2)
        self.assertTrue(any(f.state == 'NAVIGATING' for f in fb), 'the search never started driving')
        goal = PoseStamped()
        goal.header.frame_id, goal.header.stamp = 'map', rospy.Time.now()
        goal.pose.position.x, goal.pose.position.y, goal.pose.orientation.w = GOAL_XY[0], GOAL_XY[1], 1.0
        pub.publish(goal)
        self.assertTrue(client.wait_for_result(rospy.Duration(30.0)), 'the search did not end after the goal')
        r = client.get_result()
        self.assertEqual(client.get_state(), GoalStatus.PREEMPTED)
        self.assertEqual(r.outcome, FindObjectResult.PREEMPTED, r.message)
        self.assertIn('operator goal', r.message)
        if not self.launched['navigator']:
            print('[%s] the stand-in move_base does not take %s: not checking the drive' % (NAME, tool[0]['topic']))
            return
        # osmag_navigator (as move_base) drives to the clicked goal
        import tf2_ros
        buf = tf2_ros.Buffer()
        tf2_ros.TransformListener(buf)

        def dist():
            t = buf.lookup_transform('map', 'base_link', rospy.Time(0), rospy.Duration(5.0)).transform.translation
            return ((t.x - GOAL_XY[0]) ** 2 + (t.y - GOAL_XY[1]) ** 2) ** 0.5
        d0 = dist()
        self.assertGreater(d0, 2.0)
        deadline = time.time() + 30.0
        while time.time() < deadline and dist() > 0.5 * d0:
            time.sleep(0.5)
        self.assertLess(dist(), 0.5 * d0, 'the robot does not drive to the clicked goal (%.1f m away)' % d0)


if __name__ == '__main__':
    import rostest
    rostest.rosrun(PKG, NAME, RvizTopics, sys.argv)
