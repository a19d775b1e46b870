"""Serves /overtAttention/set_mode: 1 for a known state with a finite location, else 0."""

import math

import rospy
from cssr_system.srv import setMode, setModeResponse

STATES = {"social", "scanning", "seeking", "location", "disabled"}


def handle(req: setMode) -> setModeResponse:
    finite = all(math.isfinite(v) for v in (req.location_x, req.location_y, req.location_z))
    ok = req.state in STATES and finite
    rospy.loginfo("set_mode %s -> %d", req.state, int(ok))
    return setModeResponse(mode_set_success=1 if ok else 0)


rospy.init_node("setmode_server")
rospy.Service("/overtAttention/set_mode", setMode, handle)
rospy.spin()
