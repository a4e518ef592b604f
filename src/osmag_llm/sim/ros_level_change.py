"""The simulator's ``change_level`` action server (osmag_llm/ChangeLevel; logic in :mod:`.level_change`).

The robot standing in an allowed connector area (``~level_change_areas``, elevators by default) is stopped, rides
for ``~level_change/ride_s`` seconds (feedback RIDING), appears at the connector's pose on the target level, and the
map server's current level follows (``osmag/set_level``; without a map server the simulator switches its own level).
"""
import rospy

from . import level_change as lc


class LevelChangeServer(object):

    def __init__(self, node):
        import actionlib
        from osmag_llm.msg import ChangeLevelAction
        self.node = node
        self.usages = lc.parse_usages(rospy.get_param('~level_change_areas', list(lc.DEFAULT_LEVEL_CHANGE_AREAS)))
        self.ride_s = float(rospy.get_param('~level_change/ride_s', 2.0))
        if not self.ride_s >= 0.0:
            raise ValueError('~level_change/ride_s must be >= 0, not %r' % self.ride_s)
        self.set_level_service = str(rospy.get_param('~level_change/set_level_service', 'osmag/set_level'))
        name = str(rospy.get_param('~level_change/action', 'change_level'))
        self.server = actionlib.SimpleActionServer(name, ChangeLevelAction, execute_cb=self._execute,
                                                   auto_start=False)
        self.server.start()
        rospy.loginfo('osmag_sim: %s action: connectors %s (%s), ride %.1f s', rospy.resolve_name(name),
                      ', '.join(a.label() for a in lc.connector_areas(node.world.osm_map, self.usages)) or 'none',
                      ', '.join(self.usages), self.ride_s)

    def _result(self, outcome, message, level, arrival=None):
        from osmag_llm.msg import ChangeLevelResult
        from osmag_llm.pose import quaternion_from_yaw
        r = ChangeLevelResult(outcome=outcome, message=message, level=level)
        r.arrival_pose.header.frame_id = self.node.osmag_frame
        r.arrival_pose.header.stamp = rospy.Time.now()
        if arrival is not None:
            r.arrival_pose.pose.position.x, r.arrival_pose.pose.position.y = arrival.x, arrival.y
            q = quaternion_from_yaw(arrival.yaw)
            o = r.arrival_pose.pose.orientation
            o.x, o.y, o.z, o.w = q
        else:
            r.arrival_pose.pose.orientation.w = 1.0
        return r

    def _switch_level(self, level):
        """(ok, note): the map server's current level follows, then the simulator's level is set."""
        from osmag_llm.srv import SetLevel
        note = ''
        if self.set_level_service:
            try:
                rospy.wait_for_service(self.set_level_service, 1.0)
                resp = rospy.ServiceProxy(self.set_level_service, SetLevel)(level)
                if not resp.success:
                    return False, '%s refused level %s: %s' % (self.set_level_service, level, resp.message)
            except (rospy.ROSException, rospy.ServiceException) as exc:
                note = ' (no %s: %s; the simulator switched alone)' % (self.set_level_service, exc)
        self.node.apply_level(level)
        return True, note

    def _execute(self, goal):
        from osmag_llm.msg import ChangeLevelFeedback
        node, sim = self.node, self.node.sim
        with node.lock:
            xy, yaw, level = (sim.base.x, sim.base.y), sim.base.yaw, sim.level
        try:
            area = lc.check_goal(node.world.osm_map, self.usages, goal.connector_area_id, goal.from_level,
                                 goal.to_level, xy, level)
        except lc.LevelChangeRefused as exc:
            rospy.logwarn('osmag_sim: change_level refused: %s', exc)
            self.server.set_aborted(self._result(exc.outcome, str(exc), level), str(exc))
            return
        to_level = lc.target_level_name(node.world.osm_map, goal.to_level)
        with node.lock:
            sim.base.command(0.0, 0.0, rospy.get_time())
        ride = lc.Ride(area, to_level, rospy.get_time(), self.ride_s, yaw)
        rospy.loginfo('osmag_sim: riding %s from level %s to level %s', area.label(), level, to_level)
        rate = rospy.Rate(10.0)
        while not ride.done(rospy.get_time()) and not rospy.is_shutdown():
            if self.server.is_preempt_requested():
                msg = 'preempted before the ride ended: still on level %s' % level
                self.server.set_preempted(self._result(lc.PREEMPTED, msg, level), msg)
                return
            with node.lock:
                sim.base.command(0.0, 0.0, rospy.get_time())
            self.server.publish_feedback(ChangeLevelFeedback(state=lc.RIDING,
                                                             elapsed_s=ride.elapsed(rospy.get_time())))
            rate.sleep()
        arrival = ride.arrival()
        with node.lock:
            sim.base.teleport(arrival.x, arrival.y, arrival.yaw)
        ok, why = self._switch_level(to_level)
        if not ok:
            self.server.set_aborted(self._result(lc.FAILED, why, sim.level), why)
            return
        msg = 'rode %s to level %s: at (%.2f, %.2f)%s' % (area.label(), to_level, arrival.x, arrival.y, why)
        rospy.loginfo('osmag_sim: %s', msg)
        self.server.set_succeeded(self._result(lc.SUCCESS, msg, to_level, arrival), msg)
