"""What the readers refuse before anything else runs on the input: damaged .om connectivity,
non-finite numbers, unknown JSON keys, meshes the chosen degree cannot subdivide."""
import pathlib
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
