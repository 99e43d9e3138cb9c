#pragma once
// Plot of data + fitted law: builds a plot specification (JSON) and renders it with
// scripts/plot_fit.py (matplotlib, Agg) into PREFIX.png and PREFIX.svg.
#include <string>

#include <nlohmann/json.hpp>

#include "fit/collapse.hpp"
#include "fit/fit_law.hpp"
#include "fit/table.hpp"

namespace hca::fit {

struct PlotOptions {
    std::string series_column;  ///< one colour per distinct value of this column (empty = one series)
    std::string out_prefix = "fit";
    std::string script;         ///< empty = $HCA_PLOT_SCRIPT, else script_path("plot_fit.py")
    std::string title;
};

/// Points (fit.x, fit.y, series from table rows fit.rows), the law's curve on a grid, residuals and
/// a legend of parameters with errors. Log x when x > 0 spans more than 1.5 decades.
nlohmann::json plot_spec(const FitResult& fit, const Table& table, const PlotOptions& options);

/// Plot of the best collapse candidate (x = A_fluid C_solid).
nlohmann::json plot_spec(const CollapseResult& result, const Table& table, const PlotOptions& options);

/// Write PREFIX.plot.json and run the script; throws FitError if python fails.
void render_plot(const nlohmann::json& spec, const PlotOptions& options);

/// $HCA_PYTHON, else the first of python3, /usr/bin/python3 that can import matplotlib; throws FitError.
std::string python_with_matplotlib();

/// Where hca's plotting scripts are: `$HCA_SCRIPTS_DIR/name` when that variable is set and not
/// empty, else `HCA_SOURCE_DIR/scripts/name` (the checkout hca was built from). Every command that
/// runs a script (plot, report, calibrate) finds it here, so a copy of scripts/ can stand in for a
/// checkout that the running user cannot read.
std::string script_path(const std::string& name);

/// Script location used by render_plot: options.script, else `$HCA_PLOT_SCRIPT`, else
/// script_path("plot_fit.py").
std::string plot_script_path(const PlotOptions& options);

}  // namespace hca::fit
