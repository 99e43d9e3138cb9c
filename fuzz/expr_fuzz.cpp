// libFuzzer harness: the derive-expression parser (sweep/expr.*). The input is the expression
// text; a parsed expression is evaluated with every name set to 1.5 (and once more with 0, so
// that divisions by zero and log(0) are met). A bad expression must end in hca::sweep::ExprError;
// anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "sweep/expr.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const hca::sweep::Expr e = hca::sweep::Expr::parse(text);
    (void)e.eval([](const std::string&) { return 1.5; });
    (void)e.eval([](const std::string&) { return 0.0; });
    for (const auto& n : e.names())
      if (e.offset_of(n) > text.size()) __builtin_trap();
  } catch (const hca::sweep::ExprError& err) {
    if (err.offset > text.size()) __builtin_trap();  // the offset names a character of the text
  }
  return 0;
}
