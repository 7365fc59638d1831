#include "dobcsim/sweep/results.h"

#include "dobcsim/config/readers.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace dobcsim::sweep {
namespace fs = std::filesystem;
using config::format_double;

namespace {
std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + p.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// The settings of a case by key path.
std::optional<double> setting(const Case& c, const std::string& path) {
  for (const auto& s : c.settings) {
    if (s.path == path) return s.value;
  }
  return std::nullopt;
}

// Metric columns: every metric name of every ok case, in order of first appearance.
std::vector<std::string> metric_columns(const std::vector<CaseResult>& results) {
  std::vector<std::string> cols;
  std::set<std::string> seen;
  for (const auto& r : results) {
    for (const auto& [name, v] : r.metrics) {
      if (seen.insert(name).second) cols.push_back(name);
    }
  }
  return cols;
}
}  // namespace

std::optional<double> CaseResult::metric(const std::string& name) const {
  for (const auto& [n, v] : metrics) {
    if (n == name) return v;
  }
  return std::nullopt;
}

std::string_view status_name(CaseResult::Status s) {
  switch (s) {
    case CaseResult::Status::Ok: return "ok";
    case CaseResult::Status::Failed: return "failed";
    case CaseResult::Status::Missing: return "missing";
  }
  return "?";
}

std::vector<std::pair<std::string, double>> flatten_metrics(const std::string& text) {
  const auto j = nlohmann::json::parse(text);
  std::vector<std::pair<std::string, double>> out;
  for (const char* group : {"states", "inputs"}) {
    for (const auto& s : j.at(group)) {
      const std::string name = s.at("name");
      out.emplace_back(name + ".peak", s.at("peak_abs").get<double>());
      out.emplace_back(name + ".rms", s.at("rms").get<double>());
      out.emplace_back(name + ".peak_all", s.at("peak_abs_all").get<double>());
    }
  }
  for (const auto& [observer, e] : j.at("estimates").items()) out.emplace_back(observer + ".max_abs_error", e.at("max_abs_error").get<double>());
  if (const auto net = j.find("network"); net != j.end()) {
    for (const auto& [link, f] : net->items()) {
      out.emplace_back(link + ".loss_rate", f.at("loss_rate").get<double>());
      out.emplace_back(link + ".delay_mean", f.at("delay_s").at("mean").get<double>());
    }
  }
  return out;
}

CaseResult read_case_result(const fs::path& dir) {
  CaseResult r;
  if (!fs::exists(dir / "run.json")) {
    // Started but no verdict: dobcsim-run refused the case or died; its last words are in run.log.
    std::string last;
    if (std::ifstream log(dir / "run.log"); log) {
      for (std::string line; std::getline(log, line);) {
        if (!line.empty()) last = line;
      }
    }
    r.status = last.empty() ? CaseResult::Status::Missing : CaseResult::Status::Failed;
    r.verdict = last.empty() ? "not run" : last;
    return r;
  }
  try {
    const auto run = nlohmann::json::parse(read_text(dir / "run.json"));
    r.verdict = run.value("verdict", "");
    if (run.value("status", "") != "ok") {
      r.status = CaseResult::Status::Failed;
      return r;
    }
    r.metrics = flatten_metrics(read_text(dir / "metrics.json"));
    r.status = CaseResult::Status::Ok;
  } catch (const std::exception& e) {
    r.status = CaseResult::Status::Failed;
    r.metrics.clear();
    r.verdict = std::string("unreadable results in ") + dir.string() + ": " + e.what();
  }
  return r;
}

double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) throw std::invalid_argument("quantile of no values");
  const double h = (static_cast<double>(sorted.size()) - 1.0) * q;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const auto hi = std::min(sorted.size() - 1, lo + 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

std::vector<MetricSummary> summarize(const SweepSpec& spec, const std::vector<Case>& cases, const std::vector<CaseResult>& results) {
  std::vector<MetricSummary> out;
  const auto cols = metric_columns(results);
  for (std::size_t si = 0; si < spec.scenarios.size(); ++si) {
    for (const auto& metric : cols) {
      std::vector<double> v;
      double worst = -INFINITY;
      std::string worst_case;
      for (std::size_t i = 0; i < cases.size(); ++i) {
        if (cases[i].scenario != si || results[i].status != CaseResult::Status::Ok) continue;
        if (const auto x = results[i].metric(metric)) {
          v.push_back(*x);
          if (*x > worst) {
            worst = *x;
            worst_case = cases[i].id;
          }
        }
      }
      if (v.empty()) continue;
      MetricSummary m;
      m.scenario = spec.scenarios[si].name;
      m.metric = metric;
      m.n = v.size();
      double sum = 0;
      for (double x : v) sum += x;
      m.mean = sum / static_cast<double>(v.size());
      double ss = 0;
      for (double x : v) ss += (x - m.mean) * (x - m.mean);
      m.std = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
      std::sort(v.begin(), v.end());
      m.min = v.front();
      m.max = v.back();
      m.q05 = quantile(v, 0.05);
      m.q50 = quantile(v, 0.5);
      m.q95 = quantile(v, 0.95);
      m.worst_case = worst_case;
      out.push_back(m);
    }
  }
  return out;
}

std::string results_csv(const SweepSpec& spec, const std::vector<Case>& cases, const std::vector<CaseResult>& results) {
  const auto cols = metric_columns(results);
  std::ostringstream out;
  out << "case,scenario,point,sample,status";
  for (const auto& k : spec.grid) out << ',' << csv_field(k.path);
  for (const auto& k : spec.sampled) out << ',' << csv_field(k.path);
  for (const auto& c : cols) out << ',' << csv_field(c);
  out << '\n';
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& c = cases[i];
    out << csv_field(c.id) << ',' << csv_field(spec.scenarios[c.scenario].name) << ',' << c.point << ',' << c.sample << ','
        << status_name(results[i].status);
    for (const auto* keys : {&spec.grid, &spec.sampled}) {
      for (const auto& k : *keys) {
        out << ',';
        if (const auto v = setting(c, k.path)) out << format_double(*v);
      }
    }
    for (const auto& name : cols) {
      out << ',';
      if (const auto v = results[i].metric(name)) out << format_double(*v);
    }
    out << '\n';
  }
  return out.str();
}

std::string summary_csv(const std::vector<MetricSummary>& summary) {
  std::ostringstream out;
  out << "scenario,metric,n,mean,std,min,q05,q50,q95,max,worst_case\n";
  for (const auto& m : summary) {
    out << csv_field(m.scenario) << ',' << csv_field(m.metric) << ',' << m.n;
    for (double v : {m.mean, m.std, m.min, m.q05, m.q50, m.q95, m.max}) out << ',' << format_double(v);
    out << ',' << csv_field(m.worst_case) << '\n';
  }
  return out.str();
}

std::string summary_md(const SweepSpec& spec, const std::vector<Case>& cases, const std::vector<CaseResult>& results,
                       const std::vector<MetricSummary>& summary) {
  auto g = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return std::string(buf);
  };
  std::ostringstream out;
  std::map<CaseResult::Status, std::size_t> count;
  for (const auto& r : results) ++count[r.status];
  out << "# Sweep " << spec.name << "\n\n"
      << cases.size() << " runs: " << count[CaseResult::Status::Ok] << " ok, " << count[CaseResult::Status::Failed] << " failed, "
      << count[CaseResult::Status::Missing] << " missing. Varied: ";
  std::string varied;
  for (const auto& k : spec.grid) varied += (varied.empty() ? "" : ", ") + ("`" + k.path + "` (grid of " + std::to_string(k.grid.size()) + ")");
  for (const auto& k : spec.sampled) varied += (varied.empty() ? "" : ", ") + ("`" + k.path + "` (" + std::to_string(spec.samples) + " draws)");
  out << (varied.empty() ? std::string("nothing") : varied) << "; seed " << spec.seed << ".\n\n";
  out << "Peak and RMS of each state over the metrics window, over the runs of each scenario:\n\n"
      << "| scenario | metric | n | mean | std | min | q05 | median | q95 | max (worst case) |\n"
      << "|---|---|---:|---:|---:|---:|---:|---:|---:|---|\n";
  for (const auto& m : summary) {
    const bool state = m.metric.size() > 1 && m.metric[0] == 'x' &&
                       (m.metric.ends_with(".peak") || m.metric.ends_with(".rms"));
    if (!state) continue;
    out << "| " << m.scenario << " | " << m.metric << " | " << m.n << " | " << g(m.mean) << " | " << g(m.std) << " | " << g(m.min)
        << " | " << g(m.q05) << " | " << g(m.q50) << " | " << g(m.q95) << " | " << g(m.max) << " (" << m.worst_case << ") |\n";
  }
  // Paired: the same draw and the same values of the keys both scenarios have, under the first scenario and another.
  if (spec.scenarios.size() > 1) {
    auto pair_key = [](const Case& c, const Case* like) {
      std::string k = std::to_string(c.sample);
      for (const auto& st : c.settings) {
        if (like != nullptr && !setting(*like, st.path)) continue;
        k += "|" + st.path + "=" + format_double(st.value);
      }
      return k;
    };
    out << "\nPaired comparison (the same draw and grid values): in how many pairs `" << spec.scenarios[0].name
        << "` has the smaller value, and the median of its value / the other's.\n\n"
        << "| other scenario | metric | pairs | " << spec.scenarios[0].name << " smaller | median ratio |\n|---|---|---:|---:|---:|\n";
    std::vector<std::string> metrics;
    for (const auto& m : summary) {
      if (m.scenario == spec.scenarios[0].name && m.metric[0] == 'x' && m.metric.ends_with(".peak")) metrics.push_back(m.metric);
    }
    for (std::size_t other = 1; other < spec.scenarios.size(); ++other) {
      std::map<std::string, std::size_t> by_key;
      const Case* sample_case = nullptr;
      for (std::size_t i = 0; i < cases.size(); ++i) {
        if (cases[i].scenario != other) continue;
        by_key[pair_key(cases[i], nullptr)] = i;
        sample_case = &cases[i];
      }
      for (const auto& metric : metrics) {
        std::size_t pairs = 0, smaller = 0;
        std::vector<double> ratios;
        for (std::size_t i = 0; i < cases.size() && sample_case != nullptr; ++i) {
          if (cases[i].scenario != 0 || results[i].status != CaseResult::Status::Ok) continue;
          const auto j = by_key.find(pair_key(cases[i], sample_case));
          if (j == by_key.end() || results[j->second].status != CaseResult::Status::Ok) continue;
          const auto a = results[i].metric(metric), b = results[j->second].metric(metric);
          if (!a || !b) continue;
          ++pairs;
          smaller += *a < *b ? 1 : 0;
          if (*b != 0.0) ratios.push_back(*a / *b);
        }
        if (pairs == 0) continue;
        std::sort(ratios.begin(), ratios.end());
        out << "| " << spec.scenarios[other].name << " | " << metric << " | " << pairs << " | " << smaller << " | "
            << (ratios.empty() ? std::string("–") : g(quantile(ratios, 0.5))) << " |\n";
      }
    }
  }
  std::size_t listed = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    if (results[i].status == CaseResult::Status::Ok) continue;
    if (listed++ == 0) out << "\nRuns without results:\n\n";
    if (listed > 50) {
      out << "- … (results.csv lists all)\n";
      break;
    }
    out << "- " << cases[i].id << ": " << status_name(results[i].status) << " — " << results[i].verdict << "\n";
  }
  return out.str();
}

}  // namespace dobcsim::sweep
