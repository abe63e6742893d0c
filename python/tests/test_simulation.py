"""rodgas.Simulation: numpy arrays, determinism, the hard-core invariant,
an exact elastic check, Ctrl-C and the GIL."""

from __future__ import annotations

import signal
import threading
import time

import numpy as np
import pytest

import rodgas
from conftest import assert_two_threads_overlap


def test_arrays_are_float64_copies_of_shape_n():
    sim = rodgas.Simulation(n=50, length=60, seed=4)
    sim.step(100)
    for name in ("positions", "wrapped_positions", "velocities"):
        a = getattr(sim, name)
        assert isinstance(a, np.ndarray) and a.dtype == np.float64 and a.shape == (50,), name
        assert a.flags.c_contiguous and a.flags.writeable
        a[:] = 1e9  # a copy: the system does not change
        assert not np.any(getattr(sim, name) == 1e9)
    w = sim.wrapped_positions
    assert np.all((0 <= w) & (w < 60))
    assert np.allclose(np.mod(sim.positions, 60), w)


def test_time_counters_and_hard_cores():
    sim = rodgas.Simulation(n=100, length=100, restitution=0.6, seed=3)
    assert sim.time == 0 and sim.counters["steps"] == 0 and sim.n == 100
    sim.step(250)
    assert sim.counters["steps"] == 250
    assert sim.time == pytest.approx(250 * sim.dt, rel=1e-12)
    assert sim.advance(10 * sim.dt) == 10 and sim.counters["steps"] == 260
    assert sim.counters["collisions"] > 0
    x = sim.positions
    gaps = np.diff(np.append(x, x[0] + 100)) - sim.params["sigma"]
    assert gaps.min() >= -1e-9  # rods never overlap (label order = spatial order)
    assert "restitution=0.6" in repr(sim)


def test_same_seed_same_trajectory_bit_for_bit():
    a = rodgas.Simulation(n=200, length=250, seed=9)
    b = rodgas.Simulation(n=200, length=250, seed=9)
    c = rodgas.Simulation(n=200, length=250, seed=10)
    a.step(300)
    b.step(100)
    b.step(200)
    c.step(300)
    assert np.array_equal(a.positions, b.positions) and np.array_equal(a.velocities, b.velocities)
    assert a.counters == b.counters
    assert not np.array_equal(a.velocities, c.velocities)


def test_elastic_rods_equilibrate_at_the_bath_temperature():
    """Elastic rods (r = 1) in a Kramers bath are an equilibrium hard-rod
    gas, so T_g = m <v^2> = T_b exactly (docs/physics.md §4; paper Eq. (Tg)
    at r = 1). Fixed seed; 32 block means give the standard error; the
    check is |z| < 5 and a relative error below 5%."""
    sim = rodgas.Simulation(n=40, length=40, restitution=1.0, bath_temperature=1.0, seed=11)
    sim.advance(200.0)  # warm-up: 40 / gamma
    samples = []
    for _ in range(32 * 500):
        sim.step(20)
        samples.append(np.mean(sim.velocities ** 2))  # m = 1
    blocks = np.asarray(samples).reshape(32, -1).mean(axis=1)
    mean, stderr = blocks.mean(), blocks.std(ddof=1) / np.sqrt(len(blocks))
    assert abs(mean - 1.0) < 5 * stderr, (mean, stderr)
    assert abs(mean - 1.0) < 0.05
    assert stderr < 0.02  # the check has teeth


def test_ctrl_c_interrupts_a_long_step_within_a_second(default_sigint):
    sim = rodgas.Simulation(n=1000, length=1000, seed=2)
    sent = {}

    def interrupt():
        time.sleep(0.5)
        sent["t"] = time.monotonic()
        signal.pthread_kill(threading.main_thread().ident, signal.SIGINT)

    t0 = time.monotonic()

    def guard(done, total):  # never hang the suite if the interrupt is lost
        if time.monotonic() - t0 > 30:
            raise RuntimeError("not interrupted after 30 s")

    th = threading.Thread(target=interrupt)
    th.start()
    with pytest.raises(KeyboardInterrupt):
        sim.advance(1e7, progress=guard)
    caught = time.monotonic()
    th.join()
    assert caught - sent["t"] < 1.0
    # The steps taken before the interrupt stay taken.
    assert 0 < sim.counters["steps"] < round(1e7 / sim.dt)


def test_an_exception_in_the_progress_callback_stops_the_steps():
    sim = rodgas.Simulation(n=1000, length=1000, seed=2)

    def boom(done, total):
        raise ZeroDivisionError("from the callback")

    with pytest.raises(ZeroDivisionError, match="from the callback"):
        sim.advance(1e6, progress=boom)
    assert sim.counters["steps"] < round(1e6 / sim.dt)


def test_two_threads_step_at_the_same_time():
    """The GIL is released while stepping (see assert_two_threads_overlap)."""
    sims = [rodgas.Simulation(n=1000, length=1000, seed=s) for s in (1, 2)]
    assert_two_threads_overlap(lambda i, progress: sims[i].advance(400.0, progress=progress))
