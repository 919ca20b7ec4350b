"""One colour map of knot-interval areas for every output (issue 26, item 19): the PLY writer's face
colours and the pictures' (.svg; .png is the same scene rendered) agree face for face, small
areas light and large ones dark, zero-length strips in one colour of their own."""
import collections
import re
import struct

import pytest

from conftest import DATA


def ply_faces(path):
    """(area, (r, g, b)) of each face of a PLY file written by nurbsub (ASCII or binary)."""
    data = path.read_bytes()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode().splitlines()
    vertices = next(int(l.split()[2]) for l in header if l.startswith("element vertex"))
    faces_n = next(int(l.split()[2]) for l in header if l.startswith("element face"))
    vertex_doubles = sum(1 for l in header[:header.index(next(l for l in header if l.startswith("element face")))]
                         if l.startswith("property double"))
    faces = []
    if "format ascii 1.0" in header:
        for line in data[end:].decode().splitlines()[vertices:]:
            t = line.split()
            n = int(t[0])
            faces.append((float(t[n + 1]), tuple(int(c) for c in t[n + 2:n + 5])))
        return faces
    at = end + vertices * 8 * vertex_doubles
    for _ in range(faces_n):
        n = data[at]
        at += 1 + 4 * n
        (area,) = struct.unpack_from("<d", data, at)
        faces.append((area, tuple(data[at + 8:at + 11])))
        at += 11
    return faces


def svg_face_colours(path):
    fills = re.findall(r'<polygon class="face" fill="#([0-9a-f]{6})"', path.read_text())
    return [tuple(int(f[i:i + 2], 16) for i in (0, 2, 4)) for f in fills]


def lightness(rgb):
    r, g, b = rgb
    return 0.2126 * r + 0.7152 * g + 0.0722 * b


@pytest.mark.parametrize("source, ply_args", [("grid-crease.obj", []), ("surface-small.json", []),
                                              ("grid-crease.obj", ["--ply-ascii"])])
def test_ply_and_picture_colours_agree_face_for_face(run, tmp_path, source, ply_args):
    ply, svg = tmp_path / "out.ply", tmp_path / "out.svg"
    run("subdivide", DATA / source, "-o", ply, "--levels", "0", *ply_args, check=0)
    run("subdivide", DATA / source, "-o", svg, "--levels", "0", check=0)
    faces = ply_faces(ply)
    # The same multiset of face colours: the picture draws the same faces, in depth order.
    assert collections.Counter(c for _, c in faces) == collections.Counter(svg_face_colours(svg))
    # One colour per area, and a larger area never lighter than a smaller one.
    by_area = {}
    for area, colour in faces:
        assert by_area.setdefault(area, colour) == colour
    nonzero = sorted(a for a in by_area if a > 0)
    assert len(nonzero) >= 2
    assert lightness(by_area[nonzero[0]]) > lightness(by_area[nonzero[-1]])  # light: small, dark: large
    assert all(lightness(by_area[a]) >= lightness(by_area[b]) - 1 for a, b in zip(nonzero, nonzero[1:]))
    if 0.0 in by_area:
        assert by_area[0.0] not in {by_area[a] for a in nonzero}


def test_the_zero_colour_is_the_same_in_both(run, tmp_path):
    ply, svg = tmp_path / "out.ply", tmp_path / "out.svg"
    run("subdivide", DATA / "grid-crease.obj", "-o", ply, "--levels", "0", check=0)
    run("subdivide", DATA / "grid-crease.obj", "-o", svg, "--levels", "0", check=0)
    zero = {c for a, c in ply_faces(ply) if a == 0}
    assert len(zero) == 1
    # The legend's swatch for a zero-length strip is the faces' zero colour.
    text = svg.read_text()
    legend = re.findall(r'<polygon class="legend" fill="#([0-9a-f]{6})"', text)
    assert "%02x%02x%02x" % next(iter(zero)) == legend[-1]
