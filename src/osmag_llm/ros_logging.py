"""The ROS-free cores' ``logging`` records on rosout (rospy): one handler for every Python node that runs a core."""
import logging

import rospy


class RosLogHandler(logging.Handler):
    """Forwards ``logging`` records (e.g. of logger ``osmag_llm.executive``) to rospy's log calls by level."""

    def emit(self, record):
        try:
            msg = self.format(record)
        except Exception:  # noqa: BLE001
            return
        if record.levelno >= logging.ERROR:
            rospy.logerr(msg)
        elif record.levelno >= logging.WARNING:
            rospy.logwarn(msg)
        elif record.levelno >= logging.INFO:
            rospy.loginfo(msg)
        else:
            rospy.logdebug(msg)
