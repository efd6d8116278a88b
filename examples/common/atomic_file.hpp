/// @file
/// An output file that appears under its name only when complete: written to a temporary
/// sibling, renamed on commit(), removed otherwise (no half-written file is ever presented).
#pragma once

#include <cstdio>
#include <string>

#include <unistd.h>

namespace quadctl_examples {

class AtomicFile {
 public:
  AtomicFile() = default;
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile() { discard(); }

  /// Opens the temporary file next to `path`; false when it cannot be written.
  bool open(const std::string& path) {
    path_ = path;
    temp_ = path + ".partial." + std::to_string(static_cast<long long>(::getpid()));
    file_ = std::fopen(temp_.c_str(), "w");
    return file_ != nullptr;
  }
  std::FILE* get() const { return file_; }
  bool is_open() const { return file_ != nullptr; }

  /// Flushes, closes and renames onto the final path; false on any I/O error.
  bool commit() {
    if (file_ == nullptr) return false;
    const bool write_ok = std::ferror(file_) == 0;
    const bool close_ok = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!write_ok || !close_ok || std::rename(temp_.c_str(), path_.c_str()) != 0) {
      std::remove(temp_.c_str());
      return false;
    }
    return true;
  }
  /// Closes and deletes the temporary file.
  void discard() {
    if (file_ != nullptr) {
      std::fclose(file_);
      file_ = nullptr;
      std::remove(temp_.c_str());
    }
  }

 private:
  std::string path_;
  std::string temp_;
  std::FILE* file_ = nullptr;
};

}  // namespace quadctl_examples
