"""The XDMF file beside a run's HDF5 (OUT.xmf next to OUT.h5, docs/paraview.md): every dataset it
points at exists in the HDF5 with the declared shape and element type, every inline array holds
as many values as it declares, the time steps are the snapshots', and the derived values (layers,
vane and disc geometry) follow from the run's parameters. When ParaView's pvbatch is installed,
ParaView itself opens the file, and tools/paraview_shot.py (the script behind the pictures of the
README and docs/paraview.md) renders a snapshot of it (under Xvfb when there is no display)."""
import math
import os
import shutil
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import h5py
import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
ENGINE = Path(os.environ.get("VANEDEM", REPO / "build" / "bin" / "vanedem"))
PAPER = REPO / "experiments" / "paper.toml"

# XDMF (NumberType, Precision) -> numpy dtype.
XDMF_TYPES = {("Float", "8"): np.float64, ("Float", "4"): np.float32, ("Int", "8"): np.int64,
              ("Int", "4"): np.int32, ("Char", "1"): np.int8, ("UChar", "1"): np.uint8}
ATTRIBUTES = {"id": "Scalar", "velocity": "Vector", "spin": "Vector", "on_vane": "Scalar",
              "left_vane": "Scalar", "initial_position": "Vector", "layer": "Scalar",
              "z_layer": "Scalar"}


def engine_run(out, *sets):
    if not ENGINE.exists():
        pytest.skip(f"{ENGINE} is not built (make engine)")
    args = [str(ENGINE), "run", str(PAPER), "--quiet", "-o", str(out)]
    for s in sets:
        args += ["--set", s]
    subprocess.run(args, check=True)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("xdmf") / "run.h5"
    engine_run(out, "particles.count=80", "run.duration=0.006", "output.snapshot_interval=0.002")
    return out


@pytest.fixture(scope="module")
def spreader_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("xdmf_spreader") / "spreader.h5"
    engine_run(out, "particles.count=40", "run.duration=0.004", "output.snapshot_interval=0.002",
               "vane.count=3", "disc.enabled=true", "disc.z=-0.001", "disc.radius=0.5")
    return out


def parse(xmf):
    return ET.parse(xmf).getroot()


def dims(item):
    return tuple(int(d) for d in item.get("Dimensions").split())


def inline_values(item):
    return np.array([float(v) for v in item.text.split()])


def hdf_reference(item):
    """(file, dataset, slab) of a Format="HDF" DataItem; slab = (start, stride, count, dataspace)
    or None (Xdmf3's file:path|start:stride:count:dataspace)."""
    text = item.text.strip()
    ref, _, slab = text.partition("|")
    file_name, _, path = ref.partition(":")
    if slab:
        parts = [tuple(int(v) for v in p.split()) for p in slab.split(":")]
        assert len(parts) == 4, text
        return file_name, path, tuple(parts)
    return file_name, path, None


def test_xmf_written_beside_the_h5(run):
    xmf = run.with_suffix(".xmf")
    assert xmf.exists()
    assert not list(run.parent.glob("*.part*")), "temporary files left"
    root = parse(xmf)
    assert root.tag == "Xdmf" and root.get("Version") == "3.0"


def test_every_hdf_dataset_exists_with_the_declared_shape_and_type(run):
    root = parse(run.with_suffix(".xmf"))
    items = [i for i in root.iter("DataItem") if i.get("Format") == "HDF"]
    assert items
    seen = set()
    with h5py.File(run, "r") as f:
        for item in items:
            file_name, path, slab = hdf_reference(item)
            assert file_name == run.name  # relative to the .xmf, which sits beside it
            assert path in f, path
            d = f[path]
            assert isinstance(d, h5py.Dataset), path
            expected = XDMF_TYPES[(item.get("NumberType"), item.get("Precision"))]
            assert d.dtype == expected, (path, d.dtype, expected)
            if slab is None:
                assert dims(item) == d.shape, path
            else:
                start, stride, count, space = slab
                assert space == d.shape, path
                assert len(start) == len(stride) == len(count) == d.ndim
                assert all(s == 1 for s in stride)
                assert count[0] == 1 and count[1:] == d.shape[1:], path  # one snapshot
                assert 0 <= start[0] < d.shape[0] and all(s == 0 for s in start[1:])
                assert dims(item) == count[1:], path
            seen.add(path)
    assert seen == {f"/snapshots/{n}" for n in
                    ["id", "position", "velocity", "spin", "on_vane", "left_vane", "initial_position"]}


def test_every_inline_array_holds_what_it_declares(run):
    for item in parse(run.with_suffix(".xmf")).iter("DataItem"):
        if item.get("Format") == "XML":
            assert len(item.text.split()) == math.prod(dims(item))


def test_time_steps_are_the_snapshots(run):
    root = parse(run.with_suffix(".xmf"))
    [temporal] = root.find("Domain").findall("Grid")
    assert temporal.get("CollectionType") == "Temporal"
    steps = temporal.findall("Grid")
    with h5py.File(run, "r") as f:
        times = f["snapshots/time"][:]
        n = f["snapshots/id"].shape[0]
        initial = f["snapshots/initial_position"][:]
        R = f.attrs["particles.radius"]
    assert len(steps) == len(times) == 4
    for k, step in enumerate(steps):
        assert float(step.find("Time").get("Value")) == times[k]  # written with 17 digits
        # Unnamed, so that ParaView's Xdmf3 reader keeps the block names of every step.
        assert step.get("CollectionType") == "Spatial" and step.get("Name") is None
        beads = step.find("Grid[@Name='beads']")
        topology = beads.find("Topology")
        assert topology.get("TopologyType") == "Polyvertex"
        assert int(topology.get("NumberOfElements")) == n
        # Every per-snapshot slice of this step is snapshot k.
        for item in beads.iter("DataItem"):
            if item.get("Format") == "HDF":
                _, path, slab = hdf_reference(item)
                if slab is not None:
                    assert slab[0][0] == k, path
        attributes = {a.get("Name"): a for a in beads.findall("Attribute")}
        assert {name: a.get("AttributeType") for name, a in attributes.items()} == ATTRIBUTES
        for name, a in attributes.items():
            assert a.get("Center") == "Node"
            shape = dims(a.find("DataItem"))
            assert shape == ((n, 3) if ATTRIBUTES[name] == "Vector" else (n,)), name
        # The initial layers, counted from the vane (y) and from z = 0, layers 2 R thick.
        layer = inline_values(attributes["layer"].find("DataItem"))
        z_layer = inline_values(attributes["z_layer"].find("DataItem"))
        np.testing.assert_array_equal(layer, np.floor(initial[:, 1] / (2 * R)))
        np.testing.assert_array_equal(z_layer, np.floor(initial[:, 2] / (2 * R)))


def test_the_vane_is_the_quadrilateral_of_the_parameters(run):
    root = parse(run.with_suffix(".xmf"))
    with h5py.File(run, "r") as f:
        Lp, z0, z1 = (f.attrs[k] for k in ["vane.length", "vane.z_min", "vane.z_max"])
    for step in root.find("Domain/Grid").findall("Grid"):
        vanes = step.find("Grid[@Name='vanes']")
        assert vanes.find("Topology").get("TopologyType") == "Quadrilateral"
        assert int(vanes.find("Topology").get("NumberOfElements")) == 1
        corners = inline_values(vanes.find("Geometry/DataItem")).reshape(4, 3)
        np.testing.assert_allclose(corners, [[0, 0, z0], [Lp, 0, z0], [Lp, 0, z1], [0, 0, z1]], atol=1e-15)
        assert step.find("Grid[@Name='disc']") is None  # no disc in the paper's set-up


def test_several_vanes_and_the_disc(spreader_run):
    root = parse(spreader_run.with_suffix(".xmf"))
    step = root.find("Domain/Grid").findall("Grid")[0]
    vanes = step.find("Grid[@Name='vanes']")
    assert int(vanes.find("Topology").get("NumberOfElements")) == 3
    corners = inline_values(vanes.find("Geometry/DataItem")).reshape(3, 4, 3)
    for k in range(3):
        angle = 2 * math.pi * k / 3  # vane k stands 2 pi k / count ahead of vane 0
        tip = corners[k, 1]
        assert math.atan2(tip[1], tip[0]) % (2 * math.pi) == pytest.approx(angle, abs=1e-12)
        assert math.hypot(tip[0], tip[1]) == pytest.approx(0.99, rel=1e-12)
        np.testing.assert_allclose(corners[k, 0], [0, 0, -0.24], atol=1e-15)
    disc = step.find("Grid[@Name='disc']")
    ring = inline_values(disc.find("Geometry/DataItem")).reshape(-1, 3)
    np.testing.assert_allclose(np.hypot(ring[:, 0], ring[:, 1]), 0.5, rtol=1e-12)
    np.testing.assert_allclose(ring[:, 2], -0.001)


def test_no_snapshots_no_xmf_and_a_stale_one_is_removed(tmp_path):
    out = tmp_path / "run.h5"
    engine_run(out, "particles.count=20", "run.duration=0.002", "output.snapshot_interval=0.001")
    assert out.with_suffix(".xmf").exists()
    engine_run(out, "particles.count=20", "run.duration=0.002", "output.snapshot_interval=0")
    assert not out.with_suffix(".xmf").exists()
    # A file of the same name that the engine did not write is left alone.
    out.with_suffix(".xmf").write_text("<mine/>")
    engine_run(out, "particles.count=20", "run.duration=0.002", "output.snapshot_interval=0")
    assert out.with_suffix(".xmf").read_text() == "<mine/>"


def test_vanedem_xdmf_rewrites_the_same_file(run, tmp_path):
    copy = tmp_path / run.name
    shutil.copy(run, copy)
    subprocess.run([str(ENGINE), "xdmf", str(copy)], check=True)
    assert copy.with_suffix(".xmf").read_text() == run.with_suffix(".xmf").read_text()
    r = subprocess.run([str(ENGINE), "xdmf", str(tmp_path / "missing.h5")], capture_output=True, text=True)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1


PVBATCH = shutil.which("pvbatch")
PARAVIEW_CHECK = r"""
import sys
from paraview.simple import Xdmf3ReaderT, ExtractBlock
from paraview import servermanager as sm
reader = Xdmf3ReaderT(FileName=[sys.argv[1]])
reader.UpdatePipelineInformation()
times = list(reader.TimestepValues)
# The blocks keep their names at every time step (docs/paraview.md extracts them by name).
extract = ExtractBlock(Input=reader, Selectors=["/Root/beads"])
for t in (times[0], times[-1]):
    extract.UpdatePipeline(t)
    print("extracted", t, extract.GetDataInformation().GetNumberOfPoints())
reader.UpdatePipeline(times[-1])
data = sm.Fetch(reader)
names = [data.GetMetaData(i).Get(data.NAME()) for i in range(data.GetNumberOfBlocks())]
beads = data.GetBlock(names.index("beads"))
pd = beads.GetPointData()
print("times", len(times), times[-1])
print("blocks", " ".join(names))
print("points", beads.GetNumberOfPoints(), beads.GetNumberOfCells())
print("arrays", " ".join(sorted(pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays()))))
print("point", *beads.GetPoint(7))
"""


@pytest.mark.skipif(PVBATCH is None, reason="ParaView's pvbatch is not installed")
def test_paraview_opens_it(run, tmp_path):
    script = tmp_path / "check.py"
    script.write_text(PARAVIEW_CHECK)
    r = subprocess.run([PVBATCH, str(script), str(run.with_suffix(".xmf").resolve())],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert "Skipping unrecognized array type" not in r.stderr + r.stdout
    lines = {l.split()[0]: l.split()[1:] for l in r.stdout.splitlines() if l.strip()}
    extracted = [l.split()[2] for l in r.stdout.splitlines() if l.startswith("extracted")]
    with h5py.File(run, "r") as f:
        times = f["snapshots/time"][:]
        last = f["snapshots/position"][-1]
    assert int(lines["times"][0]) == len(times)
    assert float(lines["times"][1]) == pytest.approx(times[-1], rel=1e-12)
    assert lines["blocks"] == ["beads", "vanes"]
    assert extracted == [str(len(last))] * 2
    assert lines["points"] == [str(len(last)), str(len(last))]
    assert lines["arrays"] == sorted(ATTRIBUTES)
    np.testing.assert_allclose([float(v) for v in lines["point"]], last[7], rtol=1e-12)


XVFB = shutil.which("Xvfb")


@pytest.fixture
def display():
    """A display for ParaView's renderer: $DISPLAY, or an Xvfb server of the test's own, started with
    -displayfd so that it is ready before ParaView connects (xvfb-run -a races with a busy machine:
    'bad X server connection', one run in six here)."""
    if os.environ.get("DISPLAY"):
        yield os.environ["DISPLAY"]
        return
    if XVFB is None:
        pytest.skip("no display, and Xvfb (Debian's xvfb) is not installed")
    read, write = os.pipe()
    server = subprocess.Popen([XVFB, "-displayfd", str(write), "-screen", "0", "1280x1024x24", "-nolisten", "tcp"],
                              pass_fds=(write,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write)
    with os.fdopen(read) as f:
        number = f.readline().strip()
    try:
        assert number, "Xvfb did not start"
        yield f":{number}"
    finally:
        server.terminate()
        server.wait(timeout=30)


@pytest.mark.skipif(PVBATCH is None, reason="ParaView's pvbatch is not installed")
def test_paraview_renders_a_snapshot(run, tmp_path, display):
    """tools/paraview_shot.py draws the last snapshot from above, beads coloured by layer: a picture
    of the requested size in which the beads (the colour map's hues over the grey background)
    cover part of the view, in several colours."""
    from PIL import Image
    shot = tmp_path / "shot.png"
    cmd = [PVBATCH, str(REPO / "tools" / "paraview_shot.py"), str(run.with_suffix(".xmf").resolve()),
           "-o", str(shot), "--size", "600x300", "--color", "layer"]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300, env=dict(os.environ, DISPLAY=display))
    assert r.returncode == 0, r.stderr
    assert "wrote" in r.stdout and "snapshot 3" in r.stdout   # the last of the 4 snapshots
    image = np.asarray(Image.open(shot).convert("RGB")).astype(int)
    assert image.shape == (300, 600, 3)
    background = image[0, 0]
    coloured = np.abs(image - background).sum(axis=2) > 60       # not the background
    saturated = (image.max(axis=2) - image.min(axis=2)) > 60     # a hue of the colour map, not grey
    beads = coloured & saturated
    assert 0.005 < beads.mean() < 0.9
    # several layers: more than a handful of distinct hues among the beads' pixels
    assert len({tuple(c // 16) for c in image[beads]}) > 5
