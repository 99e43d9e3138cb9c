// Recursive-descent parser and tree evaluator for derived-setting expressions (expr.hpp).
#include "sweep/expr.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace hca::sweep {

struct Expr::Node {
  enum Kind { number, name, neg, add, sub, mul, div, pow, call } kind = number;
  double value = 0;
  std::string id;
  std::vector<std::shared_ptr<const Node>> kids;
};

namespace {

using NodeP = std::shared_ptr<const Expr::Node>;

struct Parser {
  const std::string& s;
  std::size_t i = 0;
  std::set<std::string>& names;

  [[noreturn]] void fail(const std::string& what) const {
    throw std::invalid_argument(what + " at character " + std::to_string(i + 1) + " of \"" + s +
                                "\"");
  }
  void ws() {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  }
  bool eat(char c) {
    ws();
    if (i < s.size() && s[i] == c) {
      ++i;
      return true;
    }
    return false;
  }
  static NodeP make(Expr::Node::Kind k, std::vector<NodeP> kids, double v = 0, std::string id = {}) {
    auto n = std::make_shared<Expr::Node>();
    n->kind = k;
    n->kids = std::move(kids);
    n->value = v;
    n->id = std::move(id);
    return n;
  }
  NodeP sum() {
    NodeP a = term();
    while (true) {
      if (eat('+')) a = make(Expr::Node::add, {a, term()});
      else if (eat('-')) a = make(Expr::Node::sub, {a, term()});
      else return a;
    }
  }
  NodeP term() {
    NodeP a = power();
    while (true) {
      if (eat('*')) a = make(Expr::Node::mul, {a, power()});
      else if (eat('/')) a = make(Expr::Node::div, {a, power()});
      else return a;
    }
  }
  NodeP power() {
    NodeP a = unary();
    if (eat('^')) return make(Expr::Node::pow, {a, power()});
    return a;
  }
  NodeP unary() {
    if (eat('-')) return make(Expr::Node::neg, {unary()});
    if (eat('+')) return unary();
    return primary();
  }
  NodeP primary() {
    ws();
    if (i >= s.size()) fail("unexpected end of expression");
    const char c = s[i];
    if (c == '(') {
      ++i;
      NodeP a = sum();
      if (!eat(')')) fail("expected ')'");
      return a;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
      double v = 0;
      auto [p, ec] = std::from_chars(s.data() + i, s.data() + s.size(), v);
      if (ec != std::errc()) fail("bad number");
      i = std::size_t(p - s.data());
      return make(Expr::Node::number, {}, v);
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      std::size_t j = i;
      while (j < s.size() && (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '_' ||
                              s[j] == '.'))
        ++j;
      std::string id = s.substr(i, j - i);
      i = j;
      if (eat('(')) {
        static const std::set<std::string> fns{"sqrt", "exp", "log", "log10", "abs",
                                               "pow",  "min", "max"};
        if (!fns.count(id)) fail("unknown function '" + id + "' (known: sqrt exp log log10 abs pow min max)");
        std::vector<NodeP> args;
        if (!eat(')')) {
          do args.push_back(sum());
          while (eat(','));
          if (!eat(')')) fail("expected ')' or ','");
        }
        const std::size_t want = (id == "pow" || id == "min" || id == "max") ? 2 : 1;
        if (args.size() != want)
          fail(id + "() takes " + std::to_string(want) + " argument" + (want > 1 ? "s" : ""));
        return make(Expr::Node::call, std::move(args), 0, id);
      }
      names.insert(id);
      return make(Expr::Node::name, {}, 0, id);
    }
    fail(std::string("unexpected '") + c + "'");
  }
};

double eval_node(const Expr::Node& n, const std::function<double(const std::string&)>& look) {
  auto k = [&](std::size_t j) { return eval_node(*n.kids[j], look); };
  switch (n.kind) {
    case Expr::Node::number: return n.value;
    case Expr::Node::name: return look(n.id);
    case Expr::Node::neg: return -k(0);
    case Expr::Node::add: return k(0) + k(1);
    case Expr::Node::sub: return k(0) - k(1);
    case Expr::Node::mul: return k(0) * k(1);
    case Expr::Node::div: return k(0) / k(1);
    case Expr::Node::pow: return std::pow(k(0), k(1));
    case Expr::Node::call: {
      const std::string& f = n.id;
      if (f == "sqrt") return std::sqrt(k(0));
      if (f == "exp") return std::exp(k(0));
      if (f == "log") return std::log(k(0));
      if (f == "log10") return std::log10(k(0));
      if (f == "abs") return std::abs(k(0));
      if (f == "pow") return std::pow(k(0), k(1));
      if (f == "min") return std::min(k(0), k(1));
      if (f == "max") return std::max(k(0), k(1));
    }
  }
  return NAN;
}

}  // namespace

Expr Expr::parse(const std::string& text) {
  Expr e;
  e.text_ = text;
  Parser p{text, 0, e.names_};
  e.root_ = p.sum();
  p.ws();
  if (p.i != text.size()) p.fail("unexpected trailing text");
  return e;
}

double Expr::eval(const std::function<double(const std::string&)>& lookup) const {
  return eval_node(*root_, lookup);
}

}  // namespace hca::sweep
