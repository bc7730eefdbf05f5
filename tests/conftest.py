"""Test configuration shared by every test module."""

import os

from hypothesis import settings

# Property-based tests draw the same examples on every run: CI results are reproducible.
settings.register_profile("lipsl", derandomize=True, deadline=None)
settings.load_profile("lipsl")

# Every `lipsl` process a test starts runs on its own, as with LIPSL_WORKER=off: no test
# depends on, or leaves behind, a warm worker (tests/test_worker.py starts its own, in a
# directory of its own, and stops it).
os.environ["LIPSL_WORKER"] = "off"
