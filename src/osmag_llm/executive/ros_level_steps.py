"""The executive's ``change_level`` client (rospy, actionlib; logic in :mod:`.level_steps`): the ``ChangeLevel``
action (osmag_llm/ChangeLevel) behind :class:`~.level_steps.LevelChanger`, and its parameters
(``~change_level_action``, ``~level_change_areas``, ``~level_switch_timeout_s``; docs/executive.md).
"""
import time

import rospy

from osmag_llm.level_change.connectors import DEFAULT_LEVEL_CHANGE_AREAS, parse_usages

from .level_steps import NO_RESULT, ChangeLevelClient, LevelChanger


class RosChangeLevelClient(ChangeLevelClient):

    def __init__(self, action: str):
        import actionlib
        from osmag_llm.msg import ChangeLevelAction
        self.name = rospy.resolve_name(action)
        self.client = actionlib.SimpleActionClient(action, ChangeLevelAction)

    def wait_server(self, timeout_s):
        return bool(self.client.wait_for_server(rospy.Duration(max(0.01, float(timeout_s)))))

    def send(self, connector_area_id, from_level, to_level, timeout_s):
        from osmag_llm.msg import ChangeLevelGoal
        self.client.send_goal(ChangeLevelGoal(connector_area_id=connector_area_id, from_level=from_level,
                                              to_level=to_level, timeout_s=float(timeout_s)))

    @staticmethod
    def _done():
        from actionlib_msgs.msg import GoalStatus as G
        return (G.SUCCEEDED, G.ABORTED, G.REJECTED, G.PREEMPTED, G.RECALLED, G.LOST)

    def result(self):
        import actionlib
        st = self.client.get_state()
        if st not in self._done():
            return None
        r = self.client.get_result()
        if r is None:
            text = self.client.get_goal_status_text()
            return (NO_RESULT, '%s%s' % (actionlib.GoalStatus.to_string(st), ': %s' % text if text else ''), '')
        return (int(r.outcome), r.message, r.level)

    def cancel(self):
        self.client.cancel_goal()
        end = time.monotonic() + 2.0
        while self.client.get_state() not in self._done() and time.monotonic() < end and not rospy.is_shutdown():
            time.sleep(0.05)


def level_changer_from_params(osm_map, current_level, path_lengths, frame_id='osmag', on_level=None):
    """The node's LevelChanger from its parameters; None when ``~change_level_action`` is '' (no level changes).
    Raises ValueError naming a bad parameter."""
    action = str(rospy.get_param('~change_level_action', 'change_level') or '').strip()
    if not action:
        return None
    usages = parse_usages(rospy.get_param('~level_change_areas', list(DEFAULT_LEVEL_CHANGE_AREAS)))
    wait_s = rospy.get_param('~level_switch_timeout_s', 10.0)
    try:
        wait_s = float(wait_s)
    except (TypeError, ValueError):
        raise ValueError('~level_switch_timeout_s must be a number, not %r' % (wait_s,))
    return LevelChanger(RosChangeLevelClient(action), osm_map, usages, current_level, path_lengths, wait_s,
                        frame_id=frame_id, on_level=on_level)
