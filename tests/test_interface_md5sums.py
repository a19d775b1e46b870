"""The generated ROS types are byte-for-byte the ones the robot's other nodes speak."""

import pytest

# From ../shared/reference/interfaces.md and ros-setup.md (upstream control_msgs, ROS1).
EXPECTED = {
    ("cssr_system.msg", "Status"): "14f48fc5467cd57e2fed677327127beb",
    ("cssr_system.msg", "face_detection_msg_file"): "a597e3b06c47c64945965f179fe34189",
    ("cssr_system.srv", "setMode"): "6b429c994e2d4c561fbf8e50b20b7da9",
    ("control_msgs.msg", "FollowJointTrajectoryAction"): "bc4f9b743838566551c0390c65f1a248",
    ("control_msgs.msg", "FollowJointTrajectoryGoal"): "69636787b6ecbde4d61d711979bc7ecb",
    ("control_msgs.msg", "JointTolerance"): "f544fe9c16cf04547e135dd6063ff5be",
}


@pytest.mark.parametrize(("module", "name"), sorted(EXPECTED))
def test_md5sum_matches_the_original(module: str, name: str) -> None:
    cls = getattr(__import__(module, fromlist=[name]), name)
    assert cls._md5sum == EXPECTED[(module, name)]


def test_status_fields_are_in_the_original_order() -> None:
    from cssr_system.msg import Status

    assert Status.__slots__ == ["state", "value"]
    assert Status._slot_types == ["string", "int64"]


def test_set_mode_reply_is_uint8_so_the_harness_can_parse_it() -> None:
    from cssr_system.srv import setModeRequest, setModeResponse

    assert setModeRequest._slot_types == ["string", "float64", "float64", "float64"]
    assert setModeResponse._slot_types == ["uint8"]


def test_action_expands_into_its_seven_messages() -> None:
    import control_msgs.msg as cm

    for suffix in (
        "Action",
        "ActionGoal",
        "ActionResult",
        "ActionFeedback",
        "Goal",
        "Result",
        "Feedback",
    ):
        assert hasattr(cm, f"FollowJointTrajectory{suffix}")
