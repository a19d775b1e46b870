"""Recording ports on the simulator's own models, for tests, benchmarks and examples.

:class:`FakeRobot` bundles the head and the base of the simulated Pepper
(:class:`~attention_bt.sim.head.HeadModel`, :class:`~attention_bt.sim.base.BaseModel`:
the same models ``attention-sim`` runs behind its action server and Twist topic),
stepped on an injected :class:`~attention_bt.ports.ManualClock`, and scripted sensors.
Every command is recorded so a test can assert on it. So a behaviour test sees the
robot the simulator shows: the base ramps up and brakes, the head is rate-limited.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from attention_bt.model.geometry import HeadAngles, Pose2D
from attention_bt.model.modes import ModeInbox, ModeRequest
from attention_bt.model.motion import HeadTrajectory
from attention_bt.model.percepts import CameraFrame, FaceFrame, Stamped, VoiceReading
from attention_bt.ports import ManualClock, MoveStatus, Ports, SensorSnapshot
from attention_bt.sim.base import BaseModel
from attention_bt.sim.head import HeadModel, goal_from_trajectory

CENTRE = HeadAngles(0.0, 0.0)

STEP_S = 0.01
"""Longest model step when the clock has moved: the simulator's own loop runs at 50 Hz
or faster, so ten milliseconds keeps the models as fine as it is."""


@dataclass
class Command:
    """One recorded command: what, and when (clock time)."""

    kind: str  # "send", "cancel", "rotate", "stop"
    time: float
    trajectory: HeadTrajectory | None = None
    angle: float = 0.0


class _Stepped:
    """Steps a model up to the clock's time whenever it is looked at."""

    def __init__(self, clock: ManualClock) -> None:
        self.clock = clock
        self._last = clock.now()

    def sync(self) -> None:
        now = self.clock.now()
        while self._last < now - 1e-12:
            dt = min(STEP_S, now - self._last)
            self.advance(dt)
            self._last += dt
        self._last = now

    def advance(self, dt: float) -> None:
        raise NotImplementedError


class FakeHead(_Stepped):
    """The simulator's head model behind the head port, on the injected clock.

    ``fail_next`` makes the next move fail (a rejected goal). ``frozen`` keeps the head
    from moving (a controller that accepts goals and does nothing).
    """

    def __init__(self, clock: ManualClock, log: list[Command], start: HeadAngles = CENTRE) -> None:
        super().__init__(clock)
        self.log = log
        self.model = HeadModel(yaw=start.yaw, pitch=start.pitch)
        self._status = MoveStatus.IDLE
        self.fail_next = False
        self.frozen = False

    def advance(self, dt: float) -> None:
        if self.frozen:
            return
        if self.model.step(dt) and self._status is MoveStatus.ACTIVE:
            self._status = MoveStatus.SUCCEEDED

    def send(self, trajectory: HeadTrajectory) -> None:
        self.sync()
        self.log.append(Command("send", self.clock.now(), trajectory))
        if self.fail_next:
            self.fail_next = False
            self.model.stop()
            self._status = MoveStatus.FAILED
            return
        check = self.model.start(goal_from_trajectory(trajectory))
        self._status = MoveStatus.ACTIVE if check.ok else MoveStatus.FAILED

    def cancel(self) -> None:
        self.sync()
        self.log.append(Command("cancel", self.clock.now()))
        self.model.stop()
        if self._status is MoveStatus.ACTIVE:
            self._status = MoveStatus.IDLE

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
        super().__init__(clock)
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


@dataclass
class ScriptedSensors:
    """Sensor readings a test sets; joints and pose come from the fake robot."""

    head: FakeHead
    base: FakeBase
    clock: ManualClock
    faces: FaceFrame | None = None
    voice: VoiceReading | None = None
    image: CameraFrame | None = None
    publish_joints: bool = True
    publish_pose: bool = True

    def snapshot(self) -> SensorSnapshot:
        now = self.clock.now()
        joints = Stamped(self.head.position(), now) if self.publish_joints else None
        pose = Stamped(Pose2D(0.0, 0.0, self.base.theta()), now) if self.publish_pose else None
        return SensorSnapshot(self.faces, self.voice, joints, pose, self.image)


@dataclass
class FakeRobot:
    """Everything a tree needs, faked: ``ports`` to hand to the factory."""

    clock: ManualClock = field(default_factory=ManualClock)
    log: list[Command] = field(default_factory=list)
    inbox: ModeInbox = field(default_factory=ModeInbox)
    start: HeadAngles = CENTRE

    def __post_init__(self) -> None:
        self.head = FakeHead(self.clock, self.log, self.start)
        self.base = FakeBase(self.clock, self.log)
        self.sensors = ScriptedSensors(self.head, self.base, self.clock)
        self.ports = Ports(self.head, self.base, self.sensors, self.clock, self.inbox)

    def commands(self, kind: str) -> list[Command]:
        return [c for c in self.log if c.kind == kind]

    def request(self, state: str, x: float = 0.0, y: float = 0.0, z: float = 0.0) -> ModeRequest:
        return self.inbox.put(state, x, y, z)
