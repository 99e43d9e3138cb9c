#pragma once
// Arithmetic expressions of derived settings: "sample.width / 40",
// "loading.strain_rate * fluid.viscosity * solid.porosity * sample.width^2 / (4 * a_fluid)".
//
// Parsed and evaluated by muParser (expr.cpp), restricted to: numbers, names, + - * / ^ ( ) and
// the functions sqrt exp log log10 abs pow min max (log is the natural logarithm; min, max and
// pow take two arguments). ^ binds tighter than * and /, is right-associative (2^3^2 = 512),
// and a leading sign binds tighter than ^ (-2^2 = 4, 2^-1 = 0.5). Names are scene keys (with
// dots) or study variables: a letter or '_', then letters, digits, '_' and '.'.
#include <cstddef>
#include <functional>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace hca::sweep {

// A bad expression: what() reads "<problem> at character N of "<text>"" (N 1-based); `offset`
// is that character, 0-based (text.size() for "unexpected end of expression").
class ExprError : public std::invalid_argument {
 public:
  ExprError(const std::string& what, std::size_t at)
      : std::invalid_argument(what), offset(at) {}
  std::size_t offset;
};

class Expr {
 public:
  // Parses `text`; throws ExprError (a std::invalid_argument) naming the offending character.
  static Expr parse(const std::string& text);
  // Evaluates with `lookup(name)` for every name (in order of first use); exceptions from lookup
  // propagate. A default-constructed Expr evaluates to NaN.
  double eval(const std::function<double(const std::string&)>& lookup) const;
  const std::set<std::string>& names() const { return names_; }
  const std::string& text() const { return text_; }
  // 0-based character of the first use of `name` in text() (0 if it is not used).
  std::size_t offset_of(const std::string& name) const;

  struct Impl;

 private:
  std::shared_ptr<Impl> impl_;
  std::set<std::string> names_;
  std::vector<std::string> order_;  // names in order of first use
  std::string text_;
};

}  // namespace hca::sweep
