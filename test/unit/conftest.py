import os
import sys

import pytest

# Run from a checkout without installing: the package lives in src/.
sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "src"))

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


@pytest.fixture(scope="session")
def lib():
    """The shipped Broun Hall library, images described once for the whole run."""
    from kidnap_recovery.library import Library

    return Library.load(os.path.join(REPO, "config", "broun_hall", "library.yaml"))


@pytest.fixture(scope="session")
def library(lib):
    """The shipped Broun Hall library (a module may override it with another building's)."""
    return lib


@pytest.fixture(scope="session")
def world():
    """The shipped Broun Hall world (a module may override it with another building's)."""
    from kidnap_recovery.sim.world import World

    return World.load(os.path.join(REPO, "config", "broun_hall", "world.yaml"))


@pytest.fixture(scope="session")
def rec(lib):
    from kidnap_recovery.recognition import Recognizer

    return Recognizer(lib)
