"""The scanning subtree: saliency, habituation, inhibition of return, winner-take-all."""

from __future__ import annotations

import py_trees

from attention_bt.behaviours.actions import Dwell, LookAt
from attention_bt.behaviours.decorators import KeepRunning
from attention_bt.behaviours.scanning import (
    BeginScanning,
    ReportDiscovery,
    SelectScanTarget,
    UpdateSaliency,
)
from attention_bt.blackboard import DEFAULT_NAMESPACE
from attention_bt.model.config import AttentionConfig


def create_scanning(
    config: AttentionConfig, namespace: str = DEFAULT_NAMESPACE
) -> py_trees.behaviour.Behaviour:
    """Scanning mode (D5.3 4.3)::

    Scanning (sequence with memory)
      Begin scanning          no map, nothing remembered (once per request)
      Scan (always running)
        Scan once (sequence)
          Report discovery      scanning/2 while someone with mutual gaze is seen
          Update saliency       each new frame -> spectral residual map, faces raised
          Fixation (sequence with memory)
            Select scan target  habituation + IOR + range mask -> winner-take-all
            Look at goal
            Dwell               scanningFixationTime
    """
    ns = namespace
    fixation = py_trees.composites.Sequence(
        "Fixation",
        memory=True,
        children=[
            SelectScanTarget(config, namespace=ns),
            LookAt(config, namespace=ns, realign=False),
            Dwell(lambda: config.scan_fixation_s, name="Fixate", namespace=ns),
        ],
    )
    scan = py_trees.composites.Sequence(
        "Scan once",
        memory=False,
        children=[
            ReportDiscovery(config, namespace=ns),
            UpdateSaliency(config, namespace=ns),
            fixation,
        ],
    )
    return py_trees.composites.Sequence(
        "Scanning",
        memory=True,
        children=[BeginScanning(config, namespace=ns), KeepRunning("Scan", scan)],
    )
