"""Fixtures for tests that talk to a real ROS master (never a mocked rospy)."""

from __future__ import annotations

import os
from collections.abc import Iterator

import pytest

from .harness import RosMaster


@pytest.fixture(scope="session")
def ros_master() -> Iterator[RosMaster]:
    """The session's master; every process started on it is stopped when the session
    ends, or when SIGTERM, SIGINT or SIGHUP stops pytest."""
    with RosMaster.private() as master:
        master.start_master()
        yield master


@pytest.fixture(scope="session")
def ros_node(ros_master: RosMaster) -> Iterator[RosMaster]:
    """The test process's own rospy node (one per process), on the session's master."""
    for key in ("ROS_MASTER_URI", "ROS_IP", "ROS_HOME", "ROS_LOG_DIR"):
        os.environ[key] = ros_master.env[key]
    import rospy

    rospy.init_node("attention_tests", anonymous=True, disable_signals=True)
    yield ros_master
    rospy.signal_shutdown("tests done")
