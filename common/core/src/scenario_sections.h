#pragma once
// The scenario's sections, each declared once (section.h) in the file named beside it. The declarations parse a
// scenario, write the resolved one and give the key reference of docs/scenarios.md (scenario_key_reference).
#include "section.h"

#include "dobcsim/config/scenario.h"

#include <Eigen/Core>

#include <cstdint>
#include <string>

namespace dobcsim::config::sections {

// scenario.cpp: the top level (name, description and the sections below).
const Section<Scenario>& top();

// sections_plant.cpp
const Section<TimeSettings>& time();
const Section<PlantSettings>& plant();
struct TermShape {
  int q = 0;  ///< columns of the F matrix the term enters through
  int n = 0;  ///< states
};
const Section<model::NonlinearTerm, TermShape>& term();  ///< an entry of plant.f01 / plant.f02
const Section<sim::IntegratorOptions>& integrator();
const Section<FmuSettings>& fmu();  ///< plant.fmu
const Section<DisturbanceSettings, Scenario>& disturbance();

// sections_components.cpp
const Section<design::DesignOptions>& design();  ///< observers.NAME.design, controllers.NAME.design
const Section<ObserverSettings, Scenario>& observer();
const Section<ControllerSettings, Scenario>& controller();
const Section<ControllerFmuSettings>& controller_fmu();  ///< controllers.NAME.fmu

// sections_run.cpp
const Section<TimelineEvent, Scenario>& event();              ///< an entry of timeline
const Section<TimelineEvent, Scenario>& event_disturbance();  ///< its disturbance: {W, V, w0}
const Section<MetricsSettings>& metrics();
const Section<RunSettings>& run();
const Section<QualitySettings>& quality();             ///< run.quality
const Section<SignalSettings, Scenario>& signals();    ///< signals: names and units of x, u, y, d, w
const Section<SignalName>& signal();                   ///< an entry of signals.x, .u, .y, .d, .w
/// Controllers must run within their observers' lifetimes, observers with launch: timeline be started by it.
void check_observer_lifetimes(const Scenario& s, const ConfigNode& controllers, const ConfigNode* timeline);

// network_config.cpp
struct NetworkContext {
  double max_delay = 0.0;  ///< the run's duration T [s]
};
const Section<net::NetworkSettings, NetworkContext>& network();
struct LinkContext {
  net::LinkKind kind{};
  double max_delay = 0.0;
};
const Section<net::LinkSpec, LinkContext>& link();  ///< network.links.LINK

// Shared by the sections.
/// A component's name: a letter, then letters, digits, '_' or '-'; not plant, disturbance or runner.
void check_name(const ConfigNode& node, const std::string& name);
/// component: NAME (on the component path), a path (made absolute, relative to the file that says it), or
/// python:FILE.py (relative likewise; the file must exist).
std::string parse_component_ref(const ConfigNode& node);
Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& M);
bool hurwitz(const Eigen::MatrixXd& M);
std::string format_eigenvalues(const Eigen::VectorXcd& eigs);

/// The docs of the keys every component section has.
inline const char* kComponentDoc =
    "an executable of one's own (docs/sdk.md): its name on the component path (--component-path, "
    "$DOBCSIM_COMPONENT_PATH, the dobcsim executables' folder, $PATH) or a path, relative to this file";

/// `cpu: N`: the runner pins the component's process (its DDS threads too) to CPU N; -1, not pinned.
template <class S, class C>
void cpu_key(Section<S, C>& s) {
  s.key("cpu", {"integer", "", "not pinned", "0 ≤ v ≤ " + std::to_string(kMaxCpu)},
        "the runner pins this component's process, its DDS threads too, to this CPU (sched_setaffinity); checked "
        "against the runner's CPUs when it starts; not applied in process or with --external",
        [](const ConfigNode& n, S& o, const C&) { o.cpu = static_cast<std::int32_t>(as_int(n, 0, kMaxCpu)); },
        [](YAML::Emitter& e, const S& o) {
          if (o.cpu >= 0) kv(e, "cpu", o.cpu);
        });
}

/// `params: {...}` of a component: passed through as written, checked by the component's own declared schema.
/// `refusal`: the error when the section has no component.
template <class S, class C>
void params_key(Section<S, C>& s, std::string refusal) {
  s.key("params", {"map", "", "{}", "the component's keys"},
        "the component's parameters, checked by its own declared schema (`EXE --params` lists them)",
        [refusal](const ConfigNode& n, S& o, const C&) {
          if (o.component.empty()) n.fail(refusal);
          if (!n.is_map() && !n.is_null()) n.fail("params must be a map, found " + n.brief());
          o.params = n;
        },
        [](YAML::Emitter& e, const S& o) {
          if (!o.component.empty() && o.params) kvn(e, "params", *o.params);
        });
}

}  // namespace dobcsim::config::sections
