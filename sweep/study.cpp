// Reading a study file: [study] settings, the base scene, [variables], [[factor]]s and [derive].
#include "sweep/study.hpp"
#include "sweep/design.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

namespace hca::sweep {

const char* const kStudyNameRule =
    "any valid file name, spaces and non-ASCII letters included: not empty, not \".\" or \"..\", no '/' and no "
    "NUL, at most 255 bytes (it names the folder results/<name>/)";

std::string study_name_problem(const std::string& name) {
  if (name.empty()) return "it is empty";
  if (name == "." || name == "..") return "\"" + name + "\" is not a folder name of its own";
  if (name.find('/') != std::string::npos) return "it holds a '/'";
  if (name.find('\0') != std::string::npos) return "it holds a NUL character";
  if (name.size() > 255) return std::to_string(name.size()) + " bytes, more than 255";
  return "";
}

namespace {

[[noreturn]] void fail(const SourceLoc& w, const std::string& key, const std::string& value,
                       const std::string& problem, const std::string& fix) {
  throw InputError(w, key, value, problem, fix);
}

void read_settings(Study& st, const toml::table& t, const std::string& file) {
  static const std::set<std::string> known{"name",    "description", "policy", "retries",
                                           "snapshot_strains", "fields", "series"};
  for (const auto& [k, v] : t) {
    const std::string key(k.str());
    if (key == "base")
      fail(loc_of(v, file), "study.base", "", "base belongs at the top of the file, before the first [table]",
           "move `base = ...` above [study] (TOML puts it in the table above it)");
    if (!known.count(key))
      fail(loc_of(v, file), "study." + key, "", "unknown study setting",
           "name, description, policy, retries, snapshot_strains, fields, series");
  }
  if (const auto* n = t.get("name")) {
    auto s = n->value<std::string>();
    if (!s) fail(loc_of(*n, file), "study.name", "", "expected a string", kStudyNameRule);
    if (const std::string why = study_name_problem(*s); !why.empty())
      fail(loc_of(*n, file), "study.name", "\"" + *s + "\"", "not a valid study name: " + why, kStudyNameRule);
    st.name = *s;
  }
  if (const auto* n = t.get("description")) {
    auto s = n->value<std::string>();
    if (!s) fail(loc_of(*n, file), "study.description", "", "expected a string", "a string");
    st.description = *s;
  }
  if (const auto* n = t.get("policy")) {
    auto s = n->value<std::string>();
    if (!s || (*s != "continue" && *s != "abort" && *s != "retry"))
      fail(loc_of(*n, file), "study.policy", s ? "\"" + *s + "\"" : "", "unknown failure policy",
           "\"continue\", \"abort\" or \"retry\" (with retries = N)");
    st.policy = *s;
  }
  if (const auto* n = t.get("retries")) {
    auto i = n->value_exact<std::int64_t>();
    if (!i || *i < 1 || *i > 100)
      fail(loc_of(*n, file), "study.retries", "", "expected an integer in [1, 100]", "retries = 2");
    if (st.policy != "retry")
      fail(loc_of(*n, file), "study.retries", std::to_string(*i), "retries needs policy = \"retry\"",
           "policy = \"retry\"");
    st.retries = int(*i);
  } else if (st.policy == "retry") {
    fail(loc_of(t, file), "study.retries", "", "policy = \"retry\" needs a number of retries",
         "retries = 2");
  }
  if (const auto* n = t.get("snapshot_strains")) {
    const auto* a = n->as_array();
    if (!a) fail(loc_of(*n, file), "study.snapshot_strains", "", "expected an array", "[0.001, 0.002]");
    double last = 0;
    for (const auto& e : *a) {
      auto d = e.value<double>();
      if (!d || !e.is_number() || !(*d > last))
        fail(loc_of(e, file), "study.snapshot_strains", "", "strains must be positive and ascending",
             "e.g. [0.001, 0.002, 0.003] (axial strain magnitudes)");
      st.snapshot_strains.push_back(*d);
      last = *d;
    }
    st.fields = true;
  }
  if (const auto* n = t.get("fields")) {
    auto b = n->value_exact<bool>();
    if (!b) fail(loc_of(*n, file), "study.fields", "", "expected a boolean", "true or false");
    st.fields = *b;
  }
  if (const auto* n = t.get("series")) {
    auto b = n->value_exact<bool>();
    if (!b) fail(loc_of(*n, file), "study.series", "", "expected a boolean", "true or false");
    st.series = *b;
  }
}

void read_variables(Study& st, const toml::table& t, const std::string& file) {
  static const std::regex ident("[A-Za-z_][A-Za-z0-9_]*");
  for (const auto& [k, v] : t) {
    const std::string name(k.str());
    const SourceLoc w = loc_of(v, file);
    if (!std::regex_match(name, ident))
      fail(w, name, "", "a variable name is an identifier without dots",
           "e.g. a_fluid = \"A_fluid, Pa\"");
    std::string doc;
    if (auto s = v.value<std::string>()) doc = *s;
    else fail(w, name, "", "a variable is declared with its description", "a_fluid = \"A_fluid (Pa)\"");
    st.variables[name] = doc;
  }
}


// The place of character `offset` of a derived expression in the study file: the string's own
// place moved right past the quote and `offset` characters when the TOML string holds the
// expression verbatim on one line ("..." or '...' without escapes), else the string's place.
SourceLoc at_char(const toml::node& n, SourceLoc w, const std::string& text, std::size_t offset) {
  const auto& src = n.source();
  if (src.begin.line == src.end.line && src.end.column > src.begin.column &&
      std::size_t(src.end.column - src.begin.column) == text.size() + 2)
    w.column += int(1 + offset);
  return w;
}

void read_derive(Study& st, const toml::table& t, const std::string& file,
                 const std::map<std::string, SourceLoc>& swept) {
  std::vector<std::pair<std::string, const toml::node*>> flat;
  flatten(t, "", flat);
  std::vector<Derived> pending;
  for (const auto& [key, node] : flat) {
    const SourceLoc w = loc_of(*node, file);
    check_key(st, key, w);
    if (st.is_variable(key))
      fail(w, key, "", "a derived setting sets a scene key, not a variable", "a scene key such as solid.permeability");
    const ParamSpec* spec = find_param_spec(key);
    if (spec->type != ParamType::real && spec->type != ParamType::integer)
      fail(w, key, "", "a derived setting must be numeric", "a real or integer scene key");
    if (auto it = swept.find(key); it != swept.end())
      fail(w, key, "", "is set by a factor at " + it->second.str() + " and derived here",
           "either sweep it or derive it, not both");
    auto text = node->value<std::string>();
    if (!text) fail(w, key, "", "a derived setting is an expression in a string",
                    "\"sample.width / 40\"");
    Derived d{key, Expr{}, w};
    try {
      d.expr = Expr::parse(*text);
    } catch (const ExprError& e) {
      fail(at_char(*node, w, *text, e.offset), key, "\"" + *text + "\"",
           std::string("expression: ") + e.what(),
           "numbers, scene keys, variables, + - * / ^ ( ), sqrt exp log log10 abs pow min max");
    }
    for (const auto& name : d.expr.names()) {
      const SourceLoc wn = at_char(*node, w, *text, d.expr.offset_of(name));
      if (!st.is_variable(name) && !find_param_spec(name))
        fail(wn, key, "\"" + *text + "\"", "the expression uses an unknown name '" + name + "'",
             "scene keys (e.g. sample.width) and the variables declared under [variables]");
      if (st.is_variable(name) && !swept.count(name))
        fail(wn, key, "\"" + *text + "\"", "variable '" + name + "' is given no values",
             "sweep it in a [[factor]] (e.g. kind = \"grid\", key = \"" + name + "\")");
    }
    pending.push_back(std::move(d));
  }
  // Dependency order: a derived key used by another is evaluated first.
  std::set<std::string> targets, done;
  for (const auto& d : pending) targets.insert(d.key);
  while (!pending.empty()) {
    bool progress = false;
    for (auto it = pending.begin(); it != pending.end();) {
      bool ready = true;
      for (const auto& n : it->expr.names())
        if (targets.count(n) && !done.count(n)) ready = false;
      if (ready) {
        done.insert(it->key);
        st.derived.push_back(std::move(*it));
        it = pending.erase(it);
        progress = true;
      } else {
        ++it;
      }
    }
    if (!progress) {
      std::string cycle;
      for (const auto& d : pending) cycle += (cycle.empty() ? "" : ", ") + d.key;
      fail(pending.front().where, pending.front().key, "\"" + pending.front().expr.text() + "\"",
           "derived settings depend on each other in a cycle (" + cycle + ")",
           "derive each key from swept or base values");
    }
  }
}

// [base.<table>] tables next to [base] file = ...: scene values with their source locations
// (read_scene_table cannot skip the `file` key, and copying a TOML table drops the locations).
void read_base_overrides(const toml::table& t, const std::string& file, ParamSet& into) {
  for (const auto& [tk, tn] : t) {
    const std::string tname(tk.str());
    if (tname == "file") continue;
    const auto* tab = tn.as_table();
    if (!tab)
      fail(loc_of(tn, file), "base." + tname, "", "[base] holds `file` and scene tables only",
           "[base.sample], [base.solid], ...");
    into.mark_table(tname);
    bool known = false;
    for (const auto& p : param_specs())
      if (p.key.rfind(tname + ".", 0) == 0) known = true;
    if (!known)
      fail(loc_of(tn, file), "[base." + tname + "]", "", "unknown table",
           "scene, sample, solid, interface, fluid, loading, numerics, run, output");
    for (const auto& [k, node] : *tab) {
      const std::string key = tname + "." + std::string(k.str());
      const SourceLoc w = loc_of(node, file);
      ParamValue v;
      if (auto b = node.value_exact<bool>()) v = *b;
      else if (auto i = node.value_exact<std::int64_t>()) v = *i;
      else if (auto d = node.value_exact<double>()) v = *d;
      else if (auto str = node.value_exact<std::string>()) v = *str;
      else fail(w, key, "", "unsupported value type", "a number, string or boolean");
      into.set(key, std::move(v), w);
    }
  }
}

}  // namespace

void flatten(const toml::table& t, const std::string& prefix,
             std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (const auto& [k, v] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = v.as_table()) flatten(*sub, key, out);
    else out.emplace_back(key, &v);
  }
}

std::vector<std::string> Study::columns() const {
  std::vector<std::string> c;
  for (const auto& f : factors)
    for (const auto& k : f.keys) c.push_back(k);
  for (const auto& d : derived) c.push_back(d.key);
  return c;
}

namespace {
// "" when `p` names something that exists; else why not: "not found", or the system's reason for a
// path that cannot even be looked up (e.g. "File name too long"), which std::filesystem::exists
// would throw as filesystem_error.
std::string unreadable_path(const std::string& p) {
  std::error_code ec;
  if (std::filesystem::exists(p, ec)) return "";
  return ec ? "cannot be opened: " + ec.message() : "not found";
}
}  // namespace

std::vector<std::string> base_keys_swept(const Study& st) {
  std::vector<std::string> notes;
  for (const Factor& f : st.factors) {
    if (f.kind == "replicates") continue;
    for (const std::string& key : f.keys) {
      const auto it = st.base.values().find(key);
      if (it == st.base.values().end()) continue;
      notes.push_back(fmt::format("{} = {} is set in the base scene at {} and swept by the {} factor at {}: the "
                                  "factor's values are used, the base's is not",
                                  key, to_string(it->second.value), it->second.where.str(), f.kind, f.where.str()));
    }
  }
  return notes;
}

Study read_study(const std::string& path) {
  Study st;
  st.file = path;
  {
    std::ifstream in(path);
    if (!in) fail(SourceLoc{path, 0, 0}, "", "", "study file not found", "a readable TOML file");
    std::ostringstream ss;
    ss << in.rdbuf();
    st.text = ss.str();
  }
  st.name = std::filesystem::path(path).stem().string();
  if (const std::string why = study_name_problem(st.name); !why.empty())  // the same rule as [study] name
    fail(SourceLoc{path, 0, 0}, "study.name", "\"" + st.name + "\"",
         "the file's stem is not a valid study name: " + why, std::string(kStudyNameRule) + "; or set [study] name");
  toml::table root;
  try {
    root = toml::parse(st.text, path);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    fail(SourceLoc{path, int(b.line), int(b.column)}, "", "",
         "TOML syntax error: " + std::string(e.description()), "valid TOML (see docs/sweep.md)");
  }
  const std::string dir = std::filesystem::path(path).parent_path().string();
  if (!root.contains("base")) {
    // A scene file given where a study belongs: its top-level tables are scene tables.
    const toml::node* first = nullptr;  // the scene table that comes first in the file
    std::string first_name;
    for (const auto& [k, v] : root) {
      const std::string table(k.str());
      bool scene_table = false;
      for (const auto& p : param_specs())
        if (p.key.rfind(table + ".", 0) == 0) scene_table = true;
      if (scene_table && (!first || v.source().begin.line < first->source().begin.line)) {
        first = &v;
        first_name = table;
      }
    }
    if (first)
        fail(loc_of(*first, path), "[" + first_name + "]", "",
             "this is a scene file (it has scene tables and no base), not a study",
             "run it with `hca run " + path + "`, or write a study with base = \"" +
                 std::filesystem::path(path).filename().string() + "\" and [[factor]] tables (docs/sweep.md)");
  }
  for (const auto& [k, v] : root) {
    const std::string key(k.str());
    if (key != "study" && key != "base" && key != "factor" && key != "derive" && key != "variables")
      fail(loc_of(v, path), key, "", "unknown top-level key of a study",
           "[study], base = \"scene.toml\" or [base.*], [variables], [[factor]], [derive]");
    if ((key == "study" || key == "derive" || key == "variables") && !v.is_table())
      fail(loc_of(v, path), key, "", "must be a table", "[" + key + "]");
  }
  if (const auto* t = root["study"].as_table()) read_settings(st, *t, path);
  if (const auto* t = root["variables"].as_table()) read_variables(st, *t, path);

  const toml::node* base = root.get("base");
  if (!base)
    fail(SourceLoc{path, 1, 1}, "base", "", "a study needs a base scene",
         "base = \"../scenes/uniaxial-dry.toml\" or inline tables [base.sample], [base.solid], ...");
  if (auto s = base->value<std::string>()) {
    std::filesystem::path p(*s);
    if (p.is_relative()) p = std::filesystem::path(dir) / p;
    st.base_file = p.lexically_normal().string();
    if (const std::string why = unreadable_path(st.base_file); !why.empty())
      fail(loc_of(*base, path), "base", "\"" + *s + "\"", "base scene file " + why + " (" + st.base_file + ")",
           "a scene file path relative to the study file");
    st.base = read_scene_file(st.base_file);
  } else if (const auto* t = base->as_table()) {
    // [base] file = "scene.toml" plus [base.<table>] overrides, or scene tables only.
    if (const auto* f = t->get("file")) {
      auto fname = f->value<std::string>();
      if (!fname) fail(loc_of(*f, path), "base.file", "", "expected a file name", "file = \"../scenes/x.toml\"");
      std::filesystem::path p(*fname);
      if (p.is_relative()) p = std::filesystem::path(dir) / p;
      st.base_file = p.lexically_normal().string();
      if (const std::string why = unreadable_path(st.base_file); !why.empty())
        fail(loc_of(*f, path), "base.file", "\"" + *fname + "\"", "base scene file " + why + " (" + st.base_file + ")",
             "a scene file path relative to the study file");
      st.base = read_scene_file(st.base_file);
      st.base.file = path;
      read_base_overrides(*t, path, st.base);  // the study's values override the file's
    } else {
      st.base.file = path;
      read_scene_table(*t, path, st.base);
    }
  } else {
    fail(loc_of(*base, path), "base", "", "base is a file name or a table of scene tables",
         "base = \"scene.toml\" or [base.sample] ...");
  }

  std::map<std::string, SourceLoc> swept;
  if (const auto* fn = root.get("factor")) {
    const auto* arr = fn->as_array();
    if (!arr || !arr->is_array_of_tables())
      fail(loc_of(*fn, path), "factor", "", "factors are an array of tables", "[[factor]] (double brackets)");
    std::size_t product = 1;
    for (const auto& node : *arr) {
      Factor f = read_factor(st, *node.as_table(), path, dir);
      // The design's size is known before it is expanded: refused here, before any point exists.
      product *= f.levels.size();  // each factor <= kMaxPoints levels, so no overflow before the check
      if (product > kMaxPoints)
        fail(f.where, "factor", std::to_string(f.levels.size()) + " levels",
             fmt::format("with this {} factor the design has {} points, more than the {} a design may hold "
                         "(about 7 KB of memory each)", f.kind, product, kMaxPoints),
             fmt::format("at most {} points in all (the product of the factors' level counts): fewer levels, or "
                         "split the study", kMaxPoints));
      for (const auto& k : f.keys) {
        if (auto it = swept.find(k); it != swept.end())
          fail(f.where, k, "", "is already varied by the factor at " + it->second.str(),
               "vary each key in one factor (use a zip group for keys that vary together)");
        swept[k] = f.where;
      }
      st.factors.push_back(std::move(f));
    }
  }
  if (const auto* t = root["derive"].as_table()) read_derive(st, *t, path, swept);
  return st;
}

}  // namespace hca::sweep
