"""Shared helpers of the pytest suite (run by ctest, label python; see CMakeLists.txt for the environment)."""
import os

import pytest


def env_path(name):
    """The path ctest put in the environment variable `name`; the test is skipped when it is empty."""
    value = os.environ.get(name, "")
    if not value:
        pytest.skip(f"{name} is not set (run through ctest)")
    return value
