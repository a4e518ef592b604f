#!/usr/bin/env python3
"""Key-leak rostest (key_leak.test): the sentinel key must appear in no log, cache file, parameter or response."""
import os
import sys
import unittest

import rospkg
import rospy
import rostest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from key_leak_fake_llm import SENTINEL  # noqa: E402

PKG = 'osmag_llm'


def files_under(root):
    for dp, _, fn in os.walk(root):
        for f in fn:
            yield os.path.join(dp, f)


def holders(paths):
    out = []
    needle = SENTINEL.encode()
    for p in paths:
        try:
            with open(p, 'rb') as f:
                if needle in f.read():
                    out.append(p)
        except OSError:
            pass
    return out


class KeyLeakTest(unittest.TestCase):

    def test_key_stays_out_of_logs_caches_params_and_answers(self):
        rospy.init_node('key_leak_rostest')
        rospy.wait_for_service('retrieve_nodes', timeout=90.0)
        deadline = rospy.Time.now() + rospy.Duration(30.0)
        while not rospy.get_param('/fake_llm/ready', False) and rospy.Time.now() < deadline:
            rospy.sleep(0.1)
        from osmag_llm.srv import RetrieveNodes
        call = rospy.ServiceProxy('retrieve_nodes', RetrieveNodes)
        texts = []
        for q in ('where is the fridge', 'a kettle'):
            r = call(query=q)
            texts += [r.message, r.reasoning, r.backend] + list(r.notes) + [n.label for n in r.nodes]
        deadline = rospy.Time.now() + rospy.Duration(10.0)
        while not rospy.get_param('/fake_llm/got_key', False) and rospy.Time.now() < deadline:
            rospy.sleep(0.1)
        self.assertTrue(rospy.get_param('/fake_llm/got_key', False), 'the key file was not used')
        self.assertFalse([t for t in texts if SENTINEL in t], 'the key is in a service response')
        self.assertNotIn(SENTINEL, repr(rospy.get_param('/')), 'the key is on the parameter server')
        rospy.sleep(1.0)   # let the nodes flush their logs
        log_root = rospkg.get_log_dir()
        cache = rospy.get_param('~cache_dir')
        leaked = holders(list(files_under(log_root)) + list(files_under(cache)))
        self.assertEqual(leaked, [], 'the key is written to %s' % leaked)
        n = sum(1 for _ in files_under(log_root))
        self.assertGreater(n, 2, 'no logs found under %s' % log_root)
        rospy.loginfo('key_leak_rostest: %d log files and the cache checked: no key', n)


if __name__ == '__main__':
    rostest.rosrun(PKG, 'key_leak_rostest', KeyLeakTest)
