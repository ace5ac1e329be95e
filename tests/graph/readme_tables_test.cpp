// The README tables of ports and params are the contracts' (graph/docs/contract_tables): every
// marked table in components/ is what its contract generates today, and every component type
// has one. A README that differs fails here; `ptgraph components --readme FILE...` refreshes it.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "components/api/registry.hpp"
#include "graph/docs/contract_tables.hpp"
#include "tests/support/files.hpp"

namespace ptg::graph {
namespace {

namespace fs = std::filesystem;

TEST(ContractTables, AMarkedTableIsRegeneratedFromItsContract) {
  const std::string readme =
      "# relay\n\nIt relays.\n\n<!-- contract: util.relay -->\n| stale | table |\n"
      "<!-- end contract -->\n\nMore prose.\n";
  const auto refreshed = refresh_contract_tables(readme, component::builtin_registry());
  EXPECT_TRUE(refreshed.errors.empty());
  EXPECT_EQ(refreshed.types, std::vector<std::string>{"util.relay"});
  EXPECT_EQ(refreshed.text,
            "# relay\n\nIt relays.\n\n<!-- contract: util.relay -->\n"
            "| | name | type | default | unit | range / choices | doc |\n"
            "|---|---|---|---|---|---|---|\n"
            "| in | `in` | Probe | | | | any Probe stream |\n"
            "| out | `out` | Probe | | | | the same messages, at their size and rate |\n"
            "<!-- end contract -->\n\nMore prose.\n");
  EXPECT_EQ(refresh_contract_tables(refreshed.text, component::builtin_registry()).text,
            refreshed.text)
      << "refreshing twice changes nothing";
}

TEST(ContractTables, ParamsShowKindDefaultUnitRangeAndChoices) {
  const auto* tracker = component::builtin_registry().find("tracker.people");
  ASSERT_NE(tracker, nullptr);
  const auto table = contract_table(*tracker);
  EXPECT_NE(table.find("| param | `rate_hz` | double | `30` | Hz | 1..200 | output rate |"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("| param | `association` | string | `hungarian` | | `hungarian`, "
                       "`greedy` |"),
            std::string::npos)
      << table;
  const auto* counter = component::builtin_registry().find("counter.flow");
  ASSERT_NE(counter, nullptr);
  EXPECT_NE(contract_table(*counter).find("| param | `zones` | string | (required) |"),
            std::string::npos);
}

TEST(ContractTables, MisplacedMarkersAreErrorsByLine) {
  const auto& r = component::builtin_registry();
  const auto unknown = refresh_contract_tables(
      "a\n<!-- contract: util.nothing -->\n"
      "<!-- end contract -->\n",
      r);
  ASSERT_EQ(unknown.errors.size(), 1U);
  EXPECT_EQ(unknown.errors[0],
            "2: no component type 'util.nothing' (ptgraph components lists them)");
  const auto unclosed = refresh_contract_tables("<!-- contract: util.relay -->\nrest\n", r);
  ASSERT_EQ(unclosed.errors.size(), 1U);
  EXPECT_EQ(unclosed.errors[0].substr(0, 2), "1:");
  const auto stray = refresh_contract_tables("x\n<!-- end contract -->\n", r);
  ASSERT_EQ(stray.errors.size(), 1U);
  EXPECT_EQ(stray.errors[0].substr(0, 2), "2:");
}

TEST(ContractTables, EveryComponentReadmeHoldsItsContractsTablesAsGenerated) {
  std::map<std::string, fs::path> documented;
  for (const auto& family : fs::directory_iterator(fs::path(PTG_SOURCE_DIR) / "components")) {
    const auto readme = family.path() / "README.md";
    if (!fs::exists(readme)) continue;
    SCOPED_TRACE(readme.string());
    const std::string text = testing::read_text(readme);
    const auto refreshed = refresh_contract_tables(text, component::builtin_registry());
    for (const auto& e : refreshed.errors) ADD_FAILURE() << readme.string() << ":" << e;
    EXPECT_EQ(refreshed.text, text)
        << readme.string()
        << ": a table differs from its contract; run `ptgraph components --readme "
        << readme.string() << "`";
    for (const auto& type : refreshed.types) {
      const auto [it, fresh] = documented.emplace(type, readme);
      EXPECT_TRUE(fresh) << type << " has tables in " << it->second << " and " << readme;
    }
  }
  for (const auto& c : component::builtin_registry().contracts()) {
    if (c.type().starts_with("test.")) continue;
    EXPECT_TRUE(documented.contains(c.type()))
        << c.type() << " has no '<!-- contract: " << c.type() << " -->' table in its README";
  }
}

}  // namespace
}  // namespace ptg::graph
