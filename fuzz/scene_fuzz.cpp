// libFuzzer harness: a scene file (TOML) read up to the resolved scene, as `hca run` does before
// it builds the lattice: read_scene_file -> refuse_fluid_keys_on_dry_scene -> resolve_scene ->
// run_id. Bad input must end in hca::InputError; any other exception, a crash, a hang or a
// sanitizer report is a finding (an escaping exception aborts, which libFuzzer reports).
#include <cstddef>
#include <cstdint>

#include "engine/params.hpp"
#include "engine/scene.hpp"
#include "fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = hca::fuzz::write_input("scene.toml", data, size);
  try {
    const hca::ParamSet given = hca::read_scene_file(path);
    hca::refuse_fluid_keys_on_dry_scene(given);
    const hca::Scene scene = hca::resolve_scene(given);
    const std::string id = hca::run_id(scene);
    if (id.empty()) __builtin_trap();
  } catch (const hca::InputError&) {
  }
  return 0;
}
