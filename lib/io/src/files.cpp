#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "spinstrike/io.hpp"

namespace spinstrike {
namespace fs = std::filesystem;

AtomicFile::~AtomicFile() {
  if (file_ != nullptr) {
    std::fclose(file_);
    std::remove(tmp_path_.c_str());
  }
}

AtomicFile::AtomicFile(AtomicFile&& o) noexcept
    : path_(std::move(o.path_)), tmp_path_(std::move(o.tmp_path_)), file_(o.file_) {
  o.file_ = nullptr;
}

AtomicFile& AtomicFile::operator=(AtomicFile&& o) noexcept {
  if (this != &o) {
    if (file_ != nullptr) {
      std::fclose(file_);
      std::remove(tmp_path_.c_str());
    }
    path_ = std::move(o.path_);
    tmp_path_ = std::move(o.tmp_path_);
    file_ = o.file_;
    o.file_ = nullptr;
  }
  return *this;
}

Result<AtomicFile> AtomicFile::Open(const std::string& path) {
  if (path.empty()) return Error{"output path is empty"};
  std::error_code ec;
  if (fs::is_directory(path, ec)) return Error{path + ": is a folder, expected a file path"};
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec))
    return Error{path + ": cannot write: folder " + parent.string() + " does not exist"};
  AtomicFile f;
  f.path_ = path;
  std::random_device rd;
  char suffix[32];
  std::snprintf(suffix, sizeof suffix, ".tmp-%08x", static_cast<unsigned>(rd()));
  f.tmp_path_ = path + suffix;
  f.file_ = std::fopen(f.tmp_path_.c_str(), "wb");
  if (f.file_ == nullptr) return Error{path + ": cannot write: " + std::strerror(errno)};
  return f;
}

Status AtomicFile::Commit() {
  if (file_ == nullptr) return Error{path_ + ": already committed or never opened"};
  bool ok = std::fflush(file_) == 0 && !std::ferror(file_);
  if (ok) ok = ::fsync(fileno(file_)) == 0;
  const int err = errno;
  ok = (std::fclose(file_) == 0) && ok;
  file_ = nullptr;
  if (!ok) {
    std::remove(tmp_path_.c_str());
    return Error{path_ + ": write failed: " + std::strerror(err)};
  }
  if (std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    const int rerr = errno;
    std::remove(tmp_path_.c_str());
    return Error{path_ + ": cannot replace: " + std::strerror(rerr)};
  }
  return Status::Ok();
}

Status WriteFileAtomically(const std::string& path, const std::string& text) {
  auto file = AtomicFile::Open(path);
  if (!file) return file.error();
  if (std::fwrite(text.data(), 1, text.size(), file->stream()) != text.size())
    return Error{path + ": write failed"};
  return file->Commit();
}

Status EnsureDirectory(const std::string& dir) {
  std::error_code ec;
  if (fs::is_directory(dir, ec)) return Status::Ok();
  if (fs::exists(dir, ec)) return Error{dir + ": exists and is not a folder"};
  fs::create_directories(dir, ec);
  if (ec) return Error{dir + ": cannot create folder: " + ec.message()};
  return Status::Ok();
}

Result<std::string> ReadFile(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return Error{path + ": file not found"};
  if (fs::is_directory(path, ec)) return Error{path + ": is a folder, expected a file"};
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot read: " + std::strerror(errno)};
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return Error{path + ": read failed"};
  return ss.str();
}

std::string JoinPath(const std::string& dir, const std::string& name) {
  return (fs::path(dir) / name).string();
}

}  // namespace spinstrike
