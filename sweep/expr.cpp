// Derived-setting expressions (expr.hpp) parsed and evaluated by muParser, configured to the
// grammar the study files have always used: dotted names, no built-in constants, only the
// functions listed in expr.hpp, signs that bind tighter than ^, no optimizer (so results are the
// plain IEEE operations in the order written, without muParser's rewrites such as x^3 -> x*x*x).
#include "sweep/expr.hpp"

#include <muParser.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <mutex>

namespace hca::sweep {

struct Expr::Impl {
  mu::Parser parser;
  std::map<std::string, double> vars;  // muParser reads the values through these addresses
  std::vector<std::string> order;      // names as the parser met them
  std::mutex mutex;                    // eval writes vars; copies of an Expr share one Impl
};

namespace {

const char* const kNameChars =
    "0123456789_.abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ";
const char* const kFunctions = "sqrt exp log log10 abs pow min max";

bool name_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.';
}

double f_sqrt(double x) { return std::sqrt(x); }
double f_exp(double x) { return std::exp(x); }
double f_log(double x) { return std::log(x); }
double f_log10(double x) { return std::log10(x); }
double f_abs(double x) { return std::abs(x); }
double f_pow(double x, double y) { return std::pow(x, y); }
double f_min(double x, double y) { return std::min(x, y); }
double f_max(double x, double y) { return std::max(x, y); }
double f_neg(double x) { return -x; }
double f_plus(double x) { return x; }

double* new_var(const char* name, void* data) {
  auto* impl = static_cast<Expr::Impl*>(data);
  auto [it, fresh] = impl->vars.try_emplace(name, 1.0);
  if (fresh) impl->order.push_back(it->first);
  return &it->second;
}

[[noreturn]] void fail(const std::string& text, const std::string& what, std::size_t at) {
  at = std::min(at, text.size());
  throw ExprError(what + " at character " + std::to_string(at + 1) + " of \"" + text + "\"", at);
}

// 0-based start of the name that ends right before `at` (skipping blanks), or npos.
std::size_t name_before(const std::string& s, std::size_t at) {
  std::size_t j = std::min(at, s.size());
  while (j > 0 && std::isspace(static_cast<unsigned char>(s[j - 1]))) --j;
  std::size_t b = j;
  while (b > 0 && name_char(s[b - 1])) --b;
  if (b == j || !(std::isalpha(static_cast<unsigned char>(s[b])) || s[b] == '_'))
    return std::string::npos;
  return b;
}

// What muParser would accept beyond the study grammar: other operator characters (comparisons,
// logic, assignment, ?:) and comma-separated lists outside a function call.
void check_characters(const std::string& s) {
  std::vector<bool> call;  // one per open '(': is it a function call?
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (std::isspace(static_cast<unsigned char>(c)) || name_char(c)) continue;
    switch (c) {
      case '+': case '-': case '*': case '/': case '^': continue;
      case '(': call.push_back(name_before(s, i) != std::string::npos); continue;
      case ')': if (!call.empty()) call.pop_back(); continue;
      case ',': if (!call.empty() && call.back()) continue; break;
      default: break;
    }
    fail(s, std::string("unexpected '") + c + "'", i);
  }
}

[[noreturn]] void fail_parse(const std::string& text, const mu::ParserError& e) {
  const std::size_t pos = e.GetPos() < 0 ? text.size() : std::size_t(e.GetPos());
  const std::string tok = e.GetToken();
  switch (e.GetCode()) {
    case mu::ecUNEXPECTED_EOF:
    case mu::ecEMPTY_EXPRESSION: fail(text, "unexpected end of expression", text.size());
    case mu::ecMISSING_PARENS: fail(text, "expected ')'", text.size());
    case mu::ecUNEXPECTED_PARENS:
      if (tok == "(")
        if (const std::size_t b = name_before(text, pos); b != std::string::npos)
          fail(text,
               "unknown function '" + text.substr(b, pos - b) + "' (known: " + kFunctions + ")", b);
      break;
    case mu::ecTOO_MANY_PARAMS:
    case mu::ecTOO_FEW_PARAMS: {
      const bool two = tok == "pow" || tok == "min" || tok == "max";
      fail(text, tok + "() takes " + (two ? "2 arguments" : "1 argument"),
           text.rfind(tok, pos) == std::string::npos ? pos : text.rfind(tok, pos));
    }
    case mu::ecUNEXPECTED_OPERATOR:
      if (tok == "-" || tok == "+") {
        std::size_t j = std::min(pos, text.size());
        while (j > 0 && std::isspace(static_cast<unsigned char>(text[j - 1]))) --j;
        if (j > 0 && (text[j - 1] == '-' || text[j - 1] == '+'))
          fail(text, "two signs in a row (write -(-x), not --x)", pos);
      }
      break;
    default: break;
  }
  if (!tok.empty()) fail(text, "unexpected '" + tok + "'", pos);
  fail(text, e.GetMsg(), pos);
}

}  // namespace

Expr Expr::parse(const std::string& text) {
  Expr e;
  e.text_ = text;
  check_characters(text);
  e.impl_ = std::make_shared<Impl>();
  mu::Parser& p = e.impl_->parser;
  try {
    p.DefineNameChars(kNameChars);
    p.ClearConst();
    p.ClearFun();
    p.ClearInfixOprt();
    p.DefineInfixOprt("-", f_neg, mu::prPOW + 1, false);
    p.DefineInfixOprt("+", f_plus, mu::prPOW + 1, false);
    p.DefineFun("sqrt", f_sqrt, false);
    p.DefineFun("exp", f_exp, false);
    p.DefineFun("log", f_log, false);
    p.DefineFun("log10", f_log10, false);
    p.DefineFun("abs", f_abs, false);
    p.DefineFun("pow", f_pow, false);
    p.DefineFun("min", f_min, false);
    p.DefineFun("max", f_max, false);
    p.EnableOptimizer(false);
    p.SetVarFactory(new_var, e.impl_.get());
    p.SetExpr(text);
    p.Eval();  // muParser parses lazily: this reports syntax errors now
  } catch (const mu::ParserError& err) {
    fail_parse(text, err);
  }
  e.order_ = e.impl_->order;
  for (const auto& n : e.order_) {
    if (!(std::isalpha(static_cast<unsigned char>(n[0])) || n[0] == '_'))
      fail(text, "bad number '" + n + "'", e.offset_of(n));
    e.names_.insert(n);
  }
  return e;
}

double Expr::eval(const std::function<double(const std::string&)>& lookup) const {
  if (!impl_) return NAN;
  std::lock_guard<std::mutex> lock(impl_->mutex);
  for (const auto& n : order_) impl_->vars.at(n) = lookup(n);
  try {
    return impl_->parser.Eval();
  } catch (const mu::ParserError& err) {
    fail_parse(text_, err);
  }
}

std::size_t Expr::offset_of(const std::string& name) const {
  for (std::size_t at = text_.find(name); at != std::string::npos; at = text_.find(name, at + 1)) {
    const std::size_t end = at + name.size();
    if ((at == 0 || !name_char(text_[at - 1])) && (end == text_.size() || !name_char(text_[end])))
      return at;
  }
  return 0;
}

}  // namespace hca::sweep
