"""`nurbsub analyze` and `nurbsub tune` end to end: the JSON shapes of the issue, values against
closed forms and Table 1, the MatrixMarket export read back by scipy (when installed) and by a
plain parser, the characteristic map files, and refusals (exit codes, no stray files)."""
import json
import math
import pathlib
import sys

import pytest

# The CLI tests' fixtures (`exe` from NURBSUB_EXE, `run`).
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "cli"))
from conftest import exe, run  # noqa: E402,F401


def cc_lambda(n):
    c2 = math.cos(2 * math.pi / n)
    return (5 + c2 + math.cos(math.pi / n) * math.sqrt(18 + 2 * c2)) / 16


def read_mtx(path):
    lines = [l for l in pathlib.Path(path).read_text().splitlines() if not l.startswith("%")]
    r, c, nnz = map(int, lines[0].split())
    m = [[0.0] * c for _ in range(r)]
    for l in lines[1:1 + nnz]:
        i, j, w = l.split()
        m[int(i) - 1][int(j) - 1] = float(w)
    return m


def test_analyze_json_shape_and_catmull_clark_values(run, tmp_path):
    mtx = tmp_path / "s.mtx"
    p = run("analyze", "--degree", 3, "--valence", 5, "--ev-rule", "catmull-clark", "--json", "--matrix", mtx, check=0)
    out = json.loads(p.stdout)
    for key in ("degree", "valence", "rule", "size", "eigenvalues", "lambda", "mu0", "mu2",
                "characteristic_map", "limit_stencil"):
        assert key in out
    assert out["degree"] == 3 and out["valence"] == 5 and out["rule"] == "catmull-clark"
    assert out["size"] == 11
    assert set(out["characteristic_map"]) >= {"regular", "injective"}
    assert out["characteristic_map"]["regular"] is True and out["characteristic_map"]["injective"] is True
    assert out["characteristic_map"]["check"] == "patches"
    assert abs(out["characteristic_map"]["winding"] - 1) < 1e-9
    ev = out["eigenvalues"]
    assert len(ev) == 11
    mods = [abs(complex(*z)) if isinstance(z, list) else abs(z) for z in ev]
    assert all(a >= b - 1e-12 for a, b in zip(mods, mods[1:]))
    assert abs(ev[0] - 1) < 1e-12
    assert abs(out["lambda"] - cc_lambda(5)) < 1e-12
    ls = out["limit_stencil"]
    assert abs(ls["center"] - 25 / 50) < 1e-12
    assert len(ls["edge"]) == 5 and len(ls["face"]) == 5
    assert all(abs(w - 4 / 50) < 1e-12 for w in ls["edge"])
    assert all(abs(w - 1 / 50) < 1e-12 for w in ls["face"])
    # The matrix file: rows sum to 1, and scipy reads it.
    m = read_mtx(mtx)
    assert len(m) == 11 and all(abs(sum(row) - 1) < 1e-14 for row in m)
    try:
        import numpy
        import scipy.io
    except ImportError:
        return
    s = scipy.io.mmread(str(mtx))
    dense = s.toarray() if hasattr(s, "toarray") else numpy.asarray(s)
    assert dense.shape == (11, 11)
    assert numpy.max(numpy.abs(dense - numpy.array(m))) == 0
    w = sorted(numpy.linalg.eigvals(dense), key=lambda z: -abs(z))
    assert abs(w[1] - cc_lambda(5)) < 1e-12


def test_analyze_complex_eigenvalues_are_pairs(run):
    out = json.loads(run("analyze", "--degree", 5, "--valence", 7, "--json", check=0).stdout)
    assert out["size"] == 1 + 7 * 6
    for z in out["eigenvalues"]:
        assert isinstance(z, (int, float)) or (isinstance(z, list) and len(z) == 2)


def test_analyze_even_degree_dual(run):
    out = json.loads(run("analyze", "--degree", 2, "--valence", 6, "--json", check=0).stdout)
    assert out["size"] == 6
    assert abs(out["lambda"] - (0.5 + math.cos(2 * math.pi / 6) / 4)) < 1e-13
    assert out["limit_stencil"]["center"] is None
    assert out["characteristic_map"]["check"] == "net" and out["characteristic_map"]["regular"] is True


def test_analyze_bounded_curvature_table(run):
    out = json.loads(run("analyze", "--degree", 7, "--valence", 5, "--ev-rule", "bounded-curvature", "--json", check=0).stdout)
    l2 = out["lambda"] ** 2
    assert abs(out["mu0"] - l2) < 6e-4 * l2 and abs(out["mu2"] - l2) < 6e-4 * l2
    assert abs(out["lambda"] - 0.584576) < 1e-6


def test_characteristic_map_files(run, tmp_path):
    svg, obj = tmp_path / "c.svg", tmp_path / "c.obj"
    run("analyze", "--degree", 5, "--valence", 6, "--characteristic-map", svg, check=0)
    run("analyze", "--degree", 5, "--valence", 6, "--characteristic-map", obj, check=0)
    text = svg.read_text()
    assert text.startswith("<svg") and "<polygon" in text
    lines = obj.read_text().splitlines()
    v = [l for l in lines if l.startswith("v ")]
    f = [l for l in lines if l.startswith("f ")]
    assert len(v) == 1 + 6 * 6
    assert len(f) == 6 * 4
    assert all(1 <= int(i) <= len(v) for l in f for i in l.split()[1:])


def test_tune_json_with_published_gamma(run):
    out = json.loads(run("tune", "--degree", 5, "--valence", 6, "--gamma", 0.5638, "--json", check=0).stdout)
    assert set(out) >= {"alpha", "beta", "gamma", "zeta", "lambda", "mu0", "mu2"}
    assert out["zeta"] is None
    assert abs(out["beta"] / 0.6048 - 1) < 3e-4
    assert abs(out["alpha"] / 15.560 - 1) < 1e-4
    assert out["gamma"] == 0.5638
    l2 = out["lambda"] ** 2
    assert abs(out["mu0"] - l2) < 1e-10 and abs(out["mu2"] - l2) < 1e-10


def test_tune_valence_three_has_zeta(run):
    out = json.loads(run("tune", "--degree", 5, "--valence", 3, "--gamma", 1.1003, "--json", check=0).stdout)
    assert out["alpha"] == pytest.approx(4 / 3)
    assert abs(out["zeta"] - 0.0813) < 1e-4
    assert abs(out["beta"] / 1.1370 - 1) < 3e-4


def test_refusals_leave_no_files(run, tmp_path):
    mtx = tmp_path / "x.mtx"
    p = run("analyze", "--degree", 5, "--valence", 5, "--rings", 1, "--matrix", mtx, check=3)
    assert "not invariant" in p.stderr
    assert not mtx.exists()
    p = run("analyze", "--degree", 3, "--valence", 5, "--characteristic-map", tmp_path / "c.png", check=2)
    assert ".svg" in p.stderr
    p = run("analyze", "--degree", 3, "--valence", 5, "--ev-rule", "nonsense", check=2)
    assert "unknown EV rule" in p.stderr
    p = run("tune", "--degree", 4, "--valence", 5, check=3)
    assert "odd degrees" in p.stderr
    run("tune", "--degree", 3, check=2)
    assert list(tmp_path.iterdir()) == []


def test_analyze_boundary_vertex(run, tmp_path):
    # Catmull-Clark with edge-only at a boundary vertex of 3 faces: the curve's 1, 1/2, 1/4 and
    # the interior block's lambda of valence 6 (the mirrored interior EV, docs/analysis.md).
    mtx = tmp_path / "b.mtx"
    out = json.loads(run("analyze", "--degree", 3, "--boundary", "edge-only", "--faces", 3, "--json",
                         "--matrix", mtx, check=0).stdout)
    assert out["faces"] == 3 and out["edges"] == 4 and out["boundary"] == "edge-only" and out["size"] == 8
    assert out["curve_eigenvalues"] == pytest.approx([1, 0.5, 0.25], abs=1e-13)
    assert out["lambda_interior"] == pytest.approx(cc_lambda(6), abs=1e-12)
    assert out["checks"]["outside_weight"] == 0 and out["checks"]["curve_coupling"] == 0
    m = read_mtx(mtx)
    assert len(m) == 8 and all(abs(sum(r) - 1) < 1e-14 for r in m)
    text = run("analyze", "--degree", 5, "--boundary", "edge-and-corner", "--faces", 1, check=0).stdout
    assert "boundary vertex of 1 face (2 edges), edge-and-corner" in text
    # Refusals: both kinds of vertex, --faces alone, a characteristic map, an even degree.
    run("analyze", "--degree", 3, "--valence", 5, "--boundary", "edge-only", "--faces", 2, check=2)
    run("analyze", "--degree", 3, "--faces", 2, check=2)
    run("analyze", "--degree", 3, check=2)
    p = run("analyze", "--degree", 3, "--boundary", "edge-only", "--faces", 2, "--characteristic-map",
            tmp_path / "c.svg", check=2)
    assert "interior" in p.stderr
    p = run("analyze", "--degree", 4, "--boundary", "edge-only", "--faces", 2, check=3)
    assert "odd degrees" in p.stderr
    assert list(tmp_path.iterdir()) == [mtx]
