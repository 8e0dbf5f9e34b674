#include "histvs_sim/studies/output_folder.hpp"

#include <sys/statfs.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <linux/magic.h>
#include <system_error>

#include "histvs/error.hpp"
#include "histvs_sim/files/resource_error.hpp"

namespace histvs::sim {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void refuse(const std::string& option, const std::string& path, const std::string& why) {
  throw ResourceError("Option " + option + " names the folder '" + path + "', " + why + ".");
}

// The nearest part of `path` that exists (the path itself, a parent, or the
// working directory for a relative path none of whose parts exist).
fs::path nearestExisting(const fs::path& path) {
  fs::path p = path;
  std::error_code ec;
  while (!p.empty() && !fs::exists(fs::symlink_status(p, ec)) && p != p.root_path()) p = p.parent_path();
  return p.empty() ? fs::path(".") : p;
}

// Refuses a folder that exists, or would be made in `existing`, where no
// file can be written.
void checkWritable(const std::string& option, const std::string& path, const fs::path& existing) {
  std::error_code ec;
  if (!fs::is_directory(existing, ec)) {
    if (existing == fs::path(path)) refuse(option, path, "which is a file, not a folder");
    refuse(option, path, "which is under '" + existing.string() + "', a file and not a folder");
  }
  struct statfs f {};
  if (::statfs(existing.c_str(), &f) == 0 &&
      (f.f_type == PROC_SUPER_MAGIC || f.f_type == SYSFS_MAGIC || f.f_type == CGROUP2_SUPER_MAGIC))
    refuse(option, path, "on '" + existing.string() + "', a file system of the kernel where no folder can be made");
  struct statvfs v {};
  if (::statvfs(existing.c_str(), &v) == 0 && (v.f_flag & ST_RDONLY))
    refuse(option, path, "on a read-only file system ('" + existing.string() + "')");
  if (::access(existing.c_str(), W_OK | X_OK) != 0)
    refuse(option, path, "and '" + existing.string() + "' cannot be written into: " + std::strerror(errno));
}

}  // namespace

void checkOutputFolder(const std::string& option, const std::string& path) {
  if (path.empty()) detail::fail("Option ", option, " is empty; give the folder to write into.");
  checkWritable(option, path, nearestExisting(path));
}

void createOutputFolder(const std::string& option, const std::string& path) {
  checkOutputFolder(option, path);
  std::error_code ec;
  fs::create_directories(path, ec);
  if (ec) refuse(option, path, "which cannot be created: " + ec.message());
  checkWritable(option, path, path);
}

}  // namespace histvs::sim
