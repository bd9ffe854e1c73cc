"""Faults, run against the real engine (build/bin/vanedem), as a sweep of runs would meet them.

What is promised is in docs/robustness.md: a run's output appears under its final name only
when the run has finished (it is written as it goes to NAME.partial and renamed); SIGINT and
SIGTERM stop a run with a message and exit 128+signal after saving a checkpoint beside it,
NAME.checkpoint, from which `--resume` continues (tests/python/test_resume.py checks the
continuation bit for bit); an output place that cannot be written, or a disk that fills, gives a
message and leaves every finished file as it was; a blow-up stops with exit 3 and names the step,
the bead and its state; the same experiment gives the same datasets, bit for bit.

Every run here is small (tens to a few hundred beads, milliseconds of simulated time).
The module is skipped if the engine has not been built. The disk tests mount small tmpfs
file systems, so they need root (and mount permission) and are skipped otherwise.
"""
import hashlib
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
# VANEDEM_ENGINE=path runs these tests against another build (e.g. build-asan/bin/vanedem).
ENGINE = Path(os.environ.get("VANEDEM_ENGINE", REPO / "build" / "bin" / "vanedem"))

if not (ENGINE.is_file() and os.access(ENGINE, os.X_OK)):
    pytest.skip(f"{ENGINE} is not built (make engine)", allow_module_level=True)

h5py = pytest.importorskip("h5py")
np = pytest.importorskip("numpy")

# A run of about half a second to a second on one core: long enough to be killed mid-run, with
# snapshots so that writing the output takes a measurable time too. No `extends`: every other
# key takes the engine's defaults (the paper's values), so the test does not depend on
# experiments/.
LONG_RUN = """\
[particles]
count = 300
[run]
duration = 0.03
[output]
snapshot_interval = 1e-4
"""

SHORT_RUN = """\
[particles]
count = 60
[run]
duration = 0.004
[output]
snapshot_interval = 5e-4
"""

POLL = 0.0005  # s


def write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


def start(experiment: Path, output: Path, *extra: str, **kwargs) -> subprocess.Popen:
    return subprocess.Popen([str(ENGINE), "run", str(experiment), "-o", str(output), "--quiet", *extra],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kwargs)


def run(experiment: Path, output: Path, *extra: str, timeout: float = 60) -> subprocess.CompletedProcess:
    return subprocess.run([str(ENGINE), "run", str(experiment), "-o", str(output), "--quiet", *extra],
                          capture_output=True, text=True, timeout=timeout)


def part_files(output: Path) -> list:
    """What an unfinished run leaves beside its output: NAME.partial, NAME.checkpoint (and the
    checkpoint's temporary NAME.checkpoint.tmp if killed while writing one)."""
    return sorted(output.parent.glob(output.name + ".part*")) + sorted(output.parent.glob(output.name + ".checkpoint*"))


def wait_for(predicate, proc: subprocess.Popen, timeout: float = 30) -> bool:
    """Polls until predicate() is true (True) or the process has ended (False)."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return True
        if proc.poll() is not None:
            return False
        time.sleep(POLL)
    raise AssertionError("timed out waiting")


def is_finished_run(path: Path) -> bool:
    """A file that the figure scripts would take for a finished run."""
    with h5py.File(path, "r") as f:
        return "end_reason" in f.attrs and "series" in f and f["series/time"].shape[0] > 0


def sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def assert_killed_cleanly(proc: subprocess.Popen, output: Path, old_digest: str = None) -> bool:
    """After a SIGKILL: either the run had finished (exit 0, a complete file under the final
    name) or nothing is under the final name (or the previous finished file, unchanged), and at
    most the unfinished file (and its checkpoint) is left. Returns whether the kill landed mid-run."""
    rc = proc.wait(timeout=30)
    proc.communicate()
    if rc == 0:
        assert is_finished_run(output)
        assert part_files(output) == []
        return False
    assert rc == -signal.SIGKILL, rc
    renamed = output.exists() and (old_digest is None or sha256(output) != old_digest)
    if renamed:  # killed after the rename, while syncing the directory or writing OUT.xmf
        assert is_finished_run(output), "a killed run left a partial file under the final name"
        assert not (output.parent / (output.name + ".partial")).exists()
        return False
    if old_digest is None:
        assert not output.exists(), "a killed run left a file under the final name"
    else:
        assert sha256(output) == old_digest, "a killed run changed the finished file it was replacing"
    left = {p.name for p in part_files(output)}
    assert left <= {f"{output.name}.partial", f"{output.name}.checkpoint", f"{output.name}.checkpoint.tmp"}, left
    # nothing else in the folder looks like a run (make's targets are *.h5)
    others = [p.name for p in output.parent.glob("*.h5") if p != output]
    assert others == [], others
    return True


@pytest.fixture(scope="module")
def long_experiment(tmp_path_factory) -> Path:
    return write(tmp_path_factory.mktemp("exp") / "long.toml", LONG_RUN)


# ---- SIGKILL -------------------------------------------------------------------------------

def test_sigkill_at_start_leaves_no_output(tmp_path, long_experiment):
    out = tmp_path / "run.h5"
    proc = start(long_experiment, out)
    proc.kill()
    assert assert_killed_cleanly(proc, out)


def test_sigkill_once_the_temporary_file_exists(tmp_path, long_experiment):
    out = tmp_path / "run.h5"
    proc = start(long_experiment, out)
    assert wait_for(lambda: part_files(out) != [], proc)
    proc.kill()
    assert assert_killed_cleanly(proc, out)
    assert part_files(out) != []  # the .partial file is what a SIGKILL leaves


def test_sigkill_mid_run_keeps_the_previous_finished_file(tmp_path, long_experiment):
    """Rerunning into the path of a finished run and being killed loses nothing: the finished
    file stays as it was until the new run has finished."""
    out = tmp_path / "run.h5"
    short = write(tmp_path / "short.toml", SHORT_RUN)
    r = run(short, out)
    assert r.returncode == 0, r.stderr
    before = sha256(out)
    proc = start(long_experiment, out)
    assert wait_for(lambda: part_files(out) != [], proc)
    time.sleep(0.15)
    proc.kill()
    assert assert_killed_cleanly(proc, out, old_digest=before)
    assert is_finished_run(out)


def test_sigkill_while_the_output_is_written(tmp_path, long_experiment):
    """The output is written to the .partial file as the run goes; a kill while it grows leaves
    that file and nothing under the final name."""
    landed = 0
    for attempt in range(3):
        out = tmp_path / f"run{attempt}.h5"
        proc = start(long_experiment, out)
        assert wait_for(lambda: part_files(out) != [], proc)
        part = part_files(out)[0]
        initial = part.stat().st_size

        def growing():
            try:
                return part.stat().st_size > initial
            except FileNotFoundError:  # renamed: the run finished
                return False

        if wait_for(growing, proc):
            proc.kill()
        if assert_killed_cleanly(proc, out):
            landed += 1
            break
    if landed == 0:
        pytest.skip("the output was written too fast to be caught while growing (3 tries)")


@pytest.mark.parametrize("fraction", [0.1, 0.3, 0.5, 0.7, 0.9, 1.1])
def test_sigkill_at_any_moment(tmp_path, long_experiment, fraction):
    """Kills at moments spread over a run's life (fractions of its measured wall time): whatever
    the moment, the final name holds a finished run or nothing."""
    duration = _measured_duration(long_experiment, tmp_path)
    out = tmp_path / "run.h5"
    proc = start(long_experiment, out)
    time.sleep(fraction * duration)
    proc.kill()
    assert_killed_cleanly(proc, out)


_durations = {}


def _measured_duration(experiment: Path, tmp: Path) -> float:
    if experiment not in _durations:
        t0 = time.monotonic()
        r = run(experiment, tmp / "measure.h5")
        assert r.returncode == 0, r.stderr
        _durations[experiment] = time.monotonic() - t0
        (tmp / "measure.h5").unlink()
    return _durations[experiment]


# ---- SIGINT, SIGTERM -----------------------------------------------------------------------

@pytest.mark.parametrize("sig, word", [(signal.SIGINT, "interrupted (SIGINT)"),
                                       (signal.SIGTERM, "terminated (SIGTERM)")])
def test_signal_stops_the_run_cleanly(tmp_path, long_experiment, sig, word):
    """The run stops within a step, saves a checkpoint, says so and how to resume, and exits
    128+signal; the unfinished file and the checkpoint stay, and --resume finishes the run."""
    out = tmp_path / "run.h5"
    proc = start(long_experiment, out)
    assert wait_for(lambda: part_files(out) != [], proc)
    time.sleep(0.1)  # into the time loop (the handlers are installed right after the file is created)
    t0 = time.monotonic()
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=30)
    assert time.monotonic() - t0 < 2.0, "the run did not stop promptly"
    assert proc.returncode == 128 + sig, (proc.returncode, err)
    assert word in err and "checkpoint saved" in err and f"--resume {out}.partial" in err, err
    assert re.search(r"step \d+", err), err
    assert err.strip().count("\n") == 0, err
    assert not out.exists()
    assert {p.name for p in part_files(out)} == {"run.h5.partial", "run.h5.checkpoint"}
    r = subprocess.run([str(ENGINE), "run", "--resume", f"{out}.partial", "--quiet"], capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert is_finished_run(out) and part_files(out) == []


def test_second_sigint_is_still_clean(tmp_path, long_experiment):
    """Ctrl-C pressed twice: the handler stays installed (one checkpoint, exit 130)."""
    out = tmp_path / "run.h5"
    proc = start(long_experiment, out)
    assert wait_for(lambda: part_files(out) != [], proc)
    time.sleep(0.1)
    proc.send_signal(signal.SIGINT)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 130, (proc.returncode, err)
    assert not out.exists() and {p.name for p in part_files(out)} == {"run.h5.partial", "run.h5.checkpoint"}


# ---- where the output goes -----------------------------------------------------------------

def test_missing_output_directory(tmp_path):
    exp = write(tmp_path / "short.toml", SHORT_RUN)
    out = tmp_path / "no" / "such" / "dir" / "run.h5"
    r = run(exp, out)
    assert r.returncode == 2, r.stderr
    assert str(out.parent) in r.stderr and "does not exist" in r.stderr, r.stderr
    assert r.stderr.count("\n") == 1, r.stderr
    assert not (tmp_path / "no").exists()


def _mount_tmpfs(directory: Path, options: str) -> bool:
    if os.geteuid() != 0 or shutil.which("mount") is None:
        return False
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(directory)],
                       capture_output=True, text=True)
    return r.returncode == 0


def _umount(directory: Path) -> None:
    subprocess.run(["umount", str(directory)], capture_output=True)


@pytest.fixture
def unwritable_dir(tmp_path):
    """A directory the engine cannot create a file in: mode 0555 for a normal user; for root
    (who ignores file modes) a read-only tmpfs."""
    d = tmp_path / "readonly"
    d.mkdir()
    if os.geteuid() != 0:
        d.chmod(0o555)
        yield d
        d.chmod(0o755)
        return
    if not _mount_tmpfs(d, "ro,size=64k"):
        pytest.skip("running as root and cannot mount a read-only tmpfs (mount not permitted)")
    try:
        yield d
    finally:
        _umount(d)


def test_unwritable_output_directory(tmp_path, unwritable_dir, long_experiment):
    out = unwritable_dir / "run.h5"
    t0 = time.monotonic()
    r = run(long_experiment, out)
    elapsed = time.monotonic() - t0
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert str(out) in r.stderr and "cannot create the output file" in r.stderr, r.stderr
    assert re.search(r"Read-only file system|Permission denied", r.stderr), r.stderr  # why
    assert r.stderr.count("\n") == 1, r.stderr
    assert elapsed < 0.5 * _measured_duration(long_experiment, tmp_path), "refused only after the run"
    assert list(unwritable_dir.iterdir()) == []


def test_output_path_is_a_directory(tmp_path):
    """-o names an existing directory: the run cannot be renamed into place; it fails with a
    message naming the path, non-zero, and leaves no temporary file (the directory untouched)."""
    exp = write(tmp_path / "short.toml", SHORT_RUN)
    out = tmp_path / "taken.h5"
    out.mkdir()
    (out / "inside").write_text("keep")
    r = run(exp, out)
    assert r.returncode != 0
    assert str(out) in r.stderr, r.stderr
    assert part_files(out) == []
    assert out.is_dir() and (out / "inside").read_text() == "keep"


@pytest.fixture
def small_disk(tmp_path):
    d = tmp_path / "disk"
    d.mkdir()
    if not _mount_tmpfs(d, "size=200k"):
        pytest.skip("cannot mount a small tmpfs to fill (needs root and mount permission)")
    try:
        yield d
    finally:
        _umount(d)


def test_full_disk(tmp_path, small_disk, long_experiment):
    """The output (several MB) does not fit in 200 kB: a clear message, non-zero exit, no file
    under the final name, no unfinished file (there is no checkpoint yet to continue it from:
    test_resume.py covers a full disk after one), and the finished run already on the disk
    intact."""
    short = write(tmp_path / "short.toml", SHORT_RUN)
    finished = small_disk / "finished.h5"
    r = run(short, finished)
    assert r.returncode == 0, r.stderr
    before = sha256(finished)
    out = small_disk / "run.h5"
    r = run(long_experiment, out)
    assert r.returncode == 1, (r.returncode, r.stderr)  # an exit, not a crash (HDF5 at exit)
    assert str(out) in r.stderr and "No space left on device" in r.stderr, r.stderr
    assert r.stderr.strip().count("\n") == 0, r.stderr  # one line
    assert not out.exists()
    assert part_files(out) == []
    assert sha256(finished) == before and is_finished_run(finished)


def test_disk_already_full(tmp_path, small_disk):
    """Not even the temporary file can be written."""
    fd = os.open(small_disk / "filler", os.O_WRONLY | os.O_CREAT)
    try:
        while True:
            os.write(fd, b"\0" * 4096)
    except OSError:
        pass
    finally:
        os.close(fd)
    exp = write(tmp_path / "short.toml", SHORT_RUN)
    out = small_disk / "run.h5"
    r = run(exp, out)
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert str(out) in r.stderr and "No space left on device" in r.stderr, r.stderr
    assert r.stderr.strip().count("\n") == 0, r.stderr
    assert not out.exists() and part_files(out) == []


# ---- determinism ---------------------------------------------------------------------------

TIMING_ATTRIBUTES = {"wall_time", "cpu_time"}


def _contents(path: Path):
    """Every dataset (dtype, shape, bytes) and every attribute but the timings (wall_time and
    cpu_time, which measure the machine, not the run), by name."""
    items = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                data = obj[()]
                items["/" + name] = (str(obj.dtype), obj.shape, np.asarray(data).tobytes())
            for key, value in obj.attrs.items():
                items[f"/{name}@{key}"] = repr(value)
        for key, value in f.attrs.items():
            if key not in TIMING_ATTRIBUTES:
                items["@" + key] = value.tobytes() if isinstance(value, np.ndarray) else repr(value)
        f.visititems(visit)
    return items


def test_same_experiment_twice_gives_identical_datasets(tmp_path):
    exp = write(tmp_path / "det.toml", SHORT_RUN.replace("count = 60", "count = 150")
                .replace("duration = 0.004", "duration = 0.01"))
    a, b = tmp_path / "a.h5", tmp_path / "b.h5"
    for out in (a, b):
        r = run(exp, out)
        assert r.returncode == 0, r.stderr
    ca, cb = _contents(a), _contents(b)
    assert sorted(ca) == sorted(cb)
    datasets = [k for k in ca if not k.startswith("@") and "@" not in k]
    assert "/series/E_trans" in datasets and "/snapshots/position" in datasets
    differing = [k for k in ca if ca[k] != cb[k]]
    assert differing == [], differing
    with h5py.File(a, "r") as f:
        assert f["series/W_vane"][-1] > 0  # something happened


# ---- blow-up -------------------------------------------------------------------------------

STATE = (r"position \([^)]*\) m, velocity \([^)]*\) m/s, spin \([^)]*\) rad/s")


def _assert_blow_up(r: subprocess.CompletedProcess, out: Path, beads: range):
    assert r.returncode == 3, (r.returncode, r.stderr)
    m = re.search(r"blew up at step (\d+) \(t = [^)]+ s\): bead (\d+)", r.stderr)
    assert m, r.stderr
    assert int(m.group(1)) > 0 and int(m.group(2)) in beads, r.stderr
    assert re.search(STATE, r.stderr), r.stderr
    assert not out.exists() and part_files(out) == []


def test_blow_up_head_on_collision_too_fast_for_the_step(tmp_path):
    """Two beads meeting at 500 m/s: each step moves one by 1.3 mm, more than the 25 % of R
    (0.75 mm) of overlap at which the engine declares a blow-up."""
    write(tmp_path / "fast.csv", "x,y,z,vx\n0.10,0.01,0.02,0\n0.12,0.01,0.02,-500\n")
    exp = write(tmp_path / "fast.toml", '[particles]\nfile = "fast.csv"\n[gravity]\ng = [0, 0, 0]\n'
                '[vane]\nrpm = 0\n[run]\nduration = 0.001\n')
    out = tmp_path / "run.h5"
    r = run(exp, out)
    _assert_blow_up(r, out, range(2))
    assert "overlaps bead" in r.stderr, r.stderr


def test_blow_up_unstable_step_over_damped_contact(tmp_path):
    """restitution = 1e-12 makes the contact nearly critically damped: its damped contact time
    tc, and so the accepted dt = tc/10, grow far beyond the stable step of the undamped spring
    (2/omega0), and the explicit scheme diverges within a few steps."""
    exp = write(tmp_path / "unstable.toml", "[particles]\ncount = 100\n[contact]\nrestitution = 1e-12\n"
                "[run]\nduration = 0.01\ndt_fraction = 0.1\n")
    out = tmp_path / "run.h5"
    r = run(exp, out)
    _assert_blow_up(r, out, range(100))


# ---- make after a SIGKILL mid-sweep --------------------------------------------------------

SWEEP_MAKEFILE = """\
# A three-run sweep with the recipe shape of figures/sweeps.py: the engine writes the target.
ENGINE := {engine}
RUNS := runs/seed1.h5 runs/seed2.h5 runs/seed3.h5
all: $(RUNS)
runs/seed%.h5: exp.toml
\t@mkdir -p $(@D)
\t$(ENGINE) run exp.toml --set particles.seed=$* -o '$@' --quiet
"""


def test_make_redoes_the_run_killed_mid_sweep(tmp_path):
    if shutil.which("make") is None:
        pytest.skip("no make")
    write(tmp_path / "exp.toml", LONG_RUN)
    write(tmp_path / "Makefile", SWEEP_MAKEFILE.format(engine=ENGINE))
    runs = tmp_path / "runs"
    first, second, third = (runs / f"seed{k}.h5" for k in (1, 2, 3))
    make = subprocess.Popen(["make", "-s", "-j1"], cwd=tmp_path, start_new_session=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert wait_for(lambda: part_files(second) != [], make, timeout=60), make.communicate()
        time.sleep(0.1)
    finally:
        os.killpg(make.pid, signal.SIGKILL)  # make and the engine, as a crash or the OOM killer would
    make.communicate()
    assert is_finished_run(first)
    assert not second.exists() and not third.exists()
    assert part_files(second) != []  # what SIGKILL leaves; make does not take it for the target
    stamp = first.stat().st_mtime_ns
    # make knows the sweep is not done, and would redo exactly the runs without their file
    assert subprocess.run(["make", "-q"], cwd=tmp_path).returncode == 1
    plan = subprocess.run(["make", "-n"], cwd=tmp_path, capture_output=True, text=True).stdout
    assert "seed2.h5" in plan and "seed3.h5" in plan and "seed1.h5" not in plan, plan
    done = subprocess.run(["make", "-s", "-j1"], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert all(is_finished_run(p) for p in (first, second, third))
    assert first.stat().st_mtime_ns == stamp, "the finished run was redone"
    assert subprocess.run(["make", "-q"], cwd=tmp_path).returncode == 0


def test_sweep_rules_write_the_target_through_the_engine():
    """The miniature sweep above mirrors the real rules: the generated recipe gives the engine
    the target itself as -o (so the engine's .partial-and-rename is what protects make)."""
    sys.path.insert(0, str(REPO / "figures"))
    try:
        import sweeps
        from catalog import FIGURES
    except Exception as e:  # the figures' modules are another part of the project
        pytest.skip(f"figures/sweeps.py not importable: {e}")
    text = sweeps.make_fragment("fig08", FIGURES)
    engine_lines = [line for line in text.splitlines() if "build/bin/vanedem run" in line]
    assert engine_lines
    for line in engine_lines:
        assert re.search(r"-o '?\$@'?( |$)", line), line
