#pragma once
// Building scenes in tests from key=value pairs, exactly as `--set` does.
#include <algorithm>
#include <initializer_list>
#include <string>
#include <vector>

#include "engine/params.hpp"
#include "engine/scene.hpp"
#include "engine/protocols/uniaxial.hpp"
#include "engine/simulation.hpp"

namespace hca {
// The uniaxial protocol's tension-positive readings (the engine tests' view of a sample).
inline const UniaxialProtocol& uniaxial(const Simulation& sim) {
  return dynamic_cast<const UniaxialProtocol&>(sim.protocol());
}
inline double strain_yy(const Simulation& sim) { return uniaxial(sim).strain_yy(sim); }
inline double sigma_yy_platens(const Simulation& sim) { return uniaxial(sim).sigma_yy(sim); }
inline double strain_xx_mid(const Simulation& sim) { return uniaxial(sim).strain_xx_mid(sim); }
}  // namespace hca

namespace hca::test {

inline Scene scene_of(std::initializer_list<std::string> sets) {
  ParamSet p;
  p.file = "<test>";
  for (const auto& s : sets) apply_override(p, s, "<test>");
  return resolve_scene(p);
}

// The wet base scene of the paper (parameters.md), W = 10 mm at W/d = 20, 25 1/s, with extra settings.
inline Scene wet_scene(std::initializer_list<std::string> extra) {
  ParamSet p;
  p.file = "<test>";
  p.mark_table("fluid");
  for (const char* s : {"sample.width=0.01", "sample.element_size=0.0005", "loading.strain_rate=25"})
    apply_override(p, s, "<test>");
  for (const auto& s : extra) apply_override(p, s, "<test>");
  return resolve_scene(p);
}

// Runs until the axial strain (loading sense) reaches `strain`; returns (strain, stress) samples.
struct Curve {
  std::vector<double> strain, stress, lateral;
};
inline Curve load_to(Simulation& sim, double strain, int every = 10) {
  Curve c;
  const double s = UniaxialParams::of(sim.scene()).sign;
  while (s * strain_yy(sim) < strain) {
    sim.step();
    if (sim.steps() % every == 0) {
      c.strain.push_back(s * strain_yy(sim));
      c.stress.push_back(s * sigma_yy_platens(sim));
      c.lateral.push_back(strain_xx_mid(sim));
    }
  }
  return c;
}

// Least-squares slope of y(x) over x in [lo, hi].
inline double slope(const std::vector<double>& x, const std::vector<double>& y, double lo, double hi) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (x[k] < lo || x[k] > hi) continue;
    n += 1;
    sx += x[k];
    sy += y[k];
    sxx += x[k] * x[k];
    sxy += x[k] * y[k];
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace hca::test
