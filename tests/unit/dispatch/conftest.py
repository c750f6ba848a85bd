"""Session fixtures: the Lack model and its recipe."""

from __future__ import annotations

import pytest
from dispatch_fixtures import LACK_RECIPE, model_of, steps


@pytest.fixture(scope="session")
def lack_model():
    return model_of()


@pytest.fixture(scope="session")
def lack_steps():
    return steps(LACK_RECIPE)
