#pragma once
// Element fields of a run at chosen moments, written to one HDF5 file per run with an XDMF sidecar
// (layout in docs/sweep.md). Snapshots are captured in memory during the run (no HDF5 call happens
// on the simulation thread) and written at its end under a temporary name, then renamed.
#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/run.hpp"
#include "engine/snapshot.hpp"

namespace hca::sweep {

// A snapshot of a run's element columns by name (the engine exports it: Simulation::snapshot).
using Snapshot = FieldSnapshot;

// Writes `h5` (and `h5` with extension .xmf) atomically. `attrs`: string/number root attributes.
// `profiles`: the run's probe profiles (engine RunResult::profiles), under /profiles/NNNN.
void write_fields(const std::filesystem::path& h5, const std::vector<Snapshot>& snaps,
                  const nlohmann::json& attrs, const std::vector<ProbeProfile>& profiles = {});

// The XDMF text for snapshots stored in the HDF5 file named `h5_name` (same folder).
std::string xdmf_text(const std::string& h5_name, const std::vector<Snapshot>& snaps);

}  // namespace hca::sweep
