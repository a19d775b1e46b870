"""Which mode runs: the request the dispatcher runs, its guards, and the status report.

A new request for another mode switches at once. A new request for the mode already
running must restart it from a clean state (seeking searches again, scanning forgets
its map), so :class:`SwitchMode` clears ``running`` for exactly one tick: every guard
then fails, the running subtree is invalidated (its head goal cancelled) and on the
next tick it starts afresh with the new request. The guards' condition,
:class:`RunningModeIs`, only reads the blackboard: checks have no side effects.
"""

from __future__ import annotations

from py_trees.common import Status

from attention_bt.behaviours.base import AttentionBehaviour
from attention_bt.blackboard import DEFAULT_NAMESPACE, SEARCHING, AttentionStatus
from attention_bt.model.modes import ModeRequest


class SwitchMode(AttentionBehaviour):
    """Decides which request the mode subtrees run: owns ``running``.

    ``running`` follows ``mode``; for a new request of the mode already running it is
    None for one tick (the restart). Each new request resets ``status`` to
    ``<mode>/1``, so an old outcome is never reported for it. Always SUCCESS.
    """

    READS = ("mode", "running")
    WRITES = ("status",)
    EXCLUSIVE = ("running",)

    def __init__(self, name: str = "Switch mode", namespace: str = DEFAULT_NAMESPACE) -> None:
        super().__init__(name, namespace)

    def update(self) -> Status:
        mode: ModeRequest | None = self.get("mode")
        running: ModeRequest | None = self.get("running")
        if mode is None:
            self.set("running", None)
            return self.says(Status.SUCCESS, "no mode requested yet")
        if running is not None and running.seq == mode.seq:
            return self.says(Status.SUCCESS, f"running {mode.state} (request #{mode.seq})")
        self.set("status", AttentionStatus(mode.state, SEARCHING))
        if running is not None and running.state == mode.state:
            self.set("running", None)
            return self.says(
                Status.SUCCESS, f"request #{mode.seq} for {mode.state} again: restarting it"
            )
        self.set("running", mode)
        return self.says(Status.SUCCESS, f"starting {mode.state} (request #{mode.seq})")


class RunningModeIs:
    """The condition of a mode subtree's eternal guard: ``running`` is ``state``.

    Pure: it reads the blackboard and answers, nothing else.
    """

    def __init__(self, state: str, running_key: str) -> None:
        self.state = state
        self.running_key = running_key

    def __call__(self, blackboard: object) -> bool:
        try:
            running = blackboard.get(self.running_key)  # type: ignore[attr-defined]
        except KeyError:
            return False
        return isinstance(running, ModeRequest) and running.state == self.state


class NoModeRan(AttentionBehaviour):
    """The dispatcher's last child: no mode subtree ran this tick. Issues no command.

    Always SUCCESS; says why: no mode yet, the restart tick of a repeated request, or
    the mode's subtree failed (its own feedback says why).
    """

    READS = ("mode", "running")

    def __init__(self, name: str = "No mode", namespace: str = DEFAULT_NAMESPACE) -> None:
        super().__init__(name, namespace)

    def update(self) -> Status:
        mode: ModeRequest | None = self.get("mode")
        if mode is None:
            return self.says(Status.SUCCESS, "no mode requested yet")
        if self.get("running") is None:
            return self.says(Status.SUCCESS, f"{mode.state} restarts for request #{mode.seq}")
        return self.says(Status.SUCCESS, f"{mode.state} did not run this tick: its subtree failed")


class ReportStatus(AttentionBehaviour):
    """Makes sure the status names the requested mode. Writes ``status``.

    A subtree that has not reported yet this mode gets ``<mode>/1``. Always SUCCESS.
    """

    READS = ("mode", "status")
    WRITES = ("status",)

    def __init__(self, name: str = "Report status", namespace: str = DEFAULT_NAMESPACE) -> None:
        super().__init__(name, namespace)

    def update(self) -> Status:
        mode: ModeRequest | None = self.get("mode")
        status: AttentionStatus | None = self.get("status")
        if mode is None:
            return self.says(Status.SUCCESS, "no mode yet: nothing to report")
        if status is None or status.state != mode.state:
            status = AttentionStatus(mode.state, SEARCHING)
            self.set("status", status)
        return self.says(Status.SUCCESS, f"{status.state}/{status.value}")
