// The component API's one-declaration-per-fact pieces: params bound to config fields (defaults
// from the struct, kinds from the field types, from() filling every field, enums by name) and
// typed port handles in contracts.
#include <gtest/gtest.h>

#include <string>

#include "components/api/component.hpp"
#include "components/api/param_table.hpp"
#include "idl/fastdds/perception.h"

namespace ptg::component {
namespace {

enum class Mode { kFast, kExact };

struct Inner {
  double q = 2.5;
};

struct Config {
  Inner inner;
  double rate_hz = 30;
  int hits = 3;
  std::size_t cap = 64;
  bool verbose = false;
  std::string frame = "world";
  std::string file;
  Mode mode = Mode::kExact;
  double mirror = 0;
};

const ParamTable<Config>& table() {
  static const auto t =
      ParamTable<Config>()
          .param("rate_hz", &Config::rate_hz, "Hz", {1, 200}, "output rate")
          .param(
              "q", [](Config & c) -> auto& { return c.inner.q; }, "m^2/s^3", {0, 10}, "noise")
          .param("hits", &Config::hits, "", {1, 100}, "hits")
          .param("cap", &Config::cap, "", {1, 1024}, "cap")
          .flag("verbose", &Config::verbose, "say more")
          .text("frame", &Config::frame, {}, "frame")
          .required("file", &Config::file, "", "input file")
          .choice("mode", &Config::mode, {{"fast", Mode::kFast}, {"exact", Mode::kExact}}, "mode")
          .then([](Config& c) { c.mirror = c.rate_hz * 2; });
  return t;
}

const ParamSpec& spec(const std::string& name) {
  for (const auto& s : table().specs()) {
    if (s.name == name) return s;
  }
  throw std::out_of_range(name);
}

TEST(ParamTable, DefaultsKindsAndRangesComeFromTheFieldsAndTheirDeclaration) {
  ASSERT_EQ(table().specs().size(), 8U);
  EXPECT_EQ(spec("rate_hz").kind, ParamKind::kDouble);
  EXPECT_EQ(std::get<double>(*spec("rate_hz").default_value), 30.0);
  EXPECT_EQ(spec("rate_hz").unit, "Hz");
  EXPECT_EQ(*spec("rate_hz").min, 1);
  EXPECT_EQ(*spec("rate_hz").max, 200);
  EXPECT_EQ(std::get<double>(*spec("q").default_value), 2.5) << "a nested field's default";
  EXPECT_EQ(spec("hits").kind, ParamKind::kInt);
  EXPECT_EQ(std::get<std::int64_t>(*spec("hits").default_value), 3);
  EXPECT_EQ(spec("cap").kind, ParamKind::kInt);
  EXPECT_EQ(std::get<bool>(*spec("verbose").default_value), false);
  EXPECT_EQ(std::get<std::string>(*spec("frame").default_value), "world");
  EXPECT_FALSE(spec("file").default_value.has_value()) << "required: the graph gives it";
  EXPECT_EQ(spec("mode").kind, ParamKind::kString);
  EXPECT_EQ(spec("mode").choices, (std::vector<std::string>{"fast", "exact"}));
  EXPECT_EQ(std::get<std::string>(*spec("mode").default_value), "exact");
}

TEST(ParamTable, FromFillsEveryBoundFieldAndThenTheDerivedOnes) {
  const Params given({{"rate_hz", 12.5},
                      {"q", 0.25},
                      {"hits", std::int64_t{7}},
                      {"cap", std::int64_t{9}},
                      {"verbose", true},
                      {"frame", std::string("map")},
                      {"file", std::string("x.yaml")},
                      {"mode", std::string("fast")}});
  const Config c = table().from(given);
  EXPECT_EQ(c.rate_hz, 12.5);
  EXPECT_EQ(c.inner.q, 0.25);
  EXPECT_EQ(c.hits, 7);
  EXPECT_EQ(c.cap, 9U);
  EXPECT_TRUE(c.verbose);
  EXPECT_EQ(c.frame, "map");
  EXPECT_EQ(c.file, "x.yaml");
  EXPECT_EQ(c.mode, Mode::kFast);
  EXPECT_EQ(c.mirror, 25.0);
}

TEST(ParamTable, AMissingOrMistypedParamIsAnErrorNamingIt) {
  const Params missing({{"rate_hz", 12.5}});
  try {
    (void)table().from(missing);
    FAIL() << "from() accepted params without 'q'";
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("'q'"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)ParamTable<Config>()
                   .param("x", &Config::rate_hz, "", {0, 1}, "")
                   .param("x", &Config::hits, "", {0, 1}, ""),
               std::invalid_argument)
      << "one name bound twice";
}

constexpr In<msg::Detections> kDetections{"detections"};
constexpr Out<msg::Tracks> kTracks{"tracks"};

TEST(TypedPorts, AContractTakesItsPortNamesAndTypesFromTheHandles) {
  static_assert(port_type_name<msg::Tracks>() == "Tracks");
  const auto c = Contract("test.typed", "typed ports")
                     .input(kDetections, "in")
                     .output(kTracks, traffic::fixed(10, 1), "out")
                     .params(table());
  ASSERT_NE(c.find_input("detections"), nullptr);
  EXPECT_EQ(c.find_input("detections")->message_type, "Detections");
  ASSERT_NE(c.find_output("tracks"), nullptr);
  EXPECT_EQ(c.find_output("tracks")->message_type, "Tracks");
  EXPECT_EQ(c.params().size(), 8U);
  EXPECT_THROW(
      Contract("test.clash", "")
          .input(kDetections, "")
          .params(ParamTable<Config>().param("detections", &Config::rate_hz, "", {0, 1}, "")),
      std::invalid_argument)
      << "a param named like a port";
}

}  // namespace
}  // namespace ptg::component
