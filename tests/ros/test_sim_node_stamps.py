"""A camera whose frames are stamped wrongly: with ``frame_stamp_error_s`` every frame's
``header.stamp`` is its capture time plus that error. The capture time is the tick's
time, which the joint states captured on the same tick carry, so a frame's stamp minus
the error is one of the joint states' stamps, exactly."""

from __future__ import annotations

from pathlib import Path

from .harness import WAIT_S, RosMaster, poll
from .test_sim_node import Arrivals, start_sim

SCENARIO = "name: stamps\nseed: 2\nrealism: ideal\npeople: []\n"
ERROR_S = 0.1


def test_frames_are_stamped_their_capture_time_plus_the_error(
    ros_node: RosMaster, tmp_path: Path
) -> None:
    from sensor_msgs.msg import Image, JointState

    scenario = tmp_path / "stamps.yaml"
    scenario.write_text(SCENARIO, encoding="utf-8")
    prefix = "/stamp_error"
    sim = start_sim(ros_node, scenario, prefix, "--realism", f"frame_stamp_error_s={ERROR_S}")
    joints = Arrivals(f"{prefix}/joint_states", JointState, queue_size=500)
    frames = Arrivals(f"{prefix}/camera/color/image_raw", Image, buff_size=2**24)
    try:
        assert poll(lambda: len(frames.snapshot()) >= 3, WAIT_S)
        received = [m for _, _, m in frames.snapshot()]
        last = received[-1].header.stamp.to_nsec()
        assert poll(lambda: joints.snapshot()[-1][2].header.stamp.to_nsec() >= last, WAIT_S)
        ticks = {m.header.stamp.to_nsec() for _, _, m in joints.snapshot()}
    finally:
        frames.close()
        joints.close()
        assert sim.stop() == 0, "".join(sim.lines)[-2000:]
    error_ns = round(ERROR_S * 1e9)
    captured = [m.header.stamp.to_nsec() - error_ns for m in received]
    seen = [c for c in captured if min(ticks) <= c]
    assert seen, "no joint states as old as the frames"
    assert all(c in ticks for c in seen), (seen, sorted(ticks)[:5])
    assert not any(m.header.stamp.to_nsec() in ticks for m in received[1:])  # not on a tick
