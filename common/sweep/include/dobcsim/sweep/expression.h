#pragma once
// A sweep's derived values: an arithmetic expression of the sweep's own variables, e.g. the frequency ω of the
// exosystem W = [[0, ω], [−ω, 0]] varied once and written into two entries (`set:` in docs/sweeps.md):
//
//   expression := term (('+' | '-') term)*
//   term       := unary (('*' | '/') unary)*
//   unary      := ('-' | '+') unary | power
//   power      := primary ('^' unary)?              (right-associative: 2^3^2 = 2^9; -2^2 = -4)
//   primary    := number | name | name '(' expression ')' | '(' expression ')'
//
// Names: the variables of the sweep and the constant `pi`; functions: sin, cos, tan, exp, log (natural), sqrt, abs.
// Evaluation is IEEE double arithmetic in the order written (no rewriting), so the same expression and values give
// the same bits everywhere.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dobcsim::sweep {

class Expression {
 public:
  /// Parses `text`. Throws std::invalid_argument "at column C: what was found, what was expected" (1-based).
  static Expression parse(const std::string& text);

  /// The value with each variable from `value_of` (which returns nullopt for an unknown name). Throws
  /// std::invalid_argument naming an unknown variable.
  double evaluate(const std::function<std::optional<double>(std::string_view)>& value_of) const;

  /// The variable names it uses (not `pi`, not the functions), in order of first use.
  const std::vector<std::string>& variables() const { return variables_; }
  const std::string& text() const { return text_; }

  struct Node;

 private:
  std::shared_ptr<const Node> root_;  // immutable once parsed: copies share it
  std::vector<std::string> variables_;
  std::string text_;
};

}  // namespace dobcsim::sweep
