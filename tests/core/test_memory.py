"""Attention memory: habituation, inhibition of return, absolute angles, pruning."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import WorldAngles, head_to_pixel, pixel_to_head
from attention_bt.model.memory import AttentionMemory, MemoryEntry
from attention_bt.model.saliency import (
    Candidate,
    scale_to_image,
    select_candidate,
    winner_take_all,
)

CONFIG = AttentionConfig()  # 0.1 per frame for 50 frames, then blocked for 50
CAMERA = CONFIG.camera_spec("FrontCamera")  # 640 x 480, 55.2 x 44.3 deg
SMALL = (48, 64)
FULL = (CAMERA.height, CAMERA.width)
RADIUS = CONFIG.habituation_radius
AHEAD = WorldAngles(0.0, 0.0)


def scanning() -> AttentionMemory:
    return AttentionMemory.for_scanning(CONFIG)


def absolute_of_cell(row: int, col: int, head: WorldAngles) -> WorldAngles:
    """Base-frame direction of the centre of a small-map cell seen from ``head``."""
    x, y = (col + 0.5) * FULL[1] / SMALL[1], (row + 0.5) * FULL[0] / SMALL[0]
    dyaw, dpitch = pixel_to_head(x, y, CAMERA)
    return WorldAngles(head.yaw + dyaw, head.pitch + dpitch)


def angular_distance(a: WorldAngles, b: WorldAngles) -> float:
    dyaw = math.remainder(a.yaw - b.yaw, 2.0 * math.pi)
    return math.hypot(dyaw, a.pitch - b.pitch)


def disc_centre(mask: np.ndarray) -> tuple[float, float]:
    rows, cols = np.nonzero(mask)
    return float(cols.mean() + 0.5), float(rows.mean() + 0.5)


# --- construction -------------------------------------------------------------------


def test_scanning_and_social_memories_come_from_the_configuration() -> None:
    scan = scanning()
    assert (scan.rate, scan.habituation_frames, scan.ior_frames) == (0.1, 50, 50)
    assert scan.radius == RADIUS and scan.factor is None and scan.window == 100
    social = AttentionMemory.for_social(CONFIG)
    assert (social.habituation_frames, social.ior_frames, social.factor) == (3, 0, 0.5)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"rate": -0.1},
        {"rate": math.nan},
        {"habituation_frames": -1},
        {"ior_frames": 2.5},
        {"radius": 0.0},
        {"radius": math.inf},
        {"factor": 1.5},
    ],
)
def test_bad_arguments_are_refused_by_name(kwargs: dict[str, float]) -> None:
    args: dict[str, float] = {"rate": 0.1, "habituation_frames": 5, "ior_frames": 5, "radius": 0.1}
    args.update(kwargs)
    factor = args.pop("factor", None)
    with pytest.raises(ValueError, match=next(iter(kwargs))):
        AttentionMemory(
            args["rate"],
            args["habituation_frames"],  # type: ignore[arg-type]
            args["ior_frames"],  # type: ignore[arg-type]
            args["radius"],
            factor=factor,
        )


# --- the schedule ------------------------------------------------------------------


def test_a_winner_loses_0_1_per_frame_then_is_blocked_then_forgotten() -> None:
    memory = scanning()
    here = WorldAngles(0.2, -0.1)
    memory.remember(here, frame=10)
    assert memory.factor_at(here, 10) == pytest.approx(0.9)  # age 0: already 0.1 less
    assert memory.factor_at(here, 14) == pytest.approx(0.5)
    assert memory.factor_at(here, 19) == pytest.approx(0.0)  # 1.0 gone after 10 frames
    assert memory.factor_at(here, 59) == 0.0  # still habituating (clipped at 0)
    assert memory.factor_at(here, 60) == 0.0  # blocked from age 50 ...
    assert memory.factor_at(here, 109) == 0.0  # ... to age 99
    assert len(memory) == 1
    assert memory.factor_at(here, 110) == 1.0  # age 100: forgotten
    assert len(memory) == 0 and memory.entries == ()


def test_habituation_subtracts_from_the_map_only_around_the_winner() -> None:
    memory = scanning()
    row, col = 20, 40
    memory.remember(absolute_of_cell(row, col, AHEAD), frame=0)
    flat = np.ones(SMALL, np.float32)
    after = memory.apply_to_map(flat, CAMERA, AHEAD, frame=3)
    assert after[row, col] == pytest.approx(0.6)  # 1 - 0.1 * (3 + 1)
    assert np.all(after[:, :20] == 1.0)  # far away: untouched
    assert flat.min() == 1.0  # the input is left alone
    touched = after < 1.0
    assert np.array_equal(touched, memory.mask_for_map(SMALL, CAMERA, AHEAD, 3))
    assert not memory.mask_for_map(SMALL, CAMERA, AHEAD, 3, blocked_only=True).any()
    blocked = memory.apply_to_map(flat, CAMERA, AHEAD, frame=50)
    assert np.array_equal(blocked == 0.0, touched)
    assert np.array_equal(memory.mask_for_map(SMALL, CAMERA, AHEAD, 50, blocked_only=True), touched)


def test_the_disc_has_the_configured_angular_radius() -> None:
    memory = scanning()
    centre = absolute_of_cell(24, 32, AHEAD)
    memory.remember(centre, frame=0)
    touched = memory.mask_for_map(SMALL, CAMERA, AHEAD, 0)
    for row in range(SMALL[0]):
        for col in range(SMALL[1]):
            d = angular_distance(absolute_of_cell(row, col, AHEAD), centre)
            if abs(d - RADIUS) > 1e-6:  # leave the exact rim to rounding
                assert touched[row, col] == (d < RADIUS), (row, col, d)


def test_habituation_moves_attention_on_after_a_few_frames() -> None:
    sal = np.zeros(SMALL, np.float32)
    sal[10, 10] = 1.0  # A
    sal[30, 50] = 0.75  # B
    memory = scanning()
    chosen = []
    for frame in range(4):
        winner = winner_take_all(memory.apply_to_map(sal, CAMERA, AHEAD, frame))
        assert winner is not None
        cell = (int(winner.y), int(winner.x))
        chosen.append(cell)
        memory.remember(absolute_of_cell(*cell, AHEAD), frame)
    # A: 1.0, 0.8 (> 0.75), 0.7 (< 0.75, B wins), then A 0.6 against B 0.75 - 0.2
    assert chosen == [(10, 10), (10, 10), (30, 50), (10, 10)]


def test_remembering_one_place_every_frame_does_not_compound() -> None:
    memory = scanning()
    here = WorldAngles(0.0, 0.1)
    for frame in range(5):
        memory.remember(here, frame)
    assert memory.factor_at(here, 5) == pytest.approx(0.4)  # the oldest: 1 - 0.1 * 6


# --- absolute angles -----------------------------------------------------------------


def test_entries_stay_put_in_absolute_angles_when_the_head_turns() -> None:
    memory = scanning()
    target = WorldAngles(0.15, 0.05)  # left of and a little below straight ahead
    memory.remember(target, frame=0)
    before = memory.mask_for_map(SMALL, CAMERA, AHEAD, 1)
    turned = WorldAngles(0.15, 0.05)  # now looking straight at it
    after = memory.mask_for_map(SMALL, CAMERA, turned, 1)
    assert memory.entries == (MemoryEntry(target, 0),)  # the record itself is unchanged
    x0, y0 = disc_centre(before)
    x1, y1 = disc_centre(after)
    ex, ey = head_to_pixel(0.15, 0.05, CAMERA)
    assert x0 == pytest.approx(ex * SMALL[1] / FULL[1], abs=0.5)  # left of centre
    assert y0 == pytest.approx(ey * SMALL[0] / FULL[0], abs=0.5)  # below centre
    assert x0 < 32 - 5 and y0 > 24  # i.e. in the left, lower part of the first image
    assert (x1, y1) == pytest.approx((32.0, 24.0), abs=0.5)  # in the middle of the second


def test_an_entry_behind_the_head_touches_nothing() -> None:
    memory = scanning()
    memory.remember(WorldAngles(1.5, 0.0), frame=0)
    assert not memory.mask_for_map(SMALL, CAMERA, AHEAD, 1).any()
    flat = np.ones(SMALL, np.float32)
    assert np.array_equal(memory.apply_to_map(flat, CAMERA, AHEAD, 1), flat)


def test_yaw_wraps_around_behind_the_robot() -> None:
    memory = scanning()
    memory.remember(WorldAngles(math.pi - 0.01, 0.0), frame=0)
    assert memory.factor_at(WorldAngles(-math.pi + 0.01, 0.0), 0) < 1.0
    looking_back = WorldAngles(-math.pi + 0.01, 0.0)
    assert memory.mask_for_map(SMALL, CAMERA, looking_back, 0).any()


def test_calibration_offsets_move_the_disc_like_they_move_the_winner() -> None:
    memory = scanning()
    x, y = 400.0, 300.0
    dyaw, dpitch = pixel_to_head(x, y, CAMERA, 0.05, -0.02)
    memory.remember(WorldAngles(dyaw, dpitch), frame=0)
    mask = memory.mask_for_map(SMALL, CAMERA, AHEAD, 0, yaw_offset=0.05, pitch_offset=-0.02)
    cx, cy = disc_centre(mask)
    assert (cx, cy) == pytest.approx((x / 10.0, y / 10.0), abs=0.5)


# --- the property: memory keeps the winner away ------------------------------------

heads = st.builds(WorldAngles, st.floats(-0.4, 0.4), st.floats(-0.3, 0.3))


@given(
    seed=st.integers(0, 2**32 - 1),
    head=heads,
    others=st.lists(
        st.tuples(st.floats(-0.8, 0.8), st.floats(-0.6, 0.6), st.integers(0, 120)),
        max_size=8,
    ),
    age_of_winner=st.integers(9, 99),
)
@settings(max_examples=150, deadline=None)
def test_a_blocked_or_spent_location_is_not_selected_again(
    seed: int,
    head: WorldAngles,
    others: list[tuple[float, float, int]],
    age_of_winner: int,
) -> None:
    """Remember random winners and this map's own winner, then pick again.

    An entry 50..99 frames old is blocked; one 9..49 frames old has lost at least 1.0,
    all a normalised map can give. Either way no new winner lies within its radius.
    """
    now = 200
    sal = np.random.default_rng(seed).random(SMALL, dtype=np.float32)
    memory = scanning()
    for yaw, pitch, age in others:
        memory.remember(WorldAngles(yaw, pitch), now - age)
    first = winner_take_all(sal)
    assert first is not None
    memory.remember(absolute_of_cell(int(first.y), int(first.x), head), now - age_of_winner)
    spent = [e for e in memory.entries if 9 <= now - e.frame < 100]
    winner = winner_take_all(memory.apply_to_map(sal, CAMERA, head, now))
    assert winner is not None  # a random map has salience outside a few discs
    full = scale_to_image(winner, SMALL, FULL)
    dyaw, dpitch = pixel_to_head(full.x, full.y, CAMERA)
    chosen = WorldAngles(head.yaw + dyaw, head.pitch + dpitch)
    for entry in spent:
        assert angular_distance(chosen, entry.angles) > RADIUS * (1.0 - 1e-6)


# --- social variant ----------------------------------------------------------------


def test_social_habituation_halves_a_winner_for_3_frames_and_never_blocks() -> None:
    memory = AttentionMemory.for_social(CONFIG)
    face = WorldAngles(0.1, 0.0)
    memory.remember(face, frame=10)
    assert [memory.factor_at(face, f) for f in (10, 11, 12)] == [0.5, 0.5, 0.5]
    assert memory.factor_at(face, 13) == 1.0 and len(memory) == 0
    assert memory.factor_at(WorldAngles(-0.3, 0.0), 11) == 1.0  # elsewhere: untouched
    flat = np.ones(SMALL, np.float32)
    memory.remember(WorldAngles(0.0, 0.0), frame=20)
    halved = memory.apply_to_map(flat, CAMERA, AHEAD, 21)
    assert halved[24, 32] == pytest.approx(0.5) and halved.min() == pytest.approx(0.5)
    assert not memory.mask_for_map(SMALL, CAMERA, AHEAD, 21, blocked_only=True).any()


def test_a_face_that_just_won_yields_to_an_equally_salient_one() -> None:
    memory = AttentionMemory.for_social(CONFIG)
    head = WorldAngles(0.0, -0.2)
    faces = [
        Candidate("face", 0, 0.2, 0.0, 0.5, "face 0"),
        Candidate("face", 1, -0.2, 0.0, 0.5, "face 1"),
    ]
    chosen = []
    for frame in range(12):
        directions = [WorldAngles(head.yaw + c.yaw, head.pitch + c.pitch) for c in faces]
        factors = [memory.factor_at(d, frame) for d in directions]
        winner = select_candidate(faces, factors)
        assert winner is not None
        chosen.append(winner.index)
        memory.remember(directions[faces.index(winner)], frame)
    assert chosen[:2] == [0, 1]  # frame 0: tie, the first; frame 1: face 0 habituated
    assert min(chosen.count(0), chosen.count(1)) >= 4  # attention is shared


# --- bad data ------------------------------------------------------------------------


def test_non_finite_directions_are_refused_or_score_zero() -> None:
    memory = scanning()
    with pytest.raises(ValueError):
        memory.remember(WorldAngles(math.nan, 0.0), frame=0)
    assert memory.factor_at(WorldAngles(0.0, math.inf), 0) == 0.0
    memory.remember(WorldAngles(0.0, 0.0), frame=0)
    with pytest.raises(ValueError):
        memory.apply_to_map(np.ones(SMALL, np.float32), CAMERA, WorldAngles(math.nan, 0.0), 0)


def test_an_image_of_another_size_than_the_camera_is_a_wiring_error() -> None:
    memory = scanning()
    memory.remember(WorldAngles(0.0, 0.0), frame=0)
    flat = np.ones(SMALL, np.float32)
    assert memory.apply_to_map(flat, CAMERA, AHEAD, 0, FULL).shape == SMALL
    with pytest.raises(ValueError, match="does not match camera"):
        memory.apply_to_map(flat, CAMERA, AHEAD, 0, (240, 320))
    qvga = dataclasses.replace(CAMERA, width=320, height=240)
    assert memory.apply_to_map(flat, qvga, AHEAD, 0, (240, 320)).shape == SMALL


def test_forget_all_empties_the_memory() -> None:
    memory = scanning()
    memory.remember(WorldAngles(0.0, 0.0), frame=0)
    memory.forget_all()
    assert len(memory) == 0
    assert memory.factor_at(WorldAngles(0.0, 0.0), 1) == 1.0
