"""Recording ports and a kinematic head, for tests, benchmarks and examples (no ROS).

:class:`FakeRobot` bundles a head that follows the trajectories it is sent over an
injected :class:`~attention_bt.ports.ManualClock`, a base that turns by what it is
told, and scripted sensors; every command is recorded so a test can assert on it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from attention_bt.model.geometry import HeadAngles, Pose2D, wrap_angle
from attention_bt.model.modes import ModeInbox, ModeRequest
from attention_bt.model.motion import HeadTrajectory
from attention_bt.model.percepts import CameraFrame, FaceFrame, Stamped, VoiceReading
from attention_bt.ports import ManualClock, MoveStatus, Ports, SensorSnapshot

CENTRE = HeadAngles(0.0, 0.0)


@dataclass
class Command:
    """One recorded command: what, and when (clock time)."""

    kind: str  # "send", "cancel", "rotate", "stop"
    time: float
    trajectory: HeadTrajectory | None = None
    angle: float = 0.0


class FakeHead:
    """A head that follows sent trajectories exactly, on the injected clock.

    ``fail_next`` makes the next move fail (a rejected goal). ``frozen`` keeps the head
    from moving (a controller that accepts goals and does nothing).
    """

    def __init__(self, clock: ManualClock, log: list[Command], start: HeadAngles = CENTRE) -> None:
        self.clock = clock
        self.log = log
        self._held = start
        self._traj: HeadTrajectory | None = None
        self._started = 0.0
        self._status = MoveStatus.IDLE
        self.fail_next = False
        self.frozen = False

    def send(self, trajectory: HeadTrajectory) -> None:
        self._held = self.position()
        self.log.append(Command("send", self.clock.now(), trajectory))
        if self.fail_next:
            self.fail_next = False
            self._traj, self._status = None, MoveStatus.FAILED
            return
        self._traj, self._started, self._status = trajectory, self.clock.now(), MoveStatus.ACTIVE

    def cancel(self) -> None:
        self.log.append(Command("cancel", self.clock.now()))
        self._held = self.position()
        self._traj = None
        if self._status is MoveStatus.ACTIVE:
            self._status = MoveStatus.IDLE

    def position(self) -> HeadAngles:
        if self._traj is None or self.frozen:
            return self._held
        return self._traj.at(self.clock.now() - self._started)

    def status(self) -> MoveStatus:
        traj = self._traj
        if (
            traj is not None
            and not self.frozen
            and self.clock.now() - self._started >= traj.duration
        ):
            self._held, self._traj, self._status = traj.target, None, MoveStatus.SUCCEEDED
        return self._status


class FakeBase:
    """A base that turns at ``rate`` rad/s toward where it was told, on the clock."""

    def __init__(self, clock: ManualClock, log: list[Command], rate: float = 1.0) -> None:
        self.clock = clock
        self.log = log
        self.rate = rate
        self._theta = 0.0
        self._goal = 0.0
        self._last = clock.now()

    def rotate(self, angle: float) -> None:
        self._advance()
        self.log.append(Command("rotate", self.clock.now(), angle=angle))
        self._goal = self._theta + angle

    def stop(self) -> None:
        self._advance()
        self.log.append(Command("stop", self.clock.now()))
        self._goal = self._theta

    def _advance(self) -> None:
        now = self.clock.now()
        step = self.rate * (now - self._last)
        self._last = now
        diff = self._goal - self._theta
        self._theta += max(-step, min(step, diff))

    def theta(self) -> float:
        self._advance()
        return self._theta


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
        pose = (
            Stamped(Pose2D(0.0, 0.0, wrap_angle(self.base.theta())), now)
            if self.publish_pose
            else None
        )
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
