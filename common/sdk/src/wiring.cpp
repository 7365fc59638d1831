#include "dobcsim/runtime/wiring.h"

#include <algorithm>

namespace dobcsim::runtime {

EndpointSpec endpoint_spec(Role role, const std::string& name, bool needs_estimate) {
  EndpointSpec s;
  s.name = name;
  switch (role) {
    case Role::Plant:
      s.writes = {Topic::PlantOutput, Topic::Status, Topic::Record};
      s.reads = {Topic::Control, Topic::Disturbance, Topic::RunCommand};
      break;
    case Role::Disturbance:
      s.writes = {Topic::Disturbance, Topic::Status};
      s.reads = {Topic::Status, Topic::RunCommand};
      break;
    case Role::Observer:
      s.writes = {Topic::Estimate, Topic::Status, Topic::Record};
      s.reads = {Topic::PlantOutput, Topic::RunCommand};
      break;
    case Role::Controller:
      // A DOBC law takes x̂ (or the measured x) with d̂ from the estimate; state feedback reads the plant.
      s.writes = {Topic::Control, Topic::Status, Topic::Record};
      s.reads = {needs_estimate ? Topic::Estimate : Topic::PlantOutput, Topic::RunCommand};
      break;
    case Role::Runner:
      s.writes = {Topic::RunCommand};
      s.reads = {Topic::Record, Topic::Status};
      break;
  }
  return s;
}

std::vector<EndpointMatch> expected_matches(const EndpointSpec& self, const std::vector<EndpointSpec>& all) {
  auto has = [](const std::vector<Topic>& v, Topic t) { return std::find(v.begin(), v.end(), t) != v.end(); };
  auto count = [&](Topic t, bool peers_write) {
    std::int32_t n = 0;
    for (const auto& other : all) {
      if (other.name != self.name && has(peers_write ? other.writes : other.reads, t)) ++n;
    }
    return n;
  };
  std::vector<EndpointMatch> out;
  for (Topic t : self.writes) {
    if (t != Topic::Status) out.push_back({t, true, count(t, false)});
  }
  for (Topic t : self.reads) {
    if (t != Topic::Status) out.push_back({t, false, count(t, true)});
  }
  return out;
}

std::vector<std::string> missing_matches(const std::vector<EndpointMatch>& want, const std::vector<EndpointMatch>& have) {
  std::vector<std::string> out;
  for (const auto& w : want) {
    std::int32_t got = 0;
    for (const auto& h : have) {
      if (h.topic == w.topic && h.writer == w.writer) got = h.matched;
    }
    if (got < w.matched) {
      out.push_back(std::string(w.writer ? "writer " : "reader ") + std::string(topic_name(w.topic)) + ": " +
                    std::to_string(got) + " of " + std::to_string(w.matched));
    }
  }
  return out;
}

namespace {
std::int32_t matched_on(const std::vector<EndpointMatch>& have, Topic topic, bool writer) {
  for (const auto& h : have) {
    if (h.topic == topic && h.writer == writer) return h.matched;
  }
  return 0;
}

std::string list(const std::vector<std::string>& names, const char* last) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) out += (i == 0 ? "" : i + 1 == names.size() ? last : ", ") + names[i];
  return out;
}
}  // namespace

std::vector<std::string> unmatched_peers(const EndpointSpec& self, const std::vector<EndpointSpec>& all,
                                         const std::function<const std::vector<EndpointMatch>*(const std::string&)>& have,
                                         const std::function<std::string(const std::string&)>& label) {
  std::vector<std::string> out;
  const auto* mine = have(self.name);
  if (mine == nullptr) return out;
  auto has = [](const std::vector<Topic>& v, Topic t) { return std::find(v.begin(), v.end(), t) != v.end(); };
  for (const auto& want : expected_matches(self, all)) {
    const std::int32_t got = matched_on(*mine, want.topic, want.writer);
    if (got >= want.matched) continue;
    std::vector<std::string> peers, short_ones;  // every peer of the topic; those not (yet) matched with anyone expected
    for (const auto& other : all) {
      if (other.name == self.name || !has(want.writer ? other.reads : other.writes, want.topic)) continue;
      peers.push_back(label(other.name));
      const auto* theirs = have(other.name);
      bool short_of_peers = theirs == nullptr;
      for (const auto& w : expected_matches(other, all)) {
        if (theirs != nullptr && w.topic == want.topic && w.writer != want.writer) {
          short_of_peers = matched_on(*theirs, w.topic, w.writer) < w.matched;
        }
      }
      if (short_of_peers) short_ones.push_back(label(other.name));
    }
    std::string text = std::string(want.writer ? "writer " : "reader ") + std::string(topic_name(want.topic)) + ": " +
                       std::to_string(got) + " of " + std::to_string(want.matched) + " matched";
    if (got == 0 || static_cast<std::int32_t>(short_ones.size()) == want.matched - got) {
      text += ", not with " + list(got == 0 ? peers : short_ones, " and ");
    } else {
      text += ", expected " + list(peers, " and ");
    }
    out.push_back(text);
  }
  return out;
}

}  // namespace dobcsim::runtime
