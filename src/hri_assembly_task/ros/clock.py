"""Sim-time helpers for nodes that must not subscribe to /clock themselves."""

from __future__ import annotations


def drop_clock_subscription() -> None:
    """Unsubscribe from /clock, which rospy subscribes to under /use_sim_time.

    For the simulator (it is the clock and sets its ROS time itself) and for nodes that only use
    message stamps: a 1 kHz stream they would deserialize for nothing.
    """
    from rospy.impl import simtime

    sub = getattr(simtime, "_clock_sub", None)
    if sub is not None:
        sub.unregister()
        simtime._clock_sub = None
