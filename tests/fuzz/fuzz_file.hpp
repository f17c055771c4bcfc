// Writes fuzz input to a scratch file for loaders that take a path.
#pragma once
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

inline std::string FuzzFile(const std::uint8_t* data, std::size_t size, const char* ext) {
  static const std::string path = "/tmp/spinstrike-fuzz-" + std::to_string(::getpid()) + ext;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f != nullptr) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  return path;
}
