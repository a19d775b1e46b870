"""A test rig for the attention behaviours: fake robot, scripted world, fake time.

- :class:`World` holds people (and a voice, and optionally a panorama) at fixed
  *world* angles and turns them into what the sensors would report from the fake
  head's pose at that moment: face pixels through
  :func:`attention_bt.model.geometry.head_to_pixel`, a head-relative voice direction, a
  VGA camera view. Every reading carries the head angles at "image time".
- :class:`Rig` builds the whole tree, one subtree or a single behaviour on
  :class:`attention_bt.sim.fakes.FakeRobot` ports, and ticks it: the world publishes,
  the tree ticks, the :class:`~attention_bt.ports.ManualClock` moves 50 ms. Time moves
  only that way; nothing sleeps.

Angles given to the helpers are DEGREES (tests read better); everything stored is
radians, as in the core. World yaw is counter-clockwise from the robot's start
heading, so while the base has not turned it equals the base-frame ("absolute") yaw.
"""

from __future__ import annotations

import math
import random
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt
import py_trees
from py_trees.common import Status

from attention_bt.behaviours.base import AttentionBehaviour
from attention_bt.behaviours.inputs import Inputs2BB
from attention_bt.blackboard import DEFAULT_NAMESPACE, AttentionStatus, key
from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import CameraSpec, HeadAngles, head_to_pixel, in_image, wrap_angle
from attention_bt.model.modes import ModeRequest
from attention_bt.model.percepts import CameraFrame, Face, FaceFrame, VoiceReading
from attention_bt.sim.fakes import CENTRE, Command, FakeRobot
from trees import create_attention_tree

TICK_S = 0.05
MISSING = object()


def rad(degrees: float) -> float:
    return math.radians(degrees)


def deg(radians: float) -> float:
    return math.degrees(radians)


# ----------------------------------------------------------------------------------
# The world
# ----------------------------------------------------------------------------------


@dataclass
class Person:
    """Someone at fixed world angles (radians; pitch positive DOWN) and depth (m)."""

    yaw: float
    pitch: float
    depth: float  # 0: the detector reports unknown depth
    mutual_gaze: bool = False
    label: str = ""
    visible: bool = True


class Panorama:
    """A wide rgb8 picture of the world, spaced like the camera's linear pixel model.

    Column ``cx - yaw_deg * sx`` and row ``cy + pitch_deg * sy`` show world direction
    (yaw, pitch), with ``sx = W / hfov_deg`` and ``sy = H / vfov_deg``, so that a
    camera view is a plain crop and agrees with
    :func:`attention_bt.model.geometry.pixel_to_head` to a pixel.
    """

    def __init__(
        self, camera: CameraSpec, yaw_span_deg: float = 200.0, pitch_span_deg: float = 110.0
    ) -> None:
        self.camera = camera
        self.sx = camera.width / math.degrees(camera.hfov)
        self.sy = camera.height / math.degrees(camera.vfov)
        self.width = int(yaw_span_deg * self.sx) + camera.width
        self.height = int(pitch_span_deg * self.sy) + camera.height
        self.cx = self.width / 2.0
        self.cy = self.height / 2.0
        self.pixels: npt.NDArray[np.uint8] = np.full((self.height, self.width, 3), 20, np.uint8)

    def column(self, yaw: float) -> float:
        return self.cx - math.degrees(yaw) * self.sx

    def row(self, pitch: float) -> float:
        return self.cy + math.degrees(pitch) * self.sy

    def add_blob(self, yaw: float, pitch: float, radius_px: float = 12.0, value: int = 255) -> None:
        """A bright disc (a lamp, a poster) at world direction (yaw, pitch), radians."""
        c, r = self.column(yaw), self.row(pitch)
        ys, xs = np.ogrid[: self.height, : self.width]
        disc = (xs + 0.5 - c) ** 2 + (ys + 0.5 - r) ** 2 <= radius_px**2
        self.pixels[disc] = value

    def view(self, looking: HeadAngles) -> npt.NDArray[np.uint8]:
        """The camera image with its optical axis on world direction ``looking``."""
        w, h = self.camera.width, self.camera.height
        x0 = int(round(self.column(looking.yaw) - w / 2.0))
        y0 = int(round(self.row(looking.pitch) - h / 2.0))
        if x0 < 0 or y0 < 0 or x0 + w > self.width or y0 + h > self.height:
            raise ValueError(f"the panorama does not reach {looking}")
        return np.ascontiguousarray(self.pixels[y0 : y0 + h, x0 : x0 + w])


class World:
    """People, a voice and a picture around a :class:`FakeRobot`, seen from its head.

    :meth:`publish` puts consistent readings into the fake sensors, stamped now, with
    the head angles at image time. Directions are world angles: the base turning
    moves them in the base frame, as it should.
    """

    def __init__(self, robot: FakeRobot, config: AttentionConfig) -> None:
        self.robot = robot
        self.config = config
        self.camera = config.camera_spec()
        self.people: list[Person] = []
        self.voice_yaw: float | None = None  # world yaw of a speaker
        self.detector_on = True  # publish face messages (possibly with no face)
        self.panorama: Panorama | None = None
        self.frames = 0

    # -- scripting ------------------------------------------------------------------

    def add_person(
        self,
        yaw_deg: float,
        pitch_deg: float = 0.0,
        depth: float = 1.5,
        mutual_gaze: bool = False,
        label: str = "",
    ) -> Person:
        person = Person(rad(yaw_deg), rad(pitch_deg), depth, mutual_gaze, label)
        self.people.append(person)
        return person

    def speak_from(self, yaw_deg: float | None) -> None:
        """A voice from world yaw ``yaw_deg`` (None: silence)."""
        self.voice_yaw = None if yaw_deg is None else rad(yaw_deg)

    def show(self, panorama: Panorama) -> None:
        self.panorama = panorama

    # -- what the sensors see -------------------------------------------------------

    def base_heading(self) -> float:
        return self.robot.base.theta()

    def looking(self, head: HeadAngles | None = None) -> HeadAngles:
        """World direction of the optical axis (yaw counter-clockwise, pitch down)."""
        h = head or self.robot.head.position()
        return HeadAngles(wrap_angle(self.base_heading() + h.yaw), h.pitch)

    def pixel_of(self, person: Person, head: HeadAngles) -> tuple[float, float]:
        dyaw = wrap_angle(person.yaw - self.base_heading() - head.yaw)
        dpitch = person.pitch - head.pitch
        return head_to_pixel(
            dyaw,
            dpitch,
            self.camera,
            self.config.x_offset_to_head_yaw,
            self.config.y_offset_to_head_pitch,
        )

    def face_frame(self, stamp: float) -> FaceFrame:
        head = self.robot.head.position()
        faces = []
        for index, person in enumerate(self.people, start=1):
            if not person.visible:
                continue
            x, y = self.pixel_of(person, head)
            if in_image(x, y, self.camera):
                faces.append(Face(index, x, y, person.depth, person.mutual_gaze, person.label))
        return FaceFrame(tuple(faces), stamp, head)

    def voice_reading(self, stamp: float) -> VoiceReading | None:
        if self.voice_yaw is None:
            return None
        head = self.robot.head.position()
        return VoiceReading(
            wrap_angle(self.voice_yaw - self.base_heading() - head.yaw), stamp, head
        )

    def camera_frame(self, stamp: float) -> CameraFrame | None:
        if self.panorama is None:
            return None
        head = self.robot.head.position()
        self.frames += 1
        return CameraFrame(self.panorama.view(self.looking(head)), stamp, self.frames, head)

    def publish(self) -> None:
        now = self.robot.clock.now()
        sensors = self.robot.sensors
        sensors.faces = self.face_frame(now) if self.detector_on else None
        sensors.voice = self.voice_reading(now)
        frame = self.camera_frame(now)
        if frame is not None:
            sensors.image = frame


# ----------------------------------------------------------------------------------
# The rig
# ----------------------------------------------------------------------------------


@dataclass
class TickRecord:
    """What happened in one tick: its clock time and the statuses of visited nodes."""

    time: float
    visited: dict[str, Status] = field(default_factory=dict)  # by name (last one wins)
    nodes: list[py_trees.behaviour.Behaviour] = field(default_factory=list)


class Rig:
    """A tree (or one behaviour) on fake ports, ticked at 20 Hz on a manual clock.

    ``world.publish()`` runs before each tick unless ``scripted`` is set (then the
    test writes ``robot.sensors`` itself).
    """

    def __init__(
        self,
        config: AttentionConfig | None = None,
        *,
        start: HeadAngles = CENTRE,
        namespace: str = DEFAULT_NAMESPACE,
        with_modes: bool = True,
    ) -> None:
        self.config = config or AttentionConfig()
        self.namespace = namespace
        self.robot = FakeRobot(start=start)
        if not with_modes:
            self.robot.ports.modes = None
        self.world = World(self.robot, self.config)
        self.scripted = False
        self.root: py_trees.behaviour.Behaviour | None = None
        self.tree: py_trees.trees.BehaviourTree | None = None
        self._leaves: list[py_trees.behaviour.Behaviour] = []
        self._snapshot = py_trees.visitors.SnapshotVisitor()
        self.history: list[TickRecord] = []

    # -- building -------------------------------------------------------------------

    @classmethod
    def attention(
        cls,
        config: AttentionConfig | None = None,
        *,
        rng: random.Random | None = None,
        start: HeadAngles = CENTRE,
        namespace: str = DEFAULT_NAMESPACE,
    ) -> Rig:
        """The whole attention tree (root included), owning the mode key."""
        rig = cls(config, start=start, namespace=namespace)
        rig.use_tree(create_attention_tree(rig.config, rig.robot.ports, namespace, rng))
        return rig

    def use_tree(self, root: py_trees.behaviour.Behaviour) -> None:
        self.root = root
        self.tree = py_trees.trees.BehaviourTree(root)
        self.tree.add_visitor(self._snapshot)
        self.tree.setup(ports=self.robot.ports)

    def single(self, behaviour: AttentionBehaviour, inputs: bool = True) -> AttentionBehaviour:
        """Tick ``behaviour`` on its own, after Inputs2BB (unless ``inputs`` is False)."""
        leaves: list[py_trees.behaviour.Behaviour] = []
        if inputs:
            leaves.append(Inputs2BB(self.config, namespace=self.namespace))
        leaves.append(behaviour)
        for leaf in leaves:
            leaf.setup(ports=self.robot.ports)
        self._leaves = leaves
        return behaviour

    # -- running --------------------------------------------------------------------

    def tick(self, n: int = 1) -> None:
        for _ in range(n):
            self.tick_once()

    def tick_once(self) -> None:
        if not self.scripted:
            self.world.publish()
        now = self.robot.clock.now()
        record = TickRecord(now)
        if self.tree is not None:
            self.tree.tick()
            by_id = {node.id: node for node in self.tree.root.iterate()}
            visited = self._snapshot.visited
            record.nodes = [by_id[uid] for uid in visited if uid in by_id]
            record.visited = {by_id[uid].name: st for uid, st in visited.items() if uid in by_id}
        else:
            for leaf in self._leaves:
                leaf.tick_once()
                record.nodes.append(leaf)
                record.visited[leaf.name] = leaf.status
        self.history.append(record)
        self.robot.clock.advance(TICK_S)

    def tick_until(
        self, done: Callable[[], bool], limit: int = 2000, what: str = "the condition"
    ) -> int:
        """Tick until ``done()`` holds after a tick; the number of ticks it took."""
        for count in range(1, limit + 1):
            self.tick_once()
            if done():
                return count
        raise AssertionError(f"{what} did not hold within {limit} ticks")

    def request(self, state: str, x: float = 0.0, y: float = 0.0, z: float = 0.0) -> ModeRequest:
        return self.robot.request(state, x, y, z)

    # -- reading --------------------------------------------------------------------

    def read(self, name: str, default: Any = MISSING) -> Any:
        """The blackboard value of schema key ``name`` under the rig's namespace."""
        try:
            return py_trees.blackboard.Blackboard.get(key(self.namespace, name))
        except KeyError:
            if default is MISSING:
                raise
            return default

    def write(self, name: str, value: Any) -> None:
        """Script a blackboard value (as if its owner had written it)."""
        py_trees.blackboard.Blackboard.set(key(self.namespace, name), value)

    def status(self) -> AttentionStatus | None:
        status: AttentionStatus | None = self.read("status", None)
        return status

    def status_pair(self) -> tuple[str, int] | None:
        status = self.status()
        return None if status is None else (status.state, status.value)

    def node(self, name: str) -> py_trees.behaviour.Behaviour:
        """The one node called ``name`` (found by name, never by index)."""
        assert self.root is not None, "no tree built"
        found = [n for n in self.root.iterate() if n.name == name]
        assert len(found) == 1, f"expected one node named {name!r}, found {len(found)}"
        return found[0]

    @property
    def log(self) -> list[Command]:
        return self.robot.log

    def commands(self, kind: str | None = None) -> list[Command]:
        return [c for c in self.robot.log if kind is None or c.kind == kind]

    def head(self) -> HeadAngles:
        return self.robot.head.position()

    def goal_angles(self) -> HeadAngles | None:
        goal = self.read("goal", None)
        return None if goal is None else goal.angles


def attention_leaves(root: py_trees.behaviour.Behaviour) -> Iterable[AttentionBehaviour]:
    for node in root.iterate():
        if isinstance(node, AttentionBehaviour):
            yield node


def sent_targets(rig: Rig) -> list[HeadAngles]:
    """The final joint angles of every head trajectory sent, in order."""
    return [c.trajectory.target for c in rig.commands("send") if c.trajectory is not None]
