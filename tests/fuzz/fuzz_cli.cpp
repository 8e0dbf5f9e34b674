// Fuzz target: the histvs command line, histvs::cli::runCommandLine.
//
// The input is split into words at newline and NUL bytes ("servo\n--bins\n300"
// is `histvs servo --bins 300`). Only commands that return quickly and write
// nowhere but the work directory (fuzz_support.hpp) are run:
//   servo   always with --dry-run (validates and prints the set-up, runs
//           nothing) and --out forced into the work directory; --image-size
//           at most 640 x 480 pixels;
//   render  with --out forced into the work directory, --image-size at most
//           64 x 64 (16 x 12 when not given), --supersampling at most 4;
//   any input whose first word is not a subcommand (parse errors, --help).
// Inputs naming study, fidelity or replay (which read and write files the
// harness does not confine), a subcommand after the first word, a word
// with '/', or more than 64 words are skipped. --scene and --texture values
// are taken relative to the work directory, whose fixtures plane.yaml,
// objects.yaml and tiny.pgm they can name.
//
// The exit code must be 0, 1 or 2. A line "histvs: failure: ..." on stderr means an
// exception other than histvs::InvalidArgument reached the top level; that is
// reported as a bug too. Set HISTVS_FUZZ_VERBOSE=1 to see the program's output.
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

namespace {

constexpr std::size_t kMaxWords = 64;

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
// `max_pixels` pixels.
bool sizeWithin(const std::vector<std::string>& w, const std::string& option, double max_pixels) {
  for (const std::string& v : values(w, option)) {
    const std::size_t x = v.find('x');
    if (x == std::string::npos || v.find('x', x + 1) != std::string::npos) continue;
    double a = 0, b = 0;
    if (!readNumber(v.substr(0, x), a) || !readNumber(v.substr(x + 1), b)) continue;
    if (!(std::abs(a) * std::abs(b) <= max_pixels)) return false;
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

// Drops every --out and its value; the harness sets its own.
std::vector<std::string> withoutOut(const std::vector<std::string>& w) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (w[i] == "--out") {
      ++i;
      continue;
    }
    if (startsWith(w[i], "--out=")) continue;
    out.push_back(w[i]);
  }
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

// The words to run after "histvs", or false to skip the input.
bool safeCommand(std::vector<std::string>& w) {
  if (w.size() > kMaxWords) return false;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (w[i].find('/') != std::string::npos) return false;
    const bool subcommand =
        w[i] == "servo" || w[i] == "render" || w[i] == "study" || w[i] == "fidelity" || w[i] == "replay";
    if (subcommand && (i > 0 || w[i] == "study" || w[i] == "fidelity" || w[i] == "replay")) return false;
    if (startsWith(w[i], "--dry-run")) return false;  // --dry-run=false would run the servo
  }
  if (w.empty() || (w[0] != "servo" && w[0] != "render")) return true;  // no subcommand: parse only
  if (!numberWithin(w, "--threads", 4)) return false;
  const std::string out = (histvs::fuzz::workDir() / "out").string();
  std::vector<std::string> rest = withoutOut({w.begin() + 1, w.end()});
  rebasePaths(rest);
  std::vector<std::string> head = {w[0], "--out", out};
  if (w[0] == "servo") {
    if (!sizeWithin(rest, "--image-size", 640 * 480)) return false;
    head.push_back("--dry-run");
  } else {
    if (!sizeWithin(rest, "--image-size", 64 * 64) || !numberWithin(rest, "--supersampling", 4)) return false;
    if (values(rest, "--image-size").empty()) head.insert(head.end(), {"--image-size", "16x12"});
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
