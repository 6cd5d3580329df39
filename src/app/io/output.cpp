#include "hydroarc/io/output.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <type_traits>

#include "hydroarc/io/config.hpp"
#include "hydroarc/version.hpp"

namespace hydroarc {
namespace fs = std::filesystem;

std::string renderTimeseriesCsv(const Recording& rec) {
  std::string out;
  out.reserve(rec.rows.size() * kColumnCount * 16 + 256);
  for (int c = 0; c < kColumnCount; ++c) {
    if (c > 0) out += ',';
    out += kColumnNames[static_cast<std::size_t>(c)];
  }
  out += '\n';
  for (const auto& row : rec.rows) {
    for (int c = 0; c < kColumnCount; ++c) {
      if (c > 0) out += ',';
      out += formatDouble(row[static_cast<std::size_t>(c)]);
    }
    out += '\n';
  }
  return out;
}

namespace {
std::string jsonNumber(double v) {
  return std::isfinite(v) ? formatDouble(v) : "null";
}
}  // namespace

std::string jsonString(const std::string& s) {
  std::string o = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') {
      o += '\\';
      o += ch;
    } else if (static_cast<unsigned char>(ch) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(ch));
      o += buf;
    } else {
      o += ch;
    }
  }
  return o + "\"";
}

std::string renderSummaryJson(const RunSummary& s, const RunInfo& info) {
  std::string o = "{\n";
  auto field = [&o](const char* k, const std::string& v, bool last = false) {
    o += "  \"";
    o += k;
    o += "\": " + v + (last ? "\n" : ",\n");
  };
  field("scenario", jsonString(info.scenario_name));
  field("version", jsonString(kVersion));
  field("commit", jsonString(kCommit));
  // The one status vocabulary (run_summary.hpp); an unstable or diverged
  // run says why.
  field("status", jsonString(std::string(runStatusName(classifyRun(s, info.saturation_limit)))));
  if (diverged(s)) field("diverged", jsonString(divergence(s)));
  // The schema's fields for summary.json; errors over non-finite samples mean nothing.
  const bool meaningless = s.non_finite_values > 0;
  forEachSummaryField(s, [&](const SummaryField& f, auto v) {
    if (!f.in(kInSummaryJson)) return;
    const std::string name(f.name);
    if (meaningless && f.in(kNullWhenNonFinite)) {
      field(name.c_str(), "null");
    } else if constexpr (std::is_same_v<decltype(v), long>) {
      field(name.c_str(), std::to_string(v));
    } else {
      field(name.c_str(), jsonNumber(v));
    }
  });
  field("window_s",
        std::string("[") + jsonNumber(s.window_start_s) + ", " + jsonNumber(s.window_end_s) + "]");
  field("wall_time_s", jsonNumber(info.wall_time_s), true);
  return o + "}\n";
}

void writeFilesAtomically(const std::string& dir,
                          const std::vector<std::pair<std::string, std::string>>& files) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create output directory '" + dir + "': " + ec.message());
  std::vector<fs::path> temps;
  const auto cleanup = [&temps]() {
    std::error_code e2;
    for (const auto& t : temps) fs::remove(t, e2);
  };
  const std::string suffix = ".tmp." + std::to_string(static_cast<long>(::getpid()));
  for (const auto& [name, content] : files) {
    const fs::path tmp = fs::path(dir) / ("." + name + suffix);
    temps.push_back(tmp);
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) {
      cleanup();
      throw std::runtime_error("cannot write '" + tmp.string() + "'");
    }
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    fs::rename(temps[i], fs::path(dir) / files[i].first, ec);
    if (ec) {
      cleanup();
      throw std::runtime_error("cannot rename into '" + (fs::path(dir) / files[i].first).string() +
                               "': " + ec.message());
    }
  }
}

}  // namespace hydroarc
