// Reading parameters at the edge: TOML scene tables and `key=value` overrides, validated against
// the registry (param_registry.cpp) with messages that name file, line, key, value and the fix.
#include "engine/params.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <toml++/toml.h>

namespace hca {

std::string SourceLoc::str() const {
  if (file.empty()) return "<command line>";
  if (line <= 0) return file;
  return fmt::format("{}:{}:{}", file, line, column);
}

static std::string format_input_error(const SourceLoc& w, const std::string& key,
                                      const std::string& value, const std::string& problem,
                                      const std::string& allowed) {
  std::string msg = w.str() + ": ";
  if (!key.empty()) msg += key;
  if (!value.empty()) msg += " = " + value;
  if (!key.empty() || !value.empty()) msg += ": ";
  msg += problem;
  if (!allowed.empty()) msg += " (allowed: " + allowed + ")";
  return msg;
}

InputError::InputError(const SourceLoc& w, std::string k, std::string v, std::string p,
                       std::string a)
    : std::runtime_error(format_input_error(w, k, v, p, a)),
      where(w),
      key(std::move(k)),
      value(std::move(v)),
      problem(std::move(p)),
      allowed(std::move(a)) {}

std::string to_string(const ParamValue& v) {
  struct V {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return fmt::format("{}", d); }
    std::string operator()(const std::string& s) const { return "\"" + s + "\""; }
  };
  return std::visit(V{}, v);
}

namespace {
std::string base_allowed_text(const ParamSpec& s);

std::string interval_text(double lo, double hi, bool lo_open, bool hi_open) {
  if (std::isinf(hi)) return fmt::format("{} {:.4g}", lo_open ? ">" : ">=", lo);
  if (std::isinf(lo)) return fmt::format("{} {:.4g}", hi_open ? "<" : "<=", hi);
  return fmt::format("{}{:.4g}, {:.4g}{}", lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]");
}
}  // namespace

std::string ParamSpec::allowed_text() const {
  std::string out = base_allowed_text(*this);
  if (!range_rule.empty()) out += "; " + range_rule;
  for (const RangeCase& c : range_cases)
    out += fmt::format("; {} {}", c.when.empty() ? "at the defaults:" : c.when + ":",
                       interval_text(c.lo, c.hi, c.lo_open, c.hi_open));
  return out;
}

namespace {
std::string base_allowed_text(const ParamSpec& s) {
  const auto type = s.type;
  const auto& choices = s.choices;
  const auto& unit = s.unit;
  const double lo = s.lo, hi = s.hi;
  const bool lo_open = s.lo_open;
  switch (type) {
    case ParamType::boolean: return "true or false";
    case ParamType::text: {
      std::string list;
      for (const auto& c : choices) list += (list.empty() ? "" : ", ") + ("\"" + c + "\"");
      return "one of " + list;
    }
    case ParamType::integer:
      return fmt::format("an integer in [{}, {}]", lo, hi);
    case ParamType::real_list:
      return "positive numbers in ascending order: a TOML array [a, b, ...] or a,b,... with --set";
    case ParamType::real: {
      std::string unit_s = unit == "-" ? "" : " " + unit;
      if (std::isinf(hi))
        return fmt::format("a number {} {}{}", lo_open ? ">" : ">=", lo, unit_s);
      return fmt::format("a number in {}{}, {}]{}", lo_open ? "(" : "[", lo, hi, unit_s);
    }
  }
  return "";
}
}  // namespace

std::vector<double> parse_real_list(const std::string& canonical) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start < canonical.size()) {
    std::size_t end = canonical.find(',', start);
    if (end == std::string::npos) end = canonical.size();
    std::string item = canonical.substr(start, end - start);
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    double d = 0;
    auto [p, ec] = std::from_chars(item.data(), item.data() + item.size(), d);
    if (ec != std::errc() || p != item.data() + item.size() || item.empty())
      throw std::invalid_argument("'" + item + "' is not a number");
    out.push_back(d);
    start = end + 1;
  }
  return out;
}

// A list value as its canonical text, checked: positive, finite, ascending.
static std::string canonical_list(const ParamSpec& s, const std::vector<double>& xs,
                                  const std::string& shown, const SourceLoc& where) {
  std::string out;
  for (std::size_t k = 0; k < xs.size(); ++k) {
    if (!(std::isfinite(xs[k]) && xs[k] > 0) || (k > 0 && !(xs[k] > xs[k - 1])))
      throw InputError(where, s.key, shown, "the numbers must be positive and ascending",
                       s.allowed_text());
    if (k) out.push_back(',');
    out.append(fmt::format("{}", xs[k]));
  }
  return out;
}

static void check_value(const ParamSpec& s, const ParamValue& v, const SourceLoc& where) {
  auto fail = [&](const std::string& problem) {
    throw InputError(where, s.key, to_string(v), problem, s.allowed_text());
  };
  switch (s.type) {
    case ParamType::boolean:
      if (!std::holds_alternative<bool>(v)) fail("expected a boolean");
      return;
    case ParamType::text: {
      if (!std::holds_alternative<std::string>(v)) fail("expected a string");
      const auto& t = std::get<std::string>(v);
      for (const auto& c : s.choices)
        if (c == t) return;
      fail("unknown choice");
      return;
    }
    case ParamType::real_list: {
      if (!std::holds_alternative<std::string>(v)) fail("expected a list of numbers");
      return;
    }
    case ParamType::integer: {
      if (!std::holds_alternative<std::int64_t>(v)) fail("expected an integer");
      const double x = double(std::get<std::int64_t>(v));
      if (x < s.lo || x > s.hi) fail("out of range");
      return;
    }
    case ParamType::real: {
      double x;
      if (std::holds_alternative<double>(v)) x = std::get<double>(v);
      else if (std::holds_alternative<std::int64_t>(v)) x = double(std::get<std::int64_t>(v));
      else { fail("expected a number"); return; }
      if (!std::isfinite(x)) fail("not a finite number");
      const bool below = s.lo_open ? !(x > s.lo) : !(x >= s.lo);
      if (below || x > s.hi) fail("out of range");
      return;
    }
  }
}

void ParamSet::set(const std::string& key, ParamValue value, const SourceLoc& where) {
  const ParamSpec* s = find_param_spec(key);
  if (!s) {
    // Suggest keys of the same table to make typos easy to fix.
    std::string table = key.substr(0, key.find('.'));
    std::string same;
    for (const auto& p : param_specs())
      if (p.key.rfind(table + ".", 0) == 0) same += (same.empty() ? "" : ", ") + p.key;
    throw InputError(where, key, to_string(value), "unknown key",
                     same.empty() ? "keys of the tables scene, sample, solid, fluid, loading, "
                                    "numerics, run, output (`hca params` lists them)"
                                  : same);
  }
  if (s->type == ParamType::real && std::holds_alternative<std::int64_t>(value))
    value = double(std::get<std::int64_t>(value));
  // An integer key written as an integral number (`scene.seed = 1.0`, `run.max_steps = 1e3`).
  if (s->type == ParamType::integer && std::holds_alternative<double>(value)) {
    const double x = std::get<double>(value);
    if (std::isfinite(x) && x == std::trunc(x) && std::abs(x) < 9.0e18) value = std::int64_t(x);
    else throw InputError(where, key, to_string(value), "expected an integer (the value is not integral)",
                          s->allowed_text());
  }
  check_value(*s, value, where);
  values_[key] = Param{std::move(value), where};
}

const Param* ParamSet::find(const std::string& key) const {
  auto it = values_.find(key);
  return it == values_.end() ? nullptr : &it->second;
}

bool ParamSet::has_table(const std::string& prefix) const {
  for (const auto& t : tables_)
    if (t == prefix) return true;
  for (const auto& [k, v] : values_)
    if (k.rfind(prefix + ".", 0) == 0) return true;
  return false;
}

static SourceLoc loc_of(const toml::node& n, const std::string& file) {
  const auto& src = n.source();
  return SourceLoc{file, int(src.begin.line), int(src.begin.column)};
}

void read_scene_table(const toml::table& root, const std::string& file, ParamSet& into) {
  for (const auto& [tkey, tnode] : root) {
    const std::string tname(tkey.str());
    const auto* tab = tnode.as_table();
    if (!tab) {
      throw InputError(loc_of(tnode, file), tname, "", "a scene file holds only tables",
                       "[scene], [sample], [solid], [fluid], [loading], [numerics], [run], "
                       "[output]");
    }
    into.mark_table(tname);
    for (const auto& [k, node] : *tab) {
      const std::string key = tname + "." + std::string(k.str());
      const SourceLoc where = loc_of(node, file);
      ParamValue v;
      const ParamSpec* spec = find_param_spec(key);
      if (const auto* arr = node.as_array(); arr && spec && spec->type == ParamType::real_list) {
        std::vector<double> xs;
        for (const auto& item : *arr) {
          if (auto d = item.value<double>()) xs.push_back(*d);
          else throw InputError(loc_of(item, file), key, "", "expected a number in the list",
                                spec->allowed_text());
        }
        into.set(key, canonical_list(*spec, xs, "[...]", where), where);
        continue;
      }
      if (auto b = node.value_exact<bool>()) v = *b;
      else if (auto i = node.value_exact<std::int64_t>()) v = *i;
      else if (auto d = node.value_exact<double>()) v = *d;
      else if (auto s = node.value_exact<std::string>()) v = *s;
      else
        throw InputError(where, key, "", "unsupported value type (tables and arrays are not scene values)",
                         "a number, string or boolean");
      into.set(key, std::move(v), where);
    }
    if (tab->empty()) {
      bool known = false;
      for (const auto& p : param_specs())
        if (p.key.rfind(tname + ".", 0) == 0) known = true;
      if (!known)
        throw InputError(loc_of(tnode, file), "[" + tname + "]", "", "unknown table",
                         "scene, sample, solid, fluid, loading, numerics, run, output");
    }
  }
}

ParamSet read_scene_file(const std::string& path) {
  ParamSet set;
  set.file = path;
  // error_code overloads: a path that cannot be looked up (e.g. a name over NAME_MAX) is bad
  // input, not a filesystem_error.
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(st))
    throw InputError(SourceLoc{path, 0, 0}, "", "",
                     ec && ec != std::errc::no_such_file_or_directory
                         ? "scene file cannot be opened: " + ec.message()
                         : "scene file not found",
                     "a readable TOML file");
  if (!std::filesystem::is_regular_file(st))
    throw InputError(SourceLoc{path, 0, 0}, "", "",
                     std::filesystem::is_directory(st) ? "is a directory, not a scene file"
                                                       : "is not a regular file",
                     "a readable TOML file");
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError(SourceLoc{path, int(b.line), int(b.column)}, "", "",
                     "TOML syntax error: " + std::string(e.description()), "");
  }
  read_scene_table(root, path, set);
  return set;
}

ParamValue parse_value(const ParamSpec& s, std::string_view text, const SourceLoc& where) {
  auto fail = [&](const std::string& problem) -> ParamValue {
    throw InputError(where, s.key, std::string(text), problem, s.allowed_text());
  };
  std::string t(text);
  switch (s.type) {
    case ParamType::boolean:
      if (t == "true") return true;
      if (t == "false") return false;
      return fail("expected a boolean");
    case ParamType::text:
      if (t.size() >= 2 && (t.front() == '"' || t.front() == '\'') && t.back() == t.front())
        t = t.substr(1, t.size() - 2);
      return t;
    case ParamType::integer: {
      std::int64_t i = 0;
      auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), i);
      if (ec == std::errc() && p == t.data() + t.size()) return i;
      // 1e3, 10.0: integral numbers are integers (ParamSet::set converts them).
      double d = 0;
      auto [q, ec2] = std::from_chars(t.data(), t.data() + t.size(), d);
      if (ec2 != std::errc() || q != t.data() + t.size() || t.empty()) return fail("expected an integer");
      if (!(std::isfinite(d) && d == std::trunc(d) && std::abs(d) < 9.0e18))
        return fail("expected an integer (the value is not integral)");
      return std::int64_t(d);
    }
    case ParamType::real: {
      double d = 0;
      auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), d);
      if (ec != std::errc() || p != t.data() + t.size() || t.empty())
        return fail("expected a number");
      return d;
    }
    case ParamType::real_list: {
      if (t.size() >= 2 && t.front() == '[' && t.back() == ']') {
        t.pop_back();
        t.erase(0, 1);
      }
      try {
        return canonical_list(s, parse_real_list(t), std::string(text), where);
      } catch (const std::invalid_argument& e) {
        return fail(e.what());
      }
    }
  }
  return fail("unsupported type");
}

void apply_override(ParamSet& set, std::string_view assignment, const std::string& origin) {
  const SourceLoc where{origin, 0, 0};
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw InputError(where, std::string(assignment), "", "an override must read key=value",
                     "e.g. --set loading.strain_rate=10");
  // `key = value` with spaces around either side is the same as key=value.
  auto trim = [](std::string_view v) {
    const auto b = v.find_first_not_of(" \t");
    if (b == std::string_view::npos) return std::string_view();
    return v.substr(b, v.find_last_not_of(" \t") - b + 1);
  };
  const std::string key(trim(assignment.substr(0, eq)));
  const std::string_view text = trim(assignment.substr(eq + 1));
  if (key.empty())
    throw InputError(where, std::string(assignment), "", "an override must read key=value",
                     "e.g. --set loading.strain_rate=10");
  const ParamSpec* s = find_param_spec(key);
  if (!s) {
    set.set(key, std::string(text), where);  // throws "unknown key"
    return;
  }
  set.set(key, parse_value(*s, text, where), where);
}

}  // namespace hca
