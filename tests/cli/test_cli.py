"""The CLI end to end: every subcommand, every format, and the error paths with their exit codes."""
import json
import pathlib

import pytest

from conftest import DATA, load_json

USAGE, INPUT, VALIDATION, IO, RESOURCE = 2, 3, 4, 5, 6


def grid_size(model):
    pts = model["points"]
    return len(pts), len(pts[0])


def test_subdivide_curve_json_doubles_the_spans(run, tmp_path):
    out = tmp_path / "c.json"
    run("subdivide", DATA / "curve-cubic-nonuniform.json", "-o", out, "--levels", "2", check=0)
    src, res = load_json(DATA / "curve-cubic-nonuniform.json"), load_json(out)
    # A clamped cubic with n + 1 points and s non-empty spans gets n + 1 + s new points per level.
    spans = sum(1 for a, b in zip(src["knots"], src["knots"][1:]) if b > a)
    assert len(res["points"]) == len(src["points"]) + spans + 2 * spans
    assert res["degree"] == 3 and len(res["knots"]) == len(res["points"]) + 4
    # Clamped stays clamped, end points stay put.
    assert res["points"][0] == src["points"][0]
    assert res["knots"][:4] == [src["knots"][0]] * 4


def test_subdivide_curve_svg_draws_every_level(run, tmp_path):
    out = tmp_path / "c.svg"
    run("subdivide", DATA / "curve-cubic-nonuniform.json", "-o", out, "--levels", "3", check=0)
    text = out.read_text()
    assert text.startswith("<?xml") or text.startswith("<svg")
    assert text.count("<polyline") == 4  # the control polygon of levels 0 to 3
    assert "<path" in text  # the exact curve


@pytest.mark.parametrize("sample", ["curve-periodic-quadratic.json", "curve-rational-circle.json"])
@pytest.mark.parametrize("policy", ["preserve", "grow", "filter"])
@pytest.mark.parametrize("variant", ["three-point", "two-point", "in-place", "two-stage"])
def test_subdivide_curve_options(run, tmp_path, sample, policy, variant):
    out = tmp_path / "c.json"
    run("subdivide", DATA / sample, "-o", out, "-m", policy, "--variant", variant, "--ratio", "0.3", check=0)
    assert len(load_json(out)["points"]) > len(load_json(DATA / sample)["points"])


def test_rational_circle_stays_a_circle(run, tmp_path):
    out = tmp_path / "circle.json"
    run("subdivide", DATA / "curve-rational-circle.json", "-o", out, "--levels", "3", check=0)
    samples = tmp_path / "circle.obj"
    run("evaluate", out, "-o", samples, "--samples", "401", check=0)
    for line in samples.read_text().splitlines():
        if line.startswith("v "):
            x, y, _ = map(float, line.split()[1:4])
            assert abs((x * x + y * y) ** 0.5 - 1.0) < 1e-13


@pytest.mark.parametrize("ext", ["json", "obj", "off", "om", "ply"])
def test_subdivide_surface_to_every_format(run, tmp_path, ext):
    out = tmp_path / f"s.{ext}"
    run("subdivide", DATA / "surface-small.json", "-o", out, check=0)
    assert out.stat().st_size > 0
    info = run("info", out, check=0).stdout
    assert "surface" in info


@pytest.mark.parametrize("ext", ["obj", "off", "om"])
def test_round_trip_through_mesh_formats_is_bit_exact(run, tmp_path, ext):
    first = tmp_path / "a.json"
    run("subdivide", DATA / "surface-small.json", "-o", first, check=0)
    mid, back = tmp_path / f"b.{ext}", tmp_path / "c.json"
    run("convert", first, mid, "--polygon-mesh", check=0)
    run("convert", mid, back, check=0)
    a, c = load_json(first), load_json(back)
    assert a["points"] == c["points"]
    for d in "uv":
        assert a[d]["degree"] == c[d]["degree"]
        assert a[d].get("intervals") == c[d].get("intervals")


def test_round_trip_through_obj_freeform_keeps_the_surface(run, tmp_path):
    mid, back = tmp_path / "f.obj", tmp_path / "f.json"
    run("convert", DATA / "surface-small.json", mid, "--freeform", check=0)
    assert "cstype" in mid.read_text()
    run("convert", mid, back, check=0)
    assert load_json(back)["points"] == load_json(DATA / "surface-small.json")["points"]


def test_info_names_degrees_ends_and_bounds(run):
    out = run("info", DATA / "surface-small.json", check=0).stdout
    assert "u: degree" in out and "v: degree" in out and "bounds:" in out and "clamped" in out


def test_validate_accepts_a_good_surface(run):
    out = run("validate", DATA / "surface-small.json", check=0).stdout
    assert "ok" in out


def test_evaluate_samples_the_surface(run, tmp_path):
    out = tmp_path / "e.obj"
    run("evaluate", DATA / "surface-small.json", "-o", out, "--samples", "7", "9", check=0)
    assert sum(1 for l in out.read_text().splitlines() if l.startswith("v ")) == 63


@pytest.mark.parametrize("ext", [".obj", ".off", ".om", ".ply"])
def test_written_mesh_is_the_same_validated_or_not_and_with_huge_pages(run, tmp_path, ext):
    # The validated mesh is written as it is; without validation the mesh is made for writing.
    # Memory advice must not change a byte.
    plain = tmp_path / ("plain" + ext)
    run("subdivide", DATA / "tube.obj", "-o", plain, "--no-validate", check=0)
    for i, extra in enumerate([[], ["--huge-pages"]]):
        out = tmp_path / (f"checked{i}" + ext)
        run(*extra, "subdivide", DATA / "tube.obj", "-o", out, check=0)
        assert out.read_bytes() == plain.read_bytes()
    after = tmp_path / ("after" + ext)
    run("subdivide", DATA / "tube.obj", "-o", after, "--huge-pages", check=0)
    assert after.read_bytes() == plain.read_bytes()


def test_threads_give_the_same_bytes(run, tmp_path):
    one, many = tmp_path / "one.om", tmp_path / "many.om"
    run("subdivide", DATA / "grid-crease.obj", "-o", one, "--levels", 3, check=0)
    run("subdivide", DATA / "grid-crease.obj", "-o", many, "--levels", 3, "--threads", 3, check=0)
    assert one.read_bytes() == many.read_bytes()
    assert run("subdivide", DATA / "grid-crease.obj", "-o", many, "--threads", 0).returncode == USAGE


def test_timings_are_printed_per_phase(run, tmp_path):
    p = run("subdivide", DATA / "surface-small.json", "-o", tmp_path / "t.obj", "--timings", check=0)
    for phase in ("read", "subdivide", "validate", "write", "total"):
        assert phase in p.stderr


# ---- error paths ---------------------------------------------------------------------------

def test_missing_input_is_an_io_error(run, tmp_path):
    p = run("subdivide", tmp_path / "nope.json", "-o", tmp_path / "x.json")
    assert p.returncode == IO and "nope.json" in p.stderr


def test_malformed_json_names_the_file_and_writes_nothing(run, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"type": "curve", "degree": 3, "knots": [0, 0, 0, 0, 1, 1, 1], "points": [[0, 0]]}')
    out = tmp_path / "out.json"
    p = run("subdivide", bad, "-o", out)
    assert p.returncode == INPUT and "bad.json" in p.stderr
    assert not out.exists()


def test_failed_job_leaves_an_existing_output_untouched(run, tmp_path):
    out = tmp_path / "out.json"
    out.write_text("previous")
    bad = tmp_path / "bad.json"
    bad.write_text("{ not json")
    assert run("subdivide", bad, "-o", out).returncode == INPUT
    assert out.read_text() == "previous"
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith("out.json")] == ["out.json"]


def test_unknown_output_extension_is_a_usage_error(run, tmp_path):
    p = run("subdivide", DATA / "surface-small.json", "-o", tmp_path / "x.xyz")
    assert p.returncode == USAGE and ".xyz" in p.stderr


def test_bad_option_values_are_usage_errors(run, tmp_path):
    for args in (["--levels", "-1"], ["--multiplicity", "sometimes"], ["--variant", "x"], ["--bogus"]):
        p = run("subdivide", DATA / "surface-small.json", "-o", tmp_path / "x.json", *args)
        assert p.returncode == USAGE, args
    p = run("subdivide", DATA / "surface-small.json", "-o", tmp_path / "x.json", "--ratio", "1.5")
    assert p.returncode in (USAGE, INPUT) and "ratio" in p.stderr


def test_overwriting_the_input_needs_force(run, tmp_path):
    f = tmp_path / "s.json"
    f.write_text((DATA / "surface-small.json").read_text())
    assert run("subdivide", f, "-o", f).returncode == USAGE
    run("subdivide", f, "-o", f, "--force", check=0)
    assert grid_size(load_json(f)) != grid_size(load_json(DATA / "surface-small.json"))


def test_resource_limit_refuses_before_allocating(run, tmp_path):
    p = run("subdivide", DATA / "surface-small.json", "-o", tmp_path / "x.json", "--levels", "3",
            "--max-points", "100")
    assert p.returncode == RESOURCE and "control points" in p.stderr
    p = run("subdivide", DATA / "surface-small.json", "-o", tmp_path / "x.json", "--levels", "25")
    assert p.returncode == RESOURCE and "available memory" in p.stderr


def test_curve_to_mesh_format_is_refused(run, tmp_path):
    p = run("subdivide", DATA / "curve-cubic-nonuniform.json", "-o", tmp_path / "c.off")
    assert p.returncode == USAGE


def test_no_subcommand_is_a_usage_error(run):
    assert run().returncode == USAGE


def test_failed_validation_exits_with_its_own_code(run, tmp_path):
    # A 4 x 4 grid whose middle quad is collapsed to a point: valid topology, zero area.
    lines = []
    for j in range(4):
        for i in range(4):
            x, y = (1.5, 1.5) if i in (1, 2) and j in (1, 2) else (i, j)
            lines.append(f"v {x} {y} 0")
    for j in range(3):
        for i in range(3):
            a = j * 4 + i + 1
            lines.append(f"f {a} {a + 1} {a + 5} {a + 4}")
    f = tmp_path / "collapsed.obj"
    f.write_text("\n".join(lines) + "\n")
    p = run("validate", f)
    assert p.returncode == VALIDATION and "zero-area" in p.stdout + p.stderr
