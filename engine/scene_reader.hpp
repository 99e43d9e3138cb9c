#pragma once
// Reading a ParamSet into a Scene: each read fills the default when the key was not given and
// records the resolved value (the run record). Used by resolve_scene and by each protocol's
// resolver for its own keys. Reading a key that is not in the registry is a programming error.
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/material.hpp"
#include "engine/params.hpp"

namespace hca {

struct SceneReader {
  const ParamSet& set;
  nlohmann::json& out;

  double real(const std::string& key, double fallback) {
    return read<double>(key, fallback, ParamType::real);
  }
  std::int64_t integer(const std::string& key, std::int64_t fallback) {
    return read<std::int64_t>(key, fallback, ParamType::integer);
  }
  bool boolean(const std::string& key, bool fallback) {
    return read<bool>(key, fallback, ParamType::boolean);
  }
  std::string text(const std::string& key, const std::string& fallback) {
    return read<std::string>(key, fallback, ParamType::text);
  }
  // A real_list key: its numbers (recorded as a JSON array).
  std::vector<double> real_list(const std::string& key) {
    const ParamSpec* spec = find_param_spec(key);
    if (!spec || spec->type != ParamType::real_list)
      throw std::logic_error("scene reader: key '" + key + "' is not registered as a list");
    std::vector<double> v;
    if (const Param* p = set.find(key)) v = parse_real_list(std::get<std::string>(p->value));
    out[key] = v;
    return v;
  }
  bool given(const std::string& key) const { return set.has(key); }
  SourceLoc where(const std::string& key) const {
    if (const Param* p = set.find(key)) return p->where;
    return SourceLoc{set.file, 0, 0};
  }

 private:
  template <class T>
  T read(const std::string& key, T fallback, ParamType type) {
    const ParamSpec* spec = find_param_spec(key);
    if (!spec || spec->type != type)
      throw std::logic_error("scene reader: key '" + key + "' is not registered with this type");
    T v = fallback;
    if (const Param* p = set.find(key)) v = std::get<T>(p->value);
    out[key] = v;
    return v;
  }
};

// The material keys under `table.` ("solid", "interface"), with the given defaults for the keys not
// set; checks E, K (nu) and Ks.
Material read_material_table(SceneReader& g, const std::string& table, const Material& defaults);

}  // namespace hca
