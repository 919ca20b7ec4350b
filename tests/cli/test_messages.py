"""Messages that named the wrong thing or printed a number no one can read (issue 26, items 12, 14,
15 and 18): each says what was asked, in words."""
import os
import re
import subprocess

import pytest

from conftest import DATA

USAGE, INPUT = 2, 3


# Item 12: the valence and degree asked for, not the valence of another EV of the analysis'
# sector mesh (3).
@pytest.mark.parametrize("degree, why", [(17, "degree 17 is beyond the table"), (4, "it is for odd degrees")])
def test_analyze_names_the_asked_degree_and_valence(run, degree, why):
    p = run("analyze", "--degree", degree, "--valence", 5, "--ev-rule", "bounded-curvature", check=INPUT)
    assert f"degree {degree} at a vertex or face of valence 5" in p.stderr, p.stderr
    assert why in p.stderr and "odd degrees 3 .. 15" in p.stderr, p.stderr
    assert "valence 3" not in p.stderr


def test_analyze_within_the_table_still_works(run):
    p = run("analyze", "--degree", 5, "--valence", 5, "--ev-rule", "bounded-curvature", "--json", check=0)
    assert '"rule"' in p.stdout


# Item 14: every numeric option's range in words; no 310-digit DBL_MAX, no "0.000000".
RANGE_CASES = [
    (["tune", "--degree", "3", "--valence", "5", "--gamma", "-1"], "--gamma: must be a number greater than 0, got -1"),
    (["tune", "--degree", "3", "--valence", "5", "--gamma", "0"], "--gamma: must be a number greater than 0, got 0"),
    (["subdivide", "IN", "-o", "x.obj", "--max-points", "-5"], "--max-points: must be a number greater than 0, got -5"),
    (["subdivide", "IN", "-o", "x.obj", "--max-points", "1e400"], "--max-points: must be a number greater than 0"),
    (["subdivide", "IN", "-o", "x.obj", "--levels", "31"], "--levels: must be a whole number from 0 to 30, got 31"),
    (["subdivide", "IN", "-o", "x.obj", "--levels", "2.5"], "--levels: must be a whole number from 0 to 30, got 2.5"),
    (["subdivide", "IN", "-o", "x.obj", "--ratio", "1"], "--ratio: must be a number between 0 and 1"),
    (["subdivide", "IN", "-o", "x.obj", "--threads", "0"], "--threads: must be a whole number from 1 to 256"),
    (["subdivide", "IN", "-o", "x.obj", "--degree", "0"], "--degree: must be a whole number from 1 to"),
    (["subdivide", "IN", "-o", "x.svg", "--isolines", "-1"], "--isolines: must be a whole number from 0 to 1000"),
    (["subdivide", "IN", "-o", "x.png", "--png-width", "8"], "--png-width: must be a whole number from 16 to 16384"),
    (["subdivide", "IN", "-o", "x.obj", "--entity", "0"], "--entity: must be a whole number from 1 to"),
    (["evaluate", "IN", "-o", "x.obj", "--samples", "-5"], "--samples: must be a whole number from 2 to"),
    (["analyze", "--degree", "1", "--valence", "5"], "--degree: must be a whole number from 2 to"),
    (["analyze", "--degree", "3", "--valence", "2"], "--valence: must be a whole number from 3 to 64"),
    (["analyze", "--degree", "3", "--valence", "5", "--rings", "17"], "--rings: must be a whole number from 1 to 16"),
    (["tune", "--table", "--max-degree", "2"], "--max-degree: must be a whole number from 3 to 63"),
    (["tune", "--table", "--max-valence", "65"], "--max-valence: must be a whole number from 3 to 64"),
]


@pytest.mark.parametrize("args, words", RANGE_CASES,
                         ids=[w.split(":")[0] + "=" + a[a.index(w.split(":")[0]) + 1] for a, w in RANGE_CASES])
def test_range_errors_state_the_range_in_words(run, args, words):
    p = run(*[str(DATA / "cube.obj") if a == "IN" else a for a in args], check=USAGE)
    assert words in p.stderr, p.stderr
    assert not re.search(r"\d{20}", p.stderr) and "0.000000" not in p.stderr, p.stderr


# Item 15: standard input reads every format the message offers, the ones read by name (.om,
# STEP, IGES) through a temporary copy that names <stdin> in messages and is removed after.
def test_standard_input_reads_every_format_it_offers(exe, run, tmp_path):
    offered = run("info", "-", check=USAGE).stderr
    names = re.search(r"needs --format \(([^)]*)\)", offered).group(1).split(", ")
    assert "om" in names
    samples = {"json": DATA / "surface-small.json", "obj": DATA / "cube.obj", "off": DATA / "torus.off"}
    for name in ["om", "ply", "step", "iges"]:
        source = DATA / ("surface-small.json" if name in ("step", "iges") else "cube.obj")
        samples[name] = tmp_path / f"sample.{name}"
        p = run("convert", source, samples[name])
        if p.returncode != 0:
            assert name in ("step", "iges") and "OCCT" in p.stderr, p.stderr  # a build without OCCT
            names.remove(name)
    env = dict(os.environ, TMPDIR=str(tmp_path / "tmp"))
    (tmp_path / "tmp").mkdir()
    for name in names:
        with open(samples[name], "rb") as f:
            p = subprocess.run([exe, "info", "-", "--input-format", name], stdin=f, capture_output=True, env=env)
        assert p.returncode == 0, (name, p.stderr)
        by_name = run("info", samples[name], "--input-format", name, check=0).stdout
        assert p.stdout.decode().splitlines()[1:] == [l for l in by_name.splitlines()[1:] if not l.startswith("entity ")] \
            or name in ("step", "iges"), name
        assert p.stdout.decode().startswith("file: <stdin>")
    assert list((tmp_path / "tmp").iterdir()) == []


def test_a_damaged_om_on_standard_input_is_named_stdin(exe, tmp_path):
    env = dict(os.environ, TMPDIR=str(tmp_path))
    p = subprocess.run([exe, "info", "-", "--input-format", "om"], input=b"OMT garbage", capture_output=True, env=env)
    assert p.returncode == INPUT, p.stderr
    err = p.stderr.decode()
    assert "<stdin>" in err and "nurbsub-stdin-" not in err and str(tmp_path) not in err, err
    assert list(tmp_path.iterdir()) == []


# Item 18: what the default knots do at the sides of a grid without knot data.
def plain_copy(source, folder):
    """The mesh without its knot comment."""
    out = folder / ("plain-" + source.name)
    out.write_text("".join(l for l in source.read_text().splitlines(True) if "nurbsub-knots" not in l))
    return out


def test_a_closed_torus_without_knot_data_has_no_open_sides(run, tmp_path):
    torus = plain_copy(DATA / "torus.off", tmp_path)
    p = run("subdivide", torus, "-o", tmp_path / "t.obj", check=0)
    assert "clamped open sides" not in p.stderr and "periodic in u and v" in p.stderr, p.stderr
    info = run("info", torus, check=0).stdout
    assert "clamped open sides" not in info and "periodic in u and v" in info, info
    assert "u: degree 3, periodic" in info and "v: degree 3, periodic" in info  # what the note says is true


def test_a_grid_open_in_one_direction_says_which_sides_are_clamped(run, tmp_path):
    # The torus cut open along v: a tube, periodic in u, with two open boundaries.
    torus = plain_copy(DATA / "torus.off", tmp_path)
    lines = torus.read_text().splitlines()
    nv, nf = map(int, lines[1].split()[:2])
    verts, faces = lines[2:2 + nv], lines[2 + nv:2 + nv + nf]
    # Vertex i * 8 + j is node (i, j): drop the faces that wrap around j (7 -> 0).
    kept = [f for f in faces if not ({int(x) % 8 for x in f.split()[1:]} >= {0, 7})]
    assert len(kept) == nf - 16
    tube = tmp_path / "tube.off"
    tube.write_text("OFF\n%d %d 0\n" % (nv, len(kept)) + "\n".join(verts + kept) + "\n")
    # Clamped open sides are the grid path's: asked for (the default at degree 3 is edge-only).
    p = run("subdivide", tube, "-o", tmp_path / "t.obj", "--boundary", "clamped", check=0)
    info = run("info", tube, "--boundary", "clamped", check=0).stdout
    periodic = "u" if "u: degree 3, periodic" in info else "v"
    open_dir = "v" if periodic == "u" else "u"
    assert f"{open_dir}: degree 3, open, clamped" in info, info
    words = f"periodic in {periodic}, clamped open sides in {open_dir}"
    assert words in p.stderr and words in info, (p.stderr, info)
    # A plain open grid keeps the old words (under clamped, the grid path's).
    p = run("subdivide", DATA / "plain-grid.obj", "-o", tmp_path / "g.obj", "--boundary", "clamped", check=0)
    assert "clamped open sides" in p.stderr and "periodic" not in p.stderr
