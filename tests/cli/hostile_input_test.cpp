// Inputs that cannot move the robot, and errors that are sentences: every
// bad value, unusable folder and size the issue found reaching the program
// gets exit code 2 with a sentence naming it ("histvs: error: ..."), never a
// "histvs: failure: ..." line, and --dry-run refuses exactly what the run
// refuses.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "shell_support.hpp"

namespace {

using histvs::test::shellOutput;
using histvs::test::ShellResult;

std::filesystem::path fresh(const std::string& name) { return histvs::test::freshDir("hostile-test", name); }

ShellResult program(const std::string& args) { return shellOutput(std::string(HISTVS_CLI) + " " + args); }

// Exit code 2 and the library's kind of message, with `needle` in it.
void expectRefused(const ShellResult& r, const std::string& what, const std::string& needle) {
  EXPECT_EQ(r.code, 2) << what << ": " << r.output;
  EXPECT_NE(r.output.find("histvs: error: "), std::string::npos) << what << ": " << r.output;
  EXPECT_EQ(r.output.find("failure"), std::string::npos) << what << ": " << r.output;
  EXPECT_NE(r.output.find(needle), std::string::npos) << what << ": " << r.output;
}

}  // namespace

TEST(HostileInput, DryRunRefusesWhatTheRunRefusesWithTheSameSentence) {
  const auto dir = fresh("dry-run");
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "a-file") << "";
  const std::string file = (dir / "a-file").string();
  const std::pair<std::string, std::string> cases[] = {
      {"--dt 1e300", "Option --dt must be in (0, 10] seconds"},
      {"--dt 11", "Option --dt must be in (0, 10] seconds, got 11"},
      {"--init 0,0,0,1e300,0,0", "Option --init expects"},
      {"--init 1e300,0,0,0,0,0", "a translation of at most 1000 m"},
      {"--init 0,0,0,300,300,0", "a rotation of at most 360 deg"},
      {"--image-size 100000x100000", "Option --image-size asks for 100000 x 100000 = 10000000000 pixels"},
      {"--out ''", "Option --out is empty"},
      {"--out /proc/histvs-out", "a file system of the kernel"},
      {"--out " + file, "which is a file, not a folder"},
      {"--out " + file + "/below", "which is under '" + file + "', a file"},
      {"--depth-scale 0.001", "describe the --desired-depth file, and none is given"},
      {"--depth-size 4x3", "describe the --desired-depth file, and none is given"},
      {"--desired-depth " + file, "uses the constant depth Z; add --depth desired"},
      {"--plane-size 0.05x0.05", "The desired view sees too little of the scene"},
  };
  for (const auto& [args, needle] : cases) {
    const std::string out = args.rfind("--out", 0) == 0 ? "" : " --out " + (dir / "out").string();
    const ShellResult dry = program("servo --quiet --dry-run" + out + " " + args);
    const ShellResult run = program("servo --quiet --max-iterations 2" + out + " " + args);
    expectRefused(dry, "--dry-run " + args, needle);
    expectRefused(run, args, needle);
    EXPECT_EQ(dry.output, run.output) << args;
  }
  // The bounds do not refuse what is sensible.
  EXPECT_EQ(program("servo --quiet --dry-run --dt 0.5 --init 0.1,0,0,0,0,359 --image-size 640x480 --out " +
                    (dir / "ok").string() + " > /dev/null")
                .code,
            0);
  EXPECT_FALSE(std::filesystem::exists(dir / "ok")) << "a dry run created its --out";
  // The largest size passes its bound (and is refused for what the preset's
  // camera then sees).
  const ShellResult largest = program("servo --quiet --dry-run --image-size 8192x4096");
  EXPECT_EQ(largest.output.find("--image-size"), std::string::npos) << largest.output;
}

TEST(HostileInput, AnUnwritableOutIsRefusedBeforeTheRunForEveryCommand) {
  const auto dir = fresh("out");
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "a-file") << "";
  const std::string under = (dir / "a-file" / "out").string();
  const std::string scene = std::string(HISTVS_SOURCE_DIR) + "/sim/scenes/plane-with-objects.yaml";
  expectRefused(program("render --scene " + scene + " --image-size 16x12 --out " + under), "render", "a file");
  expectRefused(program("render --scene " + scene + " --image-size 100000x100000 --out " + (dir / "r").string()),
                "render", "--image-size asks for");
  const std::string study = "study compare --quiet --no-plots --scenario paper-4dof --draws 1 --methods photometric "
                            "--max-iterations 2 --out ";
  expectRefused(program(study + under), "study compare", "a file");
  expectRefused(program(study + "/proc/histvs-study"), "study compare", "a file system of the kernel");
  expectRefused(program(study + "''"), "study compare", "Option --out is empty");
  expectRefused(program("study merge --no-plots --out " + under + " " + (dir / "none").string()), "study merge",
                "none");
}

TEST(HostileInput, AFullDiskIsASentenceAndLeavesNoSummaryWithoutItsImages) {
  const auto dir = fresh("full");
  // A file-size limit makes every write beyond 16 KiB fail (EFBIG), as a
  // full disk would (ENOSPC): the same paths refuse both.
  const std::string limit = "bash -c 'trap \"\" XFSZ; ulimit -f 16; exec \"$0\" \"$@\"' " + std::string(HISTVS_CLI);
  const ShellResult r =
      shellOutput(limit + " servo --scenario paper-4dof --quiet --supersampling 1 --out " + (dir / "s").string());
  expectRefused(r, "servo on a full disk", "File too large");
  EXPECT_FALSE(std::filesystem::exists(dir / "s" / "summary.json")) << "summary.json without its images";
  // A summary of an earlier run does not stay beside the new run's files.
  ASSERT_EQ(program("servo --scenario paper-4dof --quiet --max-iterations 3 --out " + (dir / "s").string()).code, 1);
  ASSERT_TRUE(std::filesystem::exists(dir / "s" / "summary.json"));
  expectRefused(shellOutput(limit + " servo --scenario paper-4dof --quiet --supersampling 1 --out " +
                            (dir / "s").string()),
                "servo on a full disk, again", "File too large");
  EXPECT_FALSE(std::filesystem::exists(dir / "s" / "summary.json"));
  for (const auto& e : std::filesystem::directory_iterator(dir / "s"))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << "a temporary file stayed: " << e.path();
}

TEST(HostileInput, DepthMapsAndOptionsThatCannotBeUsedAreRefused) {
  const auto dir = fresh("depth");
  std::filesystem::create_directories(dir);
  const std::string scene = std::string(HISTVS_SOURCE_DIR) + "/sim/scenes/box-before-nothing.yaml";
  ASSERT_TRUE(cv::imwrite((dir / "zeros.png").string(), cv::Mat(240, 320, CV_16UC1, cv::Scalar(0))));
  ASSERT_TRUE(cv::imwrite((dir / "mm.png").string(), cv::Mat(240, 320, CV_16UC1, cv::Scalar(500))));
  const std::string servo = "servo --quiet --dry-run --scene " + scene + " --distance 0.5 --depth desired --out " +
                            (dir / "out").string() + " --desired-depth ";
  expectRefused(program(servo + (dir / "zeros.png").string()), "all zeros", "has no usable depth");
  expectRefused(program(servo + (dir / "mm.png").string() + " --depth-scale 0"), "--depth-scale 0",
                "Option --depth-scale must be positive");
  expectRefused(program(servo + (dir / "mm.png").string() + " --depth-scale 1e300"), "--depth-scale 1e300",
                "at most 1000");
  EXPECT_EQ(program(servo + (dir / "mm.png").string() + " > /dev/null").code, 0);
}

TEST(HostileInput, SmallerOnes) {
  const auto dir = fresh("smaller");
  std::filesystem::create_directories(dir / "a-folder.obj");
  std::ofstream(dir / "scene.yaml") << "surfaces:\n  - kind: mesh\n    path: a-folder.obj\n";
  expectRefused(program("render --scene " + (dir / "scene.yaml").string() + " --out " + (dir / "r").string()),
                "a mesh that is a folder", "is a folder, not a file");
  expectRefused(program("study compare --dry-run --methods photometric,robust,photometric"), "a method twice",
                "--methods lists 'photometric' twice");
  expectRefused(program("study compare --dry-run --conditions nominal,noise,nominal"), "a condition twice",
                "--conditions lists 'nominal' twice");
  expectRefused(program("study compare --dry-run --scales 1,1.0"), "a scale twice", "--scales lists '1' twice");
  expectRefused(program("study depth --dry-run --modes exact,exact"), "a mode twice", "--modes lists 'exact' twice");
}

TEST(HostileInput, OutOfMemoryIsASentence) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer reserves more address space than the limit below leaves";
#else
  const auto dir = fresh("memory");
  std::filesystem::create_directories(dir);
  // A heightfield of 4096 x 4096 cells: Embree's buffers need gigabytes.
  std::ofstream(dir / "big.yaml") << "surfaces:\n  - kind: heightfield\n    size: [1.0, 1.0]\n    amplitude: 0.01\n"
                                     "    frequency: 64\n    cells_per_wavelength: 64\n";
  const auto limited = [](const char* kib) {
    return "bash -c 'ulimit -v " + std::string(kib) + "; exec \"$0\" \"$@\"' " + std::string(HISTVS_CLI);
  };
  expectRefused(shellOutput(limited("1200000") + " render --scene " + (dir / "big.yaml").string() + " --image-size 64x48 --out " +
                            (dir / "r").string()),
                "Embree out of memory", "Out of memory: the machine could not allocate");
  // 8000 x 4000 images, within the size bound: OpenCV cannot allocate them.
  expectRefused(shellOutput(limited("400000") + " servo --quiet --scenario paper-4dof --camera 4000,4000,4000,2000 "
                                      "--image-size 8000x4000 --out " +
                            (dir / "s").string()),
                "images out of memory", "Out of memory: the machine could not allocate");
#endif
}

TEST(HostileInput, AReadOnlyFileSystemIsRefusedBeforeTheRun) {
  // Root writes into folders whose mode forbids it, so the folder is a
  // read-only tmpfs in a mount namespace of its own: needs root.
  if (::geteuid() != 0 || shellOutput("unshare -m true").code != 0) GTEST_SKIP() << "needs root and unshare -m";
  const auto dir = fresh("read-only");
  std::filesystem::create_directories(dir);
  const ShellResult r = shellOutput("unshare -m sh -c 'mount -t tmpfs -o ro,size=16k tmpfs " + dir.string() + " && " +
                                    std::string(HISTVS_CLI) + " servo --quiet --max-iterations 2 --out " +
                                    dir.string() + "/out'");
  expectRefused(r, "a read-only --out", "on a read-only file system");
}
