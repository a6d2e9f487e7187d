#!/usr/bin/env python3
"""The fmpy_sweep.py what-if sweep (traction angle x friction coefficient) on dask.distributed.

This is the route for studies larger than one machine. The grid of fmpy_sweep.py is cut into
contiguous chunks, one per worker thread, and each chunk is evaluated by
`fmpy_sweep.evaluate_points` on a worker. Every worker process keeps its own
WheelsetTrackStability instance in a process-local cache keyed by (FMU path, configFile, fixed
values, thread): it is opened and initialised -- the finite-element model built -- at the
worker's first chunk and reused by all later ones, whose points then cost one friction
re-analysis each (docs/fmu.md, "Caching"). The rows are gathered and written, in the same
canonical order and format, by the same code as fmpy_sweep.py: for the same points the two
CSVs are equal.

By default the script starts a `LocalCluster` on this machine: `--workers N` processes
(default 2), one thread each (`threads_per_worker=1`), so each worker builds the model once.

The solver inside the FMU runs on its own thread pool (rayon: RAYON_NUM_THREADS, default the
number of cores), and its results depend in the last digits (about 1e-11 relative) on that
thread count. The local workers inherit this process's environment, so both scripts run with
the same count and their CSVs are byte-equal; on a real cluster give every worker the same
RAYON_NUM_THREADS as the reference run if byte-equality matters (with several workers per
machine, RAYON_NUM_THREADS = cores / workers avoids oversubscribing the cores).

To use a real cluster, start a scheduler and workers and pass its address:

    dask scheduler                                        # on host A: prints tcp://A:8786
    dask worker tcp://A:8786 --nworkers 4 --nthreads 1    # on each machine
    python examples/python/dask_sweep.py --scheduler tcp://A:8786 \\
        --fmu /shared/WheelsetTrackStability.fmu --config /shared/study.toml --out sweep.csv

With `--scheduler ADDRESS` `--workers` is ignored: the cluster's workers are used as they
are. Every worker needs Python with fmpy (`pip install fmpy "dask[distributed]"`) and must
see the FMU and the config at the same absolute paths as this client (a shared file
system); this script uploads fmpy_sweep.py to the workers itself (`Client.upload_file`).

    python examples/python/dask_sweep.py --quick --workers 2 --config small.toml

`--fmu`, `--config`, `--quick`, `--alphas`, `--mus`, `--set` and `--out` are those of
fmpy_sweep.py. Needs fmpy and dask[distributed].
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.dont_write_bytecode = True  # no __pycache__ in the source tree

import fmpy_sweep as fs  # noqa: E402  (beside this script; uploaded to the workers)


def chunks(points: list, n: int) -> list[list]:
    """`points` cut into at most n contiguous chunks of near-equal length, none empty."""
    n = max(1, min(n, len(points)))
    size, extra = divmod(len(points), n)
    out, start = [], 0
    for i in range(n):
        end = start + size + (1 if i < extra else 0)
        out.append(points[start:end])
        start = end
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    fs.common_arguments(parser, fs.ROOT / "target" / "examples-out" / "dask_sweep.csv")
    parser.add_argument("--workers", type=int, default=2,
                        help="worker processes of the LocalCluster (default %(default)s)")
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="connect to this dask scheduler (e.g. tcp://host:8786) instead "
                             "of starting a LocalCluster")
    args = parser.parse_args(argv)
    if args.workers < 1:
        fs.fail("--workers must be at least 1")
    try:
        fmu, config_file, reals, points = fs.sweep_definition(args)
    except fs.SweepError as e:
        fs.fail(str(e))
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError as e:
        fs.fail(f"dask.distributed is not importable ({e}): pip install \"dask[distributed]\"")

    t0 = time.perf_counter()
    cluster = None
    try:
        if args.scheduler:
            client = Client(args.scheduler)
            where = f"scheduler {args.scheduler}"
        else:
            cluster = LocalCluster(
                n_workers=args.workers,
                threads_per_worker=1,
                processes=True,
                dashboard_address=None,
            )
            client = Client(cluster)
            where = f"LocalCluster, {args.workers} workers x 1 thread"
    except Exception as e:
        fs.fail(f"cannot start or reach the dask cluster: {e}")

    try:
        with client:
            client.upload_file(str(HERE / "fmpy_sweep.py"))
            nthreads = client.nthreads()  # {worker address: threads}
            if not nthreads:
                fs.fail(f"the cluster ({where}) has no workers")
            slots = [w for w in sorted(nthreads) for _ in range(nthreads[w])]
            parts = chunks(points, len(slots))
            started = time.perf_counter() - t0
            print(f"FMU {fmu}\nconfigFile {config_file or '(paper defaults)'}; fixed {dict(reals)}\n"
                  f"{len(points)} points in {len(parts)} chunks on {where} "
                  f"(cluster up in {started:.1f} s)", flush=True)
            t1 = time.perf_counter()
            futures = [
                client.submit(fs.evaluate_points, fmu, config_file, reals, part,
                              workers=[slots[i]], allow_other_workers=True, pure=False)
                for i, part in enumerate(parts)
            ]
            try:
                results = client.gather(futures)
            except fs.SweepError as e:
                fs.fail(f"on a worker: {e}")
            except Exception as e:
                fs.fail(f"on a worker: {type(e).__name__}: {e}")
            sweep_seconds = time.perf_counter() - t1
            client.run(fs.close_all)
    finally:
        if cluster is not None:
            cluster.close()

    rows = [row for r in results for row in r["rows"]]
    fs.print_table(rows)
    out = fs.write_csv(rows, args.out)
    for i, r in enumerate(results):
        print(f"chunk {i}: {len(r['rows'])} points on pid {r['pid']} in {r['seconds']:.2f} s"
              + (f" (model build and first point {r['build_seconds']:.2f} s)"
                 if r["build_seconds"] else " (instance reused)"))
    print(f"wrote {out}: {len(rows)} rows; sweep {sweep_seconds:.2f} s, "
          f"{time.perf_counter() - t0:.2f} s with the cluster's start and stop")
    return 0


if __name__ == "__main__":
    sys.exit(main())
