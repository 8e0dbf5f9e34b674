#include "histvs_sim/studies/run_log.hpp"

#include <array>
#include <cstdio>

namespace histvs::sim {

namespace {

constexpr const char* kMessage = "message";
constexpr const char* kChecksum = "checksum";

std::string hex(std::uint32_t v) {
  char b[9];
  std::snprintf(b, sizeof b, "%08x", v);
  return b;
}

}  // namespace

std::uint32_t crc32(std::string_view bytes) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (unsigned char b : bytes) c = table[(c ^ b) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::string runLogHeader(const StudyRow& row) {
  std::string s;
  for (const auto& [name, value] : row) s += name + ",";
  return s + kMessage + "," + kChecksum + "\n";
}

std::string runLogLine(const StudyRow& row, const std::string& message) {
  std::string s;
  for (const auto& [name, value] : row) s += value + ",";
  s += message;
  return s + "," + hex(crc32(s)) + "\n";
}

std::string oneLineMessage(std::string text) {
  for (char& c : text) {
    if (c == ',') c = ';';
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

RunLog parseRunLog(const std::string& text) {
  RunLog log;
  std::vector<std::string> header;
  std::size_t start = 0;
  int number = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    ++number;
    if (end == std::string::npos) {
      log.problems.push_back({number, "is cut short (no newline: a write interrupted by a kill)"});
      break;
    }
    const std::string line = text.substr(start, end - start);
    start = end + 1;
    std::vector<std::string> cells = csvCells(line);
    if (header.empty()) {
      header = cells;
      log.checksummed = header.size() >= 2 && header[header.size() - 2] == kMessage && header.back() == kChecksum;
      log.columns.assign(header.begin(), header.end() - (log.checksummed ? 2 : 0));
      continue;
    }
    if (cells == header) continue;
    if (cells.size() != header.size()) {
      log.problems.push_back({number, "has " + std::to_string(cells.size()) + " fields, the header " +
                                          std::to_string(header.size())});
      continue;
    }
    RunLogEntry e;
    e.line = number;
    if (log.checksummed) {
      const std::string body = line.substr(0, line.rfind(','));
      if (cells.back() != hex(crc32(body))) {
        log.problems.push_back({number, "fails its checksum (" + cells.back() + " written, " + hex(crc32(body)) +
                                            " computed): it was changed or damaged after it was written"});
        continue;
      }
      e.message = cells[cells.size() - 2];
    }
    for (std::size_t i = 0; i < log.columns.size(); ++i) e.row.emplace_back(log.columns[i], cells[i]);
    log.entries.push_back(std::move(e));
  }
  return log;
}

}  // namespace histvs::sim
