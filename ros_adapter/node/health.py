"""The node's health on ``/diagnostics``, with ``diagnostic_updater``.

(Not to be confused with :mod:`ros_adapter.node.diagnostics`, verbose mode's images.)

One ``diagnostic_updater.Updater`` (hardware id ``pepper-attention``) with one status
per concern, each named ``overtAttention: <name>`` by the updater:

- ``faces``, ``sound``, ``joints``, ``pose``, ``camera``: the input's measured rate
  (messages a second over the last :data:`RATE_WINDOW_S`) and the age of its newest
  message; OK while fresh, WARN when stale (older than ``stalenessBudget``; joints
  against ``jointStateTimeout``), ERROR when nothing ever arrived. The camera reads
  OK, "not needed in <mode>", while it is not subscribed to;
- ``tick``: the tick loop's rate and jitter over the same window;
- ``head``: whether the head's action server is connected;
- ``face latency``: the face detector's latency measured from the head's own turns
  (:mod:`attention_bt.model.latency`) against ``faceDetectionLatency``; WARN when the
  two differ by more than :data:`LATENCY_WARN_S` (the node dates faces with the
  measured one, but the configuration is wrong);
- ``mode``: the requested and running mode and the published status.

Levels and thresholds are in ``docs/diagnostics.md``. The verdicts are pure functions
(tested without ROS); :class:`NodeHealth` gathers their inputs and is called once a
tick from the tick thread (:meth:`NodeHealth.update`): the updater publishes at its own
period (``~diagnostic_period``, 1 s by default). If the tick loop stalls, nothing is
published, and the diagnostic aggregator marks the statuses STALE.
"""

from __future__ import annotations

import contextlib
import math
from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from attention_bt.model.config import AttentionConfig

OK, WARN, ERROR = 0, 1, 2  # diagnostic_msgs/DiagnosticStatus levels
HARDWARE_ID = "pepper-attention"
DIAGNOSTIC_PERIOD_S = 1.0
"""s, ``~diagnostic_period`` when the launch does not set it (diagnostic_updater's own
default, set on the parameter server so that the updater reads it from rospy's cache)."""
PERIOD_CHECK_S = 0.25
"""s, how often diagnostic_updater reads ``~diagnostic_period`` again (its own 4 Hz): the
node calls the updater only once that or the period is over."""
RATE_WINDOW_S = 5.0
"""The window (s) that input rates and the tick's rate and jitter are measured over."""
TICK_RATE_WARN = 0.9
"""The tick is WARN below this fraction of ``tickRate`` (ERROR below :data:`TICK_RATE_ERROR`)."""
TICK_RATE_ERROR = 0.5
TICK_JITTER_WARN = 0.25
"""The tick is WARN when the p95 of |period - 1/tickRate| exceeds this fraction of a period."""
LATENCY_WARN_S = 0.1
"""The face latency is WARN when measured this far from the configured one."""
FUTURE_S = 0.05
"""A newest message this far ahead of the clock is from before a jump back."""

INPUTS = (
    ("faces", "FaceDetection"),
    ("sound", "SoundLocalization"),
    ("joints", "JointStates"),
    ("pose", "RobotPose"),
)
"""Status name and topic-file key of each input besides the camera."""


@dataclass(frozen=True)
class Verdict:
    """One status: its level, the line a person reads, and the key/values beside it."""

    level: int
    message: str
    values: tuple[tuple[str, str], ...] = ()


def input_verdict(
    topic: str,
    *,
    now: float,
    newest: float | None,
    since: float | None,
    ever: bool,
    rate_hz: float,
    budget_s: float,
    needed: bool = True,
    mode: str = "",
) -> Verdict:
    """An input's status.

    ``newest``: clock time of its newest message (None: none yet); ``since``: when it
    was subscribed to (None: not subscribed); ``ever``: a message arrived at some time
    (maybe before a re-subscription). For ``budget_s`` after subscribing, no message
    yet is OK (a message cannot be late before then).
    """
    values: list[tuple[str, str]] = [
        ("topic", topic),
        ("rate_hz", f"{rate_hz:.1f}"),
        ("budget_s", f"{budget_s:g}"),
    ]
    if not needed:
        return Verdict(OK, f"not needed in {mode}", (*values, ("subscribed", "no")))
    if newest is None or since is None or newest < since:
        waited = now - since if since is not None else 0.0
        values.append(("subscribed_s_ago", f"{waited:.1f}"))
        if waited <= budget_s:
            return Verdict(OK, f"subscribed {waited:.1f} s ago, no message yet", tuple(values))
        if ever and newest is not None:
            return Verdict(
                WARN,
                f"stale: nothing since subscribing {waited:.1f} s ago "
                f"(newest {now - newest:.1f} s old)",
                tuple(values),
            )
        return Verdict(ERROR, f"never arrived ({waited:.1f} s since subscribing)", tuple(values))
    age = now - newest
    values.append(("age_s", f"{age:.3f}"))
    if age < -FUTURE_S:
        return Verdict(
            WARN, f"stale: newest {-age:.1f} s in the future (the clock jumped back)", tuple(values)
        )
    if age > budget_s:
        return Verdict(
            WARN,
            f"stale: newest {age:.2f} s old (budget {budget_s:g} s), {rate_hz:.1f} Hz",
            tuple(values),
        )
    return Verdict(OK, f"{rate_hz:.1f} Hz, newest {max(age, 0.0):.2f} s old", tuple(values))


def tick_verdict(periods: Sequence[float], hz: float) -> Verdict:
    """The tick loop from its recent periods (s) against ``tickRate`` (``hz``)."""
    nominal = 1.0 / hz
    if not periods:
        return Verdict(OK, "first tick", (("target_hz", f"{hz:g}"),))
    rate = len(periods) / sum(periods)
    deviations = sorted(abs(p - nominal) for p in periods)
    jitter = deviations[min(len(deviations) - 1, math.ceil(0.95 * len(deviations)) - 1)]
    longest = max(periods)
    values = (
        ("rate_hz", f"{rate:.2f}"),
        ("target_hz", f"{hz:g}"),
        ("jitter_ms_p95", f"{jitter * 1000.0:.1f}"),
        ("longest_period_ms", f"{longest * 1000.0:.1f}"),
        ("periods", str(len(periods))),
    )
    text = (
        f"{rate:.1f} Hz (target {hz:g}), jitter p95 {jitter * 1000.0:.1f} ms, "
        f"longest period {longest * 1000.0:.0f} ms"
    )
    if rate < TICK_RATE_ERROR * hz:
        return Verdict(ERROR, f"too slow: {text}", values)
    if rate < TICK_RATE_WARN * hz:
        return Verdict(WARN, f"slow: {text}", values)
    if jitter > TICK_JITTER_WARN * nominal:
        return Verdict(WARN, f"irregular: {text}", values)
    return Verdict(OK, text, values)


def head_verdict(action: str, connected: bool) -> Verdict:
    values = (("action", action), ("connected", "yes" if connected else "no"))
    if connected:
        return Verdict(OK, "action server connected", values)
    return Verdict(ERROR, "action server not connected: the head cannot move", values)


def latency_verdict(estimate: Any, configured: float) -> Verdict:
    """The face latency faces are dated with: measured (``estimate.trusted``) or, until
    enough head turns agree, the configured one."""
    spread = estimate.spread
    values = (
        ("configured_s", f"{configured:.2f}"),
        ("dated_with_s", f"{estimate.value:.2f}"),
        ("measurements", str(estimate.measurements)),
        ("last_spread_deg", "none" if spread is None else f"{math.degrees(spread):.1f}"),
    )
    if not estimate.trusted:
        why = "measurements disagree" if estimate.measurements > 1 else "not measured yet"
        return Verdict(OK, f"{why}: faces dated with the configured {configured:.2f} s", values)
    text = f"measured {estimate.value:.2f} s from the head's turns"
    if abs(estimate.value - configured) > LATENCY_WARN_S:
        return Verdict(
            WARN, f"{text}; faceDetectionLatency says {configured:.2f} s: set it", values
        )
    return Verdict(OK, text, values)


def mode_verdict(mode: Any, running: Any, status: Any) -> Verdict:
    """The newest request, the request whose subtree runs, and the published status."""
    requested = getattr(mode, "state", None)
    runs = getattr(running, "state", None)
    state, value = getattr(status, "state", None), getattr(status, "value", None)
    reported = f"{state}/{value}" if state is not None else "none"
    values = (
        ("requested", requested or "none"),
        ("request", str(getattr(mode, "seq", "none"))),
        ("running", runs or "none"),
        ("status", reported),
    )
    if requested is None:
        return Verdict(OK, "no mode requested yet", values)
    if state is None:
        return Verdict(OK, f"{requested}, no status yet", values)
    return Verdict(OK, reported, values)


class NodeHealth:
    """The verdicts on ``/diagnostics``: make it after ``rospy.init_node``, then call
    :meth:`update` once a tick from the tick thread (it publishes at its own period).

    ``sensors`` is a :class:`ros_adapter.node.sensors.RosSensorSource`, ``head`` an
    :class:`ros_adapter.node.head.ActionHeadPort`, ``clock`` the node's clock (s) and
    ``blackboard`` reads a key of the tree's namespace (None when absent).
    """

    def __init__(
        self,
        config: AttentionConfig,
        sensors: Any,
        head: Any,
        clock: Callable[[], float],
        blackboard: Callable[[str], Any],
    ) -> None:
        import diagnostic_updater
        import rospy

        self._config = config
        self._sensors = sensors
        self._head = head
        self._clock = clock
        self._blackboard = blackboard
        self._ticks: deque[float] = deque(maxlen=int(RATE_WINDOW_S * config.tick_rate_hz) + 1)
        if not rospy.has_param("~diagnostic_period"):
            # unset, the updater asks the master for it every 0.25 s (rospy caches only a
            # value that exists), each call blocking the tick for up to 3.4 ms
            rospy.set_param("~diagnostic_period", DIAGNOSTIC_PERIOD_S)
        self._updater = diagnostic_updater.Updater()
        self._updater.setHardwareID(HARDWARE_ID)
        self._due = -math.inf  # before this clock time the updater would do nothing
        for name, key in INPUTS:
            budget = "joint_state_timeout_s" if name == "joints" else "staleness_s"
            self._add(name, self._input_status(sensors.topic_of[key], budget, camera=False))
        self._add("camera", self._input_status(sensors.camera_topic, "staleness_s", True))
        self._add("tick", self._tick_status)
        self._add("head", lambda: head_verdict(head.action, head.server_available))
        self._add(
            "face latency",
            lambda: latency_verdict(sensors.face_latency(), self._config.face_detection_latency_s),
        )
        self._add(
            "mode",
            lambda: mode_verdict(blackboard("mode"), blackboard("running"), blackboard("status")),
        )

    def update(self) -> None:
        """Note this tick; publish if the updater's period is over."""
        import rospy

        now = self._clock()
        self._ticks.append(now)
        if now < self._due:
            # neither its period nor its 0.25 s parameter check is over: the updater
            # would only build four genpy Time and Duration objects to find that out
            return
        with contextlib.suppress(rospy.ROSException):  # shutting down: publisher closed
            self._updater.update()
        u = self._updater
        self._due = min(
            u.last_time.to_sec() + float(u.period),
            u.last_time_period_checked.to_sec() + PERIOD_CHECK_S,
        )

    def restart(self) -> None:
        """The clock jumped back (the node's one reset point calls this): forget the old
        timeline's ticks, and publish again at once (the updater would wait until time
        caught up with its last publication)."""
        import rospy

        self._ticks.clear()
        self._due = -math.inf
        self._updater.last_time = rospy.Time(0)
        self._updater.last_time_period_checked = rospy.Time(0)

    # --- the statuses ----------------------------------------------------------------

    def _add(self, name: str, verdict: Callable[[], Verdict]) -> None:
        def fill(stat: Any) -> Any:
            try:
                v = verdict()
            except Exception as err:  # a status must never stop the tick
                v = Verdict(ERROR, f"cannot tell: {type(err).__name__}: {err}")
            stat.summary(v.level, v.message)
            for key, value in v.values:
                stat.add(key, value)
            return stat

        self._updater.add(name, fill)

    def _input_status(self, topic: str, budget: str, camera: bool) -> Callable[[], Verdict]:
        """``budget``: the configuration's field, read each time (live tuning)."""
        sensors = self._sensors

        def verdict() -> Verdict:
            now = self._clock()
            needed, mode = sensors.camera_wanted() if camera else (True, "")
            return input_verdict(
                topic,
                now=now,
                newest=sensors.arrivals().get(topic),
                since=sensors.subscribed_since(topic),
                ever=sensors.first_arrivals().get(topic) is not None,
                rate_hz=sensors.arrival_rate(topic, now, RATE_WINDOW_S),
                budget_s=float(getattr(self._config, budget)),
                needed=needed,
                mode=mode,
            )

        return verdict

    def _tick_status(self) -> Verdict:
        ticks = list(self._ticks)
        periods = [b - a for a, b in zip(ticks, ticks[1:], strict=False) if b > a]
        return tick_verdict(periods, self._config.tick_rate_hz)
