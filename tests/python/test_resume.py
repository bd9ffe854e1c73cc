"""Long runs that lose nothing (docs/robustness.md, "Checkpoints and resume"), against the real
engine: a run stopped at any moment by SIGKILL, SIGTERM, SIGUSR1 or a full disk, and continued with
`vanedem run --resume OUT.h5.partial` (once or several times), ends with a file whose every
dataset is bit-identical to the same experiment's uninterrupted run, and whose attributes are too
but for the timings (wall_time, cpu_time). The uninterrupted run is the reference: the engine is
deterministic for a given thread count (test_faults.py::test_same_experiment_twice_...), so any
difference is the resume's. A checkpoint of another engine, another experiment or another thread
count, or a damaged one, is refused with one line. A running file is readable (HDF5 SWMR).

Every run is small (300 beads, about a second); the checkpoint interval is tiny so that a run
writes several.
"""
import os
import re
import shutil
import signal
import struct
import subprocess
import sys
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
ENGINE = Path(os.environ.get("VANEDEM_ENGINE", REPO / "build" / "bin" / "vanedem"))
if not (ENGINE.is_file() and os.access(ENGINE, os.X_OK)):
    pytest.skip(f"{ENGINE} is not built (make engine)", allow_module_level=True)
h5py = pytest.importorskip("h5py")
np = pytest.importorskip("numpy")

EXPERIMENT = """\
[particles]
count = 300
[run]
duration = 0.03
[output]
snapshot_interval = 5e-4
checkpoint_interval = 0.05
flush_interval = 0.01
"""
TIMING_ATTRIBUTES = {"wall_time", "cpu_time"}
POLL = 0.001  # s


# Threads that wait sleep rather than spin (OpenMP's passive policy): on a machine whose cores are
# busy, spinning threads of a two-thread run slow each other down many times over. The results
# do not depend on it (the sums are in a fixed order).
ENV = dict(os.environ, OMP_WAIT_POLICY="PASSIVE")


def start(*args, **kwargs) -> subprocess.Popen:
    return subprocess.Popen([str(ENGINE), "run", *map(str, args), "--quiet"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=ENV, **kwargs)


def run(*args, timeout: float = 120) -> subprocess.CompletedProcess:
    return subprocess.run([str(ENGINE), "run", *map(str, args), "--quiet"], capture_output=True, text=True,
                          timeout=timeout, env=ENV)


def resume(out: Path, *extra) -> subprocess.CompletedProcess:
    return run("--resume", f"{out}.partial", *extra)


def partial(out: Path) -> Path:
    return out.with_name(out.name + ".partial")


def checkpoint(out: Path) -> Path:
    return out.with_name(out.name + ".checkpoint")


def wait_for(predicate, proc: subprocess.Popen, timeout: float = 60) -> bool:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return True
        if proc.poll() is not None:
            return False
        time.sleep(POLL)
    raise AssertionError("timed out waiting")


def checkpoint_steps(out: Path):
    """The step count in the checkpoint's header (its layout: engine/checkpoint.hpp), or None."""
    try:
        body = parse_checkpoint(checkpoint(out).read_bytes())[0]
    except (FileNotFoundError, ValueError, struct.error):
        return None
    return body["steps"]


# The checkpoint's format, read independently of the engine: "VDEMCKP1", the body's length, the
# body (texts as a length and bytes, then int64 threads, int64 steps, float64 time, the state),
# and the FNV-1a 64-bit hash of the body.
def fnv1a64(data: bytes) -> int:
    h = 14695981039346656037
    for byte in data:
        h = ((h ^ byte) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


TEXTS = ("engine_version", "source_revision", "experiment_file", "experiment_toml", "overrides")


def parse_checkpoint(data: bytes):
    if data[:8] != b"VDEMCKP1":
        raise ValueError("magic")
    (length,) = struct.unpack_from("<Q", data, 8)
    body = data[16:16 + length]
    if len(body) != length:
        raise ValueError("truncated")
    fields, at = {}, 0
    for name in TEXTS:
        (n,) = struct.unpack_from("<Q", body, at)
        fields[name] = body[at + 8:at + 8 + n].decode()
        at += 8 + n
    fields["threads"], fields["steps"] = struct.unpack_from("<qq", body, at)
    (fields["time"],) = struct.unpack_from("<d", body, at + 16)
    return fields, body[at + 24:]


def build_checkpoint(fields: dict, state: bytes) -> bytes:
    body = b"".join(struct.pack("<Q", len(fields[n].encode())) + fields[n].encode() for n in TEXTS)
    body += struct.pack("<qqd", fields["threads"], fields["steps"], fields["time"]) + state
    return b"VDEMCKP1" + struct.pack("<Q", len(body)) + body + struct.pack("<Q", fnv1a64(body))


def contents(path: Path) -> dict:
    """Every dataset (dtype, shape, bytes: NaNs compare by their bits) and every attribute but
    the timings, by name."""
    items = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                items["/" + name] = (str(obj.dtype), obj.shape, np.asarray(obj[()]).tobytes())
            for key, value in obj.attrs.items():
                items[f"/{name}@{key}"] = repr(value)
        for key, value in f.attrs.items():
            if key not in TIMING_ATTRIBUTES:
                items["@" + key] = value.tobytes() if isinstance(value, np.ndarray) else repr(value)
        f.visititems(visit)
    return items


def assert_identical(a: Path, b: Path, path_given_otherwise: bool = False):
    """path_given_otherwise: the experiment file was named by another path (the attribute
    experiment_file holds the path as given)."""
    ca, cb = contents(a), contents(b)
    if path_given_otherwise:
        assert ca.pop("@experiment_file") != cb.pop("@experiment_file")
    assert sorted(ca) == sorted(cb), set(ca) ^ set(cb)
    assert "/snapshots/position" in ca and "/series/E_trans" in ca and "/exit/time" in ca
    differing = [k for k in ca if ca[k] != cb[k]]
    assert differing == [], differing


@pytest.fixture(scope="module")
def experiment(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("exp") / "resume.toml"
    path.write_text(EXPERIMENT)
    return path


@pytest.fixture(scope="module")
def reference(experiment, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("reference") / "reference.h5"
    r = run(experiment, "-o", out)
    assert r.returncode == 0, r.stderr
    with h5py.File(out, "r") as f:
        assert f["series/W_vane"][-1] > 0 and f["snapshots/time"].shape[0] > 10  # something happened
    return out


def kill_after_checkpoint(proc: subprocess.Popen, out: Path, after: float = 0.0, newer_than=None) -> bool:
    """Waits for a checkpoint (one newer than step `newer_than`), sleeps `after` seconds, and
    kills the run with SIGKILL; False if the run ended first."""
    if not wait_for(lambda: (checkpoint_steps(out) or -1) > (newer_than if newer_than is not None else -1), proc):
        return False
    time.sleep(after)
    proc.kill()
    proc.communicate()
    return proc.returncode == -signal.SIGKILL


# ---- SIGKILL at several moments, resumed -------------------------------------------------------

@pytest.mark.parametrize("after", [0.0, 0.013, 0.031], ids=["at-a-checkpoint", "between", "later"])
def test_sigkill_then_resume_is_bit_identical(tmp_path, experiment, reference, after):
    out = tmp_path / "run.h5"
    proc = start(experiment, "-o", out)
    if not kill_after_checkpoint(proc, out, after):
        pytest.skip("the run ended before it could be killed after a checkpoint")
    assert not out.exists() and partial(out).exists() and checkpoint(out).exists()
    r = resume(out)
    assert r.returncode == 0, r.stderr
    assert re.search(r"resuming .*run\.h5\.partial from its checkpoint at t = \S+ s \(step \d+\)", r.stderr), r.stderr
    assert not partial(out).exists() and not checkpoint(out).exists()
    assert_identical(reference, out)


def test_killed_and_resumed_three_times_is_bit_identical(tmp_path, experiment, reference):
    """Each session killed after it has written a checkpoint of its own, right after a flush
    (rows on the file beyond the checkpoint's, which the resume must cut off)."""
    out = tmp_path / "run.h5"
    proc = start(experiment, "-o", out)
    steps = None
    for session in range(3):
        if not wait_for(lambda: (checkpoint_steps(out) or -1) > (steps if steps is not None else -1), proc):
            break
        steps = checkpoint_steps(out)

        def flushed_beyond():  # the file's rows have gone past the checkpoint's
            try:
                with h5py.File(partial(out), "r", swmr=True) as f:
                    return round(f["progress"][0] / f.attrs["run.dt_resolved"]) > steps
            except (OSError, KeyError):
                return False

        wait_for(flushed_beyond, proc)
        proc.kill()
        proc.communicate()
        if proc.returncode != -signal.SIGKILL:
            break
        proc = start("--resume", partial(out))
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 0, err
    assert_identical(reference, out)


# ---- SIGTERM, SIGUSR1: a checkpoint, then exit -------------------------------------------------

@pytest.mark.parametrize("sig, word", [(signal.SIGTERM, "terminated (SIGTERM)"),
                                       (signal.SIGUSR1, "stopped by SIGUSR1")])
def test_signal_saves_a_checkpoint_and_resume_is_bit_identical(tmp_path, experiment, reference, sig, word):
    out = tmp_path / "run.h5"
    proc = start(experiment, "-o", out)
    assert wait_for(lambda: checkpoint_steps(out) is not None, proc)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 128 + sig, (proc.returncode, err)
    assert word in err and "checkpoint saved" in err and f"--resume {out}.partial" in err, err
    assert err.strip().count("\n") == 0, err
    r = resume(out)
    assert r.returncode == 0, r.stderr
    assert_identical(reference, out)


# ---- reading a running file --------------------------------------------------------------------

def test_running_file_is_readable(tmp_path, experiment):
    """h5py (SWMR) and `vanedem show` read the rows so far and the progress of a running run."""
    out = tmp_path / "run.h5"
    proc = start(experiment, "-o", out)
    try:
        def readable():
            try:
                with h5py.File(partial(out), "r", swmr=True) as f:
                    return f["series/time"].shape[0] > 5 and f["progress"][0] > 0
            except (OSError, KeyError):
                return False
        if not wait_for(readable, proc):
            pytest.skip("the run ended before its file could be read")
        with h5py.File(partial(out), "r", swmr=True) as f:
            rows = f["series/time"][()]
            t, end, wall, _ = f["progress"][()]
            assert end == pytest.approx(0.03, rel=1e-3) and 0 < t <= end and wall > 0
            assert np.all(np.diff(rows) > 0) and rows[0] == 0
        show = subprocess.run([str(ENGINE), "show", str(partial(out))], capture_output=True, text=True, timeout=30)
        assert show.returncode == 0, show.stderr
        assert re.search(r"time\s+\S+ s\s+of 0\.0(30|29)\d* s \(\S+ %\)", show.stdout), show.stdout
        assert "time_left_estimate" in show.stdout and "series_rows" in show.stdout
    finally:
        proc.kill()
        proc.communicate()


def test_second_writer_is_refused(tmp_path, experiment):
    out = tmp_path / "run.h5"
    first = start(experiment, "-o", out)
    try:
        assert wait_for(lambda: partial(out).exists(), first)
        second = run(experiment, "-o", out)
        if first.poll() is None:
            assert second.returncode == 2, second.stderr
            assert "another vanedem process is writing this output" in second.stderr
            assert second.stderr.strip().count("\n") == 0
    finally:
        first.kill()
        first.communicate()


# ---- refused checkpoints -----------------------------------------------------------------------

@pytest.fixture
def stopped(tmp_path, experiment):
    """A run stopped by SIGTERM after a checkpoint: its output path."""
    out = tmp_path / "run.h5"
    proc = start(experiment, "-o", out)
    assert wait_for(lambda: checkpoint_steps(out) is not None, proc)
    proc.terminate()
    proc.communicate(timeout=60)
    assert proc.returncode == 143
    return out


def assert_refused(r: subprocess.CompletedProcess, *words):
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert r.stderr.startswith("vanedem: ") and r.stderr.strip().count("\n") == 0, r.stderr
    for w in words:
        assert w in r.stderr, r.stderr


def test_checkpoint_of_another_engine_version_is_refused(stopped):
    fields, state = parse_checkpoint(checkpoint(stopped).read_bytes())
    fields["engine_version"] = "0.0.1"
    checkpoint(stopped).write_bytes(build_checkpoint(fields, state))
    assert_refused(resume(stopped), "written by vanedem 0.0.1", "not by this one")


def test_checkpoint_of_another_source_revision_is_refused(stopped):
    fields, state = parse_checkpoint(checkpoint(stopped).read_bytes())
    fields["source_revision"] += "-other"
    checkpoint(stopped).write_bytes(build_checkpoint(fields, state))
    assert_refused(resume(stopped), "not by this one")


def test_rewritten_checkpoint_with_the_same_fields_is_taken(stopped, reference):
    """The refusals above come from the edited field, not from the rewriting: the checkpoint
    rebuilt with its own fields resumes to the reference."""
    fields, state = parse_checkpoint(checkpoint(stopped).read_bytes())
    checkpoint(stopped).write_bytes(build_checkpoint(fields, state))
    r = resume(stopped)
    assert r.returncode == 0, r.stderr
    assert_identical(reference, stopped)


def test_checkpoint_of_another_experiment_text_is_refused(stopped, experiment, tmp_path):
    changed = tmp_path / "changed.toml"
    changed.write_text(EXPERIMENT + "# a comment changes the text\n")
    assert_refused(resume(stopped, changed), "of another experiment")


def test_checkpoint_of_other_overrides_is_refused(stopped, experiment):
    assert_refused(resume(stopped, experiment, "--set", "contact.mu_wall=0.3"), "other --set options")


@pytest.mark.parametrize("damage", ["flip", "truncate"])
def test_damaged_checkpoint_is_refused(stopped, damage):
    data = bytearray(checkpoint(stopped).read_bytes())
    if damage == "flip":
        data[len(data) // 2] ^= 0x01
    else:
        data = data[:len(data) - 100]
    checkpoint(stopped).write_bytes(bytes(data))
    assert_refused(resume(stopped), "damaged" if damage == "flip" else "truncated")
    assert partial(stopped).exists()  # refused, not removed: a good checkpoint put back resumes it


# ---- threads -----------------------------------------------------------------------------------

def test_two_threads_resumed_is_bit_identical_and_another_count_is_refused(tmp_path, experiment):
    probe = run(experiment, "--set", "run.duration=0.001", "-o", tmp_path / "probe.h5", "--threads", "2")
    if probe.returncode == 2 and "without OpenMP" in probe.stderr:
        pytest.skip("this build runs one thread")
    reference = tmp_path / "reference2.h5"
    r = run(experiment, "-o", reference, "--threads", "2")
    assert r.returncode == 0, r.stderr
    out = tmp_path / "run.h5"
    proc = start(experiment, "-o", out, "--threads", "2")
    if not kill_after_checkpoint(proc, out, 0.01):
        pytest.skip("the run ended before it could be killed after a checkpoint")
    assert parse_checkpoint(checkpoint(out).read_bytes())[0]["threads"] == 2
    assert_refused(resume(out, "--threads", "1"), "--threads 2", "same count")
    r = resume(out)  # the checkpoint's count
    assert r.returncode == 0, r.stderr
    assert_identical(reference, out)


# ---- a full disk after a checkpoint ------------------------------------------------------------

def _mount_tmpfs(directory: Path, size: str) -> bool:
    if os.geteuid() != 0 or shutil.which("mount") is None:
        return False
    return subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(directory)],
                          capture_output=True).returncode == 0


def test_full_disk_keeps_the_checkpoint_and_resume_elsewhere_is_bit_identical(tmp_path, experiment, reference):
    """The disk fills at a flush after the first checkpoint: the run stops at once with one line,
    exit 1, the unfinished file and its checkpoint kept; copied to a larger disk, --resume there
    finishes it, bit-identical to the reference."""
    disk = tmp_path / "disk"
    disk.mkdir()
    # the reference's output is about 1.5 MB; 1 MB holds the start and a checkpoint (≈ 0.13 MB)
    if not _mount_tmpfs(disk, "1m"):
        pytest.skip("cannot mount a small tmpfs (needs root and mount permission)")
    try:
        out = disk / "run.h5"
        r = run(experiment, "-o", out)
        assert r.returncode == 1, (r.returncode, r.stderr)
        assert "No space left on device" in r.stderr and r.stderr.strip().count("\n") == 0, r.stderr
        if "no checkpoint yet" in r.stderr:
            pytest.skip("the disk filled before the first checkpoint")
        assert "the last checkpoint is kept" in r.stderr, r.stderr
        assert not out.exists() and partial(out).exists() and checkpoint(out).exists()
        bigger = tmp_path / "bigger"
        bigger.mkdir()
        for f in (partial(out), checkpoint(out)):
            shutil.copy(f, bigger / f.name)
    finally:
        subprocess.run(["umount", str(disk)], capture_output=True)
    moved = bigger / "run.h5"
    r = resume(moved)
    assert r.returncode == 0, r.stderr
    assert_identical(reference, moved)


def test_failed_flush_test_hook_keeps_the_checkpoint(tmp_path, experiment, reference):
    """Without root: the engine's test hook VANEDEM_TEST_FAIL_FLUSH=N fails its N-th flush as a
    full disk would (the file itself is then left as the last good flush left it, which a real
    full disk need not do: the tmpfs test above is the real one). The run stops at once, exit 1,
    one line; the checkpoint resumes bit-identically."""
    out = tmp_path / "run.h5"
    # flushes every 0.01 s, checkpoints (which flush too) every 0.05 s: the 12th comes after one
    env = dict(ENV, VANEDEM_TEST_FAIL_FLUSH="12")
    r = subprocess.run([str(ENGINE), "run", str(experiment), "-o", str(out), "--quiet"], capture_output=True,
                       text=True, timeout=120, env=env)
    if r.returncode == 0:
        pytest.skip("the run ended before its 12th flush")
    assert r.returncode == 1, (r.returncode, r.stderr)
    assert "No space left on device" in r.stderr and "VANEDEM_TEST_FAIL_FLUSH" in r.stderr, r.stderr
    assert r.stderr.strip().count("\n") == 0, r.stderr
    if "no checkpoint yet" in r.stderr:
        pytest.skip("the 12th flush came before the first checkpoint")
    assert "the last checkpoint is kept" in r.stderr
    assert not out.exists() and partial(out).exists() and checkpoint(out).exists()
    r = resume(out)
    assert r.returncode == 0, r.stderr
    assert_identical(reference, out)


# ---- make resumes an interrupted sweep ---------------------------------------------------------

SWEEP_MAKEFILE = """\
# A two-run sweep with the recipe of figures/sweeps.py: the engine writes the target, and
# continues an unfinished one from its checkpoint.
ENGINE := {engine}
RUNS := runs/a.h5 runs/b.h5
all: $(RUNS)
runs/%.h5: exp.toml
\t@mkdir -p $(@D)
\t$(ENGINE) run exp.toml -o '$@' --quiet --resume-if-possible
"""


def test_make_resumes_the_run_killed_mid_sweep(tmp_path, reference):
    if shutil.which("make") is None:
        pytest.skip("no make")
    (tmp_path / "exp.toml").write_text(EXPERIMENT)
    (tmp_path / "Makefile").write_text(SWEEP_MAKEFILE.format(engine=ENGINE))
    second = tmp_path / "runs" / "b.h5"
    make = subprocess.Popen(["make", "-s", "-j1"], cwd=tmp_path, start_new_session=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert wait_for(lambda: checkpoint_steps(second) is not None, make, timeout=120), make.communicate()
        time.sleep(0.01)
    finally:
        os.killpg(make.pid, signal.SIGKILL)  # make and the engine, as a crash would
    make.communicate()
    assert not second.exists() and checkpoint(second).exists()
    done = subprocess.run(["make", "-s", "-j1"], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert re.search(r"resuming .*b\.h5\.partial from its checkpoint", done.stderr), done.stderr
    assert_identical(reference, second, path_given_otherwise=True)  # exp.toml, as make gives it
    assert subprocess.run(["make", "-q"], cwd=tmp_path).returncode == 0


def test_resume_if_possible_starts_afresh_from_an_unusable_checkpoint(stopped, experiment, reference):
    data = bytearray(checkpoint(stopped).read_bytes())
    data[len(data) // 2] ^= 0x01
    checkpoint(stopped).write_bytes(bytes(data))
    r = run(experiment, "-o", stopped, "--resume-if-possible")
    assert r.returncode == 0, r.stderr
    assert "damaged" in r.stderr and "starting afresh" in r.stderr, r.stderr
    assert_identical(reference, stopped)


def test_sweep_rules_resume_if_possible():
    """The real rules (figures/sweeps.py) call the engine as the miniature sweep above does."""
    sys.path.insert(0, str(REPO / "figures"))
    try:
        import sweeps
        from catalog import FIGURES
    except Exception as e:  # the figures' modules are another part of the project
        pytest.skip(f"figures/sweeps.py not importable: {e}")
    lines = [l for l in sweeps.make_fragment("fig08", FIGURES).splitlines() if "build/bin/vanedem run" in l]
    assert lines and all("--resume-if-possible" in l for l in lines), lines


# ---- SLURM -------------------------------------------------------------------------------------

def test_slurm_example_forwards_usr1_to_the_engine(tmp_path, experiment, reference):
    """tools/slurm-example.sh run outside SLURM (srun absent: the engine is exec'ed): USR1 sent to
    the job's process, as `#SBATCH --signal=B:USR1@60` sends it to the batch shell, reaches the
    engine, which saves a checkpoint and exits 138; the job script run again resumes it."""
    script = REPO / "tools" / "slurm-example.sh"
    assert script.is_file()
    out = tmp_path / "run.h5"
    env = dict(os.environ, VANEDEM=str(ENGINE), EXPERIMENT=str(experiment), OUTPUT=str(out))
    env.pop("SLURM_JOB_ID", None)
    proc = subprocess.Popen(["bash", str(script)], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    assert wait_for(lambda: checkpoint_steps(out) is not None, proc)
    proc.send_signal(signal.SIGUSR1)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 128 + signal.SIGUSR1, (proc.returncode, err)
    assert "stopped by SIGUSR1" in err, err
    again = subprocess.run(["bash", str(script)], env=env, capture_output=True, text=True, timeout=120)
    assert again.returncode == 0, again.stderr
    assert "resuming" in again.stderr, again.stderr
    assert_identical(reference, out)
