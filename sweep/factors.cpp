// Reading and expanding the factor kinds of a study: grid axes (values, linspace, logspace), zip
// groups, explicit point lists (inline or CSV), Latin-hypercube and Sobol samples, replicates.
#include <fmt/format.h>
#include <gsl/gsl_qrng.h>
#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "sweep/design.hpp"
#include "sweep/study.hpp"

namespace hca::sweep {
namespace {

const std::map<std::string, std::set<std::string>>& allowed_fields() {
  static const std::map<std::string, std::set<std::string>> m{
      {"grid", {"kind", "key", "values", "linspace", "logspace"}},
      {"zip", {"kind", "values"}},
      {"points", {"kind", "keys", "values", "csv"}},
      {"lhs", {"kind", "n", "seed", "ranges"}},
      {"sobol", {"kind", "n", "seed", "ranges"}},
      {"replicates", {"kind", "n", "first_seed", "seeds"}},
  };
  return m;
}

std::string join(const std::set<std::string>& s) {
  std::string out;
  for (const auto& x : s) out += (out.empty() ? "" : ", ") + x;
  return out;
}

[[noreturn]] void fail(const SourceLoc& w, const std::string& key, const std::string& value,
                       const std::string& problem, const std::string& fix) {
  throw InputError(w, key, value, problem, fix);
}

bool real_valued(const Study& st, const std::string& key) {
  if (st.is_variable(key)) return true;
  const ParamSpec* s = find_param_spec(key);
  return s && s->type == ParamType::real;
}

double number_of(const toml::node& n, const std::string& file, const std::string& what) {
  if (auto d = n.value<double>()) return *d;  // accepts integers too
  fail(loc_of(n, file), what, "", "expected a number", "a number, e.g. 1e-3");
}

std::int64_t count_of(const toml::node& n, const std::string& file, const std::string& what,
                      std::int64_t lo) {
  auto i = n.value_exact<std::int64_t>();
  if (!i) fail(loc_of(n, file), what, "", "expected an integer", fmt::format("an integer >= {}", lo));
  if (*i < lo)
    fail(loc_of(n, file), what, std::to_string(*i), "too small", fmt::format("an integer >= {}", lo));
  return *i;
}


// A factor's level count is checked against the design's cap before its levels are allocated
// (each point of an expanded design costs about 7 KB: docs/sweep.md, "Size of a design").
void check_levels(const SourceLoc& w, const std::string& kind, const std::string& key, std::int64_t n) {
  if (n > std::int64_t(kMaxPoints))
    fail(w, key, std::to_string(n),
         fmt::format("a {} factor of {} levels is too large (a design holds at most {} points, about 7 KB of "
                     "memory each)", kind, n, kMaxPoints),
         fmt::format("at most {} levels (fewer, or split the study into several studies)", kMaxPoints));
}

// A mapping from the unit interval to [lo, hi] for sampled factors.
struct Range {
  std::string key;
  double lo = 0, hi = 1;
  bool log = false;
  SourceLoc where;
  double map(double u) const { return log ? lo * std::pow(hi / lo, u) : lo + (hi - lo) * u; }
};

std::vector<Range> read_ranges(const Study& st, const toml::table& t, const std::string& file,
                               const std::string& kind) {
  const toml::node* rn = t.get("ranges");
  const SourceLoc here = loc_of(t, file);
  if (!rn || !rn->as_table())
    fail(here, "ranges", "", kind + " needs a table of ranges",
         "ranges = { \"solid.porosity\" = [0.05, 0.2], \"solid.permeability\" = [1e-16, 1e-14, \"log\"] }");
  std::vector<std::pair<std::string, const toml::node*>> flat;
  flatten(*rn->as_table(), "", flat);
  if (flat.empty()) fail(loc_of(*rn, file), "ranges", "{}", "no ranges given", "at least one key = [lo, hi]");
  std::vector<Range> out;
  for (const auto& [key, node] : flat) {
    const SourceLoc w = loc_of(*node, file);
    check_key(st, key, w);
    if (!real_valued(st, key))
      fail(w, key, "", "a sampled key must be real-valued", "a real scene key or a study variable");
    const auto* a = node->as_array();
    if (!a || a->size() < 2 || a->size() > 3)
      fail(w, key, "", "a range reads [lo, hi] or [lo, hi, \"log\"]", "e.g. [0.05, 0.2]");
    Range r;
    r.key = key;
    r.where = w;
    r.lo = number_of(*a->get(0), file, key);
    r.hi = number_of(*a->get(1), file, key);
    if (a->size() == 3) {
      auto s = a->get(2)->value<std::string>();
      if (!s || (*s != "log" && *s != "linear"))
        fail(loc_of(*a->get(2), file), key, "", "unknown scale", "\"log\" or \"linear\"");
      r.log = *s == "log";
    }
    if (!(r.hi > r.lo))
      fail(w, key, fmt::format("[{}, {}]", r.lo, r.hi), "empty range", "lo < hi");
    if (r.log && !(r.lo > 0))
      fail(w, key, fmt::format("[{}, {}]", r.lo, r.hi), "a log range needs lo > 0", "0 < lo < hi");
    // Both ends must be valid values of the key.
    for (double v : {r.lo, r.hi}) {
      if (!st.is_variable(key)) {
        ParamSet tmp;
        tmp.set(key, v, w);
      }
    }
    out.push_back(r);
  }
  return out;
}

// Deterministic uniform double in [0, 1) from a 64-bit generator (std distributions are not
// specified across standard libraries, so points would differ between platforms).
double unit(std::mt19937_64& g) { return double(g() >> 11) * 0x1.0p-53; }

Level level_from(const std::vector<Range>& rs, const std::vector<double>& u) {
  Level l;
  for (std::size_t k = 0; k < rs.size(); ++k) l.push_back({rs[k].key, rs[k].map(u[k]), rs[k].where});
  return l;
}

void read_grid(const Study& st, const toml::table& t, const std::string& file, Factor& f) {
  const SourceLoc here = loc_of(t, file);
  auto key = t["key"].value<std::string>();
  if (!key) fail(here, "key", "", "a grid axis needs the key it varies", "key = \"loading.strain_rate\"");
  const SourceLoc kw = loc_of(*t.get("key"), file);
  check_key(st, *key, kw);
  f.keys = {*key};
  int given = 0;
  for (const char* k : {"values", "linspace", "logspace"}) given += t.contains(k) ? 1 : 0;
  if (given != 1)
    fail(here, *key, "", "a grid axis needs exactly one of values, linspace, logspace",
         "values = [1, 10, 100] or linspace = [lo, hi, n] or logspace = [lo, hi, n]");
  if (const auto* vals = t.get("values")) {
    const auto* a = vals->as_array();
    if (!a) fail(loc_of(*vals, file), *key, "", "values must be an array", "values = [1, 10, 100]");
    if (a->empty())
      fail(loc_of(*vals, file), *key, "[]", "empty axis", "give at least one value");
    check_levels(loc_of(*vals, file), "grid", *key, std::int64_t(a->size()));
    for (const auto& n : *a) f.levels.push_back({{*key, value_for(st, *key, n, file), loc_of(n, file)}});
    return;
  }
  const bool log = t.contains("logspace");
  const char* name = log ? "logspace" : "linspace";
  const toml::node* sp = t.get(name);
  const SourceLoc w = loc_of(*sp, file);
  const auto* a = sp->as_array();
  if (!a || a->size() != 3)
    fail(w, *key, "", std::string(name) + " reads [lo, hi, n]", std::string(name) + " = [1, 100, 3]");
  if (!real_valued(st, *key))
    fail(w, *key, "", std::string(name) + " needs a real-valued key", "values = [...] for integer, text or boolean keys");
  const double lo = number_of(*a->get(0), file, *key), hi = number_of(*a->get(1), file, *key);
  const std::int64_t n = count_of(*a->get(2), file, *key + " (" + name + " n)", 1);
  check_levels(loc_of(*a->get(2), file), "grid", *key + " (" + name + " n)", n);
  if (log && !(lo > 0 && hi > 0))
    fail(w, *key, fmt::format("[{}, {}, {}]", lo, hi, n), "logspace needs positive ends", "0 < lo, 0 < hi");
  for (std::int64_t i = 0; i < n; ++i) {
    const double s = n == 1 ? 0.0 : double(i) / double(n - 1);
    double v = log ? lo * std::pow(hi / lo, s) : lo + (hi - lo) * s;
    if (i == n - 1 && n > 1) v = hi;  // exact end points
    if (i == 0) v = lo;
    ParamValue pv = v;
    if (!st.is_variable(*key)) {
      ParamSet tmp;
      tmp.set(*key, pv, w);
    }
    f.levels.push_back({{*key, pv, w}});
  }
}

void read_zip(const Study& st, const toml::table& t, const std::string& file, Factor& f) {
  const SourceLoc here = loc_of(t, file);
  const toml::node* vn = t.get("values");
  if (!vn || !vn->as_table())
    fail(here, "values", "", "a zip group needs a table key -> values (all the same length)",
         "values = { \"solid.young_modulus\" = [10e9, 15e9], \"solid.bulk_modulus\" = [8e9, 12.5e9] }");
  std::vector<std::pair<std::string, const toml::node*>> flat;
  flatten(*vn->as_table(), "", flat);
  if (flat.empty()) fail(loc_of(*vn, file), "values", "{}", "empty zip group", "at least one key = [values]");
  std::size_t len = 0;
  for (std::size_t k = 0; k < flat.size(); ++k) {
    const auto& [key, node] = flat[k];
    const SourceLoc w = loc_of(*node, file);
    check_key(st, key, w);
    const auto* a = node->as_array();
    if (!a) fail(w, key, "", "zip values must be an array", "key = [v1, v2, ...]");
    if (a->empty()) fail(w, key, "[]", "empty axis", "give at least one value");
    if (k == 0) len = a->size();
    else if (a->size() != len)
      fail(w, key, "", fmt::format("zip lengths differ: {} values here, {} for {}", a->size(), len, flat[0].first),
           "the same number of values for every key of the group");
    f.keys.push_back(key);
  }
  f.levels.resize(len);
  for (const auto& [key, node] : flat) {
    const auto* a = node->as_array();
    for (std::size_t i = 0; i < len; ++i)
      f.levels[i].push_back({key, value_for(st, key, *a->get(i), file), loc_of(*a->get(i), file)});
  }
}

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

void read_points_csv(const Study& st, const std::string& path, const SourceLoc& w, Factor& f) {
  std::ifstream in(path);
  if (!in) fail(w, "csv", "\"" + path + "\"", "point file not found", "a CSV file (path relative to the study file)");
  std::string line;
  int ln = 0;
  bool header = true;
  while (std::getline(in, line)) {
    ++ln;
    // A UTF-8 byte-order mark (spreadsheets write one) is not part of the first key.
    if (ln == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    std::vector<std::pair<std::string, int>> cells;  // text, column
    std::size_t start = 0;
    while (true) {
      const auto comma = line.find(',', start);
      cells.emplace_back(trim(line.substr(start, comma - start)), int(start) + 1);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (header) {
      for (const auto& [c, col] : cells) {
        check_key(st, c, SourceLoc{path, ln, col});
        if (std::find(f.keys.begin(), f.keys.end(), c) != f.keys.end())
          fail(SourceLoc{path, ln, col}, c, "", "the header names this key twice",
               "each key once in the header line");
        f.keys.push_back(c);
      }
      header = false;
      continue;
    }
    if (cells.size() != f.keys.size())
      fail(SourceLoc{path, ln, 1}, "", "", fmt::format("{} cells, header has {}", cells.size(), f.keys.size()),
           "one value per header column");
    check_levels(SourceLoc{path, ln, 1}, "points", "csv", std::int64_t(f.levels.size()) + 1);
    Level l;
    for (std::size_t k = 0; k < cells.size(); ++k) {
      const SourceLoc cw{path, ln, cells[k].second};
      const std::string& key = f.keys[k];
      ParamValue v;
      if (st.is_variable(key)) {
        double d = 0;
        const auto& s = cells[k].first;
        auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), d);
        if (ec != std::errc() || p != s.data() + s.size() || s.empty())
          fail(cw, key, s, "expected a number", "a number");
        v = d;
      } else {
        v = parse_value(*find_param_spec(key), cells[k].first, cw);
        ParamSet tmp;
        tmp.set(key, v, cw);
        v = tmp.find(key)->value;
      }
      l.push_back({key, v, cw});
    }
    f.levels.push_back(std::move(l));
  }
  if (header) fail(w, "csv", "\"" + path + "\"", "point file has no header", "a header line naming the keys");
  if (f.levels.empty()) fail(w, "csv", "\"" + path + "\"", "point file has no points", "at least one data row");
}

void read_points(const Study& st, const toml::table& t, const std::string& file,
                 const std::string& dir, Factor& f) {
  const SourceLoc here = loc_of(t, file);
  if (const auto* c = t.get("csv")) {
    if (t.contains("keys") || t.contains("values"))
      fail(here, "csv", "", "give either csv or keys + values", "one of the two");
    auto p = c->value<std::string>();
    if (!p) fail(loc_of(*c, file), "csv", "", "expected a file name", "csv = \"points.csv\"");
    std::filesystem::path path(*p);
    if (path.is_relative()) path = std::filesystem::path(dir) / path;
    read_points_csv(st, path.lexically_normal().string(), loc_of(*c, file), f);
    return;
  }
  const auto* kn = t.get("keys");
  const auto* vn = t.get("values");
  if (!kn || !kn->as_array() || !vn || !vn->as_array())
    fail(here, "keys", "", "a point list needs keys = [...] and values = [[...], ...] (or csv)",
         "keys = [\"a.b\", \"c.d\"], values = [[1, 2], [3, 4]]");
  for (const auto& k : *kn->as_array()) {
    auto s = k.value<std::string>();
    if (!s) fail(loc_of(k, file), "keys", "", "keys must be strings", "keys = [\"loading.strain_rate\"]");
    check_key(st, *s, loc_of(k, file));
    f.keys.push_back(*s);
  }
  if (f.keys.empty()) fail(loc_of(*kn, file), "keys", "[]", "no keys", "at least one key");
  if (vn->as_array()->empty()) fail(loc_of(*vn, file), "values", "[]", "empty point list", "at least one point");
  check_levels(loc_of(*vn, file), "points", "values", std::int64_t(vn->as_array()->size()));
  for (const auto& row : *vn->as_array()) {
    const auto* r = row.as_array();
    if (!r || r->size() != f.keys.size())
      fail(loc_of(row, file), "values", "", fmt::format("each point needs {} values (one per key)", f.keys.size()),
           "[v1, v2, ...] in the order of keys");
    Level l;
    for (std::size_t k = 0; k < f.keys.size(); ++k)
      l.push_back({f.keys[k], value_for(st, f.keys[k], *r->get(k), file), loc_of(*r->get(k), file)});
    f.levels.push_back(std::move(l));
  }
}

void read_sample(const Study& st, const toml::table& t, const std::string& file, Factor& f) {
  const SourceLoc here = loc_of(t, file);
  const toml::node* nn = t.get("n");
  if (!nn) fail(here, "n", "", f.kind + " needs the number of samples", "n = 16");
  const std::int64_t n = count_of(*nn, file, "n", 1);
  check_levels(loc_of(*nn, file), f.kind, "n", n);
  std::int64_t seed = 0;
  if (const auto* sn = t.get("seed")) seed = count_of(*sn, file, "seed", 0);
  else if (f.kind == "lhs")
    fail(here, "seed", "", "a Latin hypercube needs a seed (so that its points are reproducible)", "seed = 1");
  const auto ranges = read_ranges(st, t, file, f.kind);
  for (const auto& r : ranges) f.keys.push_back(r.key);
  const std::size_t d = ranges.size();
  std::mt19937_64 g{static_cast<std::uint64_t>(seed)};
  if (f.kind == "lhs") {
    // One stratum per sample in every dimension; strata permuted independently per dimension.
    std::vector<std::vector<double>> cols(d);
    for (std::size_t k = 0; k < d; ++k) {
      std::vector<std::int64_t> perm(static_cast<std::size_t>(n));
      for (std::int64_t i = 0; i < n; ++i) perm[std::size_t(i)] = i;
      for (std::size_t i = perm.size(); i > 1; --i) std::swap(perm[i - 1], perm[g() % i]);
      for (std::int64_t i = 0; i < n; ++i)
        cols[k].push_back((double(perm[std::size_t(i)]) + unit(g)) / double(n));
    }
    for (std::int64_t i = 0; i < n; ++i) {
      std::vector<double> u(d);
      for (std::size_t k = 0; k < d; ++k) u[k] = cols[k][std::size_t(i)];
      f.levels.push_back(level_from(ranges, u));
    }
    return;
  }
  // Sobol (GSL, up to 40 dimensions); with a seed > 0, a Cranley-Patterson random shift.
  if (d > 40) fail(here, "ranges", std::to_string(d), "too many dimensions for Sobol", "at most 40 keys");
  std::vector<double> shift(d, 0.0);
  if (seed > 0)
    for (auto& s : shift) s = unit(g);
  gsl_qrng* q = gsl_qrng_alloc(gsl_qrng_sobol, static_cast<unsigned>(d));
  std::vector<double> u(d);
  for (std::int64_t i = 0; i < n; ++i) {
    // GSL's generator omits the origin, the first point of the Sobol sequence: prepend it so that
    // the first 2^m points form a balanced net.
    if (i == 0) std::fill(u.begin(), u.end(), 0.0);
    else gsl_qrng_get(q, u.data());
    for (std::size_t k = 0; k < d; ++k) u[k] = std::fmod(u[k] + shift[k], 1.0);
    f.levels.push_back(level_from(ranges, u));
  }
  gsl_qrng_free(q);
}

void read_replicates(const Study& st, const toml::table& t, const std::string& file, Factor& f) {
  const SourceLoc here = loc_of(t, file);
  f.keys = {"scene.seed"};
  if (const auto* s = t.get("seeds")) {
    if (t.contains("n") || t.contains("first_seed"))
      fail(here, "seeds", "", "give either seeds or n (+ first_seed)", "one of the two");
    const auto* a = s->as_array();
    if (!a) fail(loc_of(*s, file), "seeds", "", "seeds must be an array", "seeds = [1, 2, 3]");
    if (a->empty()) fail(loc_of(*s, file), "seeds", "[]", "empty axis", "give at least one seed");
    check_levels(loc_of(*s, file), "replicates", "seeds", std::int64_t(a->size()));
    for (const auto& n : *a)
      f.levels.push_back({{"scene.seed", value_for(st, "scene.seed", n, file), loc_of(n, file)}});
    return;
  }
  const toml::node* nn = t.get("n");
  if (!nn) fail(here, "n", "", "replicates need a count", "n = 3 (seeds first_seed .. first_seed+n-1)");
  const std::int64_t n = count_of(*nn, file, "n", 1);
  check_levels(loc_of(*nn, file), "replicates", "n", n);
  std::int64_t first = 1;
  if (const Param* p = st.base.find("scene.seed")) first = std::get<std::int64_t>(p->value);
  if (const auto* fs = t.get("first_seed")) first = count_of(*fs, file, "first_seed", 0);
  for (std::int64_t i = 0; i < n; ++i) {
    ParamSet tmp;
    tmp.set("scene.seed", first + i, loc_of(*nn, file));
    f.levels.push_back({{"scene.seed", first + i, loc_of(*nn, file)}});
  }
}

}  // namespace

SourceLoc loc_of(const toml::node& n, const std::string& file) {
  const auto& src = n.source();
  return SourceLoc{file, int(src.begin.line), int(src.begin.column)};
}

void check_key(const Study& st, const std::string& key, const SourceLoc& where) {
  if (st.is_variable(key) || find_param_spec(key)) return;
  std::string vars;
  for (const auto& [v, doc] : st.variables) vars += (vars.empty() ? "" : ", ") + v;
  // The keys of the same table make typos easy to fix.
  std::string same;
  if (const auto dot = key.find('.'); dot != std::string::npos)
    for (const auto& p : param_specs())
      if (p.key.rfind(key.substr(0, dot + 1), 0) == 0) same += (same.empty() ? "" : ", ") + p.key;
  std::string fix = same.empty() ? "a scene key such as loading.strain_rate" : same;
  fix += vars.empty() ? ", or declare a variable under [variables]" : ", or one of the variables " + vars;
  throw InputError(where, key, "", "unknown parameter (not a scene key, not a declared variable)", fix);
}

ParamValue value_for(const Study& st, const std::string& key, const toml::node& n,
                     const std::string& file) {
  const SourceLoc w = loc_of(n, file);
  if (st.is_variable(key)) {
    auto d = n.value<double>();
    if (!d || !n.is_number()) fail(w, key, "", "a variable takes numbers", "a number");
    if (!std::isfinite(*d)) fail(w, key, "", "not a finite number", "a finite number");
    return *d;
  }
  ParamValue v;
  if (auto b = n.value_exact<bool>()) v = *b;
  else if (auto i = n.value_exact<std::int64_t>()) v = *i;
  else if (auto d = n.value_exact<double>()) v = *d;
  else if (auto s = n.value_exact<std::string>()) v = *s;
  else fail(w, key, "", "unsupported value type", find_param_spec(key)->allowed_text());
  ParamSet tmp;
  tmp.set(key, v, w);
  return tmp.find(key)->value;
}

Factor read_factor(const Study& st, const toml::table& t, const std::string& file,
                   const std::string& study_dir) {
  Factor f;
  f.where = loc_of(t, file);
  auto kind = t["kind"].value<std::string>();
  std::set<std::string> kinds;
  for (const auto& [k, v] : allowed_fields()) kinds.insert(k);
  if (!kind) fail(f.where, "kind", "", "a [[factor]] needs a kind", join(kinds));
  if (!allowed_fields().count(*kind))
    fail(loc_of(*t.get("kind"), file), "kind", "\"" + *kind + "\"", "unknown factor kind", join(kinds));
  f.kind = *kind;
  for (const auto& [k, v] : t)
    if (!allowed_fields().at(f.kind).count(std::string(k.str())))
      fail(loc_of(v, file), std::string(k.str()), "", "not a field of a " + f.kind + " factor",
           join(allowed_fields().at(f.kind)));
  if (f.kind == "grid") read_grid(st, t, file, f);
  else if (f.kind == "zip") read_zip(st, t, file, f);
  else if (f.kind == "points") read_points(st, t, file, study_dir, f);
  else if (f.kind == "replicates") read_replicates(st, t, file, f);
  else read_sample(st, t, file, f);
  return f;
}

}  // namespace hca::sweep
