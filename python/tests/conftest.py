"""Shared fixtures: the seed paper's model and small models written here."""

import numpy as np
import pytest

import bodyvib


@pytest.fixture(scope="session")
def seated7():
    return bodyvib.Model.load("seated7")


@pytest.fixture(scope="session")
def system(seated7):
    return seated7.assemble()


def sdof_text(mass=55.0, frequency_hz=5.0, zeta=0.3):
    """One mass on a spring and damper to a moving seat (closed forms)."""
    w = 2 * np.pi * frequency_hz
    k, c = mass * w * w, 2 * zeta * w * mass
    damping = f", damping = {c}" if zeta > 0 else ""
    return (
        'format = "bodyvib-model/1"\n'
        'coordinates = [{ name = "z", unit = "m" }]\n'
        'inputs = [{ name = "seat", symbol = "u", unit = "m" }]\n'
        f'inertias = [{{ value = {mass}, motion = "z" }}]\n'
        f'elements = [{{ name = "cushion", stiffness = {k}{damping}, stretch = "z - u" }}]\n'
        'outputs = [{ name = "mass", motion = "z" }]\n'
    )


@pytest.fixture()
def sdof():
    return bodyvib.Model.from_toml(sdof_text(), "sdof.toml").assemble()
