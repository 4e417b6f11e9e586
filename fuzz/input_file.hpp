#pragma once
// For the fuzz targets whose loaders take paths: each input is written to a per-process
// temporary file first.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace setik::fuzz {

// /tmp/setik_fuzz_<name>_<pid><ext>: one file per fuzzing process, rewritten for every input.
inline std::string tempPath(const std::string& name, const std::string& ext) {
  return "/tmp/setik_fuzz_" + name + "_" + std::to_string(::getpid()) + ext;
}

// Writes the input to `path`; false when it cannot (the input is then skipped).
inline bool writeFile(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  const bool ok = std::fwrite(data, 1, size, f) == size;
  return std::fclose(f) == 0 && ok;
}

}  // namespace setik::fuzz
