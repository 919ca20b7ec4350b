"""The documentation's pictures, regenerated small by docs/figures/make-figures.py in a temporary
folder, are well-formed images: the SVG parses as XML with the shapes it should have, the PNGs
decode (PIL when installed, else struct and zlib) to the sizes their headers give."""
import os
import pathlib
import struct
import subprocess
import sys
import xml.etree.ElementTree as ET
import zlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "docs" / "figures" / "make-figures.py"
SVG = "{http://www.w3.org/2000/svg}"


@pytest.fixture(scope="module")
def figures(tmp_path_factory):
    exe = os.environ.get("NURBSUB_EXE")
    if not exe:
        pytest.fail("NURBSUB_EXE is not set (ctest sets it)")
    out = tmp_path_factory.mktemp("figures")
    probe = subprocess.run([exe, "convert", ROOT / "data" / "surface-small.json", out / "probe.png"],
                           capture_output=True, text=True, stdin=subprocess.DEVNULL, timeout=60)
    if "no PNG output" in probe.stderr:
        pytest.skip("built without cairo: the figures include PNG pictures")
    (out / "probe.png").unlink()
    p = subprocess.run([sys.executable, SCRIPT, "--exe", exe, "--out", out, "--small"], capture_output=True,
                       text=True, stdin=subprocess.DEVNULL, timeout=240)
    assert p.returncode == 0, p.stderr
    return out, p.stdout


def png_size(path):
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    pos, idat, header = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + length]
        assert zlib.crc32(kind + body) & 0xFFFFFFFF == struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])[0]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, colour = header[:4]
    channels = {0: 1, 2: 3, 4: 2, 6: 4}[colour]
    assert depth == 8 and len(zlib.decompress(idat)) == height * (1 + width * channels)
    try:
        from PIL import Image
        with Image.open(path) as im:
            im.load()
            assert im.size == (width, height)
    except ImportError:
        pass
    return width, height


def test_the_script_makes_every_picture(figures):
    out, _ = figures
    assert sorted(p.name for p in out.iterdir()) == ["boundary-rules.png", "convergence.png", "curve-levels.svg",
                                                     "grid-crease-levels.png", "quad-meshes-levels.png"]


def test_curve_levels_svg(figures):
    root = ET.parse(figures[0] / "curve-levels.svg").getroot()
    assert root.tag == SVG + "svg"
    assert len(root.findall(f".//{SVG}polyline")) == 3  # levels 0-2 in --small
    assert len(root.findall(f".//{SVG}path")) == 1       # the exact curve


def test_crease_levels_png(figures):
    w, h = png_size(figures[0] / "grid-crease-levels.png")
    assert w == 600 and h > 60


def test_convergence_png(figures):
    w, h = png_size(figures[0] / "convergence.png")
    assert w > 100 and h > 100


def test_quad_meshes_levels_png(figures):
    w, h = png_size(figures[0] / "quad-meshes-levels.png")
    assert w > 200 and h > 100


def test_boundary_rules_png(figures):
    w, h = png_size(figures[0] / "boundary-rules.png")
    assert w > 200 and h > 200


def test_the_commands_are_printed(figures):
    _, text = figures
    assert "nurbsub subdivide data/grid-crease.obj -o " in text
    assert "nurbsub subdivide data/curve-cubic-nonuniform.json -o " in text
    assert "quad-meshes-levels.png: 6 runs of the form nurbsub subdivide data/top-6.obj -o top-6-2.obj --levels 2" in text
    # Every degree's distances shrink from level to level.
    for line in text.splitlines():
        if line.strip().startswith("degree "):
            d = [float(x) for x in line.split(":")[1].split()]
            assert all(b < a for a, b in zip(d, d[1:])), line
    # The boundary rules' runs (each rule by --boundary, or by its OBJ line while the CLI has no
    # --boundary; the script refuses rules that give the same points), then the crease's levels.
    assert "boundary-rules.png: 6 runs, drawn with matplotlib:" in text
    for rule, line in [("clamped", "# nurbsub-boundary clamped"), ("edge-only", "t interpolateboundary 1/0/0 2"),
                       ("edge-and-corner", "t interpolateboundary 1/0/0 1")]:
        assert (f"nurbsub subdivide data/disc-5.obj -o disc-5-{rule}-2.obj --levels 2 --boundary {rule}\n" in text
                or f"nurbsub subdivide disc-5-{rule}.obj -o disc-5-{rule}-2.obj --levels 2 (disc-5-{rule}.obj: "
                   f"data/disc-5.obj and the line `{line}`)\n" in text), rule
    assert "nurbsub subdivide data/cube-crease.obj -o cube-crease-2.obj --levels 2 for K = 0..2" in text
