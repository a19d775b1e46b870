"""A FollowJointTrajectory server that takes time, honours preemption, says what it got.

Usage: adapter_trajectory_server.py ACTION_NAME [--hold SECONDS]. A goal executes for
the longer of its trajectory's duration and ``--hold``; a cancel or a newer goal
preempts it. It prints one line per event:

    ready
    goal n=1 joints=HeadPitch,HeadYaw points=N within_limits=True last=P,Y stamp=S recv=T
    succeeded n=1 | preempted n=1

``stamp`` is the goal id's stamp (the client's ROS time when it sent the goal), ``recv``
the wall time the goal came in, both in seconds.
"""

from __future__ import annotations

import argparse
import time


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("name")
    parser.add_argument("--hold", type=float, default=0.0)
    args = parser.parse_args()

    import actionlib
    import rospy
    from control_msgs.msg import (
        FollowJointTrajectoryAction,
        FollowJointTrajectoryGoal,
        FollowJointTrajectoryResult,
    )

    from attention_bt.model.geometry import HeadAngles
    from attention_bt.model.limits import within_limits

    rospy.init_node("adapter_trajectory_server", anonymous=True)
    count = 0

    def execute(goal: FollowJointTrajectoryGoal) -> None:
        nonlocal count
        count += 1
        recv = time.time()
        stamp = server.current_goal.get_goal_id().stamp.to_sec()
        traj = goal.trajectory
        names = list(traj.joint_names)
        ok = all(
            within_limits(
                HeadAngles(
                    yaw=p.positions[names.index("HeadYaw")],
                    pitch=p.positions[names.index("HeadPitch")],
                )
            )
            for p in traj.points
        )
        last = traj.points[-1].positions if traj.points else []
        duration = traj.points[-1].time_from_start.to_sec() if traj.points else 0.0
        print(
            f"goal n={count} joints={','.join(names)} points={len(traj.points)} "
            f"within_limits={ok} last={','.join(f'{v:.4f}' for v in last)} "
            f"stamp={stamp:.6f} recv={recv:.6f}",
            flush=True,
        )
        end = time.monotonic() + max(duration, args.hold)
        while time.monotonic() < end and not rospy.is_shutdown():
            if server.is_preempt_requested():
                server.set_preempted()
                print(f"preempted n={count}", flush=True)
                return
            time.sleep(0.005)
        server.set_succeeded(FollowJointTrajectoryResult(error_code=0, error_string="ok"))
        print(f"succeeded n={count}", flush=True)

    server = actionlib.SimpleActionServer(
        args.name, FollowJointTrajectoryAction, execute, auto_start=False
    )
    server.start()
    print("ready", flush=True)
    rospy.spin()


if __name__ == "__main__":
    main()
