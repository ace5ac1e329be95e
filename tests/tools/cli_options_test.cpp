// The option tables (tools/cli): each kind of value parsed and checked, the errors that name the
// option and what it expects, integers that never pass through double, the generated manual
// lines; and every command of ptgraph, pteval, ptsim and ptfloor showing every option of its
// table on its --help page.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "tests/support/run_program.hpp"
#include "tools/cli/exit_codes.hpp"
#include "tools/cli/options.hpp"
#include "tools/cli/text.hpp"
#include "tools/pteval/command_line.hpp"
#include "tools/ptfloor/command_line.hpp"
#include "tools/ptgraph/command_line.hpp"
#include "tools/ptsim/command_line.hpp"

namespace ptg {
namespace {

// The numbers scripts and tests compare: they never change.
static_assert(cli::exit_status::kSuccess == 0 && cli::exit_status::kUsage == 1);
static_assert(cli::exit_status::ptgraph::kSelfCheckFailed == 1);
static_assert(cli::exit_status::ptgraph::kInvalidGraph == 2);
static_assert(cli::exit_status::ptgraph::kNotRunnable == 2);
static_assert(cli::exit_status::ptgraph::kRunFailed == 3);
static_assert(cli::exit_status::ptgraph::kHostSilent == 3);
static_assert(cli::exit_status::pteval::kUnusableInput == 2);
static_assert(cli::exit_status::pteval::kGoalMissed == 4);
static_assert(cli::exit_status::ptsim::kInvalidScenario == 2);
static_assert(cli::exit_status::ptsim::kWriteFailed == 3);
static_assert(cli::exit_status::ptfloor::kNoFloor == 2);
static_assert(cli::exit_status::ptfloor::kCannotRead == 3);

// A command with one option of each kind.
struct Sample {
  cli::OptionTable table{{.program = "tool",
                          .command = "go",
                          .operands = "FILE",
                          .summary = "a sample",
                          .description = "Goes."}};
  cli::FlagOption quiet = table.flag("--quiet").help("say nothing");
  cli::IntegerOption threads =
      table.integer("--threads", "N", {1, 256}).help("worker threads").default_text("one per core");
  cli::IntegerOption origin = table.integer("--origin", "NS", {}).help("the start");
  cli::NumberOption speed = table.number("--speed", "X", cli::NumberRange::above_up_to(0, 1000))
                                .help("how fast")
                                .default_value(10);
  cli::NumberOption wait =
      table.number("--wait", "S", cli::NumberRange::at_least(0), "s").default_value(2.5);
  cli::TextOption peers = table.text("--peer", "ADDR").help("a peer").repeatable();
  cli::TextOption clock =
      table.choice("--clock", {"wall", "sim"}).help("the clock").default_value("wall");
  cli::PathOption out = table.path("-o", "OUT").help("where to write").required();
};

cli::ParsedArgs parse(const Sample& s, std::vector<std::string> args) {
  return s.table.parse(std::span<const std::string>(args));
}

// What parse() refuses `args` with.
std::string refusal(const Sample& s, std::vector<std::string> args) {
  try {
    (void)parse(s, std::move(args));
  } catch (const cli::UsageError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(OptionTable, ParsesEachKindAndKeepsOperandsInOrder) {
  const Sample s;
  const auto a = parse(
      s, {"in.yaml", "--quiet", "--threads", "8", "--speed", "2.5", "--peer", "10.0.0.1", "--clock",
          "sim", "-o", "out.svg", "--peer", "10.0.0.2", "-1.5=x", "--", "--not-an-option"});
  EXPECT_EQ(a.operands(), (std::vector<std::string>{"in.yaml", "-1.5=x", "--not-an-option"}));
  EXPECT_TRUE(a.value(s.quiet));
  EXPECT_EQ(a.value(s.threads), 8);
  EXPECT_DOUBLE_EQ(a.value(s.speed), 2.5);
  EXPECT_EQ(a.all(s.peers), (std::vector<std::string>{"10.0.0.1", "10.0.0.2"}));
  EXPECT_EQ(a.value(s.clock), "sim");
  EXPECT_EQ(a.value(s.out), std::filesystem::path("out.svg"));
  EXPECT_FALSE(a.help_requested());
}

TEST(OptionTable, DefaultsApplyWhenNotGivenAndTheLastValueWins) {
  const Sample s;
  const auto a = parse(s, {"-o", "a", "--speed", "3", "--speed", "4"});
  EXPECT_FALSE(a.has(s.quiet));
  EXPECT_FALSE(a.value(s.quiet));
  EXPECT_FALSE(a.has(s.threads));
  EXPECT_EQ(a.get(s.threads), std::nullopt);  // "one per core" is no value
  EXPECT_DOUBLE_EQ(a.value(s.wait), 2.5);
  EXPECT_EQ(a.value(s.clock), "wall");
  EXPECT_DOUBLE_EQ(a.value(s.speed), 4);
  EXPECT_TRUE(a.all(s.peers).empty());
  EXPECT_THROW((void)a.value(s.threads), std::logic_error);
}

TEST(OptionTable, BigIntegersArePreservedExactly) {
  const Sample s;
  constexpr std::int64_t kOrigin = 1797906305061769987;
  // Through double it would come back a multiple of 256 ns away.
  ASSERT_NE(static_cast<std::int64_t>(static_cast<double>(kOrigin)), kOrigin);
  EXPECT_EQ(parse(s, {"-o", "a", "--origin", "1797906305061769987"}).value(s.origin), kOrigin);
  EXPECT_EQ(parse(s, {"-o", "a", "--origin", "-9223372036854775808"}).value(s.origin),
            std::numeric_limits<std::int64_t>::min());
  // ptgraph run's own table.
  const tools::RunOptions run;
  const std::vector<std::string> args{"g.yaml", "--local", "--clock-origin", "1797906305061769987"};
  EXPECT_EQ(run.table.parse(std::span<const std::string>(args)).value(run.clock_origin), kOrigin);
}

TEST(OptionTable, MalformedValuesNameTheOptionAndWhatItExpects) {
  const Sample s;
  EXPECT_EQ(refusal(s, {"-o", "a", "--threads", "2.5"}),
            "go: --threads: expected an integer in 1..256, got '2.5'");
  EXPECT_EQ(refusal(s, {"-o", "a", "--threads", "1e2"}),
            "go: --threads: expected an integer in 1..256, got '1e2'");
  EXPECT_EQ(refusal(s, {"-o", "a", "--origin", "99999999999999999999"}),
            "go: --origin: expected an integer, got '99999999999999999999'");
  EXPECT_EQ(refusal(s, {"-o", "a", "--speed", "fast"}),
            "go: --speed: expected a number in (0, 1000], got 'fast'");
  EXPECT_EQ(refusal(s, {"-o", "a", "--speed", "nan"}),
            "go: --speed: expected a number in (0, 1000], got 'nan'");
  EXPECT_EQ(refusal(s, {"-o", "a", "--clock", "fast"}),
            "go: --clock: expected wall or sim, got 'fast'");
  EXPECT_EQ(refusal(s, {"-o", ""}), "go: -o: expected a non-empty OUT, got ''");
  EXPECT_EQ(refusal(s, {"-o", "a", "--threads"}),
            "go: --threads needs a value: an integer in 1..256");
  EXPECT_EQ(refusal(s, {"in.yaml"}), "go: -o OUT is required");
}

TEST(OptionTable, RangesAreCheckedAtBothEnds) {
  const Sample s;
  EXPECT_EQ(refusal(s, {"-o", "a", "--threads", "0"}),
            "go: --threads: expected an integer in 1..256, got '0'");
  EXPECT_EQ(refusal(s, {"-o", "a", "--threads", "257"}),
            "go: --threads: expected an integer in 1..256, got '257'");
  EXPECT_EQ(parse(s, {"-o", "a", "--threads", "256"}).value(s.threads), 256);
  EXPECT_EQ(refusal(s, {"-o", "a", "--speed", "0"}),
            "go: --speed: expected a number in (0, 1000], got '0'");
  EXPECT_DOUBLE_EQ(parse(s, {"-o", "a", "--speed", "1000"}).value(s.speed), 1000);
  EXPECT_EQ(refusal(s, {"-o", "a", "--wait", "-0.5"}),
            "go: --wait: expected a number >= 0 s, got '-0.5'");
  EXPECT_DOUBLE_EQ(parse(s, {"-o", "a", "--wait", "0"}).value(s.wait), 0);
}

TEST(OptionTable, UnknownOptionsNameTheClosestKnownOne) {
  const Sample s;
  EXPECT_EQ(refusal(s, {"--thread", "2"}),
            "go: unknown option '--thread'; did you mean '--threads'?");
  EXPECT_EQ(refusal(s, {"--bogus"}), "go: unknown option '--bogus'");
  EXPECT_EQ(refusal(s, {"--sped", "2"}), "go: unknown option '--sped'; did you mean '--speed'?");
  EXPECT_EQ(refusal(s, {"--wiat", "2"}), "go: unknown option '--wiat'; did you mean '--wait'?");
  EXPECT_EQ(refusal(s, {"-x"}), "go: unknown option '-x'");
  EXPECT_EQ(cli::closest_name("valdate", std::vector<std::string>{"plan", "validate", "dot"}),
            "validate");
  EXPECT_EQ(cli::closest_name("frobnicate", std::vector<std::string>{"plan", "validate"}), "");
}

TEST(OptionTable, HelpStopsParsing) {
  const Sample s;
  EXPECT_TRUE(parse(s, {"--help", "--bogus"}).help_requested());
  EXPECT_TRUE(parse(s, {"-h"}).help_requested());  // before the required -o is missed
}

TEST(OptionTable, DeclaringANameTwiceIsAMistakeInTheTable) {
  cli::OptionTable table(
      {.program = "tool", .command = "go", .operands = "", .summary = "", .description = ""});
  (void)table.flag("--json");
  EXPECT_THROW((void)table.flag("--json"), std::logic_error);
  EXPECT_THROW((void)table.flag("--other").alias("-h"), std::logic_error);
}

TEST(OptionTable, WritesTheSynopsisAndTheOptionLines) {
  const Sample s;
  EXPECT_EQ(s.table.synopsis(4, 60),
            "    tool go FILE -o OUT [--quiet] [--threads N]\n"
            "            [--origin NS] [--speed X] [--wait S]\n"
            "            [--peer ADDR]... [--clock wall|sim]\n");
  EXPECT_EQ(s.table.options_text(4, 72),
            "    --quiet           say nothing\n"
            "    --threads N       worker threads; N in 1..256, default one per core\n"
            "    --origin NS       the start\n"
            "    --speed X         how fast; X in (0, 1000], default 10\n"
            "    --wait S          S >= 0 s, default 2.5 s\n"
            "    --peer ADDR       a peer; repeatable\n"
            "    --clock wall|sim  the clock; default wall\n"
            "    -o OUT            where to write; required\n"
            "    -h, --help        print this page and exit\n");
  // A help too long for the line wraps under its column; a name too long for the column gets a
  // line of its own.
  cli::OptionTable table(
      {.program = "tool", .command = "go", .operands = "", .summary = "", .description = ""});
  (void)table.path("--a-very-long-option-name", "FILE").help("short");
  (void)table.flag("--x").help("one two three four five six seven eight nine ten eleven");
  EXPECT_EQ(table.options_text(2, 40, /*with_help=*/false),
            "  --a-very-long-option-name FILE\n"
            "                        short\n"
            "  --x                   one two three\n"
            "                        four five six\n"
            "                        seven eight nine\n"
            "                        ten eleven\n");
}

TEST(ManualText, WrapsWordsAndIndentsLines) {
  EXPECT_EQ(cli::wrap_words(cli::split_words("aa bb cc dd"), "  x", 4, 9),
            "  x aa bb\n    cc dd\n");
  EXPECT_EQ(cli::indented("a\n\nb", 2), "  a\n\n  b\n");
}

// `PROGRAM COMMAND --help` for every command: exit 0, and every option of the command's table
// on a line of its own in OPTIONS ("    --threads N  ..."). The program's manual lists them too,
// under the command (at 8 spaces), --help aside.
void expect_every_option_shown(const std::string& program, const std::vector<std::string>& command,
                               const cli::OptionTable& table, const std::string& manual) {
  auto args = command;
  args.emplace_back("--help");
  const auto page = testing::run_program(program, args);
  const std::string name = command.empty() ? "(no command)" : command[0];
  ASSERT_EQ(page.status, 0) << name << ": " << page.output;
  EXPECT_NE(page.output.find("\nOPTIONS\n"), std::string::npos) << name;
  EXPECT_NE(page.output.find(table.synopsis(4, cli::kPageWidth)), std::string::npos)
      << name << ": " << page.output;
  const auto options = table.options();
  ASSERT_FALSE(options.empty());
  for (const auto& o : options) {
    EXPECT_NE(page.output.find("\n    " + o.usage()), std::string::npos)
        << name << ": " << o.name << " is not on its page:\n"
        << page.output;
    if (!command.empty() && o.name != "--help") {
      EXPECT_NE(manual.find("\n        " + o.usage()), std::string::npos)
          << name << ": " << o.name << " is not in the manual";
    }
  }
}

TEST(CommandPages, EveryPtgraphCommandShowsEveryOption) {
  const tools::CommandLine cli;
  const auto manual = testing::run_program(PTG_PTGRAPH, {"--help"});
  ASSERT_EQ(manual.status, 0);
  EXPECT_EQ(manual.output, tools::manual(cli));
  ASSERT_EQ(cli.commands().size(), 19U);
  for (const auto* table : cli.commands()) {
    expect_every_option_shown(PTG_PTGRAPH, cli::split_words(table->info().command), *table,
                              manual.output);
  }
}

TEST(CommandPages, EveryPtevalCommandShowsEveryOption) {
  const pteval::CommandLine cli;
  const auto manual = testing::run_program(PTG_PTEVAL, {"--help"});
  ASSERT_EQ(manual.status, 0);
  for (const auto* table : cli.commands()) {
    expect_every_option_shown(PTG_PTEVAL, {table->info().command}, *table, manual.output);
  }
}

TEST(CommandPages, EveryPtsimCommandShowsEveryOption) {
  const ptsim::CommandLine cli;
  const auto manual = testing::run_program(PTG_PTSIM, {"--help"});
  ASSERT_EQ(manual.status, 0);
  for (const auto* table : cli.commands()) {
    expect_every_option_shown(PTG_PTSIM, {table->info().command}, *table, manual.output);
  }
}

TEST(CommandPages, PtfloorShowsEveryOption) {
  const ptfloor::CommandLine cli;
  expect_every_option_shown(PTG_PTFLOOR, {}, cli.table, "");
}

// Every line of every page fits the page width.
TEST(CommandPages, NoLineIsWiderThanThePage) {
  std::vector<std::pair<std::string, std::vector<std::string>>> runs{{PTG_PTGRAPH, {"--help"}},
                                                                     {PTG_PTEVAL, {"--help"}},
                                                                     {PTG_PTSIM, {"--help"}},
                                                                     {PTG_PTFLOOR, {"--help"}}};
  for (const auto* t : tools::CommandLine().commands()) {
    auto args = cli::split_words(t->info().command);
    args.emplace_back("--help");
    runs.push_back({PTG_PTGRAPH, args});
  }
  for (const auto* t : pteval::CommandLine().commands()) {
    runs.push_back({PTG_PTEVAL, {t->info().command, "--help"}});
  }
  for (const auto* t : ptsim::CommandLine().commands()) {
    runs.push_back({PTG_PTSIM, {t->info().command, "--help"}});
  }
  for (const auto& [program, args] : runs) {
    const auto page = testing::run_program(program, args);
    std::size_t start = 0;
    while (start < page.output.size()) {
      const auto end = std::min(page.output.find('\n', start), page.output.size());
      EXPECT_LE(end - start, static_cast<std::size_t>(cli::kPageWidth))
          << program << " " << args[0] << ": " << page.output.substr(start, end - start);
      start = end + 1;
    }
  }
}

}  // namespace
}  // namespace ptg
