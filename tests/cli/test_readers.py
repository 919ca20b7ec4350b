"""What the readers refuse before anything else runs on the input: damaged .om connectivity,
non-finite numbers, unknown JSON keys, meshes the chosen degree cannot subdivide."""
import json
import pathlib
import struct
import subprocess
import time

import pytest

INVALID = pathlib.Path(__file__).resolve().parent / "invalid"
INPUT = 3

# A hang is a failure, not a stuck test run: every command must end within a second.
LIMIT = 1.0


def run_timed(exe, *args):
    start = time.monotonic()
    try:
        p = subprocess.run([exe, *map(str, args)], capture_output=True, text=True,
                           stdin=subprocess.DEVNULL, timeout=LIMIT)
    except subprocess.TimeoutExpired:
        pytest.fail(f"nurbsub {' '.join(map(str, args))} ran for more than {LIMIT} s")
    return p, time.monotonic() - start


@pytest.mark.parametrize("command", ["info", "validate", "subdivide", "convert"])
def test_damaged_om_connectivity_ends_fast_with_an_input_error(exe, tmp_path, command):
    src = INVALID / "om-hang.om"
    args = [command, src]
    if command == "subdivide":
        args += ["-o", tmp_path / "out.obj"]
    elif command == "convert":
        args += [tmp_path / "out.obj"]
    p, seconds = run_timed(exe, *args)
    assert p.returncode == INPUT, p.stderr
    assert "om-hang.om" in p.stderr and "connectivity" in p.stderr, p.stderr
    assert "internal error" not in p.stderr
    assert not any(tmp_path.iterdir())


def test_even_degree_with_a_valence_2_vertex_is_refused_up_front(run, tmp_path):
    # The cube of the catalogue's case without its knot comment: --degree 2 asks for the dual
    # scheme, which would make a 2-sided face at vertex 5 (line 9 once the comment is gone).
    src = tmp_path / "split-cube.obj"
    src.write_text("".join(l for l in (INVALID / "even-degree-valence-2.obj").read_text().splitlines(True)
                           if "nurbsub-knots" not in l))
    p = run("subdivide", src, "-o", tmp_path / "out.obj", "--degree", 2)
    assert p.returncode == INPUT, p.stderr
    assert f"{src}:9: vertex 5 has only 2 edges" in p.stderr, p.stderr
    assert "fewer than 3 sides" not in p.stderr
    assert not (tmp_path / "out.obj").exists()
    # Odd degree takes it.
    run("subdivide", src, "-o", tmp_path / "out.obj", "--degree", 3, check=0)


@pytest.mark.parametrize("name, where, words", [
    # A lone quad beside a cube: one quad from boundary to boundary.
    ("cube-and-quad.obj", "cube-and-quad.obj:10:", "only 1 quad across"),
    # A hexagon on the boundary, within the strip the default clamps.
    ("hexagon-boundary.obj", "hexagon-boundary.obj:32:", "face 10 has 6 sides and lies next to the boundary"),
])
def test_defaults_never_make_an_input_invalid(run, tmp_path, name, where, words):
    # No knot data: the refusal is about the mesh, never about intervals the user did not give
    # (clamped's refusals: edge-only, the default at odd degrees, takes these meshes).
    p = run("subdivide", INVALID / name, "-o", tmp_path / "out.obj", "--boundary", "clamped")
    assert p.returncode == INPUT, p.stderr
    error = p.stderr[p.stderr.index("error:"):]
    assert where in error and words in error, error
    assert "interval" not in error, error


def test_an_ev_near_the_boundary_is_refused_for_the_boundary_not_for_default_knots(run, tmp_path):
    p = run("subdivide", INVALID / "ev-near-boundary.obj", "-o", tmp_path / "out.obj", "--boundary", "clamped")
    assert p.returncode == INPUT, p.stderr
    assert "ev-near-boundary.obj:3: extraordinary vertex 0 (valence 5) is too close to the boundary" in p.stderr
    assert "clamped strip along the boundary" in p.stderr
    assert "a zero interval" not in p.stderr and "has interval" not in p.stderr, p.stderr


CUBE_PTS = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
CUBE_FACES = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]


def cube_with(bad, fmt):
    """The cube with vertex 2's y replaced by `bad` (a float), written in `fmt`, as bytes."""
    pts = [list(p) for p in CUBE_PTS]
    pts[2][1] = bad
    if fmt == "obj":
        return ("".join(f"v {x!r} {y!r} {z!r}\n" for x, y, z in pts) +
                "".join("f " + " ".join(str(v + 1) for v in f) + "\n" for f in CUBE_FACES)).encode()
    if fmt == "off":
        return ("OFF\n8 6 0\n" + "".join(f"{x!r} {y!r} {z!r}\n" for x, y, z in pts) +
                "".join("4 " + " ".join(map(str, f)) + "\n" for f in CUBE_FACES)).encode()
    if fmt == "json":
        text = json.dumps({"type": "mesh", "points": pts, "faces": CUBE_FACES})
        return text.replace("Infinity", "1e999").replace("NaN", "1e999").encode()
    head = ("ply\nformat {}\nelement vertex 8\nproperty double x\nproperty double y\n"
            "property double z\nelement face 6\nproperty list uchar int vertex_indices\nend_header\n")
    if fmt == "ply":
        return (head.format("ascii 1.0") + "".join(f"{x!r} {y!r} {z!r}\n" for x, y, z in pts) +
                "".join("4 " + " ".join(map(str, f)) + "\n" for f in CUBE_FACES)).encode()
    body = b"".join(struct.pack("<3d", *map(float, p)) for p in pts)
    body += b"".join(struct.pack("<B4i", 4, *f) for f in CUBE_FACES)
    return head.format("binary_little_endian 1.0").encode() + body


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -float("inf")])
@pytest.mark.parametrize("fmt, ext, where", [
    ("obj", "obj", ":3:"), ("off", "off", ":5:"), ("ply", "ply", ":12:"),
    ("plyb", "ply", ": vertex 2 "), ("json", "json", ": points[2][1]:")])
def test_every_reader_refuses_non_finite_coordinates(run, tmp_path, bad, fmt, ext, where):
    src = tmp_path / f"cube.{ext}"
    src.write_bytes(cube_with(bad, fmt))
    p = run("subdivide", src, "-o", tmp_path / "out.obj")
    assert p.returncode == INPUT, p.stderr
    assert f"{src}{where}" in p.stderr, p.stderr
    assert not (tmp_path / "out.obj").exists()
