"""Output handling and input messages of the CLI: each test is one defect found by trying the tool
(issue 10), checked end to end through the executable."""
import json
import os
import pathlib
import resource
import signal
import subprocess
import time

import pytest

from conftest import DATA, load_json

USAGE, INPUT, IO = 2, 3, 5


def temporaries(folder):
    return sorted(p.name for p in pathlib.Path(folder).iterdir() if ".nurbsub-tmp-" in p.name)


def knot_comment(path):
    for line in pathlib.Path(path).read_text().splitlines():
        if line.startswith("# nurbsub-knots "):
            return json.loads(line[len("# nurbsub-knots "):])
    return None


def big_mesh(run, tmp_path):
    """A grid mesh large enough that writing it as text takes a while (about 1 M vertices out)."""
    big = tmp_path / "big.om"
    run("subdivide", DATA / "torus.off", "-o", big, "--levels", "4", "--no-validate", check=0)
    return big


def test_two_runs_writing_one_output_give_one_complete_result(exe, run, tmp_path):
    out = tmp_path / "out.ply"
    args = [exe, "subdivide", str(DATA / "grid-crease.obj"), "-o", str(out), "--levels", "3"]
    procs = [subprocess.Popen(args, stdin=subprocess.DEVNULL, stderr=subprocess.PIPE) for _ in range(3)]
    assert all(p.wait(timeout=300) == 0 for p in procs)
    single = tmp_path / "single.ply"
    run("subdivide", DATA / "grid-crease.obj", "-o", single, "--levels", "3", check=0)
    assert out.read_bytes() == single.read_bytes()
    assert temporaries(tmp_path) == []


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP])
def test_a_signal_leaves_no_temporary_and_the_old_output(exe, run, tmp_path, sig):
    big = big_mesh(run, tmp_path)
    out = tmp_path / "out.obj"
    out.write_text("the user's earlier result\n")
    p = subprocess.Popen([exe, "subdivide", str(big), "-o", str(out), "--no-validate"],
                         stdin=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 120
    while not temporaries(tmp_path) and p.poll() is None and time.monotonic() < deadline:
        time.sleep(0.002)
    assert temporaries(tmp_path), "the temporary never appeared: the job was too quick to interrupt"
    p.send_signal(sig)
    assert p.wait(timeout=60) == -sig
    assert temporaries(tmp_path) == []
    assert out.read_text() == "the user's earlier result\n"


@pytest.mark.parametrize("ext", ["obj", "om", "ply", "json"])
def test_a_result_that_fails_validation_replaces_nothing(run, tmp_path, ext):
    # Validation runs beside the writing; the output replaces the file only once it passed.
    flat = tmp_path / "flat.obj"
    lines = [f"v 0 0 0" for _ in range(16)]
    lines += [f"f {j * 4 + i + 1} {j * 4 + i + 2} {j * 4 + i + 6} {j * 4 + i + 5}" for j in range(3) for i in range(3)]
    flat.write_text("\n".join(lines) + "\n")
    out = tmp_path / f"out.{ext}"
    out.write_text("the user's earlier result\n")
    p = run("subdivide", flat, "-o", out)
    assert p.returncode == 4 and "zero-area" in p.stderr, p.stderr
    assert out.read_text() == "the user's earlier result\n"
    assert temporaries(tmp_path) == []
    assert run("subdivide", flat, "-o", tmp_path / f"new.{ext}").returncode == 4
    assert not (tmp_path / f"new.{ext}").exists()
    # To standard output nothing is written either: validation comes first there.
    p = run("subdivide", flat, "-o", "-", "--format", ext if ext != "om" else "obj")
    assert p.returncode == 4 and p.stdout == ""


def test_a_file_named_like_a_temporary_is_never_touched(run, tmp_path):
    out = tmp_path / "out.ply"
    for name in ["out.ply.tmp", "out.ply.nurbsub-tmp-", "out.ply~"]:
        (tmp_path / name).write_text("mine\n")
    run("subdivide", DATA / "grid-crease.obj", "-o", out, check=0)
    for name in ["out.ply.tmp", "out.ply.nurbsub-tmp-", "out.ply~"]:
        assert (tmp_path / name).read_text() == "mine\n"


def test_the_output_keeps_its_permission_bits(run, tmp_path):
    out = tmp_path / "out.obj"
    out.write_text("old\n")
    os.chmod(out, 0o640)
    run("subdivide", DATA / "grid-crease.obj", "-o", out, check=0)
    assert (out.stat().st_mode & 0o777) == 0o640


def test_disk_full_names_the_file_and_leaves_nothing(exe, tmp_path):
    out = tmp_path / "out.obj"
    out.write_text("old\n")

    def small_disk():
        # Writes past 64 KiB fail with EFBIG, as on a full disk (SIGXFSZ ignored, as the shell would).
        resource.setrlimit(resource.RLIMIT_FSIZE, (65536, 65536))
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)

    p = subprocess.run([exe, "subdivide", str(DATA / "grid-crease.obj"), "-o", str(out), "--levels", "3"],
                       capture_output=True, text=True, stdin=subprocess.DEVNULL, preexec_fn=small_disk)
    assert p.returncode == IO, p.stderr
    assert str(out) in p.stderr and "too large" in p.stderr.lower()
    assert out.read_text() == "old\n"
    assert temporaries(tmp_path) == []


@pytest.mark.parametrize("ext", ["ply", "om", "svg", "json", "off"])
def test_evaluate_a_curve_writes_what_the_extension_names_or_refuses(run, tmp_path, ext):
    out = tmp_path / f"c.{ext}"
    p = run("evaluate", DATA / "curve-cubic-nonuniform.json", "-o", out, check=USAGE)
    assert ".obj" in p.stderr
    assert not out.exists()


def test_evaluate_samples_count_points_for_curves_and_surfaces(run, tmp_path):
    curve = tmp_path / "c.obj"
    run("evaluate", DATA / "curve-cubic-nonuniform.json", "-o", curve, "--samples", "17", check=0)
    assert sum(1 for l in curve.read_text().splitlines() if l.startswith("v ")) == 17
    surf = tmp_path / "s.obj"
    run("evaluate", DATA / "surface-small.json", "-o", surf, "--samples", "7", "5", check=0)
    assert sum(1 for l in surf.read_text().splitlines() if l.startswith("v ")) == 35
    run("evaluate", DATA / "curve-cubic-nonuniform.json", "-o", curve, "--samples", "5", "5", check=USAGE)


@pytest.mark.parametrize("ext", ["off", "ply", "om"])
def test_a_curve_cannot_be_a_mesh_and_the_message_lists_what_can_hold_it(run, tmp_path, ext):
    p = run("convert", DATA / "curve-cubic-nonuniform.json", tmp_path / f"c.{ext}", check=USAGE)
    assert ".json" in p.stderr and ".svg" in p.stderr


def test_models_to_obj_are_free_form_and_polygon_mesh_is_explicit(run, tmp_path):
    curve = tmp_path / "c.obj"
    run("subdivide", DATA / "curve-cubic-nonuniform.json", "-o", curve, check=0)
    assert "cstype bspline" in curve.read_text()
    surf = tmp_path / "s.obj"
    run("subdivide", DATA / "surface-small.json", "-o", surf, check=0)
    assert "cstype bspline" in surf.read_text() and "\nf " not in surf.read_text()
    net = tmp_path / "net.obj"
    run("subdivide", DATA / "surface-small.json", "-o", net, "--polygon-mesh", check=0)
    assert "cstype" not in net.read_text() and "\nf " in net.read_text()
    p = run("subdivide", DATA / "curve-cubic-nonuniform.json", "-o", curve, "--polygon-mesh", check=USAGE)
    assert "--polygon-mesh" in p.stderr
    mesh = tmp_path / "m.obj"
    run("subdivide", DATA / "grid-crease.obj", "-o", mesh, "--freeform", check=0)
    assert "cstype bspline" in mesh.read_text()


def test_standard_input_and_output(exe, run, tmp_path):
    text = (DATA / "surface-small.json").read_text()
    p = subprocess.run([exe, "subdivide", "-", "-o", "-", "--format", "json"], input=text,
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    ref = tmp_path / "ref.json"
    run("subdivide", DATA / "surface-small.json", "-o", ref, check=0)
    assert json.loads(p.stdout) == load_json(ref)
    p = subprocess.run([exe, "convert", "-", "-", "--input-format", "obj", "--format", "ply"],
                       input=(DATA / "grid-crease.obj").read_bytes(), capture_output=True)
    assert p.returncode == 0 and p.stdout.startswith(b"ply\n")
    p = run("convert", DATA / "grid-crease.obj", "-", check=USAGE)
    assert "--format" in p.stderr


def test_obj_line_continuation_and_cr_only_line_endings(run, tmp_path):
    src = (DATA / "grid-crease.obj").read_text()
    continued = "".join(l.replace(" ", " \\\n", 1) + "\n" if l.startswith("f ") else l + "\n"
                        for l in src.splitlines())
    variants = {"continued.obj": continued, "cr.obj": src.replace("\n", "\r")}
    ref = tmp_path / "ref.json"
    run("subdivide", DATA / "grid-crease.obj", "-o", ref, check=0)
    for name, text in variants.items():
        path = tmp_path / name
        path.write_bytes(text.encode())
        out = tmp_path / (name + ".json")
        run("subdivide", path, "-o", out, check=0)
        assert load_json(out) == load_json(ref), name


@pytest.mark.parametrize("content, words", [
    (b"ply\nformat ascii 1.0\nelement vertex 0\nend_header\n", "looks like a PLY file"),
    (b"OFF BINARY\n\x00\x00\x00\x04", "binary OFF"),
    (b'{"type": "curve"}', "looks like a JSON document"),
])
def test_a_file_that_is_plainly_another_format_is_named(run, tmp_path, content, words):
    path = tmp_path / "mixed.obj"
    path.write_bytes(content)
    p = run("info", path, check=INPUT)
    assert words in p.stderr and str(path) in p.stderr


def test_binary_off_named_off_is_named_too(run, tmp_path):
    path = tmp_path / "b.off"
    path.write_bytes(b"OFF BINARY\n\x00\x00\x00\x04\x00\x00\x00\x01")
    assert "binary OFF" in run("info", path, check=INPUT).stderr


def test_defaults_are_announced_and_degree_on_knot_data_is_refused(run, tmp_path):
    p = run("subdivide", DATA / "plain-grid.obj", "-o", tmp_path / "a.obj", check=0)
    assert "no knot data" in p.stderr and "degree 3" in p.stderr
    p = run("subdivide", DATA / "grid-crease.obj", "-o", tmp_path / "b.obj", "--degree", "5", check=USAGE)
    assert "--degree" in p.stderr and "knot data" in p.stderr
    p = run("subdivide", DATA / "surface-small.json", "-o", tmp_path / "c.json", "--degree", "5", check=USAGE)
    assert "--degree" in p.stderr


def test_info_says_where_the_knots_came_from_and_how_the_grid_lies(run):
    own = run("info", DATA / "grid-crease.obj", check=0).stdout
    assert "knots: from the file" in own
    assert "node (0,0) is vertex 0" in own and "u runs from it to vertex" in own
    assert "0.40000000000000002" not in own
    # Its grid surface under the boundary rule clamped (the default at degree 3 is edge-only,
    # which the quad-mesh path takes).
    plain = run("info", DATA / "plain-grid.obj", "--boundary", "clamped", check=0).stdout
    assert "defaults: uniform intervals, degree 3 x 3" in plain
    assert "valences:" in plain


def test_info_numbers_are_shortest_round_trip(run, tmp_path):
    model = load_json(DATA / "surface-small.json")
    path = tmp_path / "s.json"
    path.write_text(json.dumps(model))
    out = run("info", path, check=0).stdout
    assert "000000000" not in out and "999999999" not in out


def test_a_mistyped_subcommand_is_named(run):
    p = run("subdivde", DATA / "grid-crease.obj", check=USAGE)
    assert "unknown subcommand 'subdivde'" in p.stderr and "subdivide" in p.stderr


def test_validate_says_open_as_expected(run):
    out = run("validate", DATA / "grid-crease.obj", check=0).stdout
    assert "closed: open, as expected" in out
    out = run("validate", DATA / "torus.off", check=0).stdout
    assert "closed: closed, as expected" in out


def test_knots_from_the_original_reattach_after_an_edit(run, tmp_path):
    """An editor that drops the comment, moves the points and triangulates the quads (as MeshLab
    does): the knot data comes back from the original, the edited points stay."""
    original = DATA / "grid-crease.obj"
    lines = original.read_text().splitlines()
    edited = []
    for l in lines:
        if l.startswith("v "):
            x, y, z = map(float, l.split()[1:4])
            edited.append(f"v {x} {y} {z + 1.0}")
        elif l.startswith("f "):
            a, b, c, d = l.split()[1:5]
            edited += [f"f {a} {b} {c}", f"f {a} {c} {d}"]
    path = tmp_path / "edited.obj"
    path.write_text("\n".join(edited) + "\n")
    out = tmp_path / "restored.obj"
    run("knots", path, "--from", original, "-o", out, check=0)
    assert knot_comment(out) == knot_comment(original)
    restored = [l for l in out.read_text().splitlines() if l.startswith("v ")]
    assert [list(map(float, l.split()[1:])) for l in restored] == \
           [list(map(float, l.split()[1:])) for l in edited if l.startswith("v ")]
    other = tmp_path / "other.obj"
    other.write_text("\n".join(edited) + "\nv 9 9 9\n")
    p = run("knots", other, "--from", original, "-o", tmp_path / "x.obj", check=INPUT)
    assert "not the same mesh" in p.stderr



def test_knots_set_interval_names_a_strip_by_one_edge(run, tmp_path):
    out = tmp_path / "set.obj"
    before = knot_comment(DATA / "grid-crease.obj")
    # Vertices 14 and 21 are grid nodes (2, 0) and (3, 0): an inner u strip. (Zeroing the strip
    # next to a clamped end would make a knot of multiplicity d + 2 there, which is refused.)
    run("knots", DATA / "grid-crease.obj", "-o", out, "--set-interval", "14", "21", "0", check=0)
    p = run("knots", DATA / "grid-crease.obj", "-o", out, "--set-interval", "7", "14", "0", check=INPUT)
    assert "multiplicity" in p.stderr
    after = knot_comment(out)
    changed = [(d, i) for d in "uv" for i, (a, b) in
               enumerate(zip(before[d]["intervals"], after[d]["intervals"])) if a != b]
    assert len(changed) == 1 and after[changed[0][0]]["intervals"][changed[0][1]] == 0.0
    run("knots", DATA / "grid-crease.obj", "-o", out, "--set-interval", "0", "50", "1", check=USAGE)
    run("knots", DATA / "grid-crease.obj", "-o", out, "--set-interval", "0", "1", "-1", check=USAGE)


def test_ply_quality_and_colour_show_the_knot_areas_in_meshlab(run, tmp_path):
    import pymeshlab
    out = tmp_path / "areas.ply"
    run("subdivide", DATA / "grid-crease.obj", "-o", out, check=0)
    obj = tmp_path / "areas.obj"
    run("convert", out, obj, check=0)
    k = knot_comment(obj)
    m = 1  # cubic: the edge from point i to i + 1 carries interval i + m + 1
    nu, nv = k["points"]
    hu = k["u"]["intervals"][m + 1: m + nu]
    hv = k["v"]["intervals"][m + 1: m + nv]
    areas = sorted(a * b for a in hu for b in hv)
    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(str(out))
    mesh = ms.current_mesh()
    quality = sorted(mesh.face_scalar_array())
    assert quality == sorted(a for a in areas for _ in range(2))  # MeshLab splits each quad in two
    colours = mesh.face_color_matrix()
    zero = [i for i, q in enumerate(mesh.face_scalar_array()) if q == 0]
    red = (0xe4 / 255, 0x1a / 255, 0x1c / 255)  # zero-length strips (area_colour.hpp, docs/formats-mesh.md)
    assert zero and all(tuple(colours[i][:3]) == pytest.approx(red, abs=1e-6) for i in zero)
    assert len({tuple(c) for c in colours}) > 3
