#pragma once
// Writing throw-away study files for the sweep unit tests.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace hca::sweep::test {

inline std::filesystem::path temp_dir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() / ("hca-sweep-unit-" + name + "-" + std::to_string(getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// Writes `body` after a `base = ` line pointing at the tiny test scene; returns the path.
inline std::string write_study(const std::string& name, const std::string& body, bool with_base = true) {
  const auto p = temp_dir(name) / (name + ".toml");
  std::ofstream f(p);
  if (with_base) f << "base = \"" << HCA_SWEEP_TEST_DATA << "/tiny-scene.toml\"\n";
  f << body;
  return p.string();
}

}  // namespace hca::sweep::test
