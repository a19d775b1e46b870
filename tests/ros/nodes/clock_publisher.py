"""Publishes /clock as Gazebo does: simulated time from START, at RATE x wall speed.

On SIGUSR1 the clock goes back by ``--jump-by`` seconds (a simulator reset) and carries
on from there. Prints ``ready`` once publishing, and ``jumped`` when it has jumped.
"""

from __future__ import annotations

import argparse
import signal
import threading
import time

import rospy
from rosgraph_msgs.msg import Clock


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--start", type=float, default=1000.0)
    parser.add_argument("--hz", type=float, default=200.0)
    parser.add_argument("--jump-by", type=float, default=5.0)
    args = parser.parse_args(rospy.myargv()[1:])
    rospy.init_node("clock_publisher", disable_signals=True)
    pub = rospy.Publisher("/clock", Clock, queue_size=10)
    jump = threading.Event()
    signal.signal(signal.SIGUSR1, lambda *_: jump.set())
    begun = time.monotonic()
    offset = args.start
    print("ready", flush=True)
    while not rospy.is_shutdown():
        if jump.is_set():
            jump.clear()
            offset -= args.jump_by
            print("jumped", flush=True)
        wall = time.monotonic() - begun
        pub.publish(Clock(clock=rospy.Time.from_sec(offset + wall)))
        time.sleep(1.0 / args.hz)


if __name__ == "__main__":
    main()
