"""The base class of every attention behaviour: blackboard keys declared once, as class
attributes, the ports handed over in ``setup()``, and a one-line way to return a status
with its reason.

Lifecycle (py_trees): ``__init__`` takes configuration only; ``setup(ports=...)`` gets
the outside handles once and raises, naming what is missing; ``initialise()`` sets
just-in-time state; ``update()`` decides and never blocks; ``terminate()`` cleans up.

Keys: a subclass names the schema keys (:mod:`attention_bt.blackboard`) it reads in
``READS``, those it writes in ``WRITES`` and those it alone may write in ``EXCLUSIVE``.
``__init__`` registers exactly those with the matching access right, so the class
declaration is the single statement of what a behaviour touches; a test checks the
schema's reader and writer columns against it.
"""

from __future__ import annotations

from typing import Any, ClassVar

import py_trees
from py_trees.common import Access, Status

from attention_bt.blackboard import DEFAULT_NAMESPACE, key
from attention_bt.model.geometry import Heading, Pose2D
from attention_bt.ports import Ports


class AttentionBehaviour(py_trees.behaviour.Behaviour):
    """A behaviour with declared blackboard keys under the attention namespace."""

    READS: ClassVar[tuple[str, ...]] = ()
    WRITES: ClassVar[tuple[str, ...]] = ()
    EXCLUSIVE: ClassVar[tuple[str, ...]] = ()

    def __init__(self, name: str, namespace: str = DEFAULT_NAMESPACE) -> None:
        super().__init__(name=name)
        self.namespace = namespace
        self.bb = self.attach_blackboard_client(name=name, namespace=namespace)
        for access, names in (
            (Access.READ, self.READS),
            (Access.WRITE, self.WRITES),
            (Access.EXCLUSIVE_WRITE, self.EXCLUSIVE),
        ):
            for short in names:
                self.bb.register_key(key=key(namespace, short), access=access)
        self._ports: Ports | None = None
        self._bound: Ports | None = None

    def get(self, name: str, default: Any = None) -> Any:
        """The value of a registered key, or ``default`` if nobody has written it yet."""
        full = key(self.namespace, name)
        try:
            return self.bb.get(full)
        except KeyError:
            return default

    def set(self, name: str, value: Any) -> None:
        self.bb.set(key(self.namespace, name), value, overwrite=True)

    def bind(self, ports: Ports) -> None:
        """Pre-bind the ports (tree factories do), so ``setup()`` needs no arguments."""
        self._bound = ports

    def setup(self, **kwargs: Any) -> None:
        ports = kwargs.get("ports", self._bound)
        if not isinstance(ports, Ports):
            raise KeyError(
                f"{self.name}: setup() needs ports=attention_bt.ports.Ports(...) "
                f"(head, base, sensors, clock), or ports bound by the tree factory; "
                f"got {type(ports).__name__}"
            )
        self._ports = ports

    @property
    def ports(self) -> Ports:
        if self._ports is None:
            raise RuntimeError(f"{self.name}: ticked before setup(ports=...)")
        return self._ports

    def now(self) -> float:
        return self.ports.clock.now()

    def heading(self) -> Heading:
        """The base's world heading now, from the ``pose`` key (which the subclass
        reads); None before the first pose."""
        pose = self.get("pose")
        return pose.theta if isinstance(pose, Pose2D) else None

    def says(self, status: Status, message: str) -> Status:
        """Return ``status``, having said why in ``feedback_message``."""
        self.feedback_message = message
        return status
