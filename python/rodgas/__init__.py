"""rodgas: event-driven simulation of inelastic hard rods on a ring, heated
by a stochastic bath (Cecconi, Diotallevi, Marini Bettolo Marconi & Puglisi,
"Fluid-like behavior of a one-dimensional granular gas").

The functions call the Rust library directly (no command line in between):

- ``run(**kwargs)``: one state point, warm-up and production, -> ``Result``;
- ``sweep(restitution=[...], ...)``: one parameter over a list, points in parallel;
- ``load(dir)``: a run folder written by ``rodgas run --out`` or ``Result.save``;
- ``theory(**state_point)``: the closed forms, each with its source;
- ``Simulation(**kwargs)``: step a system yourself for custom observables.

Keyword arguments are the command-line flags in snake_case with the same
defaults and the same validation (``ValueError`` with the CLI's message);
``parameters()`` lists them with their units. Long calls release the GIL
and raise ``KeyboardInterrupt`` promptly on Ctrl-C.
"""

from __future__ import annotations

import inspect
from typing import Any, Dict, List

from . import _progress, _rodgas
from ._rodgas import __version__

__all__ = ["Simulation", "theory", "parameters", "__version__"]

_PARAMETERS: List[Dict[str, Any]] = _rodgas.parameters()
_SCOPES = {"physics": 0, "engine": 1, "run": 2}


def parameters() -> List[Dict[str, Any]]:
    """Every keyword argument: dicts with ``name``, ``kind`` (int, float,
    str, bool, observers), ``scope`` (physics: every function; engine: also
    ``Simulation``; run: ``run`` and ``sweep``), ``unit``, ``help`` and
    ``default`` (None: chosen automatically)."""
    return [dict(p) for p in _PARAMETERS]


def _keys(scope: str) -> List[Dict[str, Any]]:
    return [p for p in _PARAMETERS if _SCOPES[p["scope"]] <= _SCOPES[scope]]


def _describe(scope: str) -> str:
    """The "Parameters" section of a docstring, from the parameter table."""
    lines = ["Parameters", "----------"]
    for p in _keys(scope):
        unit = f" [{p['unit']}]" if p["unit"] else ""
        default = "automatic" if p["default"] is None else repr(p["default"])
        lines.append(f"{p['name']} : {p['kind']}, default {default}")
        lines.append(f"    {p['help']}{unit}.")
    return "\n".join(lines)


def _signature(scope: str, *extra: inspect.Parameter, positional: tuple = ()) -> inspect.Signature:
    params = list(positional)
    params += [
        inspect.Parameter(p["name"], inspect.Parameter.KEYWORD_ONLY, default=p["default"])
        for p in _keys(scope)
    ]
    params += list(extra)
    return inspect.Signature(params)


def _document(f: Any, scope: str, *extra: inspect.Parameter, positional: tuple = ()) -> Any:
    """Give ``f`` the table's signature and append the parameters to its docstring."""
    f.__signature__ = _signature(scope, *extra, positional=positional)
    f.__doc__ = (inspect.cleandoc(f.__doc__ or "") + "\n\n" + _describe(scope)).strip()
    return f


_PROGRESS = inspect.Parameter("progress", inspect.Parameter.KEYWORD_ONLY, default=False)


class Simulation(_rodgas.Simulation):
    """One system of rods on a ring, advanced bath step by bath step.

    It starts as ``run`` does (an equilibrium hard-rod configuration with
    Maxwellian velocities drawn from ``seed``): stepping it through the
    warm-up and the production of ``run`` with the same arguments visits the
    same states. Read ``positions`` (unwrapped, label order), ``velocities``,
    ``time`` and ``counters`` between steps to measure what you like::

        sim = rodgas.Simulation(n=1000, length=1000, restitution=0.6, seed=1)
        sim.advance(500.0)                       # warm-up [time]
        v2 = []
        for _ in range(1000):
            sim.step(10)
            v2.append(np.mean(sim.velocities ** 2))
        print(np.mean(v2))                       # T_g (m = 1)

    ``step(k, progress=False)`` takes k bath steps, ``advance(time,
    progress=False)`` round(time/dt) of them; both release the GIL and raise
    ``KeyboardInterrupt`` on Ctrl-C (the steps taken so far stay taken).
    """

    def step(self, k: int = 1, progress: Any = False) -> None:
        cb, close = _progress.make(progress, "rodgas: step")
        try:
            super().step(k, cb)
        finally:
            close()

    def advance(self, time: float, progress: Any = False) -> int:
        cb, close = _progress.make(progress, "rodgas: advance")
        try:
            return super().advance(time, cb)
        finally:
            close()


Simulation.__doc__ = (inspect.cleandoc(Simulation.__doc__ or "") + "\n\n" + _describe("engine"))
Simulation.__signature__ = _signature("engine")  # type: ignore[attr-defined]


def theory(**state_point: Any) -> Dict[str, Dict[str, Any]]:
    """The closed forms at a state point, as ``rodgas theory --json``:
    ``{name: {"value", "unit", "source", "exact"}}`` with the names of
    ``Result.observables`` (temperature, pressure, compressibility, ...).
    ``exact`` is True where the value is exact for the simulated system
    (finite N, this bath), so a simulation must agree within its errors."""
    return _rodgas.theory(**state_point)


_document(theory, "physics")
