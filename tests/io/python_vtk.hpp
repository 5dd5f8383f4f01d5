#pragma once
/// Running /usr/bin/python3 scripts from io tests (VTK files are checked with python3-vtk9's readers).
#include <filesystem>
#include <string>
#include <vector>

namespace framesim::testing {

/// True when FRAMESIM_PYTHON can `import vtk` (checked once per process).
bool python_vtk_available();

/// Writes `script` to dir/name.py, runs it with `args` (each quoted) and returns its stdout, one line per entry.
/// Adds a test failure (and returns what it printed) when the script exits non-zero; stderr goes to
/// dir/name.err, named in the failure message.
std::vector<std::string> run_python(const std::filesystem::path& dir, const std::string& name,
                                    const std::string& script, const std::vector<std::string>& args);

/// One data array as VTK's reader sees it.
struct VtkArrayDump {
  std::string name;
  int components = 0;
  long tuples = 0;
  std::string type; ///< VTK's data type name: "double", "float", "int", "unsigned char"
  std::vector<double> values;
};

/// A .vti or .vtu file as VTK's XML reader sees it.
struct VtkDump {
  std::vector<int> dimensions;  ///< .vti: point dimensions (voxel dims + 1)
  std::vector<double> spacing;  ///< .vti
  std::vector<double> origin;   ///< .vti
  std::vector<double> points;   ///< .vtu: x y z per point
  std::vector<int> cell_types;  ///< .vtu
  std::vector<int> cell_points; ///< .vtu: the point id of each (one-point) cell
  std::string active_scalars;   ///< of the cell data (.vti) or point data (.vtu)
  std::string active_vectors;
  std::vector<VtkArrayDump> arrays; ///< cell data (.vti) or point data (.vtu)
};

/// Reads `file` (.vti or .vtu) with python3-vtk9's XML reader (failing the test on any reader error) and
/// returns everything it saw, floating-point values printed exactly (Python repr round-trips).
VtkDump vtk_dump(const std::filesystem::path& dir, const std::filesystem::path& file);

/// The whitespace-separated words of `line`.
std::vector<std::string> words(const std::string& line);

} // namespace framesim::testing
