#!/usr/bin/env python3
"""Opens VTK XML files with VTK's own readers and checks what they read: point and cell counts,
grid dimensions, array names and component counts, and for a .pvd that every file it lists
opens. This checks core/io/vtk_xml.hpp against the code ParaView uses, not against this
project's idea of the format.

Each --vtp, --vti or --pvd starts a file; the options after it, up to the next one, apply to it:
  --vtp FILE [--points N] [--cells M] [--verts V] [--lines L]
             [--point-arrays NAME[:COMPONENTS],...] [--cell-arrays NAME[:COMPONENTS],...]
  --vti FILE [--dims NX,NY] [--point-arrays NAME[:COMPONENTS],...] [--nan-in NAME]
  --pvd FILE [--datasets K]
Array lists name the arrays exactly (no more, in any order). Exit status 0 if every check holds,
1 with a message per failed check otherwise, 2 for bad arguments, 77 (skipped) where Python
cannot import VTK (Debian's python3-vtk9 provides it for /usr/bin/python3).
"""

import math
import os
import sys
import xml.etree.ElementTree as ElementTree

try:
    from vtkmodules.vtkCommonCore import vtkLogger, vtkOutputWindow, vtkStringOutputWindow
    from vtkmodules.vtkIOXML import (vtkXMLFileReadTester, vtkXMLGenericDataObjectReader, vtkXMLImageDataReader,
                                     vtkXMLPolyDataReader)
except ImportError as error:
    print(f"check_vtk_files: cannot import VTK ({error}); install python3-vtk9", file=sys.stderr)
    sys.exit(77)

KINDS = {"--vtp", "--vti", "--pvd"}
OPTIONS = {
    "--vtp": {"--points", "--cells", "--verts", "--lines", "--point-arrays", "--cell-arrays"},
    "--vti": {"--dims", "--point-arrays", "--nan-in"},
    "--pvd": {"--datasets"},
}


def parse_arguments(argv):
    """The files to check: a list of (kind, path, {option: value})."""
    files = []
    k = 0
    while k < len(argv):
        option = argv[k]
        if k + 1 >= len(argv):
            raise ValueError(f"{option} needs a value")
        value = argv[k + 1]
        if option in KINDS:
            files.append((option, value, {}))
        elif not files:
            raise ValueError(f"{option} before any --vtp, --vti or --pvd")
        elif option not in OPTIONS[files[-1][0]]:
            raise ValueError(f"{option} does not apply to {files[-1][0]}")
        else:
            files[-1][2][option] = value
        k += 2
    if not files:
        raise ValueError("no files to check")
    return files


def expected_arrays(text):
    """{name: components or None} from NAME[:COMPONENTS],..."""
    arrays = {}
    for item in filter(None, text.split(",")):
        name, _, components = item.partition(":")
        arrays[name] = int(components) if components else None
    return arrays


class Checker:
    """Collects failed checks; VTK's errors and warnings count as failures."""

    def __init__(self):
        self.failures = []
        self.messages = vtkStringOutputWindow()  # VTK's errors and warnings go here, not to the terminal
        vtkOutputWindow.SetInstance(self.messages)
        vtkLogger.SetStderrVerbosity(vtkLogger.VERBOSITY_OFF)  # the same messages again, logged

    def fail(self, path, message):
        self.failures.append(f"{path}: {message}")

    def equal(self, path, what, got, expected):
        if got != expected:
            self.fail(path, f"{what} is {got}, expected {expected}")

    def read(self, reader, path):
        """Runs `reader` on `path`; its output, or None after a failure."""
        if not os.path.isfile(path):
            self.fail(path, "no such file")
            return None
        before = self.messages.GetOutput()
        reader.SetFileName(path)
        reader.Update()
        said = self.messages.GetOutput()[len(before):].strip()
        if reader.GetErrorCode() != 0 or said:
            self.fail(path, f"VTK's reader reports: {said or 'error code ' + str(reader.GetErrorCode())}")
            return None
        return reader.GetOutputDataObject(0)

    def arrays(self, path, what, data, expected):
        names = {data.GetArrayName(i): data.GetArray(i) for i in range(data.GetNumberOfArrays())}
        self.equal(path, f"{what} arrays", sorted(names), sorted(expected))
        for name, components in expected.items():
            if name in names and components is not None:
                self.equal(path, f"{what} array {name}'s components", names[name].GetNumberOfComponents(), components)

    def poly_data(self, path, options):
        data = self.read(vtkXMLPolyDataReader(), path)
        if data is None:
            return
        for option, got in (("--points", data.GetNumberOfPoints()), ("--cells", data.GetNumberOfCells()),
                            ("--verts", data.GetNumberOfVerts()), ("--lines", data.GetNumberOfLines())):
            if option in options:
                self.equal(path, f"the number of {option[2:]}", got, int(options[option]))
        if "--point-arrays" in options:
            self.arrays(path, "point", data.GetPointData(), expected_arrays(options["--point-arrays"]))
        if "--cell-arrays" in options:
            self.arrays(path, "cell", data.GetCellData(), expected_arrays(options["--cell-arrays"]))

    def image_data(self, path, options):
        data = self.read(vtkXMLImageDataReader(), path)
        if data is None:
            return
        if "--dims" in options:
            nx, ny = (int(v) for v in options["--dims"].split(","))
            self.equal(path, "the dimensions", tuple(data.GetDimensions()), (nx, ny, 1))
            self.equal(path, "the number of points", data.GetNumberOfPoints(), nx * ny)
        if "--point-arrays" in options:
            self.arrays(path, "point", data.GetPointData(), expected_arrays(options["--point-arrays"]))
        if "--nan-in" in options:
            array = data.GetPointData().GetArray(options["--nan-in"])
            if array is None:
                self.fail(path, f"no point array {options['--nan-in']}")
            elif not any(math.isnan(array.GetComponent(t, c)) for t in range(array.GetNumberOfTuples())
                         for c in range(array.GetNumberOfComponents())):
                self.fail(path, f"point array {options['--nan-in']} holds no NaN")

    def collection(self, path, options):
        tester = vtkXMLFileReadTester()
        tester.SetFileName(path)
        if not os.path.isfile(path) or not tester.TestReadFile() or tester.GetFileDataType() != "Collection":
            self.fail(path, "not a VTK XML Collection file")
            return
        try:
            datasets = ElementTree.parse(path).getroot().findall("./Collection/DataSet")
        except ElementTree.ParseError as error:
            self.fail(path, f"not well-formed XML: {error}")
            return
        if "--datasets" in options:
            self.equal(path, "the number of data sets", len(datasets), int(options["--datasets"]))
        directory = os.path.dirname(path)
        for dataset in datasets:
            try:
                float(dataset.get("timestep", ""))
            except ValueError:
                self.fail(path, f"data set {dataset.get('file')} has no numeric timestep")
            file = dataset.get("file")
            if not file:
                self.fail(path, "a data set without a file")
                continue
            if os.path.isabs(file):
                self.fail(path, f"data set file {file} is absolute, not relative to the .pvd")
            self.read(vtkXMLGenericDataObjectReader(), os.path.join(directory, file))


def main(argv):
    try:
        files = parse_arguments(argv)
    except ValueError as error:
        print(f"check_vtk_files: {error}\n{__doc__}", file=sys.stderr)
        return 2
    checker = Checker()
    check = {"--vtp": checker.poly_data, "--vti": checker.image_data, "--pvd": checker.collection}
    for kind, path, options in files:
        check[kind](path, options)
    for failure in checker.failures:
        print(f"check_vtk_files: {failure}", file=sys.stderr)
    if checker.failures:
        return 1
    print(f"check_vtk_files: {len(files)} files read by VTK {vtk_version()} as expected")
    return 0


def vtk_version():
    from vtkmodules.vtkCommonCore import vtkVersion
    return vtkVersion.GetVTKVersion()


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
