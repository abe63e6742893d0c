"""A sweep on a Dask cluster: the path beyond one machine.

    pip install "dask[distributed]"
    python examples/python/dask_sweep.py                 # LocalCluster on this machine
    python examples/python/dask_sweep.py --scheduler tcp://host:8786   # an existing cluster
    python examples/python/dask_sweep.py --quick --check # short runs; compare with rodgas.sweep

Each state point is one task: a worker calls rodgas.run with the seed that
`rodgas sweep` gives point k (rodgas.point_seed(seed, k)), so the numbers
are those of `rodgas.sweep` and of the CLI, whichever worker ran the point.
A Result pickles (summary.json and its tables), so tasks return them to the
client; `rodgas.sweep_table` makes one table of the points. Workers run one
task each at a time (threads_per_worker=1): a run already uses its core,
and releases the GIL.

Beside the Slurm shards (`rodgas sweep --shard K/M`, see the README), this
is the route from a notebook: dask-jobqueue's SLURMCluster or a Kubernetes
cluster replaces LocalCluster and nothing else changes.
"""

from __future__ import annotations

import argparse
import time

import rodgas


def run_point(k: int, value: float, key: str, seed: int, **common) -> rodgas.Result:
    """Point k of the sweep (runs on a worker)."""
    return rodgas.run(**{key: value}, seed=rodgas.point_seed(seed, k), **common)


def main() -> None:
    from dask.distributed import Client, LocalCluster

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scheduler", help="address of a running Dask scheduler (default: a LocalCluster)")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster workers [default: 2]")
    ap.add_argument("--quick", action="store_true", help="short runs")
    ap.add_argument("--check", action="store_true", help="compare every point with rodgas.sweep")
    args = ap.parse_args()

    key, values, seed = "restitution", [0.5, 0.6, 0.7, 0.8, 0.9, 1.0], 1
    common = dict(n=100, length=100, warmup=20 if args.quick else 200, time=200 if args.quick else 2000,
                  observers="none")

    if args.scheduler:
        client = Client(args.scheduler)
    else:
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    print(client)
    t0 = time.monotonic()
    futures = [client.submit(run_point, k, v, key, seed, pure=False, **common) for k, v in enumerate(values)]
    results = client.gather(futures)
    print(f"{len(results)} points in {time.monotonic() - t0:.1f} s on {len(client.scheduler_info()['workers'])} workers\n")

    table = rodgas.sweep_table(results, key)
    print(f"{key:>12} {'T_g':>18} {'P':>18}")
    for r, t, te, p, pe in zip(table[key], table["temperature"], table["temperature_stderr"],
                               table["pressure"], table["pressure_stderr"]):
        print(f"{r:12.2f} {t:10.4f} ± {te:.4f} {p:10.4f} ± {pe:.4f}")

    if args.check:
        local = rodgas.sweep(**{key: values}, seed=seed, **common)
        same = all(a.observables == b.observables and a.counters == b.counters for a, b in zip(results, local))
        print(f"\nsame numbers as rodgas.sweep: {same}")
        if not same:
            raise SystemExit(1)
    client.close()
    if not args.scheduler:
        cluster.close()


if __name__ == "__main__":
    main()
