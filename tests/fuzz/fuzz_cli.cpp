// Fuzz target: the histvs command line, histvs::cli::runCommandLine.
//
// The input is split into words at newline and NUL bytes ("servo\n--bins\n300"
// is `histvs servo --bins 300`). Only commands that return quickly and write
// nowhere but the work directory (fuzz_support.hpp) are run:
//   servo          always with --dry-run (validates and sets up the run,
//                  rendering the desired and initial views, moves nothing);
//                  --supersampling at most 2 (or beyond 16, refused),
//                  --image-size at most 160 x 120 samples (pixels times
//                  supersampling squared; 160 x 120, or 80 x 60
//                  supersampled, when not given) or beyond the program's
//                  bound (refused before anything is allocated);
//   render         --image-size at most 64 x 64 (16 x 12 when not given) or
//                  beyond the bound, --supersampling at most 4 (or beyond 16);
//   study compare  run for real, with --quiet --no-plots and at most 4 runs
//                  (draws x methods x conditions x scales, 2 draws at most;
//                  1 draw and photometric when not given) of at most 3
//                  iterations (2 when not given), 2 threads: the study
//                  folder, its lock, study.json, runs.log and resumes in the
//                  work directory;
//   study depth    always with --dry-run;
//   study merge    its shard folders taken in the work directory;
//   any input whose first word is not a subcommand (parse errors, --help).
// --out is taken in the work directory too (a folder there, resumed or
// refused by the next input that names it), except for three values that
// name places where nothing can be written: "proc" (/proc), "under-file"
// (under the regular file tiny.pgm) and the empty word. Inputs naming
// fidelity, replay, study submit or status, a subcommand out of place, a word with
// '/' or --dry-run, or more than 64 words are skipped. --scene and
// --texture values are taken relative to the work directory, whose fixtures
// plane.yaml, objects.yaml and tiny.pgm they can name.
//
// The exit code must be 0, 1 or 2. A line "histvs: failure: ..." on stderr means an
// exception other than histvs::InvalidArgument or the machine's refusal
// (histvs::sim::ResourceError, out of memory) reached the top level; that is
// reported as a bug too. Set HISTVS_FUZZ_VERBOSE=1 to see the program's output.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "fuzz_support.hpp"
#include "parse.hpp"

namespace {

constexpr std::size_t kMaxWords = 64;
// Images beyond the program's bound are refused before anything is allocated.
constexpr double kRefusedPixels = static_cast<double>(histvs::cli::kMaxImagePixels);

std::vector<std::string> splitWords(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> words;
  std::string w;
  for (std::size_t i = 0; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\n' || c == '\0') {
      words.push_back(w);
      w.clear();
    } else {
      w += c;
    }
  }
  if (!w.empty() || words.empty()) words.push_back(w);
  if (size == 0) words.clear();
  return words;
}

bool startsWith(const std::string& s, const std::string& prefix) { return s.compare(0, prefix.size(), prefix) == 0; }

// Every value given to `option`, as "--option value" or "--option=value".
std::vector<std::string> values(const std::vector<std::string>& w, const std::string& option) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (w[i] == option && i + 1 < w.size()) out.push_back(w[i + 1]);
    if (startsWith(w[i], option + "=")) out.push_back(w[i].substr(option.size() + 1));
  }
  return out;
}

// A number as strtod or strtoll (base 0, as CLI11 reads integers) reads the
// whole text, or false. Both accept at least what the program's parsers do,
// so a value this cannot read is one the program rejects too.
bool readNumber(const std::string& text, double& x) {
  if (text.empty()) return false;
  char* end = nullptr;
  const double d = std::strtod(text.c_str(), &end);
  if (end == text.c_str() + text.size()) {
    x = d;
    return true;
  }
  const long long i = std::strtoll(text.c_str(), &end, 0);
  if (end == text.c_str() + text.size()) {
    x = static_cast<double>(i);
    return true;
  }
  return false;
}

// Whether every value of `option` ("WxH") that could be accepted is at most
// `max_pixels` pixels, or beyond the program's bound (refused at once).
bool sizeWithin(const std::vector<std::string>& w, const std::string& option, double max_pixels) {
  for (const std::string& v : values(w, option)) {
    const std::size_t x = v.find('x');
    if (x == std::string::npos || v.find('x', x + 1) != std::string::npos) continue;
    double a = 0, b = 0;
    if (!readNumber(v.substr(0, x), a) || !readNumber(v.substr(x + 1), b)) continue;
    const double pixels = std::abs(a) * std::abs(b);
    if (!(pixels <= max_pixels || pixels > kRefusedPixels)) return false;
  }
  return true;
}

bool numberWithin(const std::vector<std::string>& w, const std::string& option, double max) {
  for (const std::string& v : values(w, option)) {
    double x = 0;
    if (readNumber(v, x) && !(std::abs(x) <= max)) return false;
  }
  return true;
}

// --supersampling at most `max`, or beyond the renderers' bound of 16 (refused).
bool supersamplingWithin(const std::vector<std::string>& w, double max) {
  for (const std::string& v : values(w, "--supersampling")) {
    double x = 0;
    if (readNumber(v, x) && !(std::abs(x) <= max || std::abs(x) > 16)) return false;
  }
  return true;
}

// The largest accepted --supersampling value (1 without one).
double largestSupersampling(const std::vector<std::string>& w) {
  double largest = 1;
  for (const std::string& v : values(w, "--supersampling")) {
    double x = 0;
    if (readNumber(v, x) && std::abs(x) <= 16) largest = std::max(largest, std::abs(x));
  }
  return largest;
}

bool given(const std::vector<std::string>& w, const std::string& option) {
  for (const std::string& x : w)
    if (x == option || startsWith(x, option + "=")) return true;
  return false;
}

// A --out value in the work directory, or one of the places where nothing
// can be written.
std::string outDir(const std::string& v) {
  if (v.empty()) return v;
  if (v == "proc") return "/proc/histvs-fuzz";
  if (v == "under-file") return (histvs::fuzz::workDir() / "tiny.pgm" / "out").string();
  return (histvs::fuzz::workDir() / v).string();
}

// Every --out value taken by outDir; without one, the work directory's out.
std::vector<std::string> rebaseOut(const std::vector<std::string>& w) {
  std::vector<std::string> out;
  bool any = false;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (w[i] == "--out" && i + 1 < w.size()) {
      out.insert(out.end(), {"--out", outDir(w[++i])});
      any = true;
    } else if (startsWith(w[i], "--out=")) {
      out.push_back("--out=" + outDir(w[i].substr(6)));
      any = true;
    } else {
      out.push_back(w[i]);
    }
  }
  if (!any) out.insert(out.end(), {"--out", outDir("out")});
  return out;
}

// --scene and --texture values, relative to the work directory.
void rebasePaths(std::vector<std::string>& w) {
  const std::string dir = histvs::fuzz::workDir().string() + "/";
  for (std::size_t i = 0; i < w.size(); ++i)
    for (const std::string option : {"--scene", "--texture"}) {
      if (w[i] == option && i + 1 < w.size()) w[i + 1] = dir + w[i + 1];
      else if (startsWith(w[i], option + "=")) w[i] = option + "=" + dir + w[i].substr(option.size() + 1);
    }
}

// The number of items the values of `option` list at most (1 without one).
std::size_t itemsOf(const std::vector<std::string>& w, const std::string& option) {
  std::size_t n = 1;
  for (const std::string& v : values(w, option))
    n = std::max(n, static_cast<std::size_t>(std::count(v.begin(), v.end(), ',')) + 1);
  return n;
}

// study compare, bounded to at most 4 runs of a few iterations; false to skip.
bool boundedCompare(std::vector<std::string>& rest) {
  if (!numberWithin(rest, "--threads", 2) || !numberWithin(rest, "--draws", 2) ||
      !numberWithin(rest, "--max-iterations", 3))
    return false;
  double draws = 1;
  for (const std::string& v : values(rest, "--draws")) readNumber(v, draws);
  if (std::max(1.0, std::abs(draws)) * static_cast<double>(itemsOf(rest, "--methods") * itemsOf(rest, "--conditions") *
                                                           itemsOf(rest, "--scales")) >
      4)
    return false;
  for (const auto& [option, value] : {std::pair{"--draws", "1"}, {"--max-iterations", "2"}, {"--methods", "photometric"}})
    if (!given(rest, option)) rest.insert(rest.end(), {option, value});
  for (const char* flag : {"--quiet", "--no-plots"})
    if (!given(rest, flag)) rest.emplace_back(flag);
  return true;
}

// study merge: every word but the options and --out's value names a shard
// folder in the work directory.
void rebaseShards(std::vector<std::string>& rest) {
  for (std::size_t i = 0; i < rest.size(); ++i) {
    if (rest[i] == "--out") {
      ++i;
      continue;
    }
    if (!rest[i].empty() && rest[i][0] != '-') rest[i] = (histvs::fuzz::workDir() / rest[i]).string();
  }
  if (!given(rest, "--no-plots")) rest.emplace_back("--no-plots");
}

bool isSubcommand(const std::string& w) {
  for (const char* s : {"servo", "render", "study", "fidelity", "fidelity-depth", "replay", "compare", "depth", "merge",
                        "submit", "status"})
    if (w == s) return true;
  return false;
}

// The words to run after "histvs", or false to skip the input.
bool safeCommand(std::vector<std::string>& w) {
  if (w.size() > kMaxWords) return false;
  for (const std::string& x : w) {
    if (x.find('/') != std::string::npos) return false;
    if (startsWith(x, "--dry-run")) return false;  // --dry-run=false would run the servo
    // Their =false forms would draw figures with a Python process, or print
    // the progress line.
    if (startsWith(x, "--no-plots=") || startsWith(x, "--quiet=")) return false;
  }
  if (w.empty() || !isSubcommand(w[0])) return true;  // no subcommand: parse only
  const bool study = w[0] == "study";
  const std::size_t first_option = study ? 2 : 1;
  if (study && (w.size() < 2 || (w[1] != "compare" && w[1] != "depth" && w[1] != "merge"))) return false;
  if (w[0] != "servo" && w[0] != "render" && !study) return false;
  for (std::size_t i = first_option; i < w.size(); ++i)
    if (isSubcommand(w[i])) return false;
  std::vector<std::string> rest = rebaseOut({w.begin() + static_cast<std::ptrdiff_t>(first_option), w.end()});
  rebasePaths(rest);
  std::vector<std::string> head(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(first_option));
  if (w[0] == "servo") {
    // The dry run renders the desired and the initial views, at most
    // 160 x 120 samples each (a ray-cast sample costs ~150 us under the
    // sanitizers and the fuzzer's comparison tracing).
    if (!numberWithin(rest, "--threads", 4) || !supersamplingWithin(rest, 2) ||
        !sizeWithin(rest, "--image-size", 160 * 120 / std::pow(largestSupersampling(rest), 2)))
      return false;
    head.push_back("--dry-run");
    if (values(rest, "--image-size").empty())
      head.insert(head.end(), {"--image-size", largestSupersampling(rest) > 1 ? "80x60" : "160x120"});
  } else if (w[0] == "render") {
    if (!numberWithin(rest, "--threads", 4) || !sizeWithin(rest, "--image-size", 64 * 64) ||
        !supersamplingWithin(rest, 4))
      return false;
    if (values(rest, "--image-size").empty()) head.insert(head.end(), {"--image-size", "16x12"});
  } else if (w[1] == "compare") {
    if (!boundedCompare(rest)) return false;
  } else if (w[1] == "depth") {
    head.push_back("--dry-run");
  } else {
    rebaseShards(rest);
  }
  head.insert(head.end(), rest.begin(), rest.end());
  w = std::move(head);
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> words = splitWords(data, size);
  if (!safeCommand(words)) return 0;
  std::vector<const char*> argv = {"histvs"};
  for (const std::string& w : words) argv.push_back(w.c_str());
  argv.push_back(nullptr);

  histvs::fuzz::silenceStdout();
  std::ostringstream err;
  std::streambuf* const saved_err = std::cerr.rdbuf(err.rdbuf());
  std::streambuf* const saved_out = histvs::fuzz::verbose() ? nullptr : std::cout.rdbuf(nullptr);
  const int code = histvs::cli::runCommandLine(static_cast<int>(argv.size() - 1), argv.data());
  std::cerr.rdbuf(saved_err);
  if (saved_out) std::cout.rdbuf(saved_out);
  if (histvs::fuzz::verbose()) std::cerr << err.str();

  const std::string message = err.str();
  if (code < 0 || code > 2) {
    std::fprintf(stderr, "\nhistvs fuzz: runCommandLine returned %d (expected 0, 1 or 2); stderr:\n%s\n", code,
                 message.c_str());
    std::abort();
  }
  // At the start of a line: words hold no newline, so a value echoed in an
  // error message can never put it there.
  if (message.rfind("histvs: failure:", 0) == 0 || message.find("\nhistvs: failure:") != std::string::npos) {
    std::fprintf(stderr, "\nhistvs fuzz: an exception other than InvalidArgument reached runCommandLine:\n%s\n",
                 message.c_str());
    std::abort();
  }
  return 0;
}
