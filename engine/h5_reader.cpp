#include "h5_reader.hpp"

#include <hdf5.h>

#include <filesystem>
#include <stdexcept>

#include "errors.hpp"

namespace vanedem {
namespace {

// Closes an HDF5 identifier when it goes out of scope.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  operator hid_t() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

}  // namespace

H5Reader::H5Reader(const std::string& path) : path_(path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": no such file");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw InputError(path + ": not an HDF5 file");
  file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  // A running output (OUT.h5.partial, written in HDF5's SWMR mode) opens only as its reader.
  if (file_ < 0) file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT);
  if (file_ < 0) throw InputError(path + ": cannot open the HDF5 file");
}

H5Reader::~H5Reader() {
  if (file_ >= 0) H5Fclose(file_);
}

bool H5Reader::has_attribute(const std::string& name) const {
  return H5Aexists(file_, name.c_str()) > 0;
}

bool H5Reader::has_object(const std::string& name) const {
  // H5Lexists needs every intermediate link to exist: walk the path.
  std::string prefix;
  std::size_t start = name.empty() || name[0] != '/' ? 0 : 1;
  while (start <= name.size()) {
    const std::size_t end = name.find('/', start);
    prefix = name.substr(0, end);
    if (prefix.empty() || prefix == "/") break;
    if (H5Lexists(file_, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return H5Oexists_by_name(file_, name.c_str(), H5P_DEFAULT) > 0;
}

std::optional<std::vector<double>> H5Reader::numbers(const std::string& name) const {
  if (!has_attribute(name)) return std::nullopt;
  Handle a(H5Aopen(file_, name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!a.ok()) return std::nullopt;
  Handle t(H5Aget_type(a), H5Tclose);
  const H5T_class_t c = H5Tget_class(t);
  if (c != H5T_FLOAT && c != H5T_INTEGER) return std::nullopt;
  Handle s(H5Aget_space(a), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(s);
  if (n < 0) return std::nullopt;
  std::vector<double> v(static_cast<std::size_t>(n));
  if (n > 0 && H5Aread(a, H5T_NATIVE_DOUBLE, v.data()) < 0) return std::nullopt;
  return v;
}

std::optional<double> H5Reader::number(const std::string& name) const {
  const auto v = numbers(name);
  if (!v || v->size() != 1) return std::nullopt;
  return (*v)[0];
}

std::optional<std::string> H5Reader::text(const std::string& name) const {
  if (!has_attribute(name)) return std::nullopt;
  Handle a(H5Aopen(file_, name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!a.ok()) return std::nullopt;
  Handle t(H5Aget_type(a), H5Tclose);
  if (H5Tget_class(t) != H5T_STRING) return std::nullopt;
  if (H5Tis_variable_str(t) > 0) {
    Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem, H5T_VARIABLE);
    H5Tset_cset(mem, H5Tget_cset(t));
    char* value = nullptr;
    if (H5Aread(a, mem, &value) < 0 || value == nullptr) return std::nullopt;
    std::string out(value);
    H5free_memory(value);
    return out;
  }
  const std::size_t size = H5Tget_size(t);
  std::string out(size, '\0');
  if (H5Aread(a, t, out.data()) < 0) return std::nullopt;
  const std::size_t nul = out.find('\0');
  if (nul != std::string::npos) out.resize(nul);
  return out;
}

std::vector<std::size_t> H5Reader::shape(const std::string& dataset) const {
  if (!has_object(dataset)) throw InputError(path_ + ": no dataset " + dataset);
  Handle d(H5Dopen2(file_, dataset.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.ok()) throw InputError(path_ + ": " + dataset + " is not a dataset");
  Handle s(H5Dget_space(d), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(s);
  if (rank < 0) throw std::runtime_error(path_ + ": cannot read the shape of " + dataset);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(s, dims.data(), nullptr);
  return {dims.begin(), dims.end()};
}

H5Type H5Reader::type(const std::string& dataset) const {
  if (!has_object(dataset)) throw InputError(path_ + ": no dataset " + dataset);
  Handle d(H5Dopen2(file_, dataset.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.ok()) throw InputError(path_ + ": " + dataset + " is not a dataset");
  Handle t(H5Dget_type(d), H5Tclose);
  const int size = static_cast<int>(H5Tget_size(t));
  switch (H5Tget_class(t)) {
    case H5T_FLOAT:
      return {"Float", size};
    case H5T_INTEGER: {
      const bool is_signed = H5Tget_sign(t) != H5T_SGN_NONE;
      if (size == 1) return {is_signed ? "Char" : "UChar", 1};
      return {is_signed ? "Int" : "UInt", size};
    }
    default:
      throw InputError(path_ + ": " + dataset + " is neither a float nor an integer dataset");
  }
}

std::vector<double> H5Reader::read(const std::string& dataset) const {
  std::size_t n = 1;
  for (std::size_t d : shape(dataset)) n *= d;
  Handle d(H5Dopen2(file_, dataset.c_str(), H5P_DEFAULT), H5Dclose);
  std::vector<double> v(n);
  if (n > 0 && H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    throw std::runtime_error(path_ + ": cannot read " + dataset);
  return v;
}

}  // namespace vanedem
