"""The catalogue of malformed inputs (tests/cli/invalid/catalogue.json): each gets the exit code of
its class and a message naming the file and what is wrong; the well-formed oddities (BOM, CRLF,
mixed line endings, OFF without header or with a comment before the counts) are accepted."""
import json
import pathlib

import pytest

HERE = pathlib.Path(__file__).resolve().parent / "invalid"
CASES = json.loads((HERE / "catalogue.json").read_text())


@pytest.mark.parametrize("case", CASES, ids=[c["file"] for c in CASES])
def test_catalogue(run, case):
    # `validate` reads the file as the main job does (a mesh as the grid surface it describes);
    # `info` describes any mesh, grid or not.
    # "args": options the case needs (the boundary rule of a refusal that is clamped's only).
    p = run("validate", HERE / case["file"], *case.get("args", []))
    assert p.returncode == case["exit"], p.stderr
    for w in case["words"]:
        assert w.lower() in p.stderr.lower(), f"'{w}' not in: {p.stderr}"
    if case["exit"] != 0:
        assert "internal error" not in p.stderr


def test_catalogue_is_large_enough():
    assert sum(1 for c in CASES if c["exit"] != 0) >= 30
