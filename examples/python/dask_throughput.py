"""Throughput of `cdpr.dask` on a LocalCluster against one process (docs/python.md).

Runs the same batches (IK of random poses with elastic catenaries, a WFW workspace grid with
a wrench box, an ICSPA data set) in this process and on a local Dask cluster, checks that
the results are bit for bit equal, and prints rows per second for both.

    python examples/python/dask_throughput.py [--workers 2] [--poses 200000]

On one machine the cluster cannot beat one process (the bindings already use every core);
the numbers show what the sharding and the transfers cost. On a real cluster the throughput
grows with the machines.
"""

import argparse
import os
import time

import numpy as np

import cdpr


def best(f, repeat):
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return min(times), out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--poses", type=int, default=200_000)
    parser.add_argument("--repeat", type=int, default=3, help="best of")
    args = parser.parse_args()

    # each worker gets its share of the cores (the cluster's processes start after this)
    os.environ.setdefault("RAYON_NUM_THREADS", str(max(1, (os.cpu_count() or 1) // args.workers)))
    from dask.distributed import Client, LocalCluster

    import cdpr.dask

    robot = cdpr.Robot.load("tho8")
    rng = np.random.default_rng(1)
    poses = np.zeros((args.poses, 6))
    poses[:, :2] = rng.uniform(-1.2, 1.2, (args.poses, 2))
    poses[:, 2] = rng.uniform(0.5, 1.8, args.poses)
    grid = ((-1.2, 1.2, 101), (-1.2, 1.2, 101), (0.5, 1.8, 27))
    ws_kw = dict(criterion="wfw", grid=grid, wrench_box=(5, 5, 5, 1, 1, 1))
    samples = 200_000

    with LocalCluster(n_workers=args.workers, threads_per_worker=1, dashboard_address=None,
                      silence_logs=40) as cluster, Client(cluster) as client:
        # this process (its thread pool starts at its first batch, below): every core
        os.environ["RAYON_NUM_THREADS"] = str(os.cpu_count() or 1)
        cases = [
            ("ik elastic-catenary", args.poses,
             lambda: robot.ik(poses, cable="elastic-catenary"),
             lambda: cdpr.dask.ik(client, robot, poses, cable="elastic-catenary"),
             lambda a, b: np.array_equal(a.length_m, b.length_m, equal_nan=True)),
            ("workspace wfw + box", int(np.prod([g[2] for g in grid])),
             lambda: robot.workspace(**ws_kw),
             lambda: cdpr.dask.workspace(client, robot, **ws_kw),
             lambda a, b: np.array_equal(a.margin, b.margin, equal_nan=True)),
            ("icspa dataset", samples,
             lambda: cdpr.icspa_dataset(samples=samples),
             lambda: cdpr.dask.icspa_dataset(client, samples=samples),
             lambda a, b: np.array_equal(a["sag_correction_m"], b["sag_correction_m"])),
        ]
        print(f"load {open('/proc/loadavg').read().split()[:3] if os.path.exists('/proc/loadavg') else '?'}, "
              f"{os.cpu_count()} cores, {args.workers} workers")
        print(f"{'batch':22} {'rows':>9} {'one process':>14} {'dask':>14} {'ratio':>6} equal")
        for name, rows, one, many, same in cases:
            many()  # warm-up: imports and the robot on the workers
            t1, a = best(one, args.repeat)
            t2, b = best(many, args.repeat)
            print(f"{name:22} {rows:9d} {rows / t1:11.0f}/s {rows / t2:11.0f}/s {t1 / t2:6.2f} {same(a, b)}")



if __name__ == "__main__":  # the cluster's worker processes re-import this file
    main()
