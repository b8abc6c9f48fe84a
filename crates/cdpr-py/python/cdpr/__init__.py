"""cdpr: cable-driven parallel robots whose cables sag.

Python bindings of the Rust toolkit: NumPy arrays in and out, batch calls run in parallel
without the GIL. Units are SI throughout (m, N, kg, rad).

>>> import cdpr, numpy as np
>>> robot = cdpr.Robot.load("tho8")
>>> sol = robot.ik(np.array([[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]]), cable="elastic-catenary")
>>> str(sol.status[0])
'ok'
"""

from ._cdpr import (
    Error,
    FkSolution,
    IkSolution,
    Robot,
    SagResult,
    Surrogate,
    WorkspaceResult,
    __version__,
    icspa_dataset,
    robots,
    sag,
    shard_range,
)

__all__ = [
    "Error",
    "FkSolution",
    "IkSolution",
    "Robot",
    "SagResult",
    "Surrogate",
    "WorkspaceResult",
    "__version__",
    "icspa_dataset",
    "robots",
    "sag",
    "shard_range",
]

# `cdpr.dask` (scale-out on a Dask cluster) is imported on demand: it needs the optional
# dependency dask.distributed (`pip install 'dask[distributed]'`).
