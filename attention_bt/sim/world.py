"""The simulated world as the simulator asks it each tick: a scenario plus a seeded
noise source (:class:`World`).

The parts, one concept each: :mod:`attention_bt.sim.scenario` (people, objects and
their paths, read from a scenario file), :mod:`attention_bt.sim.views` (what the camera
and the sound localiser would report), :mod:`attention_bt.sim.truth` (the ground
truth). Their names are re-exported here, so ``sim.world.observe`` and the rest keep
working for the code that imports them from one place."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from attention_bt.model.geometry import (
    CameraSpec,
    HeadAngles,
    Pose2D,
)
from attention_bt.model.kinematics import PEPPER_TOP_CAMERA, HeadKinematics
from attention_bt.sim.lens import Lens
from attention_bt.sim.scenario import (
    DEFAULT_FACE_HEIGHT_M,
    DEFAULT_HEAD_PITCH,
    Bearing,
    Interval,
    MovingObject,
    Person,
    Scenario,
    ScenarioError,
    Waypoint,
    load_scenario,
    scenario_from_dict,
)
from attention_bt.sim.truth import ground_truth
from attention_bt.sim.views import (
    FACE_SIZE_M,
    MAX_FACE_DISTANCE_M,
    MUTUAL_GAZE_CONE,
    MUTUAL_GAZE_DISTANCE_M,
    ObjectView,
    PersonView,
    camera_relative,
    observe,
    observe_objects,
    sound_direction_deg,
    speaker,
    visible_faces,
)

__all__ = [
    "Bearing",
    "DEFAULT_FACE_HEIGHT_M",
    "DEFAULT_HEAD_PITCH",
    "FACE_SIZE_M",
    "Interval",
    "MAX_FACE_DISTANCE_M",
    "MUTUAL_GAZE_CONE",
    "MUTUAL_GAZE_DISTANCE_M",
    "MovingObject",
    "ObjectView",
    "Person",
    "PersonView",
    "Scenario",
    "ScenarioError",
    "Waypoint",
    "World",
    "camera_relative",
    "ground_truth",
    "load_scenario",
    "observe",
    "observe_objects",
    "scenario_from_dict",
    "sound_direction_deg",
    "speaker",
    "visible_faces",
]


class World:
    """A scenario plus the seeded noise source: what the node asks each tick.

    ``lens``: the world camera as it really is (true fields of view, distortion); by
    default ``camera`` itself, undistorted (the node's own model).
    """

    def __init__(
        self,
        scenario: Scenario,
        camera: CameraSpec,
        *,
        seed: int | None = None,
        sound_noise_deg: float = 10.0,
        kinematics: HeadKinematics = PEPPER_TOP_CAMERA,
        lens: Lens | None = None,
    ) -> None:
        if not (math.isfinite(sound_noise_deg) and sound_noise_deg >= 0.0):
            raise ValueError(f"World: sound_noise_deg {sound_noise_deg!r} must be >= 0")
        self.scenario = scenario
        self.lens = lens if lens is not None else Lens(camera)
        self.camera = self.lens.spec
        self.sound_noise_deg = sound_noise_deg
        self.kinematics = kinematics
        self.rng = np.random.default_rng(scenario.seed if seed is None else seed)

    def observe(self, t: float, head: HeadAngles, pose: Pose2D) -> list[PersonView]:
        """Everyone present at ``t`` seconds since the start (folded by ``repeat``)."""
        st = self.scenario.scenario_time(t)
        return observe(
            self.scenario.people,
            st,
            head,
            pose,
            self.camera,
            kinematics=self.kinematics,
            lens=self.lens,
        )

    def observe_objects(self, t: float, head: HeadAngles, pose: Pose2D) -> list[ObjectView]:
        """Every object present at ``t`` seconds since the start (folded by ``repeat``)."""
        st = self.scenario.scenario_time(t)
        return observe_objects(self.scenario.objects, st, head, pose, self.camera, self.lens)

    def sound(self, views: Sequence[PersonView], head: HeadAngles) -> float | None:
        """Noisy direction of the speaker (degrees relative to the head), None in silence."""
        return sound_direction_deg(views, head, self.rng, self.sound_noise_deg)
