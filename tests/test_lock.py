"""The lock (``requirements.txt``, written by ``scripts/lock.sh``) against what it
locks: every range ``pyproject.toml`` declares admits the locked version, every locked
package's own requirements are locked too, each pin carries hashes, and the venv the
suite runs in holds exactly the locked versions (what ``pip freeze`` would show)."""

from __future__ import annotations

import re
import sys
import tomllib
from importlib import metadata
from pathlib import Path

import pytest
from packaging.markers import default_environment
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name
from packaging.version import Version

REPO = Path(__file__).resolve().parents[1]
PIN = re.compile(r"^([A-Za-z0-9][A-Za-z0-9._-]*)==([^\s\\;]+)")


def locked() -> dict[str, tuple[Version, int]]:
    """Each pinned package of requirements.txt: its version and how many hashes."""
    pins: dict[str, tuple[Version, int]] = {}
    name = ""
    for line in (REPO / "requirements.txt").read_text(encoding="utf-8").splitlines():
        pin = PIN.match(line)
        if pin:
            name = canonicalize_name(pin.group(1))
            assert name not in pins, f"{name} pinned twice"
            pins[name] = (Version(pin.group(2)), 0)
        elif line.strip().startswith("--hash=sha256:") and name:
            version, hashes = pins[name]
            pins[name] = (version, hashes + 1)
    return pins


def declared() -> list[Requirement]:
    """pyproject.toml's runtime and test requirements and its build backend."""
    with (REPO / "pyproject.toml").open("rb") as f:
        project = tomllib.load(f)
    lines = [
        *project["project"]["dependencies"],
        *project["project"]["optional-dependencies"]["test"],
        *project["build-system"]["requires"],
    ]
    return [Requirement(line) for line in lines]


def applies(req: Requirement, extra: str = "") -> bool:
    if req.marker is None:
        return True
    env = {**default_environment(), "extra": extra}
    return req.marker.evaluate(env)  # type: ignore[arg-type]


def test_every_declared_range_admits_the_locked_version() -> None:
    pins = locked()
    for req in declared():
        name = canonicalize_name(req.name)
        assert name in pins, f"{req} is declared in pyproject.toml but not locked"
        version = pins[name][0]
        assert req.specifier.contains(version, prereleases=True), (
            f"{name}=={version} is locked, outside pyproject.toml's {req}: "
            "run scripts/lock.sh --keep"
        )


def test_every_pin_is_exact_and_hashed() -> None:
    pins = locked()
    assert len(pins) >= len(declared())
    unhashed = [name for name, (_, hashes) in pins.items() if hashes == 0]
    assert not unhashed, f"pinned without a hash: {unhashed}"


def test_the_lock_is_closed_under_its_packages_own_requirements() -> None:
    """Every requirement of every locked package (as its installed metadata states it)
    is locked, within its range: pip --require-hashes would refuse the set otherwise,
    and this says which one."""
    pins = locked()
    for name in pins:
        try:
            dist = metadata.distribution(name)
        except metadata.PackageNotFoundError:
            pytest.fail(f"{name} is locked but not installed in {sys.prefix}")
        for line in dist.requires or []:
            req = Requirement(line)
            if not applies(req):
                continue
            dep = canonicalize_name(req.name)
            assert dep in pins, f"{name} requires {req}, which the lock does not pin"
            assert req.specifier.contains(pins[dep][0], prereleases=True), (name, str(req))


def test_the_venv_holds_exactly_the_locked_versions() -> None:
    if Path(sys.prefix).resolve() != (REPO / ".venv").resolve():
        pytest.skip(f"not the project's venv ({sys.prefix}): scripts/setup.sh makes that one")
    wrong = {}
    for name, (version, _) in locked().items():
        try:
            have = metadata.version(name)
        except metadata.PackageNotFoundError:
            have = "not installed"
        if have != str(version):
            wrong[name] = (str(version), have)
    assert not wrong, f"locked vs installed: {wrong}: run scripts/setup.sh"
