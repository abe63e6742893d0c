"""Bad input raises ValueError with the CLI's one-line message (the CLI
prints `error: MESSAGE` and exits with status 2)."""

from __future__ import annotations

import math

import pytest

import rodgas
from conftest import flags

# (keyword arguments, the message's start: a guard against both sides
# drifting to the same wrong text).
PHYSICS = [
    (dict(restitution=1.5), "restitution must lie in [0, 1], got 1.5"),
    (dict(length=-1), "length must be > 0"),
    (dict(n=0), "n must be >= 1"),
    (dict(n=-3), "n must be a whole number >= 0"),
    (dict(n=2.5), "n must be a whole number >= 0, got 2.5"),
    (dict(n="abc"), 'n must be a whole number >= 0, got "abc"'),
    (dict(sigma=1.0), "sigma must satisfy n*sigma < length"),
    (dict(mass=0), "mass must be > 0"),
    (dict(gamma=-0.1), "gamma must be >= 0"),
    (dict(bath_temperature=math.nan), "bath_temperature must be a finite number"),
    (dict(length=10, density=1), "density conflicts with length"),
    (dict(density=0), "density must be a finite number > 0"),
    (dict(bath="foo"), "bath must be one of kramers, andersen, kicks"),
    (dict(restitution="x"), 'restitution must be a number, got "x"'),
]
ENGINE = [
    (dict(dt=-1), "dt must be > 0"),
    (dict(seed=-1), "seed must be a whole number >= 0"),
    (dict(guard_tc=-1), "guard.tc must be >= 0"),
    (dict(max_events_per_step=0), "guard.max_events_per_step must be >= 1"),
]


def cli_message(cli, command, kwargs):
    code, out, err = cli(command, *flags(**kwargs))
    assert code == 2 and out == "", (code, out, err)
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    return lines[0][len("error: "):]


@pytest.mark.parametrize("kwargs,start", PHYSICS)
def test_theory_and_simulation_raise_the_cli_message(cli, kwargs, start):
    expected = cli_message(cli, "theory", kwargs)
    assert expected.startswith(start)
    for f in (rodgas.theory, rodgas.Simulation):
        with pytest.raises(ValueError) as e:
            f(**kwargs)
        assert str(e.value) == expected


@pytest.mark.parametrize("kwargs,start", ENGINE)
def test_simulation_raises_the_cli_run_message(cli, kwargs, start):
    expected = cli_message(cli, "run", kwargs)
    assert expected.startswith(start)
    with pytest.raises(ValueError) as e:
        rodgas.Simulation(**kwargs)
    assert str(e.value) == expected


def test_unknown_keyword_is_a_type_error_naming_it():
    with pytest.raises(TypeError, match="unexpected keyword argument `restitutoin`"):
        rodgas.Simulation(restitutoin=0.5)
    # A run control is no keyword of theory.
    with pytest.raises(TypeError, match="`time`"):
        rodgas.theory(time=10)


def test_bad_progress_argument():
    sim = rodgas.Simulation(n=10, length=10)
    with pytest.raises(TypeError, match="progress must be"):
        sim.step(1, progress=3)
    with pytest.raises(ValueError, match="time must be a finite number >= 0"):
        sim.advance(-1.0)
