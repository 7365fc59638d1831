// Network links (net/link.h): the draws against their closed-form statistics, and the receivers' rules against a
// brute-force statement of them.
#include "dobcsim/net/link.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

namespace dobcsim::net {
namespace {

constexpr double kH = 0.001;

DelayModel delay(DelayModel::Kind kind, double a, double b = 0.0, double min = 0.0, double max = 0.0) {
  DelayModel d;
  d.kind = kind;
  d.a = a;
  d.b = b;
  d.min = min;
  d.max = max;
  return d;
}

LinkSpec delay_spec(DelayModel d) {
  LinkSpec s;
  s.delay = std::move(d);
  return s;
}

TEST(Link, DrawsArePureFunctionsOfSeedInstanceAndSample) {
  LinkSpec s = delay_spec(delay(DelayModel::Kind::Uniform, 0.0, 0.01));
  s.loss = {LossModel::Kind::Bernoulli, 0.3};
  LinkModel a(s, 7, "dob->dobc"), b(s, 7, "dob->dobc"), other(s, 7, "plant->dob"), reseeded(s, 8, "dob->dobc");
  std::vector<Fate> forwards;
  for (std::uint64_t k = 0; k < 1000; ++k) forwards.push_back(b.fate(k));
  int same_other = 0, same_seed = 0;
  for (std::uint64_t k = 1000; k-- > 0;) {  // asked backwards: the draws of k do not depend on the order
    const auto fa = a.fate(k), fb = forwards[k];
    EXPECT_EQ(fa.lost, fb.lost);
    EXPECT_EQ(fa.delay, fb.delay);
    const auto fo = other.fate(k), fr = reseeded.fate(k);
    same_other += fo.lost == fa.lost && fo.delay == fa.delay;
    same_seed += fr.lost == fa.lost && fr.delay == fa.delay;
  }
  // Only lost-and-lost coincidences (p² = 9 %) can agree: the delays of two realisations never coincide.
  EXPECT_LT(same_other, 150);
  EXPECT_LT(same_seed, 150);
}

// Mean and variance of n draws against the distribution's, within 5 standard errors.
void expect_moments(const std::vector<double>& v, double mean, double var) {
  const double n = static_cast<double>(v.size());
  const double m = std::accumulate(v.begin(), v.end(), 0.0) / n;
  double s2 = 0.0;
  for (const double x : v) s2 += (x - m) * (x - m);
  s2 /= n - 1.0;
  EXPECT_NEAR(m, mean, 5.0 * std::sqrt(var / n));
  EXPECT_NEAR(s2, var, 5.0 * var * std::sqrt(2.0 / n) + 1e-18);
}

std::vector<double> delays(LinkSpec s, std::uint64_t n) {
  LinkModel m(std::move(s), 11, "a->b");
  std::vector<double> v;
  for (std::uint64_t k = 0; k < n; ++k) v.push_back(m.fate(k).delay);
  return v;
}

TEST(Link, UniformNormalAndEmpiricalDelaysHaveTheirMoments) {
  const auto u = delays(delay_spec(delay(DelayModel::Kind::Uniform, 0.002, 0.010)), 200000);
  expect_moments(u, 0.006, 0.008 * 0.008 / 12.0);
  EXPECT_GE(*std::min_element(u.begin(), u.end()), 0.002);
  EXPECT_LE(*std::max_element(u.begin(), u.end()), 0.010);

  // Normal(μ, σ) truncated symmetrically to μ ± σ: mean μ, variance σ²(1 − 2φ(1)/(2Φ(1) − 1)).
  const DelayModel n = delay(DelayModel::Kind::Normal, 0.02, 0.005, 0.015, 0.025);
  const auto v = delays(delay_spec(n), 200000);
  const double phi1 = std::exp(-0.5) / std::sqrt(2.0 * M_PI), Phi1 = 0.5 * std::erfc(-1.0 / std::sqrt(2.0));
  expect_moments(v, 0.02, 0.005 * 0.005 * (1.0 - 2.0 * phi1 / (2.0 * Phi1 - 1.0)));
  EXPECT_GE(*std::min_element(v.begin(), v.end()), 0.015);
  EXPECT_LE(*std::max_element(v.begin(), v.end()), 0.025);

  DelayModel e;
  e.kind = DelayModel::Kind::Empirical;
  e.values = {0.001, 0.003, 0.007};
  std::map<double, int> hits;
  for (const double x : delays(delay_spec(e), 90000)) ++hits[x];
  ASSERT_EQ(hits.size(), 3u);
  for (const auto& [x, count] : hits) EXPECT_NEAR(count, 30000, 5.0 * std::sqrt(90000 * (1.0 / 3) * (2.0 / 3))) << x;
}

TEST(Link, BernoulliAndGilbertElliottLossHaveTheirRatesAndBursts) {
  LinkSpec b;
  b.loss = {LossModel::Kind::Bernoulli, 0.2};
  LinkModel mb(b, 3, "a->b");
  const std::uint64_t n = 200000;
  std::uint64_t lost = 0;
  for (std::uint64_t k = 0; k < n; ++k) lost += mb.fate(k).lost;
  EXPECT_NEAR(static_cast<double>(lost) / n, 0.2, 5.0 * std::sqrt(0.2 * 0.8 / n));

  // Gilbert–Elliott with loss only in B: bursts are the stays in B, geometric with mean 1/r; rate p/(p + r).
  LinkSpec g;
  g.loss = {LossModel::Kind::GilbertElliott, 0.01, 0.25, 0.0, 1.0};
  EXPECT_DOUBLE_EQ(g.loss.stationary_rate(), 0.01 / 0.26);
  LinkModel mg(g, 3, "a->b");
  std::uint64_t lost_g = 0, bursts = 0;
  bool previous = false;
  for (std::uint64_t k = 0; k < 1000000; ++k) {
    const bool l = mg.fate(k).lost;
    lost_g += l;
    bursts += l && !previous;
    previous = l;
  }
  EXPECT_NEAR(static_cast<double>(lost_g) / 1e6, 0.01 / 0.26, 0.003);
  EXPECT_NEAR(static_cast<double>(lost_g) / static_cast<double>(bursts), 1.0 / 0.25, 0.15);
  // The chain is memoised forwards; asking for the past walks it again and gives the same answers.
  EXPECT_EQ(mg.fate(17).lost, LinkModel(g, 3, "a->b").fate(17).lost);
}

// The rule at the sample instants, stated directly: at step k the receiver has the newest j ≤ k, not lost, with
// j + ⌈τ_j/h⌉ ≤ k; it is new if newer than what it had.
TEST(Link, SampleInstantReceiversGetTheNewestArrivedSampleAndCountTheRest) {
  LinkSpec s = delay_spec(delay(DelayModel::Kind::Uniform, 0.0, 0.0045));
  s.loss = {LossModel::Kind::Bernoulli, 0.1};
  const std::uint64_t n = 5000;
  LinkModel truth(s, 5, "plant->dob");
  std::vector<Fate> fates;
  for (std::uint64_t k = 0; k < n; ++k) fates.push_back(truth.fate(k));
  LinkQueue q(LinkModel(s, 5, "plant->dob"), kH, LinkQueue::Receiver::SampleInstants);
  std::optional<std::uint64_t> had;
  std::uint64_t used = 0, lost = 0;
  for (std::uint64_t k = 0; k < n; ++k) {
    q.send(k);
    std::optional<std::uint64_t> newest;
    for (std::uint64_t j = 0; j <= k; ++j) {
      if (!fates[j].lost && j + static_cast<std::uint64_t>(std::ceil(fates[j].delay / kH - 1e-9)) <= k) newest = j;
    }
    const auto expected = newest && (!had || *newest > *had) ? newest : std::nullopt;
    ASSERT_EQ(q.take(k), expected) << "step " << k;
    if (expected) {
      had = expected;
      ++used;
    }
    lost += fates[k].lost;
  }
  q.finish();
  EXPECT_EQ(q.counts().sent, n);
  EXPECT_EQ(q.counts().delivered, used);
  EXPECT_EQ(q.counts().lost, lost);
  EXPECT_EQ(q.counts().sent, q.counts().delivered + q.counts().lost + q.counts().late + q.counts().unarrived);
  EXPECT_GT(q.counts().late, 0u);  // delays up to 4.5 h overtake each other
}

TEST(Link, EventDrivenArrivalsKeepTheirTimeInsideTheInterval) {
  LinkQueue q(LinkModel(delay_spec(delay(DelayModel::Kind::Constant, 2.5 * kH)), 1, "controller->plant"), kH,
              LinkQueue::Receiver::EventDriven);
  for (std::uint64_t k = 0; k < 10; ++k) {
    q.send(k);
    const auto due = q.due(k);
    if (k < 2) {
      EXPECT_TRUE(due.empty());
      continue;
    }
    ASSERT_EQ(due.size(), 1u);
    EXPECT_EQ(due[0].sample, k - 2);
    EXPECT_NEAR(due[0].offset, 0.5 * kH, 1e-15);
  }
  // Samples 8 and 9 would arrive after the end (at 10.5 h and 11.5 h): unarrived, not late (none was overtaken).
  q.finish();
  EXPECT_EQ(q.counts().sent, 10u);
  EXPECT_EQ(q.counts().delivered, 8u);
  EXPECT_EQ(q.counts().late, 0u);
  EXPECT_EQ(q.counts().unarrived, 2u);
  // A delay of exactly one step arrives at the next instant, not inside the interval before it.
  LinkQueue whole(LinkModel(delay_spec(delay(DelayModel::Kind::Constant, kH)), 1, "c->plant"), kH, LinkQueue::Receiver::EventDriven);
  whole.send(0);
  EXPECT_TRUE(whole.due(0).empty());
  whole.send(1);
  const auto due = whole.due(1);
  ASSERT_EQ(due.size(), 1u);
  EXPECT_EQ(due[0].sample, 0u);
  EXPECT_EQ(due[0].offset, 0.0);
}

TEST(Link, APerfectLinkDeliversEverySampleAtItsOwnInstant) {
  LinkQueue q(std::nullopt, kH, LinkQueue::Receiver::SampleInstants);
  for (std::uint64_t k = 0; k < 100; ++k) {
    ASSERT_TRUE(q.send(k));
    ASSERT_EQ(q.take(k), k);
  }
  EXPECT_EQ(q.counts().delivered, 100u);
}

// Real time (TimedLinkQueue): the same rule on a clock. Received exactly on the grid (r_k = k h + c), a sample-instant
// receiver that takes at each reception uses what the lockstep queue uses: r_j + τ_j ≤ r_k ⇔ j + τ_j/h ≤ k.
TEST(Link, ARealTimeLinkOnTheStepGridUsesWhatTheLockstepLinkUses) {
  LinkSpec s = delay_spec(delay(DelayModel::Kind::Uniform, 0.0, 0.0045));
  s.loss = {LossModel::Kind::GilbertElliott, 0.05, 0.3, 0.0, 1.0};
  const std::uint64_t n = 5000;
  LinkQueue grid(LinkModel(s, 9, "plant->dob"), kH, LinkQueue::Receiver::SampleInstants);
  TimedLinkQueue timed(LinkModel(s, 9, "plant->dob"));
  const double c = 12.345;  // the receiver's clock has its own origin
  for (std::uint64_t k = 0; k < n; ++k) {
    const double r = c + static_cast<double>(k) * kH;
    EXPECT_EQ(grid.send(k), timed.send(k, r, 0.0002));
    ASSERT_EQ(timed.take(r), grid.take(k)) << "step " << k;
  }
  grid.finish();
  EXPECT_EQ(timed.counts().sent, grid.counts().sent);
  EXPECT_EQ(timed.counts().lost, grid.counts().lost);
  EXPECT_EQ(timed.counts().delivered, grid.counts().delivered);
  EXPECT_EQ(timed.counts().late, grid.counts().late);
  EXPECT_EQ(timed.counts().sent, timed.counts().delivered + timed.counts().lost + timed.counts().late + timed.held());
  EXPECT_GT(timed.counts().late, 0u);
  EXPECT_GT(timed.counts().lost, 0u);
  // Each sample used is measured from its send (r − transport) to its use (an instant ≥ its arrival): the delay
  // rounded up to the grid, plus the transport.
  EXPECT_GE(timed.delays().min(), 0.0002 - 1e-12);
  EXPECT_LE(timed.delays().max(), 0.0045 + kH + 0.0002 + 1e-9);
  EXPECT_NEAR(timed.transport().mean(), 0.0002, 1e-12);
}

TEST(Link, ARealTimeActuatorAppliesEachCommandAtItsReceptionPlusItsDelay) {
  TimedLinkQueue q(LinkModel(delay_spec(delay(DelayModel::Kind::Constant, 2.5 * kH)), 1, "controller->plant"));
  const double transport = 0.0003;
  std::vector<TimedArrival> got;
  for (std::uint64_t k = 0; k < 10; ++k) {
    const double r = 100.0 + static_cast<double>(k) * kH + 0.0004;  // received 0.4 ms into its interval
    ASSERT_TRUE(q.send(k, r, transport));
    EXPECT_FALSE(q.send(k, r + 1e-5, transport)) << "a re-send goes through the model once";
    for (const auto& a : q.due(100.0 + static_cast<double>(k + 1) * kH)) got.push_back(a);
  }
  // u_j arrives at r_j + 2.5 h = 100 + (j + 2.9) h: inside interval j + 2; samples 8 and 9 arrive after T_10.
  ASSERT_EQ(got.size(), 8u);
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].sample, i);
    EXPECT_NEAR(got[i].at, 100.0 + (static_cast<double>(i) + 2.9) * kH, 1e-9);
  }
  EXPECT_EQ(q.counts().sent, 10u);
  EXPECT_EQ(q.counts().delivered, 8u);
  EXPECT_EQ(q.held(), 2u);
  q.finish();
  EXPECT_EQ(q.counts().unarrived, 2u);
  // Measured: exactly τ + transport for each (the use is the arrival itself).
  EXPECT_NEAR(q.delays().mean(), 2.5 * kH + transport, 1e-9);
  EXPECT_NEAR(q.delays().max(), 2.5 * kH + transport, 1e-9);
}

TEST(Link, ARealTimeSampleOvertakenOnTheClockIsLateAndNeverUsed) {
  DelayModel e;  // each sample waits 5 ms or 1 ms
  e.kind = DelayModel::Kind::Empirical;
  e.values = {0.005, 0.001};
  std::uint64_t seed = 1;  // one where sample 0 waits 5 ms and sample 1 waits 1 ms: 1 arrives first
  for (;; ++seed) {
    LinkModel m(delay_spec(e), seed, "a->b");
    if (m.fate(0).delay == 0.005 && m.fate(1).delay == 0.001) break;
    ASSERT_LT(seed, 1000u);
  }
  TimedLinkQueue q(LinkModel(delay_spec(e), seed, "a->b"));
  ASSERT_TRUE(q.send(0, 0.000, 0.0));  // due at 5 ms
  ASSERT_TRUE(q.send(1, 0.001, 0.0));  // due at 2 ms
  EXPECT_EQ(q.take(0.0015), std::nullopt);
  EXPECT_EQ(q.take(0.0025), std::optional<std::uint64_t>(1));
  EXPECT_EQ(q.take(0.0060), std::nullopt);  // sample 0 arrives after 1: late, never used
  EXPECT_EQ(q.counts().late, 1u);
  EXPECT_EQ(q.counts().delivered, 1u);
  // Both due by one instant: the newer is used, the older is late.
  TimedLinkQueue both(LinkModel(delay_spec(delay(DelayModel::Kind::Constant, 0.001)), 3, "a->b"));
  ASSERT_TRUE(both.send(0, 0.0, 0.0));
  ASSERT_TRUE(both.send(1, 0.0002, 0.0));
  EXPECT_EQ(both.take(0.01), std::optional<std::uint64_t>(1));
  EXPECT_EQ(both.counts().late, 1u);
  EXPECT_EQ(both.counts().delivered, 1u);
  EXPECT_NEAR(both.delays().mean(), 0.01 - 0.0002, 1e-12);  // from its send to its use
}

TEST(Link, TheMeanOfADelayModelIsTheMeanOfItsDraws) {
  for (const DelayModel& d : {delay(DelayModel::Kind::Constant, 0.004), delay(DelayModel::Kind::Uniform, 0.001, 0.009),
                              delay(DelayModel::Kind::Normal, 0.002, 0.002, 0.0, 0.01)}) {  // truncated at 0: mean > μ
    const auto v = delays(delay_spec(d), 200000);
    const double mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
    EXPECT_NEAR(d.mean(), mean, 2e-5) << static_cast<int>(d.kind);
  }
  EXPECT_GT(delay(DelayModel::Kind::Normal, 0.002, 0.002, 0.0, 0.01).mean(), 0.0022);
}

}  // namespace
}  // namespace dobcsim::net
