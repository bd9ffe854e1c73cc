#include "h5_writer.hpp"

#include <hdf5.h>

#include <algorithm>

#include <sys/statvfs.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <cstring>
#include <stdexcept>

#include "errors.hpp"

namespace vanedem {
namespace fs = std::filesystem;
namespace {
void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5: " + what);
}
// Why a write failed, as far as the system says (HDF5's file driver leaves errno set, though not
// always: a flush's later calls may clear it; then a file system without free blocks says it).
// The errno a system call of HDF5's file driver failed with, from HDF5's error stack, whose
// entries say "..., errno = 28, error message = 'No space left on device'" (0 if none does).
herr_t find_errno(unsigned, const H5E_error2_t* e, void* found) {
  const char* at = e->desc ? std::strstr(e->desc, "errno = ") : nullptr;
  if (at && *static_cast<int*>(found) == 0) *static_cast<int*>(found) = std::atoi(at + 8);
  return 0;
}

std::string reason(int err, const std::string& path = "") {
  if (err == 0) H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, find_errno, &err);
  if (err == 0 && !path.empty()) {
    const std::string dir = fs::path(path).parent_path().string();
    struct statvfs st {};
    if (::statvfs(dir.empty() ? "." : dir.c_str(), &st) == 0 && st.f_bavail == 0) err = ENOSPC;
  }
  if (err == ENOSPC || err == EDQUOT) return "disk full: " + std::string(std::strerror(err));
  return err != 0 ? std::strerror(err) : "disk full?";
}
}  // namespace

H5Writer::H5Writer(const std::string& path, Mode mode) : path_(path) {
  // No HDF5 clean-up at exit: after a failed write (a full disk) the file cannot be closed, and
  // HDF5's atexit handler would close it again and crash (SIGSEGV in H5F__close_cb, HDF5 1.10).
  // Every file is closed explicitly, and the process is ending anyway.
  H5dont_atexit();
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported by the exceptions below
  errno = 0;
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  if (mode != Mode::create) H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);  // SWMR's format
  if (mode == Mode::reopen) {
    // A writer killed in SWMR mode leaves the superblock's "open for writing" flags set, and
    // possibly an end-of-allocation mark past the end of what reached the file; HDF5 refuses
    // such a file unless told, as its h5clear tool tells it, through these two properties
    // (HDF5 1.10's H5F_ACS_CLEAR_STATUS_FLAGS_NAME and H5F_ACS_SKIP_EOF_CHECK_NAME). The
    // resume then cuts every dataset back to the checkpoint's rows (run.cpp).
    hbool_t yes = 1;
    H5Pset(fapl, "clear_status_flags", &yes);
    H5Pset(fapl, "skip_eof_check", &yes);
    file_ = H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl);
  } else {
    file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  }
  H5Pclose(fapl);
  if (file_ < 0)
    throw InputError(path + (mode == Mode::reopen ? ": cannot open the unfinished output file" : ": cannot create the output file") +
                     (errno ? std::string(" (") + std::strerror(errno) + ")" : ""));
}

H5Writer::~H5Writer() {
  for (const auto& [name, set] : open_) H5Dclose(set);
  if (file_ >= 0) H5Fclose(file_);
}

void H5Writer::close() {
  if (file_ < 0) return;
  errno = 0;
  herr_t flushed = H5Fflush(file_, H5F_SCOPE_GLOBAL);
  const int err = errno;
  for (const auto& [name, set] : open_) H5Dclose(set);
  open_.clear();
  const herr_t closed = H5Fclose(file_);
  file_ = -1;
  check(flushed < 0 ? flushed : closed, "cannot write " + path_ + " (" + reason(err ? err : errno, path_) + ")");
}

void H5Writer::group(const std::string& name) {
  const hid_t g = H5Gcreate2(file_, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  check(g, "cannot create group " + name);
  H5Gclose(g);
}

bool H5Writer::compressed(const std::vector<std::size_t>& dims) {
  std::size_t total = 1;
  for (const std::size_t x : dims) total *= x;
  return dims.size() >= 2 && total > 4096;
}

void H5Writer::write(const std::string& name, long type, const void* data, const std::vector<std::size_t>& dims) {
  std::vector<hsize_t> d(dims.begin(), dims.end());
  const hid_t space = H5Screate_simple(static_cast<int>(d.size()), d.data(), nullptr);
  check(space, "cannot create dataspace for " + name);
  hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
  hsize_t total = 1;
  for (auto x : d) total *= x;
  if (compressed(dims)) {  // large arrays: chunked and compressed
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
  check(st, "cannot write dataset " + name + " to " + path_ + " (" + reason(err, path_) + ")");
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
  // (one written by an earlier session of a resumed run that was stopped while finishing: replaced)
  if (H5Aexists(file, name.c_str()) > 0) H5Adelete(file, name.c_str());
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

namespace {
hid_t native(H5Writer::Type type) {
  switch (type) {
    case H5Writer::Type::int64: return H5T_NATIVE_INT64;
    case H5Writer::Type::int8: return H5T_NATIVE_INT8;
    default: return H5T_NATIVE_DOUBLE;
  }
}
}  // namespace

void H5Writer::growing(const std::string& name, Type type, const std::vector<std::size_t>& row, bool compress,
                       std::size_t expected) {
  std::vector<hsize_t> dims{0}, max{H5S_UNLIMITED}, chunk;
  hsize_t per_row = 1;
  for (const std::size_t d : row) {
    dims.push_back(d);
    max.push_back(d);
    per_row *= d;
  }
  // Chunks of whole rows: 1024 rows of a series (8 kB, so that a flush writes little), about
  // 64 k values of larger rows, and one row of a compressed dataset. A compressed chunk that
  // grows is written anew elsewhere in the file, so a kill after a checkpoint could leave the
  // index pointing at a chunk that never reached the disk, rows of before the checkpoint with
  // it; a chunk of one row is written once, whole. (An uncompressed chunk keeps its place.)
  chunk = dims;
  chunk[0] = compress ? 1 : row.empty() ? 1024 : std::max<hsize_t>(1, 65536 / std::max<hsize_t>(per_row, 1));
  chunk[0] = std::max<hsize_t>(1, std::min<hsize_t>(chunk[0], expected));
  const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max.data());
  check(space, "cannot create dataspace for " + name);
  const hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(plist, static_cast<int>(chunk.size()), chunk.data());
  if (compress) {
    H5Pset_shuffle(plist);
    H5Pset_deflate(plist, 4);
  }
  errno = 0;
  const hid_t set = H5Dcreate2(file_, name.c_str(), native(type), space, H5P_DEFAULT, plist, H5P_DEFAULT);
  H5Pclose(plist);
  H5Sclose(space);
  check(set, "cannot create dataset " + name + " in " + path_ + " (" + reason(errno, path_) + ")");
  open_[name] = set;
}

long H5Writer::handle(const std::string& name) {
  auto it = open_.find(name);
  if (it != open_.end()) return it->second;
  const hid_t set = H5Dopen2(file_, name.c_str(), H5P_DEFAULT);
  check(set, path_ + " has no dataset " + name);
  open_[name] = set;
  return set;
}

std::size_t H5Writer::rows(const std::string& name) {
  const hid_t space = H5Dget_space(handle(name));
  check(space, "cannot read the shape of " + name);
  hsize_t dims[8] = {};
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank >= 1 && rank <= 8) H5Sget_simple_extent_dims(space, dims, nullptr);
  H5Sclose(space);
  return static_cast<std::size_t>(dims[0]);
}

void H5Writer::set_rows(const std::string& name, std::size_t rows) {
  const hid_t set = handle(name);
  const hid_t space = H5Dget_space(set);
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(1, H5Sget_simple_extent_ndims(space))));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  H5Sclose(space);
  dims[0] = rows;
  // A writer killed between allocating a chunk and writing it leaves the chunk's space past the
  // file's end of allocation, where HDF5 refuses to free it: the end is moved past every chunk
  // first (the chunks cut off are then freed; none kept lies there, see growing()).
  haddr_t end = 0, eoa = 0;
  hsize_t chunks = 0;
  if (H5Dget_num_chunks(set, H5S_ALL, &chunks) >= 0 && H5Fget_eoa(file_, &eoa) >= 0) {
    for (hsize_t i = 0; i < chunks; ++i) {
      haddr_t address = 0;
      hsize_t size = 0;
      if (H5Dget_chunk_info(set, H5S_ALL, i, nullptr, nullptr, &address, &size) >= 0 && address != HADDR_UNDEF)
        end = std::max<haddr_t>(end, address + size);
    }
    if (end > eoa) H5Fincrement_filesize(file_, end - eoa);
  }
  errno = 0;
  const herr_t st = H5Dset_extent(set, dims.data());  // (before the message: its reason reads errno)
  check(st, "cannot resize dataset " + name + " in " + path_ + " (" + reason(errno, path_) + ")");
}

void H5Writer::append(const std::string& name, const void* data, std::size_t rows) {
  if (rows == 0) return;
  const hid_t set = handle(name);
  hid_t space = H5Dget_space(set);
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(1, rank)));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  H5Sclose(space);
  std::vector<hsize_t> start(dims.size(), 0), count(dims);
  start[0] = dims[0];
  count[0] = rows;
  dims[0] += rows;
  errno = 0;
  herr_t st = H5Dset_extent(set, dims.data());
  int err = errno;
  if (st >= 0) {
    const hid_t type = H5Dget_type(set);
    const hid_t file_space = H5Dget_space(set);
    H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
    const hid_t memory = H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr);
    errno = 0;
    st = H5Dwrite(set, type, memory, file_space, H5P_DEFAULT, data);  // (the file's type is the native one)
    err = errno;
    H5Sclose(memory);
    H5Sclose(file_space);
    H5Tclose(type);
  }
  check(st, "cannot write dataset " + name + " to " + path_ + " (" + reason(err, path_) + ")");
}

void H5Writer::start_swmr() {
  errno = 0;
  const herr_t st = H5Fstart_swmr_write(file_);
  check(st, "cannot start SWMR writing of " + path_ + " (" + reason(errno, path_) + ")");
}

void H5Writer::flush() {
  errno = 0;
  const herr_t st = H5Fflush(file_, H5F_SCOPE_GLOBAL);
  check(st, "cannot write " + path_ + " (" + reason(errno, path_) + ")");
}

void H5Writer::remove(const std::string& name) {
  auto it = open_.find(name);
  if (it != open_.end()) {
    H5Dclose(it->second);
    open_.erase(it);
  }
  const herr_t st = H5Ldelete(file_, name.c_str(), H5P_DEFAULT);
  check(st, "cannot remove " + name + " from " + path_);
}

bool H5Writer::has(const std::string& name) const {
  const std::size_t slash = name.find('/', 1);
  if (slash != std::string::npos && H5Lexists(file_, name.substr(0, slash).c_str(), H5P_DEFAULT) <= 0) return false;
  return H5Lexists(file_, name.c_str(), H5P_DEFAULT) > 0;
}

void H5Writer::write_into(const std::string& name, const double* data) {
  errno = 0;
  const herr_t st = H5Dwrite(handle(name), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  check(st, "cannot write dataset " + name + " to " + path_ + " (" + reason(errno, path_) + ")");
}

}  // namespace vanedem
