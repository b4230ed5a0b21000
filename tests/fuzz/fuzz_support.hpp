// Shared by the libFuzzer targets that read files: one scratch folder per fuzzing process
// (under $TMPDIR, removed at exit), and writing an input there under a given name.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace irpos::fuzz {

// The scratch folder of this process, created on first use.
inline const std::filesystem::path& scratchDir() {
  static const std::filesystem::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/irpos-fuzz-XXXXXX";
    if (!mkdtemp(pattern.data())) std::abort();
    std::atexit([] { std::filesystem::remove_all(scratchDir()); });
    return std::filesystem::path(pattern);
  }();
  return dir;
}

// Writes `size` bytes as scratchDir()/name and returns its path.
inline std::string writeScratch(const std::string& name, const std::uint8_t* data,
                                std::size_t size) {
  const std::filesystem::path path = scratchDir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out.flush()) std::abort();
  return path.string();
}

}  // namespace irpos::fuzz
