"""Regenerates docs/figures/python-curve-levels.png, the worked example of docs/python.md: the
control polygon of a non-uniform cubic at levels 0 to 3, with the exact curve.

    PYTHONPATH=build/ci/python python3 docs/figures/python_curve_levels.py   # or after pip install .
"""
import pathlib

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt
import numpy as np

import nurbsub

curve = nurbsub.read(pathlib.Path(__file__).parents[2] / "data" / "curve-cubic-nonuniform.json")
levels = [curve]
for _ in range(3):
    levels.append(levels[-1].subdivide())  # one level each: midpoint of every interval

fig, ax = plt.subplots(figsize=(8, 4), dpi=100)
for k, c in enumerate(levels):
    p = c.points
    ax.plot(p[:, 0], p[:, 1], "o-", ms=3, lw=1, label=f"level {k}: {len(p)} points")
t = np.linspace(*curve.domain, 400)
exact = curve.evaluate(t)
ax.plot(exact[:, 0], exact[:, 1], "k--", lw=1, label="exact curve")
ax.set_aspect("equal")
ax.legend(fontsize=8, loc="lower left")
ax.set_title("nurbsub: control polygons by level, non-uniform cubic")
fig.tight_layout()
fig.savefig(pathlib.Path(__file__).with_name("python-curve-levels.png"))
