"""Issue 14's figures on hand-made ground-truth traces: no ROS, no simulator.

Each trace is built so that its answer is known by construction: a camera that stays on
the near person for 19 of 20 s (0.95), glances that leave 0.5 s after a voice starts
and are back 1.8 s after it, a head that turns to a voice 0.5 s after it starts, a
disc reached 0.5, 0.9 and 1.2 s after it sets off, a head aimed 2 deg off a point.
The expected values come from that construction, never from the functions tested.
"""

from __future__ import annotations

import math
from typing import Any

import pytest

from attention_bt.metrics.engagement import (
    Glance,
    engaged_person,
    engaged_share,
    glances,
)
from attention_bt.metrics.search import location_aims
from attention_bt.metrics.summary import summarise
from attention_bt.metrics.trace import Trace
from attention_bt.model.geometry import Pose2D
from attention_bt.model.kinematics import aim_at_point

T0 = 1000.0  # wall time of the mode request in every trace

# engaged_two_talking.yaml's people: id -> (bearing deg, distance m)
PEOPLE = {"1": (0.0, 1.2), "2": (25.0, 3.3), "3": (-25.0, 3.3)}
BETWEEN = {"2": 12.0, "3": -12.0}  # on the way back from a glance: on no face


def people_seen(camera_yaw: float, speaking: tuple[str, ...] = ()) -> list[dict[str, Any]]:
    """The three people as the camera sees them, its axis at world yaw ``camera_yaw``
    (level, faces at the camera's height: the off-axis angle is the yaw difference)."""
    out = []
    for pid, (bearing, distance) in PEOPLE.items():
        rad = math.radians(bearing)
        dyaw = bearing - camera_yaw
        out.append(
            {
                "id": pid,
                "x": distance * math.cos(rad),
                "y": distance * math.sin(rad),
                "face_height": 1.6,
                "distance_m": distance,
                "camera_yaw_deg": dyaw,
                "camera_pitch_deg": 0.0,
                "base_bearing_deg": bearing,
                "visible": abs(dyaw) < 34.75,
                "looking": True,
                "speaking": pid in speaking,
                "mutual_gaze": False,
            }
        )
    return out


def record(k: int, camera_yaw: float, speaking: tuple[str, ...] = ()) -> dict[str, Any]:
    """Ground-truth record ``k`` (0.1 s each from the request)."""
    wall = T0 + k / 10.0
    return {
        "t": wall - T0,
        "wall": wall,
        "base": {"x": 0.0, "y": 0.0, "theta_deg": 0.0},
        "head": {"yaw_deg": camera_yaw, "pitch_deg": 0.0},
        "camera": {"world_yaw_deg": camera_yaw, "pitch_deg": 0.0},
        "people": people_seen(camera_yaw, speaking),
        "speaking": list(speaking),
        "objects": [],
    }


def trace(truth: list[dict[str, Any]], **kw: Any) -> Trace:
    kw.setdefault("end", truth[-1]["wall"] if truth else T0 + 10.0)
    return Trace("t/seed1", "engaged_two_talking.yaml", "social", 1, T0, truth=truth, **kw)


# -- fully engaged: the share of time on the engaged person -------------------------------


def full_trace() -> Trace:
    """21 s at 10 Hz (the first second the warm-up): on person 1 throughout but for one
    second, 10 to 11 s after the request, on person 2 who talks then."""
    truth = []
    for k in range(210):  # 0 .. 20.9 s: 200 records after the warm-up
        on_two = 100 <= k < 110
        truth.append(record(k, 25.0 if on_two else 0.0, ("2",) if on_two else ()))
    return trace(truth)


def test_the_engaged_person_is_the_one_nearest_the_robot() -> None:
    assert engaged_person(full_trace()) == "1"
    assert engaged_person(trace([])) is None


def test_a_camera_on_person_1_for_19_of_20_s_gives_0_95() -> None:
    share = engaged_share(full_trace())
    assert share.person == "1"
    assert share.present_s == pytest.approx(20.0)
    assert share.on_s == pytest.approx(19.0)
    assert share.others_s == pytest.approx(1.0)  # the second on person 2
    assert share.share == pytest.approx(0.95)


def test_the_share_of_another_person_and_time_on_no_face() -> None:
    share = engaged_share(full_trace(), "2")
    assert share.share == pytest.approx(0.05)
    # turned 12 deg off person 1 for 2 s: on no face (not "another face")
    truth = [record(k, 12.0 if 50 <= k < 70 else 0.0) for k in range(110)]  # 10 s counted
    lax = engaged_share(trace(truth))
    assert lax.share == pytest.approx(0.8)
    assert lax.others_s == pytest.approx(0.0)
    # within 5 deg counts as on the face: 4 deg off is still on person 1
    assert engaged_share(trace([record(k, 4.0) for k in range(110)])).share == pytest.approx(1.0)


def test_the_warm_up_is_left_out() -> None:
    truth = [record(k, 25.0 if k < 10 else 0.0) for k in range(110)]  # off in the first second
    assert engaged_share(trace(truth)).share == pytest.approx(1.0)


# -- semi-engaged: glances at new voices and the return -----------------------------------

# (speaker, from, to) in seconds after the request; person 1's own voice is not "new"
SEMI_SPEECH = [
    ("3", 0.2, 0.8),  # in the warm-up: left out
    ("2", 2.0, 4.0),  # glanced at 2.5 s, back on person 1 at 3.8 s
    ("3", 6.0, 8.0),  # glanced at 6.4 s, back at 7.9 s
    ("2", 10.0, 12.0),  # never glanced at: missed
    ("3", 14.0, 16.0),  # glanced at 14.3 s, never back before the next voice (18 s)
    ("1", 16.5, 17.0),  # the engaged person speaking: not a new voice
    ("2", 18.0, 20.0),  # no glance by the end (20.9 s) and its grace runs to 21 s: unknown
]


def semi_camera(t: float) -> float:
    """The camera's world yaw at ``t`` s: on person 1 but for the glances."""
    for pid, on, off, back in (("2", 2.5, 3.5, 3.8), ("3", 6.4, 7.6, 7.9)):
        if on <= t < off:
            return PEOPLE[pid][0]
        if off <= t < back:
            return BETWEEN[pid]
    if t >= 14.3:
        return PEOPLE["3"][0]
    return 0.0


def semi_trace() -> Trace:
    truth = []
    for k in range(210):
        t = k / 10.0
        talking = tuple(pid for pid, s, e in SEMI_SPEECH if s <= t < e)
        truth.append(record(k, semi_camera(t + 1e-9), talking))
    speech: dict[str, list[tuple[float, float]]] = {}
    for pid, s, e in SEMI_SPEECH:
        speech.setdefault(pid, []).append((T0 + s, T0 + e))
    return trace(truth, speech=speech)


def test_each_new_voice_its_glance_and_the_return() -> None:
    got = glances(semi_trace())
    assert [(round(g.onset - T0, 3), g.speaker) for g in got] == [
        (2.0, "2"),
        (6.0, "3"),
        (10.0, "2"),
        (14.0, "3"),
    ]
    first, second, missed, gone = got
    assert first.glanced == pytest.approx(0.5) and first.returned == pytest.approx(1.8)
    assert second.glanced == pytest.approx(0.4) and second.returned == pytest.approx(1.9)
    assert missed == Glance(missed.onset, "2", None, None)
    assert gone.glanced == pytest.approx(0.3) and gone.returned is None
    assert glances(semi_trace(), "1") == got  # the engaged person named: the same


def test_a_glance_after_the_voice_and_its_grace_is_no_glance() -> None:
    # person 2 talks 2-3 s; the camera reaches them only at 4.1 s (grace ends at 4.0 s)
    truth = [record(k, 25.0 if 41 <= k < 50 else 0.0) for k in range(100)]
    tr = trace(truth, speech={"2": [(T0 + 2.0, T0 + 3.0)]})
    (late,) = glances(tr)
    assert late.glanced is None
    truth = [record(k, 25.0 if 39 <= k < 50 else 0.0) for k in range(100)]  # at 3.9 s: in time
    (in_time,) = glances(trace(truth, speech={"2": [(T0 + 2.0, T0 + 3.0)]}))
    assert in_time.glanced == pytest.approx(1.9) and in_time.returned == pytest.approx(3.0)


def test_summary_glance_return_median_and_missed() -> None:
    tr = semi_trace()
    tr.roles = ("glances",)
    summary = summarise([tr])
    # returns 1.8, 1.9 and never (infinite): the median is 1.9 s
    assert summary.json["glance_return_s"] == pytest.approx(1.9)
    assert summary.json["glances_missed"] == 1
    row = next(r for r in summary.rows if r.key == "glances_missed")
    assert row.ok is False and "1 voices" in row.miss
    assert next(r for r in summary.rows if r.key == "glance_return_s").ok is True


def test_summary_fully_engaged_share_and_nothing_measured_without_the_runs() -> None:
    tr = full_trace()
    tr.roles = ("engaged_full",)
    summary = summarise([tr])
    assert summary.json["fully_engaged_share"] == pytest.approx(0.95)
    empty = summarise([])
    for key in ("fully_engaged_share", "glance_return_s", "glances_missed"):
        assert empty.json[key] is None
    row = next(r for r in empty.rows if r.key == "glances_missed")
    assert row.ok is False and row.miss == "not measured"


# -- the orient policy: the social figures over its own runs ------------------------------

SPEAKER = (1.226, 1.029, 1.2)  # 1.6 m at 40 deg (left), face at 1.2 m


def voice_trace(turn_after: float | None) -> Trace:
    """10 s: the speaker, 40 deg left and outside the view, talks 2 to 5 s after the
    request; the head jumps onto their face ``turn_after`` s after they start (None:
    never). Joint states at 50 Hz, ground truth at 10 Hz."""
    aim = aim_at_point(*SPEAKER, Pose2D(0.0, 0.0, 0.0))
    turned_at = math.inf if turn_after is None else 2.0 + turn_after
    joints: list[tuple[float, ...]] = []
    truth: list[dict[str, Any]] = []
    for k in range(500):
        t = k / 50.0
        yaw = aim.yaw if t >= turned_at - 1e-9 else 0.0
        joints.append((T0 + t, yaw, aim.pitch, 0.0, 0.0))
    for k in range(100):
        t = k / 10.0
        on = t >= turned_at - 1e-9
        dyaw = 0.0 if on else 40.0
        truth.append(
            {
                "t": t,
                "wall": T0 + t,
                "base": {"x": 0.0, "y": 0.0, "theta_deg": 0.0},
                "head": {"yaw_deg": 40.0 if on else 0.0, "pitch_deg": 0.0},
                "camera": {"world_yaw_deg": 40.0 if on else 0.0, "pitch_deg": 0.0},
                "people": [
                    {
                        "id": "1",
                        "x": SPEAKER[0],
                        "y": SPEAKER[1],
                        "face_height": SPEAKER[2],
                        "distance_m": 1.6,
                        "camera_yaw_deg": dyaw,
                        "camera_pitch_deg": 0.0,
                        "base_bearing_deg": 40.0,
                        "visible": on,
                        "looking": True,
                        "speaking": 2.0 <= t < 5.0,
                        "mutual_gaze": False,
                    }
                ],
                "speaking": ["1"] if 2.0 <= t < 5.0 else [],
            }
        )
    return Trace(
        "side/seed1",
        "voice_side.yaml",
        "social",
        1,
        T0,
        T0 + 9.98,
        roles=("orient_policy",),
        truth=truth,
        joints=joints,
        speech={"1": [(T0 + 2.0, T0 + 5.0)]},
        node_params=("_voiceOutsideView:=orient",),
    )


def test_orient_policy_figures_come_from_its_runs_only() -> None:
    summary = summarise([voice_trace(0.5)])
    assert summary.json["orient_voice_s_orient_policy"] == pytest.approx(0.5, abs=1e-6)
    assert summary.json["voices_unanswered_orient_policy"] == 0
    # social time: the voice from 2 s on (before it nobody can be seen or heard), 8 s;
    # on the face from 2.5 s on, 7.5 s
    assert summary.json["social_on_face_share_orient_policy"] == pytest.approx(7.5 / 8.0)
    # the D5.3 figures are not fed by these runs
    assert summary.json["orient_voice_s"] is None
    assert summary.json["social_on_face_share"] is None
    row = next(r for r in summary.rows if r.key == "orient_voice_s_orient_policy")
    assert row.ok is True and row.target == "< 1 s"


def test_orient_policy_counts_a_voice_never_answered() -> None:
    summary = summarise([voice_trace(0.5), voice_trace(None)])
    assert summary.json["voices_unanswered_orient_policy"] == 1
    # 0.5 s and never: the median is infinite, which the JSON gives as null
    assert summary.json["orient_voice_s_orient_policy"] is None
    assert next(r for r in summary.rows if r.key == "orient_voice_s_orient_policy").ok is False
    # the unanswered voice adds its 3 s of speech to social time (the speaker is never
    # seen) and nothing on a face: 7.5 s of 11 s
    assert summary.json["social_on_face_share_orient_policy"] == pytest.approx(7.5 / 11.0, abs=1e-4)


# -- motion: the summary pools the starts over runs ---------------------------------------


def disc_run(latencies: list[float], *, tree: list[tuple[float, dict[str, Any]]]) -> Trace:
    """A disc 20 deg from the camera that sets off 1 s into each 10 s block (at 12 deg/s
    for 2.5 s); the camera jumps onto it ``latency`` s later and back away at the block's
    end."""
    truth = []
    for block, latency in enumerate(latencies):
        for k in range(100):
            t = block * 10.0 + k / 10.0
            moving_for = k / 10.0 - 1.0
            yaw = 12.0 * min(max(moving_for, 0.0), 2.5)
            camera = yaw if moving_for >= latency - 1e-9 else 20.0
            truth.append(
                {
                    "t": t,
                    "wall": T0 + t,
                    "base": {"x": 0.0, "y": 0.0, "theta_deg": 0.0},
                    "camera": {"world_yaw_deg": camera, "pitch_deg": 0.0},
                    "people": [],
                    "objects": [
                        {
                            "id": "o1",
                            "yaw_deg": yaw,
                            "pitch_deg": 0.0,
                            "camera_yaw_deg": yaw - camera,
                            "camera_pitch_deg": 0.0,
                            "visible": True,
                            "moving": 0.0 < moving_for < 2.5,
                        }
                    ],
                }
            )
    return Trace(
        "motion/seed1",
        "moving_object.yaml",
        "scanning",
        1,
        T0 - 2.0,
        T0 + 10.0 * len(latencies),
        roles=("motion",),
        truth=truth,
        requests=[(T0 - 2.0, "scanning", (0.0, 0.0, 0.0))],
        tree=tree,
    )


def test_summary_motion_figures_pool_the_starts_and_count_goals_on_nothing() -> None:
    # a goal chosen on motion 30 deg from the disc, 5 s in, when nothing had moved for 1.5 s
    nothing = (
        T0 + 5.0,
        {
            "goal": {
                "yaw": math.radians(-30.0),
                "pitch": 0.0,
                "reason": ("motion at pixel (10, 20)"),
            }
        },
    )
    runs = [disc_run([0.5], tree=[nothing]), disc_run([0.9, 1.2], tree=[])]
    summary = summarise(runs)
    # pooled starts 0.5, 0.9, 1.2 s: the median is 0.9 s (each run's median would give
    # 0.5 and 1.05)
    assert summary.json["motion_fixation_s"] == pytest.approx(0.9, abs=1e-6)
    assert summary.json["self_motion_fixations"] == 1
    assert summarise([disc_run([0.5], tree=[])]).json["self_motion_fixations"] is None


# -- look_at: the location metric, over look_at requests ----------------------------------


def test_look_at_points_are_measured_apart_from_location_points() -> None:
    located = (1.5, 1.0, 0.8)
    looked = (2.0, -0.6, 1.6)
    first = aim_at_point(*located, Pose2D(0.0, 0.0, 0.0))
    second = aim_at_point(*looked, Pose2D(0.0, 0.0, 0.0))
    truth = []
    for k in range(60):  # the location point for 3 s, then the look_at one, 2 deg off
        aim, off = (first, 0.0) if k < 30 else (second, 2.0)
        yaw, pitch = math.degrees(aim.yaw) + off, math.degrees(aim.pitch)
        truth.append(
            {
                "t": k / 10.0,
                "wall": T0 + k / 10.0,
                "base": {"x": 0.0, "y": 0.0, "theta_deg": 0.0},
                "head": {"yaw_deg": yaw, "pitch_deg": pitch},
                "camera": {"world_yaw_deg": yaw, "pitch_deg": pitch},
                "people": [],
            }
        )
    reqs = [(T0, "location", located), (T0 + 3.0, "look_at", looked)]
    tr = Trace(
        "location/seed1",
        "nobody.yaml",
        "location",
        1,
        T0,
        T0 + 5.95,
        roles=("location", "look_at"),
        truth=truth,
        requests=reqs,
    )
    (loc,) = location_aims(tr)
    (look,) = location_aims(tr, mode="look_at")
    # the location point's hold ends where the look_at request begins: on it throughout
    assert loc.error_deg == pytest.approx(0.0, abs=1e-3)
    # 2 deg of head yaw turns the optical axis by about 2 deg (the camera sits in front
    # of the pivot, so a little more or less)
    assert 1.8 < look.error_deg < 2.3 and look.settle_s is None
    summary = summarise([tr])
    assert summary.json["location_error_deg"] == pytest.approx(0.0, abs=1e-3)
    assert 1.8 < (summary.json["look_at_error_deg"] or 0.0) < 2.3
    assert next(r for r in summary.rows if r.key == "look_at_error_deg").ok is False
