#pragma once
// The folder a command writes its files into (--out). It is made before any
// work starts, so that a place where nothing can be written is refused at
// once, with a sentence naming the option and the path, and not after a long
// run.
#include <string>

namespace histvs::sim {

// Creates `path` and its parents. Throws InvalidArgument when it is empty,
// and ResourceError naming `option`, the path and the reason when it cannot
// be made or written into: a regular file on the way, a read-only or
// special file system (/proc), no permission.
void createOutputFolder(const std::string& option, const std::string& path);

// What createOutputFolder would refuse, found without creating anything
// (for --dry-run): the same exceptions, for the same causes where they can
// be seen beforehand.
void checkOutputFolder(const std::string& option, const std::string& path);

}  // namespace histvs::sim
