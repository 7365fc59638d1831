#include "dobcsim/sweep/expression.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace dobcsim::sweep {

struct Expression::Node {
  enum class Kind { Number, Variable, Negate, Add, Subtract, Multiply, Divide, Power, Call } kind = Kind::Number;
  double number = 0.0;
  std::string name;  // a variable's or a function's
  std::shared_ptr<const Node> a, b;
};

namespace {
using Node = Expression::Node;
using NodePtr = std::shared_ptr<const Node>;

constexpr const char* kFunctions[] = {"sin", "cos", "tan", "exp", "log", "sqrt", "abs"};

bool is_function(const std::string& name) {
  for (const char* f : kFunctions) {
    if (name == f) return true;
  }
  return false;
}

NodePtr make(Node::Kind kind, NodePtr a = nullptr, NodePtr b = nullptr) {
  auto n = std::make_shared<Node>();
  n->kind = kind;
  n->a = std::move(a);
  n->b = std::move(b);
  return n;
}

class Parser {
 public:
  Parser(const std::string& text, std::vector<std::string>& variables) : s_(text), variables_(variables) {}

  NodePtr parse() {
    auto n = expression();
    skip();
    if (i_ != s_.size()) fail("'" + s_.substr(i_, 1) + "'", "an operator (+ - * / ^) or the end");
    return n;
  }

 private:
  [[noreturn]] void fail(const std::string& found, const std::string& expected) const {
    throw std::invalid_argument("at column " + std::to_string(i_ + 1) + " of '" + s_ + "': found " + found + ", expected " + expected);
  }
  void skip() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool take(char c) {
    skip();
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  std::string found() const { return i_ < s_.size() ? "'" + s_.substr(i_, 1) + "'" : std::string("the end"); }

  NodePtr expression() {
    auto n = term();
    for (;;) {
      if (take('+')) n = make(Node::Kind::Add, n, term());
      else if (take('-')) n = make(Node::Kind::Subtract, n, term());
      else return n;
    }
  }
  NodePtr term() {
    auto n = unary();
    for (;;) {
      if (take('*')) n = make(Node::Kind::Multiply, n, unary());
      else if (take('/')) n = make(Node::Kind::Divide, n, unary());
      else return n;
    }
  }
  NodePtr unary() {
    if (take('-')) return make(Node::Kind::Negate, unary());
    if (take('+')) return unary();
    return power();
  }
  NodePtr power() {
    auto n = primary();
    if (take('^')) return make(Node::Kind::Power, n, unary());
    return n;
  }
  NodePtr primary() {
    skip();
    if (take('(')) {
      auto n = expression();
      if (!take(')')) fail(found(), "')'");
      return n;
    }
    if (i_ < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[i_])) || s_[i_] == '.')) {
      const char* begin = s_.c_str() + i_;
      char* end = nullptr;
      const double v = std::strtod(begin, &end);
      if (end == begin) fail(found(), "a number");
      i_ += static_cast<std::size_t>(end - begin);
      auto n = std::make_shared<Node>();
      n->number = v;
      return n;
    }
    if (i_ < s_.size() && (std::isalpha(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_')) {
      const auto start = i_;
      while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_')) ++i_;
      const std::string name = s_.substr(start, i_ - start);
      if (is_function(name)) {
        if (!take('(')) fail(found(), "'(' after the function " + name);
        auto n = make(Node::Kind::Call, expression());
        if (!take(')')) fail(found(), "')' closing " + name + "(");
        std::const_pointer_cast<Node>(n)->name = name;
        return n;
      }
      auto n = std::make_shared<Node>();
      if (name == "pi") {
        n->number = M_PI;
        return n;
      }
      n->kind = Node::Kind::Variable;
      n->name = name;
      bool known = false;
      for (const auto& v : variables_) known = known || v == name;
      if (!known) variables_.push_back(name);
      return n;
    }
    fail(found(), "a number, a variable, a function (sin cos tan exp log sqrt abs) or '('");
  }

  const std::string& s_;
  std::vector<std::string>& variables_;
  std::size_t i_ = 0;
};

double eval(const Node& n, const std::function<std::optional<double>(std::string_view)>& value_of) {
  switch (n.kind) {
    case Node::Kind::Number: return n.number;
    case Node::Kind::Variable: {
      const auto v = value_of(n.name);
      if (!v) throw std::invalid_argument("unknown variable '" + n.name + "'");
      return *v;
    }
    case Node::Kind::Negate: return -eval(*n.a, value_of);
    case Node::Kind::Add: return eval(*n.a, value_of) + eval(*n.b, value_of);
    case Node::Kind::Subtract: return eval(*n.a, value_of) - eval(*n.b, value_of);
    case Node::Kind::Multiply: return eval(*n.a, value_of) * eval(*n.b, value_of);
    case Node::Kind::Divide: return eval(*n.a, value_of) / eval(*n.b, value_of);
    case Node::Kind::Power: return std::pow(eval(*n.a, value_of), eval(*n.b, value_of));
    case Node::Kind::Call: {
      const double x = eval(*n.a, value_of);
      if (n.name == "sin") return std::sin(x);
      if (n.name == "cos") return std::cos(x);
      if (n.name == "tan") return std::tan(x);
      if (n.name == "exp") return std::exp(x);
      if (n.name == "log") return std::log(x);
      if (n.name == "sqrt") return std::sqrt(x);
      return std::abs(x);
    }
  }
  return 0.0;
}
}  // namespace

Expression Expression::parse(const std::string& text) {
  Expression e;
  e.text_ = text;
  Parser p(e.text_, e.variables_);
  e.root_ = p.parse();
  return e;
}

double Expression::evaluate(const std::function<std::optional<double>(std::string_view)>& value_of) const {
  if (!root_) throw std::invalid_argument("an empty expression");
  return eval(*root_, value_of);
}

}  // namespace dobcsim::sweep
