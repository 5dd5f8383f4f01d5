#include "python_vtk.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "support/paths.hpp"

namespace framesim::testing {

bool python_vtk_available() {
  static const bool available = std::system(FRAMESIM_PYTHON " -c \"import vtk\" > /dev/null 2>&1") == 0;
  return available;
}

std::vector<std::string> run_python(const std::filesystem::path& dir, const std::string& name,
                                    const std::string& script, const std::vector<std::string>& args) {
  const auto script_path = write_file(dir / (name + ".py"), script);
  const auto out_path = dir / (name + ".out");
  const auto err_path = dir / (name + ".err");
  std::string command = std::string(FRAMESIM_PYTHON) + " '" + script_path.string() + "'";
  for (const auto& a : args)
    command += " '" + a + "'";
  command += " > '" + out_path.string() + "' 2> '" + err_path.string() + "'";
  const int rc = std::system(command.c_str());
  std::ifstream out(out_path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(out, line);)
    lines.push_back(line);
  if (rc != 0) {
    std::ifstream err(err_path);
    std::stringstream text;
    text << err.rdbuf();
    ADD_FAILURE() << "python script " << script_path << " failed (" << rc << "):\n" << text.str();
  }
  return lines;
}

namespace {

const char* const DUMP_SCRIPT = R"(import sys
from vtkmodules.vtkIOXML import vtkXMLImageDataReader, vtkXMLUnstructuredGridReader
path = sys.argv[1]
reader = vtkXMLImageDataReader() if path.endswith('.vti') else vtkXMLUnstructuredGridReader()
errors = []
reader.AddObserver('ErrorEvent', lambda obj, event: errors.append(event))
reader.AddObserver('WarningEvent', lambda obj, event: errors.append(event))
reader.SetFileName(path)
reader.Update()
if errors or reader.GetErrorCode() != 0:
    sys.exit('VTK reader reported: %s' % errors)
d = reader.GetOutput()
if path.endswith('.vti'):
    print('dimensions', *d.GetDimensions())
    print('spacing', *[repr(x) for x in d.GetSpacing()])
    print('origin', *[repr(x) for x in d.GetOrigin()])
    data = d.GetCellData()
else:
    print('points', *[repr(c) for i in range(d.GetNumberOfPoints()) for c in d.GetPoint(i)])
    print('cell_types', *[d.GetCellType(i) for i in range(d.GetNumberOfCells())])
    ids = []
    for i in range(d.GetNumberOfCells()):
        cell = d.GetCell(i)
        assert cell.GetNumberOfPoints() == 1
        ids.append(cell.GetPointId(0))
    print('cell_points', *ids)
    data = d.GetPointData()
print('active_scalars', data.GetScalars().GetName() if data.GetScalars() else '')
print('active_vectors', data.GetVectors().GetName() if data.GetVectors() else '')
for i in range(data.GetNumberOfArrays()):
    a = data.GetArray(i)
    print('array', a.GetNumberOfComponents(), a.GetNumberOfTuples(), a.GetDataTypeAsString().replace(' ', '_'))
    print('name', a.GetName())
    print('values', *[repr(a.GetComponent(t, c)) for t in range(a.GetNumberOfTuples())
                      for c in range(a.GetNumberOfComponents())])
)";

std::string rest_of(const std::string& line, const std::string& key) {
  return line.size() > key.size() ? line.substr(key.size() + 1) : std::string();
}

template <class T>
std::vector<T> numbers(const std::vector<std::string>& w) {
  std::vector<T> out;
  for (std::size_t i = 1; i < w.size(); ++i)
    out.push_back(static_cast<T>(std::strtod(w[i].c_str(), nullptr)));
  return out;
}

} // namespace

VtkDump vtk_dump(const std::filesystem::path& dir, const std::filesystem::path& file) {
  VtkDump dump;
  for (const auto& line : run_python(dir, "dump_" + file.stem().string(), DUMP_SCRIPT, {file.string()})) {
    const auto w = words(line);
    if (w.empty())
      continue;
    const std::string& key = w[0];
    if (key == "dimensions")
      dump.dimensions = numbers<int>(w);
    else if (key == "spacing")
      dump.spacing = numbers<double>(w);
    else if (key == "origin")
      dump.origin = numbers<double>(w);
    else if (key == "points")
      dump.points = numbers<double>(w);
    else if (key == "cell_types")
      dump.cell_types = numbers<int>(w);
    else if (key == "cell_points")
      dump.cell_points = numbers<int>(w);
    else if (key == "active_scalars")
      dump.active_scalars = rest_of(line, key);
    else if (key == "active_vectors")
      dump.active_vectors = rest_of(line, key);
    else if (key == "array" && w.size() == 4) {
      VtkArrayDump a;
      a.components = std::stoi(w[1]);
      a.tuples = std::stol(w[2]);
      a.type = w[3];
      dump.arrays.push_back(a);
    } else if (key == "name" && !dump.arrays.empty())
      dump.arrays.back().name = rest_of(line, key);
    else if (key == "values" && !dump.arrays.empty())
      dump.arrays.back().values = numbers<double>(w);
  }
  return dump;
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;)
    out.push_back(w);
  return out;
}

} // namespace framesim::testing
