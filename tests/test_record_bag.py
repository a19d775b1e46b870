"""``attention-quality`` on a bag written here, without a master: the head's velocity
comes from what each joint state says of itself (its stamp, its published velocity),
not from when the recorder happened to receive it."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import rosbag
import rospy
from sensor_msgs.msg import JointState

from attention_bt.model.config import load_config, load_topics
from ros_adapter.tools.record import DEFAULT_CONFIG, read_session, summarise_session

AMPLITUDE_DEG, DURATION_S, START_S = 40.0, 0.4, 1.0
PEAK_DEG_S = 1.875 * AMPLITUDE_DEG / DURATION_S  # a minimum-jerk move's peak: 187.5 deg/s
T0 = 1000.0


def joints_topic() -> str:
    config = load_config(DEFAULT_CONFIG, {"platform": "simulator"})
    return load_topics(DEFAULT_CONFIG.parent / config.simulator_topics).get("JointStates")


def minimum_jerk(t: float) -> tuple[float, float]:
    """The head yaw (deg) and its velocity (deg/s) of one smooth 40 deg move."""
    tau = min(max((t - START_S) / DURATION_S, 0.0), 1.0)
    q = AMPLITUDE_DEG * (10 * tau**3 - 15 * tau**4 + 6 * tau**5)
    v = AMPLITUDE_DEG / DURATION_S * (30 * tau**2 - 60 * tau**3 + 30 * tau**4)
    return q, v


def write_bag(path: Path, with_velocity: bool) -> None:
    """Joint states measured every 20 ms and stamped so, received by a loaded recorder
    0-9 ms late (a different delay each time, as a busy machine delivers them)."""
    with rosbag.Bag(str(path), "w") as bag:
        for k in range(150):
            t = k * 0.02
            q, v = minimum_jerk(t)
            msg = JointState(name=["HeadYaw", "HeadPitch"], position=[math.radians(q), -0.2])
            msg.header.stamp = rospy.Time.from_sec(T0 + t)
            if with_velocity:
                msg.velocity = [math.radians(v), 0.0]
            received = T0 + t + 0.001 * ((k * 7) % 10)
            bag.write(joints_topic(), msg, rospy.Time.from_sec(received))


@pytest.mark.parametrize("with_velocity", [True, False])
def test_the_peak_head_velocity_is_the_moves_despite_late_receipt(
    tmp_path: Path, with_velocity: bool
) -> None:
    bag = tmp_path / "session.bag"
    write_bag(bag, with_velocity)
    session = read_session(bag, platform="simulator")
    assert session.joints[0][0] == pytest.approx(T0)  # the stamp, not the receipt
    figures = summarise_session(session)
    # at 50 Hz the peak falls between samples: read no more than 2 % low, never high
    assert PEAK_DEG_S * 0.98 <= figures["peak_velocity_dps"] <= PEAK_DEG_S * 1.001
