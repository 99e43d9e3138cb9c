#pragma once
// Arithmetic expressions of derived settings: "sample.width / 40",
// "loading.strain_rate * fluid.viscosity * solid.porosity * sample.width^2 / (4 * a_fluid)".
//
// Grammar: sum := term (('+'|'-') term)*; term := power (('*'|'/') power)*;
// power := unary ('^' power)?; unary := '-' unary | primary;
// primary := number | name | name '(' args ')' | '(' sum ')'.
// Names are scene keys (with dots) or study variables; functions: sqrt exp log log10 abs pow min max.
#include <functional>
#include <memory>
#include <set>
#include <string>

namespace hca::sweep {

class Expr {
 public:
  // Parses `text`; throws std::invalid_argument with a message naming the offending column.
  static Expr parse(const std::string& text);
  // Evaluates with `lookup(name)` for every name; exceptions from lookup propagate.
  double eval(const std::function<double(const std::string&)>& lookup) const;
  const std::set<std::string>& names() const { return names_; }
  const std::string& text() const { return text_; }

  struct Node;

 private:
  std::shared_ptr<const Node> root_;
  std::set<std::string> names_;
  std::string text_;
};

}  // namespace hca::sweep
