"""Prints every status arriving on /diagnostics as a JSON line, with the wall time of
its arrival: ``{"t": ..., "name": ..., "level": ..., "message": ..., "hardware_id": ...,
"values": {...}}``; first ``{"ready": true}`` once subscribed."""

from __future__ import annotations

import json
import time

import rospy
from diagnostic_msgs.msg import DiagnosticArray


def main() -> None:
    rospy.init_node("diagnostics_recorder", anonymous=True, disable_signals=True)

    def on_array(msg: DiagnosticArray) -> None:
        t = time.time()
        for status in msg.status:
            line = {
                "t": t,
                "name": status.name,
                "level": int(status.level),
                "message": status.message,
                "hardware_id": status.hardware_id,
                "values": {kv.key: kv.value for kv in status.values},
            }
            print(json.dumps(line), flush=True)

    rospy.Subscriber("/diagnostics", DiagnosticArray, on_array, queue_size=100)
    print(json.dumps({"ready": True}), flush=True)
    rospy.spin()


if __name__ == "__main__":
    main()
