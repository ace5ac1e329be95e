// ptg_reflect_gen on IDL it must accept (comments, nested modules, arrays, bounded sequences)
// and IDL it must refuse with file:line.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "graph/process/child_process.hpp"
#include "tests/support/files.hpp"

namespace ptg {
namespace {

class ReflectGen : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("ptg_reflect_gen_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // Writes `idl` to a file and runs the generator on it; returns its exit status.
  int run(const std::string& idl) {
    { std::ofstream(dir_ / "input.idl") << idl; }
    graph::ChildProcess gen(
        {.executable = PTG_REFLECT_GEN,
         .args = {(dir_ / "out").string(), "gen/", (dir_ / "input.idl").string()},
         .output = dir_ / "log.txt"});
    return gen.wait_for(std::chrono::seconds(30)).value_or(-1);
  }
  std::string read(const std::string& name) const { return testing::read_text(dir_ / name); }

  std::filesystem::path dir_;
};

TEST_F(ReflectGen, ListsFieldsInOrderWithBounds) {
  ASSERT_EQ(run(R"(
#include "common.idl"
// a comment with struct in it
module outer { module inner {
/* block
   comment */
struct MessageHeader { int64 stamp_ns; };
enum Color { RED, GREEN,
  BLUE };
struct Thing {
  MessageHeader header;
  sequence<sequence<float, 3>, 7> nested;   // outer bound 7
  float corners_px[8];
  string<16> name;
  sequence<octet> data;
  Color color;
};
}; };
)"),
            0)
      << read("log.txt");
  const auto reflect = read("out/reflect.hpp");
  EXPECT_NE(reflect.find("#include \"gen/input.h\""), std::string::npos);
  EXPECT_NE(reflect.find("kName = \"outer::inner::Thing\""), std::string::npos);
  EXPECT_NE(reflect.find("kTopic = true"), std::string::npos);
  EXPECT_NE(reflect.find("kFields = {\"header\", \"nested\", \"corners_px\", \"name\", \"data\", "
                         "\"color\"}"),
            std::string::npos)
      << reflect;
  EXPECT_NE(reflect.find("v(Field{\"nested\", 7}, m.nested());"), std::string::npos);
  EXPECT_NE(reflect.find("v(Field{\"data\", 0}, m.data());"), std::string::npos);
  EXPECT_NE(reflect.find("kNames = {\"RED\", \"GREEN\", \"BLUE\"}"), std::string::npos);
  EXPECT_NE(reflect.find("using TopicTypes = std::tuple<::outer::inner::Thing>;"),
            std::string::npos);
  EXPECT_NE(read("out/pubsub_traits.hpp").find("using type = ::outer::inner::ThingPubSubType;"),
            std::string::npos);
}

TEST_F(ReflectGen, RefusesWhatItDoesNotUnderstandWithFileAndLine) {
  EXPECT_EQ(run("module m {\nstruct A {\n  long x;\n};\ntypedef long B;\n};\n"), 2);
  EXPECT_NE(read("log.txt").find("input.idl:5: expected module, struct or enum, got 'typedef'"),
            std::string::npos)
      << read("log.txt");

  EXPECT_EQ(run("module m {\nstruct A {\n  @key long x;\n};\n};\n"), 2);
  EXPECT_NE(read("log.txt").find("input.idl:3: annotations are not supported"), std::string::npos)
      << read("log.txt");

  EXPECT_EQ(run("module m {\nstruct A {\n  long x;\n};\n"), 2);
  EXPECT_NE(read("log.txt").find("end of file inside module m"), std::string::npos)
      << read("log.txt");
}

}  // namespace
}  // namespace ptg
