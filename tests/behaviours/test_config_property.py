"""Property: every configuration the parser accepts can run the whole tree.

Hypothesis draws configurations within the documented ranges (each numeric key from
its :data:`~attention_bt.model.config.RANGES` entry, the cross-key rules of the .ini
respected) and parses them with the real parser, then runs every mode on the fake
robot for 24 simulated seconds each (two minutes in all), with people and a voice in
the world and lamps on the walls. Whatever the configuration:

- no tick raises;
- every head trajectory sent stays inside Pepper's joint ranges and velocity limits
  (``PEPPER_HEAD``, checked here sample by sample from the trajectory's start,
  independently of the code that made the trajectory);
- every base turn commanded is a finite angle.
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass, replace

import numpy as np
import py_trees
import pytest
from hypothesis import HealthCheck, Phase, given, note, settings
from hypothesis import strategies as st

from attention_bt.model.config import (
    CAMERA_NAMES,
    KEYS,
    RANGES,
    SOCIAL_STRATEGIES,
    AngleList,
    AttentionConfig,
    Range,
    config_from_pairs,
)
from attention_bt.model.geometry import CameraSpec
from attention_bt.model.limits import PEPPER_HEAD
from attention_bt.model.modes import MODES
from attention_bt.model.motion import HeadTrajectory

from .rig import Panorama, Rig

TICKS_PER_MODE = 480  # 24 s at the rig's 20 Hz: five modes in two simulated minutes
ROUND_OFF = 1e-9  # radians a sample may lie past a limit (float round-off)
VELOCITY_ROUND_OFF = 1e-6  # relative excess over a velocity limit (float round-off)

PANORAMA_CAMERA = CameraSpec("panorama", 640, 480, math.radians(64.0), math.radians(48.0))
"""The room's picture at 10 px a degree whatever the configured camera: the frames are
cut from it at the configured size and field of view (a panorama scaled to a 2560 px
camera with a 10 deg lens would take gigabytes)."""


# ----------------------------------------------------------------------------------
# Strategies: valid configurations, from the documented ranges
# ----------------------------------------------------------------------------------


def file_value(allowed: Range) -> st.SearchStrategy[str]:
    """Any value of the key's range, written as the file would say it."""
    if allowed.whole:
        return st.integers(int(allowed.low), int(allowed.high)).map(str)
    # (0, x] deg: no subnormals, which are 0 once in radians (5e-324 deg is 0 rad)
    subnormal = False if allowed.degrees and allowed.open_low else None
    values = st.floats(
        allowed.low, allowed.high, exclude_min=allowed.open_low, allow_subnormal=subnormal
    )
    return values.map(repr)


@st.composite
def configurations(draw: st.DrawFn) -> AttentionConfig:
    """Every numeric key anywhere in its range, within the .ini's cross-key rules."""
    pairs: dict[str, str] = {key: draw(file_value(allowed)) for key, allowed in RANGES.items()}
    pitches = sorted((float(pairs["scanningPitchMin"]), float(pairs["scanningPitchMax"])))
    pairs["scanningPitchMin"], pairs["scanningPitchMax"] = map(repr, pitches)
    timeout = replace(RANGES["jointStateTimeout"], high=float(pairs["stalenessBudget"]))
    pairs["jointStateTimeout"] = draw(file_value(timeout))
    rotations = int(pairs["seekingRotations"])
    if rotations > 0:  # rotations x rotation at most 360 deg
        turn = RANGES["seekingRotationAngle"]
        pairs["seekingRotationAngle"] = draw(
            file_value(replace(turn, high=min(turn.high, 360.0 / rotations)))
        )
    seek = KEYS["seekingHeadAngles"][1]
    assert isinstance(seek, AngleList)
    angles = draw(st.lists(file_value(seek.item), min_size=1, max_size=seek.most))
    pairs["seekingHeadAngles"] = ",".join(angles)
    pairs["camera"] = draw(st.sampled_from(CAMERA_NAMES))
    pairs["socialAttentionMode"] = draw(st.sampled_from(SOCIAL_STRATEGIES))
    pairs["initialMode"] = draw(st.sampled_from(MODES))
    return config_from_pairs(pairs, "hypothesis")


@dataclass(frozen=True)
class Scene:
    people: tuple[tuple[float, float, float, bool], ...]  # yaw deg, pitch deg, depth m, gaze
    voice_yaw: float  # deg
    lamps: tuple[tuple[float, float], ...]  # world yaw, pitch, deg
    point: tuple[float, float, float]  # location mode's point, m
    seed: int


scenes = st.builds(
    Scene,
    people=st.lists(
        st.tuples(
            st.floats(-170.0, 170.0),
            st.floats(-25.0, 25.0),
            st.sampled_from((0.0, 0.6, 1.2, 2.0, 3.5)),
            st.booleans(),
        ),
        min_size=1,
        max_size=2,
    ).map(tuple),
    voice_yaw=st.floats(-180.0, 180.0),
    lamps=st.lists(
        st.tuples(st.floats(-180.0, 180.0), st.floats(-40.0, 40.0)), min_size=1, max_size=3
    ).map(tuple),
    point=st.tuples(st.floats(-4.0, 4.0), st.floats(-4.0, 4.0), st.floats(0.0, 2.5)),
    seed=st.integers(0, 2**16),
)


# ----------------------------------------------------------------------------------
# The checks, from PEPPER_HEAD alone
# ----------------------------------------------------------------------------------


def head_problems(trajectory: HeadTrajectory) -> list[str]:
    """Samples outside a joint's range, segments faster than its velocity limit."""
    limits = {
        "HeadYaw": (PEPPER_HEAD.yaw_min, PEPPER_HEAD.yaw_max, PEPPER_HEAD.yaw_velocity),
        "HeadPitch": (PEPPER_HEAD.pitch_min, PEPPER_HEAD.pitch_max, PEPPER_HEAD.pitch_velocity),
    }
    start = {"HeadYaw": trajectory.start.yaw, "HeadPitch": trajectory.start.pitch}
    times = np.concatenate(([0.0], np.asarray(trajectory.times, dtype=np.float64)))
    problems: list[str] = []
    for column, joint in enumerate(trajectory.joint_names):
        low, high, velocity = limits[joint]
        q = np.concatenate(([start[joint]], np.asarray(trajectory.positions)[:, column]))
        outside = np.flatnonzero((q < low - ROUND_OFF) | (q > high + ROUND_OFF))
        problems += [f"{joint} sample {i} at {q[i]:+.4f} rad" for i in outside]
        speed = np.abs(np.diff(q)) / np.diff(times)
        fast = np.flatnonzero(speed > velocity * (1.0 + VELOCITY_ROUND_OFF))
        problems += [f"{joint} segment {i} at {speed[i]:.3f} rad/s" for i in fast]
    return problems


def run_mode(rig: Rig, mode: str, point: tuple[float, float, float], panorama: Panorama) -> None:
    if mode == "location":
        rig.request(mode, *point)
    else:
        rig.request(mode)
    for tick in range(TICKS_PER_MODE):
        # camera frames at 10 Hz (naoqi_driver's default rate), and only where they are
        # used: a 2560 x 1920 frame every tick is slow
        rig.world.show(panorama if mode == "scanning" and tick % 2 == 0 else None)
        try:
            rig.tick_once()
        except Exception:
            note(f"tick {tick} of {mode} (t = {rig.robot.clock.now():.2f} s) raised")
            raise


@pytest.mark.filterwarnings("error::RuntimeWarning")  # an overflow or a NaN is a bug too
@settings(
    max_examples=6,
    deadline=None,
    # no shrinking: an example is two simulated minutes (1-3 s here), and shrinking one
    # takes Hypothesis's full five minutes; the failing example is printed whole.
    phases=(Phase.explicit, Phase.reuse, Phase.generate),
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(config=configurations(), scene=scenes)
def test_every_valid_configuration_runs_every_mode_within_the_joint_limits(
    config: AttentionConfig, scene: Scene
) -> None:
    py_trees.blackboard.Blackboard.clear()  # per example: the fixture clears per test
    rig = Rig.attention(config, rng=random.Random(scene.seed))
    for yaw, pitch, depth, gaze in scene.people:
        rig.world.add_person(yaw, pitch, depth, gaze)
    rig.world.speak_from(scene.voice_yaw)
    panorama = Panorama(PANORAMA_CAMERA)
    for yaw, pitch in scene.lamps:
        panorama.add_blob(math.radians(yaw), math.radians(pitch))
    for mode in ("social", "scanning", "seeking", "location", "disabled"):
        run_mode(rig, mode, scene.point, panorama)

    for command in rig.commands("send"):
        assert command.trajectory is not None
        problems = head_problems(command.trajectory)
        assert not problems, f"trajectory sent at t = {command.time:.2f} s: {problems}"
    for command in rig.commands("rotate"):
        assert math.isfinite(command.angle), f"base turn at t = {command.time:.2f} s"
