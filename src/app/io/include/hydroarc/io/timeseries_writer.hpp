#pragma once
// The streaming time-series writers of `hydroarc run` (docs/outputs.md): the
// time series is written while the loop runs, in bounded memory
// (timeseries.csv or timeseries.h5, output.* keys); and table files in HDF5
// (a campaign's runs.h5).

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "hydroarc/sim/closed_loop.hpp"

namespace hydroarc {

/// An upper bound of the bytes of the time-series file of `samples` control
/// samples written every `decimation`-th, with `columns` columns.
std::uintmax_t estimateTimeseriesBytes(OutputFormat format, long samples, int decimation,
                                       std::size_t columns);

/// Receives the rows of a run and writes the selected columns of every
/// decimation-th one; finish() completes the file (the HDF5 file gets the
/// config and summary texts as attributes).
class TimeseriesWriter {
 public:
  virtual ~TimeseriesWriter() = default;
  virtual void write(const Row& row) = 0;
  virtual void finish(const std::string& config_toml, const std::string& summary_json) = 0;
  /// timeseries.csv or timeseries.h5.
  static const char* fileName(OutputFormat format);
};

/// The writer of `format` for the file `path`, with the columns (indices of
/// kColumnNames) given.
std::unique_ptr<TimeseriesWriter> makeTimeseriesWriter(OutputFormat format,
                                                       const std::filesystem::path& path,
                                                       std::vector<int> columns, int decimation);

/// One column of a table file: float64, int64 or UTF-8 strings, one entry per row.
struct TableColumn {
  std::string name;
  std::variant<std::vector<double>, std::vector<std::int64_t>, std::vector<std::string>> values;
};

/// A table as the bytes of an HDF5 file (built in memory; write them with
/// RunDirectory::writeFile): one 1-D dataset per column, named as the column
/// (float64, int64 or variable-length UTF-8 strings), and the string attributes
/// given (UTF-8) on the file. -0 is stored as 0, as the CSV prints it; no object
/// times are stored, so the same table gives the same bytes. Every column must
/// have the same length. Throws std::runtime_error on a libhdf5 failure.
std::string renderHdf5Table(const std::vector<TableColumn>& columns,
                            const std::vector<std::pair<std::string, std::string>>& attributes);

}  // namespace hydroarc
