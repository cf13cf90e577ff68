// The plugin loader: each way a library can be wrong gives a clear reason, and
// never stops the other plugins from loading.
#include <cstdio>

#include "kron/engine/error.h"
#include "kron/engine/steady_state.h"
#include "test_util.h"

namespace kron {
namespace {

const std::string kBad = KRON_TEST_BAD_PLUGIN_DIR;

std::string Reason(const PluginRegistry& r, const std::string& path) {
  for (const LoadFailure& f : r.failures())
    if (f.path == path) return f.reason;
  return "";
}

TEST(Loader, LoadsTheFirstPartyPlugins) {
  PluginRegistry r;
  r.LoadDirectory(KRON_TEST_PLUGIN_DIR);
  EXPECT_TRUE(r.failures().empty());
  for (const char* id : {"kron.inverter.droop", "kron.load.constant_power", "kron.line.inductive",
                         "kron.secondary.integral"})
    EXPECT_NE(r.Find(id), nullptr) << id;
}

TEST(Loader, WrongAbiMajorRefusedBeforeAnyCodeRuns) {
  uint32_t major = 0, minor = 0;
  std::string why;
  ASSERT_TRUE(ReadAbiNote(kBad + "/libbad_wrong_abi.so", &major, &minor, &why)) << why;
  EXPECT_EQ(major, 99u);
  PluginRegistry r;
  // The library's entry traps if called; a pass here means it was never run.
  EXPECT_FALSE(r.LoadFile(kBad + "/libbad_wrong_abi.so"));
  EXPECT_NE(Reason(r, kBad + "/libbad_wrong_abi.so").find("built for kron ABI 99.0"),
            std::string::npos);
}

TEST(Loader, MissingEntrySymbol) {
  PluginRegistry r;
  EXPECT_FALSE(r.LoadFile(kBad + "/libbad_no_entry.so"));
  EXPECT_NE(Reason(r, kBad + "/libbad_no_entry.so").find("missing entry symbol kron_plugin_entry"),
            std::string::npos);
}

TEST(Loader, LibraryWithoutAbiNote) {
  PluginRegistry r;
  EXPECT_FALSE(r.LoadFile(kBad + "/libbad_no_note.so"));
  EXPECT_NE(Reason(r, kBad + "/libbad_no_note.so").find("no .note.kron ABI note"),
            std::string::npos);
}

TEST(Loader, MissingFileAndNonElfFile) {
  PluginRegistry r;
  EXPECT_FALSE(r.LoadFile("/nonexistent/libx.so"));
  EXPECT_EQ(Reason(r, "/nonexistent/libx.so"), "no such file");
  test::TempDir dir;
  const std::string text = dir.File("libtext.so", "not a library");
  EXPECT_FALSE(r.LoadFile(text));
  EXPECT_EQ(Reason(r, text), "not an ELF file");
}

TEST(Loader, DuplicateModelIdRefusedOthersKept) {
  PluginRegistry r;
  r.LoadDirectory(KRON_TEST_PLUGIN_DIR);
  const size_t before = r.models().size();
  EXPECT_FALSE(r.LoadFile(kBad + "/libbad_duplicate_id.so"));
  const std::string why = Reason(r, kBad + "/libbad_duplicate_id.so");
  EXPECT_NE(why.find("duplicate model id 'kron.inverter.droop'"), std::string::npos) << why;
  EXPECT_NE(why.find("libkron_inverter_droop.so"), std::string::npos) << why;
  EXPECT_EQ(r.models().size(), before);
}

// A plugin built for ABI 1.0 lays out its output and port-quantity arrays with the 1.0
// struct sizes: read at the plugin's stride, its second output (omega) drives DAPI, and
// the study has the same steady state as with the first-party droop inverter.
TEST(Loader, Abi10PluginArraysAreReadAtTheirOwnStride) {
  PluginRegistry r;
  r.LoadDirectory(KRON_TEST_PLUGIN_DIR);
  ASSERT_TRUE(r.LoadFile(kBad + "/libbad_abi10_droop.so")) << Reason(r, kBad + "/libbad_abi10_droop.so");
  test::TempDir dir;
  auto scenario = [&](const std::string& model) {
    return dir.File(model + ".toml",
                    "format = \"kron-scenario/1\"\nname = \"abi\"\nnetwork = \"" + test::Ieee37() +
                        "\"\n[[node]]\nmodel = \"" + model +
                        "\"\nselect = \"sources\"\nD = \"rating / 3.7699111843\"\n"
                        "P_star = \"0.6 * rating\"\n[[node]]\nmodel = \"kron.load.constant_power\"\n"
                        "select = \"rest\"\nP_star = \"-p_load\"\n" +
                        test::DapiBlocks());
  };
  auto old_abi = Study::Build(ReadScenario(scenario("test.inverter.droop10")), r);
  auto current = Study::Build(ReadScenario(scenario("kron.inverter.droop")), r);
  const SteadyState a = SolveSteadyState(*old_abi), b = SolveSteadyState(*current);
  EXPECT_NEAR(a.omega[0], 0.0, 1e-12);  // DAPI restored it: omega reached the controller
  for (size_t bus = 0; bus < a.p_e.size(); ++bus) EXPECT_NEAR(a.p_e[bus], b.p_e[bus], 1e-10);
}

TEST(Loader, DirectoryWithBrokenPluginsLoadsTheGoodOnes) {
  PluginRegistry r;
  r.LoadDirectory(kBad);
  EXPECT_NE(r.Find("test.ramping_load"), nullptr);
  EXPECT_NE(r.Find("kron.inverter.droop"), nullptr);  // from duplicate_id, first come
  EXPECT_GE(r.failures().size(), 3u);
}

TEST(Loader, UnknownModelErrorListsFailures) {
  PluginRegistry r;
  r.LoadFile(kBad + "/libbad_no_entry.so");
  test::ExpectError([&] { r.Require("acme.bess", "scenario.toml:3"); },
                    {"scenario.toml:3", "unknown model id 'acme.bess'", "libbad_no_entry.so",
                     "missing entry symbol"});
}

TEST(Loader, KronPluginPathIsSearched) {
  setenv("KRON_PLUGIN_PATH", (std::string("/nonexistent:") + kBad).c_str(), 1);
  PluginRegistry r;
  r.LoadDefault();
  unsetenv("KRON_PLUGIN_PATH");
  EXPECT_NE(r.Find("test.ramping_load"), nullptr);
  EXPECT_EQ(Reason(r, "/nonexistent"), "not a directory");
}

TEST(Loader, EachFirstPartyPluginExportsOnlyItsEntrySymbol) {
  for (const char* lib : {"libkron_inverter_droop.so", "libkron_load_constant_power.so",
                          "libkron_line_inductive.so", "libkron_secondary_integral.so",
                          "libkron_secondary_dapi.so", "libkron_link_consensus.so"}) {
    const std::string cmd = std::string("nm -D --defined-only ") + KRON_TEST_PLUGIN_DIR + "/" + lib;
    FILE* p = popen(cmd.c_str(), "r");
    ASSERT_NE(p, nullptr);
    std::vector<std::string> symbols;
    char line[512];
    while (fgets(line, sizeof line, p)) {
      std::string s(line);
      symbols.push_back(s.substr(s.rfind(' ') + 1, s.size() - s.rfind(' ') - 2));
    }
    ASSERT_EQ(pclose(p), 0) << cmd;
    EXPECT_EQ(symbols, std::vector<std::string>{"kron_plugin_entry"}) << lib;
  }
}

}  // namespace
}  // namespace kron
