#include "step_log.hpp"

#include <fstream>
#include <string>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/io/atomic_file.hpp"

namespace framesim::cli {

StepLog::StepLog(std::filesystem::path file) : m_file(std::move(file)) {
  m_out.open(m_file, io::OutputStream::Mode::TRUNCATE);
}

StepLog::StepLog(std::filesystem::path file, int last_step, nlohmann::json& kept) : m_file(std::move(file)) {
  kept = nlohmann::json::array();
  std::ifstream in(m_file);
  if (!in)
    throw InputError(fmt::format("'{}': missing, so the run cannot be continued", m_file.string()));
  std::string text;
  std::string line;
  for (int step = 1; step <= last_step; ++step) {
    nlohmann::json report;
    if (std::getline(in, line))
      report = nlohmann::json::parse(line, nullptr, false);
    if (report.is_discarded() || !report.is_object() || report.value("step", -1) != step)
      throw InputError(
          fmt::format("'{}': no complete report of step {}, which the run to continue made", m_file.string(), step));
    text += line + '\n';
    kept.push_back(std::move(report));
  }
  in.close();
  {
    io::AtomicFile out(m_file);
    out.stream() << text;
    out.commit();
  }
  open_for_append();
}

void StepLog::open_for_append() {
  m_out.open(m_file, io::OutputStream::Mode::APPEND);
}

void StepLog::append(const nlohmann::json& step) {
  const std::string line = step.dump() + '\n';
  m_out.write(line.data(), static_cast<std::streamsize>(line.size()));
  m_out.flush();
  if (!m_out)
    throw InputError(fmt::format("cannot write '{}'", m_file.string()));
}

} // namespace framesim::cli
