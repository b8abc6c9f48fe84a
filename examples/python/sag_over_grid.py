"""Sag over a grid of platform positions, notebook style (docs/python.md, "Notebook").

The platform of a robot (default: the built-in large16; an imported robot is a .toml path,
e.g. one written by `cdpr import caspr`) visits a horizontal grid at height z with orientation
0. One parallel call solves the tensions (QPA) and every cable as an elastic catenary; the
picture shows the largest sag correction ΔL = arc − chord over the cables at each position,
and the edge of the area where the tensions are feasible.

    python examples/python/sag_over_grid.py [--robot large16] [--z 2.0] [--out sag_over_grid.png]

matplotlib is optional: without it the script prints the numbers and says so.
"""

# %% imports and settings
import argparse
import time

import numpy as np

import cdpr

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--robot", default="large16", help="built-in name or .toml path")
parser.add_argument("--z", type=float, default=2.0, help="grid height, m")
parser.add_argument("--half-width", type=float, default=6.0, help="grid half-width, m")
parser.add_argument("--count", type=int, default=121, help="grid points per axis")
parser.add_argument("--out", default="sag_over_grid.png", help="picture file")
args = parser.parse_args()

# %% the robot and the grid: one pose per grid point
robot = cdpr.Robot.load(args.robot)
x = np.linspace(-args.half_width, args.half_width, args.count)
X, Y = np.meshgrid(x, x, indexing="ij")
poses = np.zeros((X.size, 6))
poses[:, 0], poses[:, 1], poses[:, 2] = X.ravel(), Y.ravel(), args.z

# %% tensions and elastic catenaries: one call, parallel, no Python loop
t0 = time.perf_counter()
sol = robot.ik(poses, cable="elastic-catenary", tension="qpa")
elapsed = time.perf_counter() - t0
ok = (sol.status == "ok").reshape(X.shape)
sag_mm = 1e3 * np.nanmax(np.where(sol.status[:, None] == "ok", sol.sag_correction_m, np.nan),
                         axis=1).reshape(X.shape)
print(f"{robot.name}: {X.size} poses in {elapsed:.3f} s, {ok.sum()} feasible; "
      f"largest sag correction {np.nanmax(sag_mm):.2f} mm, smallest {np.nanmin(sag_mm):.2f} mm")

# %% the picture
try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed: no picture (pip install matplotlib)")
    raise SystemExit(0)

fig, ax = plt.subplots(figsize=(6, 5))
c = ax.contourf(X, Y, np.where(ok, sag_mm, np.nan), levels=20, cmap="viridis")
ax.contour(X, Y, ok.astype(float), levels=[0.5], colors="k", linewidths=0.8)
ax.plot(*robot.anchors_m[:, :2].T, "r^", label="anchors")
ax.set(xlabel="x, m", ylabel="y, m", aspect="equal",
       title=f"{robot.name}: largest sag correction at z = {args.z:g} m")
fig.colorbar(c, ax=ax, label="ΔL = arc − chord, mm")
ax.legend(loc="center right")
fig.tight_layout()
fig.savefig(args.out, dpi=110)
print(f"wrote {args.out}")
