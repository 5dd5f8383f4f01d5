#pragma once
/// ParaView collection (.pvd) files: a time series of .vti / .vtu datasets.
#include <filesystem>
#include <vector>

namespace framesim::io {

/// Builds a .pvd collection one time step at a time. Every add() rewrites the whole (small) file, so it is
/// valid and openable in ParaView while a long simulation is still running.
///
/// Dataset paths are stored relative to the .pvd's directory when they lie below it (write the step files
/// next to the .pvd, or in a subfolder), so the output folder can be moved as a whole.
class PvdWriter {
public:
  /// @param path  the .pvd file to (re)write; its directory must exist
  explicit PvdWriter(std::filesystem::path path);

  /// Appends dataset `dataset` (a .vti / .vtu already written) at simulation time `time` (seconds) as part
  /// `part` (several parts at one time are shown together, e.g. the voxels and the frames) and rewrites the file.
  /// @throws InputError naming the .pvd when it cannot be written.
  void add(double time, const std::filesystem::path& dataset, int part = 0);
  /// Appends like add() without rewriting the file (a continued run lists the steps already on disk; the next
  /// add() or write() writes them all).
  void append(double time, const std::filesystem::path& dataset, int part = 0);
  /// (Re)writes the collection file. @throws InputError naming the .pvd when it cannot be written.
  void write() const;

  /// The collection file.
  [[nodiscard]] const std::filesystem::path& path() const { return m_path; }

private:
  struct Entry {
    double time;
    int part;
    std::filesystem::path file;
  };
  std::filesystem::path m_path;
  std::vector<Entry> m_entries;
};

} // namespace framesim::io
