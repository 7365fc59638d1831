#include "dobcsim/design/sdp.h"

extern "C" {
#include <csdp/declarations.h>
}

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <stdexcept>

namespace dobcsim::design {
namespace {
std::mutex csdp_mutex;  // CSDP keeps global state and is not thread-safe

// Redirects fd 1 to /dev/null for its lifetime (CSDP prints its iterations with printf).
class SilenceStdout {
 public:
  SilenceStdout() {
    std::fflush(stdout);
    saved_ = ::dup(STDOUT_FILENO);
    const int null = ::open("/dev/null", O_WRONLY);
    if (saved_ >= 0 && null >= 0) ::dup2(null, STDOUT_FILENO);
    if (null >= 0) ::close(null);
  }
  ~SilenceStdout() {
    std::fflush(stdout);
    if (saved_ >= 0) {
      ::dup2(saved_, STDOUT_FILENO);
      ::close(saved_);
    }
  }
  SilenceStdout(const SilenceStdout&) = delete;
  SilenceStdout& operator=(const SilenceStdout&) = delete;

 private:
  int saved_ = -1;
};

template <class T>
T* c_alloc(std::size_t n) {
  void* p = std::calloc(n, sizeof(T));
  if (p == nullptr) throw std::bad_alloc();
  return static_cast<T*>(p);
}

void validate(const SdpProblem& p) {
  if (p.variables <= 0) throw std::invalid_argument("SDP: no variables");
  if (p.c.size() != p.variables) throw std::invalid_argument("SDP: objective has the wrong size");
  std::vector<bool> used(static_cast<std::size_t>(p.variables), false);
  for (const auto& b : p.blocks) {
    const auto n = b.F0.rows();
    if (b.F0.cols() != n || n == 0) throw std::invalid_argument("SDP: block " + b.name + " is not square");
    if (static_cast<Eigen::Index>(b.Fi.size()) != p.variables) throw std::invalid_argument("SDP: block " + b.name + " misses variables");
    auto sym = [&](const Eigen::MatrixXd& M) { return (M - M.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * (1 + M.cwiseAbs().maxCoeff()); };
    if (!sym(b.F0) || !b.F0.allFinite()) throw std::invalid_argument("SDP: block " + b.name + " F0 is not symmetric and finite");
    for (std::size_t i = 0; i < b.Fi.size(); ++i) {
      if (b.Fi[i].rows() != n || b.Fi[i].cols() != n || !sym(b.Fi[i]) || !b.Fi[i].allFinite()) {
        throw std::invalid_argument("SDP: block " + b.name + " F" + std::to_string(i + 1) + " is not symmetric " +
                                    std::to_string(n) + "×" + std::to_string(n));
      }
      if (b.Fi[i].cwiseAbs().maxCoeff() > 0.0) used[i] = true;
    }
  }
  for (std::size_t i = 0; i < used.size(); ++i) {
    if (!used[i]) throw std::invalid_argument("SDP: variable " + std::to_string(i + 1) + " appears in no LMI (eliminate it)");
  }
}
}  // namespace

std::string to_string(SdpStatus s) {
  switch (s) {
    case SdpStatus::Optimal: return "optimal";
    case SdpStatus::Infeasible: return "infeasible";
    case SdpStatus::Unbounded: return "unbounded";
    case SdpStatus::Inaccurate: return "inaccurate";
    case SdpStatus::Failed: return "failed";
  }
  return "?";
}

Eigen::MatrixXd evaluate_block(const LmiBlock& b, const Eigen::VectorXd& y) {
  Eigen::MatrixXd F = b.F0;
  for (std::size_t i = 0; i < b.Fi.size(); ++i) F += y[static_cast<Eigen::Index>(i)] * b.Fi[i];
  return 0.5 * (F + F.transpose());
}

SdpResult solve_sdp(const SdpProblem& p) {
  validate(p);
  const int k = static_cast<int>(p.variables);
  const int nblocks = static_cast<int>(p.blocks.size());
  int n = 0;
  for (const auto& b : p.blocks) n += static_cast<int>(b.F0.rows());

  std::lock_guard lock(csdp_mutex);
  // CSDP data, 1-based throughout. C = −F0 (dense blocks, column-major); a = c; A_i = F_i (upper triangle).
  struct blockmatrix C;
  C.nblocks = nblocks;
  C.blocks = c_alloc<struct blockrec>(static_cast<std::size_t>(nblocks) + 1);
  for (int b = 1; b <= nblocks; ++b) {
    const auto& F0 = p.blocks[static_cast<std::size_t>(b - 1)].F0;
    const int sz = static_cast<int>(F0.rows());
    C.blocks[b].blocksize = sz;
    C.blocks[b].blockcategory = MATRIX;
    C.blocks[b].data.mat = c_alloc<double>(static_cast<std::size_t>(sz) * static_cast<std::size_t>(sz));
    for (int i = 1; i <= sz; ++i) {
      for (int j = 1; j <= sz; ++j) C.blocks[b].data.mat[ijtok(i, j, sz)] = -F0(i - 1, j - 1);
    }
  }
  double* a = c_alloc<double>(static_cast<std::size_t>(k) + 1);
  for (int i = 1; i <= k; ++i) a[i] = p.c[i - 1];
  auto* constraints = c_alloc<struct constraintmatrix>(static_cast<std::size_t>(k) + 1);
  for (int i = 1; i <= k; ++i) {
    constraints[i].blocks = nullptr;
    for (int b = nblocks; b >= 1; --b) {  // prepended, so the list ends up in increasing block order
      const auto& Fi = p.blocks[static_cast<std::size_t>(b - 1)].Fi[static_cast<std::size_t>(i - 1)];
      const int sz = static_cast<int>(Fi.rows());
      int nnz = 0;
      for (int c = 0; c < sz; ++c) {
        for (int r = 0; r <= c; ++r) nnz += Fi(r, c) != 0.0 ? 1 : 0;
      }
      if (nnz == 0) continue;
      auto* blk = c_alloc<struct sparseblock>(1);
      blk->blocknum = b;
      blk->blocksize = sz;
      blk->constraintnum = i;
      blk->next = nullptr;
      blk->nextbyblock = nullptr;
      blk->numentries = nnz;
      blk->entries = c_alloc<double>(static_cast<std::size_t>(nnz) + 1);
      blk->iindices = c_alloc<int>(static_cast<std::size_t>(nnz) + 1);
      blk->jindices = c_alloc<int>(static_cast<std::size_t>(nnz) + 1);
      int e = 1;
      for (int c = 0; c < sz; ++c) {
        for (int r = 0; r <= c; ++r) {
          if (Fi(r, c) == 0.0) continue;
          blk->iindices[e] = r + 1;
          blk->jindices[e] = c + 1;
          blk->entries[e] = Fi(r, c);
          ++e;
        }
      }
      blk->next = constraints[i].blocks;
      constraints[i].blocks = blk;
    }
  }

  struct blockmatrix X, Z;
  double* y = nullptr;
  double pobj = 0.0, dobj = 0.0;
  int code = 0;
  {
    SilenceStdout quiet;
    initsoln(n, k, C, a, constraints, &X, &y, &Z);
    code = easy_sdp(n, k, C, a, constraints, 0.0, &X, &y, &Z, &pobj, &dobj);
  }
  SdpResult r;
  r.solver_code = code;
  r.y.resize(k);
  for (int i = 1; i <= k; ++i) r.y[i - 1] = y[i];
  r.objective = dobj;
  free_prob(n, k, C, a, constraints, X, y, Z);
  switch (code) {
    case 0: r.status = SdpStatus::Optimal; break;
    case 2: r.status = SdpStatus::Infeasible; break;  // dual infeasible: our LMIs have no solution
    case 1: r.status = SdpStatus::Unbounded; break;   // primal infeasible: the objective is unbounded below
    case 3: r.status = SdpStatus::Inaccurate; break;  // partial success: may be an infeasible point
    default: r.status = SdpStatus::Failed; break;
  }
  if (!r.y.allFinite()) r.status = SdpStatus::Failed;
  return r;
}

}  // namespace dobcsim::design
