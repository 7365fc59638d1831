#include "dobcsim/sweep/results.h"

#include "dobcsim/config/readers.h"
#include "dobcsim/orchestrator/spawn.h"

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

// The key that pairs case c with the case of another scenario (the same draw and the same values of the keys both
// have): with like == nullptr every setting of c, else only those `like` (a case of the other scenario) also has.
std::string pair_key(const Case& c, const Case* like) {
  std::string k = std::to_string(c.sample);
  for (const auto& st : c.settings) {
    if (like != nullptr && !setting(*like, st.path)) continue;
    k += "|" + st.path + "=" + format_double(st.value);
  }
  return k;
}

// For each case of scenario 0, the index of its partner among the cases of scenario `other`, or npos.
std::vector<std::size_t> partners(const std::vector<Case>& cases, std::size_t other) {
  std::map<std::string, std::size_t> by_key;
  const Case* sample_case = nullptr;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    if (cases[i].scenario != other) continue;
    by_key[pair_key(cases[i], nullptr)] = i;
    sample_case = &cases[i];
  }
  std::vector<std::size_t> out(cases.size(), std::string::npos);
  for (std::size_t i = 0; i < cases.size() && sample_case != nullptr; ++i) {
    if (cases[i].scenario != 0) continue;
    if (const auto j = by_key.find(pair_key(cases[i], sample_case)); j != by_key.end()) out[i] = j->second;
  }
  return out;
}

std::vector<std::optional<double>> grid_values(const SweepSpec& spec, const Case& c) {
  std::vector<std::optional<double>> v;
  for (const auto& g : spec.grid) v.push_back(setting(c, g.path));
  return v;
}

std::string g4(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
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

bool is_metric_form(std::string_view name) {
  const auto dot = name.rfind('.');
  if (dot == std::string_view::npos || dot == 0) return false;
  for (const auto suffix : kMetricSuffixes) {
    if (name.substr(dot + 1) == suffix) return true;
  }
  return false;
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
    // Started but no verdict: dobcsim-run refused the case or died; its error line (runtime::error_line: its own
    // "dobcsim-run: …" report, else the first line with "error", else the last line) is quoted from run.log.
    const std::string line = runtime::log_error_line(dir / "run.log", "dobcsim-run");
    r.status = line.empty() ? CaseResult::Status::Missing : CaseResult::Status::Failed;
    r.verdict = line.empty() ? "not run" : "no verdict; its log says: \"" + line + "\" (" + (dir / "run.log").string() + ")";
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
  for (const auto& k : spec.set) out << ',' << csv_field(k.path);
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
    for (const auto& k : spec.set) {
      out << ',';
      for (const auto& d : c.derived) {
        if (d.path == k.path) out << format_double(d.value);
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
    out << "\nPaired comparison (the same draw and grid values): in how many pairs `" << spec.scenarios[0].name
        << "` has the smaller value, and the median of its value / the other's.\n\n"
        << "| other scenario | metric | pairs | " << spec.scenarios[0].name << " smaller | median ratio |\n|---|---|---:|---:|---:|\n";
    std::vector<std::string> metrics;
    for (const auto& m : summary) {
      if (m.scenario == spec.scenarios[0].name && m.metric[0] == 'x' && m.metric.ends_with(".peak")) metrics.push_back(m.metric);
    }
    for (std::size_t other = 1; other < spec.scenarios.size(); ++other) {
      const auto partner = partners(cases, other);
      for (const auto& metric : metrics) {
        std::size_t pairs = 0, smaller = 0;
        std::vector<double> ratios;
        for (std::size_t i = 0; i < cases.size(); ++i) {
          if (partner[i] == std::string::npos || results[i].status != CaseResult::Status::Ok) continue;
          if (results[partner[i]].status != CaseResult::Status::Ok) continue;
          const auto a = results[i].metric(metric), b = results[partner[i]].metric(metric);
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
    const auto lines = crossovers(spec, pair_points(spec, cases, results));
    if (!lines.empty()) {
      out << "\nAlong the grid (the median ratio " << spec.scenarios[0].name << " / other at each point, of each state's peak):\n\n";
      for (const auto& l : lines) out << "- " << l << "\n";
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

std::vector<PointSummary> summarize_points(const SweepSpec& spec, const std::vector<Case>& cases, const std::vector<CaseResult>& results) {
  std::vector<PointSummary> out;
  if (spec.grid.empty()) return out;
  const auto cols = metric_columns(results);
  // Cases are in scenario, point, draw order (expand), so a point's cases are consecutive.
  for (std::size_t begin = 0; begin < cases.size();) {
    std::size_t end = begin;
    while (end < cases.size() && cases[end].scenario == cases[begin].scenario && cases[end].point == cases[begin].point) ++end;
    for (const auto& metric : cols) {
      PointSummary p;
      p.scenario = spec.scenarios[cases[begin].scenario].name;
      p.metric = metric;
      p.point = cases[begin].point;
      p.grid = grid_values(spec, cases[begin]);
      p.runs = end - begin;
      std::vector<double> v;
      for (std::size_t i = begin; i < end; ++i) {
        if (results[i].status != CaseResult::Status::Ok) continue;
        if (const auto x = results[i].metric(metric)) v.push_back(*x);
      }
      p.n = v.size();
      p.mean = p.q05 = p.q50 = p.q95 = NAN;
      if (!v.empty()) {
        double sum = 0;
        for (double x : v) sum += x;
        p.mean = sum / static_cast<double>(v.size());
        std::sort(v.begin(), v.end());
        p.q05 = quantile(v, 0.05);
        p.q50 = quantile(v, 0.5);
        p.q95 = quantile(v, 0.95);
      }
      out.push_back(std::move(p));
    }
    begin = end;
  }
  return out;
}

std::vector<PairedPoint> pair_points(const SweepSpec& spec, const std::vector<Case>& cases, const std::vector<CaseResult>& results) {
  std::vector<PairedPoint> out;
  if (spec.scenarios.size() < 2) return out;
  const auto cols = metric_columns(results);
  for (std::size_t other = 1; other < spec.scenarios.size(); ++other) {
    const auto partner = partners(cases, other);
    for (std::size_t begin = 0; begin < cases.size() && cases[begin].scenario == 0;) {
      std::size_t end = begin;
      while (end < cases.size() && cases[end].scenario == 0 && cases[end].point == cases[begin].point) ++end;
      for (const auto& metric : cols) {
        PairedPoint p;
        p.scenario = spec.scenarios[0].name;
        p.other = spec.scenarios[other].name;
        p.metric = metric;
        p.point = cases[begin].point;
        p.grid = grid_values(spec, cases[begin]);
        std::vector<double> ratios;
        for (std::size_t i = begin; i < end; ++i) {
          if (partner[i] == std::string::npos || results[i].status != CaseResult::Status::Ok) continue;
          if (results[partner[i]].status != CaseResult::Status::Ok) continue;
          const auto a = results[i].metric(metric), b = results[partner[i]].metric(metric);
          if (!a || !b) continue;
          ++p.pairs;
          p.smaller += *a < *b ? 1 : 0;
          if (*b != 0.0) ratios.push_back(*a / *b);
        }
        p.ratio_q05 = p.ratio_q50 = p.ratio_q95 = NAN;
        if (!ratios.empty()) {
          std::sort(ratios.begin(), ratios.end());
          p.ratio_q05 = quantile(ratios, 0.05);
          p.ratio_q50 = quantile(ratios, 0.5);
          p.ratio_q95 = quantile(ratios, 0.95);
        }
        if (p.pairs > 0) out.push_back(std::move(p));
      }
      begin = end;
    }
  }
  return out;
}

namespace {
std::string number_or_empty(double v) { return std::isnan(v) ? std::string() : format_double(v); }

void grid_fields(std::ostringstream& out, const std::vector<std::optional<double>>& grid) {
  for (const auto& v : grid) {
    out << ',';
    if (v) out << format_double(*v);
  }
}
}  // namespace

std::string by_point_csv(const SweepSpec& spec, const std::vector<PointSummary>& points) {
  std::ostringstream out;
  out << "scenario,point";
  for (const auto& g : spec.grid) out << ',' << csv_field(g.path);
  out << ",metric,runs,n,mean,q05,q50,q95\n";
  for (const auto& p : points) {
    out << csv_field(p.scenario) << ',' << p.point;
    grid_fields(out, p.grid);
    out << ',' << csv_field(p.metric) << ',' << p.runs << ',' << p.n;
    for (double v : {p.mean, p.q05, p.q50, p.q95}) out << ',' << number_or_empty(v);
    out << '\n';
  }
  return out.str();
}

std::string by_point_paired_csv(const SweepSpec& spec, const std::vector<PairedPoint>& paired) {
  std::ostringstream out;
  out << "scenario,other,point";
  for (const auto& g : spec.grid) out << ',' << csv_field(g.path);
  out << ",metric,pairs,smaller,ratio_q05,ratio_q50,ratio_q95\n";
  for (const auto& p : paired) {
    out << csv_field(p.scenario) << ',' << csv_field(p.other) << ',' << p.point;
    grid_fields(out, p.grid);
    out << ',' << csv_field(p.metric) << ',' << p.pairs << ',' << p.smaller;
    for (double v : {p.ratio_q05, p.ratio_q50, p.ratio_q95}) out << ',' << number_or_empty(v);
    out << '\n';
  }
  return out.str();
}

std::string sweep_json(const SweepSpec& spec) {
  using Json = nlohmann::ordered_json;
  auto key = [&](const std::string& path) {
    Json k = Json::object();
    k["key"] = path;
    k["unit"] = spec.unit_of(path);
    return k;
  };
  Json j = Json::object();
  j["name"] = spec.name;
  j["seed"] = spec.seed;
  j["samples"] = spec.samples;
  j["scenarios"] = Json::array();
  for (const auto& s : spec.scenarios) j["scenarios"].push_back(s.name);
  j["grid"] = Json::array();
  for (const auto& g : spec.grid) {
    Json k = key(g.path);
    k["values"] = g.grid;
    j["grid"].push_back(std::move(k));
  }
  j["sampled"] = Json::array();
  for (const auto& s : spec.sampled) j["sampled"].push_back(key(s.path));
  j["set"] = Json::array();
  for (const auto& s : spec.set) {
    Json k = key(s.path);
    k["expression"] = s.expression.text();
    j["set"].push_back(std::move(k));
  }
  return j.dump(2) + "\n";
}

std::vector<std::string> crossovers(const SweepSpec& spec, const std::vector<PairedPoint>& paired) {
  std::vector<std::string> lines;
  if (paired.empty()) return lines;
  std::vector<std::string> others, metrics;
  for (const auto& p : paired) {
    if (std::find(others.begin(), others.end(), p.other) == others.end()) others.push_back(p.other);
    const bool state_peak = p.metric.size() > 1 && p.metric[0] == 'x' && p.metric.ends_with(".peak");
    if (state_peak && std::find(metrics.begin(), metrics.end(), p.metric) == metrics.end()) metrics.push_back(p.metric);
  }
  const std::string& first = paired.front().scenario;
  auto label = [&](std::size_t key) {
    const auto unit = spec.unit_of(spec.grid[key].path);
    return "`" + spec.grid[key].path + "`" + (unit.empty() ? "" : " [" + unit + "]");
  };
  std::size_t several = 0;
  for (const auto& g : spec.grid) several += g.grid.size() > 1 ? 1 : 0;
  std::size_t unchanged = 0;
  for (std::size_t key = 0; key < spec.grid.size(); ++key) {
    if (spec.grid[key].grid.size() < 2) continue;
    for (const auto& other : others) {
      for (const auto& metric : metrics) {
        // The lines along `key`: points with the same values of the other grid keys, ordered by the key's value.
        std::map<std::string, std::vector<std::pair<double, double>>> line;  // other keys' values → (value, ratio)
        for (const auto& p : paired) {
          if (p.other != other || p.metric != metric || !p.grid[key] || std::isnan(p.ratio_q50)) continue;
          std::string rest;
          for (std::size_t k = 0; k < p.grid.size(); ++k) {
            if (k != key && p.grid[k]) rest += (rest.empty() ? "" : ", ") + spec.grid[k].path + " = " + format_double(*p.grid[k]);
          }
          line[rest].emplace_back(*p.grid[key], p.ratio_q50);
        }
        for (auto& [rest, pts] : line) {
          std::sort(pts.begin(), pts.end());
          // Runs of consecutive points with the same winner (ratio < 1: first smaller; = 1 counts as not smaller).
          std::vector<std::pair<bool, std::pair<double, double>>> runs;  // first smaller?, (from, to)
          for (const auto& [v, r] : pts) {
            const bool smaller = r < 1.0;
            if (runs.empty() || runs.back().first != smaller) runs.push_back({smaller, {v, v}});
            else runs.back().second.second = v;
          }
          if (runs.size() == 1 && several > 1) {
            ++unchanged;
            continue;
          }
          std::string text = metric + " vs `" + other + "` along " + label(key) + (rest.empty() ? "" : " (" + rest + ")") + ": ";
          for (std::size_t i = 0; i < runs.size(); ++i) {
            const auto& [smaller, range] = runs[i];
            const std::string who = "`" + (smaller ? first : other) + "` smaller";
            const std::string where = runs.size() == 1 ? " at every value (" + g4(range.first) + " … " + g4(range.second) + ")"
                                      : range.first == range.second ? " at " + g4(range.first)
                                                                    : " from " + g4(range.first) + " to " + g4(range.second);
            text += (i == 0 ? "" : "; ") + who + where;
          }
          lines.push_back(text);
        }
      }
    }
  }
  if (unchanged > 0 && several > 1) {
    lines.push_back(std::to_string(unchanged) + " other lines of the grid have the same scenario smaller at every point (by_point_paired.csv)");
  }
  return lines;
}

}  // namespace dobcsim::sweep
