#pragma once
// What the three fuzz targets share: a private temporary directory with a few
// small fixture files, and the rule for exceptions (histvs::InvalidArgument is
// the expected answer to bad input; anything else is a bug and aborts, so
// that libFuzzer records the input).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace histvs::fuzz {

// A directory of this process, created on first use under $TMPDIR (or /tmp)
// and removed at exit. It holds the fixtures:
//   tiny.pgm    4 x 3 8-bit grey image
//   tri.obj     one triangle with texture coordinates
//   quad.obj    a square without texture coordinates (needs planar mapping)
//   plane.yaml  a 0.2 m plane with a small procedural texture
//   objects.yaml  plane, box, sphere, small heightfield and tri.obj, lit
const std::filesystem::path& workDir();

// Writes `size` bytes to `path`, replacing it. Aborts when it cannot.
void writeFile(const std::filesystem::path& path, const std::uint8_t* data, std::size_t size);
void writeFile(const std::filesystem::path& path, std::string_view text);

// True when `path` names an existing file directly inside workDir(): the
// fuzz targets only let the library read and build from fixtures they
// control, never arbitrary (and possibly huge) files of the machine.
bool insideWorkDir(const std::string& path);

// Reports an exception that is not histvs::InvalidArgument and aborts.
[[noreturn]] void unexpectedException(const char* where);

// HISTVS_FUZZ_VERBOSE is set: the silencing below does nothing, so that a
// reproducer shows what the library printed.
bool verbose();

// Sends stdout to /dev/null (the commands print JSON), once per process.
void silenceStdout();

// silenceStdout, and std::cout and std::cerr print nothing (OpenCV reports
// undecodable files there). The harnesses report on stderr with fprintf and
// the sanitizers write to file descriptor 2 directly, so nothing of theirs
// is lost.
void silenceOutput();

}  // namespace histvs::fuzz

// Runs `body`; InvalidArgument is swallowed (return false), any other
// exception is a bug (abort with its type and message).
#define HISTVS_FUZZ_EXPECT_INVALID_ARGUMENT(where, ...)           \
  [&]() -> bool {                                                 \
    try {                                                         \
      __VA_ARGS__;                                                \
      return true;                                                \
    } catch (const ::histvs::InvalidArgument&) {                  \
      return false;                                               \
    } catch (...) {                                               \
      ::histvs::fuzz::unexpectedException(where);                 \
    }                                                             \
  }()
