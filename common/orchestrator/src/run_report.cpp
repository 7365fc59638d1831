#include "dobcsim/orchestrator/run_report.h"

#include "dobcsim/record/metrics.h"

#include <nlohmann/json.hpp>

#include <cstdio>

namespace dobcsim::services {
using nlohmann::ordered_json;

Quality judge_quality(const config::Scenario& s, const runtime::LoopStats& st, const Recorder::HeldInputs& h, std::uint64_t rows) {
  Quality q;
  q.realtime = s.run.mode == config::RunMode::Realtime;
  if (!q.realtime) return q;
  const auto& th = s.run.quality;
  q.max_p99_ms = th.max_latency_p99.value_or(s.time.step / 2) * 1000.0;
  q.stats = st;
  q.held = h;
  q.steps = std::max<std::uint64_t>(1, rows);
  q.miss_fraction = static_cast<double>(st.deadline_misses) / static_cast<double>(q.steps);
  char buf[320];
  if (q.miss_fraction > th.max_miss_fraction) {
    std::snprintf(buf, sizeof buf, "deadline misses %.3g %% of steps (%llu of %llu; at most %.3g %%, run.quality.max_miss_fraction)",
                  100.0 * q.miss_fraction, static_cast<unsigned long long>(st.deadline_misses),
                  static_cast<unsigned long long>(q.steps), 100.0 * th.max_miss_fraction);
    q.reasons.push_back(buf);
  }
  if (!h.started_up && h.rows > 0) {
    q.reasons.push_back("no command came in time: every one of the " + std::to_string(h.rows) + " steps recorded held its input");
  } else if (static_cast<std::int64_t>(h.longest) > th.max_held_steps) {
    std::snprintf(buf, sizeof buf, "an input held for %llu consecutive steps from step %llu (t = %.6g s; at most %lld, run.quality.max_held_steps)",
                  static_cast<unsigned long long>(h.longest), static_cast<unsigned long long>(h.longest_at), s.time.time_of(h.longest_at),
                  static_cast<long long>(th.max_held_steps));
    q.reasons.push_back(buf);
  }
  if (st.samples > 0 && st.latency_p99_ms > q.max_p99_ms) {
    std::snprintf(buf, sizeof buf, "latency p99 %.3g ms (max %.3g ms; at most %.3g ms, run.quality.max_latency_p99)", st.latency_p99_ms,
                  st.latency_max_ms, q.max_p99_ms);
    q.reasons.push_back(buf);
  }
  q.degraded = !q.reasons.empty();
  for (const auto& r : q.reasons) q.figures += (q.figures.empty() ? "" : "; ") + r;
  return q;
}

void Dropped::add(const std::vector<runtime::TopicDrops>& drops) {
  for (const auto& d : drops) {
    const std::string topic(runtime::topic_name(d.topic));
    if (d.unbound > 0) unbound[topic] += d.unbound;
    if (d.malformed > 0) malformed[topic] += d.malformed;
  }
}

namespace {

ordered_json quality_json(const config::Scenario& s, const Quality& q) {
  ordered_json j;
  if (!q.realtime) {
    j["verdict"] = "ok";
    j["reasons"] = ordered_json::array();
    j["why"] = "lockstep: the plant waits for every command, so no deadline can be missed and no input is held; the "
               "results are the loop's exactly (modelled network delay and loss are part of the scenario)";
    return j;
  }
  const auto& th = s.run.quality;
  const auto& st = q.stats;
  const auto& h = q.held;
  j["verdict"] = q.degraded ? "degraded" : "ok";
  j["reasons"] = q.reasons;
  j["thresholds"] = {{"max_miss_fraction", th.max_miss_fraction}, {"max_held_steps", th.max_held_steps}, {"max_latency_p99_ms", q.max_p99_ms}};
  j["measured"] = {{"steps", q.steps},
                   {"deadline_misses", st.deadline_misses},
                   {"miss_fraction", q.miss_fraction},
                   {"held_steps", h.held},
                   {"startup_steps", h.startup},
                   {"max_held_run", h.longest},
                   {"max_held_run_at", {{"step", h.longest_at}, {"t", s.time.time_of(h.longest_at)}}},
                   {"latency_samples", st.samples},
                   {"latency_p50_ms", st.latency_p50_ms},
                   {"latency_p99_ms", st.latency_p99_ms},
                   {"latency_max_ms", st.latency_max_ms}};
  return j;
}

// run.json "signals": every column of recording.csv → {name, unit}, from the scenario's `signals` (declared names,
// and for ucmd, d̂ and ŵ the names of u, d and w with "commanded" or "estimate (OBSERVER)"); undeclared: the
// column's own name and no unit.
ordered_json signals_json(const config::Scenario& s) {
  ordered_json j = ordered_json::object();
  const auto add = [&](const std::string& column, const std::string& name, const std::string& unit) {
    j[column] = {{"name", name}, {"unit", unit}};
  };
  const auto vector = [&](const std::string& prefix, const std::vector<config::SignalName>& declared, Eigen::Index size,
                          const std::string& suffix) {
    for (Eigen::Index i = 0; i < size; ++i) {
      const std::string column = prefix + std::to_string(i + 1);
      const auto k = static_cast<std::size_t>(i);
      if (k < declared.size()) {
        add(column, declared[k].name + suffix, declared[k].unit);
      } else {
        add(column, column, "");
      }
    }
  };
  const auto& m = s.plant.model;
  const auto& sig = s.signals;
  add("step", "step", "");
  add("t", "t", "s");
  vector("x", sig.x, m.states(), "");
  vector("y", sig.y, m.outputs(), "");
  vector("u", sig.u, m.inputs(), "");
  vector("ucmd", sig.u, m.inputs(), " commanded");
  add("controller", "controller", "");
  vector("d", sig.d, s.disturbance.V.rows(), "");
  vector("w", sig.w, s.disturbance.W.rows(), "");
  for (const auto& o : s.observers) {
    vector(o.name + ".dhat", sig.d, s.disturbance.V.rows(), " estimate (" + o.name + ")");
    vector(o.name + ".what", sig.w, s.disturbance.W.rows(), " estimate (" + o.name + ")");
  }
  return j;
}

// Real time: the modelled links, configured beside measured (the receivers' last reports).
ordered_json realtime_network_json(const config::Scenario& s, const std::vector<MeasuredLink>& measured) {
  ordered_json links = ordered_json::array();
  for (const auto& l : measured) {
    ordered_json j;
    j["link"] = l.link;
    j["kind"] = std::string(net::to_string(l.kind));
    j["configured"] = {{"delay_mean_ms", 1e3 * l.configured_delay_mean},
                       {"delay_max_ms", 1e3 * l.configured_delay_max},
                       {"loss_rate", l.configured_loss_rate}};
    if (l.measured) {
      const auto& r = *l.measured;
      j["measured"] = {{"sent", r.sent},
                       {"delivered", r.delivered},
                       {"lost", r.lost},
                       {"late", r.late},
                       {"unarrived", r.unarrived},
                       {"loss_rate", l.measured_loss_rate()},
                       {"delay_ms", {{"mean", r.delay_mean_ms}, {"p50", r.delay_p50_ms}, {"p99", r.delay_p99_ms}, {"max", r.delay_max_ms}}},
                       {"transport_mean_ms", r.transport_mean_ms}};
    } else {
      j["measured"] = nullptr;
      j["why"] = l.kind == net::LinkKind::DisturbanceToPlant
                     ? "applied by the plant's model to segments that come ahead of time, exactly as in lockstep"
                     : "its receiver sent no report";
    }
    links.push_back(std::move(j));
  }
  return {{"seed", s.network.seed},
          {"clock", "steady (monotonic): each sample held from its reception r_k to r_k + tau_k; delays from the sender's write"},
          {"links", links}};
}

}  // namespace

std::string run_json(const config::Scenario& s, const RunReport& report) {
  const RunResult& result = *report.result;
  const bool failed = report.failed;
  ordered_json j;
  j["scenario"] = s.name;
  j["description"] = s.description;
  j["run_id"] = report.run_id;
  j["domain"] = report.domain;
  j["status"] = result.status;  // ok | failed | degraded (a degraded run accepted is ok, its quality degraded)
  j["verdict"] = result.verdict;
  j["notes"] = report.notes;
  // Which metrics file this run has: metrics.json (complete), metrics.partial.json (failed: over the rows recorded)
  j["metrics"] = !failed ? ordered_json("metrics.json") : result.partial_metrics ? ordered_json("metrics.partial.json") : ordered_json(nullptr);
  if (failed) j["failed_at"] = {{"step", report.fail_step}, {"t", s.time.time_of(report.fail_step)}};
  auto q = quality_json(s, report.quality);
  if (report.quality.degraded && !failed) q["accepted"] = report.accepted;
  j["quality"] = q;
  j["mode"] = s.run.mode == config::RunMode::Lockstep ? "lockstep" : "realtime";
  j["security"] = report.pki_dir.empty() ? ordered_json{{"enabled", false}}
                                         : ordered_json{{"enabled", true}, {"pki", report.pki_dir.string()},
                                                        {"protection", config::to_string(s.run.protection)}};
  j["rows"] = result.rows;
  j["steps"] = s.time.steps;
  j["wall_seconds"] = result.wall_seconds;
  j["steps_per_second"] = result.wall_seconds > 0 ? static_cast<double>(result.rows) / result.wall_seconds : 0.0;
  // The loop alone: from the release to the last row recorded, without the components' exit and the files.
  j["loop_seconds"] = result.loop_seconds;
  j["loop_steps_per_second"] = result.loop_seconds > 0 ? static_cast<double>(result.rows) / result.loop_seconds : 0.0;
  // Samples dropped by every member (its last report) and the runner. Never inputs to a result.
  ordered_json unbound = ordered_json::object(), malformed = ordered_json::object();
  for (const auto& [topic, n] : report.dropped.unbound) unbound[topic] = n;
  for (const auto& [topic, n] : report.dropped.malformed) malformed[topic] = n;
  ordered_json refusals = ordered_json::array();
  for (const auto& r : report.refused) refusals.push_back({{"name", r.name}, {"role", std::string(runtime::role_name(r.role))}, {"participant", r.identity}});
  j["dropped"] = {{"unbound", unbound}, {"malformed", malformed}};
  j["refused"] = refusals;
  const auto& st = result.stats;
  j["plant_loop"] = {{"samples", st.samples},
                     {"latency_ms", {{"p50", st.latency_p50_ms}, {"p99", st.latency_p99_ms}, {"max", st.latency_max_ms}}},
                     {"deadline_misses", st.deadline_misses},
                     {"owner_switches", st.owner_switches},
                     {"last_takeover_ms", st.last_takeover_ms}};
  if (s.run.mode == config::RunMode::Realtime && !s.network.empty()) j["network"] = realtime_network_json(s, report.links);
  j["signals"] = signals_json(s);
  return j.dump(2) + "\n";
}

std::string partial_metrics_json(const config::Scenario& s, const record::MetricsAccumulator& acc, std::uint64_t rows_written,
                                 std::uint64_t fail_step, const std::string& verdict) {
  // The rows the recording file holds: a row joined but not written (the write failed) is not the run's.
  // (The recorder's metrics take a row once its write succeeded: they are over exactly these rows.)
  const std::uint64_t rows = std::min<std::uint64_t>(rows_written, acc.samples());
  ordered_json j;
  if (rows > 0) {
    j = ordered_json::parse(record::metrics_json(acc.metrics(), s.name));
  } else {
    j = {{"scenario", s.name}, {"samples", 0}, {"window", {s.metrics.window_start, s.time.duration}},
         {"states", ordered_json::array()}, {"inputs", ordered_json::array()},
         {"estimates", ordered_json::object()}, {"switches", ordered_json::array()}};
  }
  const double t_last = rows > 0 ? acc.last_t() : 0.0;  // [s]
  const bool window_recorded = rows > 0 && t_last >= s.metrics.window_start - 1e-12;
  if (!window_recorded) {  // no recorded row in [window_start, T]: the window's figures do not exist (not 0)
    for (const char* list : {"states", "inputs"}) {
      for (auto& f : j[list]) f["peak_abs"] = f["rms"] = nullptr;
    }
  }
  j["complete"] = false;
  j["failed_at"] = {{"step", fail_step}, {"t", s.time.time_of(fail_step)}};
  j["recorded"] = {{"rows", rows}, {"t", rows > 0 ? ordered_json{acc.first_t(), t_last} : ordered_json(nullptr)}};
  j["window_recorded"] = window_recorded ? ordered_json{s.metrics.window_start, t_last} : ordered_json(nullptr);
  j["verdict"] = verdict;
  return j.dump(2) + "\n";
}

}  // namespace dobcsim::services
