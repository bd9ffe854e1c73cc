#include "checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "errors.hpp"
#include "state_io.hpp"

namespace vanedem {
namespace fs = std::filesystem;
namespace {

constexpr char kMagic[8] = {'V', 'D', 'E', 'M', 'C', 'K', 'P', '1'};

std::string why(int err) { return err == ENOSPC || err == EDQUOT ? "disk full: " + std::string(std::strerror(err)) : std::strerror(err); }

void write_all(int fd, const char* data, std::size_t n, const std::string& path) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("cannot write the checkpoint " + path + " (" + why(errno) + ")");
    }
    data += w;
    n -= static_cast<std::size_t>(w);
  }
}

}  // namespace

std::uint64_t fnv1a64(const std::string& bytes, std::uint64_t hash) {
  std::uint64_t h = hash;
  for (const unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

void sync_path(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error("cannot open " + path + " to sync it (" + why(errno) + ")");
  const int st = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  // (some file systems cannot sync a directory: EINVAL; the rename is still atomic there)
  if (st != 0 && !(err == EINVAL && fs::is_directory(path)))
    throw std::runtime_error("cannot sync " + path + " to the disk (" + why(err) + ")");
}

void write_checkpoint(const std::string& path, const CheckpointHeader& header, const std::string& state) {
  StateWriter body;
  body.text(header.engine_version);
  body.text(header.source_revision);
  body.text(header.experiment_file);
  body.text(header.experiment_toml);
  body.text(header.overrides);
  body.value(header.threads);
  body.value(header.steps);
  body.value(header.time);
  const std::string& b = body.bytes();
  const std::uint64_t length = b.size() + state.size();
  // The hash of header and state together, without joining them (the state may be large).
  const std::uint64_t h = fnv1a64(state, fnv1a64(b));
  const std::string temp = path + ".tmp";
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot create the checkpoint " + temp + " (" + why(errno) + ")");
  try {
    write_all(fd, kMagic, sizeof kMagic, temp);
    write_all(fd, reinterpret_cast<const char*>(&length), sizeof length, temp);
    write_all(fd, b.data(), b.size(), temp);
    write_all(fd, state.data(), state.size(), temp);
    write_all(fd, reinterpret_cast<const char*>(&h), sizeof h, temp);
    if (::fsync(fd) != 0) throw std::runtime_error("cannot sync the checkpoint " + temp + " (" + why(errno) + ")");
  } catch (...) {
    ::close(fd);
    ::unlink(temp.c_str());
    throw;
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(temp.c_str());
    throw std::runtime_error("cannot write the checkpoint " + temp + " (" + why(err) + ")");
  }
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(temp.c_str());
    throw std::runtime_error("cannot rename " + temp + " to " + path + " (" + why(err) + ")");
  }
  const fs::path dir = fs::path(path).parent_path();
  sync_path(dir.empty() ? "." : dir.string());
}

Checkpoint read_checkpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": no checkpoint (cannot read it)");
  std::ostringstream all;
  all << in.rdbuf();
  const std::string bytes = all.str();
  const std::size_t fixed = sizeof kMagic + 2 * sizeof(std::uint64_t);
  if (bytes.size() < fixed || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw InputError(path + ": not a vanedem checkpoint" + (bytes.size() < fixed ? " (truncated)" : ""));
  std::uint64_t length = 0, stored = 0;
  std::memcpy(&length, bytes.data() + sizeof kMagic, sizeof length);
  if (length != bytes.size() - fixed)
    throw InputError(path + ": the checkpoint is truncated or damaged (" + std::to_string(bytes.size()) +
                     " bytes, its header says " + std::to_string(length + fixed) + ")");
  std::memcpy(&stored, bytes.data() + bytes.size() - sizeof stored, sizeof stored);
  Checkpoint ck;
  const std::string body = bytes.substr(sizeof kMagic + sizeof length, static_cast<std::size_t>(length));
  if (fnv1a64(body) != stored) throw InputError(path + ": the checkpoint is damaged (its checksum does not match)");
  try {
    StateReader r(body.data(), body.size());
    CheckpointHeader& h = ck.header;
    h.engine_version = r.text();
    h.source_revision = r.text();
    h.experiment_file = r.text();
    h.experiment_toml = r.text();
    h.overrides = r.text();
    r.value(h.threads);
    r.value(h.steps);
    r.value(h.time);
    ck.state = body.substr(r.offset());
  } catch (const std::runtime_error& e) {
    throw InputError(path + ": the checkpoint is damaged (" + e.what() + ")");
  }
  return ck;
}

}  // namespace vanedem
