#include "core/yaml_reader.h"

#include <gtest/gtest.h>

#include "binpick/core/error.h"

namespace binpick::yaml {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(YamlReader, MissingKeyNamesFileAndPath) {
  const Node n = Node::load_string("bin:\n  size: [1, 2, 3]\n", "cell.yaml");
  const std::string e = error_of([&] { n["bin"]["pose"]; });
  EXPECT_NE(e.find("cell.yaml: bin"), std::string::npos) << e;
  EXPECT_NE(e.find("missing key 'pose'"), std::string::npos) << e;
}

TEST(YamlReader, RangeErrorNamesIndexAndLine) {
  const Node n = Node::load_string("bin:\n  size: [1, 2, 350]\n", "cell.yaml");
  const std::string e = error_of([&] { n["bin"]["size"].at(2).num_in(0.01, 5, "m"); });
  EXPECT_NE(e.find("bin.size[2] (line 2)"), std::string::npos) << e;
  EXPECT_NE(e.find("must be in [0.01, 5] m, got 350"), std::string::npos) << e;
}

TEST(YamlReader, SyntaxErrorHasLine) {
  const std::string e = error_of([] { Node::load_string("a: [1, 2\nb: 3\n", "bad.yaml"); });
  EXPECT_NE(e.find("bad.yaml: line"), std::string::npos) << e;
}

TEST(YamlReader, NonNumbersAndNonFiniteRejected) {
  const Node n = Node::load_string("a: abc\nb: .nan\nc: 1e400\n", "f.yaml");
  EXPECT_THROW(n["a"].num(), InputError);
  EXPECT_THROW(n["b"].num(), InputError);
  EXPECT_THROW(n["c"].num(), InputError);
}

TEST(YamlReader, PoseInMillimetresIsCaught) {
  const Node n = Node::load_string("p: {xyz: [350, 0, 120], quat_wxyz: [1, 0, 0, 0]}\n", "f.yaml");
  const std::string e = error_of([&] { n["p"].pose(nullptr, 5.0); });
  EXPECT_NE(e.find("millimetres"), std::string::npos) << e;
}

TEST(YamlReader, MissingFileIsAnInputError) {
  const std::string e = error_of([] { Node::load_file("/nonexistent/x.yaml"); });
  EXPECT_NE(e.find("/nonexistent/x.yaml: no such file"), std::string::npos) << e;
}

}  // namespace
}  // namespace binpick::yaml
