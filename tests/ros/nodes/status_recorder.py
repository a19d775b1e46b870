"""Prints every /overtAttention/mode status as a JSON line with the (simulated) time at
which it arrived: ``{"t": ..., "state": ..., "value": ...}``."""

from __future__ import annotations

import json

import rospy
from cssr_system.msg import Status


def main() -> None:
    rospy.init_node("status_recorder", anonymous=True, disable_signals=True)

    def on_status(msg: Status) -> None:
        line = {"t": rospy.get_time(), "state": msg.state, "value": int(msg.value)}
        print(json.dumps(line), flush=True)

    rospy.Subscriber("/overtAttention/mode", Status, on_status, queue_size=100)
    print(json.dumps({"ready": True}), flush=True)
    rospy.spin()


if __name__ == "__main__":
    main()
