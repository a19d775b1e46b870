"""The demo's phases: what each shows, what to watch for, and how long it lasts.

Each phase has its full length (the default demo) and the least time it needs to show
its outcome, measured in the simulator on the 2-core machine (2026-12-22):

- social: person 2 starts to speak about 4 s into the phase and is turned to within a
  second; a glance back at person 1 follows about 3 s later (9 s);
- scanning: four distinct directions in the first 4 s (4 s);
- seeking: the base has turned its first quarter 8.6 s in, and the person on the left
  is met in the sweep that follows, 12.3-12.4 s in (five runs); the phase ends as soon
  as the status says found or not, so its time is only a limit (16 s);
- location: the head is on the point 0.5 s after the request (3 s);
- disabled: its status comes within 0.2 s; no head goal may follow (3 s).

``--duration S`` gives each phase its least time, then shares what is left of ``S``
in proportion to what each lacks of its full length (:func:`phase_seconds`). So a
short demo still shows every outcome; below the sum of the least times (35 s, of which
seeking ends early, so about 31 s in all) the phases get just that.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass


@dataclass(frozen=True)
class Phase:
    """One mode of the demo, with its scenario and what the narration says.

    ``story`` says what happens; ``watch`` what a newcomer should watch for on the
    robot (the simulator's ground truth, narrated) and in the live tree.
    """

    mode: str
    scenario: str
    seconds: float
    least: float
    story: str
    watch: str
    location: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        if not 0.0 < self.least <= self.seconds:
            raise ValueError(
                f"phase {self.mode}: least {self.least} s must be in (0, seconds {self.seconds}]"
            )


PHASES = (
    Phase(
        "social",
        "demo.yaml",
        30.0,
        9.0,
        "Visitors arrive and talk in turn (scenarios/demo.yaml).",
        "the head turning to a visitor who starts to speak in view (person 2, on the "
        "left, a few seconds in) and glancing at the others now and then; a voice from "
        "outside the view is not turned to while a face is in view (D5.3).",
    ),
    Phase(
        "scanning",
        "nobody.yaml",
        15.0,
        4.0,
        "Nobody is there (scenarios/nobody.yaml).",
        "the head looking from one salient spot of the room to another, never straight "
        "back to where it just looked.",
    ),
    Phase(
        "seeking",
        "seek_left.yaml",
        50.0,
        16.0,
        "Someone stands silently on the robot's left, a little behind it, out of the "
        "head's reach (scenarios/seek_left.yaml).",
        "the head sweeping right and left, the base turning a quarter to the left, then "
        "the head sweeping again and stopping on the person who looks at the robot "
        "(status seeking/2).",
    ),
    Phase(
        "location",
        "nobody.yaml",
        8.0,
        3.0,
        "Look at a point 1.5 m ahead and 1 m to the left, at table height (0.8 m).",
        "the head turning left and down to the point and holding there (status location/2).",
        (1.5, 1.0, 0.8),
    ),
    Phase(
        "disabled",
        "nobody.yaml",
        5.0,
        3.0,
        "Disabled: attention off.",
        "the head centring, then staying still: no head goal after that.",
    ),
)


def phase_seconds(phases: Sequence[Phase], duration: float | None) -> list[float]:
    """How long each phase runs: its full length without ``duration``; with one, its
    least time plus a share of what is left of ``duration`` in proportion to what it
    lacks of its full length; beyond the full lengths' sum, every full length scaled."""
    full = sum(p.seconds for p in phases)
    if duration is None or not phases:
        return [p.seconds for p in phases]
    if duration >= full:
        return [p.seconds * duration / full for p in phases]
    spare = max(duration - sum(p.least for p in phases), 0.0)
    lacking = sum(p.seconds - p.least for p in phases)
    share = spare / lacking if lacking > 0 else 0.0
    return [p.least + (p.seconds - p.least) * share for p in phases]
