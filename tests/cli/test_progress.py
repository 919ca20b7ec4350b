"""Progress on stderr: shown over every phase (read, subdivide, validate, write) when stderr is a
terminal (here a pseudo-terminal from the pty module), and never when it is not."""
import os
import pty
import subprocess

import pytest

from conftest import DATA

# The progress text of each phase, in the order the phases run.
PHASES = ["reading ", "subdividing: level 1 of 2", "subdividing: level 2 of 2", "validating", "writing "]


def run_on_pty(exe, args):
    """Runs exe with stderr on a pseudo-terminal; returns (exit code, everything written there)."""
    master, slave = pty.openpty()
    try:
        p = subprocess.Popen([exe, *map(str, args)], stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                             stderr=slave)
    finally:
        os.close(slave)
    out = b""
    while True:
        try:
            chunk = os.read(master, 65536)
        except OSError:  # EIO: the child closed the terminal's last writer
            break
        if not chunk:
            break
        out += chunk
    os.close(master)
    return p.wait(timeout=300), out.decode(errors="replace")


@pytest.mark.parametrize("source, ext", [("tube.obj", "obj"), ("torus.off", "om"), ("surface-small.json", "ply")])
def test_progress_names_every_phase_on_a_terminal(exe, tmp_path, source, ext):
    out = tmp_path / f"out.{ext}"
    code, text = run_on_pty(exe, ["subdivide", DATA / source, "-o", out, "--levels", "2"])
    assert code == 0, text
    assert out.exists()
    where = [text.find(p) for p in PHASES]
    assert all(w >= 0 for w in where), (where, text)
    assert where == sorted(where), text  # in the order they run
    assert str(DATA / source) in text and str(out) in text  # reading and writing name their files
    # Each progress line is cleared before the next one, and the last before the program ends.
    assert text.count("\r\033[K") >= len(PHASES)
    assert text.rstrip("\r\n").endswith("\r\033[K")


def test_no_progress_when_stderr_is_not_a_terminal(run, tmp_path):
    p = run("subdivide", DATA / "tube.obj", "-o", tmp_path / "out.obj", "--levels", "2", check=0)
    for phase in PHASES:
        assert phase not in p.stderr
    assert "\r" not in p.stderr


def starts_a_line(text, at):
    """True when text[at] begins a line: the start, after a newline, or after the sequence that
    erases the progress line ("\\r\\033[K")."""
    return at == 0 or text[at - 1] == "\n" or text[:at].endswith("\r\033[K")


@pytest.mark.parametrize("args", [
    ["subdivide", DATA / "plain-grid.obj", "--levels", "2"],             # a note while "reading ..." shows
    ["subdivide", DATA / "cube.obj", "--levels", "2", "--timings"],      # a note, then the timings
    ["subdivide", DATA / "surface-small.json", "--levels", "12", "--max-points", "1000"],  # refused
    ["subdivide", DATA / "grid-crease.obj", "--degree", "2"],            # an input error after reading
])
def test_every_message_starts_on_a_line_of_its_own(exe, tmp_path, args):
    # The progress line ("reading FILE") has no newline; a note or an error written after it must
    # end it first, not run into it ("reading grid.objnurbsub: note: ...").
    code, text = run_on_pty(exe, [*args[:2], "-o", tmp_path / "out.obj", *args[2:]])
    starts = [m for m in range(len(text)) if text.startswith("nurbsub: ", m)] + \
             [m for m in range(len(text)) if text.startswith("total ", m)]
    assert starts, text
    for at in starts:
        assert starts_a_line(text, at), repr(text)
