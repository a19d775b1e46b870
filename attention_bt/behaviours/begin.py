"""The one reset point of a mode's keys: every mode starts with ``Begin <mode>``.

A mode's work writes keys the next mode must not inherit: its state
(``social_state``, ``scan_state``, ``seek_state``, ``location_state``), the goal its
leaves chose, scanning's ``motion``, ``handover`` and ``diagnostics``
(:data:`attention_bt.blackboard.MODE_WORK_KEYS`). :class:`BeginMode` clears all of
them, whichever mode wrote them, then makes the new mode's state
(:meth:`BeginMode.begin`); so a key a mode writes is never seen by another mode
(``tests/behaviours/test_mode_keys.py`` switches between every pair of modes)."""

from __future__ import annotations

from py_trees.common import Status

from attention_bt.behaviours.base import AttentionBehaviour
from attention_bt.blackboard import DEFAULT_NAMESPACE, MODE_WORK_KEYS


class BeginMode(AttentionBehaviour):
    """Clears every mode's keys, then :meth:`begin`; always SUCCESS, saying so."""

    WRITES = MODE_WORK_KEYS

    def begin(self) -> str:
        """Make this mode's fresh state; the feedback message. Override."""
        return "no state"

    def update(self) -> Status:
        for name in MODE_WORK_KEYS:
            self.set(name, None)
        return self.says(Status.SUCCESS, self.begin())


class BeginDisabled(BeginMode):
    """Disabled keeps no state: it only clears the mode before it."""

    def __init__(self, name: str = "Begin disabled", namespace: str = DEFAULT_NAMESPACE) -> None:
        super().__init__(name, namespace)

    def begin(self) -> str:
        return "disabled: nothing kept from the mode before"
