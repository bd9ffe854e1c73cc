#pragma once
// A thin reader over the HDF5 C library for the run files of docs/output-format.md (used by
// `vanedem show` and the XDMF writer): root attributes, and the shape, type and float64 content
// of datasets.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace vanedem {

// The element type of a dataset, as XDMF names it: NumberType "Float", "Int", "UInt", "Char" or
// "UChar", and the size in bytes.
struct H5Type {
  std::string number_type;
  int precision = 0;
};

class H5Reader {
 public:
  explicit H5Reader(const std::string& path);  // opens read-only; throws InputError
  ~H5Reader();
  H5Reader(const H5Reader&) = delete;
  H5Reader& operator=(const H5Reader&) = delete;

  const std::string& path() const { return path_; }
  bool has_attribute(const std::string& name) const;
  bool has_object(const std::string& name) const;  // a group or dataset, e.g. "/snapshots"

  // Root attributes; nullopt when absent or of another kind.
  std::optional<double> number(const std::string& name) const;   // any numeric scalar
  std::optional<std::string> text(const std::string& name) const;  // a string
  std::optional<std::vector<double>> numbers(const std::string& name) const;  // a numeric array

  std::vector<std::size_t> shape(const std::string& dataset) const;  // throws if absent
  H5Type type(const std::string& dataset) const;
  std::vector<double> read(const std::string& dataset) const;  // all elements, converted to float64

 private:
  long file_ = -1;
  std::string path_;
};

}  // namespace vanedem
