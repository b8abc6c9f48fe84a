"""Scale-out on a Dask cluster (``dask.distributed``, an optional dependency).

Each function splits one batch into shards, runs them on the cluster's workers with the
bindings (every task releases the GIL and uses all the cores of its worker), and gathers the
results in input order. The results are bit for bit those of the single-process call: every
row (pose, grid point, draw) is computed from a cold start, independently of the others, so
neither the shard boundaries nor the worker that runs a shard change a number.

>>> from dask.distributed import Client, LocalCluster          # doctest: +SKIP
>>> client = Client(LocalCluster(n_workers=2, threads_per_worker=1))  # doctest: +SKIP
>>> import cdpr, cdpr.dask                                      # doctest: +SKIP
>>> robot = cdpr.Robot.load("tho8")                             # doctest: +SKIP
>>> r = cdpr.dask.ik(client, robot, poses, cable="elastic-catenary")  # doctest: +SKIP
>>> r.length_m.shape                                            # doctest: +SKIP
(100000, 8)

Functions: :func:`ik` (an array of poses), :func:`ik_file` (a large CSV of poses, read by the
workers in byte ranges), :func:`fk`, :func:`workspace` (a grid), :func:`icspa_dataset` and
:func:`cspa_dataset` (surrogate data sets), :func:`sweep` (a sensitivity sweep: one task per
setting). Results are :class:`Result` objects: dicts whose keys are also attributes.

Shards follow the rule of ``--shard i/n`` (:func:`cdpr.shard_range`): contiguous blocks whose
sizes differ by at most one row. By default a batch is cut into two shards per worker thread
of the cluster, so a slow worker delays the end by half a shard at most.
"""

from __future__ import annotations

import os
from typing import Any, Callable, Iterable, Optional, Sequence

import numpy as np

from . import Robot, icspa_dataset as _icspa_dataset, shard_range

try:  # the optional dependency: imported here so that a missing one says what to install
    import distributed  # noqa: F401
except ImportError as e:  # pragma: no cover - exercised only without dask installed
    raise ImportError(
        "cdpr.dask needs dask.distributed: pip install 'dask[distributed]'"
    ) from e

__all__ = [
    "Result",
    "default_shards",
    "shard_ranges",
    "ik",
    "ik_file",
    "fk",
    "workspace",
    "icspa_dataset",
    "cspa_dataset",
    "sweep",
]


class Result(dict):
    """A dict of arrays (and a few names) whose keys are also attributes: ``r.length_m``."""

    def __getattr__(self, name: str) -> Any:
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None

    def __repr__(self) -> str:
        shapes = {k: getattr(v, "shape", v) for k, v in self.items() if not isinstance(v, list)}
        return f"Result({shapes})"


def default_shards(client: Any) -> int:
    """Two shards per worker thread of the cluster (at least 1)."""
    threads = sum(w.get("nthreads", 1) for w in client.scheduler_info()["workers"].values())
    return max(1, 2 * threads)


def shard_ranges(rows: int, shards: int) -> list[tuple[int, int]]:
    """The ``(start, stop)`` rows of shards ``1/n … n/n`` (empty shards dropped)."""
    out = [shard_range(rows, i, shards) for i in range(1, shards + 1)]
    return [r for r in out if r[1] > r[0]] or [(0, 0)]


# ------------------------------------------------------------------ results as plain data

_IK_ARRAYS = ["status", "pose", "chord_m", "length_m", "arc_length_m", "sag_correction_m",
              "elongation_m", "max_deflection_m", "tension_n", "tension_anchor_n",
              "equilibrium_residual", "iterations"]
_IK_NAMES = ["tension_method", "cable_model", "coupling"]


def _ik_plain(sol: Any) -> dict:
    """An IkSolution as picklable data."""
    d = {k: getattr(sol, k) for k in _IK_ARRAYS + _IK_NAMES}
    d["message"] = list(sol.message)
    d["in_domain"] = sol.in_domain
    return d


_FK_ARRAYS = ["pose", "status", "alternative_pose", "residual", "iterations", "H_n", "V_n",
              "tension_n", "chord_m", "sag_correction_m"]


def _fk_plain(sol: Any) -> dict:
    d = {k: getattr(sol, k) for k in _FK_ARRAYS}
    d["message"] = list(sol.message)
    d["alternative_poses"] = list(sol.alternative_poses)
    d["cable_model"] = sol.cable_model
    return d


def _join(parts: Sequence[dict], arrays: Iterable[str], lists: Iterable[str] = ("message",),
          names: Iterable[str] = ()) -> Result:
    """Concatenates the shards' arrays (and lists) in order; names come from the first."""
    out = Result()
    for k in arrays:
        vals = [p[k] for p in parts]
        out[k] = None if vals[0] is None else np.concatenate(vals)
    for k in lists:
        out[k] = [m for p in parts for m in p[k]]
    for k in names:
        out[k] = parts[0][k]
    return out


def _run(client: Any, fn: Callable, args: Sequence[tuple], **kwargs: Any) -> list:
    """Runs ``fn(*a, **kwargs)`` for every ``a`` on the cluster; results in order."""
    futures = [client.submit(fn, *a, pure=False, **kwargs) for a in args]
    return client.gather(futures)


def _scatter_rows(client: Any, table: np.ndarray, shards: Optional[int]) -> list:
    n = shards or default_shards(client)
    ranges = shard_ranges(len(table), n)
    return client.scatter([np.ascontiguousarray(table[a:b]) for a, b in ranges], hash=False)


# ------------------------------------------------------------------ poses and lengths

def _ik_task(robot: Robot, poses: np.ndarray, kw: dict) -> dict:
    return _ik_plain(robot.ik(poses, **kw))


def ik(client: Any, robot: Robot, poses: Any, *, shards: Optional[int] = None,
       **options: Any) -> Result:
    """``robot.ik(poses, **options)`` (an ``(N, 6)`` array) on the cluster, in ``shards``
    blocks of rows. Returns the IkSolution's fields as a :class:`Result`, bit for bit equal."""
    poses = np.atleast_2d(np.asarray(poses, dtype=np.float64))
    parts = _run(client, _ik_task, [(robot, f, options) for f in _scatter_rows(client, poses, shards)])
    return _join(parts, _IK_ARRAYS + ["in_domain"], names=_IK_NAMES)


def _fk_task(robot: Robot, lengths: np.ndarray, guess: Any, kw: dict) -> dict:
    return _fk_plain(robot.fk(lengths, guess=guess, **kw))


def fk(client: Any, robot: Robot, lengths: Any, *, guess: Any = None,
       shards: Optional[int] = None, **options: Any) -> Result:
    """``robot.fk(lengths, **options)`` for ``(N, m)`` lengths on the cluster (``guess``: one
    ``(6,)`` pose for every row, or ``(N, 6)``)."""
    lengths = np.atleast_2d(np.asarray(lengths, dtype=np.float64))
    n = shards or default_shards(client)
    ranges = shard_ranges(len(lengths), n)
    g = None if guess is None else np.asarray(guess, dtype=np.float64)
    per_row = g is not None and g.ndim == 2
    args = [(robot, lengths[a:b], g[a:b] if per_row else g, options) for a, b in ranges]
    parts = _run(client, _fk_task, args)
    return _join(parts, _FK_ARRAYS, lists=("message", "alternative_poses"), names=["cable_model"])


_POSE_COLUMNS = ["x", "y", "z", "rx", "ry", "rz"]


def _read_pose_block(path: str, start: int, stop: int) -> np.ndarray:
    """The poses of the lines of ``path`` that start in the byte range ``[start, stop)``
    (columns found by the header; ``#`` lines and blank lines skipped; a cell that is not a
    finite number makes its row NaN, which the IK reports as an error row)."""
    with open(path, "rb") as f:
        header = b""
        while True:
            line = f.readline()
            if not line:
                return np.zeros((0, 6))
            if line.strip() and not line.startswith(b"#"):
                header = line
                break
        body = f.tell()
        if stop <= body:
            return np.zeros((0, 6))
        names = [h.strip().decode() for h in header.split(b",")]
        missing = [c for c in _POSE_COLUMNS if c not in names]
        if missing:
            raise ValueError(f"{path}: header has no column `{missing[0]}`")
        cols = [names.index(c) for c in _POSE_COLUMNS]
        start = max(start, body)
        if start > body:
            f.seek(start - 1)
            f.readline()  # the line that started before `start` belongs to the previous block
        rows = []
        while f.tell() < stop:
            line = f.readline()
            if not line:
                break
            if not line.strip() or line.startswith(b"#"):
                continue
            cells = line.split(b",")
            row = []
            for c in cols:
                try:
                    v = float(cells[c])
                except (IndexError, ValueError):
                    v = np.nan
                row.append(v if np.isfinite(v) else np.nan)
            rows.append(row)
    return np.array(rows, dtype=np.float64).reshape(-1, 6)


def _ik_file_task(robot: Robot, path: str, start: int, stop: int, kw: dict) -> dict:
    return _ik_plain(robot.ik(_read_pose_block(path, start, stop), **kw))


def ik_file(client: Any, robot: Robot, path: str, *, block_bytes: int = 16 << 20,
            **options: Any) -> Result:
    """``robot.ik`` for every row of a CSV file of poses (header ``x,y,z,rx,ry,rz``, the
    ``cdpr ik --poses`` format) too large to read in one process: every task reads one byte
    range of the file (``block_bytes`` each) on its worker, so ``path`` must be readable from
    the workers (a shared file system). Rows come back in file order."""
    path = os.path.abspath(path)
    size = os.path.getsize(path)
    blocks = [(a, min(a + block_bytes, size)) for a in range(0, max(size, 1), block_bytes)]
    parts = _run(client, _ik_file_task, [(robot, path, a, b, options) for a, b in blocks])
    return _join(parts, _IK_ARRAYS + ["in_domain"], names=_IK_NAMES)


# ------------------------------------------------------------------ grids and data sets

_WS_NAMES = ["criterion", "method", "margin_name", "margin_unit", "box_measure", "grid_points"]


def _workspace_task(robot: Robot, shard: tuple[int, int], kw: dict) -> dict:
    r = robot.workspace(shard=shard, **kw)
    d = {k: getattr(r, k) for k in _WS_NAMES}
    d.update(feasible=r.feasible, margin=r.margin, points=r.points,
             axes=[np.asarray(a) for a in r.axes])
    return d


def workspace(client: Any, robot: Robot, *, shards: Optional[int] = None,
              **options: Any) -> Result:
    """``robot.workspace(**options)`` on the cluster, the grid cut into ``shards`` blocks of
    points. ``feasible`` and ``margin`` come back shaped like the grid, with the summary
    (``points_count``, ``feasible_count``, ``fraction``, ``feasible_measure``) of the whole."""
    n = shards or default_shards(client)
    parts = _run(client, _workspace_task, [(robot, (i, n), options) for i in range(1, n + 1)])
    out = _join(parts, ["feasible", "margin", "points"], lists=(), names=_WS_NAMES + ["axes"])
    shape = tuple(len(a) for a in out.axes)
    out["feasible"] = out.feasible.reshape(shape)
    out["margin"] = out.margin.reshape(shape)
    points = int(out.feasible.size)
    count = int(out.feasible.sum())
    fraction = count / points if points else 0.0
    out.update(points_count=points, feasible_count=count, fraction=fraction,
               feasible_measure=fraction * out.box_measure)
    return out


_ICSPA = ["chord_m", "vertical_m", "horizontal_m", "tension_n", "diameter_m", "sag_correction_m"]


def _icspa_task(samples: int, seed: int, shard: tuple[int, int]) -> dict:
    return _icspa_dataset(samples=samples, seed=seed, shard=shard)


def icspa_dataset(client: Any, samples: int = 20_000, seed: int = 1, *,
                  shards: Optional[int] = None) -> Result:
    """:func:`cdpr.icspa_dataset` on the cluster, the draws cut into ``shards`` blocks."""
    n = shards or default_shards(client)
    parts = _run(client, _icspa_task, [(samples, seed, (i, n)) for i in range(1, n + 1)])
    out = _join(parts, _ICSPA, lists=())
    out["dropped"] = sum(p["dropped"] for p in parts)
    return out


def _cspa_task(robot: Robot, shard: tuple[int, int], kw: dict) -> dict:
    return robot.cspa_dataset(shard=shard, **kw)


def cspa_dataset(client: Any, robot: Robot, *, shards: Optional[int] = None,
                 **options: Any) -> Result:
    """``robot.cspa_dataset(**options)`` on the cluster, the draws cut into ``shards`` blocks."""
    n = shards or default_shards(client)
    parts = _run(client, _cspa_task, [(robot, (i, n), options) for i in range(1, n + 1)])
    out = _join(parts, ["pose", "sag_correction_m"], lists=())
    out["dropped"] = sum(p["dropped"] for p in parts)
    return out


# ------------------------------------------------------------------ sensitivity sweeps

def _sweep_task(robot: Robot, poses: np.ndarray, setting: dict,
                reduce: Optional[Callable]) -> Any:
    setting = dict(setting)
    robot = setting.pop("robot", robot)
    result = Result(_ik_plain(robot.ik(poses, **setting)))
    return result if reduce is None else reduce(result)


def sweep(client: Any, robot: Robot, poses: Any, settings: Sequence[dict], *,
          reduce: Optional[Callable[[Result], Any]] = None) -> list:
    """A sensitivity sweep: ``robot.ik(poses, **s)`` for every setting ``s`` (a dict of
    ``ik`` options, optionally with its own ``"robot"``, e.g. a variant with other cables),
    one task per setting, results in the order of ``settings``. ``reduce`` (a picklable
    function of a :class:`Result`) shrinks each result on its worker, e.g. to the largest
    sag: ``reduce=lambda r: np.nanmax(r.sag_correction_m)``."""
    poses = np.atleast_2d(np.asarray(poses, dtype=np.float64))
    [shared] = client.scatter([poses], broadcast=True, hash=False)
    return _run(client, _sweep_task, [(robot, shared, s, reduce) for s in settings])
