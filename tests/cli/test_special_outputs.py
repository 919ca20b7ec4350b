"""Outputs that are not plain files, signals and limits during a write, and the messages of failed
writes (issue 26, items 2, 7 and 16): a character device or FIFO is written through and never
replaced, a symlink is followed and stays a link, a directory is refused; every signal that ends
the process removes the temporary; a file size limit is a write error naming the file."""
import os
import pathlib
import resource
import signal
import stat
import subprocess
import threading
import time

import pytest

from conftest import DATA
from test_outputs import big_mesh, temporaries

IO = 5


def nurbsub(exe, *args, preexec_fn=None, cwd=None, timeout=300):
    return subprocess.run([exe, *map(str, args)], capture_output=True, text=True, stdin=subprocess.DEVNULL,
                          preexec_fn=preexec_fn, cwd=cwd, timeout=timeout)


def make_char_device(path, major, minor):
    try:
        os.mknod(path, 0o666 | stat.S_IFCHR, os.makedev(major, minor))
    except PermissionError:
        pytest.skip(f"mknod of a character device is not permitted here (not root, or no CAP_MKNOD): {path}")


class FifoReader(threading.Thread):
    """Opens a FIFO for reading (which waits for its writer) and reads it to the end, or only the
    first `limit` bytes before closing it."""

    def __init__(self, path, limit=None):
        super().__init__(daemon=True)  # a writer that never opens the FIFO must not hang the tests
        self.path, self.limit, self.data = path, limit, b""

    def run(self):
        with open(self.path, "rb", buffering=0) as f:
            while self.limit is None or len(self.data) < self.limit:
                chunk = f.read(65536)
                if not chunk:
                    break
                self.data += chunk


def test_a_character_device_is_written_through_and_stays_a_device(exe, tmp_path):
    null = tmp_path / "mynull.obj"
    make_char_device(null, 1, 3)  # /dev/null's numbers
    p = nurbsub(exe, "subdivide", DATA / "cube.obj", "-o", null)
    assert p.returncode == 0, p.stderr
    assert stat.S_ISCHR(null.lstat().st_mode), "the device was replaced by a regular file"
    assert os.major(null.lstat().st_rdev) == 1 and os.minor(null.lstat().st_rdev) == 3
    assert sorted(q.name for q in tmp_path.iterdir()) == ["mynull.obj"]


@pytest.mark.parametrize("source, levels", [("cube.obj", 1), ("torus.off", 5)])
def test_a_full_device_is_a_write_error_naming_it(exe, tmp_path, source, levels):
    # /dev/full's numbers, made here: an error must leave a device alone, and not name another.
    # The small output fails when it is flushed, the large one (tens of MB) inside the writer.
    full = tmp_path / "full"
    make_char_device(full, 1, 7)
    p = nurbsub(exe, "subdivide", DATA / source, "-o", full, "--format", "obj", "--levels", levels, "--no-validate")
    assert p.returncode == IO, p.stderr
    assert f"cannot write {full}: No space left on device" in p.stderr, p.stderr
    assert stat.S_ISCHR(full.lstat().st_mode)
    assert sorted(q.name for q in tmp_path.iterdir()) == ["full"]


def test_a_fifo_is_written_through_to_its_reader(exe, tmp_path):
    fifo = tmp_path / "out.obj"
    os.mkfifo(fifo)
    reader = FifoReader(fifo)
    reader.start()
    p = nurbsub(exe, "subdivide", DATA / "tube.obj", "-o", fifo, "--levels", "2", timeout=120)
    reader.join(timeout=60)
    assert p.returncode == 0, p.stderr
    assert not reader.is_alive(), "the reader never saw the end of the output"
    assert stat.S_ISFIFO(fifo.lstat().st_mode), "the FIFO was replaced by a regular file"
    plain = tmp_path / "plain.obj"
    assert nurbsub(exe, "subdivide", DATA / "tube.obj", "-o", plain, "--levels", "2").returncode == 0
    assert reader.data == plain.read_bytes()
    assert temporaries(tmp_path) == []


def test_a_fifo_whose_reader_leaves_is_a_write_error_naming_it(exe, run, tmp_path):
    big = big_mesh(run, tmp_path)  # tens of MB as .obj: far more than the reader takes
    fifo = tmp_path / "out.obj"
    os.mkfifo(fifo)
    reader = FifoReader(fifo, limit=1000)
    reader.start()
    p = nurbsub(exe, "subdivide", big, "-o", fifo, "--no-validate", timeout=120)
    reader.join(timeout=60)
    assert p.returncode == IO, (p.returncode, p.stderr)
    assert f"cannot write {fifo}: Broken pipe" in p.stderr, p.stderr
    assert stat.S_ISFIFO(fifo.lstat().st_mode)
    assert temporaries(tmp_path) == []


def test_a_chain_of_symlinks_is_followed_and_stays_links(exe, tmp_path):
    target = tmp_path / "target.obj"
    target.write_text("old\n")
    os.chmod(target, 0o640)
    (tmp_path / "l1").symlink_to("target.obj")
    (tmp_path / "l2.obj").symlink_to(tmp_path / "l1")  # absolute, to a relative one
    p = nurbsub(exe, "subdivide", DATA / "cube.obj", "-o", tmp_path / "l2.obj")
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "l2.obj").is_symlink() and (tmp_path / "l1").is_symlink()
    assert os.readlink(tmp_path / "l2.obj") == str(tmp_path / "l1") and os.readlink(tmp_path / "l1") == "target.obj"
    plain = tmp_path / "plain.obj"
    assert nurbsub(exe, "subdivide", DATA / "cube.obj", "-o", plain).returncode == 0
    assert target.read_bytes() == plain.read_bytes()
    assert (target.stat().st_mode & 0o777) == 0o640
    assert temporaries(tmp_path) == []


def test_a_relative_symlink_into_another_folder_is_replaced_beside_its_target(exe, tmp_path):
    (tmp_path / "data").mkdir()
    (tmp_path / "links").mkdir()
    target = tmp_path / "data" / "result.obj"
    target.write_text("old\n")
    link = tmp_path / "links" / "result.obj"
    link.symlink_to("../data/result.obj")
    # Run from elsewhere, so that the link is resolved against its folder, not the working one.
    p = nurbsub(exe, "subdivide", DATA / "cube.obj", "-o", "links/result.obj", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert link.is_symlink() and os.readlink(link) == "../data/result.obj"
    assert target.read_text().startswith("v ")
    assert sorted(q.name for q in (tmp_path / "links").iterdir()) == ["result.obj"]
    assert sorted(q.name for q in (tmp_path / "data").iterdir()) == ["result.obj"]


def test_a_dangling_symlink_gets_its_target_made(exe, tmp_path):
    link = tmp_path / "new.obj"
    link.symlink_to("made.obj")
    assert nurbsub(exe, "subdivide", DATA / "cube.obj", "-o", link).returncode == 0
    assert link.is_symlink() and (tmp_path / "made.obj").read_text().startswith("v ")


def test_a_symlink_to_a_device_writes_the_device(exe, tmp_path):
    null = tmp_path / "null"
    make_char_device(null, 1, 3)
    (tmp_path / "out.obj").symlink_to("null")
    assert nurbsub(exe, "subdivide", DATA / "cube.obj", "-o", tmp_path / "out.obj").returncode == 0
    assert stat.S_ISCHR(null.lstat().st_mode) and (tmp_path / "out.obj").is_symlink()


@pytest.mark.parametrize("name, args", [("dir/", ["--format", "obj"]), ("dir", ["--format", "obj"]),
                                        ("dir.obj", []), ("link.obj", [])])
def test_a_directory_output_is_refused_as_a_directory(exe, tmp_path, name, args):
    folder = tmp_path / ("dir.obj" if name == "dir.obj" else "dir")
    folder.mkdir()
    (folder / "keep").write_text("mine\n")
    (tmp_path / "link.obj").symlink_to(folder.name)
    p = nurbsub(exe, "subdivide", DATA / "cube.obj", "-o", name, *args, cwd=tmp_path)
    assert p.returncode == IO, p.stderr
    assert f"cannot write {name}: it is a directory" in p.stderr, p.stderr
    assert "not empty" not in p.stderr
    assert sorted(q.name for q in folder.iterdir()) == ["keep"]
    assert "nurbsub: note:" not in p.stderr  # refused before the work


def test_a_directory_input_is_named_as_a_directory(exe, tmp_path):
    p = nurbsub(exe, "subdivide", tmp_path, "-o", tmp_path / "x.obj")
    assert p.returncode == IO, p.stderr
    assert f"cannot read {tmp_path}: it is a directory" in p.stderr
    assert "unknown input format" not in p.stderr


def no_core_dumps():
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))


# Every catchable signal whose default action ends the process, a sample of them: SIGQUIT (and
# SIGABRT) dump core by default, SIGPIPE is also what a closed pipe sends, SIGUSR1, SIGALRM,
# SIGXCPU (ulimit -t) and a real-time signal end it quietly. (SIGINT, SIGTERM and SIGHUP:
# test_outputs.py.)
SIGNALS = {"SIGQUIT": signal.SIGQUIT, "SIGPIPE": signal.SIGPIPE, "SIGUSR1": signal.SIGUSR1,
           "SIGALRM": signal.SIGALRM, "SIGXCPU": signal.SIGXCPU, "SIGABRT": signal.SIGABRT,
           "SIGRTMIN+3": signal.SIGRTMIN + 3}


@pytest.mark.parametrize("sig", SIGNALS.values(), ids=SIGNALS.keys())
def test_every_terminating_signal_removes_the_temporary(exe, run, tmp_path, sig):
    big = big_mesh(run, tmp_path)
    out = tmp_path / "out.obj"
    out.write_text("the user's earlier result\n")
    p = subprocess.Popen([exe, "subdivide", str(big), "-o", str(out), "--no-validate"], stdin=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, preexec_fn=no_core_dumps, cwd=tmp_path)
    deadline = time.monotonic() + 120
    while not temporaries(tmp_path) and p.poll() is None and time.monotonic() < deadline:
        time.sleep(0.002)
    assert temporaries(tmp_path), "the temporary never appeared: the job was too quick to interrupt"
    p.send_signal(sig)
    assert p.wait(timeout=60) == -sig  # it still dies by the signal
    assert temporaries(tmp_path) == []
    assert out.read_text() == "the user's earlier result\n"


@pytest.mark.parametrize("source, levels", [("grid-crease.obj", 1), ("torus.off", 4)])
def test_a_file_size_limit_is_a_write_error_naming_the_file(exe, tmp_path, source, levels):
    # `ulimit -f`: the kernel sends SIGXFSZ at the limit, which by default kills the process and
    # leaves the temporary. The torus at level 4 writes megabytes (the limit is crossed inside the
    # writer), the grid at level 1 less than the stream's buffer (crossed when it is flushed).
    out = tmp_path / "out.obj"
    out.write_text("old\n")

    def small_files():
        resource.setrlimit(resource.RLIMIT_FSIZE, (4096, 4096))
        no_core_dumps()

    p = nurbsub(exe, "subdivide", DATA / source, "-o", out, "--levels", levels, "--no-validate",
                preexec_fn=small_files)
    assert p.returncode == IO, (p.returncode, p.stderr)
    assert f"cannot write {out}: File too large" in p.stderr, p.stderr
    assert out.read_text() == "old\n"
    assert temporaries(tmp_path) == []


def test_a_result_refused_by_validation_leaves_a_fifo_reader_an_empty_output(exe, tmp_path):
    # Validation runs before anything goes to a FIFO (it cannot be taken back); the reader gets
    # the end of an empty output instead of waiting for a writer that never comes.
    flat = tmp_path / "flat.obj"
    lines = ["v 0 0 0" for _ in range(16)]
    lines += [f"f {j * 4 + i + 1} {j * 4 + i + 2} {j * 4 + i + 6} {j * 4 + i + 5}" for j in range(3) for i in range(3)]
    flat.write_text("\n".join(lines) + "\n")
    fifo = tmp_path / "out.obj"
    os.mkfifo(fifo)
    reader = FifoReader(fifo)
    reader.start()
    p = nurbsub(exe, "subdivide", flat, "-o", fifo, timeout=120)
    reader.join(timeout=30)
    assert p.returncode == 4 and "zero-area" in p.stderr, p.stderr
    assert not reader.is_alive() and reader.data == b""
