#include "framesim/io/pvd_writer.hpp"
#include "framesim/io/atomic_file.hpp"

#include <fstream>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/io/vtk_appended_data.hpp"

namespace framesim::io {

PvdWriter::PvdWriter(std::filesystem::path path) : m_path(std::move(path)) {}

void PvdWriter::add(double time, const std::filesystem::path& dataset, int part) {
  append(time, dataset, part);
  write();
}

void PvdWriter::append(double time, const std::filesystem::path& dataset, int part) {
  std::filesystem::path file = dataset;
  const std::filesystem::path base = m_path.parent_path().empty() ? "." : m_path.parent_path();
  std::error_code ec;
  const auto relative = std::filesystem::relative(dataset, base, ec);
  if (!ec && !relative.empty() && *relative.begin() != "..")
    file = relative;
  m_entries.push_back({time, part, file});
}

void PvdWriter::write() const {
  std::string text = fmt::format("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
                                 "byte_order=\"{}\">\n  <Collection>\n",
                                 detail::vtk_byte_order());
  for (const auto& e : m_entries)
    text += fmt::format("    <DataSet timestep=\"{}\" group=\"\" part=\"{}\" file=\"{}\"/>\n", e.time, e.part,
                        detail::xml_escape(e.file.generic_string()));
  text += "  </Collection>\n</VTKFile>\n";
  AtomicFile out(m_path);
  out.stream() << text;
  out.commit();
}

} // namespace framesim::io
