// The library logger: replacing it keeps the old one alive for threads that still hold it; Progress reports.
#include <gtest/gtest.h>

#include <memory>
#include <sstream>

#include <spdlog/sinks/ostream_sink.h>

#include "framesim/core/log.hpp"

namespace framesim {
namespace {

std::shared_ptr<spdlog::logger> stream_logger(std::ostringstream& out) {
  auto log = std::make_shared<spdlog::logger>("framesim", std::make_shared<spdlog::sinks::ostream_sink_mt>(out));
  log->set_pattern("%v");
  log->set_level(spdlog::level::info);
  return log;
}

TEST(Logger, AReplacedLoggerStaysUsableThroughAnOldReference) {
  std::ostringstream first, second;
  set_logger(stream_logger(first));
  spdlog::logger& held = logger(); // what a worker thread holds while the logger is replaced
  set_logger(stream_logger(second));
  held.info("still alive"); // would be a use after free if set_logger destroyed it (ASan checks)
  logger().info("new");
  set_logger(nullptr);
  EXPECT_EQ(first.str(), "still alive\n");
  EXPECT_EQ(second.str(), "new\n");
}

TEST(Logger, ProgressReportsEachStepOnceAndFinishes) {
  std::ostringstream out;
  set_logger(stream_logger(out));
  {
    Progress progress("stage", 4, 25);
    for (int i = 0; i < 4; ++i)
      progress.advance();
    progress.finish();
    progress.finish(); // once only
  }
  set_logger(nullptr);
  const std::string text = out.str();
  EXPECT_NE(text.find("stage: 25% (1/4)"), std::string::npos) << text;
  EXPECT_NE(text.find("stage: 75% (3/4)"), std::string::npos) << text;
  EXPECT_EQ(text.find("stage: 100%"), std::string::npos) << "the completion line says done, not 100%";
  EXPECT_NE(text.find("stage: done in"), std::string::npos) << text;
  EXPECT_EQ(text.find("stage: done in"), text.rfind("stage: done in")) << text;
}

} // namespace
} // namespace framesim
