// A table as an HDF5 file in memory (a campaign's runs.h5): renderHdf5Table.

#include <hdf5.h>

#include <filesystem>
#include <stdexcept>

#include "hdf5_util.hpp"
#include "hydroarc/io/timeseries_writer.hpp"

namespace hydroarc {
namespace fs = std::filesystem;
using namespace io_detail;

std::string renderHdf5Table(const std::vector<TableColumn>& columns,
                            const std::vector<std::pair<std::string, std::string>>& attributes) {
  h5Start();  // errors become exceptions
  const auto rows = [](const TableColumn& c) {
    return std::visit([](const auto& v) { return v.size(); }, c.values);
  };
  const std::size_t n = columns.empty() ? 0 : rows(columns.front());
  for (const TableColumn& c : columns) {
    if (rows(c) != n) throw std::logic_error("renderHdf5Table: columns of different lengths");
  }
  // The file is built in memory (the core driver, no backing store): libhdf5
  // does no file I/O, so a full disk is an ordinary write error of the caller,
  // never a half-closed HDF5 file.
  const fs::path name("table.h5 (in memory)");
  H5Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (!fapl.ok() || H5Pset_fapl_core(fapl.get(), std::size_t{1} << 20, 0) < 0)
    h5Fail("cannot create", name);
  errno = 0;
  H5Id file(H5Fcreate(name.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, fapl.get()), H5Fclose);
  if (!file.ok()) h5Fail("cannot create", name);
  const hsize_t len = n;
  H5Id space(H5Screate_simple(1, &len, nullptr), H5Sclose);
  H5Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  // No object times: the same table gives the same bytes (no clock in results).
  if (!space.ok() || !dcpl.ok() || H5Pset_obj_track_times(dcpl.get(), 0) < 0)
    h5Fail("cannot create", name);
  for (const TableColumn& c : columns) {
    const auto dataset = [&](hid_t file_type, hid_t mem_type, const void* data) {
      H5Id ds(H5Dcreate2(file.get(), c.name.c_str(), file_type, space.get(), H5P_DEFAULT,
                         dcpl.get(), H5P_DEFAULT),
              H5Dclose);
      if (!ds.ok() ||
          (n > 0 && H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)) {
        h5Fail("cannot write dataset '" + c.name + "' to", name);
      }
    };
    if (const auto* reals = std::get_if<std::vector<double>>(&c.values)) {
      std::vector<double> v(*reals);
      for (double& x : v) {
        if (x == 0.0) x = 0.0;  // -0 as the CSV prints it
      }
      dataset(H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.data());
    } else if (const auto* ints = std::get_if<std::vector<std::int64_t>>(&c.values)) {
      dataset(H5T_STD_I64LE, H5T_NATIVE_INT64, ints->data());
    } else {
      const auto& texts = std::get<std::vector<std::string>>(c.values);
      std::vector<const char*> p;
      p.reserve(texts.size());
      for (const std::string& t : texts) p.push_back(t.c_str());
      const H5Id type = h5Utf8Type(name);
      dataset(type.get(), type.get(), p.data());
    }
  }
  for (const auto& [attr, text] : attributes) {
    h5StringAttribute(file.get(), attr.c_str(), text, name);
  }
  if (H5Fflush(file.get(), H5F_SCOPE_GLOBAL) < 0) h5Fail("cannot write", name);
  const ssize_t size = H5Fget_file_image(file.get(), nullptr, 0);
  if (size <= 0) h5Fail("cannot write", name);
  std::string image(static_cast<std::size_t>(size), '\0');
  if (H5Fget_file_image(file.get(), image.data(), image.size()) != size)
    h5Fail("cannot write", name);
  if (!file.reset()) h5Fail("cannot write", name);
  return image;
}

}  // namespace hydroarc
