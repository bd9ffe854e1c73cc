#pragma once
// The bytes of a run's state, for checkpoints (docs/robustness.md, "Checkpoints"): a writer that
// appends plain values and arrays to a byte string, and a reader that takes them back in the same
// order. The layout is this engine's own memory layout (a checkpoint is refused by an engine of
// another version, run.cpp), so that saving 150 000 beads is a few copies of whole arrays. A
// reader that would run past the end throws: a truncated state is never read as a whole one.
// The values are copied byte for byte: plain structs of numbers, Eigen's fixed-size vectors
// (three packed doubles) among them, and no pointers.
//
// Each part of the state lists its fields once, in a template of the form
// `template <class Self, class Io> static void checkpoint_fields(Self& s, Io& io)`, called with
// (const part, StateWriter) to save and (part, StateReader) to restore: the two cannot differ in
// their order.
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace vanedem {

class StateWriter {
 public:
  template <class T>
  void value(const T& v) {
    static_assert(!std::is_pointer_v<T>, "values, not pointers");
    raw(&v, sizeof v);
  }
  template <class T>
  void array(const std::vector<T>& v) {
    static_assert(!std::is_pointer_v<T>, "values, not pointers");
    value(static_cast<std::uint64_t>(v.size()));
    raw(v.data(), v.size() * sizeof(T));
  }
  // The writer's side of StateReader::array_of, so that one list of fields serves both (the
  // length written is the array's own).
  template <class T>
  void array_of(const std::vector<T>& v, std::size_t /*expected*/, const char* /*what*/) {
    array(v);
  }
  void text(const std::string& s) {
    value(static_cast<std::uint64_t>(s.size()));
    raw(s.data(), s.size());
  }
  const std::string& bytes() const { return bytes_; }

 private:
  void raw(const void* p, std::size_t n) { bytes_.append(static_cast<const char*>(p), n); }
  std::string bytes_;
};

class StateReader {
 public:
  StateReader(const char* data, std::size_t size) : data_(data), size_(size) {}
  template <class T>
  void value(T& v) {
    static_assert(!std::is_pointer_v<T>, "values, not pointers");
    raw(&v, sizeof v);
  }
  template <class T>
  T value() {
    T v;
    value(v);
    return v;
  }
  template <class T>
  void array(std::vector<T>& v) {
    static_assert(!std::is_pointer_v<T>, "values, not pointers");
    const auto n = value<std::uint64_t>();
    if (n > (size_ - at_) / sizeof(T)) throw std::runtime_error("the state is truncated");
    v.resize(static_cast<std::size_t>(n));
    raw(v.data(), v.size() * sizeof(T));
  }
  // An array whose length the reader knows already (a bead count): another length is refused.
  template <class T>
  void array_of(std::vector<T>& v, std::size_t expected, const char* what) {
    array(v);
    if (v.size() != expected)
      throw std::runtime_error(std::string("the state's ") + what + " has " + std::to_string(v.size()) +
                               " entries, not " + std::to_string(expected));
  }
  std::string text() {
    const auto n = value<std::uint64_t>();
    if (n > size_ - at_) throw std::runtime_error("the state is truncated");
    std::string s(data_ + at_, static_cast<std::size_t>(n));
    at_ += static_cast<std::size_t>(n);
    return s;
  }
  bool at_end() const { return at_ == size_; }
  std::size_t offset() const { return at_; }  // the bytes read so far

 private:
  void raw(void* p, std::size_t n) {
    if (n > size_ - at_) throw std::runtime_error("the state is truncated");
    if (n > 0) std::memcpy(p, data_ + at_, n);
    at_ += n;
  }
  const char* data_;
  std::size_t size_, at_ = 0;
};

}  // namespace vanedem
