"""When has a joint (or the robot's yaw) settled at its target?  Within ``tolerance`` of the
target and slower than ``max_velocity`` for ``hold_s`` seconds without interruption.  Velocity
comes from the caller (joint_states velocity) or, when None, from consecutive positions."""


class SettleDetector(object):

    def __init__(self, tolerance=0.03, max_velocity=0.05, hold_s=0.2):
        self.tolerance = float(tolerance)
        self.max_velocity = float(max_velocity)
        self.hold_s = float(hold_s)
        self.reset()

    def reset(self):
        self._since = None
        self._last = None      # (t, errors)
        self.settled_at = None

    def update(self, t, errors, velocities=None):
        """Feed one sample: ``t`` seconds, ``errors`` = position - target per joint, optional
        ``velocities``.  Returns True once settled; ``settled_at`` is the time of the sample
        that first found it settled."""
        errors = [float(e) for e in errors]
        if velocities is None or len(velocities) != len(errors):
            if self._last is not None and t > self._last[0]:
                dt = t - self._last[0]
                velocities = [(e - e0) / dt for e, e0 in zip(errors, self._last[1])]
            else:
                velocities = None
        self._last = (t, errors)
        near = all(abs(e) <= self.tolerance for e in errors)
        slow = velocities is not None and all(abs(v) <= self.max_velocity for v in velocities)
        if near and slow:
            if self._since is None:
                self._since = t
            if t - self._since >= self.hold_s - 1e-6:
                if self.settled_at is None:
                    self.settled_at = t
                return True
        else:
            self._since = None
            self.settled_at = None
        return False
