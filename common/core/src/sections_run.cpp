// The sections timeline, metrics and run, declared once (section.h), and the lifetimes the timeline implies.
#include "scenario_sections.h"

#include <algorithm>
#include <cmath>

namespace dobcsim::config::sections {
namespace {

using E = TimelineEvent;

// start / stop / kill: NAME, a controller or an observer of the scenario.
void target_key(Section<E, Scenario>& s, const std::string& key, E::Kind kind, std::string description) {
  s.key(key, {"name", "", "", "a controller's or observer's name"}, std::move(description),
        [key, kind](const ConfigNode& t, E& e, const Scenario& sc) {
          e.kind = kind;
          e.target = as_string(t);
          bool known = false;
          for (const auto& c : sc.controllers) {
            if (c.name != e.target) continue;
            known = true;
            if (kind == E::Kind::Start && c.launch != Launch::Timeline) {
              t.fail("controller '" + e.target + "' does not have launch: timeline, so the runner starts it at the start");
            }
          }
          for (const auto& o : sc.observers) {
            if (o.name != e.target) continue;
            known = true;
            if (kind == E::Kind::Start && o.launch != Launch::Timeline) {
              t.fail("observer '" + e.target + "' does not have launch: timeline, so the runner starts it at the start");
            }
            if (kind == E::Kind::Kill) {
              t.fail("an observer leaves with stop: (its last record rows would be lost to a kill); --fault kill: tests a crash");
            }
          }
          if (!known) t.fail("no controller or observer named '" + e.target + "' (the timeline starts, stops and kills them)");
        },
        [key, kind](YAML::Emitter& em, const E& e) {
          if (e.kind == kind) kv(em, key, e.target);
        });
}

Section<E, Scenario> declare_event() {
  Section<E, Scenario> s("timeline[]",
                         "an event at a step boundary (docs/live-swap.md): `at` and exactly one of start, stop, kill, "
                         "disturbance; the runner holds the plant before sample round(at/h), acts, and releases it");
  s.key("at", {"number", "s", "", "0 < v < T, inside the run"}, "when",
        [](const ConfigNode& at, E& e, const Scenario& sc) {
          e.at = as_double_in(at, 0.0, sc.time.duration);
          e.step = static_cast<std::uint64_t>(std::llround(e.at / sc.time.step));
          if (e.step == 0 || e.step >= sc.time.steps) at.fail("value " + at.brief() + " must fall inside the run, after t = 0 and before T");
        },
        [](YAML::Emitter& em, const E& e) { kvd(em, "at", e.at); })
      .required();
  target_key(s, "start", E::Kind::Start, "starts a controller or observer that has launch: timeline");
  target_key(s, "stop", E::Kind::Stop,
             "stops one (SIGTERM: it drains and leaves); a controller must run within its observer's lifetime (checked)");
  target_key(s, "kill", E::Kind::Kill, "kills a controller (SIGKILL); an observer only stops");
  s.key("disturbance", {"section", "", "", "`timeline[].disturbance`"}, "from this step on the exosystem is another one",
        [](const ConfigNode& d, E& e, const Scenario& sc) {
          e.kind = E::Kind::Disturbance;
          if (!sc.disturbance.component.empty()) {
            d.fail("the timeline changes the built-in exosystem; disturbance component '" + sc.disturbance.component +
                   "' makes its own changes (its params)");
          }
          event_disturbance().parse(d, e, sc);
        },
        [](YAML::Emitter& em, const E& e) {
          if (e.kind != E::Kind::Disturbance) return;
          em << YAML::Key << "disturbance" << YAML::Value;
          event_disturbance().emit(em, e);
        });
  s.check([](const MapReader& r, E&, const Scenario&) {
    int kinds = 0;
    for (const char* k : {"start", "stop", "kill", "disturbance"}) kinds += r.has(k) ? 1 : 0;
    if (kinds != 1) r.node().fail("an event has `at` and exactly one of start, stop, kill, disturbance");
  });
  return s;
}

Section<E, Scenario> declare_event_disturbance() {
  Section<E, Scenario> s("timeline[].disturbance",
                         "from the event's step on, w_k = e^{W (t_k − t_event)} w_event, d_k = V w_k; the exosystem "
                         "keeps its size (the recording's columns)");
  s.key("W", {"matrix", "1/s", "", "q × q"}, "the new exosystem matrix",
        [](const ConfigNode& n, E& e, const Scenario& sc) {
          const auto q = sc.disturbance.W.rows();
          e.W = as_matrix(n);
          require_shape(n, e.W, q, q, "the exosystem keeps its size through a run (the recording's columns)");
        },
        [](YAML::Emitter& em, const E& e) { kvm(em, "W", e.W); })
      .required();
  s.key("V", {"matrix", "", "", "m × q"}, "the new d = V w",
        [](const ConfigNode& n, E& e, const Scenario& sc) {
          e.V = as_matrix(n);
          require_shape(n, e.V, sc.plant.model.inputs(), e.W.rows(), "(columns of B0) × (rows of W)");
        },
        [](YAML::Emitter& em, const E& e) { kvm(em, "V", e.V); })
      .required();
  s.key("w0", {"vector", "", "w carries on", "q entries"}, "w_event",
        [](const ConfigNode& n, E& e, const Scenario& sc) { e.w0 = as_vector(n, sc.disturbance.W.rows()); },
        [](YAML::Emitter& em, const E& e) {
          if (e.w0) kvv(em, "w0", *e.w0);
        });
  return s;
}

}  // namespace

const Section<E, Scenario>& event() {
  static const Section<E, Scenario> section = declare_event();
  return section;
}

const Section<E, Scenario>& event_disturbance() {
  static const Section<E, Scenario> section = declare_event_disturbance();
  return section;
}

const Section<MetricsSettings>& metrics() {
  static const Section<MetricsSettings> section = [] {
    Section<MetricsSettings> r("metrics", "the windows of metrics.json");
    r.number("window_start", &MetricsSettings::window_start, "s", "peak and RMS of each state and input over [window_start, T]",
             Bound::at_least(0.0), Bound::T())
        .number("estimate_window", &MetricsSettings::estimate_window, "s", "max \\|d − d̂\\| over [T − estimate_window, T]",
                Bound::above(0.0), Bound::T());
    return r;
  }();
  return section;
}

const Section<RunSettings>& run() {
  static const Section<RunSettings> section = [] {
    Section<RunSettings> r("run", "how the loop is run and supervised; only `mode` and `bumpless_time` change results");
    r.choice("mode", &RunSettings::mode, {{"lockstep", RunMode::Lockstep}, {"realtime", RunMode::Realtime}},
             "lockstep: deterministic; realtime: the plant is paced by the wall clock at 1/h")
        .number("bumpless_time", &RunSettings::bumpless_time, "s",
                "after the plant changes controller, the jump in u is blended out over this time (0: abrupt)",
                Bound::at_least(0.0), Bound::T())
        .number("start_timeout", &RunSettings::start_timeout, "s", "wall clock for every component to start and match",
                Bound::above(0.0), Bound::at_most(3600.0))
        .number("stall_timeout", &RunSettings::stall_timeout, "s", "wall clock without a recorded step before the run is stopped",
                Bound::above(0.0), Bound::at_most(3600.0))
        .number("resend_period", &RunSettings::resend_period, "s",
                "wall clock before a waiting component re-sends its latest sample", Bound::at_least(1e-4), Bound::at_most(10.0))
        .number("divergence_limit", &RunSettings::divergence_limit, "state units",
                "the run stops, failed, \"the loop diverged …\", once some \\|x_i\\| exceeds this", Bound::above(0.0),
                Bound::at_most(1e300))
        .choice("security", &RunSettings::security, {{"on", true}, {"off", false}},
                "DDS Security: a CA per run, least-privilege grants (docs/security.md)")
        .key("protection", {"choice", "", "encrypt", "encrypt \\| payload \\| sign"},
             "with security, what the governance protects (docs/security.md, \"Protection levels\"): encrypt: discovery, "
             "liveliness, every submessage and payload encrypted and authenticated; payload: the samples, discovery and "
             "liveliness so, the reliability submessages in the clear; sign: all authenticated, nothing encrypted",
             [](const ConfigNode& n, RunSettings& run, const double&) {
               const auto v = as_choice(n, {"encrypt", "payload", "sign"});
               run.protection = v == "encrypt" ? Protection::Encrypt : v == "payload" ? Protection::Payload : Protection::Sign;
             },
             [](YAML::Emitter& e, const RunSettings& run) {
               if (run.protection != Protection::Encrypt) kv(e, "protection", to_string(run.protection));
             })
        .integer("priority", &RunSettings::priority,
                 "realtime: SCHED_FIFO priority of every component (0: the default scheduler; refused → a note, not an error)",
                 0, 99)
        .choice("lock_memory", &RunSettings::lock_memory, {{"on", true}, {"off", false}},
                "realtime: mlockall every component's memory (no page faults on the step path)")
        .choice("dispatch", &RunSettings::dispatch_in_callback, {{"callback", true}, {"thread", false}},
                "distributed: a component handles a sample in the DDS callback that received it (callback: a thread "
                "wake-up less per hop), or on its own thread (thread); results are the same")
        .choice("timing", &RunSettings::timing, {{"on", true}, {"off", false}},
                "timing.json: each component's compute time per step (steady clock: steps, mean, p50, p99, max), apart "
                "from recording.csv, metrics.json and run.json, which it leaves as they are (as dobcsim-run --timing)")
        .key("record", {"list", "", "[csv]", "csv, mcap, mat; each once"},
             "the recording's formats: recording.csv always, recording.mcap (Foxglove, PlotJuggler) and recording.mat "
             "(MATLAB, scipy) converted from it when the run ends (as dobcsim-run --record, which overrides it)",
             [](const ConfigNode& n, RunSettings& s, const double&) {
               if (!n.is_sequence() || n.items().empty()) n.fail("expected a list of formats, e.g. [csv, mcap, mat]");
               s.record = {RecordFormat::Csv};
               std::vector<std::string> seen;
               for (const auto& item : n.items()) {
                 const auto name = as_choice(item, {"csv", "mcap", "mat"});
                 if (std::find(seen.begin(), seen.end(), name) != seen.end()) item.fail("format '" + name + "' is named twice");
                 seen.push_back(name);
                 for (const auto& [f, text] : kRecordFormatNames) {
                   if (text == name && f != RecordFormat::Csv) s.record.push_back(f);
                 }
               }
             },
             [](YAML::Emitter& e, const RunSettings& s) {
               e << YAML::Key << "record" << YAML::Value << YAML::Flow << YAML::BeginSeq;
               for (const auto f : s.record) {
                 for (const auto& [g, text] : kRecordFormatNames) {
                   if (g == f) e << std::string(text);
                 }
               }
               e << YAML::EndSeq;
             })
        .key("quality", {"section", "", "its keys' defaults", "`run.quality`"},
             "what a real-time run must meet to be judged ok (run.json `quality`); a degraded run exits 5 unless accepted",
             [](const ConfigNode& n, RunSettings& s, const double& T) { quality().parse(n, s.quality, T); },
             [](YAML::Emitter& e, const RunSettings& s) {
               e << YAML::Key << "quality" << YAML::Value;
               quality().emit(e, s.quality);
             });
    return r;
  }();
  return section;
}

const Section<QualitySettings>& quality() {
  static const Section<QualitySettings> section = [] {
    using Q = QualitySettings;
    Section<Q> r("run.quality",
                 "the thresholds a real-time run is judged by when it ends (run.json `quality`: verdict, reasons, "
                 "thresholds, measured); a degraded run's verdict line says DEGRADED and dobcsim-run exits 5 unless it "
                 "is accepted. A lockstep run is always ok (the plant waits for every command)");
    r.number("max_miss_fraction", &Q::max_miss_fraction, "1",
             "the most deadline misses allowed (steps whose input was held because the owner's command came late), as a "
             "fraction of the run's steps",
             Bound::at_least(0.0), Bound::at_most(1.0))
        .key("max_held_steps", {"integer", "steps", "1", "0 ≤ v ≤ " + std::to_string(kMaxSteps)},
             "the longest run allowed of consecutive steps with the input held, after start-up (the steps before the "
             "first command that came in time)",
             [](const ConfigNode& n, Q& q, const double&) { q.max_held_steps = as_int(n, 0, static_cast<std::int64_t>(kMaxSteps)); },
             [](YAML::Emitter& e, const Q& q) { kv(e, "max_held_steps", q.max_held_steps); })
        .key("max_latency_p99", {"number", "s", "h/2", "0 ≤ v ≤ 3600"},
             "the highest p99 allowed of the plant's latency from publishing x_k to receiving the owner's u_k; the "
             "resolved scenario holds the number",
             [](const ConfigNode& n, Q& q, const double&) { q.max_latency_p99 = as_double_in(n, 0.0, 3600.0); },
             [](YAML::Emitter& e, const Q& q) {
               if (q.max_latency_p99) kvd(e, "max_latency_p99", *q.max_latency_p99);
             })
        .choice("accept", &Q::accept, {{"off", false}, {"on", true}, {"false", false}, {"true", true}},
                "on: a degraded run exits 0, still reported DEGRADED (as dobcsim-run --accept-degraded)");
    return r;
  }();
  return section;
}

namespace {
// A name or unit goes into plot labels, Markdown tables and JSON: one line of printable text, no '|'.
std::string signal_text(const ConfigNode& n, const char* what, bool may_be_empty) {
  const std::string v = n.is_null() && may_be_empty ? std::string() : as_string(n);
  if (v.empty() && !may_be_empty) n.fail(std::string("a signal's ") + what + " must not be empty");
  if (v.size() > 40) n.fail("value " + n.brief() + " is " + std::to_string(v.size()) + " bytes long; a signal's " + what + " has at most 40");
  for (const unsigned char c : v) {
    if (c < 0x20 || c == 0x7f || c == '|') {
      n.fail("value " + n.brief() + ": a signal's " + what + " is one line of text without '|' (it goes into plot labels and Markdown tables)");
    }
  }
  return v;
}

// signals.LIST: `size` entries, each {name, unit}, names unique in the list.
void signal_list(Section<SignalSettings, Scenario>& s, const std::string& key, std::vector<SignalName> SignalSettings::*field,
                 std::string size_text, std::string what, Eigen::Index (*size)(const Scenario&)) {
  s.key(key, {"list", "", key + "1, " + key + "2, … (no unit)", size_text + " entries {name, unit}"},
        "names and units of " + what,
        [key, field, size_text, what, size](const ConfigNode& n, SignalSettings& out, const Scenario& sc) {
          if (!n.is_sequence()) n.fail("expected a list of {name, unit}, one per entry of " + what + ", found " + n.brief());
          const auto want = static_cast<std::size_t>(size(sc));
          if (n.items().size() != want) {
            n.fail("has " + std::to_string(n.items().size()) + " entries; expected " + size_text + " = " + std::to_string(want) +
                   " (" + what + ")");
          }
          auto& list = out.*field;
          list.clear();
          for (const auto& item : n.items()) {
            SignalName v;
            signal().parse(item, v, 0.0);
            for (const auto& before : list) {
              if (before.name == v.name) item.fail("name '" + v.name + "' is given twice in signals." + key);
            }
            list.push_back(std::move(v));
          }
        },
        [key, field](YAML::Emitter& e, const SignalSettings& in) {
          const auto& list = in.*field;
          if (list.empty()) return;
          e << YAML::Key << key << YAML::Value << YAML::BeginSeq;
          for (const auto& v : list) {
            e << YAML::Flow;
            signal().emit(e, v);
          }
          e << YAML::EndSeq;
        });
}
}  // namespace

const Section<SignalName>& signal() {
  static const Section<SignalName> section = [] {
    Section<SignalName> r("signals.x[], signals.u[], signals.y[], signals.d[], signals.w[]", "one entry of the vector, in order");
    r.key("name", {"text", "", "", "one line, at most 40 bytes, no '\\|'"}, "e.g. α: the plots' axes, the tables' headers",
          [](const ConfigNode& n, SignalName& v, const double&) { v.name = signal_text(n, "name", false); },
          [](YAML::Emitter& e, const SignalName& v) { kv(e, "name", v.name); })
        .required()
        .key("unit", {"text", "", "none", "one line, at most 40 bytes, no '\\|'"}, "e.g. rad/s, shown as [rad/s]",
             [](const ConfigNode& n, SignalName& v, const double&) { v.unit = signal_text(n, "unit", true); },
             [](YAML::Emitter& e, const SignalName& v) {
               if (!v.unit.empty()) kv(e, "unit", v.unit);
             });
    return r;
  }();
  return section;
}

const Section<SignalSettings, Scenario>& signals() {
  static const Section<SignalSettings, Scenario> section = [] {
    Section<SignalSettings, Scenario> r("signals",
                                        "names and units of the recording's vectors, for plots, comparison tables and "
                                        "run.json `signals` (keyed by recording.csv's columns); never changes results. "
                                        "Each list has one entry per component, in order");
    signal_list(r, "x", &SignalSettings::x, "n", "the states x, rows of A0",
                [](const Scenario& sc) { return sc.plant.model.states(); });
    signal_list(r, "u", &SignalSettings::u, "m", "the inputs u and ucmd, columns of B0",
                [](const Scenario& sc) { return sc.plant.model.inputs(); });
    signal_list(r, "y", &SignalSettings::y, "p", "the outputs y, rows of C0",
                [](const Scenario& sc) { return sc.plant.model.outputs(); });
    signal_list(r, "d", &SignalSettings::d, "m", "the disturbance d and the observers' d̂, rows of V",
                [](const Scenario& sc) { return sc.disturbance.V.rows(); });
    signal_list(r, "w", &SignalSettings::w, "q", "the exosystem state w and the observers' ŵ, rows of W",
                [](const Scenario& sc) { return sc.disturbance.W.rows(); });
    return r;
  }();
  return section;
}

void check_observer_lifetimes(const Scenario& s, const ConfigNode& controllers, const ConfigNode* timeline) {
  const auto steps = [&](std::uint64_t k) { return k > s.time.steps ? std::string("the end") : "step " + std::to_string(k); };
  for (const auto& o : s.observers) {
    if (o.launch == Launch::Timeline && s.active_steps(o.name).first > s.time.steps) {
      (timeline ? *timeline : controllers).fail("observer '" + o.name + "' has launch: timeline and no start event");
    }
  }
  for (const auto& c : s.controllers) {
    if (c.observer.empty()) continue;
    const auto [c0, c1] = s.active_steps(c.name);
    const auto [o0, o1] = s.active_steps(c.observer);
    if (c0 > s.time.steps) continue;  // never runs
    if (c.launch == Launch::Manual ? o0 != 0 || o1 <= s.time.steps : c0 < o0 || c1 > o1) {
      const auto& at = *controllers.find(c.name);
      at.fail("controller '" + c.name + "' runs from " + steps(c0) + " to " + steps(c1) + " but its observer '" + c.observer +
              "' only from " + steps(o0) + " to " + steps(o1) + ": a controller must run within its observer's lifetime" +
              (c.launch == Launch::Manual ? " (a manual controller may come at any step: its observer must run throughout)" : ""));
    }
  }
}

}  // namespace dobcsim::config::sections
