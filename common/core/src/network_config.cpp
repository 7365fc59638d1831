// The scenario's `network:` section and its links, declared once (section.h): read with the scenario's error
// discipline, written back in the canonical form the reader accepts.
#include "scenario_sections.h"

#include <string>

namespace dobcsim::config {
using net::DelayModel;
using net::LossModel;

namespace {

double probability(const ConfigNode& n) { return as_double_in(n, 0.0, 1.0); }

DelayModel parse_delay(const ConfigNode& node, double max_delay) {
  DelayModel d;
  if (node.is_scalar()) {
    d.a = as_double_in(node, 0.0, max_delay);
    return d;
  }
  if (!node.is_map() || node.entries().size() != 1) {
    node.fail("expected a delay in seconds, or one of {uniform: [lo, hi]}, {normal: {mean, std, min, max}}, "
              "{empirical: [delays]}, found " + node.brief());
  }
  const auto& [kind, args] = node.entries().front();
  if (kind == "uniform") {
    d.kind = DelayModel::Kind::Uniform;
    if (!args.is_sequence() || args.items().size() != 2) args.fail("expected [lo, hi] in seconds, found " + args.brief());
    d.a = as_double_in(args.items()[0], 0.0, max_delay);
    d.b = as_double_in(args.items()[1], d.a, max_delay);
  } else if (kind == "normal") {
    d.kind = DelayModel::Kind::Normal;
    MapReader r(args, {"mean", "std", "min", "max"});
    d.a = as_double_in(r.required("mean"), 0.0, max_delay);
    d.b = as_double_in(r.required("std"), 0.0, max_delay);
    d.min = 0.0;
    d.max = std::min(max_delay, d.a + 4.0 * d.b);
    if (const auto* v = r.optional("min")) d.min = as_double_in(*v, 0.0, d.a);
    if (const auto* v = r.optional("max")) d.max = as_double_in(*v, d.a, max_delay);
    r.finish();
    if (d.max - d.min < d.b / 10.0) {
      args.fail("the truncation [min, max] = [" + format_double(d.min) + ", " + format_double(d.max) +
                "] must be at least std/10 wide (rejection sampling)");
    }
  } else if (kind == "empirical") {
    d.kind = DelayModel::Kind::Empirical;
    if (!args.is_sequence() || args.items().empty()) args.fail("expected a list of delays in seconds, found " + args.brief());
    for (const auto& item : args.items()) d.values.push_back(as_double_in(item, 0.0, max_delay));
  } else {
    node.fail("unknown delay distribution '" + kind + "': expected uniform, normal or empirical (or a number)");
  }
  return d;
}

LossModel parse_loss(const ConfigNode& node) {
  LossModel l;
  if (node.is_scalar()) {
    l.p = probability(node);
    l.kind = l.p > 0.0 ? LossModel::Kind::Bernoulli : LossModel::Kind::None;
    return l;
  }
  if (!node.is_map() || node.entries().size() != 1 || node.entries().front().first != "gilbert_elliott") {
    node.fail("expected a loss probability, or {gilbert_elliott: {p, r, loss_good, loss_bad}}, found " + node.brief());
  }
  const auto& args = node.entries().front().second;
  MapReader r(args, {"p", "r", "loss_good", "loss_bad"});
  l.kind = LossModel::Kind::GilbertElliott;
  l.p = probability(r.required("p"));
  l.r = probability(r.required("r"));
  if (const auto* v = r.optional("loss_good")) l.loss_good = probability(*v);
  if (const auto* v = r.optional("loss_bad")) l.loss_bad = probability(*v);
  r.finish();
  return l;
}

void emit_delay(YAML::Emitter& e, const DelayModel& d) {
  switch (d.kind) {
    case DelayModel::Kind::Constant: e << format_double(d.a); return;
    case DelayModel::Kind::Uniform:
      e << YAML::Flow << YAML::BeginMap << YAML::Key << "uniform" << YAML::Value << YAML::Flow << YAML::BeginSeq
        << format_double(d.a) << format_double(d.b) << YAML::EndSeq << YAML::EndMap;
      return;
    case DelayModel::Kind::Normal:
      e << YAML::Flow << YAML::BeginMap << YAML::Key << "normal" << YAML::Value << YAML::Flow << YAML::BeginMap
        << YAML::Key << "mean" << YAML::Value << format_double(d.a) << YAML::Key << "std" << YAML::Value << format_double(d.b)
        << YAML::Key << "min" << YAML::Value << format_double(d.min) << YAML::Key << "max" << YAML::Value
        << format_double(d.max) << YAML::EndMap << YAML::EndMap;
      return;
    case DelayModel::Kind::Empirical:
      e << YAML::Flow << YAML::BeginMap << YAML::Key << "empirical" << YAML::Value << YAML::Flow << YAML::BeginSeq;
      for (const double v : d.values) e << format_double(v);
      e << YAML::EndSeq << YAML::EndMap;
      return;
  }
}

void emit_loss(YAML::Emitter& e, const LossModel& l) {
  if (l.kind != LossModel::Kind::GilbertElliott) {
    e << format_double(l.kind == LossModel::Kind::None ? 0.0 : l.p);
    return;
  }
  e << YAML::Flow << YAML::BeginMap << YAML::Key << "gilbert_elliott" << YAML::Value << YAML::Flow << YAML::BeginMap
    << YAML::Key << "p" << YAML::Value << format_double(l.p) << YAML::Key << "r" << YAML::Value << format_double(l.r)
    << YAML::Key << "loss_good" << YAML::Value << format_double(l.loss_good) << YAML::Key << "loss_bad" << YAML::Value
    << format_double(l.loss_bad) << YAML::EndMap << YAML::EndMap;
}

Section<net::NetworkSettings, sections::NetworkContext> declare_network() {
  using sections::NetworkContext;
  Section<net::NetworkSettings, NetworkContext> s("network", "modelled delay and loss per link (docs/networked.md); in real time held on the monotonic clock");
  s.key("seed", {"integer", "", "1", "0 ≤ v ≤ 2^62"}, "the links' realisations (counter-based: same seed, same recording)",
        [](const ConfigNode& v, net::NetworkSettings& n, const NetworkContext&) {
          n.seed = static_cast<std::uint64_t>(as_int(v, 0, std::int64_t{1} << 62));
        },
        [](YAML::Emitter& e, const net::NetworkSettings& n) { kv(e, "seed", n.seed); });
  s.key("links", {"map", "", "every link perfect", "LINK → `network.links.LINK`"},
        "LINK: plant->observer, plant->controller, observer->controller, controller->plant or disturbance->plant; a "
        "link not listed delivers each sample at its own instant",
        [](const ConfigNode& links, net::NetworkSettings& n, const NetworkContext& ctx) {
          if (!links.is_map()) links.fail("expected a map of link → {delay, loss, on_missing}, found " + links.brief());
          for (const auto& kind : net::kLinkKinds) {  // stored in the order of kLinkKinds, whatever the file's order
            const auto* link = links.find(std::string(net::to_string(kind)));
            if (link == nullptr) continue;
            net::LinkSpec spec;
            sections::link().parse(*link, spec, sections::LinkContext{kind, ctx.max_delay});
            n.links.emplace_back(kind, spec);
          }
          for (const auto& [name, link] : links.entries()) {
            if (!net::link_kind_from(name)) {
              link.fail("unknown link '" + name + "': expected plant->observer, plant->controller, observer->controller, "
                        "controller->plant or disturbance->plant");
            }
          }
        },
        [](YAML::Emitter& e, const net::NetworkSettings& n) {
          e << YAML::Key << "links" << YAML::Value << YAML::BeginMap;
          for (const auto& [kind, spec] : n.links) {
            e << YAML::Key << std::string(net::to_string(kind)) << YAML::Value;
            sections::link().emit(e, spec);
          }
          e << YAML::EndMap;
        });
  return s;
}

Section<net::LinkSpec, sections::LinkContext> declare_link() {
  using sections::LinkContext;
  Section<net::LinkSpec, LinkContext> s("network.links.LINK", "one link's delay and loss, drawn per sample");
  s.key("delay", {"number or distribution", "s", "0", "0 ≤ τ ≤ T; {uniform: [lo, hi]}, {normal: {mean, std, min, max}}, {empirical: [τ, ...]}"},
        "the sample's transport delay; a sample is used at the first step boundary at or after its arrival",
        [](const ConfigNode& v, net::LinkSpec& l, const LinkContext& ctx) { l.delay = parse_delay(v, ctx.max_delay); },
        [](YAML::Emitter& e, const net::LinkSpec& l) {
          e << YAML::Key << "delay" << YAML::Value;
          emit_delay(e, l.delay);
        });
  s.key("loss", {"probability or model", "", "0", "0 ≤ p ≤ 1; {gilbert_elliott: {p, r, loss_good, loss_bad}}"},
        "Bernoulli loss p, or a Gilbert–Elliott burst model",
        [](const ConfigNode& v, net::LinkSpec& l, const LinkContext&) { l.loss = parse_loss(v); },
        [](YAML::Emitter& e, const net::LinkSpec& l) {
          e << YAML::Key << "loss" << YAML::Value;
          emit_loss(e, l.loss);
        });
  s.key("on_missing", {"choice", "", "hold", "hold \\| predict"},
        "when no sample has arrived: hold the newest; predict: the observer runs its model open loop (plant->observer only)",
        [](const ConfigNode& v, net::LinkSpec& l, const LinkContext& ctx) {
          l.on_missing = as_choice(v, {"hold", "predict"}) == "hold" ? net::OnMissing::Hold : net::OnMissing::Predict;
          if (l.on_missing == net::OnMissing::Predict && ctx.kind != net::LinkKind::PlantToObserver) {
            v.fail("predict (propagate the model open loop) is what an observer does: only on plant->observer");
          }
        },
        [](YAML::Emitter& e, const net::LinkSpec& l) {
          kv(e, "on_missing", std::string(l.on_missing == net::OnMissing::Hold ? "hold" : "predict"));
        });
  return s;
}

}  // namespace

namespace sections {

const Section<net::NetworkSettings, NetworkContext>& network() {
  static const auto section = declare_network();
  return section;
}

const Section<net::LinkSpec, LinkContext>& link() {
  static const auto section = declare_link();
  return section;
}

}  // namespace sections
}  // namespace dobcsim::config
