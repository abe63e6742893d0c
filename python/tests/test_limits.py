"""What a run costs is checked before it starts, from Python as from the CLI:
the bath-step limit (max_steps), memory, and the coarse-dt warning."""
import pytest

import rodgas


def test_absurd_step_count_is_refused():
    # T_b = 1e14: automatic dt 3.92e-9, 1.4e12 bath steps for 500 + 5000 time units
    with pytest.raises(ValueError, match=r"^max_steps is 1e10, but this run needs 1\.4e12 bath steps"):
        rodgas.run(n=1, length=10, bath_temperature=1e14)


def test_max_steps_is_a_keyword():
    # 20 rods on L = 20: 1563 + 15624 = 17187 bath steps
    kw = dict(n=20, length=20, time=50, warmup=5, blocks=8, observers="none")
    with pytest.raises(ValueError, match=r"needs 17187 bath steps"):
        rodgas.run(max_steps=17186, **kw)
    res = rodgas.run(max_steps=17187, **kw)
    assert res.controls["max_steps"] == 17187
    assert res.run["warmup_steps"] + res.run["production_steps"] == 17187


def test_too_many_rods_for_memory():
    with pytest.raises(ValueError, match=r"^n = 2000000000 needs about"):
        rodgas.Simulation(n=2_000_000_000, length=1e10)
    with pytest.raises(ValueError, match=r"^n = 2000000000 needs about"):
        rodgas.run(n=2_000_000_000, length=1e10)


def test_coarse_dt_warning_is_in_the_result():
    res = rodgas.run(dt=2.0, time=100, warmup=30, observers="none")
    # dt = 2 at gamma = 0.2 is also gamma dt = 0.4 (the second warning).
    assert len(res.run["warnings"]) == 2
    assert res.run["warnings"][0].startswith("dt = 2 is 1.64 times the mean collision time")
    assert res.run["warnings"][1].startswith("gamma dt = 0.4 is not small")
    assert "warnings" not in rodgas.run(n=20, length=20, time=20, warmup=30, observers="none").run
    short = rodgas.run(n=20, length=20, time=20, warmup=1, observers="none").run["warnings"]
    assert len(short) == 1 and short[0].startswith("the warm-up of 1 is 0.2 bath relaxation times")
