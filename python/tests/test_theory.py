"""rodgas.theory against `rodgas theory --json` (same names, values, units,
sources and exactness flags)."""

from __future__ import annotations

import json

import pytest

import rodgas
from conftest import flags

POINTS = [
    dict(n=1000, length=1000, restitution=0.6),
    dict(n=40, length=40, restitution=1.0),
    dict(n=100, density=0.5, restitution=0.8, gamma=0.5, bath="kicks"),
]


@pytest.mark.parametrize("point", POINTS)
def test_theory_is_the_cli_theory(cli, point):
    code, out, err = cli("theory", "--json", *flags(**point))
    assert code == 0, err
    expected = json.loads(out)
    got = rodgas.theory(**point)
    assert list(got) == list(expected)
    for name, e in expected.items():
        assert got[name] == e, name


def test_theory_quotes_the_paper_temperature():
    t = rodgas.theory(n=1000, length=1000, restitution=0.6)["temperature"]
    # Paper Eq. (Tg) at rho = 1, sigma = gamma = 0.2, r = 0.6: T_g / T_b well below 1.
    assert 0.3 < t["value"] < 0.6 and t["exact"] is False and "Tg" in t["source"]
