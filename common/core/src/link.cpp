#include "dobcsim/net/link.h"

#include "dobcsim/util/counter_random.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace dobcsim::net {
namespace {

constexpr std::array<std::pair<LinkKind, std::string_view>, 5> kKindNames{{
    {LinkKind::PlantToObserver, "plant->observer"},
    {LinkKind::PlantToController, "plant->controller"},
    {LinkKind::ObserverToController, "observer->controller"},
    {LinkKind::ControllerToPlant, "controller->plant"},
    {LinkKind::DisturbanceToPlant, "disturbance->plant"},
}};

// Streams of a sample's draws.
constexpr std::uint64_t kLossDraw = 0, kChainDraw = 1, kDelayDraws = 2;
// Arrival times within this fraction of h of a sample instant are at the instant (τ = h is one whole step).
constexpr double kInstantTolerance = 1e-9;
// Normal delays are drawn by rejection; the scenario requires max − min ≥ std / 10, so that
// acceptance is above 4 % and this many attempts are never all rejected in practice.
constexpr int kMaxNormalAttempts = 10000;

}  // namespace

std::string_view to_string(LinkKind kind) {
  for (const auto& [k, name] : kKindNames) {
    if (k == kind) return name;
  }
  return "?";
}

std::optional<LinkKind> link_kind_from(std::string_view name) {
  for (const auto& [k, n] : kKindNames) {
    if (n == name) return k;
  }
  return std::nullopt;
}

double DelayModel::bound() const {
  switch (kind) {
    case Kind::Constant: return a;
    case Kind::Uniform: return b;
    case Kind::Normal: return max;
    case Kind::Empirical: return values.empty() ? 0.0 : *std::max_element(values.begin(), values.end());
  }
  return 0.0;
}

double DelayModel::mean() const {
  switch (kind) {
    case Kind::Constant: return a;
    case Kind::Uniform: return 0.5 * (a + b);
    case Kind::Normal: {
      // The normal(μ = a, σ = b) truncated to [min, max]: μ + σ (φ(α) − φ(β)) / (Φ(β) − Φ(α)), α, β the bounds in σ.
      if (!(b > 0.0)) return a;
      const auto phi = [](double z) { return std::exp(-0.5 * z * z) / std::sqrt(2.0 * M_PI); };
      const auto Phi = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
      const double lo = (min - a) / b, hi = (max - a) / b, mass = Phi(hi) - Phi(lo);
      return mass > 0.0 ? a + b * (phi(lo) - phi(hi)) / mass : 0.5 * (min + max);
    }
    case Kind::Empirical: {
      double sum = 0.0;
      for (const double v : values) sum += v;
      return values.empty() ? 0.0 : sum / static_cast<double>(values.size());
    }
  }
  return 0.0;
}

double LossModel::stationary_rate() const {
  switch (kind) {
    case Kind::None: return 0.0;
    case Kind::Bernoulli: return p;
    case Kind::GilbertElliott: return p + r > 0.0 ? (r * loss_good + p * loss_bad) / (p + r) : loss_good;
  }
  return 0.0;
}

const LinkSpec* NetworkSettings::find(LinkKind kind) const {
  for (const auto& [k, spec] : links) {
    if (k == kind) return &spec;
  }
  return nullptr;
}

std::string instance_name(std::string_view from, std::string_view to) {
  return std::string(from) + "->" + std::string(to);
}

std::optional<LinkModel> link_model(const NetworkSettings& network, LinkKind kind, std::string_view from, std::string_view to) {
  const LinkSpec* spec = network.find(kind);
  if (spec == nullptr) return std::nullopt;
  return LinkModel(*spec, network.seed, instance_name(from, to));
}

LinkModel::LinkModel(LinkSpec spec, std::uint64_t seed, std::string instance)
    : spec_(std::move(spec)), instance_(std::move(instance)), key_(util::draw_bits(seed, {util::fnv1a(instance_)})) {}

double LinkModel::uniform(std::uint64_t k, std::uint64_t stream) const {
  return util::open_unit(util::draw_bits(key_, {k, stream}));
}

double LinkModel::draw_delay(std::uint64_t k) const {
  const auto& d = spec_.delay;
  switch (d.kind) {
    case DelayModel::Kind::Constant: return d.a;
    case DelayModel::Kind::Uniform: return d.a + (d.b - d.a) * uniform(k, kDelayDraws);
    case DelayModel::Kind::Empirical: {
      const auto n = d.values.size();
      return d.values[std::min(n - 1, static_cast<std::size_t>(uniform(k, kDelayDraws) * static_cast<double>(n)))];
    }
    case DelayModel::Kind::Normal: {
      if (d.b == 0.0) return std::clamp(d.a, d.min, d.max);
      for (int i = 0; i < kMaxNormalAttempts; ++i) {  // Box–Muller, rejected outside [min, max]
        const auto s = kDelayDraws + 2 * static_cast<std::uint64_t>(i);
        const double z = std::sqrt(-2.0 * std::log(uniform(k, s))) * std::cos(2.0 * M_PI * uniform(k, s + 1));
        const double tau = d.a + d.b * z;
        if (tau >= d.min && tau <= d.max) return tau;
      }
      throw std::runtime_error("link " + instance_ + ": no normal delay in [min, max] after " +
                               std::to_string(kMaxNormalAttempts) + " draws at sample " + std::to_string(k));
    }
  }
  return 0.0;
}

bool LinkModel::bad_at(std::uint64_t k) {
  if (k < chain_k_) {  // asked for the past: walk again from the start (G at sample 0)
    chain_k_ = 0;
    chain_bad_ = false;
  }
  for (; chain_k_ < k; ++chain_k_) {
    if (uniform(chain_k_, kChainDraw) < (chain_bad_ ? spec_.loss.r : spec_.loss.p)) chain_bad_ = !chain_bad_;
  }
  return chain_bad_;
}

Fate LinkModel::fate(std::uint64_t k) {
  const auto& loss = spec_.loss;
  double p_lost = 0.0;
  if (loss.kind == LossModel::Kind::Bernoulli) p_lost = loss.p;
  if (loss.kind == LossModel::Kind::GilbertElliott) p_lost = bad_at(k) ? loss.loss_bad : loss.loss_good;
  if (p_lost > 0.0 && uniform(k, kLossDraw) < p_lost) return {true, 0.0};
  return {false, draw_delay(k)};
}

LinkQueue::LinkQueue(std::optional<LinkModel> model, double step, Receiver receiver, bool keep_delays)
    : model_(std::move(model)), h_(step), receiver_(receiver), keep_delays_(keep_delays) {
  if (!(h_ > 0.0)) throw std::invalid_argument("link queue: the step must be positive");
}

bool LinkQueue::send(std::uint64_t k) {
  ++counts_.sent;
  const Fate f = model_ ? model_->fate(k) : Fate{};
  if (f.lost) {
    ++counts_.lost;
    return false;
  }
  if (model_ && keep_delays_) counts_.delays.push_back(f.delay);
  // a_k = t_k + τ = t_{k+n} + θ, 0 ≤ θ < h
  auto n = static_cast<std::uint64_t>(std::floor(f.delay / h_ + kInstantTolerance));
  double theta = f.delay - static_cast<double>(n) * h_;
  if (theta < kInstantTolerance * h_) theta = 0.0;
  InFlight item{k + n, theta, k};
  if (receiver_ == Receiver::SampleInstants) item = {k + n + (theta > 0.0 ? 1 : 0), 0.0, k};
  auto before = [](const InFlight& x, const InFlight& y) {
    return std::tie(x.step, x.offset, x.sample) < std::tie(y.step, y.offset, y.sample);
  };
  in_flight_.insert(std::upper_bound(in_flight_.begin(), in_flight_.end(), item, before), item);
  return true;
}

std::vector<Arrival> LinkQueue::due(std::uint64_t k) {
  std::vector<Arrival> out;
  while (!in_flight_.empty() && in_flight_.front().step <= k) {
    const auto item = in_flight_.front();
    in_flight_.pop_front();
    if (newest_ && item.sample <= *newest_) {
      ++counts_.late;  // a newer sample arrived first
      continue;
    }
    const double offset = item.step < k ? 0.0 : item.offset;
    if (!out.empty() && out.back().offset == offset) {
      ++counts_.late;  // arrived together with this newer one: never in effect
      out.pop_back();
      --counts_.delivered;
    }
    out.push_back({item.sample, offset});
    ++counts_.delivered;
    newest_ = item.sample;
  }
  return out;
}

std::optional<std::uint64_t> LinkQueue::take(std::uint64_t k) {
  const auto arrivals = due(k);
  if (arrivals.empty()) return std::nullopt;
  return arrivals.back().sample;
}

void LinkQueue::finish() {
  counts_.unarrived += in_flight_.size();
  in_flight_.clear();
}

TimedLinkQueue::TimedLinkQueue(LinkModel model) : model_(std::move(model)) {}

bool TimedLinkQueue::send(std::uint64_t k, double received, double transport) {
  if (last_sent_ && k <= *last_sent_) return false;  // a re-send of a sample already through the model
  last_sent_ = k;
  ++counts_.sent;
  const Fate f = model_.fate(k);
  if (f.lost) {
    ++counts_.lost;
    return false;
  }
  const Held item{received + f.delay, received, std::max(0.0, transport), k};
  const auto before = [](const Held& x, const Held& y) { return std::tie(x.at, x.sample) < std::tie(y.at, y.sample); };
  held_.insert(std::upper_bound(held_.begin(), held_.end(), item, before), item);
  return true;
}

void TimedLinkQueue::use(const Held& h, double when) {
  ++counts_.delivered;
  newest_ = h.sample;
  delays_.add(std::max(0.0, when - h.received) + h.transport);
  transport_.add(h.transport);
}

std::optional<std::uint64_t> TimedLinkQueue::take(double now) {
  std::optional<Held> best;
  while (!held_.empty() && held_.front().at <= now) {
    const Held h = held_.front();
    held_.pop_front();
    if ((newest_ && h.sample <= *newest_) || (best && h.sample <= best->sample)) {
      ++counts_.late;  // a newer sample was used, or is used now
      continue;
    }
    if (best) ++counts_.late;  // overtaken by h, due by the same instant
    best = h;
  }
  if (!best) return std::nullopt;
  use(*best, now);
  return best->sample;
}

std::vector<TimedArrival> TimedLinkQueue::due(double until) {
  std::vector<TimedArrival> out;
  while (!held_.empty() && held_.front().at < until) {
    const Held h = held_.front();
    held_.pop_front();
    if (newest_ && h.sample <= *newest_) {
      ++counts_.late;
      continue;
    }
    use(h, h.at);
    out.push_back({h.sample, h.at});
  }
  return out;
}

void TimedLinkQueue::finish() {
  counts_.unarrived += held_.size();
  held_.clear();
}

LinkCounts replay(LinkKind kind, LinkModel model, double step, std::uint64_t first, std::uint64_t last) {
  if (kind == LinkKind::DisturbanceToPlant) {  // every segment is used: delayed, or replaced by the held value
    LinkCounts c;
    for (std::uint64_t k = first; k < last; ++k) {
      const Fate f = model.fate(k);
      ++c.sent;
      if (f.lost) {
        ++c.lost;
      } else {
        ++c.delivered;
        c.delays.push_back(f.delay);
      }
    }
    return c;
  }
  const auto receiver = kind == LinkKind::ControllerToPlant ? LinkQueue::Receiver::EventDriven : LinkQueue::Receiver::SampleInstants;
  LinkQueue queue(std::move(model), step, receiver, true);
  for (std::uint64_t k = first; k < last; ++k) {
    queue.send(k);
    queue.due(k);
  }
  queue.finish();
  return queue.counts();
}

}  // namespace dobcsim::net
