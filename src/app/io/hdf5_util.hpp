#pragma once
// libhdf5 (C API) helpers shared by timeseries.h5 and the table files (private
// to src/app/io): identifiers closed by their own close function, errors as
// exceptions naming the file.

#include <hdf5.h>

#include <cerrno>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>

#include "hydroarc/io/os_io.hpp"

namespace hydroarc::io_detail {

/// Closes an HDF5 identifier with its own close function.
class H5Id {
 public:
  H5Id() = default;
  H5Id(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~H5Id() { reset(); }
  H5Id(H5Id&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  H5Id& operator=(H5Id&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      close_ = o.close_;
      o.id_ = -1;
    }
    return *this;
  }
  H5Id(const H5Id&) = delete;
  H5Id& operator=(const H5Id&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }
  /// Closes now; false if the close failed (a write error surfaces here).
  bool reset() {
    bool good = true;
    if (id_ >= 0 && close_ != nullptr) good = close_(id_) >= 0;
    id_ = -1;
    return good;
  }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

/// Before the first HDF5 call of the process: no clean-up of libhdf5 at exit.
/// Every file is closed explicitly; a file whose close failed (a full disk)
/// stays half-closed in the library, and its exit handler would crash on it
/// (SIGSEGV in H5F__close_cb) after the error was reported. Ignored if the
/// library was already in use (e.g. h5py in the same process).
inline void h5Start() {
  static std::once_flag once;
  std::call_once(once, [] { (void)H5dont_atexit(); });
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become exceptions
}

[[noreturn]] inline void h5Fail(const std::string& what, const std::filesystem::path& path) {
  const int err = errno;
  throw std::runtime_error(what + " '" + path.string() +
                           "': " + (err != 0 ? osError(err) : std::string("HDF5 library error")));
}

/// A variable-length UTF-8 string type.
inline H5Id h5Utf8Type(const std::filesystem::path& path) {
  H5Id type(H5Tcopy(H5T_C_S1), H5Tclose);
  if (!type.ok() || H5Tset_size(type.get(), H5T_VARIABLE) < 0 ||
      H5Tset_cset(type.get(), H5T_CSET_UTF8) < 0) {
    h5Fail("cannot create a string type for", path);
  }
  return type;
}

/// Writes the UTF-8 string attribute `name` on `obj` of the file at `path`.
inline void h5StringAttribute(hid_t obj, const char* name, const std::string& text,
                              const std::filesystem::path& path) {
  const H5Id type = h5Utf8Type(path);
  H5Id space(H5Screate(H5S_SCALAR), H5Sclose);
  if (!space.ok()) h5Fail("cannot write attribute '" + std::string(name) + "' to", path);
  H5Id attr(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  const char* p = text.c_str();
  if (!attr.ok() || H5Awrite(attr.get(), type.get(), &p) < 0)
    h5Fail("cannot write attribute '" + std::string(name) + "' to", path);
}

}  // namespace hydroarc::io_detail
