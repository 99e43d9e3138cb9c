#pragma once
// Shared by the libFuzzer harnesses (fuzz/*_fuzz.cpp): the readers under test take file paths, so
// each input is written to a file in a private temporary folder (made once per process, under
// /dev/shm when it exists, removed at exit). Files a harness needs beside its input (a study's base
// scenes, a points CSV) are copied into the same folder at start-up.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <unistd.h>

namespace hca::fuzz {

inline const std::filesystem::path& work_dir() {
  static const std::filesystem::path dir = [] {
    std::string base = std::filesystem::exists("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path().string();
    std::string templ = base + "/hca-fuzz-XXXXXX";
    if (!mkdtemp(templ.data())) std::abort();
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(work_dir(), ec);
    });
    return std::filesystem::path(templ);
  }();
  return dir;
}

// Writes the fuzz input to `name` in work_dir() and returns its path.
inline std::string write_input(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path p = work_dir() / name;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) std::abort();
  return p.string();
}

// Copies a file of the source tree (HCA_SOURCE_DIR) into work_dir() under `name`.
inline void copy_from_source(const std::string& rel, const std::string& name) {
  std::filesystem::copy_file(std::filesystem::path(HCA_SOURCE_DIR) / rel, work_dir() / name,
                             std::filesystem::copy_options::overwrite_existing);
}

}  // namespace hca::fuzz
