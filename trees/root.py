"""The root: copy fresh inputs to the blackboard, run the guarded mode subtree, report.

::

    Attention (parallel: success on all)
      Topics2BB (sequence)
        Inputs2BB            fresh faces, voice, image, joints, pose; stale -> None
        ModeRequests2BB      newest validated /overtAttention/set_mode request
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
mode is asked for again), it starts afresh.
"""

from __future__ import annotations

import random

import py_trees
from py_trees.common import Status

from attention_bt.behaviours.base import AttentionBehaviour
from attention_bt.behaviours.checks import ModeIs
from attention_bt.behaviours.inputs import Inputs2BB, ModeRequests2BB
from attention_bt.blackboard import DEFAULT_NAMESPACE, AttentionStatus, key
from attention_bt.model.config import AttentionConfig
from attention_bt.model.modes import MODES, ModeRequest
from attention_bt.ports import Ports

from .disabled import create_disabled
from .location import create_location
from .scanning import create_scanning
from .seeking import create_seeking
from .social import create_social


class ReportStatus(AttentionBehaviour):
    """Makes sure the status names the active mode. Reads ``mode``; writes ``status``.

    A subtree that has not reported yet this mode gets ``<mode>/1``. Always SUCCESS.
    """

    def __init__(self, name: str = "Report status", namespace: str = DEFAULT_NAMESPACE) -> None:
        super().__init__(name, namespace)
        self.reads("mode")
        self.writes("status")

    def update(self) -> Status:
        mode: ModeRequest | None = self.get("mode")
        status: AttentionStatus | None = self.get("status")
        if mode is None:
            return self.says(Status.SUCCESS, "no mode yet: nothing to report")
        if status is None or status.state != mode.state:
            status = AttentionStatus(mode.state, 1)
            self.set("status", status)
        return self.says(Status.SUCCESS, f"{status.state}/{status.value}")


class NoModeRan(AttentionBehaviour):
    """The dispatcher's last child: no mode subtree ran this tick. Issues no command.

    Reads ``mode``. Always SUCCESS; says why: no mode yet, or the mode's subtree
    failed (its own feedback says why) or is restarting for a fresh request.
    """

    def __init__(self, name: str = "No mode", namespace: str = DEFAULT_NAMESPACE) -> None:
        super().__init__(name, namespace)
        self.reads("mode")

    def update(self) -> Status:
        mode: ModeRequest | None = self.get("mode")
        if mode is None:
            return self.says(Status.SUCCESS, "no mode requested yet")
        return self.says(
            Status.SUCCESS,
            f"{mode.state} did not run this tick: its subtree failed, or it restarts "
            f"for request #{mode.seq}",
        )


def create_mode_dispatcher(
    config: AttentionConfig, namespace: str = DEFAULT_NAMESPACE, rng: random.Random | None = None
) -> py_trees.composites.Selector:
    subtrees = {
        "social": create_social(config, namespace, rng),
        "scanning": create_scanning(config, namespace),
        "seeking": create_seeking(config, namespace),
        "location": create_location(config, namespace),
        "disabled": create_disabled(config, namespace),
    }
    assert tuple(subtrees) == MODES
    mode_key = key(namespace, "mode")
    guards: list[py_trees.behaviour.Behaviour] = [
        py_trees.decorators.EternalGuard(
            name=f"{mode.capitalize()}?",
            child=subtree,
            condition=ModeIs(mode, mode_key),
            blackboard_keys=[mode_key],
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
