"""Social mode with the sensors of a real robot: a face detector's false positive (seen
in one message, never again) does not turn the head, and a sound localiser's scatter
around the person fixated does not end the fixation, while someone else speaking does.

The tree's own inputs are written by hand here, one message at a time, with the head
at rest straight ahead: a face in the image at yaw ``a`` is at ``a`` in the room."""

from __future__ import annotations

import math

import pytest

from attention_bt.behaviours.social import ChooseSocialTarget
from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles, Pose2D
from attention_bt.model.percepts import Face, FaceFrame, VoiceReading
from attention_bt.model.social_state import SocialState

from .rig import Rig, rad

CONFIG = AttentionConfig(social_attention_mode="saliency")
AHEAD = HeadAngles(0.0, 0.0)
CAMERA = CONFIG.camera_spec()


def face_at(yaw_deg: float, index: int = 1) -> Face:
    return Face(index, float(CAMERA.column_of(rad(yaw_deg))), CAMERA.height / 2, 1.5, False, "")


class Scene:
    """One chooser and the messages it is given, each a tick apart (0.05 s)."""

    def __init__(self, case: str) -> None:
        self.rig = Rig(CONFIG)
        self.choose = self.rig.single(ChooseSocialTarget(CONFIG, case), inputs=False)
        self.rig.write("joints", AHEAD)
        self.rig.write("pose", Pose2D(0.0, 0.0, 0.0))
        self.rig.write("social_state", SocialState(CONFIG))
        self.ticks = 0

    def step(
        self,
        faces: tuple[Face, ...] = (),
        voice_deg: float | None = None,
        head_speed_dps: float = 0.0,
    ) -> str:
        now = self.rig.robot.clock.now()
        speed = rad(head_speed_dps)
        frame = FaceFrame(faces, now, AHEAD, 0.0, now, speed) if faces else None
        self.rig.write("faces", frame)
        if voice_deg is not None:
            self.rig.write("voice", VoiceReading(rad(voice_deg), now, AHEAD, 0.0))
        self.ticks += 1
        self.rig.write("tick", self.ticks)
        self.rig.tick()
        return str(self.choose.feedback_message)

    def goal_yaw_deg(self) -> float | None:
        goal = self.rig.goal_angles()
        return None if goal is None else math.degrees(goal.yaw)


def test_a_face_seen_in_one_message_only_is_never_chosen() -> None:
    scene = Scene("faces only")
    said = scene.step((face_at(10.0),))
    assert said == "1 face seen in one message only: waiting for the next one to confirm"
    scene.step()  # the detector's false positive is gone
    scene.step((face_at(-20.0),))  # another one, somewhere else
    scene.step()
    assert scene.goal_yaw_deg() is None, "a false positive turned the head"


def test_a_face_seen_in_two_messages_in_a_row_is_chosen() -> None:
    scene = Scene("faces only")
    scene.step((face_at(10.0),))
    scene.step((face_at(10.5),))  # the same person, the detector's jitter apart
    yaw = scene.goal_yaw_deg()
    assert yaw is not None and abs(yaw - 10.0) < 2.0


def test_a_fixated_face_missed_by_the_detector_for_a_moment_keeps_the_fixation() -> None:
    """Fixated on the nearer of two people, at 10 deg; the next messages show only the
    other one (a detector misses a face in one message of ten, and sees none in an
    image taken mid-turn). The robot stays with the first for half a second after
    their last image, then chooses again."""
    scene = Scene("faces only")
    near = Face(1, float(CAMERA.column_of(rad(10.0))), CAMERA.height / 2, 1.0, False, "")
    far = face_at(-20.0, index=2)
    scene.step((near, far))
    scene.step((near, far))
    assert scene.goal_yaw_deg() == pytest.approx(10.0, abs=2.0)
    aimed = scene.goal_yaw_deg()
    held = []
    for _ in range(10):  # 0.05 to 0.50 s after the last image of them (a tick each)
        said = scene.step((far,))
        held.append(said.startswith("staying with face 1") and scene.goal_yaw_deg() == aimed)
    assert all(held), held
    said = scene.step((far,))  # 0.55 s
    assert scene.goal_yaw_deg() == pytest.approx(-20.0, abs=2.0), said


def test_a_face_message_with_no_face_does_not_hand_a_fixation_to_the_voice() -> None:
    """Fixated on a person at 10 deg; one message then shows nobody while someone
    speaks from 60 deg (the voice-only case runs): the head stays on the person."""
    scene = Scene("faces only")
    scene.step((face_at(10.0),))
    scene.step((face_at(10.0),))
    aimed = scene.goal_yaw_deg()
    assert aimed == pytest.approx(10.0, abs=2.0)
    scene.choose = scene.rig.single(ChooseSocialTarget(CONFIG, "voice only"), inputs=False)
    said = scene.step(voice_deg=60.0)
    assert "not in this face message" in said, said
    assert scene.goal_yaw_deg() == aimed
    for _ in range(10):  # half a second on, the person still unseen: the voice
        said = scene.step(voice_deg=60.0)
    assert "turning to the voice" in said, said
    assert scene.goal_yaw_deg() == pytest.approx(60.0, abs=1e-6)


def test_a_face_fixation_outlives_a_moment_with_no_face_and_no_voice() -> None:
    """Fixated on 'ana' at -12 deg; the images of her last 0.3 s are taken mid-turn
    (aim kept), then no face message comes for 0.3 s (the Nothing case runs). When she
    is seen again at +12 deg, she is followed at once: the fixation held, so her label
    needs no second message."""
    from attention_bt.behaviours.social import NothingToAttend

    scene = Scene("faces only")
    ana = labelled(face_at(-12.0), "ana")
    scene.step((ana,))
    scene.step((ana,))
    for _ in range(6):  # 0.3 s of images taken mid-turn, each within its dating error
        assert scene.step((ana,), head_speed_dps=100.0).endswith("aim kept)")
    chooser = scene.choose
    scene.choose = scene.rig.single(NothingToAttend(), inputs=False)
    for _ in range(6):  # 0.3 s with no face and no voice
        said = scene.step()
    assert "still fixating ana" in said, said
    scene.choose = chooser
    scene.rig.single(chooser, inputs=False)
    said = scene.step((labelled(face_at(12.0), "ana"),))
    assert said.startswith("staying with face 1 'ana'"), said
    yaw = scene.goal_yaw_deg()  # her track, which saw her jump, leads her a little
    assert yaw is not None and abs(yaw - 12.0) < 5.0


def labelled(face: Face, label: str) -> Face:
    return Face(face.index, face.x, face.y, face.depth, face.mutual_gaze, label)


def test_the_followed_person_is_followed_at_once_wherever_their_track_jumps() -> None:
    # the fixated person's track, seen 24 deg away in one message (the detector's
    # re-detection after a fast move): no second message is waited for
    scene = Scene("faces only")
    scene.step((labelled(face_at(-12.0), "ana"),))
    scene.step((labelled(face_at(-12.0), "ana"),))
    assert abs((scene.goal_yaw_deg() or 0.0) + 12.0) < 2.0
    scene.step((labelled(face_at(12.0), "ana"),))
    yaw = scene.goal_yaw_deg()
    assert yaw is not None and abs(yaw - 12.0) < 2.0


def fixated_on_a_face_at(yaw_deg: float) -> Scene:
    """A person at ``yaw_deg`` (in view), chosen and fixated, speaking from there."""
    scene = Scene("faces and voice")
    face = (face_at(yaw_deg),)
    assert "waiting" in scene.step(face, voice_deg=yaw_deg)
    assert "wins" in scene.step(face, voice_deg=yaw_deg)  # chosen on its second message
    assert "staying with" in scene.step(face, voice_deg=yaw_deg)
    return scene


def test_one_stray_reading_of_the_fixated_speaker_does_not_end_the_fixation() -> None:
    """A reading 20 deg off (2 sigma of a real localiser's scatter), then the speaker's
    own direction again: the robot stays with them throughout."""
    scene = fixated_on_a_face_at(-10.0)
    face = (face_at(-10.0),)
    assert "staying with" in scene.step(face, voice_deg=10.0)
    assert "staying with" in scene.step(face)  # the same reading, a tick later
    assert "staying with" in scene.step(face, voice_deg=-8.0)
    assert "staying with" in scene.step(face, voice_deg=12.0)  # another lone stray


def test_two_readings_in_a_row_from_elsewhere_end_the_fixation() -> None:
    scene = fixated_on_a_face_at(-10.0)
    face = (face_at(-10.0),)
    assert "staying with" in scene.step(face, voice_deg=10.0)
    said = scene.step(face, voice_deg=11.0)
    assert "staying with" not in said and "voice" in said
    yaw = scene.goal_yaw_deg()
    assert yaw is not None and abs(yaw - 11.0) < 1.0


def test_one_reading_far_from_the_fixated_speaker_ends_the_fixation_at_once() -> None:
    """35 deg away is beyond twice voiceFaceMatch (30 deg): 3.5 sigma of scatter,
    someone else is speaking."""
    scene = fixated_on_a_face_at(-15.0)
    said = scene.step((face_at(-15.0),), voice_deg=20.0)
    assert "staying with" not in said and "voice" in said


def test_a_voice_from_outside_the_view_is_aimed_at_the_mean_of_its_readings() -> None:
    """Someone calls from 90 deg, nobody in view; the localiser's readings scatter
    +-10 deg around them. The head is sent near 90 deg, not 10 deg to either side by
    turns."""
    scene = Scene("voice only")
    aims = []
    for reading in (98.0, 81.0, 95.0, 84.0, 99.0, 86.0):
        scene.step(voice_deg=reading)
        yaw = scene.goal_yaw_deg()
        assert yaw is not None
        aims.append(yaw)
    assert all(abs(yaw - 90.0) < 5.0 for yaw in aims[2:]), aims


def test_a_voice_turned_to_is_re_aimed_only_when_its_mean_moves_beyond_its_scatter() -> None:
    """Nobody in view, someone calls from about 60 deg. The mean of 60 and 68 (64) is 4
    deg from the aim: kept; with 70 it is 66, 6 deg away (a third of voiceFaceMatch,
    5 deg, is the mean's own scatter): the head turns to it."""
    scene = Scene("voice only")
    scene.step(voice_deg=60.0)
    assert scene.goal_yaw_deg() == pytest.approx(60.0, abs=1e-6)
    said = scene.step(voice_deg=68.0)
    assert said.endswith("(voice within its scatter: aim kept)")
    assert scene.goal_yaw_deg() == pytest.approx(60.0, abs=1e-6)
    scene.step(voice_deg=70.0)
    assert scene.goal_yaw_deg() == pytest.approx((60.0 + 68.0 + 70.0) / 3.0, abs=0.01)


def test_a_voice_stayed_with_gives_way_to_its_speakers_face_when_it_comes_into_view() -> None:
    """A voice in view at 20 deg outweighs a face at -20 deg and is fixated, though no
    face is there. When a face appears at 22 deg (where the robot looks: no second
    message is waited for), the robot looks at it: the speaker, not the voice's
    scattered readings, and stays with it."""
    scene = Scene("faces and voice")
    other = face_at(-20.0, index=1)
    scene.step((other,), voice_deg=20.0)
    assert "wins" in scene.step((other,), voice_deg=20.0)
    assert scene.goal_yaw_deg() == pytest.approx(20.0, abs=1e-6)
    speaker = face_at(22.0, index=2)
    said = scene.step((other, speaker), voice_deg=20.0)
    assert said.startswith("staying with voice") and "face 2 speaks" in said, said
    yaw = scene.goal_yaw_deg()
    assert yaw is not None and abs(yaw - 22.0) < 2.0
    assert scene.step((other, speaker), voice_deg=20.0).startswith("staying with face 2")


def test_a_voice_from_elsewhere_is_not_averaged_with_the_last_one() -> None:
    scene = Scene("voice only")
    scene.step(voice_deg=90.0)
    scene.step(voice_deg=92.0)
    scene.step(voice_deg=-60.0)  # someone else, the other side
    yaw = scene.goal_yaw_deg()
    assert yaw is not None and abs(yaw + 60.0) < 1e-6


def test_a_face_in_an_image_taken_mid_turn_re_aims_only_beyond_its_dating_error() -> None:
    """The head turned at 100 deg/s when these images were taken: one dated 30 ms off
    places the face 3 deg from where it is. Such a shift keeps the aim; a 10 deg one,
    more than 60 ms of that turn could explain, re-aims."""
    scene = Scene("faces only")
    scene.step((face_at(10.0),))
    scene.step((face_at(10.0),))
    before = scene.goal_yaw_deg()
    said = scene.step((face_at(13.0),), head_speed_dps=100.0)
    assert said.endswith("(image taken mid-turn: aim kept)")
    assert scene.goal_yaw_deg() == before
    scene.step((face_at(20.0),), head_speed_dps=100.0)
    after = scene.goal_yaw_deg()
    assert before is not None and after is not None and after - before > 8.0


def test_a_face_in_a_still_image_re_aims_however_little_it_moved() -> None:
    scene = Scene("faces only")
    scene.step((face_at(10.0),))
    scene.step((face_at(10.0),))
    before = scene.goal_yaw_deg()
    scene.step((face_at(11.5),))
    after = scene.goal_yaw_deg()
    assert before is not None and after is not None and after - before > 1.0
