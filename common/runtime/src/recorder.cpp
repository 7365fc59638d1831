#include "dobcsim/services/recorder.h"

#include "dobcsim/config/readers.h"

#include <ostream>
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
bool same(const PlantOutput& a, const PlantOutput& b) {
  return a.stamp.t == b.stamp.t && a.x == b.x && a.y == b.y && a.u_applied == b.u_applied && a.u_source == b.u_source &&
         a.d == b.d && a.w == b.w;
}
bool same(const Estimate& a, const Estimate& b) { return a.stamp.t == b.stamp.t && a.d_hat == b.d_hat && a.w_hat == b.w_hat; }
[[noreturn]] void conflict(const char* what, std::uint64_t step) {
  throw std::runtime_error(std::string("two different ") + what + " samples for step " + std::to_string(step) +
                           ": the lockstep is broken");
}
}  // namespace

std::string csv_header(const config::Scenario& s) {
  const auto& m = s.plant.model;
  std::string h = "step,t";
  names(h, "x", m.states());
  names(h, "y", m.outputs());
  names(h, "u", m.inputs());
  h += ",controller";
  names(h, "d", s.disturbance.V.rows());
  names(h, "w", s.disturbance.W.rows());
  for (const auto& o : s.observers) {
    names(h, o.name + ".dhat", s.disturbance.V.rows());
    names(h, o.name + ".what", s.disturbance.W.rows());
  }
  return h + "\n";
}

Recorder::Recorder(const config::Scenario& scenario, std::ostream* csv) : steps_(scenario.time.steps), csv_(csv) {
  for (const auto& o : scenario.observers) {
    observers_.push_back(o.name);
    recording_.d_hat[o.name];
  }
  if (csv_ != nullptr) {
    *csv_ << csv_header(scenario);
    csv_->flush();
  }
}

void Recorder::on_message(const Message& message) {
  if (const auto* p = std::get_if<PlantOutput>(&message)) {
    const auto k = p->stamp.step;
    if (k < steps_ && k >= next_row_) {
      auto& row = rows_[k];
      if (row.output && !same(*row.output, *p)) conflict("plant output", k);
      row.output = *p;
    }
    if (k >= 1 && k - 1 >= next_row_ && k - 1 < steps_) {
      auto& prev = rows_[k - 1];
      if (prev.u && (*prev.u != p->u_applied || prev.u_source != p->u_source)) conflict("applied input", k - 1);
      prev.u = p->u_applied;
      prev.u_source = p->u_source;
    }
  } else if (const auto* e = std::get_if<Estimate>(&message)) {
    const auto k = e->stamp.step;
    if (k >= steps_ || k < next_row_) return;
    if (recording_.d_hat.count(e->observer) == 0) return;  // an observer this scenario does not record
    auto& row = rows_[k];
    const auto [it, inserted] = row.estimates.emplace(e->observer, *e);
    if (!inserted && !same(it->second, *e)) conflict("estimate", k);
  } else {
    return;
  }
  write_ready_rows();
}

bool Recorder::ready(const Row& row) const {
  if (!row.output || !row.u) return false;
  for (const auto& o : observers_) {
    if (row.estimates.count(o) == 0) return false;
  }
  return true;
}

void Recorder::write_ready_rows() {
  std::string line;
  bool wrote = false;
  for (auto it = rows_.find(next_row_); it != rows_.end() && ready(it->second); it = rows_.find(next_row_)) {
    const Row& r = it->second;
    line.clear();
    line += std::to_string(next_row_);
    line += ',';
    line += config::format_double(r.output->stamp.t);
    append(line, r.output->x);
    append(line, r.output->y);
    append(line, *r.u);
    line += ',';
    line += r.u_source;
    append(line, r.output->d);
    append(line, r.output->w);
    recording_.t.push_back(r.output->stamp.t);
    recording_.x.push_back(r.output->x);
    recording_.u.push_back(*r.u);
    recording_.d.push_back(r.output->d);
    for (const auto& o : observers_) {
      const auto& e = r.estimates.at(o);
      append(line, e.d_hat);
      append(line, e.w_hat);
      recording_.d_hat[o].push_back(e.d_hat);
    }
    line += '\n';
    if (csv_ != nullptr) *csv_ << line;
    rows_.erase(it);
    ++next_row_;
    wrote = true;
  }
  if (wrote && csv_ != nullptr) csv_->flush();
}

std::string Recorder::waiting_for() const {
  if (complete()) return "nothing";
  const auto it = rows_.find(next_row_);
  const std::string k = std::to_string(next_row_);
  if (it == rows_.end()) return "every sample of step " + k;
  const Row& r = it->second;
  std::string out;
  auto add = [&](const std::string& s) { out += (out.empty() ? "" : ", ") + s; };
  if (!r.output) add("plant output " + k);
  if (!r.u) add("plant output " + std::to_string(next_row_ + 1) + " (the input applied at step " + k + ")");
  for (const auto& o : observers_) {
    if (r.estimates.count(o) == 0) add("estimate '" + o + "' " + k);
  }
  return out;
}

}  // namespace dobcsim::services
