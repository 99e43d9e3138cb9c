// Reading and validating a calibration file and its data table (docs/calibrate.md).
#include "calib/calibration.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "fit/error.hpp"
#include "fit/table.hpp"

namespace hca::calib {

namespace fs = std::filesystem;

double CalibParam::to_unit(double theta) const {
  return log ? (std::log10(theta) - std::log10(lo)) / (std::log10(hi) - std::log10(lo)) : (theta - lo) / (hi - lo);
}

double CalibParam::from_unit(double u) const {
  return log ? std::pow(10.0, std::log10(lo) + u * (std::log10(hi) - std::log10(lo))) : lo + u * (hi - lo);
}

bool needs_ok_status(const std::string& outcome) {
  return outcome == "strength_Pa" || outcome == "strain_at_peak";
}

namespace {

[[noreturn]] void fail(const SourceLoc& w, const std::string& key, const std::string& value,
                       const std::string& problem, const std::string& allowed) {
  throw InputError(w, key, value, problem, allowed);
}

std::string num(double x) { return fmt::format("{:g}", x); }

double number(const toml::node& n, const std::string& file, const std::string& key) {
  if (auto d = n.value<double>(); d && (n.is_floating_point() || n.is_integer())) return *d;
  fail(sweep::loc_of(n, file), key, "", "expected a number", "a number, e.g. 1e-3");
}

std::string resolve_path(const std::string& dir, const std::string& p) {
  fs::path q(p);
  if (q.is_relative()) q = fs::path(dir) / q;
  return q.lexically_normal().string();
}

void read_settings(Calibration& c, const toml::table& t) {
  static const std::set<std::string> known{"name",   "data",     "outcome", "sigma",         "method",
                                           "budget", "multistart", "seed",  "jacobian_step", "tolerance",
                                           "initial_step", "series"};
  const std::string& f = c.file;
  for (const auto& [k, v] : t)
    if (!known.count(std::string(k.str())))
      fail(sweep::loc_of(v, f), "calibrate." + std::string(k.str()), "", "unknown calibration setting",
           "name, data, outcome, sigma, method, budget, multistart, seed, jacobian_step, tolerance, "
           "initial_step, series");
  auto text = [&](const char* key, std::string& into) {
    if (const auto* n = t.get(key)) {
      auto s = n->value_exact<std::string>();
      if (!s) fail(sweep::loc_of(*n, f), std::string("calibrate.") + key, "", "expected a string", "a string");
      into = *s;
    }
  };
  text("name", c.name);
  static const std::regex ok("[A-Za-z0-9][A-Za-z0-9._-]*");
  if (!std::regex_match(c.name, ok))
    fail(sweep::loc_of(t.get("name") ? *t.get("name") : static_cast<const toml::node&>(t), f), "calibrate.name",
         "\"" + c.name + "\"", "not a valid calibration name",
         "letters, digits, '.', '_', '-' (it names the results folder)");
  text("data", c.data_file);
  if (c.data_file.empty())
    fail(sweep::loc_of(t, f), "calibrate.data", "", "a calibration needs its measured table",
         "data = \"measured.csv\" (relative to this file)");
  text("outcome", c.outcome);
  if (c.outcome.empty())
    fail(sweep::loc_of(t, f), "calibrate.outcome", "", "the measured outcome is not named",
         "outcome = \"strength_Pa\" (a column of the data and an outcome of the engine, e.g. "
         "first_failure_stress_Pa)");
  text("sigma", c.sigma_column);
  text("method", c.method);
  if (c.method != "bobyqa" && c.method != "surrogate")
    fail(sweep::loc_of(*t.get("method"), f), "calibrate.method", "\"" + c.method + "\"", "unknown method",
         "\"bobyqa\" (NLopt, bounded, derivative-free) or \"surrogate\" (linear models of the residuals "
         "over the stored runs)");
  auto integer = [&](const char* key, int lo, int hi, int& into) {
    if (const auto* n = t.get(key)) {
      auto i = n->value_exact<std::int64_t>();
      if (!i || *i < lo || *i > hi)
        fail(sweep::loc_of(*n, f), std::string("calibrate.") + key, i ? std::to_string(*i) : "",
             "out of range or not an integer", fmt::format("an integer in [{}, {}]", lo, hi));
      into = int(*i);
    }
  };
  integer("budget", 1, 1000000, c.budget);
  integer("multistart", 0, 100, c.multistart);
  int seed = int(c.seed);
  integer("seed", 0, 2147483647, seed);
  c.seed = std::uint64_t(seed);
  auto real = [&](const char* key, double lo, double hi, double& into) {
    if (const auto* n = t.get(key)) {
      const double x = number(*n, f, std::string("calibrate.") + key);
      if (!(x > lo && x < hi))
        fail(sweep::loc_of(*n, f), std::string("calibrate.") + key, num(x), "out of range",
             fmt::format("a number in ({}, {})", num(lo), num(hi)));
      into = x;
    }
  };
  real("jacobian_step", 0, 0.5, c.jacobian_step);
  real("tolerance", 0, 0.5, c.tolerance);
  real("initial_step", 0, 0.5, c.initial_step);
  if (const auto* n = t.get("series")) {
    auto b = n->value_exact<bool>();
    if (!b) fail(sweep::loc_of(*n, f), "calibrate.series", "", "expected a boolean", "true or false");
    c.series = *b;
  }
}

CalibParam read_param(const Calibration& c, const toml::table& t) {
  const std::string& f = c.file;
  CalibParam p;
  p.where = sweep::loc_of(t, f);
  for (const auto& [k, v] : t) {
    const std::string key(k.str());
    if (key != "key" && key != "start" && key != "bounds" && key != "scale")
      fail(sweep::loc_of(v, f), "parameter." + key, "", "unknown parameter setting", "key, start, bounds, scale");
  }
  const auto* kn = t.get("key");
  auto key = kn ? kn->value_exact<std::string>() : std::nullopt;
  if (!key) fail(p.where, "parameter.key", "", "a parameter names the scene key it calibrates",
                 "key = \"solid.compressive_strength\" (`hca params` lists the keys)");
  p.key = *key;
  const SourceLoc wk = sweep::loc_of(*kn, f);
  const ParamSpec* spec = find_param_spec(p.key);
  if (!spec)
    fail(wk, "parameter.key", "\"" + p.key + "\"", "not a scene key",
         "a real scene key such as solid.compressive_strength or solid.pore_pressure_factor (`hca params` lists "
         "every key)");
  if (spec->type != ParamType::real || !spec->identity)
    fail(wk, "parameter.key", "\"" + p.key + "\"", "a calibrated key must be a real key of the physics",
         "a real scene key that enters the run id (`hca params` lists type and meaning)");
  for (const auto& d : c.study.derived)
    if (d.key == p.key)
      fail(wk, "parameter.key", "\"" + p.key + "\"",
           "is derived by the study base at " + d.where.str() + ", so a calibrated value would be overwritten",
           "calibrate a key the study does not derive");
  p.unit = spec->unit;
  const auto* sn = t.get("start");
  if (!sn) fail(p.where, p.key + ": start", "", "a parameter needs a start value", "start = 60e6");
  p.start = number(*sn, f, p.key + ": start");
  const auto* bn = t.get("bounds");
  const auto* ba = bn ? bn->as_array() : nullptr;
  if (!ba || ba->size() != 2)
    fail(bn ? sweep::loc_of(*bn, f) : p.where, p.key + ": bounds", "", "a parameter needs its bounds",
         "bounds = [lo, hi] with lo < hi");
  p.lo = number(*ba->get(0), f, p.key + ": bounds");
  p.hi = number(*ba->get(1), f, p.key + ": bounds");
  const SourceLoc wb = sweep::loc_of(*bn, f);
  const std::string btext = fmt::format("[{}, {}]", num(p.lo), num(p.hi));
  if (!(p.lo < p.hi)) fail(wb, p.key + ": bounds", btext, "the lower bound is not below the upper", "lo < hi");
  if (spec->has_range) {
    const bool lo_bad = spec->lo_open ? !(p.lo > spec->lo) : !(p.lo >= spec->lo);
    if (lo_bad || p.hi > spec->hi)
      fail(wb, p.key + ": bounds", btext, "the bounds leave the key's allowed range", spec->allowed_text());
  }
  if (const auto* sc = t.get("scale")) {
    auto s = sc->value_exact<std::string>();
    if (!s || (*s != "linear" && *s != "log"))
      fail(sweep::loc_of(*sc, f), p.key + ": scale", s ? "\"" + *s + "\"" : "", "unknown scale",
           "\"linear\" (default) or \"log\" (for a key spanning decades; needs lo > 0)");
    p.log = *s == "log";
    if (p.log && !(p.lo > 0))
      fail(wb, p.key + ": bounds", btext, "a log scale needs a positive lower bound", "0 < lo < hi");
  }
  if (!(p.start >= p.lo && p.start <= p.hi))
    fail(sweep::loc_of(*sn, f), p.key + ": start", num(p.start),
         fmt::format("the start lies outside the bounds {}", btext), "a start in [lo, hi]");
  return p;
}

void read_data(Calibration& c) {
  fit::Table tab;
  try {
    tab = fit::read_csv(c.data_file);
  } catch (const fit::FitError& e) {
    fail(SourceLoc{c.data_file, 0, 0}, "calibrate.data", "", e.what(),
         "a CSV file with a header line: condition columns (scene keys or study variables), the outcome and "
         "optionally its sigma");
  }
  const SourceLoc header{c.data_file, 1, 1};
  std::set<std::string> cal;
  for (const auto& p : c.params) cal.insert(p.key);
  std::set<std::string> derived;
  for (const auto& d : c.study.derived) derived.insert(d.key);
  long iy = -1, is = -1;
  std::vector<long> ic;
  for (std::size_t j = 0; j < tab.columns.size(); ++j) {
    const std::string& col = tab.columns[j];
    const SourceLoc w{c.data_file, 1, int(j + 1)};
    if (col == c.outcome) {
      iy = long(j);
      continue;
    }
    if (!c.sigma_column.empty() && col == c.sigma_column) {
      is = long(j);
      continue;
    }
    if (cal.count(col))
      fail(w, col, "", "a calibrated key cannot also be a condition of the data",
           "condition columns are other scene keys or study variables");
    if (derived.count(col))
      fail(w, col, "", "is derived by the study base, so a condition value would be overwritten",
           "give the variable it is derived from");
    const ParamSpec* spec = find_param_spec(col);
    if (!c.study.is_variable(col)) {
      if (!spec) {
        std::string vars;
        for (const auto& [v, doc] : c.study.variables) vars += (vars.empty() ? "" : ", ") + v;
        fail(w, col, "", "a data column that names nothing: not a scene key, a study variable, the outcome (" +
                             c.outcome + ")" + (c.sigma_column.empty() ? "" : " or the sigma (" + c.sigma_column + ")"),
             "scene keys (`hca params`)" +
                 (vars.empty() ? std::string(", or variables of a study base (study = \"x.toml\")")
                               : ", the study's variables (" + vars + ")") +
                 ", the outcome and the sigma column");
      }
      if (spec->type != ParamType::real && spec->type != ParamType::integer)
        fail(w, col, "", "a condition column must be a numeric key", "a real or integer scene key");
    }
    c.conditions.push_back(col);
    ic.push_back(long(j));
  }
  if (iy < 0)
    fail(header, "calibrate.outcome", "\"" + c.outcome + "\"", "the data table has no column of the outcome",
         "columns present: " + tab.column_list());
  if (!c.sigma_column.empty() && is < 0)
    fail(header, "calibrate.sigma", "\"" + c.sigma_column + "\"", "the data table has no column of the sigma",
         "columns present: " + tab.column_list());
  if (tab.rows.empty())
    fail(SourceLoc{c.data_file, 2, 1}, "calibrate.data", "", "the data table is empty (a header and no rows)",
         "one row per measurement");
  for (std::size_t i = 0; i < tab.rows.size(); ++i) {
    const auto& r = tab.rows[i];
    const int line = int(i < tab.lines.size() ? tab.lines[i] : i + 2);
    DataRow d;
    d.line = std::size_t(line);
    for (std::size_t k = 0; k < ic.size(); ++k) {
      const double x = r[std::size_t(ic[k])];
      if (!std::isfinite(x))
        fail(SourceLoc{c.data_file, line, int(ic[k] + 1)}, c.conditions[k], "", "the condition is not a number",
             "a finite number");
      if (const ParamSpec* spec = find_param_spec(c.conditions[k]); spec && !c.study.is_variable(c.conditions[k])) {
        if (spec->type == ParamType::integer && x != std::round(x))
          fail(SourceLoc{c.data_file, line, int(ic[k] + 1)}, c.conditions[k], num(x), "not an integer",
               spec->allowed_text());
        const bool lo_bad = spec->lo_open ? !(x > spec->lo) : !(x >= spec->lo);
        if (spec->has_range && (lo_bad || x > spec->hi))
          fail(SourceLoc{c.data_file, line, int(ic[k] + 1)}, c.conditions[k], num(x), "out of range",
               spec->allowed_text());
      }
      d.conditions.push_back(x);
    }
    d.y = r[std::size_t(iy)];
    if (!std::isfinite(d.y))
      fail(SourceLoc{c.data_file, line, int(iy + 1)}, c.outcome, "", "the measured value is not a number",
           "a finite number");
    if (is >= 0) {
      d.sigma = r[std::size_t(is)];
      if (!(std::isfinite(d.sigma) && d.sigma > 0))
        fail(SourceLoc{c.data_file, line, int(is + 1)}, c.sigma_column, num(d.sigma), "sigma must be positive",
             "a positive number in the outcome's unit");
    }
    c.rows.push_back(d);
  }
}

}  // namespace

Calibration read_calibration(const std::string& path) {
  Calibration c;
  c.file = path;
  {
    std::ifstream in(path);
    if (!in) fail(SourceLoc{path, 0, 0}, "", "", "calibration file not found", "a readable TOML file");
    std::ostringstream ss;
    ss << in.rdbuf();
    c.text = ss.str();
  }
  c.name = fs::path(path).stem().string();
  toml::table root;
  try {
    root = toml::parse(c.text, path);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    fail(SourceLoc{path, int(b.line), int(b.column)}, "", "", "TOML syntax error: " + std::string(e.description()),
         "valid TOML (see docs/calibrate.md)");
  }
  const std::string dir = fs::path(path).parent_path().string();
  for (const auto& [k, v] : root) {
    const std::string key(k.str());
    if (key != "base" && key != "study" && key != "calibrate" && key != "parameter")
      fail(sweep::loc_of(v, path), key, "", "unknown top-level key of a calibration",
           "base = \"scene.toml\" or study = \"study.toml\", [calibrate], [[parameter]]");
  }
  const toml::node* base = root.get("base");
  const toml::node* study = root.get("study");
  if ((base == nullptr) == (study == nullptr))
    fail(SourceLoc{path, 1, 1}, "base", "", "a calibration needs one base: a scene file or a study",
         "base = \"../scenes/uniaxial-wet.toml\", or study = \"x.toml\" (its base, [variables] and [derive])");
  const toml::node* which = base ? base : study;
  auto name = which->value_exact<std::string>();
  if (!name) fail(sweep::loc_of(*which, path), base ? "base" : "study", "", "expected a file name", "\"file.toml\"");
  const std::string file = resolve_path(dir, *name);
  if (!fs::exists(file))
    fail(sweep::loc_of(*which, path), base ? "base" : "study", "\"" + *name + "\"",
         "file not found (" + file + ")", "a path relative to the calibration file");
  if (base) {
    c.study.base = read_scene_file(file);
    c.study.base_file = file;
  } else {
    c.study = sweep::read_study(file);
    c.study.factors.clear();  // its base, variables and derived settings are used; the points are ours
  }
  c.study.file = path;
  c.study.text = c.text;
  const auto* ct = root["calibrate"].as_table();
  if (!ct)
    fail(SourceLoc{path, 1, 1}, "calibrate", "", "a calibration needs its [calibrate] table",
         "[calibrate] with data = \"x.csv\" and outcome = \"strength_Pa\"");
  read_settings(c, *ct);
  c.study.name = c.name;
  c.study.series = c.series;
  c.study.fields = false;
  c.data_file = resolve_path(dir, c.data_file);
  const auto* pa = root.get("parameter") ? root.get("parameter")->as_array() : nullptr;
  if (!pa || !pa->is_array_of_tables() || pa->empty())
    fail(SourceLoc{path, 1, 1}, "parameter", "", "a calibration needs the keys it calibrates",
         "one [[parameter]] table per key: key, start, bounds, optional scale = \"log\"");
  std::set<std::string> seen;
  for (const auto& n : *pa) {
    CalibParam p = read_param(c, *n.as_table());
    if (!seen.insert(p.key).second)
      fail(p.where, "parameter.key", "\"" + p.key + "\"", "is calibrated twice", "each key once");
    c.params.push_back(p);
  }
  read_data(c);
  if (c.rows.size() < c.params.size())
    fail(SourceLoc{c.data_file, 1, 1}, "calibrate.data", std::to_string(c.rows.size()) + " rows",
         fmt::format("fewer measurements than calibrated parameters ({})", c.params.size()),
         "at least as many rows as parameters (more, for standard errors)");
  return c;
}

}  // namespace hca::calib
