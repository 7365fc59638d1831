#include "dobcsim/services/recorder.h"

#include "dobcsim/config/readers.h"

#include <stdexcept>

namespace dobcsim::services {
using namespace runtime;

namespace {
void append(std::string& line, const Eigen::VectorXd& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    line += ',';
    line += config::format_double(v[i]);
  }
}
void names(std::string& line, const std::string& prefix, Eigen::Index count) {
  for (Eigen::Index i = 1; i <= count; ++i) line += "," + prefix + std::to_string(i);
}
[[noreturn]] void conflict(const std::string& what, std::uint64_t step) {
  throw std::runtime_error("two different reports of " + what + " for step " + std::to_string(step) +
                           ": the lockstep is broken");
}
template <class T>
void set_once(std::optional<T>& slot, T value, const std::string& what, std::uint64_t step, bool (*same)(const T&, const T&)) {
  if (slot && !same(*slot, value)) conflict(what, step);
  slot = std::move(value);
}
bool same_plant(const auto& a, const auto& b) { return a.x == b.x && a.y == b.y && a.d == b.d && a.w == b.w; }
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

Recorder::Recorder(const config::Scenario& scenario, record::PartialFile* csv)
    : steps_(scenario.time.steps),
      step_(scenario.time.step),
      n_(scenario.plant.model.states()),
      p_(scenario.plant.model.outputs()),
      m_(scenario.plant.model.inputs()),
      q_(scenario.disturbance.W.rows()),
      csv_(csv) {
  for (const auto& o : scenario.observers) {
    observers_.push_back(o.name);
    recording_.d_hat[o.name];
  }
  if (csv_ != nullptr) csv_->append(csv_header(scenario));
}

void Recorder::on_message(const Message& message) {
  const auto* b = std::get_if<RecordBatch>(&message);
  if (b == nullptr) return;
  if (b->role == Role::Plant) {
    take_plant(*b);
  } else if (b->role == Role::Observer && recording_.d_hat.count(b->component) != 0) {
    take_observer(*b);
  } else {
    return;  // controllers' own reports are not part of the CSV (the plant reports what it applied)
  }
  write_ready_rows();
}

void Recorder::take_plant(const RecordBatch& b) {
  // [x_k, y_k, u_{k−1} applied, u_{k−1} commanded, d_k, w_k]
  if (b.values.cols() != n_ + p_ + 3 * m_ + q_) throw std::runtime_error("the plant's record has the wrong width");
  for (Eigen::Index j = 0; j < b.values.rows(); ++j) {
    const auto k = b.stamp.step + static_cast<std::uint64_t>(j);
    const Eigen::VectorXd r = b.values.row(j).transpose();
    if (k < steps_ && k >= next_row_) {
      set_once(rows_[k].plant, PlantRow{r.segment(0, n_), r.segment(n_, p_), r.segment(n_ + p_ + 2 * m_, m_), r.tail(q_)},
               "the plant state", k, &same_plant<PlantRow, PlantRow>);
    }
    if (k >= 1 && k - 1 >= next_row_ && k - 1 < steps_) {
      auto& prev = rows_[k - 1];
      const Eigen::VectorXd u = r.segment(n_ + p_, m_), u_cmd = r.segment(n_ + p_ + m_, m_);
      const std::string& source = b.text.at(static_cast<std::size_t>(j));
      if (prev.u && (*prev.u != u || prev.u_source != source || prev.u_cmd != u_cmd)) conflict("the applied input", k - 1);
      prev.u = u;
      prev.u_cmd = u_cmd;
      prev.u_source = source;
    }
  }
}

void Recorder::take_observer(const RecordBatch& b) {
  // [d̂_k, ŵ_k, x̂_k]
  if (b.values.cols() < m_ + q_) throw std::runtime_error("observer '" + b.component + "' has a record of the wrong width");
  for (Eigen::Index j = 0; j < b.values.rows(); ++j) {
    const auto k = b.stamp.step + static_cast<std::uint64_t>(j);
    if (k >= steps_ || k < next_row_) continue;
    Estimate e{b.values.row(j).segment(0, m_).transpose(), b.values.row(j).segment(m_, q_).transpose()};
    const auto [it, inserted] = rows_[k].estimates.emplace(b.component, e);
    if (!inserted && (it->second.d_hat != e.d_hat || it->second.w_hat != e.w_hat)) conflict("observer '" + b.component + "'", k);
  }
}

bool Recorder::ready(const Row& row) const {
  if (!row.plant || !row.u) return false;
  for (const auto& o : observers_) {
    if (row.estimates.count(o) == 0) return false;
  }
  return true;
}

void Recorder::write_ready_rows() {
  std::string line, block;  // block: the rows ready now, appended in one write
  for (auto it = rows_.find(next_row_); it != rows_.end() && ready(it->second); it = rows_.find(next_row_)) {
    const Row& r = it->second;
    const double t = static_cast<double>(next_row_) * step_;  // t_k = k h, as every component computes it
    line.clear();
    line += std::to_string(next_row_);
    line += ',';
    line += config::format_double(t);
    append(line, r.plant->x);
    append(line, r.plant->y);
    append(line, *r.u);
    append(line, r.u_cmd);
    line += ',';
    line += r.u_source;
    append(line, r.plant->d);
    append(line, r.plant->w);
    recording_.t.push_back(t);
    recording_.x.push_back(r.plant->x);
    recording_.u.push_back(*r.u);
    recording_.u_cmd.push_back(r.u_cmd);
    recording_.source.push_back(r.u_source);
    recording_.d.push_back(r.plant->d);
    for (const auto& o : observers_) {
      const auto& e = r.estimates.at(o);
      append(line, e.d_hat);
      append(line, e.w_hat);
      recording_.d_hat[o].push_back(e.d_hat);
    }
    line += '\n';
    block += line;
    rows_.erase(it);
    ++next_row_;
  }
  if (!block.empty() && csv_ != nullptr) csv_->append(block);
  written_ = next_row_;
}

std::string Recorder::waiting_for() const {
  if (complete()) return "nothing";
  const auto it = rows_.find(next_row_);
  const std::string k = std::to_string(next_row_);
  if (it == rows_.end()) return "every report of step " + k;
  const Row& r = it->second;
  std::string out;
  auto add = [&](const std::string& s) { out += (out.empty() ? "" : ", ") + s; };
  if (!r.plant) add("the plant's sample " + k);
  if (!r.u) add("the plant's sample " + std::to_string(next_row_ + 1) + " (with the input applied at step " + k + ")");
  for (const auto& o : observers_) {
    if (r.estimates.count(o) == 0) add("observer '" + o + "' at step " + k);
  }
  return out;
}

}  // namespace dobcsim::services
