"""End-to-end: the XDMF 2 sidecar (output/xdmf_sidecar.hpp) read by a real reader,
VTK's vtkXdmfReader (what ParaView's "Xdmf Reader" is), from the PyPI `vtk` wheel
(tools/requirements.txt). Skipped, saying so, where that wheel is not installed.
"""
import os
import pathlib
import signal
import subprocess
import time

import h5py
import numpy as np
import pytest

BIN = os.environ.get("PHYSIM_BIN", "physim")
SRC = pathlib.Path(os.environ.get("PHYSIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CHAIN = SRC / "scenes" / "hanging_chain.yaml"


def physim(*args, cwd, code=None):
    proc = subprocess.run([BIN, *map(str, args)], cwd=cwd, capture_output=True, text=True, timeout=300)
    if code is not None:
        assert proc.returncode == code, f"exit {proc.returncode}\nstderr: {proc.stderr}"
    return proc


def read_with_vtk(xmf):
    """Every time step as {block name: (points, point arrays, cell connectivity)}."""
    vtk = pytest.importorskip("vtk", reason="the PyPI vtk wheel (tools/requirements.txt) is not installed")
    from vtk.util.numpy_support import vtk_to_numpy

    reader = vtk.vtkXdmfReader()
    reader.SetFileName(str(xmf))
    reader.UpdateInformation()
    steps = reader.GetOutputInformation(0).Get(vtk.vtkStreamingDemandDrivenPipeline.TIME_STEPS())
    frames = []
    for t in steps:
        reader.UpdateTimeStep(t)
        output = reader.GetOutputDataObject(0)
        blocks = {}

        def add(name, grid):
            arrays = {grid.GetPointData().GetArrayName(i): vtk_to_numpy(grid.GetPointData().GetArray(i))
                      for i in range(grid.GetPointData().GetNumberOfArrays())}
            cells = [[grid.GetCell(c).GetPointId(j) for j in range(grid.GetCell(c).GetNumberOfPoints())]
                     for c in range(grid.GetNumberOfCells())]
            blocks[name] = (vtk_to_numpy(grid.GetPoints().GetData()).copy(), arrays, cells)

        if not output.IsA("vtkCompositeDataSet"):
            add(None, output)  # a domain of one grid comes back as that grid, without its name
        else:
            iterator = output.NewIterator()
            iterator.InitTraversal()
            while not iterator.IsDoneWithTraversal():
                add(iterator.GetCurrentMetaData().Get(vtk.vtkCompositeDataSet.NAME()), iterator.GetCurrentDataObject())
                iterator.GoToNextItem()
        frames.append((t, blocks))
    return frames


def test_vtk_reads_every_time_step_with_the_right_positions(tmp_path):
    physim("run", CHAIN, "-o", tmp_path / "chain.h5", "--set", "duration=1", "-q", cwd=tmp_path, code=0)
    xmf = tmp_path / "chain.xmf"
    assert xmf.exists() and not (tmp_path / "chain.xmf.partial").exists()
    frames = read_with_vtk(xmf)

    with h5py.File(tmp_path / "chain.h5", "r") as f:
        times = f["particles/points/position/time"][()]
        x = f["particles/points/position/value"][()]
        v = f["particles/points/velocity/value"][()]
        mass = f["particles/points/mass"][()]
        springs = f["connectivity/springs"][()]
    assert len(frames) == len(times) == 31  # 1 s at 30 Hz, both ends
    for k, (t, blocks) in enumerate(frames):
        assert t == times[k]  # written with 17 digits: the same double
        points, arrays, cells = blocks["particles"]
        assert points.tobytes() == x[k].tobytes(), f"positions of sample {k}"
        assert arrays["velocity"].tobytes() == v[k].tobytes(), f"velocities of sample {k}"
        assert np.array_equal(arrays["mass"], mass)
        assert cells == [[i] for i in range(len(mass))]
        spring_points, _, spring_cells = blocks["springs"]
        assert spring_points.tobytes() == x[k].tobytes()
        assert spring_cells == springs.tolist()
    # The samples differ from step to step: the reader did not repeat one.
    assert not np.array_equal(frames[1][1]["particles"][0], frames[-1][1]["particles"][0])


def test_no_sidecar_unless_the_run_is_complete(tmp_path):
    # Interrupted: a .partial and no .xmf.
    proc = subprocess.Popen([BIN, "run", str(CHAIN), "-o", "cut.h5", "--set", "duration=600", "-q"], cwd=tmp_path)
    # The signal goes once the output file exists (the handlers are installed
    # before it is created), not after a fixed delay that a slow start-up (the
    # sanitized build, a loaded machine) could outlast.
    while proc.poll() is None and not list(tmp_path.glob("cut.h5.partial*")):
        time.sleep(0.005)
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=120) == 75
    assert not list(tmp_path.glob("*.xmf*"))
    # A scene without particles: nothing to show, no sidecar.
    scene = tmp_path / "empty.yaml"
    scene.write_text("duration: 0.1\n")
    physim("run", scene, "-q", cwd=tmp_path, code=0)
    assert (tmp_path / "empty.h5").exists() and not (tmp_path / "empty.xmf").exists()


def test_vtk_reads_cloth_triangles_and_rigid_body_centres(tmp_path):
    """Generated cloth as a Triangle grid; rigid bodies as a grid of their centres with orientations."""
    cloth = tmp_path / "cloth.yaml"
    cloth.write_text("duration: 0.1\noutput: {rate: 20}\ngravity: [0, 0, -9.81]\n"
                     "cloth:\n  - {name: sheet, corner: [0, 0, 1], size: [1, 1], resolution: [4, 3],"
                     " stiffness: {stretch: 100.0}, pin: [corners]}\n")
    physim("run", cloth, "-q", cwd=tmp_path, code=0)
    frames = read_with_vtk(tmp_path / "cloth.xmf")
    with h5py.File(tmp_path / "cloth.h5", "r") as f:
        x = f["particles/points/position/value"][()]
        triangles = f["connectivity/triangles"][()]
    assert len(frames) == len(x) == 3
    assert len(triangles) == 2 * 3 * 2  # (4 - 1) x (3 - 1) cells, two triangles each
    for k, (_, blocks) in enumerate(frames):
        points, _, cells = blocks["cloth"]
        assert points.tobytes() == x[k].tobytes()
        assert cells == triangles.tolist()

    bodies = tmp_path / "bodies.yaml"
    bodies.write_text("duration: 0.1\noutput: {rate: 20}\n"
                      "rigid_bodies:\n  - {name: crate, shape: box, size: [1, 0.5, 0.25], mass: 2.0,"
                      " position: [0, 0, 1], angular_velocity: [0.1, 3.0, 0.0]}\n"
                      "  - {name: ball, shape: sphere, size: 0.2, mass: 1.0, position: [2, 0, 1],"
                      " velocity: [1, 0, 0]}\n")
    physim("run", bodies, "-q", cwd=tmp_path, code=0)
    frames = read_with_vtk(tmp_path / "bodies.xmf")
    with h5py.File(tmp_path / "bodies.h5", "r") as f:
        x = f["particles/rigid_bodies/position/value"][()]
        q = f["particles/rigid_bodies/orientation/value"][()]
        w = f["particles/rigid_bodies/angular_velocity/value"][()]
    assert len(frames) == len(x) == 3
    for k, (_, blocks) in enumerate(frames):
        assert list(blocks) == [None]  # the bodies' grid is the file's only one
        points, arrays, cells = blocks[None]
        assert points.tobytes() == x[k].tobytes()
        assert arrays["orientation"].tobytes() == q[k].tobytes()
        assert arrays["angular_velocity"].tobytes() == w[k].tobytes()
        assert cells == [[0], [1]]
    assert not np.array_equal(frames[0][1][None][1]["orientation"], frames[-1][1][None][1]["orientation"])
    assert 'Grid Name="rigid_bodies"' in (tmp_path / "bodies.xmf").read_text()
