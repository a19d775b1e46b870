"""The head's two joints read straight from a serialized ``sensor_msgs/JointState``.

One concept: ``/joint_states`` arrives at 50 Hz or more with every joint of the robot
(20 on Pepper), and the node needs two of them. genpy decodes the whole message (23 µs
here: every name a new string, every array a tuple); :class:`HeadJointReader` reads
the header's length fields, finds ``HeadYaw`` and ``HeadPitch`` once per list of names
(a publisher sends the same list every time: its bytes are compared, not decoded), and
unpacks the two positions (1.3 µs). Anything unexpected (a short buffer, another list
of names, a position array of another length) returns None, and the caller decodes the
message the usual way, with its error messages.

The wire format (ROS1 serialization, little-endian): ``Header`` (uint32 seq, uint32
secs, uint32 nsecs, string frame_id), then ``string[] name``, ``float64[] position``,
``float64[] velocity``, ``float64[] effort``; a string is a uint32 length and its
bytes, an array a uint32 count and its elements.
"""

from __future__ import annotations

import math
import struct
from dataclasses import dataclass

from attention_bt.model.geometry import HeadAngles

_U32 = struct.Struct("<I")
_F64 = struct.Struct("<d")
_NAMES_AT = 12  # after seq, secs, nsecs: the frame_id's length, then the names


@dataclass(frozen=True)
class _Layout:
    names: bytes  # the name list's bytes, as sent
    count: int
    yaw: int  # HeadYaw's index
    pitch: int  # HeadPitch's index


class HeadJointReader:
    """Reads HeadYaw and HeadPitch from serialized JointState messages."""

    def __init__(self) -> None:
        self._layout: _Layout | None = None

    def head(self, buff: bytes) -> HeadAngles | None:
        """The head's joint positions, or None when the message is not the simple case
        (then decode it with genpy, which says what is wrong)."""
        try:
            (frame_len,) = _U32.unpack_from(buff, _NAMES_AT)
            start = _NAMES_AT + 4 + frame_len
            layout = self._layout
            if layout is None or not buff.startswith(layout.names, start):
                layout = self._layout = _names_layout(buff, start)
                if layout is None:
                    return None
            end = start + len(layout.names)
            (count,) = _U32.unpack_from(buff, end)
            if count != layout.count:
                return None
            (yaw,) = _F64.unpack_from(buff, end + 4 + 8 * layout.yaw)
            (pitch,) = _F64.unpack_from(buff, end + 4 + 8 * layout.pitch)
        except struct.error:
            return None
        if not (math.isfinite(yaw) and math.isfinite(pitch)):
            return None
        return HeadAngles(yaw=yaw, pitch=pitch)


def _names_layout(buff: bytes, start: int) -> _Layout | None:
    """Decode the name list at ``start``: where it ends and where the head's joints are."""
    (count,) = _U32.unpack_from(buff, start)
    at = start + 4
    names: list[bytes] = []
    for _ in range(count):
        (length,) = _U32.unpack_from(buff, at)
        names.append(bytes(buff[at + 4 : at + 4 + length]))
        at += 4 + length
    if at > len(buff) or b"HeadYaw" not in names or b"HeadPitch" not in names:
        return None
    return _Layout(bytes(buff[start:at]), count, names.index(b"HeadYaw"), names.index(b"HeadPitch"))
