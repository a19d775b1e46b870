"""A FollowJointTrajectory action server that accepts a goal, then succeeds.

It prints each goal's joint names and point count, so the test can read what arrived.
"""

import actionlib
import rospy
from control_msgs.msg import (
    FollowJointTrajectoryAction,
    FollowJointTrajectoryGoal,
    FollowJointTrajectoryResult,
)

NAME = "/pepper_dcm/Head_controller/follow_joint_trajectory"


def execute(goal: FollowJointTrajectoryGoal) -> None:
    traj = goal.trajectory
    print(f"goal joints={','.join(traj.joint_names)} points={len(traj.points)}", flush=True)
    server.set_succeeded(FollowJointTrajectoryResult(error_code=0, error_string="ok"))


rospy.init_node("trajectory_server")
server = actionlib.SimpleActionServer(NAME, FollowJointTrajectoryAction, execute, auto_start=False)
server.start()
print("ready", flush=True)
rospy.spin()
