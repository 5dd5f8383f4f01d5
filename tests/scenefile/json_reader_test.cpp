// JsonNode's JSON pointers in messages: members, array elements and keys that RFC 6901 escapes ('~' as ~0,
// '/' as ~1), and the pointer of a duplicate key found while parsing.
#include <string>

#include <gtest/gtest.h>

#include "framesim/core/error.hpp"
#include "framesim/scenefile/json_reader.hpp"

namespace framesim::scenefile {
namespace {

TEST(JsonPointer, MembersAndElementsAreEscaped) {
  const nlohmann::json doc = nlohmann::json::parse(R"({"a/b": [{"c~d": 1}], "plain": 2})");
  const JsonNode root(doc, "scene.json");
  EXPECT_EQ(root.pointer(), "");
  EXPECT_EQ(root.at("plain").pointer(), "/plain");
  const JsonNode element = root.at("a/b").elements().at(0);
  EXPECT_EQ(element.pointer(), "/a~1b/0");
  EXPECT_EQ(element.at("c~d").pointer(), "/a~1b/0/c~0d");
  // The pointer finds the value it names.
  EXPECT_EQ(doc.at(nlohmann::json::json_pointer(element.at("c~d").pointer())), 1);
}

TEST(JsonPointer, UnknownKeyIsEscaped) {
  const nlohmann::json doc = nlohmann::json::parse(R"({"x": {"we/ird~": 1}})");
  const JsonNode x = JsonNode(doc, "scene.json").at("x");
  try {
    x.allow_keys({"count"});
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scene.json: unknown key /x/we~1ird~0"), std::string::npos) << e.what();
  }
}

TEST(JsonPointer, DuplicateKeyNamesItsEscapedPointer) {
  try {
    (void)parse_json(R"({"a/b": [{"k~": 1, "k~": 2}]})", "scene.json");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("duplicate key /a~1b/0/k~0"), std::string::npos) << e.what();
  }
}

} // namespace
} // namespace framesim::scenefile
