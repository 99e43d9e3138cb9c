// libFuzzer harness: a study file (TOML) read and expanded into its design, as `hca sweep
// --dry-run` does, without running anything: read_study -> expand. The study's folder holds
// copies of the project's scenes (uniaxial-dry.toml, uniaxial-wet.toml, shear-undrained.toml,
// tiny-scene.toml) and a points file (points.csv) for `base = "..."` and `csv = "..."`.
// Bad input must end in hca::InputError; anything else is a finding. Designs of more than
// kMaxExpand points are read (the size refusal runs in read_study) but not expanded, so that one
// input stays well under a second; tests/sweep/test_design_limits.py covers the large ones.
#include <cstddef>
#include <cstdint>

#include "engine/params.hpp"
#include "fuzz/fuzz_input.hpp"
#include "sweep/design.hpp"
#include "sweep/study.hpp"

namespace {
constexpr std::size_t kMaxExpand = 32;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  hca::fuzz::copy_from_source("scenes/uniaxial-dry.toml", "uniaxial-dry.toml");
  hca::fuzz::copy_from_source("scenes/uniaxial-wet.toml", "uniaxial-wet.toml");
  hca::fuzz::copy_from_source("scenes/shear-undrained.toml", "shear-undrained.toml");
  hca::fuzz::copy_from_source("tests/sweep/data/tiny-scene.toml", "tiny-scene.toml");
  hca::fuzz::copy_from_source("fuzz/data/points.csv", "points.csv");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = hca::fuzz::write_input("study.toml", data, size);
  try {
    const hca::sweep::Study st = hca::sweep::read_study(path);
    std::size_t points = 1;
    for (const auto& f : st.factors) points *= f.levels.size();  // read_study bounds the product
    if (points > kMaxExpand) return 0;
    const hca::sweep::Design d = hca::sweep::expand(st);
    if (d.points.size() != points || d.hash.empty()) __builtin_trap();
  } catch (const hca::InputError&) {
  }
  return 0;
}
