"""``/overtAttention/set_mode`` and ``/overtAttention/mode``: the node's own interfaces.

:class:`ModeService` answers ``cssr_system/setMode`` at once: 1 and the request goes
into a :class:`~attention_bt.model.modes.ModeInbox` (the tick takes it), or 0 and the reason
is logged. Validation is :func:`attention_bt.model.modes.validate`; nothing else is decided
in the service callback. :class:`StatusPublisher` publishes ``cssr_system/Status``.

Both names are absolute, as the original's: a node started in a namespace still
serves what behaviorController calls.
"""

from __future__ import annotations

from typing import Any

import rospy
from cssr_system.msg import Status as StatusMsg
from cssr_system.srv import setMode, setModeResponse

from attention_bt.blackboard import AttentionStatus
from attention_bt.model.modes import ModeInbox, ModeRejected, ModeRequest

SET_MODE_SERVICE = "/overtAttention/set_mode"
STATUS_TOPIC = "/overtAttention/mode"


class ModeService:
    """Serves ``cssr_system/setMode`` and feeds ``inbox``.

    ``__init__`` takes configuration only; :meth:`start` advertises (after
    ``rospy.init_node``); :meth:`shutdown` withdraws the service.
    """

    def __init__(self, inbox: ModeInbox, name: str = SET_MODE_SERVICE) -> None:
        self.inbox = inbox
        self.name = name
        self._service: Any = None
        self.last_request: ModeRequest | None = None
        self.last_refusal: str | None = None

    def start(self) -> ModeService:
        if self._service is None:
            self._service = rospy.Service(self.name, setMode, self.handle)
        return self

    def shutdown(self) -> None:
        service, self._service = self._service, None
        if service is not None:
            service.shutdown("attention node stopping")

    def handle(self, req: Any) -> Any:
        """The service callback: 1 (queued) or 0 (refused, reason logged)."""
        try:
            request = self.inbox.put(req.state, req.location_x, req.location_y, req.location_z)
        except ModeRejected as err:
            self.last_refusal = str(err)
            rospy.logwarn("set_mode refused: %s", err)
            return setModeResponse(mode_set_success=0)
        self.last_request = request
        where = ""
        if request.location is not None:
            x, y, z = request.location
            where = f" at ({x:.2f}, {y:.2f}, {z:.2f}) m"
        rospy.loginfo("set_mode %s%s accepted (request %d)", request.state, where, request.seq)
        return setModeResponse(mode_set_success=1)


class StatusPublisher:
    """Publishes :class:`~attention_bt.blackboard.AttentionStatus` as ``cssr_system/Status``."""

    def __init__(self, name: str = STATUS_TOPIC, queue_size: int = 10) -> None:
        self.name = name
        self.queue_size = queue_size
        self._pub: Any = None

    def start(self) -> StatusPublisher:
        if self._pub is None:
            self._pub = rospy.Publisher(self.name, StatusMsg, queue_size=self.queue_size)
        return self

    @property
    def subscriber_count(self) -> int:
        return 0 if self._pub is None else int(self._pub.get_num_connections())

    def publish(self, status: AttentionStatus) -> None:
        if self._pub is None:
            raise RuntimeError("StatusPublisher.publish before start()")
        self._pub.publish(StatusMsg(state=status.state, value=int(status.value)))

    def shutdown(self) -> None:
        pub, self._pub = self._pub, None
        if pub is not None:
            pub.unregister()
