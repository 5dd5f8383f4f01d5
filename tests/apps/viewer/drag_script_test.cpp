// parse_drag_script and parse_rebuild_script: the texts of --drag "x,y,z:dx,dy,dz" and --rebuild "K:N:type", and
// the message of every way they can be wrong.
#include <gtest/gtest.h>

#include <string>

#include "core/drag_script.hpp"
#include "core/rebuild_script.hpp"
#include "framesim/core/error.hpp"

namespace framesim::viewer {
namespace {

TEST(ViewerDragScript, ParsesSixNumbers) {
  const DragScript s = parse_drag_script("0.5,1,2:0,0,0.25");
  EXPECT_EQ(s.point, Eigen::Vector3d(0.5, 1.0, 2.0));
  EXPECT_EQ(s.offset, Eigen::Vector3d(0.0, 0.0, 0.25));
}

TEST(ViewerDragScript, AcceptsNegativesExponentsSignsAndSpaces) {
  const DragScript s = parse_drag_script("  -1.5e-2 , +3,\t-0 :  1E3,-2.5e+1 ,  .5  ");
  EXPECT_EQ(s.point, Eigen::Vector3d(-1.5e-2, 3.0, -0.0));
  EXPECT_EQ(s.offset, Eigen::Vector3d(1e3, -25.0, 0.5));
}

/// The InputError message of `text`, or "" if it parsed.
std::string error_of(const std::string& text) {
  try {
    parse_drag_script(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void expect_error(const std::string& text, const std::string& found) {
  const std::string message = error_of(text);
  ASSERT_FALSE(message.empty()) << "accepted: " << text;
  // Names the option, quotes the text, says what is expected and what was found.
  EXPECT_NE(message.find("--drag \"" + text + "\""), std::string::npos) << message;
  EXPECT_NE(message.find("expected \"x,y,z:dx,dy,dz\" (six numbers in metres)"), std::string::npos) << message;
  EXPECT_NE(message.find("got " + found), std::string::npos) << message;
}

TEST(ViewerDragScript, MissingOrRepeatedColon) {
  expect_error("1,2,3", "no ':'");
  expect_error("1,2,3,0,0,1", "no ':'");
  expect_error("", "no ':'");
  expect_error("1,2,3:0,0,1:5", "2 ':'");
}

TEST(ViewerDragScript, WrongCountOnEitherSide) {
  expect_error("1,2:0,0,1", "2 numbers before ':'");
  EXPECT_EQ(error_of("1,2:0,0,1"), "--drag \"1,2:0,0,1\": expected \"x,y,z:dx,dy,dz\" (six numbers in metres), got 2 "
                                   "numbers before ':'");
  expect_error("1,2,3,4:0,0,1", "4 numbers before ':'");
  expect_error("1,2,3:1", "1 number after ':'");
  expect_error(":0,0,1", "nothing before ':'");
  expect_error("1,2,3:  ", "nothing after ':'");
  expect_error("1,,3:0,0,1", "an empty field before ':'");
}

TEST(ViewerDragScript, NonNumbers) {
  expect_error("1,x,3:0,0,1", "\"x\", which is not a number");
  expect_error("1,2,3:0,0,1m", "\"1m\", which is not a number");
  expect_error("1,2,3:0,0 5,1", "\"0 5\", which is not a number");
  expect_error("+-1,2,3:0,0,1", "\"+-1\", which is not a number");
  expect_error("1,2,3:0,0,+", "\"+\", which is not a number");
  expect_error("0x10,2,3:0,0,1", "\"0x10\", which is not a number");
}

TEST(ViewerDragScript, NonFiniteNumbers) {
  expect_error("nan,2,3:0,0,1", "\"nan\", which is not finite");
  expect_error("1,2,3:0,inf,1", "\"inf\", which is not finite");
  expect_error("1,2,3:0,0,-Infinity", "\"-Infinity\", which is not finite");
  expect_error("1e999,2,3:0,0,1", "\"1e999\", which is out of range");
}

} // namespace
} // namespace framesim::viewer

// The --rebuild option's parser.

namespace framesim::viewer {
namespace {

TEST(ViewerRebuildScript, ParsesFrameCountAndType) {
  const RebuildScript a = parse_rebuild_script("3:12");
  EXPECT_EQ(a.at_frame, 3);
  EXPECT_EQ(a.frames, 12);
  EXPECT_EQ(a.shape_type, 0);
  EXPECT_EQ(parse_rebuild_script("0:1:hat").shape_type, 2);
  EXPECT_EQ(parse_rebuild_script("0:1:shepard").shape_type, 1);
  EXPECT_EQ(parse_rebuild_script("0:1:harmonic").shape_type, 3);
  const auto message = [](const std::string& text) {
    try {
      (void)parse_rebuild_script(text);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("3"), "--rebuild \"3\": expected \"K:N[:voronoi|shepard|hat|harmonic]\" (rebuild at rendered "
                          "frame K >= 0 "
                          "with N >= 1 frames): 1 fields");
  EXPECT_NE(message("3:0").find("\"0\" is not an integer >= 1"), std::string::npos);
  EXPECT_NE(message("-1:4").find("\"-1\" is not an integer >= 0"), std::string::npos);
  EXPECT_NE(message("1:4x").find("\"4x\" is not an integer"), std::string::npos);
  EXPECT_NE(message("1:4:cubic").find("unknown shape-function type \"cubic\""), std::string::npos);
  EXPECT_NE(message("1:4:hat:9").find("4 fields"), std::string::npos);
}

} // namespace
} // namespace framesim::viewer
