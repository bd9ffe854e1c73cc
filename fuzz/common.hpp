#pragma once
// Shared by the fuzz targets: a scratch directory into which each input is written before the
// engine's own file readers read it ($VANEDEM_FUZZ_DIR, else a new directory on /dev/shm when it is
// writable, so that writing costs no disk I/O). The readers take paths: no engine change needed.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

namespace fuzz {

// $VANEDEM_FUZZ_DIR if set (mk/fuzz.mk makes one and removes it afterwards: a crash skips the
// clean-up at exit), else a new directory, removed at exit. A plain char array, not a static
// std::string: it must outlive the atexit handler below.
inline const char* scratch_dir() {
  static char dir[4096] = {0};
  if (dir[0] == 0 && std::getenv("VANEDEM_FUZZ_DIR")) {
    std::snprintf(dir, sizeof dir, "%s", std::getenv("VANEDEM_FUZZ_DIR"));
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) {
      std::fprintf(stderr, "%s: %s\n", dir, ec.message().c_str());
      std::abort();
    }
  }
  if (dir[0] == 0) {
    const char* tmp = std::getenv("TMPDIR");
    const char* base = ::access("/dev/shm", W_OK) == 0 ? "/dev/shm" : (tmp ? tmp : "/tmp");
    std::snprintf(dir, sizeof dir, "%s/vanedem-fuzz-XXXXXX", base);
    if (!::mkdtemp(dir)) {
      std::perror("mkdtemp");
      std::abort();
    }
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    });
  }
  return dir;
}

inline std::string scratch_path(const char* name) { return std::string(scratch_dir()) + "/" + name; }

inline void write_file(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) {
    std::perror(path.c_str());
    std::abort();
  }
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
}

}  // namespace fuzz
