#include "histvs_sim/files/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "histvs_sim/files/resource_error.hpp"

namespace histvs::sim {

namespace {

[[noreturn]] void refuse(const std::string& what, const std::string& path, int error) {
  throw ResourceError("Cannot " + what + " '" + path + "': " + std::strerror(error) + ".");
}

// Unique within the process as well: two threads may write the same file.
std::string temporaryName(const std::string& path) {
  static std::atomic<unsigned long> counter{0};
  return path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter.fetch_add(1));
}

}  // namespace

void syncDirectory(const std::string& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) refuse("open the folder", dir, errno);
  const int synced = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  // Some file systems cannot sync a directory (EINVAL); their renames are as
  // durable as they get.
  if (synced != 0 && error != EINVAL) refuse("sync the folder", dir, error);
}

void writeFileAtomic(const std::string& path, std::string_view contents) {
  const std::string tmp = temporaryName(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) refuse("write", path, errno);
  const char* p = contents.data();
  std::size_t left = contents.size();
  int error = 0;
  while (left > 0 && error == 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error = n < 0 ? errno : ENOSPC;
    } else {
      p += n;
      left -= static_cast<std::size_t>(n);
    }
  }
  if (error == 0 && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error == 0 && std::rename(tmp.c_str(), path.c_str()) != 0) error = errno;
  if (error != 0) {
    std::remove(tmp.c_str());
    refuse("write", path, error);
  }
  syncDirectory(std::filesystem::path(path).parent_path().string());
}

void writeImageAtomic(const std::string& path, const cv::Mat& image) {
  const auto dot = path.rfind('.');
  const std::string ext = dot == std::string::npos ? ".png" : path.substr(dot);
  std::vector<unsigned char> buf;
  bool encoded = false;
  try {
    encoded = cv::imencode(ext, image, buf);
  } catch (const cv::Exception& e) {
    throw ResourceError("Cannot encode '" + path + "' as " + ext + ": " + e.what());
  }
  if (!encoded) throw ResourceError("Cannot encode '" + path + "' as " + ext + ".");
  writeFileAtomic(path, std::string_view(reinterpret_cast<const char*>(buf.data()), buf.size()));
}

}  // namespace histvs::sim
