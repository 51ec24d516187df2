// Files written whole or not at all: output goes to a temporary file beside the target and is
// renamed over it on commit, so an interrupted or failed run never leaves half a file.
#pragma once

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "../error.hpp"

namespace interphase::io {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target)
      : target_(std::move(target)), temporary_(target_.string() + ".tmp-" + std::to_string(::getpid())) {
    out_.open(temporary_, std::ios::binary | std::ios::trunc);
    if (!out_) throw std::runtime_error("cannot write " + temporary_.string());
  }
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile() {
    if (!committed_) {
      out_.close();
      std::error_code ignored;
      std::filesystem::remove(temporary_, ignored);
    }
  }

  std::ofstream& stream() noexcept { return out_; }

  /// Flushes, closes and renames the temporary file over the target.
  void commit() {
    out_.flush();
    const bool ok = static_cast<bool>(out_);
    out_.close();
    if (!ok) throw std::runtime_error("writing " + temporary_.string() + " failed");
    std::filesystem::rename(temporary_, target_);
    committed_ = true;
  }

  [[nodiscard]] const std::filesystem::path& target() const noexcept { return target_; }

 private:
  std::filesystem::path target_, temporary_;
  std::ofstream out_;
  bool committed_ = false;
};

/// Writes `text` to `path` atomically.
inline void write_file_atomically(const std::filesystem::path& path, const std::string& text) {
  AtomicFile f(path);
  f.stream() << text;
  f.commit();
}

}  // namespace interphase::io
