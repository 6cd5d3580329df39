#pragma once
// Result files of a run: timeseries.csv, summary.json, config.toml. All are
// rendered in memory first and then written atomically (temporary file in the
// same folder, then rename), so a failed run leaves no partial file behind.

#include <string>
#include <utility>
#include <vector>

#include "hydroarc/sim/metrics.hpp"

namespace hydroarc {

/// One row per control sample, header from kColumnNames, numbers in shortest
/// round-trip form.
std::string renderTimeseriesCsv(const Recording& rec);

struct RunInfo {
  std::string scenario_name;
  double wall_time_s = 0.0;  ///< wall time of the closed-loop simulation alone
  double saturation_limit = kDefaultSaturationLimit;  ///< simulation.saturation_limit
};
std::string renderSummaryJson(const RunSummary& s, const RunInfo& info);

/// s as a JSON string literal ('"' and '\\' escaped, control characters as
/// \\u00XX): summary.json's and a campaign's summary.json's strings.
std::string jsonString(const std::string& s);

/// Writes every (file name, content) into dir (created if missing). Each file
/// is written to a temporary name and renamed into place only after all of
/// them were written; on any failure the temporaries are removed and
/// std::runtime_error is thrown naming the path.
void writeFilesAtomically(const std::string& dir,
                          const std::vector<std::pair<std::string, std::string>>& files);

}  // namespace hydroarc
