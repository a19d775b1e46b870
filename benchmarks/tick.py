"""Microseconds per tick of the whole attention tree, for each mode, without ROS.

Run as ``.venv/bin/python benchmarks/tick.py``. Each mode runs on
:class:`attention_bt.sim.fakes.FakeRobot` ports with a :class:`ManualClock` advanced 50 ms
per tick (20 Hz, as on the robot). Sensors are refreshed between ticks, outside the
timed region; only ``tree.tick()`` is timed, with ``time.perf_counter_ns``.

- social: 10 faces around the robot, consistent with the head pose, saliency strategy;
- scanning: a fresh VGA rgb8 frame every tick, cut from a real photograph (scikit-image's
  ``coffee``, resized into a panorama) where the head looks, so frames differ; spectral
  residual saliency, habituation and inhibition of return included;
- seeking: the search (head angles, base turns), asked for again whenever it ends;
- location: a point behind the robot, then holding it;
- disabled: centre once, then hold.

Prints a table, then ONE JSON object as the last line. Targets on this machine:
social <= 500 us, scanning <= 1500 us (median).
"""

from __future__ import annotations

import argparse
import dataclasses
import gc
import json
import math
import os
import time
from collections.abc import Callable

import cv2
import numpy as np
import numpy.typing as npt
import py_trees

from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import CameraSpec, HeadAngles, head_to_pixel, in_image, wrap_angle
from attention_bt.model.percepts import Face
from attention_bt.sim.fakes import FakeRobot
from trees import AttentionTree, create_attention_tree

TICK_S = 0.05
TARGETS_US = {"social": 500.0, "scanning": 1500.0}


# ----------------------------------------------------------------------------------
# Scenes: what the sensors report before each tick (not timed)
# ----------------------------------------------------------------------------------


class Scene:
    """Refreshes the fake sensors before a tick; may ask for a mode again."""

    mode = "disabled"

    def __init__(self, robot: FakeRobot, config: AttentionConfig) -> None:
        self.robot = robot
        self.config = config
        self.camera = config.camera_spec()

    def request(self) -> None:
        self.robot.request(self.mode)

    def before_tick(self, tick: int) -> None:
        pass


class SocialScene(Scene):
    """Ten people at fixed angles in front of the robot, some looking at it."""

    mode = "social"

    def __init__(self, robot: FakeRobot, config: AttentionConfig) -> None:
        super().__init__(robot, config)
        rng = np.random.default_rng(4)
        self.people = [
            (
                math.radians(float(rng.uniform(-30.0, 30.0))),
                math.radians(float(rng.uniform(-12.0, 8.0))),
                float(rng.uniform(0.8, 4.0)),
                bool(i % 3 == 0),
            )
            for i in range(10)
        ]

    def before_tick(self, tick: int) -> None:
        head = self.robot.head.position()
        heading = self.robot.base.theta()
        faces = []
        for index, (yaw, pitch, depth, gaze) in enumerate(self.people, start=1):
            dyaw = wrap_angle(yaw - heading - head.yaw)
            x, y = head_to_pixel(dyaw, pitch - head.pitch, self.camera)
            if in_image(x, y, self.camera):
                faces.append(Face(index, x, y, depth, gaze, f"p{index}"))
        self.robot.sensors.put_faces(tuple(faces))


def photograph_panorama(camera: CameraSpec) -> npt.NDArray[np.uint8]:
    """scikit-image's coffee photograph stretched over 160 x 90 degrees of the world."""
    from skimage import data

    sx = camera.width / math.degrees(camera.hfov)
    sy = camera.height / math.degrees(camera.vfov)
    width, height = int(160.0 * sx) + camera.width, int(90.0 * sy) + camera.height
    photo = np.ascontiguousarray(data.coffee())  # type: ignore[no-untyped-call]  # 400 x 600 rgb8
    return np.asarray(cv2.resize(photo, (width, height), interpolation=cv2.INTER_LINEAR))


class ScanningScene(Scene):
    """A new VGA frame every tick, the view of a photograph panorama where the head looks."""

    mode = "scanning"

    def __init__(self, robot: FakeRobot, config: AttentionConfig) -> None:
        super().__init__(robot, config)
        self.panorama = photograph_panorama(self.camera)
        self.sx = self.camera.width / math.degrees(self.camera.hfov)
        self.sy = self.camera.height / math.degrees(self.camera.vfov)

    def before_tick(self, tick: int) -> None:
        head = self.robot.head.position()
        ph, pw = self.panorama.shape[:2]
        w, h = self.camera.width, self.camera.height
        x0 = int(round(pw / 2 - math.degrees(head.yaw) * self.sx - w / 2))
        y0 = int(round(ph / 2 + math.degrees(head.pitch) * self.sy - h / 2))
        x0 = min(max(x0 + tick % 3, 0), pw - w)  # a little camera noise: never equal frames
        y0 = min(max(y0, 0), ph - h)
        frame = np.ascontiguousarray(self.panorama[y0 : y0 + h, x0 : x0 + w])
        self.robot.sensors.put_image(frame, captured=self.robot.clock.now())
        self.robot.sensors.put_faces(())


class SeekingScene(Scene):
    """Nobody there: the search runs through; ask again whenever it has ended."""

    mode = "seeking"

    def __init__(self, robot: FakeRobot, config: AttentionConfig, status: Callable[[], object]):
        super().__init__(robot, config)
        self.status = status

    def before_tick(self, tick: int) -> None:
        self.robot.sensors.put_faces(())
        if getattr(self.status(), "value", None) == 3:
            self.request()


class LocationScene(Scene):
    """A point behind the robot: turn, look, hold."""

    mode = "location"

    def request(self) -> None:
        self.robot.request("location", -2.0, 0.5, 1.2)


def _status_reader(namespace: str = "/attention") -> Callable[[], object]:
    def read() -> object:
        try:
            return py_trees.blackboard.Blackboard.get(f"{namespace}/status")
        except KeyError:
            return None

    return read


def make_scene(mode: str, robot: FakeRobot, config: AttentionConfig) -> Scene:
    if mode == "social":
        return SocialScene(robot, config)
    if mode == "scanning":
        return ScanningScene(robot, config)
    if mode == "seeking":
        return SeekingScene(robot, config, _status_reader())
    if mode == "location":
        return LocationScene(robot, config)
    return Scene(robot, config)


# ----------------------------------------------------------------------------------
# Timing
# ----------------------------------------------------------------------------------


def time_mode(
    mode: str, ticks: int, warmup: int, config: AttentionConfig
) -> tuple[np.ndarray, np.ndarray]:
    """Wall and CPU nanoseconds of each of ``ticks`` timed ticks of the tree in ``mode``.

    Wall time (``perf_counter_ns``) is the measure; the thread's CPU time
    (``thread_time_ns``) is kept beside it to tell preemption by other processes on a
    busy machine from work done in the tick.
    """
    py_trees.blackboard.Blackboard.clear()
    robot = FakeRobot(start=HeadAngles(0.0, 0.0))
    root = create_attention_tree(config, robot.ports)
    tree = AttentionTree(root)
    tree.setup()
    scene = make_scene(mode, robot, config)
    scene.request()
    wall = np.empty(ticks, dtype=np.int64)
    cpu = np.empty(ticks, dtype=np.int64)
    for tick in range(warmup + ticks):
        scene.before_tick(tick)
        cpu_start = time.thread_time_ns()
        start = time.perf_counter_ns()
        tree.tick()
        elapsed = time.perf_counter_ns() - start
        cpu_elapsed = time.thread_time_ns() - cpu_start
        if tick >= warmup:
            wall[tick - warmup] = elapsed
            cpu[tick - warmup] = cpu_elapsed
        robot.clock.advance(TICK_S)
    return wall, cpu


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ticks", type=int, default=2000, help="timed ticks per mode")
    parser.add_argument("--warmup", type=int, default=200, help="untimed ticks first")
    parser.add_argument(
        "--modes",
        nargs="+",
        default=["social", "scanning", "seeking", "location", "disabled"],
        help="modes to time",
    )
    args = parser.parse_args()
    config = dataclasses.replace(AttentionConfig(), social_attention_mode="saliency")

    results: dict[str, dict[str, float]] = {}
    for mode in args.modes:
        gc.collect()
        wall_ns, cpu_ns = time_mode(mode, args.ticks, args.warmup, config)
        us, cpu_us = wall_ns / 1000.0, cpu_ns / 1000.0
        results[mode] = {
            "p50": float(np.percentile(us, 50)),
            "p90": float(np.percentile(us, 90)),
            "p99": float(np.percentile(us, 99)),
            "max": float(us.max()),
            "cpu_p50": float(np.percentile(cpu_us, 50)),
            "cpu_p99": float(np.percentile(cpu_us, 99)),
        }

    print(
        f"{'mode':<10} {'ticks':>6} {'p50 us':>9} {'p90 us':>9} {'p99 us':>9} {'max us':>9}"
        f" {'cpu p50':>9} {'cpu p99':>9}  target (wall p50 and p99)"
    )
    for mode, r in results.items():
        target = TARGETS_US.get(mode)
        verdict = ""
        if target is not None:
            met = [k for k in ("p50", "p99") if r[k] <= target]
            verdict = f"<= {target:.0f} us: " + ", ".join(
                f"{k} {'ok' if k in met else 'MISSED'}" for k in ("p50", "p99")
            )
        print(
            f"{mode:<10} {args.ticks:>6} {r['p50']:>9.1f} {r['p90']:>9.1f} "
            f"{r['p99']:>9.1f} {r['max']:>9.1f} {r['cpu_p50']:>9.1f} {r['cpu_p99']:>9.1f}  "
            f"{verdict}"
        )
    print(
        f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())} on "
        f"{os.cpu_count()} CPUs (a wall p99 far above the cpu p99 is preemption)"
    )
    summary: dict[str, float] = {}
    for mode, keys in (
        ("social", ("p50", "p99")),
        ("scanning", ("p50", "p99")),
        ("seeking", ("p50",)),
        ("location", ("p50",)),
        ("disabled", ("p50",)),
    ):
        if mode in results:
            for k in keys:
                summary[f"{mode}_us_{k}"] = round(results[mode][k], 1)
    print(json.dumps(summary))


if __name__ == "__main__":
    main()
