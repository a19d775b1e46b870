"""A test rig for the attention behaviours: fake robot, scripted world, fake time.

- :class:`World` places people (and a voice, and optionally a panorama of lamps, and
  objects that move over it: :meth:`World.add_object`, :meth:`World.move_object`)
  around a :class:`~attention_bt.sim.fakes.FakeRobot` and reports what its sensors see
  through the simulator's own models (:mod:`attention_bt.sim.world` projects each face
  from its 3-D position through Pepper's head kinematics and the camera;
  :mod:`attention_bt.sim.camera` renders the frames). Every reading carries the head
  angles at "image time".
- :class:`Rig` builds the whole tree, one subtree or a single behaviour on the fake
  robot's ports, and ticks it: the world publishes, the tree ticks, the
  :class:`~attention_bt.ports.ManualClock` moves 50 ms. Time moves only that way;
  nothing sleeps.

Angles given to the helpers are DEGREES (tests read better); everything stored is
radians, as in the core. A person is placed where the camera looks with the head at
(yaw, pitch) from the start pose, ``depth`` metres away, so looking at them needs
about those head angles (exactly those from the start pose; the camera sits 0.18 m
from the head's pivot, so from elsewhere they appear a degree or so off).
"""

from __future__ import annotations

import dataclasses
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
from attention_bt.model.geometry import CameraSpec, HeadAngles, Pose2D, wrap_angle
from attention_bt.model.kinematics import camera_ray
from attention_bt.model.modes import ModeRequest
from attention_bt.model.percepts import Face
from attention_bt.sim import camera as sim_camera
from attention_bt.sim import world as sim_world
from attention_bt.sim.fakes import CENTRE, Command, FakeRobot
from attention_bt.sim.lens import Lens
from trees import AttentionTree, create_attention_tree

TICK_S = 0.05
MISSING = object()


def rad(degrees: float) -> float:
    return math.radians(degrees)


def deg(radians: float) -> float:
    return math.degrees(radians)


def status_of(behaviour: py_trees.behaviour.Behaviour) -> Status:
    """``behaviour.status``, read afresh: after a tick, where mypy would keep the status
    narrowed by an earlier assert (it does not know that ticking changes it)."""
    return behaviour.status


# ----------------------------------------------------------------------------------
# The world
# ----------------------------------------------------------------------------------


@dataclass
class Person:
    """Someone standing still where the camera looks at head angles (yaw, pitch) (rad)
    from the start pose, ``depth`` m away (0: the detector reports unknown depth).

    ``mutual_gaze``: the person looks at the robot (the detector then reports mutual
    gaze when the face is near the image centre and close, as the simulator's does).
    """

    yaw: float
    pitch: float
    depth: float
    mutual_gaze: bool = False
    label: str = ""
    visible: bool = True

    UNKNOWN_DEPTH_PLACED_M = 2.0  # where a person of unknown depth actually stands

    def as_simulated(self, pid: str) -> sim_world.Person:
        distance = self.depth if self.depth > 0.0 else self.UNKNOWN_DEPTH_PLACED_M
        origin, direction = camera_ray(HeadAngles(self.yaw, self.pitch), Pose2D(0.0, 0.0, 0.0))
        x, y, z = (origin + distance * direction).tolist()
        looking = ((0.0, math.inf),) if self.mutual_gaze else ()
        return sim_world.Person(pid, (sim_world.Waypoint(0.0, x, y),), z, looking)


class Panorama(sim_camera.Panorama):
    """A dark room with bright lamps: the simulator's panorama, with its own picture.

    Scaled like the camera (as many panorama pixels a degree as the image has across),
    so a lamp of ``radius_px`` looks that big in the frames.
    """

    def __init__(self, camera: CameraSpec) -> None:
        self.camera = camera
        ppd = camera.width / math.degrees(camera.hfov)
        extent = 65.0
        image = np.full((round(2 * extent * ppd), round(360.0 * ppd), 3), 20, np.uint8)
        super().__init__(ppd, extent, image=image)

    def add_blob(self, yaw: float, pitch: float, radius_px: float = 12.0, value: int = 255) -> None:
        """A bright disc (a lamp, a poster) at world direction (yaw, pitch), radians."""
        c, r = self.column(yaw), self.row(pitch)
        ys, xs = np.ogrid[: self.height, : self.width]
        dx = np.minimum(np.abs(xs + 0.5 - c), self.width - np.abs(xs + 0.5 - c))
        disc = dx**2 + (ys + 0.5 - r) ** 2 <= radius_px**2
        self.image[disc] = value
        self.padded[:, : self.width][disc] = value
        self.padded[:, self.width :] = self.image[:, : self.pad]


@dataclass(frozen=True)
class Delays:
    """How late the rig's sensors report what they captured (seconds): by default the
    robot's (and the controller's configured) latencies; :data:`NO_DELAY` for none."""

    faces: float = 0.15
    voice: float = 0.10
    image: float = 0.03


NO_DELAY = Delays(0.0, 0.0, 0.0)


class World:
    """People, a voice and a picture around a :class:`FakeRobot`, seen from its head.

    :meth:`publish` captures what the sensors see now (with the head where it is now)
    and delivers each reading when it arrives, ``delays`` later, through the robot's
    sensor cache, which dates it back and gives it the pose of its capture. The base
    turning moves everything in the base frame, as it should. The sensors were running
    before the test began: the first publish also delivers, at once, what they
    captured a delay before (the world as scripted, the robot at rest).
    """

    def __init__(self, robot: FakeRobot, config: AttentionConfig, delays: Delays) -> None:
        self.robot = robot
        self.config = config
        self.camera = config.camera_spec()
        self.delays = delays
        self.people: list[Person] = []
        self.walkers: list[sim_world.Person] = []  # people on the move, the simulator's
        self.voice_yaw: float | None = None  # world yaw of a speaker
        self.detector_on = True  # publish face messages (possibly with no face)
        self.panorama: sim_camera.Panorama | None = None
        self.objects: list[sim_world.MovingObject] = []  # drawn over the panorama
        self.lens: Lens | None = None  # the camera as it really is (None: as configured)
        self.frame_stamp_error_s = 0.0  # frames stamped this much after their capture
        self.frames = 0
        self._in_flight: list[tuple[float, int, Callable[[float], object]]] = []
        self._sent = 0
        self._primed = False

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

    def add_walker(
        self, path: list[tuple[float, float, float]], face_height: float = 1.6, label: str = ""
    ) -> sim_world.Person:
        """Someone walking through (t s, x m, y m) waypoints of the world, looking at
        the robot: the simulator's own person, numbered after the standing ones."""
        waypoints = tuple(sim_world.Waypoint(t, x, y) for t, x, y in path)
        walker = sim_world.Person(label or f"w{len(self.walkers) + 1}", waypoints, face_height)
        self.walkers.append(walker)
        return walker

    def speak_from(self, yaw_deg: float | None) -> None:
        """A voice from world yaw ``yaw_deg`` (None: silence)."""
        self.voice_yaw = None if yaw_deg is None else rad(yaw_deg)

    def show(self, panorama: sim_camera.Panorama | None) -> None:
        """The picture the camera sees (a rig :class:`Panorama` of lamps, or the
        simulator's photographs); None: the camera publishes nothing."""
        self.panorama = panorama

    def add_object(
        self,
        yaw_deg: float,
        pitch_deg: float = 0.0,
        radius_deg: float = 4.0,
        colour: tuple[int, int, int] = (255, 255, 255),
    ) -> str:
        """A disc (the simulator's object) still at world direction (yaw, pitch), drawn
        over the panorama from now on; its id, for :meth:`move_object`."""
        now = self.robot.clock.now()
        oid = f"o{len(self.objects) + 1}"
        path = (sim_world.Bearing(now, rad(yaw_deg), rad(pitch_deg)),)
        self.objects.append(sim_world.MovingObject(oid, path, rad(radius_deg), colour, now))
        return oid

    def move_object(self, oid: str, yaw_deg: float, pitch_deg: float, seconds: float) -> None:
        """Object ``oid`` moves from where it is now to (yaw, pitch), linearly, in
        ``seconds`` from now, and stays there."""
        now = self.robot.clock.now()
        k = next(i for i, o in enumerate(self.objects) if o.id == oid)
        obj = self.objects[k]
        here = obj.direction(now)
        path = (
            sim_world.Bearing(now, here.yaw, here.pitch),
            sim_world.Bearing(now + seconds, rad(yaw_deg), rad(pitch_deg)),
        )
        self.objects[k] = dataclasses.replace(obj, path=path)

    def object_views(self, head: HeadAngles) -> list[sim_world.ObjectView]:
        """The objects, where they are now, as the simulator's camera sees them."""
        pose = Pose2D(0.0, 0.0, self.base_heading())
        now = self.robot.clock.now()
        return sim_world.observe_objects(self.objects, now, head, pose, self.camera)

    # -- what the sensors see -------------------------------------------------------

    def base_heading(self) -> float:
        return self.robot.base.theta()

    def looking(self, head: HeadAngles | None = None) -> HeadAngles:
        """World direction of the optical axis (yaw counter-clockwise, pitch down)."""
        h = head or self.robot.head.position()
        return HeadAngles(wrap_angle(self.base_heading() + h.yaw), h.pitch)

    def views(self, head: HeadAngles) -> list[tuple[int, Person, sim_world.PersonView]]:
        """Each standing person present, numbered from 1, as the simulator sees them."""
        present = [(i, p) for i, p in enumerate(self.people, start=1) if p.visible]
        simulated = [p.as_simulated(str(i)) for i, p in present]
        pose = Pose2D(0.0, 0.0, self.base_heading())
        seen = sim_world.observe(simulated, 0.0, head, pose, self.camera)
        return [(i, p, v) for (i, p), v in zip(present, seen, strict=True)]

    def walker_views(self, head: HeadAngles) -> list[sim_world.PersonView]:
        """The walkers, where they are now, as the simulator sees them."""
        pose = Pose2D(0.0, 0.0, self.base_heading())
        now = self.robot.clock.now()
        return sim_world.observe(self.walkers, now, head, pose, self.camera)

    def faces_seen(self, head: HeadAngles) -> tuple[Face, ...]:
        standing = [
            Face(i, v.x_px, v.y_px, v.distance if p.depth > 0.0 else 0.0, v.mutual_gaze, p.label)
            for i, p, v in self.views(head)
            if v.visible
        ]
        first = len(self.people) + 1
        walking = [
            Face(first + k, v.x_px, v.y_px, v.distance, v.mutual_gaze, v.person.id)
            for k, v in enumerate(self.walker_views(head))
            if v.visible
        ]
        return tuple(standing + walking)

    def voice_heard(self, head: HeadAngles) -> float | None:
        if self.voice_yaw is None:
            return None
        return wrap_angle(self.voice_yaw - self.base_heading() - head.yaw)

    def frame_seen(self, head: HeadAngles) -> npt.NDArray[np.uint8] | None:
        if self.panorama is None:
            return None
        camera = sim_camera.SimCamera(self.camera, self.panorama, self.lens)
        looking = self.looking(head)
        shown = [v for _, _, v in self.views(head)] + self.walker_views(head)
        return camera.render(looking.yaw, looking.pitch, shown, self.object_views(head))

    def publish(self) -> None:
        """Capture now; deliver whatever has arrived by now."""
        now = self.robot.clock.now()
        if not self._primed:  # what the running sensors captured just before the start
            self._primed = True
            self._capture(now, self.delays, 0.0)
        self._capture(now, self.delays, 1.0)
        due = sorted(m for m in self._in_flight if m[0] <= now + 1e-9)
        self._in_flight = [m for m in self._in_flight if m[0] > now + 1e-9]
        for arrival, _, deliver in due:
            deliver(min(arrival, now))

    def _capture(self, now: float, delays: Delays, late: float) -> None:
        """Capture the world now; each reading arrives ``late`` times its delay later
        (0: at once, as if captured a delay ago with the robot as it is now)."""
        head = self.robot.head.position()
        sensors = self.robot.sensors
        if self.detector_on:
            faces = self.faces_seen(head)
            self._send(now + late * delays.faces, lambda t: sensors.put_faces(faces, t))
        yaw = self.voice_heard(head)
        if yaw is not None:
            heard = yaw
            self._send(now + late * delays.voice, lambda t: sensors.put_voice(heard, t))
        pixels = self.frame_seen(head)
        if pixels is not None:
            self.frames += 1
            frame = pixels
            taken = now - (1.0 - late) * delays.image + self.frame_stamp_error_s
            self._send(now + late * delays.image, lambda t: sensors.put_image(frame, taken, t))

    def _send(self, arrival: float, deliver: Callable[[float], object]) -> None:
        self._sent += 1
        self._in_flight.append((arrival, self._sent, deliver))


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
        delays: Delays | None = None,
    ) -> None:
        self.config = config or AttentionConfig()
        self.namespace = namespace
        self.robot = FakeRobot(
            start=start,
            face_latency_s=self.config.face_detection_latency_s,
            sound_latency_s=self.config.sound_localization_latency_s,
            camera=self.config.camera_spec(),
        )
        if not with_modes:
            self.robot.ports.modes = None
        if delays is None:  # the world is as late as the controller is told it is
            c = self.config
            delays = Delays(c.face_detection_latency_s, c.sound_localization_latency_s, 0.03)
        self.world = World(self.robot, self.config, delays)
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
        delays: Delays | None = None,
    ) -> Rig:
        """The whole attention tree (root included), owning the mode key."""
        rig = cls(config, start=start, namespace=namespace, delays=delays)
        rig.use_tree(create_attention_tree(rig.config, rig.robot.ports, namespace, rng))
        return rig

    def use_tree(self, root: py_trees.behaviour.Behaviour) -> None:
        self.root = root
        self.tree = AttentionTree(root)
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

    def tick_perceived(self) -> None:
        """Tick until what the world shows now has reached the tree: one tick for the
        capture, and as many as the slowest sensor's delay takes to arrive."""
        d = self.world.delays
        self.tick(1 + math.ceil(max(d.faces, d.voice, d.image) / TICK_S - 1e-9))

    def tick_confirmed(self, limit: int = 10) -> int:
        """Tick until social mode no longer waits to see new faces in a second message
        (it chooses a face on its second, ``FACE_FRAMES_TO_CHOOSE``); at least once."""

        def chosen() -> bool:
            assert self.root is not None
            return not any(
                "seen in one message only" in node.feedback_message for node in self.root.iterate()
            )

        return self.tick_until(chosen, limit, "a face confirmed by its second message")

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
