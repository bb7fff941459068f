"""Shared fixtures: the paper's bridge and train."""

import pytest

from trainbridge import Bridge, Train


@pytest.fixture(scope="session")
def bridge() -> Bridge:
    return Bridge.from_file()


@pytest.fixture(scope="session")
def train() -> Train:
    return Train.from_file()
