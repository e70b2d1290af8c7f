"""The reader of physim's XDMF sidecar for tests/e2e/test_xdmf.py: VTK's legacy vtkXdmfReader (what
ParaView's "Xdmf Reader" is). Importable by the test, and runnable as a script with another Python
(a side venv with another vtk) that saves what it read to an .npz:

    python xdmf_readers.py vtk FILE.xmf OUT.npz

The .npz holds, per time step k, `t/k` and per block B `B/k/points`, `B/k/cells` and `B/k/point/NAME`
(B is "_" for a domain of one grid, which VTK returns without its name), plus `log`: everything VTK
printed as an error or warning while reading, and `version`.
"""
import sys

import numpy as np


def read_with_vtk(xmf):
    """({t: {block: (points, {array: values}, cells)}} in time order as a list of (t, blocks), log, version)."""
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    # Errors and warnings go to a string, not stderr: the test asserts there are none.
    log = vtk.vtkStringOutputWindow()
    vtk.vtkOutputWindow.SetInstance(log)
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
            data = grid.GetPointData()
            arrays = {data.GetArrayName(i): vtk_to_numpy(data.GetArray(i)).copy()
                      for i in range(data.GetNumberOfArrays())}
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
    return frames, log.GetOutput(), vtk.vtkVersion.GetVTKVersion()


def save(frames, log, version, path):
    out = {"log": np.array(log), "version": np.array(version)}
    for k, (t, blocks) in enumerate(frames):
        out[f"t/{k}"] = np.array(t)
        for name, (points, arrays, cells) in blocks.items():
            b = name or "_"
            out[f"{b}/{k}/points"] = points
            out[f"{b}/{k}/cells"] = np.array(cells, dtype=np.int64)
            for array, values in arrays.items():
                out[f"{b}/{k}/point/{array}"] = values
    np.savez(path, **out)


def load(path):
    """What save() wrote, as read_with_vtk returns it."""
    data = np.load(path)
    steps = sorted(int(key.split("/")[1]) for key in data.files if key.startswith("t/"))
    frames = []
    for k in steps:
        blocks = {}
        for key in data.files:
            parts = key.split("/")
            if len(parts) >= 3 and parts[1] == str(k) and parts[2] == "points":
                b = parts[0]
                arrays = {p.split("/", 3)[3]: data[p] for p in data.files if p.startswith(f"{b}/{k}/point/")}
                blocks[None if b == "_" else b] = (data[key], arrays, data[f"{b}/{k}/cells"].tolist())
        frames.append((float(data[f"t/{k}"]), blocks))
    return frames, str(data["log"]), str(data["version"])


if __name__ == "__main__":
    which, xmf, out = sys.argv[1:4]
    assert which == "vtk", which
    save(*read_with_vtk(xmf), out)
