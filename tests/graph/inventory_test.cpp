// The host inventory: addresses per host, every error at its line and column.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "graph/loader/inventory.hpp"

namespace ptg::graph {
namespace {

namespace fs = std::filesystem;

class InventoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    file_ = fs::temp_directory_path() / ("ptg_inventory_" + std::to_string(getpid()) + ".yaml");
  }
  void TearDown() override { fs::remove(file_); }
  Inventory load(const std::string& text) {
    std::ofstream(file_) << text;
    diagnostics_ = Diagnostics();
    return load_inventory_file(file_, diagnostics_);
  }
  fs::path file_;
  Diagnostics diagnostics_;
};

TEST_F(InventoryTest, ReadsAddressesAndSsh) {
  const auto inv = load(
      "hosts:\n  master: { address: 10.0.0.1, ssh: ptg@master }\n"
      "  client1:\n    address: 10.0.0.2\n");
  EXPECT_FALSE(diagnostics_.has_errors()) << diagnostics_.format();
  ASSERT_EQ(inv.hosts.size(), 2U);
  EXPECT_EQ(inv.hosts.at("master").address, "10.0.0.1");
  EXPECT_EQ(inv.hosts.at("master").ssh, "ptg@master");
  EXPECT_EQ(inv.hosts.at("client1").address, "10.0.0.2");
  EXPECT_EQ(inv.hosts.at("client1").where.line, 3);
}

TEST_F(InventoryTest, EveryErrorNamesItsPlace) {
  const auto inv = load(
      "hosts:\n  a: { address: 10.0.0.300 }\n  b: { adress: 10.0.0.2 }\n"
      "  c: { ssh: x }\n  d: { address: 10.0.0.4 }\n");
  const auto e = diagnostics_.format();
  EXPECT_NE(e.find(":2:17: error: hosts.a.address: '10.0.0.300' is not an IPv4 address"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find(":3:8: error: hosts.b.adress: unknown key"), std::string::npos) << e;
  EXPECT_NE(e.find(":4:3: error: hosts.c.address: missing"), std::string::npos) << e;
  // What was right is kept.
  ASSERT_EQ(inv.hosts.size(), 1U);
  EXPECT_EQ(inv.hosts.at("d").address, "10.0.0.4");
}

TEST_F(InventoryTest, TheTimeServerAndUnknownKeys) {
  auto inv = load("hosts:\n  m: { address: 10.0.0.1 }\nntp: 10.0.0.250\n");
  EXPECT_FALSE(diagnostics_.has_errors()) << diagnostics_.format();
  EXPECT_EQ(inv.ntp, "10.0.0.250");
  inv = load("hosts:\n  m: { address: 10.0.0.1 }\n");
  EXPECT_EQ(inv.ntp, "");
  inv = load("hosts:\n  m: { address: 10.0.0.1 }\nntp: [a, b]\nntpd: x\n");
  const auto e = diagnostics_.format();
  EXPECT_NE(e.find(":3:6: error: ntp: expected the NTP server's address or name"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find(":4:1: error: ntpd: unknown key"), std::string::npos) << e;
  EXPECT_EQ(inv.hosts.size(), 1U) << "the hosts are kept";
}

TEST_F(InventoryTest, WrongShapesAndFiles) {
  load("- master\n");
  EXPECT_NE(diagnostics_.format().find("expected a mapping hosts:"), std::string::npos);
  load("hosts: { a: [1, 2\n");
  EXPECT_NE(diagnostics_.format().find(file_.string() + ":"), std::string::npos)
      << diagnostics_.format();
  Diagnostics d;
  load_inventory_file("/nonexistent/inventory.yaml", d);
  EXPECT_EQ(d.format(), "/nonexistent/inventory.yaml: error: host inventory does not exist\n");
}

}  // namespace
}  // namespace ptg::graph
