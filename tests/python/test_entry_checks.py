"""Bad input at the Python entry points: always a Python exception, never a signal (a fuzz loop
of broken face lists in a child process), the CLI's resource limit (MemoryError before any
allocation, in a child under a memory rlimit), and the messages, which name the element."""
import json
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import nurbsub

CUBE_POINTS = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0],
                        [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], dtype=float)
CUBE_FACES = np.array([[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4],
                       [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]])


def run_child(code, timeout=60, memory_bytes=None):
    """Runs `code` in a fresh interpreter (with the test's PYTHONPATH); returns CompletedProcess.
    With memory_bytes, the child's address space is limited to that (RLIMIT_AS)."""
    prelude = ""
    if memory_bytes:
        prelude = (f"import resource\nresource.setrlimit(resource.RLIMIT_AS, ({memory_bytes}, {memory_bytes}))\n")
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    return subprocess.run([sys.executable, "-c", prelude + textwrap.dedent(code)], capture_output=True,
                          text=True, timeout=timeout, env=env)


# The fuzz loop, run in a child: every case must raise ValueError (the categories that are
# always invalid) or may also succeed (random soups); anything else is reported on stdout as
# JSON and the child exits 1; a signal shows as a negative return code.
FUZZ = r'''
import json, os, sys, tempfile
import numpy as np
import nurbsub

rng = np.random.default_rng(26)
cube_p = np.array(%(cube_p)s, dtype=float)
cube_f = [list(f) for f in %(cube_f)s]
# A 3 x 4 open grid (the grid path).
grid_p = np.array([[i, j, 0.1 * i * j] for i in range(3) for j in range(4)], dtype=float)
grid_f = [[i * 4 + j, (i + 1) * 4 + j, (i + 1) * 4 + j + 1, i * 4 + j + 1] for i in range(2) for j in range(3)]

def broken(kind, pts, faces):
    n = len(pts)
    faces = [list(f) for f in faces]
    pts = np.array(pts)
    f = int(rng.integers(len(faces)))
    if kind == "repeat":
        a, b = rng.choice(len(faces[f]), 2, replace=False)
        faces[f][a] = faces[f][b]
    elif kind == "out_of_range":
        faces[f][int(rng.integers(len(faces[f])))] = n + int(rng.integers(0, 1000))
    elif kind == "negative":
        faces[f][int(rng.integers(len(faces[f])))] = -1 - int(rng.integers(0, 1000))
    elif kind == "empty":
        faces.insert(int(rng.integers(len(faces) + 1)), [])
    elif kind == "short":
        faces.insert(int(rng.integers(len(faces) + 1)), [int(x) for x in rng.choice(n, int(rng.integers(1, 3)), replace=False)])
    elif kind == "fan":  # a third face on an inner edge (both of its faces exist)
        counts = {}
        for g in faces:
            for a, b in zip(g, g[1:] + g[:1]):
                counts[frozenset((a, b))] = counts.get(frozenset((a, b)), 0) + 1
        inner = [tuple(e) for e, c in counts.items() if c == 2]
        a, b = inner[int(rng.integers(len(inner)))]
        pts = np.vstack([pts, rng.normal(size=(1, 3))])
        faces.append([a, b, n] if rng.integers(2) else [b, a, n])
    elif kind == "duplicate":
        g = list(faces[f])
        if rng.integers(2):
            g.reverse()
        k = int(rng.integers(len(g)))
        faces.insert(int(rng.integers(len(faces) + 1)), g[k:] + g[:k])
    elif kind == "bowtie":  # a separate quad touching the mesh at one vertex only
        v = int(rng.integers(n))
        pts = np.vstack([pts, pts[v] + rng.normal(size=(3, 3)) + 3])
        faces.append([v, n, n + 1, n + 2])
    return pts, faces

def soup():
    n = int(rng.integers(0, 10))
    pts = rng.normal(size=(n, 3))
    faces = [[int(x) for x in rng.integers(-2, n + 2, size=int(rng.integers(0, 6)))]
             for _ in range(int(rng.integers(0, 8)))]
    return pts, faces

kinds = ["repeat", "out_of_range", "negative", "empty", "short", "fan", "duplicate", "bowtie"]
out = tempfile.mkdtemp()
target = os.path.join(out, "m.obj")
counts = {}
for case in range(%(cases)d):
    if case %% 9 == 8:
        kind, must_fail = "soup", False
        pts, faces = soup()
    else:
        kind, must_fail = kinds[case %% 8], True
        base = (cube_p, cube_f) if rng.integers(2) else (grid_p, grid_f)
        pts, faces = broken(kind, *base)
    calls = [("subdivide_mesh", lambda: nurbsub.subdivide_mesh(pts, faces, levels=1)),
             ("subdivide_mesh_degree2", lambda: nurbsub.subdivide_mesh(pts, faces, degree=2, levels=1)),
             ("write_mesh", lambda: nurbsub.write_mesh(target, {"points": pts, "faces": faces}))]
    for name, call in calls:
        try:
            call()
            ok = not must_fail
        except ValueError:
            ok = True
        except Exception as e:  # a wrong kind of exception
            print(json.dumps({"case": case, "kind": kind, "call": name, "faces": faces,
                              "error": type(e).__name__ + ": " + str(e)}))
            sys.exit(1)
        if not ok:
            print(json.dumps({"case": case, "kind": kind, "call": name, "faces": faces, "error": "accepted"}))
            sys.exit(1)
        if must_fail and os.path.exists(target):
            print(json.dumps({"case": case, "kind": kind, "call": name, "error": "wrote a file"}))
            sys.exit(1)
        if os.path.exists(target):
            os.remove(target)
    counts[kind] = counts.get(kind, 0) + 1
print(json.dumps(counts))
'''


def test_fuzzed_face_lists_raise_value_error_never_a_signal():
    code = FUZZ % {"cube_p": CUBE_POINTS.tolist(), "cube_f": CUBE_FACES.tolist(), "cases": 4000}
    r = run_child(code, timeout=120)
    assert r.returncode >= 0, f"the child died of signal {-r.returncode}: {r.stderr[-2000:]}"
    assert r.returncode == 0, f"a case was not refused with ValueError: {r.stdout[-2000:]} {r.stderr[-2000:]}"
    counts = json.loads(r.stdout.strip().splitlines()[-1])
    assert sum(counts.values()) == 4000 and len(counts) == 9


def test_repeated_vertex_is_a_value_error_in_process():
    # The case of the report: an OpenMesh assertion (SIGABRT) before; run in a child first so
    # that a regression fails the test instead of killing pytest.
    r = run_child("""
        import numpy as np, nurbsub
        try:
            nurbsub.subdivide_mesh(np.eye(4, 3), [[0, 1, 1, 2]])
        except ValueError as e:
            print(e)
    """)
    assert r.returncode == 0, r.stderr
    assert "face 0 repeats vertex 1" in r.stdout


# The resource check: each job far above the limit is refused in well under a second, in a
# child whose address space is 2 GB (a regression fails with a small allocation error instead
# of taking the machine's memory), and the message names the estimate.
RESOURCE = r'''
import resource, time, numpy as np, nurbsub
cube_p = np.array(%(cube_p)s, dtype=float)
cube_f = np.array(%(cube_f)s)
jobs = {
    "curve": lambda: nurbsub.Curve(3, np.random.default_rng(1).normal(size=(7, 2))).subdivide(levels=100),
    "mesh": lambda: nurbsub.subdivide_mesh(cube_p, cube_f, levels=14),
    "surface": lambda: nurbsub.Surface(3, 3, np.random.default_rng(1).normal(size=(6, 6, 3))).subdivide(levels=14),
}
for name, job in jobs.items():
    t0 = time.monotonic()
    try:
        job()
        print(name, "accepted")
    except MemoryError as e:
        print(name, "%%.3f" %% (time.monotonic() - t0), e)
print("maxrss_kb", resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
'''


def test_jobs_over_the_limit_raise_memory_error_before_allocating():
    code = RESOURCE % {"cube_p": CUBE_POINTS.tolist(), "cube_f": CUBE_FACES.tolist()}
    r = run_child(code, memory_bytes=2 << 30)
    assert r.returncode == 0, r.stderr
    lines = dict(line.split(" ", 1) for line in r.stdout.strip().splitlines())
    for name in ("curve", "mesh", "surface"):
        seconds, message = lines[name].split(" ", 1)
        assert float(seconds) < 1.0, lines[name]
        assert "would make about" in message and "control points" in message, message
        assert "above the limit of" in message and "max_points" in message, message
    assert int(lines["maxrss_kb"]) < 400_000, lines["maxrss_kb"]


def test_max_points_allows_and_refuses():
    curve = nurbsub.Curve(3, np.random.default_rng(2).normal(size=(7, 2)))
    # (7 + 3) * 2^3 = 80 points estimated for three levels.
    # Clamped ends: 4 non-zero intervals, 32 after three levels, and 32 + 3 points.
    assert curve.subdivide(levels=3, max_points=80).points.shape == (35, 2)
    with pytest.raises(MemoryError, match=r"about 80 control points .*above the limit of 79 points"):
        curve.subdivide(levels=3, max_points=79)
    surface = nurbsub.Surface(3, 3, np.random.default_rng(2).normal(size=(5, 5, 3)))
    assert surface.subdivide(levels=1, max_points=1e4) is not None
    with pytest.raises(MemoryError, match="above the limit of 10 points"):
        surface.subdivide(levels=1, max_points=10)
    # The cube (quad path, degree 3): one level makes F + chi = 24 + 2 = 26 points.
    pts, _, _ = nurbsub.subdivide_mesh(CUBE_POINTS, CUBE_FACES, levels=1, max_points=26)
    assert len(pts) == 26
    with pytest.raises(MemoryError, match="about 26 control points"):
        nurbsub.subdivide_mesh(CUBE_POINTS, CUBE_FACES, levels=1, max_points=25)
    for bad in (0, -5, float("nan")):
        with pytest.raises(ValueError, match="max_points"):
            curve.subdivide(levels=1, max_points=bad)
    with pytest.raises(TypeError, match="max_points"):
        curve.subdivide(levels=1, max_points="many")


def test_the_cli_refuses_the_same_job_with_the_same_estimate(tmp_path):
    from conftest import DATA, run_cli
    r = run_cli("subdivide", DATA / "cube.obj", "-o", tmp_path / "out.obj", "--levels", "3",
                "--max-points", "10", check=False)
    assert r.returncode == 6, r.stderr
    with pytest.raises(MemoryError) as e:
        nurbsub.subdivide_mesh(CUBE_POINTS, CUBE_FACES, levels=3, max_points=10)
    # The same estimate and limit, only the way to change it differs.
    assert str(e.value).split(";")[0] in r.stderr


def test_non_finite_input_is_refused_naming_the_element(tmp_path):
    p = CUBE_POINTS.copy()
    p[5, 2] = np.nan
    with pytest.raises(ValueError, match=r"vertex 5: coordinate 2 \(nan\) is not finite"):
        nurbsub.subdivide_mesh(p, CUBE_FACES)
    grid_p = np.array([[i, j, 0] for i in range(3) for j in range(4)], dtype=float)
    grid_f = [[i * 4 + j, (i + 1) * 4 + j, (i + 1) * 4 + j + 1, i * 4 + j + 1] for i in range(2) for j in range(3)]
    grid_p[7, 0] = np.inf
    with pytest.raises(ValueError, match=r"vertex 7: coordinate 0 \(inf\) is not finite"):
        nurbsub.subdivide_mesh(grid_p, grid_f)
    with pytest.raises(ValueError, match=r"vertex 5: coordinate 2 \(nan\) is not finite"):
        nurbsub.write_mesh(tmp_path / "never-written.obj", {"points": p, "faces": CUBE_FACES})
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(ValueError, match=r"interval .*nan.* is not finite"):
        nurbsub.subdivide_mesh(CUBE_POINTS, CUBE_FACES, intervals=[[0, 1, np.nan]])
    c = np.random.default_rng(3).normal(size=(5, 2))
    c[3, 1] = -np.inf
    with pytest.raises(ValueError, match=r"point 3 has a non-finite coordinate \(coordinate 1: -inf\)"):
        nurbsub.Curve(3, c)
    with pytest.raises(ValueError, match="weight 2"):
        nurbsub.Curve(3, np.zeros((5, 2)), weights=[1, 1, np.nan, 1, 1])
    with pytest.raises(ValueError, match="interval 4 is not finite"):
        nurbsub.Curve(3, np.zeros((5, 2)), intervals=[0, 0, 0, 1, np.inf, 0, 0, 0])
    s = np.zeros((4, 4, 3))
    s[1, 2, 0] = np.nan
    with pytest.raises(ValueError, match="not finite|non-finite"):
        nurbsub.Surface(3, 3, s)


def test_messages_name_what_was_given():
    with pytest.raises(ValueError, match="7 control points of degree 3 need 11 knots, got 3"):
        nurbsub.Curve(3, np.zeros((7, 2)), knots=[0, 1, 2])
    with pytest.raises(TypeError, match=r"ev_rule: expected None or one of 'unmodified', 'catmull-clark', "
                                        r"'bounded-curvature', got int 3"):
        nurbsub.subdivide_mesh(CUBE_POINTS, CUBE_FACES, ev_rule=3)
    with pytest.raises(ValueError, match="unknown EV rule 'cc'"):
        nurbsub.subdivide_mesh(CUBE_POINTS, CUBE_FACES, ev_rule="cc")
    with pytest.raises(TypeError, match="points: complex numbers are not accepted"):
        nurbsub.subdivide_mesh(CUBE_POINTS + 1j, CUBE_FACES)
    with pytest.raises(TypeError, match="points: complex numbers are not accepted"):
        nurbsub.Curve(3, np.zeros((5, 2), dtype=complex))
    with pytest.raises(TypeError, match="faces: complex numbers"):
        nurbsub.subdivide_mesh(CUBE_POINTS, CUBE_FACES + 0j)
    with pytest.raises(TypeError, match="intervals: complex numbers"):
        nurbsub.Curve(3, np.zeros((5, 2)), intervals=np.ones(8, dtype=complex))
    with pytest.raises(ValueError, match=r"interval 4 is negative \(-1\)"):
        nurbsub.Curve(3, np.zeros((5, 2)), intervals=[0, 0, 0, 1, -1, 0, 0, 0])
    # A cube with one face given twice: both faces named (not "an edge shared by 3 faces").
    faces = np.vstack([CUBE_FACES, CUBE_FACES[3:4]])
    with pytest.raises(ValueError, match=r"face 6 duplicates face 3 \(the same vertices\)"):
        nurbsub.subdivide_mesh(CUBE_POINTS, faces)


def test_the_cli_names_a_duplicate_face_too(tmp_path):
    # The JSON mesh model goes through the same builder as the Python entry points.
    from conftest import run_cli
    faces = CUBE_FACES.tolist() + [CUBE_FACES[3].tolist()[::-1]]
    path = tmp_path / "dup.json"
    path.write_text(json.dumps({"type": "mesh", "points": CUBE_POINTS.tolist(), "faces": faces}))
    r = run_cli("subdivide", path, "-o", tmp_path / "out.obj", check=False)
    assert r.returncode == 3, r.stderr
    assert "face 6 duplicates face 3" in r.stderr
