// parse_drag_script: the text of --drag "x,y,z:dx,dy,dz", and the message of every way it can be wrong.
#include <gtest/gtest.h>

#include <string>

#include "core/drag_script.hpp"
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
