#pragma once
// A run's progress.csv without its wall-clock column (the only one that is
// not deterministic), for bit-for-bit comparisons of learning curves.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace hrlq::testing {

inline std::string ProgressWithoutWallClock(const std::filesystem::path& progress_csv) {
  std::ifstream file(progress_csv);
  std::string out, line;
  while (std::getline(file, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (cells.size() > 4) cells.erase(cells.begin() + 4);  // wall_s
    for (const auto& c : cells) out += c + ",";
    out += "\n";
  }
  return out;
}

}  // namespace hrlq::testing
