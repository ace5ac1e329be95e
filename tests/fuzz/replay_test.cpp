// Runs the loader's fuzz target over every graph in configs/ and over 20,000 deterministic
// mutations of them (byte flips, truncations, duplications, inserted YAML punctuation), so that
// CI exercises it under ASan + UBSan even where libFuzzer is not installed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "tests/support/files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;

std::vector<std::string> corpus() {
  std::vector<std::string> texts;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(PTG_SOURCE_DIR) / "configs")) {
    if (e.path().extension() != ".yaml") continue;
    texts.push_back(ptg::testing::read_text(e.path()));
  }
  return texts;
}

int run(const std::string& text) {
  return LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
}

TEST(GraphLoaderFuzzReplay, CorpusAndMutationsNeverCrash) {
  const auto texts = corpus();
  ASSERT_GE(texts.size(), 20U);
  for (const auto& t : texts) EXPECT_EQ(run(t), 0);

  std::mt19937 rng(20261213);
  constexpr const char kPunctuation[] = "{}[]:,-#&*!|>'\"%@`\t\n \\\x80\xff";
  for (int i = 0; i < 20000; ++i) {
    std::string t = texts[rng() % texts.size()];
    const int edits = 1 + static_cast<int>(rng() % 8);
    for (int e = 0; e < edits && !t.empty(); ++e) {
      const std::size_t at = rng() % t.size();
      switch (rng() % 5) {
        case 0:
          t[at] = static_cast<char>(rng());
          break;
        case 1:
          t.insert(at, 1, kPunctuation[rng() % (sizeof kPunctuation - 1)]);
          break;
        case 2:
          t.erase(at, 1 + rng() % 16);
          break;
        case 3:
          t.insert(at, t.substr(at, rng() % 64));
          break;
        default:
          t.resize(at);
          break;
      }
    }
    ASSERT_EQ(run(t), 0);
  }
}

}  // namespace
