// The CLI's --method-file runs what --dry-run printed, and a bad file is
// exit code 2 with a sentence naming the file and the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "shell_support.hpp"

namespace histvs {
namespace {

// The program's output and exit code for these arguments.
std::string runCli(const std::string& args, int& code) {
  const test::ShellResult r = test::shellOutput(std::string(HISTVS_CLI) + " " + args);
  code = r.code;
  return r.output;
}

TEST(MethodFile, TheCliRunsAMethodFileAsTheMethodItWasSavedFrom) {
  const auto dir = test::freshDir("method-file", "cli");
  std::filesystem::create_directories(dir);
  int code = 0;
  const std::string edited = "--method robust --bins 12 --lambda 9";
  const std::string printed = runCli("servo --dry-run " + edited + " --out " + (dir / "a").string(), code);
  ASSERT_EQ(code, 0) << printed;
  const nlohmann::json dry = nlohmann::json::parse(printed);
  {
    std::ofstream f(dir / "method.json");
    f << dry["method"].dump(2);
  }
  const std::string again = runCli(
      "servo --dry-run --method-file " + (dir / "method.json").string() + " --out " + (dir / "b").string(), code);
  ASSERT_EQ(code, 0) << again;
  EXPECT_EQ(nlohmann::json::parse(again)["method"], dry["method"]);

  {
    std::ofstream f(dir / "bad.json");
    f << R"({"stages": [{"kind": "histogram", "binz": 8}]})";
  }
  const std::string bad =
      runCli("servo --dry-run --method-file " + (dir / "bad.json").string() + " --out " + (dir / "c").string(), code);
  EXPECT_EQ(code, 2) << bad;
  EXPECT_NE(bad.find("bad.json"), std::string::npos) << bad;
  EXPECT_NE(bad.find("no option is called 'binz'"), std::string::npos) << bad;
  const std::string both =
      runCli("servo --dry-run --method robust --method-file " + (dir / "method.json").string(), code);
  EXPECT_EQ(code, 2) << both;
  std::filesystem::remove_all(dir);
}

// --save-method writes the method every option built, as YAML or JSON by
// its extension, and --method-file reads it back into the same method.
TEST(MethodFile, TheCliSavesAMethodAsYamlAndReadsItBack) {
  const auto dir = test::freshDir("method-file", "save");
  std::filesystem::create_directories(dir);
  int code = 0;
  for (const char* file : {"tuned.yaml", "tuned.json"}) {
    const std::string saved = (dir / file).string();
    const std::string printed = runCli("servo --dry-run --method robust --bins 12 --set stages.2.border=12 "
                                       "--save-method " + saved + " --out " + (dir / "a").string(),
                                       code);
    ASSERT_EQ(code, 0) << printed;
    const std::string again =
        runCli("servo --dry-run --method-file " + saved + " --out " + (dir / "b").string(), code);
    ASSERT_EQ(code, 0) << again;
    EXPECT_EQ(nlohmann::json::parse(again)["method"], nlohmann::json::parse(printed)["method"]) << file;
  }
  const std::string bad = runCli("servo --dry-run --save-method " + (dir / "none" / "m.yaml").string(), code);
  EXPECT_EQ(code, 2) << bad;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace histvs
