"""``/overtAttention/look_at`` without a master: the point's checks, the status mapping,
the ``worldFrame`` key, and the callback with a buffer of our own (no tf2 listener)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import pytest
import tf2_ros
from geometry_msgs.msg import PointStamped

from attention_bt.blackboard import AttentionStatus
from attention_bt.model.config import AttentionConfig, ConfigError, config_from_pairs
from attention_bt.model.modes import ModeInbox, ModeRequest
from ros_adapter.node.look_at import (
    LOOK_AT_STATE,
    LookAtInput,
    LookAtRefused,
    finite_point,
    frame_name,
    look_at_status,
)

INI = Path(__file__).resolve().parents[1] / "config" / "overtAttentionConfiguration.ini"


# --- the point -------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("given", "name"), [("odom", "odom"), ("/base_link", "base_link"), (" head ", "head")]
)
def test_a_frame_id_becomes_a_tf2_name(given: str, name: str) -> None:
    assert frame_name(given) == name


@pytest.mark.parametrize("given", ["", "  ", "/", "base link", None])
def test_a_missing_or_malformed_frame_is_refused(given: Any) -> None:
    with pytest.raises(LookAtRefused, match="frame"):
        frame_name(given)


def test_a_finite_point_is_kept_as_floats() -> None:
    assert finite_point(1, 2.5, -0.5, "odom") == (1.0, 2.5, -0.5)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_a_point_that_is_not_finite_is_refused(bad: float) -> None:
    with pytest.raises(LookAtRefused, match="not finite"):
        finite_point(1.0, bad, 1.0, "base_link")


# --- its status ------------------------------------------------------------------------


@pytest.mark.parametrize("value", [1, 2, 3])
def test_the_look_at_status_is_location_s_value_while_its_request_runs(value: int) -> None:
    mode = ModeRequest("location", 7, (1.0, 2.0, 1.2))
    status = look_at_status(7, mode, AttentionStatus("location", value))
    assert status == AttentionStatus(LOOK_AT_STATE, value)


def test_no_look_at_status_for_another_request_or_mode() -> None:
    location = AttentionStatus("location", 2)
    assert look_at_status(None, ModeRequest("location", 7, (1.0, 0.0, 1.0)), location) is None
    # a set_mode location request came after the look_at one
    assert look_at_status(7, ModeRequest("location", 8, (1.0, 0.0, 1.0)), location) is None
    # the tree has not yet taken the look_at request: the mode is still the old one
    assert look_at_status(7, ModeRequest("disabled", 6), AttentionStatus("disabled", 2)) is None
    # the status names another mode (never so for the look_at request, but say nothing)
    mode = ModeRequest("location", 7, (1.0, 0.0, 1.0))
    assert look_at_status(7, mode, AttentionStatus("disabled", 1)) is None
    assert look_at_status(7, mode, None) is None


# --- worldFrame ------------------------------------------------------------------------


def test_the_world_frame_defaults_to_odom_and_is_configurable() -> None:
    assert AttentionConfig().world_frame == "odom"
    assert config_from_pairs({"worldFrame": "map"}, "test").world_frame == "map"
    assert "worldFrame              odom" in INI.read_text(encoding="utf-8")


@pytest.mark.parametrize("bad", ["", "  ", "/odom", "my map"])
def test_a_bad_world_frame_stops_start_up_naming_the_key(bad: str) -> None:
    with pytest.raises(ConfigError, match="worldFrame.*TF frame name"):
        config_from_pairs({"worldFrame": bad}, "test")


# --- the callback, with a buffer of our own --------------------------------------------


class ShiftingBuffer:
    """tf2's ``transform`` for one known frame: ``base_link`` is ``odom`` moved by (1, 2, 0)."""

    def __init__(self) -> None:
        self.asked: list[tuple[str, str]] = []

    def transform(self, stamped: Any, target: str, timeout: Any = None) -> Any:
        self.asked.append((stamped.header.frame_id, target))
        if stamped.header.frame_id == target:
            return stamped
        if stamped.header.frame_id != "base_link":
            raise tf2_ros.LookupException(
                f'"{target}" passed to lookupTransform argument target_frame does not exist.'
            )
        out = PointStamped()
        out.header.frame_id = target
        p = stamped.point
        out.point.x, out.point.y, out.point.z = p.x + 1.0, p.y + 2.0, p.z
        return out


def point(frame: str, x: float, y: float, z: float) -> Any:
    msg = PointStamped()
    msg.header.frame_id = frame
    msg.point.x, msg.point.y, msg.point.z = x, y, z
    return msg


def test_a_point_in_another_frame_becomes_a_location_request_in_the_world_frame() -> None:
    inbox = ModeInbox()
    buffer = ShiftingBuffer()
    look = LookAtInput(inbox, "odom", buffer=buffer)
    look.handle(point("/base_link", 2.0, 0.5, 1.2))
    request = inbox.take()
    assert request is not None and request.state == "location"
    assert request.location == pytest.approx((3.0, 2.5, 1.2))
    assert buffer.asked == [("base_link", "odom")]
    assert look.last_request is not None and look.last_request.seq == request.seq
    status = AttentionStatus("location", 2)
    assert look_at_status(request.seq, request, status) == AttentionStatus("look_at", 2)


@pytest.mark.parametrize(
    ("msg", "why"),
    [
        (point("nowhere", 1.0, 0.0, 1.0), "no transform from 'nowhere' to 'odom'"),
        (point("", 1.0, 0.0, 1.0), "no frame"),
        (point("odom", math.nan, 0.0, 1.0), "not finite"),
    ],
)
def test_a_point_that_cannot_be_transformed_is_refused_and_changes_nothing(
    msg: Any, why: str
) -> None:
    inbox = ModeInbox()
    before = inbox.put("social")
    look = LookAtInput(inbox, "odom", buffer=ShiftingBuffer())
    look.handle(msg)
    assert look.last_refusal is not None and why in look.last_refusal
    assert look.last_request is None
    assert inbox.take() == before  # the pending request is still the one before
