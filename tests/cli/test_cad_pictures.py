"""STEP, IGES, SVG and PNG through the CLI. The pictures are checked with independent readers
(xml.etree for SVG; struct and zlib, and PIL when installed, for PNG); STEP and IGES round trips
against the JSON they came from, and bad files for their exit codes, messages and no output."""
import json
import re
import struct
import xml.etree.ElementTree as ET
import zlib

import pytest

from conftest import DATA, load_json

USAGE, INPUT = 2, 3
SVG = "{http://www.w3.org/2000/svg}"


def have_cad(run):
    return "STEP/IGES support" not in run("convert", DATA / "surface-small.json", "/dev/null/x.step").stderr


@pytest.fixture
def cad(run):
    if not have_cad(run):
        pytest.skip("built without OCCT")


@pytest.fixture
def png(run, tmp_path):
    p = run("convert", DATA / "surface-small.json", tmp_path / "probe.png")
    if "no PNG output" in p.stderr:
        pytest.skip("built without cairo")
    (tmp_path / "probe.png").unlink()


def png_facts(path):
    """Width, height and whether the image data decompresses to exactly its rows: read with
    struct and zlib from the PNG specification, not with the code that wrote it."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, width, height, depth, colour = 8, b"", None, None, None, None
    chunks = []
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        (crc,) = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])
        assert zlib.crc32(kind + body) & 0xFFFFFFFF == crc, kind
        chunks.append(kind)
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
        if kind == b"IDAT":
            idat += body
        pos += 12 + length
    assert chunks[0] == b"IHDR" and chunks[-1] == b"IEND"
    channels = {2: 3, 6: 4}[colour]
    raw = zlib.decompress(idat)
    assert depth == 8 and len(raw) == height * (1 + width * channels)
    try:
        from PIL import Image
        with Image.open(path) as im:
            im.verify()
        with Image.open(path) as im:
            assert im.size == (width, height)
            # Not blank: the faces are coloured.
            assert len(im.convert("RGB").getcolors(1 << 24)) > 20
    except ImportError:
        pass
    return width, height


def faces_of(model):
    nu, nv = len(model["points"]), len(model["points"][0])
    pu, pv = model["u"].get("periodic", False), model["v"].get("periodic", False)
    return (nu if pu else nu - 1) * (nv if pv else nv - 1)


# ---- STEP and IGES ----------------------------------------------------------------------------

@pytest.mark.parametrize("ext", [".step", ".stp", ".iges", ".igs"])
def test_convert_round_trips_a_surface_exactly(run, cad, tmp_path, ext):
    out, back = tmp_path / ("s" + ext), tmp_path / "back.json"
    p = run("convert", DATA / "surface-small.json", out, check=0)
    assert p.stdout == "" and p.stderr == ""  # OCCT's transfer statistics stay off the console
    text = out.read_text()
    if "st" in ext:
        assert text.startswith("ISO-10303-21;")
    else:  # IGES: 80-column records, the first of the start section (S in column 73)
        first = text.splitlines()[0]
        assert len(first) == 80 and first[72] == "S"
    p = run("convert", out, back, check=0)
    assert p.stdout == "" and p.stderr == ""
    src, res = load_json(DATA / "surface-small.json"), load_json(back)
    assert res["points"] == src["points"]
    assert res["u"]["knots"] == src["u"]["knots"] and res["v"]["knots"] == src["v"]["knots"]


def test_subdivide_to_step_equals_subdividing_through_json(run, cad, tmp_path):
    run("subdivide", DATA / "surface-small.json", "-o", tmp_path / "a.json", "--levels", "2", check=0)
    run("convert", DATA / "surface-small.json", tmp_path / "s.step", check=0)
    run("subdivide", tmp_path / "s.step", "-o", tmp_path / "b.json", "--levels", "2", check=0)
    run("subdivide", DATA / "surface-small.json", "-o", tmp_path / "c.step", "--levels", "2", check=0)
    run("convert", tmp_path / "c.step", tmp_path / "c.json", check=0)
    a, b, c = (load_json(tmp_path / n) for n in ("a.json", "b.json", "c.json"))
    assert a["points"] == b["points"] == c["points"]
    assert a["u"]["intervals"] == b["u"]["intervals"]


def test_rational_periodic_curve_through_iges_and_step(run, cad, tmp_path):
    for name in ("curve-rational-circle.json", "curve-periodic-quadratic.json"):
        for ext in (".igs", ".step"):
            out = tmp_path / (name + ext)
            run("convert", DATA / name, out, check=0)
            run("convert", out, tmp_path / "back.json", check=0)
            src, res = load_json(DATA / name), load_json(tmp_path / "back.json")
            assert [p[:2] for p in res["points"]] == src["points"] and all(p[2] == 0 for p in res["points"])
            assert res.get("weights") == src.get("weights")
            assert res.get("periodic", False) == src.get("periodic", False)
            if src.get("periodic"):
                assert res["intervals"] == src["intervals"]


def test_info_lists_the_entities_and_entity_selects(run, cad, tmp_path):
    step = tmp_path / "s.step"
    run("convert", DATA / "surface-small.json", step, check=0)
    out = run("info", step, check=0).stdout
    assert re.search(r"^file: .*s\.step \(STEP\), \d+ curve and surface entities$", out, re.M)
    surfaces = re.findall(r"^entity (\d+): #\d+ B_SPLINE_SURFACE_WITH_KNOTS: surface: u degree 3", out, re.M)
    assert len(surfaces) == 1
    assert re.search(r"^entity \d+: #\d+ LINE: refused: not a B-spline curve", out, re.M)
    assert "type: surface, grid 5 x 6 points" in out  # the only surface, described
    curve = re.search(r"^entity (\d+): #\d+ B_SPLINE_CURVE_WITH_KNOTS", out, re.M).group(1)
    assert "type: curve" in run("info", step, "--entity", curve, check=0).stdout
    run("convert", step, "--entity", curve, tmp_path / "edge.json", check=0)
    assert load_json(tmp_path / "edge.json")["type"] == "curve"
    line = re.search(r"^entity (\d+): #\d+ LINE", out, re.M).group(1)
    p = run("convert", step, "--entity", line, tmp_path / "line.json")
    assert p.returncode == INPUT and "s.step: entity " + line in p.stderr and "LINE" in p.stderr
    assert not (tmp_path / "line.json").exists()
    p = run("convert", step, "--entity", "999", tmp_path / "x.json")
    assert p.returncode == INPUT and "no entity 999" in p.stderr
    p = run("convert", DATA / "surface-small.json", "--entity", "1", tmp_path / "x.json")
    assert p.returncode == USAGE and "--entity" in p.stderr


def test_step_to_standard_output(run, cad):
    p = run("convert", DATA / "curve-cubic-nonuniform.json", "-", "--format", "step", check=0)
    assert p.stdout.startswith("ISO-10303-21;") and "B_SPLINE_CURVE_WITH_KNOTS" in p.stdout


def test_malformed_and_truncated_step_name_the_file_and_line_and_write_nothing(run, cad, tmp_path):
    run("convert", DATA / "surface-small.json", tmp_path / "good.step", check=0)
    text = (tmp_path / "good.step").read_text()
    (tmp_path / "cut.step").write_text(text[: len(text) // 2])
    (tmp_path / "ref.step").write_text(re.sub(r"B_SPLINE_SURFACE_WITH_KNOTS\('',3,3,\(\s*\(#\d+",
                                              "B_SPLINE_SURFACE_WITH_KNOTS('',3,3,((#9999", text))
    for name, where in (("cut.step", "Line "), ("ref.step", "#9999")):
        before = sorted(p.name for p in tmp_path.iterdir())
        p = run("subdivide", tmp_path / name, "-o", tmp_path / "out.json")
        assert p.returncode == INPUT, p.stderr
        assert name in p.stderr and where in p.stderr, p.stderr
        assert sorted(p.name for p in tmp_path.iterdir()) == before  # no output, no temporary
        # OCCT's own console output stays quiet: only our one error line.
        assert p.stdout == "" and len(p.stderr.strip().splitlines()) == 1, p.stderr


def test_four_dimensional_points_cannot_go_to_step(run, cad, tmp_path):
    src = load_json(DATA / "curve-cubic-nonuniform.json")
    src["points"] = [p + [1.0, 2.0] for p in src["points"]]
    (tmp_path / "c4.json").write_text(json.dumps(src))
    p = run("convert", tmp_path / "c4.json", tmp_path / "c4.step")
    assert p.returncode == INPUT and "at most 3" in p.stderr
    assert not (tmp_path / "c4.step").exists()


# ---- Pictures -------------------------------------------------------------------------------

def svg_shapes(path):
    root = ET.parse(path).getroot()  # well-formed XML, or this raises
    assert root.tag == SVG + "svg"
    faces = root.findall(f".//{SVG}polygon[@class='face']")
    isolines = root.findall(f".//{SVG}polyline[@class='isoline']")
    titles = [t.text for t in root.findall(f".//{SVG}text[@class='title']")]
    return faces, isolines, titles


def test_surface_levels_svg_side_by_side_with_isolines(run, tmp_path):
    out = tmp_path / "s.svg"
    run("subdivide", DATA / "surface-small.json", "-o", out, "--levels", "2", "--isolines", "4", check=0)
    faces, isolines, titles = svg_shapes(out)
    # Levels 0, 1, 2 of a 5 x 6 bicubic with 2 and 3 spans: 5x6, 7x9, 11x15 points.
    assert titles == ["level 0: 5 x 6 points", "level 1: 7 x 9 points", "level 2: 11 x 15 points"]
    assert len(faces) == 4 * 5 + 6 * 8 + 10 * 14
    assert len(isolines) == 3 * (4 + 4)
    # Clamped cubic ends are zero-length strips: red faces.
    assert any(f.get("fill") == "#e41a1c" for f in faces)


def test_mesh_levels_svg_and_png(run, png, tmp_path):
    svg, png = tmp_path / "m.svg", tmp_path / "m.png"
    run("subdivide", DATA / "grid-crease.obj", "-o", svg, "--levels", "1", check=0)
    faces, isolines, titles = svg_shapes(svg)
    assert titles[0] == "level 0: 8 x 7 points" and len(titles) == 2
    assert len(faces) == 7 * 6 + 11 * 10 and not isolines
    run("subdivide", DATA / "grid-crease.obj", "-o", png, "--levels", "1", "--png-width", "700", check=0)
    w, h = png_facts(png)
    assert w == 700 and 100 < h < 700


def test_convert_surface_to_png_plain(run, png, tmp_path):
    out = tmp_path / "s.png"
    run("convert", DATA / "surface-small.json", out, "--plain-faces", "--png-width", "300", check=0)
    assert png_facts(out)[0] == 300
    run("convert", DATA / "surface-small.json", tmp_path / "s.svg", "--plain-faces", check=0)
    faces, _, _ = svg_shapes(tmp_path / "s.svg")
    assert len(faces) == faces_of(load_json(DATA / "surface-small.json"))
    assert {f.get("fill") for f in faces} == {"#dcdcdc"}


def test_curve_levels_png(run, png, tmp_path):
    out = tmp_path / "c.png"
    run("subdivide", DATA / "curve-cubic-nonuniform.json", "-o", out, "--levels", "2", "--png-width", "500", check=0)
    assert png_facts(out)[0] == 500


def test_bad_png_width_is_refused_and_writes_nothing(run, tmp_path):
    p = run("subdivide", DATA / "curve-cubic-nonuniform.json", "-o", tmp_path / "c.png", "--png-width", "5")
    assert p.returncode == USAGE and "png-width" in p.stderr
    assert list(tmp_path.iterdir()) == []


def test_input_format_names_step_for_any_file_name(run, cad, tmp_path):
    run("convert", DATA / "surface-small.json", tmp_path / "s.step", check=0)
    odd = tmp_path / "s.txt"
    odd.write_bytes((tmp_path / "s.step").read_bytes())
    assert "B_SPLINE_SURFACE_WITH_KNOTS" in run("info", odd, "--input-format", "step", check=0).stdout
    run("convert", odd, "--input-format", "stp", tmp_path / "back.json", check=0)
    assert load_json(tmp_path / "back.json")["points"] == load_json(DATA / "surface-small.json")["points"]
