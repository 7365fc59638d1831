#pragma once
// The one lookup behind make_control_law, make_observer, make_plant and make_disturbance: the component named
// `wanted` among what an executable provides, its `params:` checked against its declared schema, and its make()
// called. Errors name the scenario's file:line and key: a component the executable does not provide (and what it
// does provide), a bad parameter, or an std::invalid_argument from the component's make().
#include "dobcsim/config/scenario.h"
#include "dobcsim/sdk/params.h"

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace dobcsim::sdk::detail {

/// `Component` has `name`, `schema` and `make(const Context&)`; `context(params)` builds its Context. `who` is how
/// errors name the part ("controller 'dobc'", "the plant"), `key` its scenario key ("controllers.dobc", "plant").
/// `loaded`: a built-in kind's parameters, parsed with the scenario against the same schema (builtin_params.h),
/// which its component gets as its Params; null for a component of one's own, whose `params:` are parsed here.
template <class Component, class MakeContext>
auto make_from_registry(const std::vector<Component>& components, const std::string& wanted, const std::string& who,
                        const std::string& key, const std::optional<config::ConfigNode>& params,
                        const config::SourceLocation& section, MakeContext context, const char* made,
                        const Params* loaded = nullptr) {
  const Component* found = nullptr;
  std::string offered;
  for (const auto& c : components) {
    if (c.name == wanted) found = &c;
    offered += (offered.empty() ? "" : ", ") + c.name;
  }
  const auto& where = params ? params->where() : section;
  if (found == nullptr) {
    throw config::ConfigError(where, key, who + " runs '" + wanted + "', which this executable does not provide (it provides: " +
                                              offered + ")");
  }
  const auto parsed =
      loaded != nullptr ? *loaded : Params::parse(params ? &*params : nullptr, found->schema, context(Params{}).sizes(), section);
  try {
    auto made_thing = found->make(context(parsed));
    if (!made_thing) throw std::invalid_argument(std::string("the component made no ") + made);
    return made_thing;
  } catch (const std::invalid_argument& e) {
    throw config::ConfigError(where, key + (params ? ".params" : ""), e.what());
  }
}

}  // namespace dobcsim::sdk::detail
