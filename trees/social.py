"""The social subtree: a selector over the four face/sound cases, then the head."""

from __future__ import annotations

import random

import py_trees

from attention_bt.behaviours.actions import LookAt
from attention_bt.behaviours.checks import CheckFacesVisible, CheckVoiceHeard
from attention_bt.behaviours.social import (
    ChooseSocialTarget,
    NothingToAttend,
    ReportEngagement,
    SocialState,
)
from attention_bt.blackboard import DEFAULT_NAMESPACE
from attention_bt.model.config import AttentionConfig


def create_social(
    config: AttentionConfig,
    namespace: str = DEFAULT_NAMESPACE,
    rng: random.Random | None = None,
) -> py_trees.behaviour.Behaviour:
    """Social mode (D5.3 4.5)::

    Social (sequence)
      Report engagement            social/2 while a person is near
      Which case? (selector)
        Faces and voice: faces visible?, voice heard?, choose
        Faces only:      faces visible?, choose
        Voice only:      voice heard?, choose (turn to it, even outside the view)
        Nothing:         the head stays still
      Look at goal                 minimum-jerk move, realign if needed
    """
    ns = namespace
    state = SocialState(config, rng)

    def case(name: str, *children: py_trees.behaviour.Behaviour) -> py_trees.composites.Sequence:
        return py_trees.composites.Sequence(name, memory=False, children=list(children))

    cases = py_trees.composites.Selector(
        "Which case?",
        memory=False,
        children=[
            case(
                "Faces and voice",
                CheckFacesVisible(namespace=ns),
                CheckVoiceHeard(namespace=ns),
                ChooseSocialTarget(config, state, "faces and voice", namespace=ns),
            ),
            case(
                "Faces only",
                CheckFacesVisible(namespace=ns),
                ChooseSocialTarget(config, state, "faces only", namespace=ns),
            ),
            case(
                "Voice only",
                CheckVoiceHeard(namespace=ns),
                ChooseSocialTarget(config, state, "voice only", namespace=ns),
            ),
            NothingToAttend(state, namespace=ns),
        ],
    )
    return py_trees.composites.Sequence(
        "Social",
        memory=False,
        children=[ReportEngagement(config, namespace=ns), cases, LookAt(config, namespace=ns)],
    )
