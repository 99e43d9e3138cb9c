// The collapse behind Fig. 1: the same A_fluid = eps_dot eta phi0 W^2/(4k) reached by different
// (eps_dot, k, eta), or by a different W at fixed W/d, gives the same strength within 2%; and a
// low-resolution scan over k and eta ends every run with a finite strength or a classified status.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include <fmt/format.h>

#include <cmath>

#include "engine/run.hpp"
#include "scene_helpers.hpp"

using namespace hca;

namespace {
nlohmann::json outcomes(std::initializer_list<std::string> sets) {
  ParamSet p;
  p.file = "<test>";
  p.mark_table("fluid");
  for (const auto& s : sets) apply_override(p, s, "<test>");
  return run_scene(resolve_scene(p)).outcomes;
}
}  // namespace

TEST(Collapse, SameAFluidSameStrength) {
  // A_fluid = 6.25e6 Pa (mid-transition) four ways; W/d = 20.
  const auto base = outcomes({"sample.width=0.01", "sample.element_size=0.0005",
                              "loading.strain_rate=25", "solid.permeability=1e-14"});
  const auto slow = outcomes({"sample.width=0.01", "sample.element_size=0.0005",
                              "loading.strain_rate=12.5", "solid.permeability=5e-15"});
  const auto viscous = outcomes({"sample.width=0.01", "sample.element_size=0.0005",
                                 "loading.strain_rate=25", "solid.permeability=2e-14",
                                 "fluid.viscosity=2e-3"});
  const auto narrow = outcomes({"sample.width=0.005", "sample.element_size=0.00025",
                                "loading.strain_rate=25", "solid.permeability=2.5e-15"});
  const double a0 = base["a_fluid_Pa"].get<double>();
  for (const auto* o : {&slow, &viscous, &narrow}) {
    EXPECT_NEAR((*o)["a_fluid_Pa"].get<double>() / a0, 1.0, 1e-12);
    for (const char* key : {"strength_Pa", "first_failure_stress_Pa"}) {
      const double r = (*o)[key].get<double>() / base[key].get<double>();
      std::printf("collapse: %s ratio %.5f\n", key, r);
      // measured: peak -0.16% (the slow and the narrow route), first failure -0.004%; the
      // first failure depends on A alone (model.md 11.14), the peak also on the post-failure path
      EXPECT_NEAR(r, 1.0, std::string(key) == "strength_Pa" ? 0.005 : 5e-4) << key;
    }
  }
}

TEST(Collapse, ScanOverPermeabilityAndViscosityStaysFinite) {
  int runs = 0;
  for (const double k : {1e-21, 1e-18, 1e-15, 1e-12, 1e-10}) {
    for (const double eta : {1e-4, 1e-2, 1.0}) {
      const auto o = outcomes({"sample.width=0.004", "sample.element_size=0.0004",
                               "loading.strain_rate=25", fmt::format("solid.permeability={}", k),
                               fmt::format("fluid.viscosity={}", eta)});
      const std::string status = o["status"];
      const bool finite = o["strength_Pa"].is_number() && std::isfinite(o["strength_Pa"].template get<double>());
      EXPECT_TRUE(finite || status != "ok") << "k " << k << " eta " << eta << ": " << o.dump();
      EXPECT_TRUE(status == "ok" || status == "max_strain" || status == "unstable" ||
                  status == "timeout" || status == "max_steps");
      EXPECT_EQ(status, "ok") << "k " << k << " eta " << eta << ": " << o["stop_reason"];
      ++runs;
    }
  }
  EXPECT_EQ(runs, 15);
}
