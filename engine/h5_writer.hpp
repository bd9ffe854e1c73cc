#pragma once
// A thin writer over the HDF5 C library for the layout of docs/output-format.md: groups,
// float64/int64/int8 datasets of any rank, and scalar, string and 3-vector attributes.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace vanedem {

class H5Writer {
 public:
  explicit H5Writer(const std::string& path);  // creates (truncates) the file; throws InputError
  ~H5Writer();
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;

  void group(const std::string& name);
  void dataset(const std::string& name, const std::vector<double>& data, const std::vector<std::size_t>& dims);
  void dataset(const std::string& name, const std::vector<std::int64_t>& data, const std::vector<std::size_t>& dims);
  void dataset(const std::string& name, const std::vector<std::int8_t>& data, const std::vector<std::size_t>& dims);
  // Attributes of the root group.
  void attribute(const std::string& name, double value);
  void attribute(const std::string& name, long long value);
  void attribute(const std::string& name, const std::string& value);
  void attribute(const std::string& name, const std::array<double, 3>& value);
  void close();  // flushes and closes; throws on failure

 private:
  void write(const std::string& name, long type, const void* data, const std::vector<std::size_t>& dims);
  long file_ = -1;
  std::string path_;
};

}  // namespace vanedem
