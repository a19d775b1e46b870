"""The social subtree: a selector over the four face/sound cases, then the head."""

from __future__ import annotations

import random

import py_trees

from attention_bt.behaviours.actions import LookAt
from attention_bt.behaviours.checks import CheckFacesVisible, CheckVoiceHeard
from attention_bt.behaviours.decorators import KeepRunning
from attention_bt.behaviours.social import (
    BeginSocial,
    ChooseMotionTarget,
    ChooseSocialTarget,
    NothingToAttend,
    ReportEngagement,
)
from attention_bt.blackboard import DEFAULT_NAMESPACE
from attention_bt.model.config import AttentionConfig


def create_social(
    config: AttentionConfig,
    namespace: str = DEFAULT_NAMESPACE,
    rng: random.Random | None = None,
) -> py_trees.behaviour.Behaviour:
    """Social mode (D5.3 4.5)::

    Social (sequence with memory)
      Begin social                   no fixation, nothing habituated (once per request)
      Attend (always running)
        Attend once (sequence)
          Report engagement          social/2 while a person is near
          Which case? (selector)
            Faces and voice: faces visible?, voice heard?, choose
            Faces only:      faces visible?, choose
            Voice only:      voice heard?, choose (turn to it, even outside the view)
            Choose: motion   nobody to attend: look at what moves (motionStimulus)
            Nothing:         the head stays still
          Look at goal               minimum-jerk move, realign if needed
    """
    ns = namespace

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
                ChooseSocialTarget(config, "faces and voice", namespace=ns),
            ),
            case(
                "Faces only",
                CheckFacesVisible(namespace=ns),
                ChooseSocialTarget(config, "faces only", namespace=ns),
            ),
            case(
                "Voice only",
                CheckVoiceHeard(namespace=ns),
                ChooseSocialTarget(config, "voice only", namespace=ns),
            ),
            ChooseMotionTarget(config, namespace=ns),
            NothingToAttend(config, namespace=ns),
        ],
    )
    attend = py_trees.composites.Sequence(
        "Attend once",
        memory=False,
        children=[ReportEngagement(config, namespace=ns), cases, LookAt(config, namespace=ns)],
    )
    return py_trees.composites.Sequence(
        "Social",
        memory=True,
        children=[BeginSocial(config, rng, namespace=ns), KeepRunning("Attend", attend)],
    )
