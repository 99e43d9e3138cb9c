// Documented range = enforced range: for every numeric key, the range `hca params` shows
// (ParamSpec's [lo, hi] and its dependent RangeCases, engine/param_registry.cpp) is checked
// against resolve_scene, without running: a value just inside and just outside each end, in a
// scene of the key's kind with a [fluid] table (the setting of the default column), and in each
// named setting of a dependent range (e.g. numerics.dt_safety at numerics.damping = "none").
#include <gtest/gtest.h>

#include <cmath>
#include <fmt/format.h>

#include <limits>

#include "engine/params.hpp"
#include "engine/scene.hpp"

using namespace hca;

namespace {

struct Setting {
  std::vector<std::string> sets;
  bool dry = false;
};

ParamSet base(const ParamSpec& s, const Setting& at) {
  ParamSet p;
  if (!at.dry) p.mark_table("fluid");
  if (!s.kind.empty()) p.set("scene.kind", s.kind, SourceLoc{});
  for (const auto& a : at.sets) apply_override(p, a, "test");
  return p;
}

// "" when a scene with `key = x` in the setting resolves, else the refusal.
std::string refusal(const ParamSpec& s, const Setting& at, double x) {
  try {
    ParamSet p = base(s, at);
    if (s.type == ParamType::integer) p.set(s.key, std::int64_t(x), SourceLoc{});
    else p.set(s.key, x, SourceLoc{});
    resolve_scene(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

double resolved_default(const ParamSpec& s, const Setting& at) {
  nlohmann::json r;
  try {
    r = resolve_scene(base(s, at)).resolved;
  } catch (const InputError&) {
    return 0.0;  // a setting that needs the key itself (run.max_time in stress mode)
  }
  return r.contains(s.key) && r[s.key].is_number() ? r[s.key].get<double>() : 0.0;
}

bool numeric(const ParamSpec& s) { return s.type == ParamType::real || s.type == ParamType::integer; }

}  // namespace

namespace {

// The settings a key's range is checked in: its kind's defaults with a [fluid] table, with the
// registry's [lo, hi] unless a RangeCase names that setting, and each RangeCase.
struct Checked {
  std::string when;
  Setting at;
  double lo, hi;
  bool lo_open, hi_open;
};
std::vector<Checked> settings_of(const ParamSpec& s) {
  std::vector<Checked> out;
  bool defaults_named = false;
  for (const RangeCase& c : s.range_cases) {
    out.push_back({c.when.empty() ? "the defaults" : c.when, {c.sets, c.dry}, c.lo, c.hi, c.lo_open, c.hi_open});
    defaults_named |= c.sets.empty() && !c.dry;
  }
  if (!defaults_named)
    out.insert(out.begin(), {"the defaults", {}, s.lo, s.hi, s.lo_open, false});
  return out;
}

// A value just past `end` towards `sign` (+1 up, -1 down): the registry's own ends are exact,
// a dependent range's ends are rounded to 4 digits (RangeCase); `scale` for an end at 0.
double beside(const ParamSpec& s, double end, bool exact, int sign, double scale) {
  if (s.type == ParamType::integer) return end + sign;
  if (end == 0) return sign * 1e-6 * scale;
  return end * (1 + sign * (exact ? 1e-9 : 1e-3) * (end > 0 ? 1 : -1));
}

}  // namespace

TEST(DocumentedRange, EveryNumericKeyAtBothEnds) {
  int checks = 0;
  for (const auto& s : param_specs()) {
    if (!numeric(s)) continue;
    for (const Checked& c : settings_of(s)) {
      SCOPED_TRACE(s.key + " at " + c.when + ", documented: " + s.allowed_text());
      const double def = resolved_default(s, c.at);
      const double scale = def != 0 ? std::abs(def) : 1.0;
      auto expect = [&](double x, bool accepted, const char* what) {
        const std::string why = refusal(s, c.at, x);
        EXPECT_EQ(why.empty(), accepted) << what << " " << x << ": " << (why.empty() ? "accepted" : why);
        ++checks;
      };
      // an end the registry checks itself (or 0) is exact: the end itself is in or out; a rounded
      // dependent end: 1e-3 either side
      const bool lo_exact = c.lo == s.lo || c.lo == 0, hi_exact = c.hi == s.hi || c.hi == 0;
      if (std::isfinite(c.lo)) {
        expect(lo_exact && !c.lo_open ? c.lo : beside(s, c.lo, lo_exact, +1, scale), true, "just inside the low end");
        expect(lo_exact && c.lo_open ? c.lo : beside(s, c.lo, lo_exact, -1, scale), false, "just outside the low end");
      }
      if (std::isfinite(c.hi)) {
        expect(hi_exact && !c.hi_open ? c.hi : beside(s, c.hi, hi_exact, -1, scale), true, "just inside the high end");
        expect(hi_exact && c.hi_open ? c.hi : beside(s, c.hi, hi_exact, +1, scale), false, "just outside the high end");
      } else {
        expect(def != 0 ? def * 1e3 : 1e3, true, "far inside (no high end)");
      }
    }
  }
  EXPECT_GT(checks, 100);
}

// A dry scene never checks a fluid-only quantity: K above the default Ks (a = 1 - K/Ks < 0) is
// refused only when the scene has a fluid.
TEST(BadInput, BiotCheckOnlyWithAFluid) {
  for (const char* kind : {"uniaxial", "shear"}) {
    SCOPED_TRACE(kind);
    ParamSet dry;
    dry.set("scene.kind", std::string(kind), SourceLoc{});
    dry.set("solid.bulk_modulus", 50e9, SourceLoc{});
    EXPECT_NO_THROW(resolve_scene(dry));
    ParamSet wet = dry;
    wet.mark_table("fluid");
    try {
      resolve_scene(wet);
      ADD_FAILURE() << "a wet scene with K > Ks resolved";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("gives a Biot coefficient a = 1 - K/Ks below 0"), std::string::npos)
          << e.what();
    }
  }
}
