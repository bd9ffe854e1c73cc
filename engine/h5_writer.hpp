#pragma once
// A thin writer over the HDF5 C library for the layout of docs/output-format.md: groups,
// float64/int64/int8 datasets of any rank, and scalar, string and 3-vector attributes; and for a
// run's output written as it goes (run.cpp): datasets that grow by rows, HDF5's single-writer
// multiple-reader mode (SWMR), and the reopening of an unfinished file to resume or finish it.
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace vanedem {

class H5Writer {
 public:
  // How the file is opened: created (truncated), or created in the format SWMR needs (HDF5's
  // latest), or an existing file of that format reopened for writing, also one whose writer was
  // killed (HDF5's "file is open for writing" flags are then cleared, as h5clear does).
  enum class Mode { create, create_for_swmr, reopen };
  explicit H5Writer(const std::string& path, Mode mode = Mode::create);  // throws InputError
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

  // Datasets that grow along their first dimension: `row` is the shape of one row (empty for a
  // 1-D dataset); created empty, chunked (chunks of at most `expected` rows; of one row when
  // compressed, so that a chunk is written once: docs/robustness.md), and compressed when
  // `compress` (as dataset() compresses large arrays). append writes `rows` rows after the last;
  // set_rows cuts (or extends) to `rows`, past chunks a killed writer left unwritten.
  enum class Type { float64, int64, int8 };
  // Whether dataset() compresses an array of this shape: one of more than 4096 values and of
  // rank 2 or more (smaller ones are not worth the chunk index). growing() callers ask it of the
  // whole dataset, so that a run's file is compressed as the same data written at once would be
  // (run.cpp: if its rows, each a chunk, are of 64 values or more).
  static bool compressed(const std::vector<std::size_t>& dims);
  void growing(const std::string& name, Type type, const std::vector<std::size_t>& row, bool compress,
               std::size_t expected);
  void append(const std::string& name, const void* data, std::size_t rows);
  void set_rows(const std::string& name, std::size_t rows);
  std::size_t rows(const std::string& name);
  void start_swmr();  // from now on readers may open the file (no new objects after this)
  void flush();       // every row so far to the file (readers see them); throws on failure
  void remove(const std::string& name);  // unlinks a dataset or group
  bool has(const std::string& name) const;  // a dataset or group at the root or one level down
  void write_into(const std::string& name, const double* data);  // the whole of an existing dataset

 private:
  void write(const std::string& name, long type, const void* data, const std::vector<std::size_t>& dims);
  long handle(const std::string& name);  // an open dataset, kept open for its appends
  long file_ = -1;
  std::string path_;
  std::map<std::string, long> open_;  // dataset name -> its HDF5 identifier
};

}  // namespace vanedem
