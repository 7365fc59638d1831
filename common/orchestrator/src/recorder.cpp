#include "dobcsim/orchestrator/recorder.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <charconv>
#include <stdexcept>

namespace dobcsim::services {
using namespace runtime;

namespace {
// Where the parts of a row are (Recorder::Row): [x, y | u, ucmd | d, w | d̂, ŵ of each observer].
struct Layout {
  Eigen::Index n, p, m, q;
  Eigen::Index u() const { return n + p; }
  Eigen::Index dw() const { return n + p + 2 * m; }
  Eigen::Index estimate(std::size_t observer) const { return dw() + (m + q) * static_cast<Eigen::Index>(1 + observer); }
};

// A number as config::format_double writes it (the shortest text that reads back to the same double,
// std::to_chars), appended in place: no string per number.
void append_number(std::string& line, double value) {
  if (std::isnan(value)) return;  // an empty cell: a value the component does not have (ŵ of an observer without a model)
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);
  line.append(buf, ec == std::errc() ? end : buf);
}
// ",v1,v2,…"
void append(std::string& line, const double* v, Eigen::Index count) {
  for (Eigen::Index i = 0; i < count; ++i) {
    line += ',';
    append_number(line, v[i]);
  }
}
void names(std::string& line, const std::string& prefix, Eigen::Index count) {
  for (Eigen::Index i = 1; i <= count; ++i) line += "," + prefix + std::to_string(i);
}
[[noreturn]] void conflict(const std::string& what, std::uint64_t step) {
  throw std::runtime_error("two different reports of " + what + " for step " + std::to_string(step) +
                           ": the lockstep is broken");
}
// Entries at..at+size of a row's numbers
Eigen::Map<Eigen::VectorXd> part(std::vector<double>& values, Eigen::Index at, Eigen::Index size) {
  return {values.data() + at, size};
}
}  // namespace

std::string csv_header(const config::Scenario& s) {
  const auto& m = s.plant.model;
  std::string h = "step,t";
  names(h, "x", m.states());
  names(h, "y", m.outputs());
  names(h, "u", m.inputs());
  names(h, "ucmd", m.inputs());
  h += ",controller";
  names(h, "d", s.disturbance.V.rows());
  names(h, "w", s.disturbance.W.rows());
  for (const auto& o : s.observers) {
    names(h, o.name + ".dhat", s.disturbance.V.rows());
    names(h, o.name + ".what", s.disturbance.W.rows());
  }
  return h + "\n";
}

namespace {
std::vector<std::string> observer_names(const config::Scenario& s) {
  std::vector<std::string> names;
  for (const auto& o : s.observers) names.push_back(o.name);
  return names;
}
}  // namespace

Recorder::Recorder(const config::Scenario& scenario, record::PartialFile* csv)
    : steps_(scenario.time.steps),
      step_(scenario.time.step),
      n_(scenario.plant.model.states()),
      p_(scenario.plant.model.outputs()),
      m_(scenario.plant.model.inputs()),
      q_(scenario.disturbance.W.rows()),
      width_(Layout{n_, p_, m_, q_}.estimate(scenario.observers.size())),
      csv_(csv),
      metrics_(scenario.time.duration, scenario.metrics.window_start, scenario.metrics.estimate_window, 2.0,
               observer_names(scenario), true),
      d_hat_(scenario.observers.size(), Eigen::VectorXd(m_)) {
  for (const auto& o : scenario.observers) {
    observers_.push_back(o.name);
    active_.push_back(scenario.active_steps(o.name));
  }
  for (const auto& e : d_hat_) d_hat_of_.push_back(&e);
  if (csv_ != nullptr) csv_->append(csv_header(scenario));
}

void Recorder::HeldInputs::add(const std::string& source) {
  static const std::string suffix = " (held)";
  const bool h = source.size() >= suffix.size() && source.compare(source.size() - suffix.size(), suffix.size(), suffix) == 0;
  const std::uint64_t k = rows++;
  held += h ? 1 : 0;
  if (!started_up) {
    started_up = !h;
    startup += h ? 1 : 0;
    return;
  }
  run = h ? run + 1 : 0;
  if (run > longest) longest = run, longest_at = k + 1 - run;
}

void Recorder::on_message(const Message& message) {
  const auto* b = std::get_if<RecordBatch>(&message);
  if (b == nullptr) return;
  if (b->role == Role::Plant) {
    take_plant(*b);
  } else if (const auto o = std::find(observers_.begin(), observers_.end(), b->component);
             b->role == Role::Observer && o != observers_.end()) {
    take_observer(*b, static_cast<std::size_t>(o - observers_.begin()));
  } else {
    return;  // controllers' own reports are not part of the CSV (the plant reports what it applied)
  }
  write_ready_rows();
}

Recorder::Row& Recorder::row(std::uint64_t k) {
  const Layout at{n_, p_, m_, q_};
  while (rows_.size() <= k - next_row_) {
    if (spare_.empty()) {
      rows_.push_back({std::vector<double>(static_cast<std::size_t>(width_)), {}, std::vector<unsigned char>(2 + observers_.size())});
    } else {
      rows_.push_back(std::move(spare_.back()));
      spare_.pop_back();
    }
    // An observer that does not run at this step (it joins later or has left): its cells are empty, not awaited.
    const std::uint64_t j = next_row_ + rows_.size() - 1;
    for (std::size_t o = 0; o < observers_.size(); ++o) {
      if (j >= active_[o].first && j < active_[o].second) continue;
      part(rows_.back().values, at.estimate(o), m_ + q_).setConstant(std::numeric_limits<double>::quiet_NaN());
      rows_.back().have[2 + o] = 1;
    }
  }
  return rows_[static_cast<std::size_t>(k - next_row_)];
}

void Recorder::take_plant(const RecordBatch& b) {
  // [x_k, y_k, u_{k−1} applied, u_{k−1} commanded, d_k, w_k]
  if (b.values.cols() != n_ + p_ + 3 * m_ + q_) throw std::runtime_error("the plant's record has the wrong width");
  const Layout at{n_, p_, m_, q_};
  for (Eigen::Index j = 0; j < b.values.rows(); ++j) {
    const auto k = b.stamp.step + static_cast<std::uint64_t>(j);
    const auto r = b.values.row(j).transpose();
    if (k < steps_ && k >= next_row_) {
      Row& row = this->row(k);
      const auto xy = r.head(n_ + p_), dw = r.tail(m_ + q_);
      auto row_xy = part(row.values, 0, n_ + p_), row_dw = part(row.values, at.dw(), m_ + q_);
      if (!row.have[0]) {
        row_xy = xy;
        row_dw = dw;
        row.have[0] = 1;
      } else if (row_xy != xy || row_dw != dw) {
        conflict("the plant state", k);
      }
    }
    if (k >= 1 && k - 1 >= next_row_ && k - 1 < steps_) {
      Row& prev = row(k - 1);
      const auto u = r.segment(n_ + p_, 2 * m_);  // [u, ucmd]
      const std::string& source = b.text.at(static_cast<std::size_t>(j));
      auto prev_u = part(prev.values, at.u(), 2 * m_);
      if (!prev.have[1]) {
        prev_u = u;
        prev.u_source = source;
        prev.have[1] = 1;
      } else if (prev_u != u || prev.u_source != source) {
        conflict("the applied input", k - 1);
      }
    }
  }
}

void Recorder::observer_ended(const std::string& name) {
  const auto it = std::find(observers_.begin(), observers_.end(), name);
  if (it == observers_.end()) return;
  const auto o = static_cast<std::size_t>(it - observers_.begin());
  active_[o].second = std::min(active_[o].second, next_row_ + rows_.size());  // rows made from now on: not awaited
  const Layout at{n_, p_, m_, q_};
  for (auto& row : rows_) {
    if (row.have[2 + o]) continue;
    part(row.values, at.estimate(o), m_ + q_).setConstant(std::numeric_limits<double>::quiet_NaN());
    row.have[2 + o] = 1;
  }
  ended_.insert(o);
  write_ready_rows();
}

void Recorder::take_observer(const RecordBatch& b, std::size_t observer) {
  if (ended_.count(observer) != 0) return;  // a late report of an observer that has ended
  // [d̂_k, ŵ_k, x̂_k], or [d̂_k, x̂_k] from an observer with no model of w (its ŵ cells are left empty)
  const bool has_w = b.values.cols() == m_ + q_ + n_;
  if (!has_w && b.values.cols() != m_ + n_) {
    throw std::runtime_error("observer '" + b.component + "' has a record of " + std::to_string(b.values.cols()) +
                             " columns, expected " + std::to_string(m_ + q_ + n_) + " [d̂, ŵ, x̂] or " +
                             std::to_string(m_ + n_) + " [d̂, x̂]");
  }
  const Eigen::Index at = Layout{n_, p_, m_, q_}.estimate(observer);
  Eigen::VectorXd e(m_ + q_);
  for (Eigen::Index j = 0; j < b.values.rows(); ++j) {
    const auto k = b.stamp.step + static_cast<std::uint64_t>(j);
    if (k >= steps_ || k < next_row_) continue;
    Row& row = this->row(k);
    e.head(m_) = b.values.row(j).head(m_).transpose();
    if (has_w) {
      e.tail(q_) = b.values.row(j).segment(m_, q_).transpose();
    } else {
      e.tail(q_).setConstant(std::numeric_limits<double>::quiet_NaN());
    }
    auto row_e = part(row.values, at, m_ + q_);
    const bool same = (row_e.array() == e.array() || (row_e.array().isNaN() && e.array().isNaN())).all();
    if (!row.have[2 + observer]) {
      row_e = e;
      row.have[2 + observer] = 1;
    } else if (!same) {
      conflict("observer '" + b.component + "'", k);
    }
  }
}

bool Recorder::ready(const Row& row) const {
  return std::all_of(row.have.begin(), row.have.end(), [](unsigned char h) { return h != 0; });
}

void Recorder::write_ready_rows() {
  const Layout at{n_, p_, m_, q_};
  block_.clear();  // the rows ready now, appended in one write
  for (auto& r : done_) {  // rows of an earlier block whose write failed
    std::fill(r.have.begin(), r.have.end(), 0);
    spare_.push_back(std::move(r));
  }
  done_.clear();
  const std::uint64_t first = next_row_;
  while (!rows_.empty() && ready(rows_.front())) {
    Row& r = rows_.front();
    if (csv_ != nullptr) {  // without a CSV the row only goes into the metrics
      const double t = static_cast<double>(next_row_) * step_;  // t_k = k h, as every component computes it
      block_ += std::to_string(next_row_);
      block_ += ',';
      append_number(block_, t);
      append(block_, r.values.data(), at.dw());  // x, y, u, ucmd
      block_ += ',';
      block_ += r.u_source;
      append(block_, r.values.data() + at.dw(), width_ - at.dw());  // d, w, each observer's d̂, ŵ
      block_ += '\n';
    }
    held_.add(r.u_source);
    done_.push_back(std::move(r));
    rows_.pop_front();
    ++next_row_;
  }
  if (!block_.empty() && csv_ != nullptr) {
    try {
      csv_->append(block_);
    } catch (...) {
      lost_ = true;
      throw;
    }
  }
  if (lost_) return;  // a write failed: no later row is in the file (nor in the metrics), rows_written() stays
  // Written: into the metrics, in order; then the rows' storage is kept for the rows to come.
  for (std::size_t i = 0; i < done_.size(); ++i) {
    Row& r = done_[i];
    x_ = part(r.values, 0, n_);
    u_ = part(r.values, at.u(), m_);
    u_cmd_ = part(r.values, at.u() + m_, m_);
    d_ = part(r.values, at.dw(), m_);
    for (std::size_t o = 0; o < observers_.size(); ++o) d_hat_[o] = part(r.values, at.estimate(o), m_);
    metrics_.add(static_cast<double>(first + i) * step_, x_, u_, &u_cmd_, d_, d_hat_of_, r.u_source);
    std::fill(r.have.begin(), r.have.end(), 0);
    spare_.push_back(std::move(r));
  }
  done_.clear();
  written_ = next_row_;
}

std::string Recorder::waiting_for() const {
  if (complete()) return "nothing";
  const std::string k = std::to_string(next_row_);
  if (rows_.empty() || std::none_of(rows_.front().have.begin(), rows_.front().have.end(), [](unsigned char h) { return h != 0; })) {
    return "every report of step " + k;
  }
  const Row& r = rows_.front();
  std::string out;
  auto add = [&](const std::string& s) { out += (out.empty() ? "" : ", ") + s; };
  if (!r.have[0]) add("the plant's sample " + k);
  if (!r.have[1]) add("the plant's sample " + std::to_string(next_row_ + 1) + " (with the input applied at step " + k + ")");
  for (std::size_t o = 0; o < observers_.size(); ++o) {
    if (!r.have[2 + o]) add("observer '" + observers_[o] + "' at step " + k);
  }
  return out;
}

}  // namespace dobcsim::services
