"""Live tuning: a dynamic_reconfigure server for the running node.

``dynparam set /overtAttention peakHeadVelocity 100``, ``rqt_reconfigure`` or
``dynamic_reconfigure.client.Client("/overtAttention")`` change the keys of
``config/Attention.cfg`` (generated into ``attention_cfg.cfg.AttentionConfig`` by
:mod:`ros_adapter.codegen.cfggen`) while the node runs. Names and units are the configuration
file's.

Threading contract, as for the mode service: the server's callback runs on rospy's
thread and only validates. The keys that changed go through
:func:`~attention_bt.model.config.config_from_pairs` against the newest validated
configuration, exactly as at start-up; a valid request is queued (the newest wins) and
its values are returned; an invalid one is logged (the key, the value and the allowed
range) and the previous values are returned, so dynamic_reconfigure reports the request
as not taken. The tick thread calls :meth:`LiveTuning.apply` at the top of each tick,
which changes the shared configuration in place
(:meth:`~attention_bt.model.config.AttentionConfig.update_from`) and logs each change:
the tree reads the configuration every tick, so the values take effect on that tick.

The server starts from the node's running configuration (the file, then the private
parameters): those values are written to the private parameters before it starts, so
its first callback changes nothing. dynamic_reconfigure keeps the private parameters up
to date while the node runs; when it stops, :meth:`LiveTuning.shutdown` puts them back
as the node found them, so the next start reads the file and the launch file again,
not the last session's tuning.
"""

from __future__ import annotations

import copy
import dataclasses
import math
import threading
from collections.abc import Callable, Mapping
from typing import Any

from attention_bt.model.config import (
    KEYS,
    AttentionConfig,
    ConfigError,
    Range,
    config_from_pairs,
)

NODE_NAME = "overtAttention"
SOURCE = "dynamic_reconfigure"
PY_TYPES: dict[str, type] = {"double": float, "int": int, "bool": bool, "str": str}
DESCRIPTION = "attention_cfg.cfg.AttentionConfig"
FIELD_KEYS = {attr: key for key, (attr, _) in KEYS.items()}


def file_value(config: AttentionConfig, key: str) -> Any:
    """``key``'s value in ``config``, in the file's unit (degrees where the file speaks
    degrees), as the file would write it."""
    attr, parse = KEYS[key]
    value = getattr(config, attr)
    if isinstance(parse, Range) and parse.degrees:
        return float(f"{math.degrees(value):.12g}")  # 420.00000000000006 -> 420.0
    return value


def shown(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)


class LiveTuning:
    """The dynamic_reconfigure server of the node, and the queue to its tick thread.

    ``config`` is the running configuration the tree shares; ``types`` maps the tunable
    keys to their dynamic_reconfigure types (``double``, ``int``, ``bool``, ``str``):
    the generated description's when :meth:`start` runs. ``warn`` and ``info`` log
    (rospy's by default).
    """

    def __init__(
        self,
        config: AttentionConfig,
        types: Mapping[str, str] | None = None,
        warn: Callable[[str], None] | None = None,
        info: Callable[[str], None] | None = None,
    ) -> None:
        self.config = config
        self._warn = warn
        self._info = info
        self._lock = threading.Lock()
        # the newest accepted configuration: a value of its own, never changed in place
        self._validated = dataclasses.replace(config)
        self._pending: AttentionConfig | None = None
        self._called = False  # the server calls back once as it starts
        self.types: dict[str, type] = {}
        self._values: dict[str, Any] = {}  # as last reported to dynamic_reconfigure
        self._original: dict[str, Any] = {}
        self.server: Any = None
        if types is not None:
            self._set_keys(types)

    def _set_keys(self, types: Mapping[str, str]) -> None:
        self.types = {k: PY_TYPES[t] for k, t in types.items() if k in KEYS}
        self._values = {k: t(file_value(self.config, k)) for k, t in self.types.items()}

    def start(self) -> LiveTuning:
        """Seed the private parameters with the running values, then serve
        ``~set_parameters``; without the generated description, warn and serve nothing."""
        import rospy

        try:
            from attention_cfg.cfg import AttentionConfig as description
            from dynamic_reconfigure.server import Server
        except ImportError as err:
            rospy.logwarn(
                "%s: no live tuning (%s): run scripts/setup.sh to generate it", NODE_NAME, err
            )
            return self
        stale = sorted(k for k in description.type if k not in KEYS)
        if stale:
            rospy.logwarn("%s: not tunable (unknown keys): %s", NODE_NAME, ", ".join(stale))
        self._set_keys(description.type)
        for key, value in self._values.items():
            name = f"~{key}"
            if rospy.has_param(name):
                self._original[key] = rospy.get_param(name)
            rospy.set_param(name, value)
        self.server = Server(description, self.reconfigure)
        return self

    def reconfigure(self, request: Mapping[str, Any], level: int = 0) -> Any:
        """dynamic_reconfigure's callback (rospy's thread): validate the keys that changed
        against the newest accepted configuration; queue it and return the request, or
        log why and return the previous values.

        The server's first call carries the running values, clamped to the description's
        ranges: a difference there is no request but a description older than the parser
        (``scripts/setup.sh`` regenerates it), so the running values are kept."""
        with self._lock:
            first, self._called = not self._called, True
            changed = {
                k: request[k]
                for k in self._values
                if k in request and request[k] != self._values[k]
            }
            reply: Any = copy.deepcopy(request)  # a dynamic_reconfigure Config (a dict)
            if not changed:
                return reply
            if first:
                kept = ", ".join(f"{k} {shown(self._values[k])}" for k in changed)
                self._log(
                    f"the tuning description ({DESCRIPTION}) disagrees with the running "
                    f"configuration, run scripts/setup.sh to regenerate it; kept {kept}",
                    warn=True,
                )
                reply.update(self._values)
                return reply
            try:
                new = config_from_pairs(changed, SOURCE, base=self._validated)
            except ConfigError as err:
                kept = ", ".join(f"{k} {shown(self._values[k])}" for k in changed)
                self._log(f"refused: {err}; kept {kept}", warn=True)
                reply.update(self._values)
                return reply
            self._validated = self._pending = new
            for key, value in changed.items():
                self._values[key] = self.types[key](value)
                reply[key] = self._values[key]
            return reply

    def apply(self) -> list[str]:
        """On the tick thread: take the newest accepted configuration, if any; the
        changes as logged, e.g. ``peakHeadVelocity 200 -> 100``."""
        with self._lock:
            pending, self._pending = self._pending, None
        if pending is None:
            return []
        before = {key: file_value(self.config, key) for key in KEYS}
        changes = []
        for attr in self.config.update_from(pending):
            key = FIELD_KEYS[attr]
            after = file_value(self.config, key)
            changes.append(f"{key} {shown(before[key])} -> {shown(after)}")
        for change in changes:
            self._log(f"tuned: {change}")
        return changes

    def shutdown(self) -> None:
        """Put the private parameters back as the node found them."""
        if self.server is None:
            return
        import rospy

        try:
            for key in self._values:
                if key in self._original:
                    rospy.set_param(f"~{key}", self._original[key])
                elif rospy.has_param(f"~{key}"):
                    rospy.delete_param(f"~{key}")
        except Exception as err:  # shutting down: report, never raise
            rospy.logwarn("%s: could not restore the private parameters: %s", NODE_NAME, err)

    def _log(self, text: str, *, warn: bool = False) -> None:
        sink = self._warn if warn else self._info
        if sink is not None:
            sink(text)
            return
        import rospy

        (rospy.logwarn if warn else rospy.loginfo)("%s: %s", NODE_NAME, text)
