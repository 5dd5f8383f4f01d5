#include "framesim/core/log.hpp"

#include <atomic>
#include <chrono>
#include <mutex>
#include <vector>

#include <spdlog/sinks/stdout_color_sinks.h>

namespace framesim {

namespace {
std::mutex g_logger_mutex;
std::shared_ptr<spdlog::logger> g_logger;
/// Loggers replaced by set_logger(), kept until exit: another thread may still be writing through the reference
/// logger() gave it (the viewer swaps in a progress logger while its simulation thread logs).
std::vector<std::shared_ptr<spdlog::logger>> g_retired;

std::shared_ptr<spdlog::logger> default_logger() {
  auto sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  auto log = std::make_shared<spdlog::logger>("framesim", sink);
  log->set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  return log;
}
} // namespace

spdlog::logger& logger() {
  std::lock_guard lock(g_logger_mutex);
  if (!g_logger)
    g_logger = default_logger();
  return *g_logger;
}

void set_logger(std::shared_ptr<spdlog::logger> replacement) {
  std::lock_guard lock(g_logger_mutex);
  if (g_logger)
    g_retired.push_back(std::move(g_logger));
  g_logger = replacement ? std::move(replacement) : default_logger();
}

struct Progress::State {
  std::string stage;
  std::size_t total = 0;
  int step = 10;
  std::atomic<std::size_t> done{0};
  std::atomic<int> last_reported{0};
  bool finished = false;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
};

Progress::Progress(std::string stage, std::size_t total, int step_percent) : m_state(std::make_unique<State>()) {
  m_state->stage = std::move(stage);
  m_state->total = total;
  m_state->step = step_percent > 0 ? step_percent : 10;
}

void Progress::advance(std::size_t count) {
  if (m_state->total == 0)
    return;
  const std::size_t done = m_state->done.fetch_add(count) + count;
  const int percent = static_cast<int>(100.0 * static_cast<double>(done) / static_cast<double>(m_state->total));
  const int bucket = (percent / m_state->step) * m_state->step;
  int last = m_state->last_reported.load();
  while (bucket > last && bucket < 100) {
    if (m_state->last_reported.compare_exchange_weak(last, bucket)) {
      logger().info("{}: {}% ({}/{})", m_state->stage, bucket, done, m_state->total);
      break;
    }
  }
}

void Progress::finish() {
  if (m_state->finished || m_state->total == 0)
    return;
  m_state->finished = true;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_state->start).count();
  logger().info("{}: done in {:.2f} s", m_state->stage, seconds);
}

Progress::~Progress() = default;

} // namespace framesim
