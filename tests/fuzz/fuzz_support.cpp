#include "fuzz_support.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <memory>
#include <typeinfo>

#include <cxxabi.h>

#include "histvs/error.hpp"

namespace histvs::fuzz {
namespace {

namespace fs = std::filesystem;

// P5 (binary PGM), 4 x 3, maxval 255.
const char kTinyPgm[] = "P5\n4 3\n255\n\x10\x40\x80\xc0\x20\x50\x90\xd0\x30\x60\xa0\xe0";

const char kTriObj[] =
    "v -0.1 -0.1 0\nv 0.1 -0.1 0\nv 0 0.1 0\n"
    "vt 0 0\nvt 1 0\nvt 0.5 1\n"
    "f 1/1 2/2 3/3\n";

const char kQuadObj[] =
    "v -0.1 -0.1 0\nv 0.1 -0.1 0\nv 0.1 0.1 0\nv -0.1 0.1 0\n"
    "f 1 2 3 4\n";

const char kPlaneYaml[] =
    "surfaces:\n"
    "  - kind: plane\n"
    "    size: [0.4, 0.3]\n"
    "    texture: {kind: procedural, seed: 3, width: 32, height: 24}\n";

const char kObjectsYaml[] =
    "light: {towards: [-0.4, -0.5, -1], ambient: 0.4}\n"
    "surfaces:\n"
    "  - kind: plane\n"
    "    size: [0.4, 0.3]\n"
    "    texture: {kind: image, path: tiny.pgm}\n"
    "  - kind: box\n"
    "    pose: [0.05, 0, -0.03, 0, 0, 0.4]\n"
    "    size: [0.05, 0.05, 0.05]\n"
    "    texture: {kind: procedural, seed: 2, width: 16, height: 16, mapping: triplanar, scale: 0.1}\n"
    "  - kind: sphere\n"
    "    pose: [-0.05, 0.05, -0.03, 0, 0, 0]\n"
    "    radius: 0.03\n"
    "    texture: {kind: procedural, width: 16, height: 16}\n"
    "  - kind: heightfield\n"
    "    size: [0.1, 0.1]\n"
    "    amplitude: 0.01\n"
    "    frequency: 10\n"
    "    cells_per_wavelength: 4\n"
    "    texture: {kind: procedural, width: 8, height: 8, mapping: planar, scale: 0.1}\n"
    "  - kind: mesh\n"
    "    path: tri.obj\n"
    "    scale: 0.5\n"
    "    texture: {kind: image, path: tiny.pgm}\n";

fs::path makeWorkDir() {
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/histvs-fuzz.XXXXXX";
  if (!::mkdtemp(pattern.data())) {
    std::perror("histvs fuzz: mkdtemp");
    std::abort();
  }
  const fs::path dir = fs::canonical(pattern);
  writeFile(dir / "tiny.pgm", std::string_view(kTinyPgm, sizeof kTinyPgm - 1));
  writeFile(dir / "tri.obj", kTriObj);
  writeFile(dir / "quad.obj", kQuadObj);
  writeFile(dir / "plane.yaml", kPlaneYaml);
  writeFile(dir / "objects.yaml", kObjectsYaml);
  return dir;
}

void removeWorkDir() {
  std::error_code ec;
  fs::remove_all(workDir(), ec);
}

}  // namespace

const fs::path& workDir() {
  static const fs::path dir = makeWorkDir();
  // Registered after `dir` is constructed, so it runs before its destructor.
  static const bool cleanup = (std::atexit(removeWorkDir), true);
  (void)cleanup;
  return dir;
}

void writeFile(const fs::path& path, const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || (size > 0 && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) {
    std::perror(("histvs fuzz: writing " + path.string()).c_str());
    std::abort();
  }
}

void writeFile(const fs::path& path, std::string_view text) {
  writeFile(path, reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
}

bool insideWorkDir(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::path(path), ec);
  if (ec) return false;
  return p.parent_path() == workDir() && fs::is_regular_file(p, ec);
}

void unexpectedException(const char* where) {
  const std::exception_ptr e = std::current_exception();
  try {
    if (e) std::rethrow_exception(e);
  } catch (const std::exception& x) {
    int status = 0;
    const std::unique_ptr<char, void (*)(void*)> name(abi::__cxa_demangle(typeid(x).name(), nullptr, nullptr, &status),
                                                      std::free);
    std::fprintf(stderr, "\nhistvs fuzz: %s threw %s (not histvs::InvalidArgument): %s\n", where,
                 name ? name.get() : typeid(x).name(), x.what());
    std::fflush(stderr);
    std::abort();
  } catch (...) {
  }
  std::fprintf(stderr, "\nhistvs fuzz: %s threw a non-std::exception\n", where);
  std::fflush(stderr);
  std::abort();
}

bool verbose() {
  static const bool v = std::getenv("HISTVS_FUZZ_VERBOSE") != nullptr;
  return v;
}

void silenceStdout() {
  if (verbose()) return;
  static const bool done = [] {
    std::fflush(stdout);
    if (!std::freopen("/dev/null", "w", stdout)) std::perror("histvs fuzz: freopen stdout");
    return true;
  }();
  (void)done;
}

}  // namespace histvs::fuzz

namespace histvs::fuzz {

void silenceOutput() {
  if (verbose()) return;
  silenceStdout();
  std::cout.rdbuf(nullptr);
  std::cerr.rdbuf(nullptr);
}

}  // namespace histvs::fuzz
