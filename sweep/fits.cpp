// The `fits` table: strength-law fits made from a study's runs (see sweep/fits.hpp).
#include "sweep/fits.hpp"

#include <stdexcept>

namespace hca::sweep {

namespace {

bool has_fits_table(Store& store) {
  Stmt s(store.db(), "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = 'fits'");
  return s.step();
}

}  // namespace

std::int64_t add_fit(Store& store, FitRecord r) {
  if (!has_fits_table(store))
    throw std::runtime_error("results store " + store.path() + " has no fits table (open it for writing to migrate)");
  if (r.created_at.empty()) r.created_at = now_utc();
  if (r.design_hash.empty()) {
    if (const auto st = store.study()) r.design_hash = st->design_hash;
  }
  std::int64_t id = 0;
  store.transaction([&] {
    Stmt s(store.db(), R"(INSERT INTO fits (created_at, law, x_column, y_column, sigma_column, selection,
                            parameters, quality, constrained, warnings, n_points, design_hash, code_version,
                            json_file, result)
                          VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15))");
    s.bind(1, r.created_at).bind(2, r.law).bind(3, r.x_column).bind(4, r.y_column).bind(5, r.sigma_column)
        .bind(6, r.selection.dump()).bind(7, r.parameters.dump()).bind(8, r.quality.dump())
        .bind(9, std::int64_t(r.constrained ? 1 : 0)).bind(10, r.warnings.dump()).bind(11, r.n_points)
        .bind(12, r.design_hash).bind(13, r.code_version);
    if (r.json_file.empty()) s.bind_null(14);
    else s.bind(14, r.json_file);
    s.bind(15, r.result.dump());
    s.run();
    id = sqlite3_last_insert_rowid(store.db());
  });
  return id;
}

std::vector<FitRecord> list_fits(Store& store) {
  std::vector<FitRecord> out;
  if (!has_fits_table(store)) return out;  // a version-1 store: no fits yet
  Stmt s(store.db(), R"(SELECT id, created_at, law, x_column, y_column, sigma_column, selection, parameters,
                          quality, constrained, warnings, n_points, design_hash, code_version, json_file, result
                        FROM fits ORDER BY id)");
  auto js = [&](int c) { return nlohmann::json::parse(s.text(c)); };
  while (s.step()) {
    FitRecord r;
    r.id = s.integer(0);
    r.created_at = s.text(1);
    r.law = s.text(2);
    r.x_column = s.text(3);
    r.y_column = s.text(4);
    r.sigma_column = s.text(5);
    r.selection = js(6);
    r.parameters = js(7);
    r.quality = js(8);
    r.constrained = s.integer(9) != 0;
    r.warnings = js(10);
    r.n_points = s.integer(11);
    r.design_hash = s.text(12);
    r.code_version = s.text(13);
    r.json_file = s.is_null(14) ? "" : s.text(14);
    r.result = js(15);
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace hca::sweep
