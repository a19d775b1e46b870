"""Settings for the whole suite.

Hypothesis's default deadline (200 ms an example) is a wall-clock bound: a property
that holds takes longer on a loaded machine (the suite runs on two cores, at times
beside a benchmark), and the deadline then fails a correct test. Speed is measured by
the benchmarks, so no example here has a deadline."""

from __future__ import annotations

from hypothesis import settings

settings.register_profile("suite", deadline=None)
settings.load_profile("suite")
