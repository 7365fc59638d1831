#include "dobcsim/record/network_report.h"

#include "dobcsim/config/readers.h"

#include <algorithm>
#include <numeric>

namespace dobcsim::record {

std::vector<LinkInstance> link_instances(const config::Scenario& s) {
  std::vector<LinkInstance> out;
  const auto& net = s.network;
  const auto N = s.time.steps;
  for (const auto& o : s.observers) {
    if (net.find(net::LinkKind::PlantToObserver)) out.push_back({net::LinkKind::PlantToObserver, "plant", o.name, N + 1});
  }
  for (const auto& c : s.controllers) {
    const auto kind = c.needs_estimate() ? net::LinkKind::ObserverToController : net::LinkKind::PlantToController;
    if (net.find(kind)) out.push_back({kind, c.needs_estimate() ? c.observer : "plant", c.name, N});
  }
  if (net.find(net::LinkKind::ControllerToPlant)) out.push_back({net::LinkKind::ControllerToPlant, "controller", "plant", N});
  if (net.find(net::LinkKind::DisturbanceToPlant)) out.push_back({net::LinkKind::DisturbanceToPlant, "disturbance", "plant", N + 1});
  return out;
}

namespace {
double quantile_of_sorted(const std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const auto i = static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size() - 1), std::floor(q * static_cast<double>(v.size()))));
  return v[i];
}
}  // namespace

std::vector<LinkFigures> link_figures(const config::Scenario& s) {
  std::vector<LinkFigures> out;
  for (const auto& li : link_instances(s)) {
    auto model = *net::link_model(s.network, li.kind, li.from, li.to);
    auto c = net::replay(li.kind, std::move(model), s.time.step, 0, li.samples);
    LinkFigures f;
    f.link = net::instance_name(li.from, li.to);
    f.kind = std::string(net::to_string(li.kind));
    f.sent = c.sent;
    f.delivered = c.delivered;
    f.lost = c.lost;
    f.late = c.late;
    f.unarrived = c.unarrived;
    if (!c.delays.empty()) {
      std::sort(c.delays.begin(), c.delays.end());
      f.delay_mean = std::accumulate(c.delays.begin(), c.delays.end(), 0.0) / static_cast<double>(c.delays.size());
      f.delay_p50 = quantile_of_sorted(c.delays, 0.50);
      f.delay_p99 = quantile_of_sorted(c.delays, 0.99);
      f.delay_max = c.delays.back();
    }
    out.push_back(f);
  }
  return out;
}

void network_csv(const config::Scenario& s, const std::function<void(std::string_view)>& sink) {
  constexpr std::size_t kBlock = 1 << 16;  // bytes of rows handed to the sink at once
  const auto instances = link_instances(s);
  std::vector<net::LinkModel> models;
  std::string out = "step";
  for (const auto& li : instances) {
    models.push_back(*net::link_model(s.network, li.kind, li.from, li.to));
    out += "," + net::instance_name(li.from, li.to);
  }
  out += "\n";
  for (std::uint64_t k = 0; k < s.time.steps; ++k) {  // the rows of recording.csv
    out += std::to_string(k);
    for (std::size_t i = 0; i < instances.size(); ++i) {
      out += ",";
      if (k >= instances[i].samples) continue;
      const auto f = models[i].fate(k);
      if (!f.lost) out += config::format_double(f.delay);
    }
    out += "\n";
    if (out.size() >= kBlock) {
      sink(out);
      out.clear();
    }
  }
  if (!out.empty()) sink(out);
}

std::string network_csv(const config::Scenario& s) {
  std::string out;
  network_csv(s, [&out](std::string_view block) { out += block; });
  return out;
}

}  // namespace dobcsim::record
