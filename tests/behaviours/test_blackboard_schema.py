"""The blackboard schema says who writes and reads every key, and the behaviours'
own declarations agree with it; checks and guard conditions write nothing."""

from __future__ import annotations

import importlib
import pkgutil
from collections import defaultdict
from collections.abc import Iterator

import py_trees
import pytest

import attention_bt.behaviours as behaviours
from attention_bt.behaviours.base import AttentionBehaviour
from attention_bt.behaviours.dispatch import RunningModeIs
from attention_bt.blackboard import KEY_NAMES, KEYS, MODE_STATE_KEYS, key
from attention_bt.model.modes import MODES, ModeRequest

for _module in pkgutil.iter_modules(behaviours.__path__):
    importlib.import_module(f"{behaviours.__name__}.{_module.name}")


def every_behaviour_class() -> Iterator[type[AttentionBehaviour]]:
    pending = list(AttentionBehaviour.__subclasses__())
    while pending:
        cls = pending.pop()
        pending.extend(cls.__subclasses__())
        if cls.__module__.startswith(("attention_bt.", "trees.")):
            yield cls


CLASSES = sorted(every_behaviour_class(), key=lambda c: c.__name__)


def declared(column: str) -> dict[str, set[str]]:
    table: dict[str, set[str]] = defaultdict(set)
    for cls in CLASSES:
        names = cls.READS if column == "readers" else cls.WRITES + cls.EXCLUSIVE
        for name in names:
            table[name].add(cls.__name__)
    return table


def test_every_declared_key_is_in_the_schema() -> None:
    for cls in CLASSES:
        for name in cls.READS + cls.WRITES + cls.EXCLUSIVE:
            assert name in KEY_NAMES, f"{cls.__name__} declares '{name}', not in the schema"


@pytest.mark.parametrize("column", ["writers", "readers"])
def test_the_schema_names_exactly_the_classes_that_declare_each_key(column: str) -> None:
    table = declared(column)
    for entry in KEYS:
        listed = set(getattr(entry, column))
        assert listed == table.get(entry.name, set()), f"{column} of '{entry.name}'"


def test_an_exclusive_key_has_one_writer_in_the_tree() -> None:
    from attention_bt.model.config import AttentionConfig
    from attention_bt.sim.fakes import FakeRobot
    from trees import create_attention_tree

    root = create_attention_tree(AttentionConfig(), FakeRobot().ports)
    leaves = [n for n in root.iterate() if isinstance(n, AttentionBehaviour)]
    exclusive = {name for leaf in leaves for name in leaf.EXCLUSIVE}
    assert {"mode", "running", "faces"} <= exclusive
    for name in exclusive:
        writers = [n.name for n in leaves if name in n.WRITES + n.EXCLUSIVE]
        assert len(writers) == 1, f"'{name}' is written by {writers}"


def test_checks_declare_no_writes() -> None:
    checks = [cls for cls in CLASSES if cls.__name__.startswith("Check")]
    assert len(checks) >= 5
    for cls in checks:
        assert cls.WRITES == () and cls.EXCLUSIVE == (), f"{cls.__name__} writes"


def test_a_behaviour_registers_its_declared_keys_with_their_access() -> None:
    from attention_bt.behaviours.dispatch import SwitchMode

    switch = SwitchMode(namespace="/ns")
    client = switch.bb
    assert key("/ns", "mode") in client.read
    assert key("/ns", "running") in client.exclusive
    assert key("/ns", "status") in client.write
    assert key("/ns", "faces") not in client.read | client.write | client.exclusive


def test_the_guard_condition_answers_the_same_however_often_it_is_asked() -> None:
    board = py_trees.blackboard.Client(name="test")
    running = key("/attention", "running")
    board.register_key(key=running, access=py_trees.common.Access.WRITE)
    board.set(running, ModeRequest("seeking", 4))
    condition = RunningModeIs("seeking", running)
    storage = py_trees.blackboard.Blackboard.storage
    before = dict(storage)
    assert [condition(board) for _ in range(3)] == [True, True, True]
    assert not RunningModeIs("social", running)(board)
    assert dict(storage) == before


def test_every_mode_but_disabled_keeps_its_state_under_a_schema_key() -> None:
    assert set(MODE_STATE_KEYS) == set(MODES) - {"disabled"}
    assert set(MODE_STATE_KEYS.values()) <= set(KEY_NAMES)


def test_the_model_s_seek_outcome_is_the_status_value_seeking_reports() -> None:
    from attention_bt.blackboard import SUCCESS
    from attention_bt.model.seek_state import FOUND

    assert FOUND == SUCCESS == 2  # seeking/2: mutual gaze found (interfaces.md)
