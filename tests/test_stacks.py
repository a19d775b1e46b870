"""py-spy's stacks of the node, sorted into activities: lines as py-spy writes them
(``--format raw``: frames outermost first, ``function (file:line)``, then a count)."""

from __future__ import annotations

from ros_adapter.tools.stacks import activity_of, shares

TICK = (
    "<module> (attention-node:8);main (ros_adapter/node/main.py:400);"
    "run (ros_adapter/node/main.py:259);tick (trees/tree.py:37);"
    "tick (py_trees/composites.py:662);tick (py_trees/behaviour.py:298)"
)
CHOOSE = (
    TICK
    + ";update (attention_bt/behaviours/social.py:103)"
    + ";find_targets (attention_bt/model/social_targets.py:140)"
)
JOINTS = (
    "_bootstrap (threading.py:995);run (threading.py:975);"
    "receive_loop (rospy/impl/tcpros_base.py:800);_on_joints (ros_adapter/node/sensors.py:120);"
    "read (ros_adapter/node/joint_state_wire.py:60)"
)
RECEIVE = (
    "_bootstrap (threading.py:995);receive_loop (rospy/impl/tcpros_base.py:790);"
    "read_ros_handshake_header (rospy/impl/tcpros_base.py:700)"
)


def test_a_tick_is_put_with_the_mode_whose_behaviour_runs() -> None:
    assert activity_of(CHOOSE) == "tree: social"
    assert activity_of(TICK) == "tree: py_trees machinery"


def test_a_callback_is_put_with_its_input_and_rospy_s_own_work_with_rospy() -> None:
    assert activity_of(JOINTS) == "input: /joint_states"
    assert activity_of(RECEIVE) == "rospy: receiving, deserialising"
    assert activity_of("main (somewhere.py:1)") == "other"


def test_shares_add_up_the_counts_of_each_activity() -> None:
    collapsed = f"{CHOOSE} 7\n{TICK} 3\n{CHOOSE} 2\n{JOINTS} 5\n"
    assert shares(collapsed) == {
        "tree: social": 9,
        "tree: py_trees machinery": 3,
        "input: /joint_states": 5,
    }
