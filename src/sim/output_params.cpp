#include <string>
#include <vector>

#include "hydroarc/params/param.hpp"
#include "hydroarc/sim/closed_loop.hpp"
#include "hydroarc/sim/scenario.hpp"

namespace hydroarc {
namespace {

std::string allowedColumns() {
  std::string s = "a comma-separated subset of";
  for (const auto& n : kColumnNames) s += " " + std::string(n);
  return s + " (each once; empty = all)";
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::vector<int> selectColumns(std::string_view spec, std::string_view key) {
  std::vector<int> out;
  if (trim(spec).empty()) {
    for (int c = 0; c < kColumnCount; ++c) out.push_back(c);
    return out;
  }
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = spec.find(',', start);
    const std::string_view name = trim(spec.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    int found = -1;
    for (int c = 0; c < kColumnCount; ++c) {
      if (kColumnNames[static_cast<std::size_t>(c)] == name) found = c;
    }
    bool repeated = false;
    for (int c : out) repeated = repeated || c == found;
    if (found < 0 || repeated) {
      throw ConfigError(std::string(key), "\"" + std::string(spec) + "\"",
                        allowedColumns() + "; \"" + std::string(name) +
                            (repeated ? "\" is repeated" : "\" is not a column"));
    }
    out.push_back(found);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

std::vector<int> selectColumns(std::string_view spec) {
  return selectColumns(spec, "output.columns");
}

void OutputParams::checkRelations(const OutputParams& p, const KeyPath& path) {
  selectColumns(p.columns, path.key("columns"));
}

}  // namespace hydroarc
