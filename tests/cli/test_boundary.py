"""--boundary (clamped, edge-only, edge-and-corner) end to end: the values accepted, a bad one
naming the choices, the note and `info` naming the rule in use (boundary_rule_of's), and the
path it decides for a grid without knot data (docs/cli.md, "Boundary rules")."""
import numpy as np
import pytest

from conftest import DATA


def read_obj_points(path):
    return np.array([[float(x) for x in line.split()[1:4]] for line in open(path) if line.startswith("v ")])

USAGE, INPUT = 2, 3
RULES = ["clamped", "edge-only", "edge-and-corner"]


@pytest.mark.parametrize("rule", RULES)
def test_every_rule_is_accepted(run, tmp_path, rule):
    p = run("subdivide", DATA / "plain-grid.obj", "-o", tmp_path / "out.obj", "--boundary", rule)
    assert p.returncode == 0, p.stderr
    assert f"boundary {rule} (" in p.stderr or f"the boundary rule {rule}: --boundary" in p.stderr, p.stderr


def test_a_bad_value_names_the_choices(run, tmp_path):
    p = run("subdivide", DATA / "plain-grid.obj", "-o", tmp_path / "out.obj", "--boundary", "edge")
    assert p.returncode == USAGE
    assert "--boundary" in p.stderr and all(r in p.stderr for r in RULES), p.stderr


def test_help_says_the_default(run):
    text = " ".join(run("subdivide", "--help").stdout.split())
    assert "--boundary" in text
    assert "default: the mesh's own, else edge-only for a mesh without knot data at an odd degree, else clamped" in text


def test_an_open_grid_takes_the_quad_path_under_edge_only_and_the_grid_path_clamped(run, tmp_path):
    src = DATA / "plain-grid.obj"
    p = run("subdivide", src, "-o", tmp_path / "e.obj", check=0)
    assert ("boundary edge-only (boundary edges infinitely sharp; the default; --boundary to change)"
            in p.stderr), p.stderr
    assert "through the quad-mesh path (a grid, but the grid path's open sides are clamped)" in p.stderr
    assert "path: quad-mesh" in run("info", src, check=0).stdout
    # The output carries quad-mesh knot data (per strip).
    assert "quad-mesh knot data" in run("info", tmp_path / "e.obj", check=0).stdout
    p = run("subdivide", src, "-o", tmp_path / "c.obj", "--boundary", "clamped", check=0)
    assert "clamped open sides (the boundary rule clamped: --boundary)" in p.stderr, p.stderr
    assert "quad-mesh path" not in p.stderr
    assert "path: grid" in run("info", src, "--boundary", "clamped", check=0).stdout
    # The grid path's output: a grid surface's knot data.
    out = run("info", tmp_path / "c.obj", check=0).stdout
    assert "knots: from the file\n" in out and "grid: node (0,0)" in out


def test_even_degree_defaults_to_clamped(run, tmp_path):
    # The even degrees' dual scheme takes closed meshes only: an open grid is clamped, the grid path.
    p = run("subdivide", DATA / "plain-grid.obj", "-o", tmp_path / "o.obj", "--degree", "4", check=0)
    assert "the boundary rule clamped: the default; --boundary to change" in p.stderr, p.stderr


def test_a_closed_grid_keeps_the_grid_path_under_any_rule(run):
    for rule in RULES:
        out = run("info", DATA / "torus.off", "--boundary", rule, check=0).stdout
        assert "path: grid" in out and "boundary rule: none needed (closed)" in out


def test_the_note_names_the_rule_of_a_mesh_that_is_not_a_grid(run, tmp_path):
    cup = DATA / "cup-5.obj"
    p = run("subdivide", cup, "-o", tmp_path / "a.obj", "--boundary", "clamped", check=0)
    assert ("boundary clamped (B-spline ends: interval 0 on the strip nearest the boundary; --boundary), "
            "through the quad-mesh path (not a grid)") in p.stderr, p.stderr
    info = run("info", cup, check=0).stdout
    assert "boundary rule: edge-only (boundary edges infinitely sharp; the default; --boundary to change)" in info
    assert "sharp features: none" in info
    info = run("info", cup, "--boundary", "edge-and-corner", check=0).stdout
    assert "boundary rule: edge-and-corner (" in info and "; --boundary)" in info


def test_a_boundary_ev_is_refused_under_clamped_only(run, tmp_path):
    ev = DATA.parent / "tests" / "cli" / "invalid" / "quad-ev-on-boundary.obj"
    p = run("subdivide", ev, "-o", tmp_path / "a.obj", "--boundary", "clamped")
    assert p.returncode == INPUT and "vertex 0 is extraordinary (4 edges) and on the boundary" in p.stderr
    # Under edge-only the pipeline lets it through: the level takes it.
    p = run("subdivide", ev, "-o", tmp_path / "b.obj", "--boundary", "edge-only")
    assert "vertex 0 is extraordinary (4 edges) and on the boundary" not in p.stderr


def test_commands_that_need_a_grid_surface_say_to_ask_for_clamped(run, tmp_path):
    p = run("evaluate", DATA / "plain-grid.obj", "-o", tmp_path / "s.obj")
    assert p.returncode == USAGE and "pass --boundary clamped" in p.stderr and "edge-only" in p.stderr
    run("evaluate", DATA / "plain-grid.obj", "-o", tmp_path / "s.obj", "--boundary", "clamped", check=0)
    run("convert", DATA / "plain-grid.obj", tmp_path / "s.step", "--boundary", "clamped", check=0)


def test_models_and_grid_knot_data_refuse_other_rules(run, tmp_path):
    p = run("subdivide", DATA / "surface-small.json", "-o", tmp_path / "s.json", "--boundary", "clamped")
    assert p.returncode == USAGE and "--boundary is for meshes" in p.stderr
    p = run("subdivide", DATA / "grid-crease.obj", "-o", tmp_path / "g.obj", "--boundary", "edge-only")
    assert p.returncode == USAGE and "grid surface's knot data" in p.stderr
    run("subdivide", DATA / "grid-crease.obj", "-o", tmp_path / "g.obj", "--boundary", "clamped", check=0)


def test_knots_stores_the_rule_in_use_with_quad_knot_data(run, tmp_path):
    # --set-interval on the cup writes quad-mesh knot data, which alone would mean clamped: the
    # rule in use (edge-only, the default) is stored with them.
    out = tmp_path / "cup.om"
    run("knots", DATA / "cup-5.obj", "-o", out, "--set-interval", "0", "1", "2", check=0)
    info = run("info", out, check=0).stdout
    assert "boundary rule: edge-only (boundary edges infinitely sharp; from the file)" in info, info


@pytest.mark.parametrize("ext", [".obj", ".off", ".ply", ".om", ".json"])
def test_one_level_at_a_time_through_a_file_is_two_at_once(run, tmp_path, ext):
    # The crease of sharpness 2.5 on the cube's top face: its output carries 1.5, the rule and the
    # degree, so level 2 from the file equals two levels at once, through every format.
    src = DATA / "cube-crease.obj"
    once = tmp_path / "once.obj"
    run("subdivide", src, "-o", once, "--levels", "2", check=0)
    step = tmp_path / ("step" + ext)
    run("subdivide", src, "-o", step, "--levels", "1", check=0)
    twice = tmp_path / "twice.obj"
    run("subdivide", step, "-o", twice, "--levels", "1", check=0)
    a, b = read_obj_points(once), read_obj_points(twice)
    assert a.shape == b.shape
    np.testing.assert_allclose(np.array(sorted(map(tuple, a))), np.array(sorted(map(tuple, b))), rtol=0, atol=1e-13)
    # And the crease mattered: without it the points differ.
    plain = tmp_path / "plain.obj"
    run("subdivide", DATA / "cube.obj", "-o", plain, "--levels", "2", check=0)
    assert np.abs(np.array(sorted(map(tuple, read_obj_points(plain)))) - np.array(sorted(map(tuple, a)))).max() > 1e-3


def test_the_three_rules_give_different_points(run, tmp_path):
    outs = {}
    for rule in ("clamped", "edge-only", "edge-and-corner"):
        out = tmp_path / f"{rule}.obj"
        run("subdivide", DATA / "disc-5.obj", "-o", out, "--levels", "1", "--boundary", rule, check=0)
        outs[rule] = read_obj_points(out)
    # Edge-only rounds the five corners that edge-and-corner keeps; clamped has other counts or points.
    assert outs["edge-only"].shape == outs["edge-and-corner"].shape
    assert np.abs(outs["edge-only"] - outs["edge-and-corner"]).max() > 1e-3
    c, e = outs["clamped"], outs["edge-and-corner"]
    assert c.shape != e.shape or np.abs(c - e).max() > 1e-6
