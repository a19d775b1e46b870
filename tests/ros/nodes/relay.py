"""Relays one topic to another as it comes, and stops relaying on SIGUSR1 until
SIGUSR2: an input that stops arriving (its publisher silent, not empty), then returns.

``relay.py FROM TO TYPE`` (e.g. ``sensor_msgs/JointState``) prints ``ready`` once
subscribed, then ``paused`` and ``resumed``, and ``back at=T`` as it publishes the first
message after a pause: T is its ROS time then (s), when the input returned as the node
under test sees it, for a test to measure the node's answer from.
"""

from __future__ import annotations

import signal
import threading
from typing import Any

import roslib.message
import rospy


def main() -> None:
    source, target, type_name = rospy.myargv()[1:4]
    cls = roslib.message.get_message_class(type_name)
    if cls is None:
        raise SystemExit(f"relay: unknown message type {type_name}")
    rospy.init_node("relay", anonymous=True, disable_signals=True)
    paused = threading.Event()
    was_paused = threading.Event()  # the next message published is the first one back
    publisher = rospy.Publisher(target, cls, queue_size=10)

    def on_message(msg: Any) -> None:
        if paused.is_set():
            return
        back = was_paused.is_set()
        at = rospy.get_time()
        publisher.publish(msg)
        if back:
            was_paused.clear()
            print(f"back at={at:.6f}", flush=True)

    def pause(*_: object) -> None:
        paused.set()
        was_paused.set()
        print("paused", flush=True)

    def resume(*_: object) -> None:
        paused.clear()
        print("resumed", flush=True)

    signal.signal(signal.SIGUSR1, pause)
    signal.signal(signal.SIGUSR2, resume)
    rospy.Subscriber(source, cls, on_message, queue_size=10)
    print("ready", flush=True)
    rospy.spin()


if __name__ == "__main__":
    main()
