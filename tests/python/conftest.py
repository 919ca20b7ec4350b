"""Shared helpers of the Python module's tests: the CLI, the data folder, and exact knot
insertion in fractions (Boehm's algorithm), the oracle for subdivision."""
import os
import pathlib
import subprocess
from fractions import Fraction

import pytest

CLI = os.environ.get("NURBSUB_CLI", "nurbsub")
DATA = pathlib.Path(os.environ.get("NURBSUB_DATA_DIR", pathlib.Path(__file__).parents[2] / "data"))


def run_cli(*args, check=True):
    """Runs the nurbsub CLI; returns the CompletedProcess (text)."""
    r = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, timeout=120)
    if check and r.returncode != 0:
        raise AssertionError(f"nurbsub {' '.join(map(str, args))}: exit {r.returncode}\n{r.stderr}")
    return r


def insert_knot(degree, knots, points, t):
    """Boehm's knot insertion of t, exactly: knots and points (lists of tuples) of Fractions."""
    d = degree
    k = max(i for i in range(len(knots) - 1) if knots[i] <= t < knots[i + 1])
    new = []
    for i in range(len(points) + 1):
        if i <= k - d:
            new.append(points[i])
        elif i > k:
            new.append(points[i - 1])
        else:
            a = (t - knots[i]) / (knots[i + d] - knots[i])
            new.append(tuple((1 - a) * p + a * q for p, q in zip(points[i - 1], points[i])))
    return knots[: k + 1] + [t] + knots[k + 1:], new


def exact_level(degree, knots, points, ratio=Fraction(1, 2)):
    """One level of subdivision as exact knot insertion: a knot at `ratio` of every non-empty
    interval of the domain [t_d, t_n]. knots: floats or Fractions; points: rows of floats."""
    U = [Fraction(x) for x in knots]
    P = [tuple(Fraction(x) for x in row) for row in points]
    n = len(P)
    new_knots = [U[i] + ratio * (U[i + 1] - U[i]) for i in range(degree, n) if U[i + 1] > U[i]]
    for t in new_knots:
        U, P = insert_knot(degree, U, P, t)
    return U, P


def as_float(rows):
    return [[float(x) for x in row] for row in rows]


@pytest.fixture
def tmp(tmp_path):
    return tmp_path
