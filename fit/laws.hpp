#pragma once
// The strength laws of the paper (model.md sec. 8), each a small struct with its formula beside it.
// x and y are SI (Pa); every law also knows its default columns, data-derived bounds and a start guess.
#include <string>
#include <vector>

#include "fit/solver.hpp"

namespace hca::fit {

/// eq. 13:  sigma = sigma_min + (sigma_max - sigma_min) / (1 + (X / x0)^p)
/// X = A_fluid (or A_fluid C_solid); sigma_max is the X -> 0 (drained/dry) level, sigma_min the X -> inf one.
/// x0 is fitted in log10 space (it spans decades).
struct Logistic {
    static double eval(double x, const double* th);  // th = {sigma_min, sigma_max, x0, p}
    static std::vector<ParamSpec> specs(const std::vector<double>& x, const std::vector<double>& y);
};

/// eq. 14:  tau_c = tau0 (1 + sigma_N / sigma_n0)^q      (plastic branch of Fig. 4; q ~ 0.55)
/// sigma_n0 is fitted in log10 space.
struct Dilatancy {
    static double eval(double x, const double* th);  // th = {tau0, sigma_n0, q}
    static std::vector<ParamSpec> specs(const std::vector<double>& x, const std::vector<double>& y);
};

/// eq. 14, the other reading of the garbled seed (model.md sec. 8):  tau_c = tau0 [1 + (sigma_N / sigma_n0)^q]
/// (tau0 is the sigma_N -> 0 strength; the power of sigma_N alone instead of 1 + sigma_N / sigma_n0).
struct DilatancySum {
    static double eval(double x, const double* th);  // th = {tau0, sigma_n0, q}
    static std::vector<ParamSpec> specs(const std::vector<double>& x, const std::vector<double>& y);
};

/// eq. 15:  tau_c = tau0 + tau1 / (1 + (c1 A')^(-p)) + tau2 exp(-c2 A')
/// limits: A' -> inf gives tau0 + tau1, A' -> 0 gives tau0 + tau2. c1, c2 [1/Pa] in log10 space.
/// The one definition of eq. 15: the fit (`shear`) and eq15_interior_minimum (fit/eq15.cpp) call it.
struct Shear {
    static double eval(double x, const double* th);  // th = {tau0, tau1, tau2, c1, c2, p}
    static std::vector<ParamSpec> specs(const std::vector<double>& x, const std::vector<double>& y);
};

/// Type-erased description of one law, for the registry.
struct LawInfo {
    std::string name;
    std::string formula;      ///< human-readable formula
    std::string x_column;     ///< default x column
    std::string y_column;     ///< default y column
    std::string x_label;      ///< axis label with unit
    std::string y_label;
    bool positive_x;          ///< x must be > 0 (log or negative power of x)
    double (*eval)(double x, const double* theta);
    std::vector<ParamSpec> (*specs)(const std::vector<double>& x, const std::vector<double>& y);
};

/// The curve-fit laws (logistic, dilatancy, dilatancy_sum, shear).
const std::vector<LawInfo>& laws();
/// Every name accepted by fit: the laws plus "collapse".
std::vector<std::string> known_law_names();
/// Look a law up; throws FitError "unknown law 'x'; known laws: ...".
const LawInfo& find_law(const std::string& name);

}  // namespace hca::fit
