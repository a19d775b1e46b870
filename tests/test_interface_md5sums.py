"""The generated ROS types are byte-for-byte the ones the robot's other nodes speak."""

from pathlib import Path

import pytest

# From ../shared/reference/interfaces.md and ros-setup.md (upstream control_msgs, ROS1).
EXPECTED = {
    ("cssr_system.msg", "Status"): "14f48fc5467cd57e2fed677327127beb",
    ("cssr_system.msg", "face_detection_msg_file"): "a597e3b06c47c64945965f179fe34189",
    ("cssr_system.srv", "setMode"): "6b429c994e2d4c561fbf8e50b20b7da9",
    ("control_msgs.msg", "FollowJointTrajectoryAction"): "bc4f9b743838566551c0390c65f1a248",
    ("control_msgs.msg", "FollowJointTrajectoryGoal"): "69636787b6ecbde4d61d711979bc7ecb",
    ("control_msgs.msg", "JointTolerance"): "f544fe9c16cf04547e135dd6063ff5be",
    # py_trees_msgs 0.3.x (release/0.3.x), what py_trees_ros 0.5.x and rqt_py_trees speak.
    ("py_trees_msgs.msg", "Behaviour"): "9424ebed2de13e891d81fc5875b727fc",
    ("py_trees_msgs.msg", "BehaviourTree"): "3e45966d310b941f92c522db8baac203",
    ("uuid_msgs.msg", "UniqueID"): "fec2a93b6f5367ee8112c9c0b41ff310",
    # Ours (msg/attention_msgs): no original to match; pinned so a change is deliberate.
    ("attention_msgs.msg", "AttentionEvent"): "fb9a8f87712481add5d6ed62725b569a",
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


def package(root: Path, name: str, *depends: str) -> None:
    (root / name / "msg").mkdir(parents=True)
    tags = "".join(f"<depend>{d}</depend>" for d in depends)
    (root / name / "package.xml").write_text(
        f'<package format="2"><name>{name}</name>{tags}</package>'
    )


def test_a_package_is_generated_after_the_packages_it_depends_on(tmp_path: Path) -> None:
    from ros_adapter.codegen.msggen import generation_order

    order = generation_order()
    assert order.index("uuid_msgs") < order.index("py_trees_msgs")
    package(tmp_path, "a_msgs", "std_msgs", "c_msgs")
    package(tmp_path, "b_msgs")
    package(tmp_path, "c_msgs", "b_msgs")
    assert generation_order(tmp_path) == ["b_msgs", "c_msgs", "a_msgs"]
    package(tmp_path, "d_msgs", "e_msgs")
    package(tmp_path, "e_msgs", "d_msgs")
    with pytest.raises(ValueError, match="d_msgs"):
        generation_order(tmp_path)


def test_an_installed_uuid_msgs_is_never_shadowed_and_py_trees_msgs_builds_on_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from ros_adapter.codegen.msggen import generate_all

    installed = tmp_path / "installed"
    (installed / "uuid_msgs" / "msg").mkdir(parents=True)
    (installed / "uuid_msgs" / "__init__.py").write_text("")
    (installed / "uuid_msgs" / "msg" / "__init__.py").write_text("")
    monkeypatch.setenv("PYTHONPATH", str(installed))
    out = tmp_path / "out"
    results = {r.package: r for r in generate_all(out)}
    assert not results["uuid_msgs"].generated
    assert not (out / "python" / "uuid_msgs").exists()
    assert not (out / "share" / "uuid_msgs").exists()
    assert results["py_trees_msgs"].generated
    text = (out / "python" / "py_trees_msgs" / "msg" / "_Behaviour.py").read_text()
    assert '_md5sum = "9424ebed2de13e891d81fc5875b727fc"' in text
