"""The simulator's ground truth: where everyone and the camera really are, one JSON-ready
record a tick (``/attention_sim/ground_truth``), against which tests and the quality
benchmark judge the node. Degrees (fields end in ``_deg``)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

from attention_bt.model.geometry import (
    HeadAngles,
    Pose2D,
    wrap_angle,
)
from attention_bt.sim.views import ObjectView, PersonView, speaker

# ----------------------------------------------------------------------------------
# Ground truth
# ----------------------------------------------------------------------------------


def _deg(angle: float) -> float:
    return round(math.degrees(angle), 3)


def ground_truth(
    t: float,
    scenario_t: float,
    head: HeadAngles,
    pose: Pose2D,
    views: Sequence[PersonView],
    extra: Mapping[str, object] | None = None,
    objects: Sequence[ObjectView] = (),
) -> dict[str, object]:
    """A JSON-ready record of the world at one instant (angles in degrees, lengths in m).

    ``objects``: the objects present (:func:`observe_objects`). ``extra`` (e.g. the
    head's violation counters) is merged in at the top level.
    """
    who = speaker(views)
    record: dict[str, object] = {
        "t": round(t, 4),
        "scenario_t": round(scenario_t, 4),
        "base": {
            "x": round(pose.x, 4),
            "y": round(pose.y, 4),
            "theta_deg": _deg(pose.theta),
        },
        "head": {"yaw_deg": _deg(head.yaw), "pitch_deg": _deg(head.pitch)},
        "camera": {
            "world_yaw_deg": _deg(wrap_angle(pose.theta + head.yaw)),
            "pitch_deg": _deg(head.pitch),
        },
        "people": [
            {
                "id": v.person.id,
                "x": round(v.x, 4),
                "y": round(v.y, 4),
                "face_height": v.person.face_height,
                "distance_m": round(v.distance, 4),
                "camera_yaw_deg": _deg(v.dyaw),
                "camera_pitch_deg": _deg(v.dpitch),
                "base_bearing_deg": _deg(v.base_bearing),
                "visible": v.visible,
                "looking": v.looking,
                "speaking": v.speaking,
                "mutual_gaze": v.mutual_gaze,
            }
            for v in views
        ],
        "speaking": [v.person.id for v in views if v.speaking],
        "heard": None if who is None else who.person.id,
        "mutual_gaze": [v.person.id for v in views if v.mutual_gaze],
        "objects": [
            {
                "id": o.object.id,
                "yaw_deg": _deg(o.yaw),
                "pitch_deg": _deg(o.pitch),
                "radius_deg": _deg(o.object.radius),
                "camera_yaw_deg": _deg(o.dyaw),
                "camera_pitch_deg": _deg(o.dpitch),
                "visible": o.visible,
                "moving": o.moving,
            }
            for o in objects
        ],
    }
    if extra:
        record.update(extra)
    return record
