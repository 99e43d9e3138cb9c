// Expanding a study into its points: product of factor levels, derived settings, resolution.
#include "sweep/design.hpp"

#include <fmt/format.h>

#include <cmath>
#include <set>
#include <unordered_map>

namespace hca::sweep {

nlohmann::json to_json(const ParamValue& v) {
  return std::visit([](const auto& x) { return nlohmann::json(x); }, v);
}

namespace {

std::string describe(const nlohmann::json& values) {
  std::string s;
  for (const auto& [k, v] : values.items()) s += (s.empty() ? "" : ", ") + k + " = " + v.dump();
  return s;
}

double numeric(const ParamValue& v) {
  if (std::holds_alternative<double>(v)) return std::get<double>(v);
  if (std::holds_alternative<std::int64_t>(v)) return double(std::get<std::int64_t>(v));
  return NAN;
}

}  // namespace

Design expand(const Study& st) {
  Design d;
  d.columns = st.columns();
  std::size_t total = 1;
  for (const auto& f : st.factors) {
    total *= f.levels.size();
    if (total > kMaxPoints)
      throw InputError(f.where, "factor", "", fmt::format("the design has more than {} points", kMaxPoints),
                       "fewer levels, or split the study");
  }
  std::vector<std::size_t> idx(st.factors.size(), 0);
  std::unordered_map<std::string, std::size_t> seen;
  std::set<std::string> dry_warned;
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t p = 0; p < total; ++p) {
    // Mixed-radix digits, the last factor varying fastest.
    std::size_t rest = p;
    for (std::size_t f = st.factors.size(); f-- > 0;) {
      idx[f] = rest % st.factors[f].levels.size();
      rest /= st.factors[f].levels.size();
    }
    ParamSet params = st.base;
    std::map<std::string, double> vars;
    Point pt;
    pt.index = p;
    pt.values = nlohmann::json::object();
    for (std::size_t f = 0; f < st.factors.size(); ++f) {
      for (const auto& a : st.factors[f].levels[idx[f]]) {
        pt.values[a.key] = to_json(a.value);
        if (st.is_variable(a.key)) vars[a.key] = numeric(a.value);
        else params.set(a.key, a.value, a.where);
      }
    }
    if (!st.derived.empty()) {
      // Defaults for keys nobody set: the scene as resolved before derivation (if it resolves).
      nlohmann::json defaults;
      std::string why;
      try {
        defaults = resolve_scene(params).resolved;
      } catch (const InputError& e) {
        why = e.what();
      }
      for (const auto& dv : st.derived) {
        auto lookup = [&](const std::string& name) -> double {
          if (auto it = vars.find(name); it != vars.end()) return it->second;
          if (const Param* q = params.find(name)) {
            const double x = numeric(q->value);
            if (std::isnan(x))
              throw InputError(dv.where, dv.key, "\"" + dv.expr.text() + "\"",
                               "uses '" + name + "', which is not a number", "numeric keys only");
            return x;
          }
          if (defaults.is_object() && defaults.contains(name) && defaults[name].is_number())
            return defaults[name].get<double>();
          throw InputError(dv.where, dv.key, "\"" + dv.expr.text() + "\"",
                           "uses '" + name + "', which is not set and has no default here" +
                               (why.empty() ? "" : " (" + why + ")"),
                           "set " + name + " in the base scene or sweep it");
        };
        const double x = dv.expr.eval(lookup);
        const ParamSpec* spec = find_param_spec(dv.key);
        ParamValue v = x;
        if (!std::isfinite(x))
          throw InputError(dv.where, dv.key, fmt::format("{}", x),
                           "the derived value is not finite at point " + std::to_string(p) + " (" +
                               describe(pt.values) + ")",
                           spec->allowed_text());
        if (spec->type == ParamType::integer) {
          const double r = std::round(x);
          if (std::abs(r - x) > 1e-9 * std::max(1.0, std::abs(x)))
            throw InputError(dv.where, dv.key, fmt::format("{}", x),
                             "the derived value of an integer key is not an integer at point " +
                                 std::to_string(p) + " (" + describe(pt.values) + ")",
                             spec->allowed_text());
          v = std::int64_t(r);
        }
        try {
          params.set(dv.key, v, dv.where);
        } catch (const InputError& e) {
          throw InputError(dv.where, dv.key, e.value,
                           e.problem + ": the derived setting cannot be met at point " +
                               std::to_string(p) + " (" + describe(pt.values) + ")",
                           e.allowed);
        }
        pt.values[dv.key] = to_json(params.find(dv.key)->value);
      }
    }
    try {
      pt.scene = resolve_scene(params);
    } catch (const InputError& e) {
      throw InputError(e.where, e.key, e.value,
                       e.problem + " at point " + std::to_string(p) + " (" + describe(pt.values) + ")",
                       e.allowed);
    }
    if (!pt.scene.fluid)
      for (const char* key : {"solid.permeability", "solid.porosity", "solid.pore_pressure_factor",
                              "solid.grain_bulk_modulus"})
        if (const Param* given = params.find(key); given && !dry_warned.count(key)) {
          dry_warned.insert(key);
          d.warnings.push_back(fmt::format(
              "{}: {} is set, but the scene is dry (no [fluid] table): it acts only through the "
              "pore fluid and changes nothing; add a [fluid] table to the base to saturate it",
              given->where.str(), key));
        }
    pt.run_id = run_id(pt.scene);
    if (!seen.count(pt.run_id)) {
      seen[pt.run_id] = p;
      d.run_points.push_back(p);
    }
    list.push_back({pt.run_id, pt.values});
    d.points.push_back(std::move(pt));
  }
  nlohmann::json canon = {{"columns", d.columns}, {"points", list}, {"model", kModelVersion}};
  d.hash = sha256_hex(canon.dump());
  return d;
}

}  // namespace hca::sweep
