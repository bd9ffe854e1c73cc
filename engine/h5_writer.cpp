#include "h5_writer.hpp"

#include <hdf5.h>

#include <algorithm>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "errors.hpp"

namespace vanedem {
namespace {
void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5: " + what);
}
// Why a write failed, as far as the system says (HDF5's file driver leaves errno set).
std::string reason(int err) {
  if (err == ENOSPC || err == EDQUOT) return "disk full: " + std::string(std::strerror(err));
  return err != 0 ? std::strerror(err) : "disk full?";
}
}  // namespace

H5Writer::H5Writer(const std::string& path) : path_(path) {
  // No HDF5 clean-up at exit: after a failed write (a full disk) the file cannot be closed, and
  // HDF5's atexit handler would close it again and crash (SIGSEGV in H5F__close_cb, HDF5 1.10).
  // Every file is closed explicitly, and the process is ending anyway.
  H5dont_atexit();
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported by the exceptions below
  errno = 0;
  file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file_ < 0)
    throw InputError(path + ": cannot create the output file" + (errno ? std::string(" (") + std::strerror(errno) + ")" : ""));
}

H5Writer::~H5Writer() {
  if (file_ >= 0) H5Fclose(file_);
}

void H5Writer::close() {
  if (file_ < 0) return;
  errno = 0;
  const herr_t flushed = H5Fflush(file_, H5F_SCOPE_GLOBAL);
  const herr_t closed = H5Fclose(file_);
  file_ = -1;
  check(flushed < 0 ? flushed : closed, "cannot write " + path_ + " (" + reason(errno) + ")");
}

void H5Writer::group(const std::string& name) {
  const hid_t g = H5Gcreate2(file_, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  check(g, "cannot create group " + name);
  H5Gclose(g);
}

void H5Writer::write(const std::string& name, long type, const void* data, const std::vector<std::size_t>& dims) {
  std::vector<hsize_t> d(dims.begin(), dims.end());
  const hid_t space = H5Screate_simple(static_cast<int>(d.size()), d.data(), nullptr);
  check(space, "cannot create dataspace for " + name);
  hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
  hsize_t total = 1;
  for (auto x : d) total *= x;
  if (d.size() >= 2 && total > 4096) {  // large arrays: chunked and compressed
    // Chunks of whole rows, about 64 k values each (a snapshot of 1500 beads is one row).
    std::vector<hsize_t> chunk(d);
    const hsize_t row = total / d[0];
    chunk[0] = std::max<hsize_t>(1, std::min<hsize_t>(d[0], 65536 / std::max<hsize_t>(row, 1)));
    H5Pset_chunk(plist, static_cast<int>(chunk.size()), chunk.data());
    H5Pset_shuffle(plist);
    H5Pset_deflate(plist, 4);
  }
  const hid_t set = H5Dcreate2(file_, name.c_str(), type, space, H5P_DEFAULT, plist, H5P_DEFAULT);
  H5Pclose(plist);
  H5Sclose(space);
  check(set, "cannot create dataset " + name);
  errno = 0;
  const herr_t st = total > 0 ? H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) : 0;
  const int err = errno;
  H5Dclose(set);
  check(st, "cannot write dataset " + name + " to " + path_ + " (" + reason(err) + ")");
}

void H5Writer::dataset(const std::string& name, const std::vector<double>& data, const std::vector<std::size_t>& dims) {
  write(name, H5T_NATIVE_DOUBLE, data.data(), dims);
}
void H5Writer::dataset(const std::string& name, const std::vector<std::int64_t>& data, const std::vector<std::size_t>& dims) {
  write(name, H5T_NATIVE_INT64, data.data(), dims);
}
void H5Writer::dataset(const std::string& name, const std::vector<std::int8_t>& data, const std::vector<std::size_t>& dims) {
  write(name, H5T_NATIVE_INT8, data.data(), dims);
}

namespace {
void write_attribute(hid_t file, const std::string& name, hid_t type, hid_t space, const void* value) {
  const hid_t a = H5Acreate2(file, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  check(a, "cannot create attribute " + name);
  const herr_t st = H5Awrite(a, type, value);
  H5Aclose(a);
  check(st, "cannot write attribute " + name);
}
}  // namespace

void H5Writer::attribute(const std::string& name, double value) {
  const hid_t s = H5Screate(H5S_SCALAR);
  write_attribute(file_, name, H5T_NATIVE_DOUBLE, s, &value);
  H5Sclose(s);
}
void H5Writer::attribute(const std::string& name, long long value) {
  const hid_t s = H5Screate(H5S_SCALAR);
  const std::int64_t v = value;
  write_attribute(file_, name, H5T_NATIVE_INT64, s, &v);
  H5Sclose(s);
}
void H5Writer::attribute(const std::string& name, const std::string& value) {
  // Variable-length UTF-8, which h5py reads as str.
  const hid_t s = H5Screate(H5S_SCALAR);
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  const char* text = value.c_str();
  write_attribute(file_, name, t, s, &text);
  H5Tclose(t);
  H5Sclose(s);
}
void H5Writer::attribute(const std::string& name, const std::array<double, 3>& value) {
  const hsize_t three = 3;
  const hid_t s = H5Screate_simple(1, &three, nullptr);
  write_attribute(file_, name, H5T_NATIVE_DOUBLE, s, value.data());
  H5Sclose(s);
}

}  // namespace vanedem
