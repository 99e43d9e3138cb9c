#include "fit/fit_cli.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "fit/c_solid_form.hpp"
#include "fit/collapse.hpp"
#include "fit/error.hpp"
#include "fit/fit_law.hpp"
#include "fit/laws.hpp"
#include "fit/plot.hpp"
#include "fit/report.hpp"

namespace hca::fit {
namespace {

double parse_double(const std::string& s, const std::string& what) {
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size()) throw FitError(fmt::format("{}: '{}' is not a number", what, s));
    return v;
}

struct Args {
    std::string data, study, db, law, x, y, sigma, json_out, residuals_out, normalize = "auto";
    std::vector<std::string> fix, bound;
    int bootstrap = 0, starts = 6, folds = 5;
    std::uint64_t seed = 1;
    bool drop = false, include_outside = false;
    // plot
    std::string fit_json, series, out, title, x_label, y_label, series_label;
    std::vector<std::string> hlines;
};

// "fit-<law>", plus "-<y>" and "-vs-<x>" where they are not the law's defaults, and "-fixed-<names>"
// when parameters are fixed (so such a fit does not overwrite the free one): the name of a study's
// fit JSON and plot (CliHooks::output_prefix, record_fit's selection "name").
std::string fit_name(const Args& a) {
    std::string dx = "a_fluid_Pa", dy = "strength_Pa";
    if (a.law != "collapse" && a.law != "c_solid") {
        try {
            dx = find_law(a.law).x_column;
            dy = find_law(a.law).y_column;
        } catch (const FitError&) {
        }
    }
    std::string n = "fit-" + a.law;
    if (!a.y.empty() && a.y != dy) n += "-" + a.y;
    if (!a.x.empty() && a.x != dx) n += "-vs-" + a.x;
    if (!a.fix.empty()) {
        n += "-fixed";
        for (const auto& f : a.fix) n += "-" + parse_fix(f).first;
    }
    return n;
}

// What `hca fit STUDY` hands to CliHooks::record_fit besides the fit JSON.
nlohmann::json selection_of(const Args& a, const Table& t) {
    nlohmann::json fix = nlohmann::json::object(), bound = nlohmann::json::object();
    for (const auto& f : a.fix) fix[parse_fix(f).first] = parse_fix(f).second;
    for (const auto& b : a.bound) {
        const auto [name, lohi] = parse_bound(b);
        bound[name] = {lohi.first, lohi.second};
    }
    nlohmann::json j = {{"law", a.law},       {"x", a.x},          {"y", a.y},
                        {"sigma", a.sigma},   {"fix", fix},        {"bound", bound},
                        {"seed", a.seed},     {"starts", a.starts}, {"bootstrap", a.bootstrap},
                        {"drop_nonfinite", a.drop}, {"table_rows", t.rows.size()}, {"source", t.source},
                        {"name", fit_name(a)}};
    if (a.law == "collapse" || a.law == "c_solid") j["normalize"] = a.normalize;
    if (a.law == "c_solid") j["folds"] = a.folds;
    return j;
}

// The laws a command accepts: every row of the law table (laws()), then the fitters of their own
// (collapse: `fit` and `plot`; c_solid: `fit` only).
std::vector<std::string> accepted_laws(bool plot) {
    std::vector<std::string> n;
    for (const auto& l : laws()) n.push_back(l.name);
    n.emplace_back("collapse");
    if (!plot) n.emplace_back("c_solid");
    return n;
}

void check_law(const Args& a, bool plot) {
    const auto n = accepted_laws(plot);
    if (std::find(n.begin(), n.end(), a.law) == n.end())
        throw FitError(fmt::format("--law '{}' is not a law `hca {}` knows (allowed: {})", a.law, plot ? "plot" : "fit",
                                   fmt::join(n, ", ")));
}

// What STUDY stands for in the hooks: --db when given (that store), else the study file.
const std::string& source_of(const Args& a) { return a.db.empty() ? a.study : a.db; }

Table load(const Args& a, const CliHooks& h) {
    if (!a.data.empty() && !source_of(a).empty()) throw FitError("give either --data or STUDY (or --db), not both");
    if (!a.data.empty()) return read_csv(a.data);
    if (!source_of(a).empty() && h.load_study) {
        Table t = h.load_study(source_of(a));
        t.keep_outside_validity = a.include_outside;
        return t;
    }
    throw FitError(h.load_study ? "no input: give STUDY.toml, --db STORE or --data FILE.csv"
                                : "no input: give --data FILE.csv");
}

FitOptions fit_options(const Args& a) {
    FitOptions o;
    o.x_column = a.x;
    o.y_column = a.y;
    o.sigma_column = a.sigma;
    for (const auto& f : a.fix) o.fixed.insert(parse_fix(f));
    for (const auto& b : a.bound) o.bounds.insert(parse_bound(b));
    o.n_random_starts = a.starts;
    o.seed = a.seed;
    o.bootstrap = a.bootstrap;
    o.bootstrap_seed = a.seed;
    o.drop_nonfinite = a.drop;
    return o;
}

CollapseOptions collapse_options(const Args& a) {
    CollapseOptions o;
    if (!a.y.empty()) o.y_column = a.y;
    o.normalize = a.normalize;
    o.n_random_starts = a.starts;
    o.seed = a.seed;
    o.drop_nonfinite = a.drop;
    if (!a.fix.empty() || !a.bound.empty() || !a.x.empty() || !a.sigma.empty() || a.bootstrap > 0)
        throw FitError("--fix, --bound, --x, --sigma and --bootstrap do not apply to law 'collapse'");
    return o;
}

CSolidFormOptions c_solid_options(const Args& a) {
    CSolidFormOptions o;
    if (!a.y.empty()) o.y_column = a.y;
    o.normalize = a.normalize == "auto" ? "eq11" : a.normalize;
    o.folds = a.folds;
    o.n_random_starts = std::min(a.starts, 4);
    o.seed = a.seed;
    o.drop_nonfinite = a.drop;
    if (!a.fix.empty() || !a.bound.empty() || !a.x.empty() || !a.sigma.empty() || a.bootstrap > 0)
        throw FitError("--fix, --bound, --x, --sigma and --bootstrap do not apply to law 'c_solid'");
    return o;
}

void write_json(const std::string& path, const nlohmann::json& j) {
    if (path == "-") {
        std::cout << j.dump(2) << '\n';
        return;
    }
    std::ofstream out(path);
    if (!out) throw FitError(fmt::format("{}: cannot write file", path));
    out << j.dump(2) << '\n';
}

// The human-readable table goes to stdout, unless `--json -` puts the JSON there (stdout then
// holds JSON only, so `hca fit ... --json - | jq` works).
std::ostream& table_stream(const Args& a) { return a.json_out == "-" ? std::cerr : std::cout; }

void write_residuals(const std::string& path, const FitResult& r) {
    std::vector<double> row;
    for (std::size_t i = 0; i < r.x.size(); ++i) row.push_back(static_cast<double>(i < r.rows.size() ? r.rows[i] : i));
    write_csv(path, {"row", "x", "y", "y_fit", "residual"}, {row, r.x, r.y, r.yfit, r.residuals});
}

void add_common(CLI::App* s, Args& a, const CliHooks& h, bool plot) {
    s->add_option("--data", a.data, "CSV table of runs (header line with column names)");
    if (h.load_study) {
        s->add_option("study", a.study, "study file whose runs are read from the store");
        s->add_option("--db", a.db, "results store to read (default: the study's results/<name>/study.sqlite)");
        s->add_flag("--include-outside-validity", a.include_outside,
                    "keep the values beyond the model's measured validity (left out by default, and counted)");
    }
    s->add_option("--law", a.law, fmt::format("law: {}", fmt::join(accepted_laws(plot), ", ")))->required();
    s->add_option("--x", a.x, "x column (default: logistic a_fluid_Pa, dilatancy loading.normal_stress, shear "
                              "a_fluid_shear_Pa)");
    s->add_option("--y", a.y, "y column (default strength_Pa)");
    s->add_option("--fix", a.fix, "fix a parameter: name=value (repeatable)");
    s->add_option("--bound", a.bound, "bound a parameter: name=lo:hi (repeatable)");
    s->add_option("--seed", a.seed, "seed of the random starts and of the bootstrap (default 1)");
    s->add_option("--starts", a.starts, "number of random starts besides DIRECT-L and the guess (default 6)");
    s->add_option("--normalize", a.normalize,
                  "collapse: auto, none or eq11 (default auto); c_solid: eq11 (auto) or plateaus");
    s->add_option("--folds", a.folds, "c_solid only: cross-validation folds over materials (default 5)");
    s->add_flag("--drop-nonfinite", a.drop, "drop rows with missing/invalid values instead of failing");
}

template <class F>
void guarded(const char* cmd, F&& f) {
    try {
        f();
    } catch (const CLI::Error&) {
        throw;
    } catch (const std::exception& e) {
        std::cerr << "hca " << cmd << ": error: " << e.what() << '\n';
        throw CLI::RuntimeError(2);
    }
}

}  // namespace

std::pair<std::string, double> parse_fix(const std::string& s) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0) throw FitError(fmt::format("--fix '{}': expected name=value", s));
    return {s.substr(0, eq), parse_double(s.substr(eq + 1), fmt::format("--fix {}", s))};
}

std::pair<std::string, std::pair<double, double>> parse_bound(const std::string& s) {
    const auto eq = s.find('=');
    const auto colon = s.find(':', eq == std::string::npos ? 0 : eq);
    if (eq == std::string::npos || eq == 0 || colon == std::string::npos)
        throw FitError(fmt::format("--bound '{}': expected name=lo:hi", s));
    const std::string what = fmt::format("--bound {}", s);
    return {s.substr(0, eq),
            {parse_double(s.substr(eq + 1, colon - eq - 1), what), parse_double(s.substr(colon + 1), what)}};
}

void add_cli(CLI::App& app, const CliHooks& hooks) {
    auto fa = std::make_shared<Args>();
    CLI::App* fit = app.add_subcommand("fit", "fit a strength law (eqs. 13-15) or the collapse of eq. 12 to a table");
    add_common(fit, *fa, hooks, false);
    fit->add_option("--sigma", fa->sigma, "column of per-point standard deviations (default: unweighted)");
    fit->add_option("--bootstrap", fa->bootstrap, "number of case-resampling bootstrap refits (default 0)");
    fit->add_option("--json", fa->json_out, "write the result as JSON ('-' = stdout)");
    fit->add_option("--residuals", fa->residuals_out, "write row, x, y, y_fit, residual as CSV");
    fit->callback([fa, hooks] {
        guarded("fit", [&] {
            check_law(*fa, false);
            const Table t = load(*fa, hooks);
            if (fa->law == "c_solid") {
                const CSolidFormResult r = rank_c_solid_forms(t, c_solid_options(*fa));
                table_stream(*fa) << format_table(r);
                if (!fa->json_out.empty()) write_json(fa->json_out, to_json(r));
                if (!source_of(*fa).empty() && hooks.record_fit) hooks.record_fit(source_of(*fa), to_json(r), selection_of(*fa, t));
                return;
            }
            if (fa->law == "collapse") {
                const CollapseResult r = collapse(t, collapse_options(*fa));
                table_stream(*fa) << format_table(r);
                if (!fa->json_out.empty()) write_json(fa->json_out, to_json(r));
                if (!fa->residuals_out.empty()) write_residuals(fa->residuals_out, r.candidates.front().fit);
                if (!source_of(*fa).empty() && hooks.record_fit) hooks.record_fit(source_of(*fa), to_json(r), selection_of(*fa, t));
                return;
            }
            const FitResult r = fit_law(fa->law, t, fit_options(*fa));
            table_stream(*fa) << format_table(r);
            if (!fa->json_out.empty()) write_json(fa->json_out, to_json(r));
            if (!fa->residuals_out.empty()) write_residuals(fa->residuals_out, r);
            if (!source_of(*fa).empty() && hooks.record_fit) hooks.record_fit(source_of(*fa), to_json(r), selection_of(*fa, t));
        });
    });

    auto pa = std::make_shared<Args>();
    CLI::App* plot = app.add_subcommand("plot", "plot data and a fitted law to PREFIX.png and PREFIX.svg");
    add_common(plot, *pa, hooks, true);
    plot->add_option("--fit", pa->fit_json, "use the parameters of this fit JSON instead of fitting");
    plot->add_option("--series", pa->series, "one colour per distinct value of this column (e.g. loading.strain_rate)");
    plot->add_option("--out", pa->out, "output prefix (default fit_<law>; for a STUDY: results/<study>/fit-<law>[-<y>])");
    plot->add_option("--title", pa->title, "title above the plot (default: the law's formula)");
    plot->add_option("--x-label", pa->x_label, "x axis label (default: the law's, e.g. 'A_fluid [Pa]')");
    plot->add_option("--y-label", pa->y_label, "y axis label; a label with '[Pa]' is shown in MPa (default: the law's)");
    plot->add_option("--series-label", pa->series_label, "legend name of the --series column (default: the column)");
    plot->add_option("--hline", pa->hlines, "reference level VALUE=LABEL in y units, drawn dashed (repeatable)");
    plot->callback([pa, hooks] {
        guarded("plot", [&] {
            check_law(*pa, true);
            const Table t = load(*pa, hooks);
            PlotOptions po;
            po.series_column = pa->series;
            po.title = pa->title;
            const std::string name = fit_name(*pa);
            po.out_prefix = !pa->out.empty()                              ? pa->out
                            : !source_of(*pa).empty() && hooks.output_prefix ? hooks.output_prefix(source_of(*pa), name)
                                                                          : "fit_" + pa->law;
            // labels given on the command line replace the law's; the series gets its legend name
            auto relabel = [&](FitResult& fr) {
                if (!pa->x_label.empty()) fr.x_label = pa->x_label;
                if (!pa->y_label.empty()) fr.y_label = pa->y_label;
            };
            auto render = [&](nlohmann::json spec) {
                if (!pa->series_label.empty() && spec.contains("series_label")) spec["series_label"] = pa->series_label;
                for (const auto& h : pa->hlines) {
                    const auto eq = h.find('=');
                    const std::string v = h.substr(0, eq);
                    spec["hlines"].push_back({{"y", parse_double(v, fmt::format("--hline {}", h))},
                                              {"label", eq == std::string::npos ? v : h.substr(eq + 1)}});
                }
                render_plot(spec, po);
            };
            if (pa->law == "collapse") {
                if (!pa->fit_json.empty())
                    std::cerr << "hca plot: note: --fit is ignored for law 'collapse' (the collapse is recomputed)\n";
                CollapseResult r = collapse(t, collapse_options(*pa));
                relabel(r.candidates.front().fit);
                render(plot_spec(r, t, po));
            } else if (!pa->fit_json.empty()) {
                std::ifstream in(pa->fit_json);
                if (!in) throw FitError(fmt::format("{}: cannot open file", pa->fit_json));
                nlohmann::json j;
                try {
                    in >> j;
                } catch (const nlohmann::json::exception& e) {
                    throw FitError(fmt::format("{}: not valid JSON: {}", pa->fit_json, e.what()));
                }
                FitResult r = result_from_json(j);
                if (r.law != pa->law)
                    throw FitError(fmt::format("{} holds law '{}', not '{}'", pa->fit_json, r.law, pa->law));
                const LawInfo& law = find_law(r.law);
                std::string xc = pa->x, yc = pa->y;
                if (xc.empty()) xc = j.contains("columns") ? j["columns"].value("x", law.x_column) : law.x_column;
                if (yc.empty()) yc = j.contains("columns") ? j["columns"].value("y", law.y_column) : law.y_column;
                const auto xa = t.column(xc), ya = t.column(yc);
                for (std::size_t i = 0; i < xa.size(); ++i)
                    if (std::isfinite(xa[i]) && std::isfinite(ya[i]) && (!law.positive_x || xa[i] > 0.0)) {
                        r.x.push_back(xa[i]);
                        r.y.push_back(ya[i]);
                        r.rows.push_back(i);
                    }
                r.x_column = xc;
                r.y_column = yc;
                r.x_label = xc == law.x_column ? law.x_label : xc;
                r.y_label = yc == law.y_column ? law.y_label : yc;
                for (auto& p : r.params)
                    for (const auto& s : law.specs({1.0, 2.0}, {1.0, 2.0}))
                        if (s.name == p.name) p.unit = s.unit;
                relabel(r);
                render(plot_spec(r, t, po));
            } else {
                FitResult r = fit_law(pa->law, t, fit_options(*pa));
                relabel(r);
                render(plot_spec(r, t, po));
            }
            std::cout << "wrote " << po.out_prefix << ".png and " << po.out_prefix << ".svg\n";
        });
    });
}

}  // namespace hca::fit
