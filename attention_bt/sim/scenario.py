"""Scenarios of the simulated world: who stands or walks where, speaks when, what moves,
and the robot's imperfections; read from a YAML file.

Pure and ROS-free: every function takes the time, the head angles and the base pose it
needs, so tests can ask "what does the robot see at t = 3 s with the head at yaw 0?"
without a master. The ROS node (:mod:`ros_adapter.sim.node`) turns the answers into
messages.

Conventions are the core's (:mod:`attention_bt.model.geometry`): world x, y in metres as on
``/robotLocalization/pose``, z up from the floor; angles in radians inside the program,
degrees in scenario files, in sound messages and in the ground truth (fields end in
``_deg``). Yaw is positive to the LEFT (counter-clockwise), pitch positive DOWN.

Scenario file (YAML), every key with its unit and default::

    name: one_person            # text, default: the file's stem
    description: ...            # text, default ""
    seed: 1                     # int, seeds the sound noise and the realism; default 0
    repeat: 20                  # s; the whole script repeats with this period; default: never
    robot:                      # initial state; every key optional
      x: 0.0                    # m, default 0
      y: 0.0                    # m, default 0
      theta_deg: 0.0            # degrees CCW, default 0
      head_yaw_deg: 0.0         # degrees, positive left, default 0
      head_pitch_deg: -11.5     # degrees, positive down, default -11.46 (-0.2 rad)
    people:                     # list, may be empty
      - id: "1"                 # face_label_id; default: the person's 1-based index
        position: [1.5, 0.0]    # m, world x, y; required unless path is given
        path:                   # optional: waypoints, linear in between, held outside
          - {t: 0, x: 1.5, y: 0.0}
          - {t: 10, x: 1.5, y: 1.0}
        face_height: 1.6        # m above the floor, default 1.6
        looking: true           # looks at the robot: true, false or [[start, end], ...]
        speaks: [[2, 5]]        # s, intervals of speech, default none
        appear: 0               # s, default 0
        leave: 30               # s, default: never
    objects:                    # list, may be empty: things drawn into the camera
                                # frames, far away (directions, like the panorama)
      - id: "o1"                # text; default "o" + the object's 1-based index
        yaw_deg: 20             # degrees, world yaw of its centre (positive left);
                                # required unless path is given
        pitch_deg: -5           # degrees, positive down, -60 to 60; default 0
        radius_deg: 4           # degrees, its angular radius, (0, 30]; default 4
        path:                   # optional: waypoints in scenario time (as people's),
          - {t: 5, yaw_deg: 20} # linear in between, held before and after; a
          - {t: 8, yaw_deg: 40} # waypoint's missing yaw_deg/pitch_deg is the object's
        colour: [255, 255, 255] # RGB 0-255 of the disc (drawn with a dark rim so it
                                # shows on any background); default white
        appear: 5               # s, default 0
        leave: 15               # s, default: never
    realism:                    # the robot's imperfections, every key optional
      face_latency_s: 0.15      # s, capture -> face message published; default 0.15
      face_jitter_s: 0.03       # s, std dev of a normal extra delay per face message
                                # (total never negative, order kept); default 0.03
      face_miss_rate: 0.10      # fraction (0 to < 1) of face messages dropped; default 0.1
      false_positive_rate: 0.02 # fraction (0 to 1) of published face messages with one
                                # spurious face (new label, no mutual gaze); default 0.02
      label_change_s: 20.0      # s, mean time between changes of a tracked person's
                                # label to a new one; 0 = never; default 20
      sound_latency_s: 0.10     # s, capture -> sound direction published; default 0.1
      head_time_constant_s: 0.04  # s, first-order lag of each head joint behind its
                                # trajectory; 0 = follows it exactly; default 0.04
      frame_latency_s: 0.03     # s, capture (= header.stamp) -> frame published; 0.03
      joint_state_pauses: false # 0.3 s pauses of /joint_states about every 15 s, from
                                # the seed; default false
      fov_scale: 1.0            # the camera's true fields of view over the node's
                                # configured ones, 0.5 to 2; default 1 (as configured)
      distortion_k1: 0.0        # radial lens distortion, -0.3 to 0.3: a ray at
                                # (x, y) = (X/Z, Y/Z) is seen at (x, y)(1 + k1 r^2);
                                # default 0 (none)
      frame_stamp_error_s: 0.0  # s, 0 to 0.2, added to each frame's header.stamp
                                # (stamped later than captured); default 0
      head_fault: none          # none, abort, reject, ignore or vanish: what the head's
                                # action server does during the fault window; default none
      head_fault_start_s: 0.0   # s since the simulator started: the window opens; 0
      head_fault_duration_s: 0.0  # s, the window's length; 0 = no window; default 0

An object *moves* while it is present and between two waypoints of different
directions; the ground truth lists each present object (``objects``: world and
camera-relative direction, whether it is in the image and whether it moves).

``realism:`` absent (or ``realism: robot``) gives the defaults above, the robot;
``realism: ideal`` switches every effect off (instant, exact sensors and a head that
follows its trajectory exactly); a mapping sets the keys it names and keeps the other
defaults; 0 or false switches one effect off. ``attention-sim --ideal`` switches them
all off whatever the file says. The effects: :mod:`attention_bt.sim.realism`.

A bad file raises :class:`ScenarioError` naming the file, the field and the reason.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from attention_bt.model.geometry import (
    HeadAngles,
    Pose2D,
    wrap_angle,
)
from attention_bt.sim.realism import Realism, RealismError, realism_from_value

Interval = tuple[float, float]

DEFAULT_FACE_HEIGHT_M = 1.6
DEFAULT_HEAD_PITCH = -0.2  # rad, the original node's neutral pose

_TOP_KEYS = ("name", "description", "seed", "repeat", "robot", "people", "objects", "realism")
_ROBOT_KEYS = ("x", "y", "theta_deg", "head_yaw_deg", "head_pitch_deg")
_PERSON_KEYS = ("id", "position", "path", "face_height", "looking", "speaks", "appear", "leave")
_OBJECT_KEYS = ("id", "yaw_deg", "pitch_deg", "radius_deg", "path", "colour", "appear", "leave")

DEFAULT_OBJECT_RADIUS = math.radians(4.0)
MAX_OBJECT_RADIUS_DEG = 30.0
MAX_OBJECT_PITCH_DEG = 60.0  # the panorama reaches 65 deg up and down


class ScenarioError(ValueError):
    """A scenario file, field or value the simulator cannot run with."""

    def __init__(self, source: str, field_name: str, reason: str) -> None:
        self.source = source
        self.field = field_name
        self.reason = reason
        super().__init__(f"{source}: field '{field_name}': {reason}")


@dataclass(frozen=True)
class Waypoint:
    """Where a person is at time ``t`` (s): world ``x``, ``y`` (m)."""

    t: float
    x: float
    y: float


def _in_intervals(t: float, intervals: Sequence[Interval]) -> bool:
    return any(start <= t < end for start, end in intervals)


@dataclass(frozen=True)
class Person:
    """One scripted person. Times in seconds of scenario time, positions in metres.

    ``path`` holds at least one waypoint (a standing person has exactly one).
    """

    id: str
    path: tuple[Waypoint, ...]
    face_height: float = DEFAULT_FACE_HEIGHT_M
    looking: tuple[Interval, ...] = ((0.0, math.inf),)
    speaks: tuple[Interval, ...] = ()
    appear: float = 0.0
    leave: float = math.inf

    def position(self, t: float) -> tuple[float, float]:
        """World (x, y) at time ``t``: linear between waypoints, held before and after."""
        pts = self.path
        if t <= pts[0].t or len(pts) == 1:
            return pts[0].x, pts[0].y
        if t >= pts[-1].t:
            return pts[-1].x, pts[-1].y
        for a, b in zip(pts, pts[1:], strict=False):
            if a.t <= t <= b.t:
                f = (t - a.t) / (b.t - a.t)
                return a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)
        return pts[-1].x, pts[-1].y  # pragma: no cover - unreachable

    def present(self, t: float) -> bool:
        """In the room at time ``t`` (appear <= t < leave)."""
        return self.appear <= t < self.leave

    def speaking(self, t: float) -> bool:
        """Present and inside one of the speech intervals."""
        return self.present(t) and _in_intervals(t, self.speaks)

    def looking_at_robot(self, t: float) -> bool:
        """Present and looking at the robot at time ``t``."""
        return self.present(t) and _in_intervals(t, self.looking)


@dataclass(frozen=True)
class Bearing:
    """Where an object is at time ``t`` (s): world ``yaw`` (positive left) and
    ``pitch`` (positive down), radians."""

    t: float
    yaw: float
    pitch: float


@dataclass(frozen=True)
class MovingObject:
    """A far thing the camera sees (a disc of angular ``radius``, rad), still or moving
    along ``path`` (at least one bearing), present from ``appear`` until ``leave``."""

    id: str
    path: tuple[Bearing, ...]
    radius: float = DEFAULT_OBJECT_RADIUS
    colour: tuple[int, int, int] = (255, 255, 255)
    appear: float = 0.0
    leave: float = math.inf

    def direction(self, t: float) -> HeadAngles:
        """World (yaw, pitch) at time ``t``: linear between bearings (the shorter way
        round in yaw), held before and after."""
        pts = self.path
        if t <= pts[0].t or len(pts) == 1:
            return HeadAngles(pts[0].yaw, pts[0].pitch)
        if t >= pts[-1].t:
            return HeadAngles(pts[-1].yaw, pts[-1].pitch)
        for a, b in zip(pts, pts[1:], strict=False):
            if a.t <= t <= b.t:
                f = (t - a.t) / (b.t - a.t)
                yaw = wrap_angle(a.yaw + f * wrap_angle(b.yaw - a.yaw))
                return HeadAngles(yaw, a.pitch + f * (b.pitch - a.pitch))
        return HeadAngles(pts[-1].yaw, pts[-1].pitch)  # pragma: no cover - unreachable

    def present(self, t: float) -> bool:
        """In the room at time ``t`` (appear <= t < leave)."""
        return self.appear <= t < self.leave

    def moving(self, t: float) -> bool:
        """Present and between two bearings of different directions at time ``t``."""
        if not self.present(t):
            return False
        for a, b in zip(self.path, self.path[1:], strict=False):
            if a.t <= t < b.t:
                return a.yaw != b.yaw or a.pitch != b.pitch
        return False


@dataclass(frozen=True)
class Scenario:
    """A scripted world: people, the robot's initial state, a seed, an optional period,
    and the sensor and head imperfections to simulate (``realism``: the robot's
    defaults unless the file says otherwise; :meth:`Realism.ideal` for none)."""

    name: str
    people: tuple[Person, ...] = ()
    description: str = ""
    seed: int = 0
    repeat: float | None = None
    initial_pose: Pose2D = field(default_factory=lambda: Pose2D(0.0, 0.0, 0.0))
    initial_head: HeadAngles = HeadAngles(0.0, DEFAULT_HEAD_PITCH)
    source: str = "(built in)"
    realism: Realism = field(default_factory=Realism)
    objects: tuple[MovingObject, ...] = ()

    def scenario_time(self, t: float) -> float:
        """Seconds since the start folded into the period when the script repeats."""
        if self.repeat is None:
            return t
        return math.fmod(max(t, 0.0), self.repeat)


# ----------------------------------------------------------------------------------
# Loading and validation
# ----------------------------------------------------------------------------------


def _number(source: str, where: str, value: object, *, minimum: float | None = None) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ScenarioError(source, where, f"expected a number, got {value!r}")
    number = float(value)
    if not math.isfinite(number):
        raise ScenarioError(source, where, f"expected a finite number, got {value!r}")
    if minimum is not None and number < minimum:
        raise ScenarioError(source, where, f"expected a number >= {minimum:g}, got {value!r}")
    return number


def _mapping(source: str, where: str, value: object, keys: Sequence[str]) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise ScenarioError(source, where, f"expected a mapping, got {type(value).__name__}")
    for key in value:
        if key not in keys:
            prefix = f"{where}." if where else ""
            raise ScenarioError(
                source, f"{prefix}{key}", f"unknown field (known: {', '.join(keys)})"
            )
    return value


def _intervals(source: str, where: str, value: object) -> tuple[Interval, ...]:
    if not isinstance(value, list):
        raise ScenarioError(source, where, "expected a list of [start, end] intervals in seconds")
    out: list[Interval] = []
    for i, item in enumerate(value):
        here = f"{where}[{i}]"
        if not isinstance(item, list) or len(item) != 2:
            raise ScenarioError(source, here, f"expected [start, end], got {item!r}")
        start = _number(source, f"{here}[0]", item[0], minimum=0.0)
        end = _number(source, f"{here}[1]", item[1])
        if end <= start:
            raise ScenarioError(source, here, f"end {end:g} must be after start {start:g}")
        out.append((start, end))
    return tuple(out)


def _path(source: str, where: str, value: object) -> tuple[Waypoint, ...]:
    if not isinstance(value, list) or not value:
        raise ScenarioError(source, where, "expected a non-empty list of {t, x, y} waypoints")
    points: list[Waypoint] = []
    for i, item in enumerate(value):
        here = f"{where}[{i}]"
        m = _mapping(source, here, item, ("t", "x", "y"))
        for key in ("t", "x", "y"):
            if key not in m:
                raise ScenarioError(source, f"{here}.{key}", "missing")
        wp = Waypoint(
            _number(source, f"{here}.t", m["t"], minimum=0.0),
            _number(source, f"{here}.x", m["x"]),
            _number(source, f"{here}.y", m["y"]),
        )
        if points and wp.t <= points[-1].t:
            raise ScenarioError(source, f"{here}.t", "waypoint times must strictly increase")
        points.append(wp)
    return tuple(points)


def _person(source: str, index: int, value: object) -> Person:
    where = f"people[{index}]"
    m = _mapping(source, where, value, _PERSON_KEYS)
    pid = str(m.get("id", index + 1))
    if not pid.strip():
        raise ScenarioError(source, f"{where}.id", "must not be empty")
    if "path" in m and "position" in m:
        raise ScenarioError(source, where, "give either position or path, not both")
    if "path" in m:
        path = _path(source, f"{where}.path", m["path"])
    elif "position" in m:
        pos = m["position"]
        if not isinstance(pos, list) or len(pos) != 2:
            raise ScenarioError(source, f"{where}.position", f"expected [x, y], got {pos!r}")
        path = (
            Waypoint(
                0.0,
                _number(source, f"{where}.position[0]", pos[0]),
                _number(source, f"{where}.position[1]", pos[1]),
            ),
        )
    else:
        raise ScenarioError(source, f"{where}.position", "missing (or give a path)")
    height = _number(source, f"{where}.face_height", m.get("face_height", DEFAULT_FACE_HEIGHT_M))
    if not 0.3 <= height <= 2.5:
        raise ScenarioError(
            source, f"{where}.face_height", f"expected 0.3 to 2.5 m, got {height:g}"
        )
    looking_raw = m.get("looking", True)
    if isinstance(looking_raw, bool):
        looking: tuple[Interval, ...] = ((0.0, math.inf),) if looking_raw else ()
    else:
        looking = _intervals(source, f"{where}.looking", looking_raw)
    speaks = _intervals(source, f"{where}.speaks", m.get("speaks", []))
    appear = _number(source, f"{where}.appear", m.get("appear", 0.0), minimum=0.0)
    leave_raw = m.get("leave")
    leave = math.inf if leave_raw is None else _number(source, f"{where}.leave", leave_raw)
    if leave <= appear:
        raise ScenarioError(source, f"{where}.leave", f"{leave:g} must be after appear {appear:g}")
    return Person(pid, path, height, looking, speaks, appear, leave)


def _bearings(
    source: str, where: str, value: object, yaw: float | None, pitch: float
) -> tuple[Bearing, ...]:
    if not isinstance(value, list) or not value:
        raise ScenarioError(source, where, "expected a non-empty list of {t, yaw_deg} waypoints")
    points: list[Bearing] = []
    for i, item in enumerate(value):
        here = f"{where}[{i}]"
        m = _mapping(source, here, item, ("t", "yaw_deg", "pitch_deg"))
        if "t" not in m:
            raise ScenarioError(source, f"{here}.t", "missing")
        if "yaw_deg" not in m and yaw is None:
            raise ScenarioError(source, f"{here}.yaw_deg", "missing (and no object yaw_deg)")
        t = _number(source, f"{here}.t", m["t"], minimum=0.0)
        b_yaw = _degrees(source, f"{here}.yaw_deg", m["yaw_deg"]) if "yaw_deg" in m else yaw
        b_pitch = (
            _object_pitch(source, f"{here}.pitch_deg", m["pitch_deg"])
            if "pitch_deg" in m
            else pitch
        )
        assert b_yaw is not None
        if points and t <= points[-1].t:
            raise ScenarioError(source, f"{here}.t", "waypoint times must strictly increase")
        points.append(Bearing(t, b_yaw, b_pitch))
    return tuple(points)


def _degrees(source: str, where: str, value: object) -> float:
    return wrap_angle(math.radians(_number(source, where, value)))


def _object_pitch(source: str, where: str, value: object) -> float:
    pitch = _number(source, where, value)
    if abs(pitch) > MAX_OBJECT_PITCH_DEG:
        raise ScenarioError(
            source, where, f"expected -{MAX_OBJECT_PITCH_DEG:g} to {MAX_OBJECT_PITCH_DEG:g} deg"
        )
    return math.radians(pitch)


def _colour(source: str, where: str, value: object) -> tuple[int, int, int]:
    ok = isinstance(value, list) and len(value) == 3
    if ok:
        assert isinstance(value, list)
        ok = all(isinstance(v, int) and not isinstance(v, bool) and 0 <= v <= 255 for v in value)
    if not ok:
        raise ScenarioError(source, where, f"expected [r, g, b], each 0 to 255, got {value!r}")
    assert isinstance(value, list)
    return int(value[0]), int(value[1]), int(value[2])


def _object(source: str, index: int, value: object) -> MovingObject:
    where = f"objects[{index}]"
    m = _mapping(source, where, value, _OBJECT_KEYS)
    oid = str(m.get("id", f"o{index + 1}"))
    if not oid.strip():
        raise ScenarioError(source, f"{where}.id", "must not be empty")
    yaw = _degrees(source, f"{where}.yaw_deg", m["yaw_deg"]) if "yaw_deg" in m else None
    pitch = _object_pitch(source, f"{where}.pitch_deg", m.get("pitch_deg", 0.0))
    if "path" in m:
        path = _bearings(source, f"{where}.path", m["path"], yaw, pitch)
    elif yaw is not None:
        path = (Bearing(0.0, yaw, pitch),)
    else:
        raise ScenarioError(source, f"{where}.yaw_deg", "missing (or give a path)")
    radius_deg = _number(
        source, f"{where}.radius_deg", m.get("radius_deg", math.degrees(DEFAULT_OBJECT_RADIUS))
    )
    if not 0.0 < radius_deg <= MAX_OBJECT_RADIUS_DEG:
        raise ScenarioError(
            source,
            f"{where}.radius_deg",
            f"expected more than 0 and at most {MAX_OBJECT_RADIUS_DEG:g} deg, got {radius_deg:g}",
        )
    colour = _colour(source, f"{where}.colour", m.get("colour", [255, 255, 255]))
    appear = _number(source, f"{where}.appear", m.get("appear", 0.0), minimum=0.0)
    leave_raw = m.get("leave")
    leave = math.inf if leave_raw is None else _number(source, f"{where}.leave", leave_raw)
    if leave <= appear:
        raise ScenarioError(source, f"{where}.leave", f"{leave:g} must be after appear {appear:g}")
    return MovingObject(oid, path, math.radians(radius_deg), colour, appear, leave)


def scenario_from_dict(data: object, source: str, default_name: str = "scenario") -> Scenario:
    """Build and validate a :class:`Scenario` from parsed YAML (see the module docstring)."""
    if data is None:
        data = {}
    top = _mapping(source, "", data, _TOP_KEYS)
    name = str(top.get("name", default_name))
    description = str(top.get("description", ""))
    seed_raw = top.get("seed", 0)
    if isinstance(seed_raw, bool) or not isinstance(seed_raw, int) or seed_raw < 0:
        raise ScenarioError(source, "seed", f"expected a whole number >= 0, got {seed_raw!r}")
    repeat_raw = top.get("repeat")
    repeat = None if repeat_raw is None else _number(source, "repeat", repeat_raw)
    if repeat is not None and repeat <= 0.0:
        raise ScenarioError(source, "repeat", f"expected a period > 0 s, got {repeat_raw!r}")
    robot = _mapping(source, "robot", top.get("robot", {}) or {}, _ROBOT_KEYS)
    pose = Pose2D(
        _number(source, "robot.x", robot.get("x", 0.0)),
        _number(source, "robot.y", robot.get("y", 0.0)),
        wrap_angle(math.radians(_number(source, "robot.theta_deg", robot.get("theta_deg", 0.0)))),
    )
    head = HeadAngles(
        math.radians(_number(source, "robot.head_yaw_deg", robot.get("head_yaw_deg", 0.0))),
        math.radians(
            _number(
                source,
                "robot.head_pitch_deg",
                robot.get("head_pitch_deg", math.degrees(DEFAULT_HEAD_PITCH)),
            )
        ),
    )
    people_raw = top.get("people", []) or []
    if not isinstance(people_raw, list):
        raise ScenarioError(source, "people", "expected a list of people")
    people = tuple(_person(source, i, p) for i, p in enumerate(people_raw))
    ids = [p.id for p in people]
    for i, pid in enumerate(ids):
        if pid in ids[:i]:
            raise ScenarioError(source, f"people[{i}].id", f"id {pid!r} used twice")
    objects_raw = top.get("objects", []) or []
    if not isinstance(objects_raw, list):
        raise ScenarioError(source, "objects", "expected a list of objects")
    objects = tuple(_object(source, i, o) for i, o in enumerate(objects_raw))
    oids = [o.id for o in objects]
    for i, oid in enumerate(oids):
        if oid in oids[:i]:
            raise ScenarioError(source, f"objects[{i}].id", f"id {oid!r} used twice")
    try:
        realism = realism_from_value(top.get("realism"))
    except RealismError as err:
        raise ScenarioError(source, err.field, err.reason) from None
    return Scenario(
        name=name,
        people=people,
        description=description,
        seed=seed_raw,
        repeat=repeat,
        initial_pose=pose,
        initial_head=head,
        source=source,
        realism=realism,
        objects=objects,
    )


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario YAML file; :class:`ScenarioError` names file and field."""
    file = Path(path)
    try:
        text = file.read_text(encoding="utf-8")
    except OSError as err:
        raise ScenarioError(str(file), "(file)", f"cannot read: {err.strerror}") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as err:
        raise ScenarioError(str(file), "(file)", f"not valid YAML: {err}") from None
    return scenario_from_dict(data, str(file), default_name=file.stem)
