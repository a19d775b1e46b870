"""The root: copy fresh inputs to the blackboard, run the guarded mode subtree, report.

::

    Attention (parallel: success on all)
      Topics2BB (sequence)
        Inputs2BB            fresh faces, voice, image, joints, pose; stale -> None
        ModeRequests2BB      newest validated /overtAttention/set_mode request
        Switch mode          which request runs; a repeated request restarts its mode
      Modes (selector)
        Social?    (eternal guard) -> Social
        Scanning?  (eternal guard) -> Scanning
        Seeking?   (eternal guard) -> Seeking
        Location?  (eternal guard) -> Location
        Disabled?  (eternal guard) -> Disabled
        No mode
      Report status          what /overtAttention/mode publishes this tick

A mode switch fails the running subtree's guard on the very next tick, which
invalidates it: its head goal is cancelled and, when the mode comes back (or the same
mode is asked for again), it starts afresh from its ``Begin <mode>`` step.
"""

from __future__ import annotations

import random

import py_trees

from attention_bt.behaviours.base import AttentionBehaviour
from attention_bt.behaviours.dispatch import NoModeRan, ReportStatus, RunningModeIs, SwitchMode
from attention_bt.behaviours.inputs import Inputs2BB, ModeRequests2BB
from attention_bt.blackboard import DEFAULT_NAMESPACE, key
from attention_bt.model.config import AttentionConfig
from attention_bt.model.modes import MODES
from attention_bt.ports import Ports

from .disabled import create_disabled
from .location import create_location
from .scanning import create_scanning
from .seeking import create_seeking
from .social import create_social


def create_mode_dispatcher(
    config: AttentionConfig, namespace: str = DEFAULT_NAMESPACE, rng: random.Random | None = None
) -> py_trees.composites.Selector:
    """One eternal guard per mode (on ``running``), then "No mode"."""
    subtrees = {
        "social": create_social(config, namespace, rng),
        "scanning": create_scanning(config, namespace),
        "seeking": create_seeking(config, namespace),
        "location": create_location(config, namespace),
        "disabled": create_disabled(config, namespace),
    }
    assert tuple(subtrees) == MODES
    running_key = key(namespace, "running")
    guards: list[py_trees.behaviour.Behaviour] = [
        py_trees.decorators.EternalGuard(
            name=f"{mode.capitalize()}?",
            child=subtree,
            condition=RunningModeIs(mode, running_key),
            blackboard_keys=[running_key],
        )
        for mode, subtree in subtrees.items()
    ]
    guards.append(NoModeRan(namespace=namespace))
    return py_trees.composites.Selector("Modes", memory=False, children=guards)


def create_attention_tree(
    config: AttentionConfig,
    ports: Ports,
    namespace: str = DEFAULT_NAMESPACE,
    rng: random.Random | None = None,
) -> py_trees.behaviour.Behaviour:
    """The whole attention controller as one subtree, its ports bound.

    A behaviour controller can hold it as a child and share the blackboard under
    ``namespace``. With ``ports.modes`` set, the tree owns the ``mode`` key and takes
    requests from it; with ``ports.modes`` None, whoever embeds the tree writes
    ``<namespace>/mode`` (e.g. with :class:`attention_bt.behaviours.inputs.SetMode`).
    """
    topics: list[py_trees.behaviour.Behaviour] = [Inputs2BB(config, namespace=namespace)]
    if ports.modes is not None:
        topics.append(ModeRequests2BB(config.initial_mode, namespace=namespace))
    topics.append(SwitchMode(namespace=namespace))
    root = py_trees.composites.Parallel(
        "Attention",
        policy=py_trees.common.ParallelPolicy.SuccessOnAll(synchronise=False),
        children=[
            py_trees.composites.Sequence("Topics2BB", memory=False, children=list(topics)),
            create_mode_dispatcher(config, namespace, rng),
            ReportStatus(namespace=namespace),
        ],
    )
    for node in root.iterate():
        if isinstance(node, AttentionBehaviour):
            node.bind(ports)
    return root
