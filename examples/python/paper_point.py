"""The paper's state point from Python: P(v) and S(k) against the theory,
and an observable of your own written with rodgas.Simulation.

    python examples/python/paper_point.py            # the paper's run (~1 min on one core)
    python examples/python/paper_point.py --quick    # a short run (seconds)

Writes OUT/paper_point.png (default OUT = out/python-example) and prints the
scalars with their errors beside the closed forms. Needs matplotlib.

State point (Cecconi et al., Figs. 4 and 9): N = L = 1000 rods of length
sigma = 0.2, restitution r = 0.6, Kramers bath gamma = 0.2, T_b = 1, m = 1.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import rodgas

POINT = dict(n=1000, length=1000, restitution=0.6)


def velocity_autocorrelation(sim: rodgas.Simulation, lags: int, every: int, origins: int):
    """A custom observable: C(t) = <v_i(t0 + t) v_i(t0)> / <v_i(t0)^2>, the
    velocity autocorrelation of one rod averaged over rods and time origins,
    from snapshots every `every` bath steps. Returns (t, C, stderr over origins)."""
    history = []
    rows = []
    for _ in range(origins + lags):
        sim.step(every)
        history.append(sim.velocities)
        if len(history) > lags:
            v0 = history[-lags - 1]
            rows.append([np.mean(v0 * v) / np.mean(v0 * v0) for v in history[-lags - 1 :]])
    c = np.asarray(rows)
    # Origins `lags` snapshots apart are nearly independent: their spread gives the error.
    independent = c[:: max(1, lags)]
    t = np.arange(lags + 1) * every * sim.dt
    return t, c.mean(axis=0), independent.std(axis=0, ddof=1) / np.sqrt(len(independent))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="short runs (a smoke test, not the paper's statistics)")
    ap.add_argument("--out", type=Path, default=Path("out/python-example"))
    args = ap.parse_args()
    time, warmup = (200.0, 50.0) if args.quick else (5000.0, 500.0)

    res = rodgas.run(**POINT, time=time, warmup=warmup, seed=1, observers="velocity_pdf,structure_factor", progress=True)
    theory = rodgas.theory(**POINT)
    print(res)
    print()
    for name in ("temperature", "pressure", "kurtosis"):
        o, t = res.observables[name], theory.get(name)
        ref = f"theory {t['value']:.4g} ({t['source']})" if t else ""
        print(f"{name:12s} {o.mean:.4f} ± {o.stderr:.4f} {o.unit:18s} {ref}")

    fig, (ax_v, ax_k, ax_c) = plt.subplots(1, 3, figsize=(15, 4.4))

    # P(v): the measured histogram, the Gaussian of the same variance (a column
    # of the table) and the Gaussian at the paper's Eq. (Tg) temperature.
    pv = res.tables["velocity_pdf"]
    tg = theory["temperature"]["value"]
    ax_v.errorbar(pv["v"], pv["pdf"], yerr=pv["stderr"], fmt=".", ms=3, label="simulation, r = 0.6")
    ax_v.plot(pv["v"], pv["gaussian"], "k-", lw=1, label="Gaussian, measured T_g")
    ax_v.plot(pv["v"], np.exp(-pv["v"] ** 2 / (2 * tg)) / np.sqrt(2 * np.pi * tg), "r--", lw=1,
              label=f"Gaussian, Eq. (Tg): T_g = {tg:.3f}")
    ax_v.set_yscale("log")
    ax_v.set_ylim(1e-5, 2)
    ax_v.set_xlabel(f"v [{res.units['velocity_pdf']['v']}]")
    ax_v.set_ylabel(f"P(v) [{res.units['velocity_pdf']['pdf']}]")
    k = res.observables["kurtosis"]
    ax_v.set_title(f"velocity pdf (kurtosis {k.mean:.3f} ± {k.stderr:.3f})")
    ax_v.legend(fontsize=8)

    # S(k) against Percus' elastic form, paper Eq. (sk_elastic).
    sk = res.tables["structure_factor"]
    ax_k.fill_between(sk["k"], sk["s"] - sk["stderr"], sk["s"] + sk["stderr"], color="C0", alpha=0.3, lw=0)
    ax_k.plot(sk["k"], sk["s"], "C0-", lw=0.6, label="simulation, r = 0.6 (± stderr)")
    kk = np.geomspace(sk["k"].min(), sk["k"].max(), 600)
    ax_k.plot(kk, rodgas.curve("structure_factor", kk, **POINT), "k-", lw=1.2, label="Percus (elastic), Eq. (sk_elastic)")
    ax_k.set_xscale("log")
    ax_k.set_xlabel(f"k [{res.units['structure_factor']['k']}]")
    ax_k.set_ylabel("S(k)")
    ax_k.set_title("structure factor")
    ax_k.legend(fontsize=8)

    # A custom observable with Simulation: the velocity autocorrelation,
    # against e^{-gamma t} for a rod that never collides (Ornstein-Uhlenbeck).
    sim = rodgas.Simulation(**POINT, seed=2)
    sim.advance(warmup, progress=True)
    every = 50
    t, c, err = velocity_autocorrelation(sim, lags=40, every=every, origins=400 if args.quick else 4000)
    ax_c.errorbar(t, c, yerr=err, fmt=".", ms=3, label="simulation, r = 0.6 (Simulation loop)")
    ax_c.plot(t, np.exp(-0.2 * t), "k--", lw=1, label="free rod: exp(-gamma t)")
    ax_c.set_xlabel("t [time]")
    ax_c.set_ylabel("<v(t) v(0)> / <v^2>")
    ax_c.set_title("velocity autocorrelation (custom)")
    ax_c.legend(fontsize=8)

    fig.suptitle(f"N = L = 1000, sigma = gamma = 0.2, r = 0.6, t_obs = {res.run['production_time']:.0f}, seed {res.run['seed']}")
    fig.tight_layout()
    args.out.mkdir(parents=True, exist_ok=True)
    png = args.out / "paper_point.png"
    fig.savefig(png, dpi=110)
    res.save(args.out / "run")
    print(f"\nwrote {png} and the run folder {args.out / 'run'}")


if __name__ == "__main__":
    main()
