"""Work done once per face message, not once per tick: the tree ticks at 20 Hz and faces
arrive at 10 Hz, so every other tick sees the message of the tick before. What is kept
between those ticks must give what computing anew would, and must be computed anew as
soon as anything it depends on changes. Directions are physical examples: a face at
the image's centre with the head turned a known angle, a base turned a known angle."""

from __future__ import annotations

import dataclasses
import math

import pytest

from attention_bt.model.config import AttentionConfig
from attention_bt.model.fixation import confirmed
from attention_bt.model.geometry import HeadAngles, WorldAngles
from attention_bt.model.percepts import Face, FaceFrame
from attention_bt.model.pursuit import Track
from attention_bt.model.social_state import SocialState, Target
from attention_bt.model.social_targets import Moment, TargetsMemo
from attention_bt.model.voices import VoiceTrack

D = math.radians


def centred_face(config: AttentionConfig, head_yaw_deg: float, stamp: float) -> FaceFrame:
    """One face at the image's centre, 1.5 m away, seen with the head at ``head_yaw_deg``
    and the base at heading 0: the person is straight along the head's axis."""
    camera = config.camera_spec()
    face = Face(1, camera.width / 2.0, camera.height / 2.0, 1.5, False, "ana")
    return FaceFrame((face,), stamp, HeadAngles(D(head_yaw_deg), 0.0), 0.0, stamp + 0.15, 0.0)


def yaw_deg(targets: list[Target]) -> float:
    (face,) = [t for t in targets if t.kind == "face"]
    return math.degrees(face.angles.yaw)


VOICES = VoiceTrack()  # no voice is heard in these examples: one track for all


def targets_of(
    memo: TargetsMemo, frame: FaceFrame, heading: float, config: AttentionConfig
) -> list[Target]:
    m = Moment(config, frame.stamp + 0.2, 1, heading)
    return memo.targets("faces only", frame, None, None, config.camera_spec(), VOICES, m)[0]


def test_a_repeated_face_message_gives_the_same_targets_without_computing_them() -> None:
    config = AttentionConfig()
    memo = TargetsMemo()
    frame = centred_face(config, 20.0, 1.0)
    voices = VoiceTrack()
    m = Moment(config, 1.2, 1, 0.0)
    first, _ = memo.targets("faces only", frame, None, None, config.camera_spec(), voices, m)
    again, _ = memo.targets("faces only", frame, None, None, config.camera_spec(), voices, m)
    assert memo.hits == 1
    assert again == first and yaw_deg(again) == pytest.approx(
        20.0 + math.degrees(config.x_offset_to_head_yaw), abs=0.5
    )


def test_a_new_message_a_turned_base_or_a_tuned_key_computes_the_targets_anew() -> None:
    config = AttentionConfig()
    memo = TargetsMemo()
    offset = math.degrees(config.x_offset_to_head_yaw)
    first = centred_face(config, 20.0, 1.0)
    assert yaw_deg(targets_of(memo, first, 0.0, config)) == pytest.approx(20.0 + offset, abs=0.5)
    assert yaw_deg(targets_of(memo, first, 0.0, config)) == pytest.approx(20.0 + offset, abs=0.5)
    assert memo.hits == 1  # the tick after: the same message
    # the next message: the head has turned to +30 deg, the face still at its centre
    frame = centred_face(config, 30.0, 1.1)
    assert yaw_deg(targets_of(memo, frame, 0.0, config)) == pytest.approx(30.0 + offset, abs=0.5)
    # the base has turned 10 deg left since the image: the person is 10 deg less left
    assert yaw_deg(targets_of(memo, frame, D(10.0), config)) == pytest.approx(
        20.0 + offset, abs=0.5
    )
    # the camera's yaw offset tuned live (the configuration changes in place)
    config.update_from(dataclasses.replace(config, x_offset_to_head_yaw=D(5.0)))
    assert yaw_deg(targets_of(memo, frame, D(10.0), config)) == pytest.approx(25.0, abs=0.5)
    assert memo.hits == 1


def test_a_track_refits_as_soon_as_the_person_is_seen_again() -> None:
    track = Track()
    for k in range(8):  # walking left at 20 deg/s, seen at 10 Hz
        track.add(0.1 * k, WorldAngles(D(2.0 * k), 0.0))
    walking = track.velocity()
    assert walking is not None and math.degrees(walking.yaw) == pytest.approx(20.0, abs=1.0)
    assert track.velocity() == walking  # asked again: the same fit
    for k in range(8, 20):  # then standing still at +14 deg
        track.add(0.1 * k, WorldAngles(D(14.0), 0.0))
    standing = track.velocity()
    assert standing is not None and standing.yaw == pytest.approx(0.0, abs=D(1.0))


def test_a_tuned_match_radius_judges_the_same_message_anew() -> None:
    config = AttentionConfig(habituation_radius=D(3.0))
    state = SocialState(config)

    def person(yaw: float, stamp: float) -> Target:
        return Target("face", 1, "", HeadAngles(D(yaw), 0.0), "face 1", 1.0, stamp, 1.5)

    def kept(now: float, target: Target) -> int:
        _, faces, _ = confirmed(state, [target], [target], Moment(config, now, 1, 0.0))
        return len(faces)

    kept(0.05, person(0.0, 0.0))
    moved = person(8.0, 0.1)  # 8 deg from where it was: another face at a 6 deg match
    assert kept(0.15, moved) == 0
    assert kept(0.2, moved) == 0  # the tick after: the same verdict
    config.update_from(dataclasses.replace(config, habituation_radius=D(5.0)))
    assert kept(0.25, moved) == 1  # within 10 deg now: the same person, seen before
