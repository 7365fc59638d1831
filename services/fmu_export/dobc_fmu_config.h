#pragma once
// What the DOBC FMU (dobc_fmu.cpp) and its exporter (main.cpp, dobcsim-fmu-export) share: the FMU's variables and
// their value references, and resources/dobc.txt, the file the FMU reads when it is instantiated (its sizes, the
// start values of every variable, the nonlinear terms f01 of the nominal model). The FMU's binary is one and the
// same for every scenario; a scenario's FMU is that binary, its modelDescription.xml and its resources/dobc.txt.
//
// Variables (FMI 2.0, scalars, structured names: vectors v[i], matrices M[i,j], 1-based; value references in this
// order, Real from 0, then the Boolean):
//   time                                  independent
//   h                                     parameter   the sample step the observer (13) is discretised for [s]
//   x[1..n]                               input       the measured state x_k
//   u_applied[1..m]                       input       the control applied over [t_k, t_k + h) (use_u_applied)
//   u[1..m], d_hat[1..m], w_hat[1..q]     output      u_k = −d̂_k + K x_k, d̂_k = V ŵ_k, ŵ_k = v_k − L x_k
//   K, L, w_hat0, A0, B0, F01, W, V       parameter   the law's gain, the observer's gain and ŵ(0), model (1)'s
//                                                     nominal A0, B0, F01 and the exosystem (2)'s W, V
//   use_u_applied                         parameter   Boolean: the observer takes u_applied instead of its own u_k
#include "dobcsim/model/nonlinear_term.h"

#include <Eigen/Core>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace dobcsim::fmu_export {

inline constexpr const char* kModelIdentifier = "dobcsim_dobc";
inline constexpr const char* kResourceFile = "dobc.txt";
inline constexpr const char* kResourceMagic = "dobcsim-dobc-fmu";
inline constexpr int kResourceVersion = 1;

enum class Causality { Independent, Parameter, Input, Output };

/// A block of Real variables: a scalar (rows = cols = 1, vector = false), a vector v[i] or a matrix M[i,j].
struct Block {
  std::string name;
  int rows = 1, cols = 1;
  bool vector = false;
  Causality causality = Causality::Parameter;
  std::string description;
  std::uint32_t first_vr = 0;
  int size() const { return rows * cols; }
  bool scalar() const { return rows == 1 && cols == 1 && !vector; }
  /// The name of element (i, j), 0-based, row-major: x[3], K[1,2].
  std::string element(int i, int j) const {
    if (scalar()) return name;
    if (vector) return name + "[" + std::to_string(i + 1) + "]";
    return name + "[" + std::to_string(i + 1) + "," + std::to_string(j + 1) + "]";
  }
};

struct Sizes {
  int n = 0, m = 0, q = 0, q1 = 0;  ///< states, inputs, exosystem order, columns of F01
};

/// The Real variables in value-reference order.
inline std::vector<Block> real_blocks(const Sizes& s) {
  std::vector<Block> b = {
      {"time", 1, 1, false, Causality::Independent, "simulation time", 0},
      {"h", 1, 1, false, Causality::Parameter, "the sample step the observer (13) is discretised for; doStep takes exactly this step", 0},
      {"x", s.n, 1, true, Causality::Input, "the measured state x_k at the communication point t_k", 0},
      {"u_applied", s.m, 1, true, Causality::Input,
       "the control applied over [t_k, t_k + h), read by doStep when use_u_applied is true", 0},
      {"u", s.m, 1, true, Causality::Output, "u_k = -d_hat_k + K x_k, from the x set at t_k (direct feedthrough)", 0},
      {"d_hat", s.m, 1, true, Causality::Output, "the disturbance estimate d_hat_k = V w_hat_k", 0},
      {"w_hat", s.q, 1, true, Causality::Output, "the exosystem estimate w_hat_k = v_k - L x_k", 0},
      {"K", s.m, s.n, false, Causality::Parameter, "the DOBC law's state feedback gain (7)", 0},
      {"L", s.q, s.n, false, Causality::Parameter, "the disturbance observer's gain (13)", 0},
      {"w_hat0", s.q, 1, true, Causality::Parameter, "the observer's initial estimate w_hat(t0)", 0},
      {"A0", s.n, s.n, false, Causality::Parameter, "model (1): nominal state matrix", 0},
      {"B0", s.n, s.m, false, Causality::Parameter, "model (1): input matrix", 0},
      {"F01", s.n, s.q1, false, Causality::Parameter, "model (1): the nonlinearity's input matrix (f01 in resources/dobc.txt)", 0},
      {"W", s.q, s.q, false, Causality::Parameter, "exosystem (2): w' = W w", 0},
      {"V", s.m, s.q, false, Causality::Parameter, "exosystem (2): d = V w", 0},
  };
  std::uint32_t vr = 0;
  for (auto& x : b) {
    x.first_vr = vr;
    vr += static_cast<std::uint32_t>(x.size());
  }
  return b;
}

inline std::uint32_t real_count(const Sizes& s) {
  const auto b = real_blocks(s);
  return b.back().first_vr + static_cast<std::uint32_t>(b.back().size());
}
/// The Boolean use_u_applied: after the Reals (value references are unique over all types here).
inline std::uint32_t use_u_applied_vr(const Sizes& s) { return real_count(s); }

inline const Block& block(const std::vector<Block>& blocks, const std::string& name) {
  for (const auto& b : blocks) {
    if (b.name == name) return b;
  }
  throw std::logic_error("no block " + name);
}

/// The contents of resources/dobc.txt.
struct Resource {
  std::string guid;
  Sizes sizes;
  bool use_u_applied = false;
  std::vector<double> start;                ///< the start value of every Real variable, by value reference
  std::vector<model::NonlinearTerm> terms;  ///< f01
};

inline std::string hex(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);  // exact: the FMU reads back the very double
  return buf;
}

inline std::string write_resource(const Resource& r) {
  std::ostringstream os;
  os << kResourceMagic << ' ' << kResourceVersion << '\n'
     << "# The DOBC FMU's configuration, written by dobcsim-fmu-export (numbers as C99 hexadecimal floats, exact).\n"
     << "guid " << r.guid << '\n'
     << "sizes " << r.sizes.n << ' ' << r.sizes.m << ' ' << r.sizes.q << ' ' << r.sizes.q1 << '\n'
     << "use_u_applied " << (r.use_u_applied ? 1 : 0) << '\n'
     << "start " << r.start.size();
  for (double v : r.start) os << ' ' << hex(v);
  os << '\n' << "# f01 terms: kind component state amplitude omega phase limit period seed (0-based indices)\n"
     << "terms " << r.terms.size() << '\n';
  for (const auto& t : r.terms) {
    os << model::to_string(t.kind) << ' ' << t.component << ' ' << t.state << ' ' << hex(t.amplitude) << ' ' << hex(t.omega)
       << ' ' << hex(t.phase) << ' ' << hex(t.limit) << ' ' << hex(t.period) << ' ' << t.seed << '\n';
  }
  return os.str();
}

/// Throws std::runtime_error naming what is wrong.
inline Resource read_resource(std::istream& in) {
  Resource r;
  std::string word;
  int version = 0;
  if (!(in >> word >> version) || word != kResourceMagic || version != kResourceVersion) {
    throw std::runtime_error(std::string("not a ") + kResourceMagic + " " + std::to_string(kResourceVersion) + " file");
  }
  const auto number = [&](const char* what) {
    std::string t;
    if (!(in >> t)) throw std::runtime_error(std::string("missing ") + what);
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (end == t.c_str() || *end != '\0') throw std::runtime_error(std::string("bad number for ") + what + ": " + t);
    return v;
  };
  const auto expect = [&](const char* key) {
    while (in >> word && word == "#") std::getline(in, word);  // comment lines
    if (word != key) throw std::runtime_error(std::string("expected '") + key + "', found '" + word + "'");
  };
  std::getline(in, word);
  expect("guid");
  in >> r.guid;
  expect("sizes");
  r.sizes.n = static_cast<int>(number("n"));
  r.sizes.m = static_cast<int>(number("m"));
  r.sizes.q = static_cast<int>(number("q"));
  r.sizes.q1 = static_cast<int>(number("q1"));
  if (r.sizes.n < 1 || r.sizes.m < 1 || r.sizes.q < 1 || r.sizes.q1 < 0 || r.sizes.n > 100000 || r.sizes.m > 100000 ||
      r.sizes.q > 100000 || r.sizes.q1 > 100000) {
    throw std::runtime_error("bad sizes");
  }
  expect("use_u_applied");
  r.use_u_applied = number("use_u_applied") != 0.0;
  expect("start");
  const auto count = static_cast<std::size_t>(number("the start count"));
  if (count != real_count(r.sizes)) throw std::runtime_error("start gives " + std::to_string(count) + " values, expected " + std::to_string(real_count(r.sizes)));
  r.start.resize(count);
  for (auto& v : r.start) v = number("a start value");
  expect("terms");
  const auto terms = static_cast<std::size_t>(number("the term count"));
  for (std::size_t i = 0; i < terms && i < 100000; ++i) {
    model::NonlinearTerm t;
    std::string kind;
    in >> kind;
    const auto k = model::term_kind_from_string(kind);
    if (!k) throw std::runtime_error("unknown term kind '" + kind + "'");
    t.kind = *k;
    t.component = static_cast<int>(number("component"));
    t.state = static_cast<int>(number("state"));
    t.amplitude = number("amplitude");
    t.omega = number("omega");
    t.phase = number("phase");
    t.limit = number("limit");
    t.period = number("period");
    std::string seed;
    in >> seed;
    t.seed = std::strtoull(seed.c_str(), nullptr, 10);
    r.terms.push_back(t);
  }
  return r;
}

}  // namespace dobcsim::fmu_export
