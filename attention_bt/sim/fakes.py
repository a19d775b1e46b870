"""Recording ports on the simulator's own models, for tests, benchmarks and examples.

:class:`FakeRobot` bundles the head and the base of the simulated Pepper
(:class:`~attention_bt.sim.head.HeadModel`, :class:`~attention_bt.sim.base.BaseModel`:
the same models ``attention-sim`` runs behind its action server and Twist topic),
stepped on an injected :class:`~attention_bt.ports.ManualClock`, and scripted sensors.
Every command is recorded so a test can assert on it. So a behaviour test sees the
robot the simulator shows: the base ramps up and brakes, the head is rate-limited.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from attention_bt.model.capture import SensorCache
from attention_bt.model.geometry import CameraSpec, HeadAngles, Pose2D
from attention_bt.model.modes import ModeInbox, ModeRequest
from attention_bt.model.motion import HeadTrajectory
from attention_bt.model.percepts import (
    CameraFrame,
    Face,
    FaceFrame,
    SensorSnapshot,
    VoiceReading,
)
from attention_bt.ports import ManualClock, MoveStatus, Ports
from attention_bt.sim.base import BaseModel
from attention_bt.sim.head import HeadModel, goal_from_trajectory

CENTRE = HeadAngles(0.0, 0.0)

STEP_S = 0.01
"""Longest model step when the clock has moved: the simulator's own loop runs at 50 Hz
or faster, so ten milliseconds keeps the models as fine as it is."""

JOINT_STATE_PERIOD_S = 0.02
"""/joint_states at 50 Hz, as naoqi_driver and the simulator publish them."""

POSE_PERIOD_S = 0.05
"""The robot pose at 20 Hz."""


@dataclass
class Command:
    """One recorded command: what, and when (clock time)."""

    kind: str  # "send", "cancel", "rotate", "stop"
    time: float
    trajectory: HeadTrajectory | None = None
    angle: float = 0.0


class _Stepped:
    """Steps a model up to the clock's time whenever it is looked at, and calls
    ``publish(t)`` every ``period`` seconds of model time (its sensor's readings)."""

    def __init__(self, clock: ManualClock, period: float) -> None:
        self.clock = clock
        self.period = period
        self._last = clock.now()
        self._next_publish = self._last
        self.publish: Callable[[float], None] | None = None

    def sync(self) -> None:
        now = self.clock.now()
        if self._last >= self._next_publish - 1e-9:  # a reading due at the start
            self._next_publish += self.period
            if self.publish is not None:
                self.publish(self._last)
        while self._last < now - 1e-12:
            dt = min(STEP_S, now - self._last, max(self._next_publish - self._last, 1e-9))
            self.advance(dt)
            self._last += dt
            if self._last >= self._next_publish - 1e-9:
                self._next_publish += self.period
                if self.publish is not None:
                    self.publish(self._last)
        self._last = now

    def advance(self, dt: float) -> None:
        raise NotImplementedError


class FakeHead(_Stepped):
    """The simulator's head model behind the head port, on the injected clock.

    ``fail_next`` makes the next move fail (a rejected goal). ``frozen`` keeps the head
    from moving (a controller that accepts goals and does nothing).
    """

    def __init__(self, clock: ManualClock, log: list[Command], start: HeadAngles = CENTRE) -> None:
        super().__init__(clock, JOINT_STATE_PERIOD_S)
        self.log = log
        self.model = HeadModel(yaw=start.yaw, pitch=start.pitch)
        self._status = MoveStatus.IDLE
        self.moves = 0
        self.fail_next = False
        self.frozen = False

    def advance(self, dt: float) -> None:
        if self.frozen:
            return
        if self.model.step(dt) and self._status is MoveStatus.ACTIVE:
            self._status = MoveStatus.SUCCEEDED

    def send(self, trajectory: HeadTrajectory) -> int:
        self.sync()
        self.moves += 1
        self.log.append(Command("send", self.clock.now(), trajectory))
        if self.fail_next:
            self.fail_next = False
            self.model.stop()
            self._status = MoveStatus.FAILED
            return self.moves
        check = self.model.start(goal_from_trajectory(trajectory))
        self._status = MoveStatus.ACTIVE if check.ok else MoveStatus.FAILED
        return self.moves

    def cancel(self, move: int | None = None) -> bool:
        if move is not None and move != self.moves:
            return False  # a newer move is under way: not this caller's to cancel
        self.sync()
        self.log.append(Command("cancel", self.clock.now()))
        self.model.stop()
        if self._status is MoveStatus.ACTIVE:
            self._status = MoveStatus.IDLE
        return True

    def position(self) -> HeadAngles:
        self.sync()
        return self.model.angles

    def status(self) -> MoveStatus:
        self.sync()
        return self._status


class FakeBase(_Stepped):
    """The simulator's base model (moveto: a relative turn, ramped) behind the base port.

    ``blocked`` holds the wheels (the base does not turn, whatever it is told).
    """

    def __init__(self, clock: ManualClock, log: list[Command]) -> None:
        super().__init__(clock, POSE_PERIOD_S)
        self.log = log
        self.model = BaseModel(semantics="moveto")
        self.blocked = False

    def advance(self, dt: float) -> None:
        if not self.blocked:
            self.model.step(dt)

    def rotate(self, angle: float) -> None:
        self.sync()
        self.log.append(Command("rotate", self.clock.now(), angle=angle))
        self.model.command(angle)

    def stop(self) -> None:
        self.sync()
        self.log.append(Command("stop", self.clock.now()))
        self.model.command(0.0)

    def theta(self) -> float:
        self.sync()
        return self.model.theta


class FakeSensors:
    """What the fake robot's sensors deliver, through the controller's own cache.

    Joint states (50 Hz) and the pose (20 Hz) come from the head and base models as
    they move; faces, voices and frames are what a test (or the rig's world) delivers,
    each at the time it arrives. :class:`~attention_bt.model.capture.SensorCache`
    dates them back and gives them the pose of their capture, exactly as on the robot.
    ``publish_joints`` / ``publish_pose`` False: that input stops arriving.

    The sensors were running before the test began: the first look at them finds a
    second of readings of the robot at rest where it starts (so a stimulus that
    arrives at once, captured a latency ago, has a known pose).
    """

    PRIMED_S = 1.0

    def __init__(
        self, head: FakeHead, base: FakeBase, clock: ManualClock, cache: SensorCache
    ) -> None:
        self.head = head
        self.base = base
        self.clock = clock
        self.cache = cache
        self.publish_joints = True
        self.publish_pose = True
        head.publish = self._joints
        base.publish = self._pose
        self._primed = False

    def _prime(self) -> None:
        """Before the first reading: the second of readings the running sensors made."""
        if self._primed:
            return
        self._primed = True
        start = self.clock.now()
        for k in range(round(self.PRIMED_S / JOINT_STATE_PERIOD_S), 0, -1):
            self._joints(start - k * JOINT_STATE_PERIOD_S)
        for k in range(round(self.PRIMED_S / POSE_PERIOD_S), 0, -1):
            self._pose(start - k * POSE_PERIOD_S)

    def _joints(self, t: float) -> None:
        self._prime()
        if self.publish_joints:
            self.cache.put_joints(self.head.model.angles, t)

    def _pose(self, t: float) -> None:
        self._prime()
        if self.publish_pose:
            self.cache.put_pose(Pose2D(0.0, 0.0, self.base.model.theta), t)

    def _arrival(self, arrived: float | None) -> float:
        self._prime()
        self.head.sync()  # the pose histories reach the arrival
        self.base.sync()
        now = self.clock.now()
        return now if arrived is None else min(arrived, now)

    def put_faces(self, faces: tuple[Face, ...], arrived: float | None = None) -> FaceFrame:
        """A face message arrives (now, or at ``arrived`` since the last tick)."""
        return self.cache.put_faces(faces, self._arrival(arrived))

    def put_voice(self, yaw: float, arrived: float | None = None) -> VoiceReading:
        """A sound direction (head-relative, rad) arrives."""
        return self.cache.put_voice(yaw, self._arrival(arrived))

    def put_image(
        self, pixels: npt.NDArray[np.uint8], captured: float, arrived: float | None = None
    ) -> CameraFrame:
        """A camera frame taken at ``captured`` arrives."""
        return self.cache.put_image(pixels, self._arrival(arrived), captured)

    def snapshot(self) -> SensorSnapshot:
        self._prime()
        self.head.sync()  # readings up to now
        self.base.sync()
        return self.cache.snapshot()


@dataclass
class FakeRobot:
    """Everything a tree needs, faked: ``ports`` to hand to the factory."""

    clock: ManualClock = field(default_factory=ManualClock)
    log: list[Command] = field(default_factory=list)
    inbox: ModeInbox = field(default_factory=ModeInbox)
    start: HeadAngles = CENTRE
    face_latency_s: float = 0.0  # what the controller is configured to assume
    sound_latency_s: float = 0.0
    camera: CameraSpec | None = None  # given: the face latency is measured, as the node does

    def __post_init__(self) -> None:
        self.head = FakeHead(self.clock, self.log, self.start)
        self.base = FakeBase(self.clock, self.log)
        cache = SensorCache(self.face_latency_s, self.sound_latency_s, self.camera)
        self.sensors = FakeSensors(self.head, self.base, self.clock, cache)
        self.ports = Ports(self.head, self.base, self.sensors, self.clock, self.inbox)

    def commands(self, kind: str) -> list[Command]:
        return [c for c in self.log if c.kind == kind]

    def request(self, state: str, x: float = 0.0, y: float = 0.0, z: float = 0.0) -> ModeRequest:
        return self.inbox.put(state, x, y, z)
