#pragma once
// Error type thrown by every hca::fit entry point on bad input or an impossible fit.
#include <stdexcept>
#include <string>

namespace hca::fit {

/// All user-facing failures of the fitter (bad law name, missing column, too few points, ...).
/// Derives from std::runtime_error so a caller can catch either.
class FitError : public std::runtime_error {
public:
    explicit FitError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace hca::fit
