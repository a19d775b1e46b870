"""No key a mode writes survives into another mode: each mode runs a while with
something to work on (people, a voice, a panorama, a point), then the next mode is
asked for; after its first tick, every other mode's state is gone and nothing it
chose is left on the blackboard."""

from __future__ import annotations

import itertools

import pytest

from attention_bt.blackboard import MODE_STATE_KEYS, MODE_WORK_KEYS
from attention_bt.model.config import AttentionConfig
from attention_bt.model.modes import MODES

from .rig import Rig
from .test_scanning import spots

LOCATION = (2.0, 1.0, 1.0)


def busy_rig() -> Rig:
    rig = Rig.attention(AttentionConfig())
    rig.world.show(spots())
    rig.world.add_person(10.0, depth=1.5, label="ana")
    rig.world.add_person(-25.0, depth=2.0, label="ben")
    rig.world.speak_from(-25.0)
    return rig


def ask(rig: Rig, mode: str) -> None:
    rig.request(mode, *(LOCATION if mode == "location" else (0.0, 0.0, 0.0)))


@pytest.mark.parametrize(("first", "then"), list(itertools.permutations(MODES, 2)))
def test_no_key_a_mode_writes_survives_into_the_next(first: str, then: str) -> None:
    rig = busy_rig()
    ask(rig, first)
    rig.tick(40)
    written = {name for name in MODE_WORK_KEYS if rig.read(name, None) is not None}
    if first in MODE_STATE_KEYS:
        assert MODE_STATE_KEYS[first] in written, f"{first} kept no state: nothing to test"
    ask(rig, then)
    rig.tick()
    pair = rig.status_pair()
    assert pair is not None and pair[0] == then
    others = {key for mode, key in MODE_STATE_KEYS.items() if mode != then}
    left = {name for name in others if rig.read(name, None) is not None}
    assert not left, f"{first} -> {then}: {sorted(left)} survived"
    if then != "scanning":  # scanning's own leaves write these again at once
        for name in ("motion", "handover", "diagnostics"):
            assert rig.read(name, None) is None, f"{first} -> {then}: {name} survived"
