// dobcsim-fmu-export: the paper's DOBC as an FMI 2.0 co-simulation FMU (docs/fmi.md, "The paper's DOBC as an FMU").
//   dobcsim-fmu-export SCENARIO --controller dobc --out dobc.fmu
// takes the scenario's dobc controller (u = −d̂ + K x, its K resolved at load: given, or designed by LMI (16)) and
// its disturbance observer (13) (L given or designed by LMI (17), ŵ(0)), the nominal model (A0, B0, F01 f01) and
// the exosystem (W, V) and the step h, and writes an FMU whose binary (dobc_fmu.cpp, embedded in this executable)
// runs dobcsim's own observer and law: inputs x (and u_applied), outputs u, d_hat, w_hat.
// Exit: 0 written; 2 bad input (arguments, the scenario, a controller that is not a dobc one); 3 the file could not
// be written.
#include "dobc_fmu_config.h"

#include "dobcsim/config/readers.h"
#include "dobcsim/config/scenario.h"
#include "dobcsim/util/counter_random.h"
#include "dobcsim/util/exit_codes.h"

#include <CLI/CLI.hpp>
#include <zip.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

// The FMU's binary (target dobcsim-dobc-fmu), built before this executable and embedded in it.
asm(".pushsection .rodata\n"
    ".balign 16\n"
    ".global dobcsim_dobc_fmu_so_begin\n"
    "dobcsim_dobc_fmu_so_begin:\n"
    ".incbin \"" DOBCSIM_DOBC_FMU_SO "\"\n"
    ".global dobcsim_dobc_fmu_so_end\n"
    "dobcsim_dobc_fmu_so_end:\n"
    ".popsection\n");
extern "C" const unsigned char dobcsim_dobc_fmu_so_begin[];
extern "C" const unsigned char dobcsim_dobc_fmu_so_end[];

using namespace dobcsim;
namespace fs = std::filesystem;
using fmu_export::Block;
using fmu_export::Causality;

namespace {

struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\n': out += "&#10;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string exact(double v) {  // 17 significant digits: the very double when read back
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

const config::ControllerSettings& pick_controller(const config::Scenario& s, const std::string& wanted) {
  std::string names;
  for (const auto& c : s.controllers) names += (names.empty() ? "" : ", ") + c.name + " (" + c.kind_name() + ")";
  if (wanted.empty()) {
    const config::ControllerSettings* only = nullptr;
    int count = 0;
    for (const auto& c : s.controllers) {
      if (c.law == config::ControllerLaw::Dobc) only = &c, ++count;
    }
    if (count != 1) {
      throw BadInput("scenario '" + s.name + "' has " + std::to_string(count) + " dobc controllers; name one with --controller (it has: " +
                     names + ")");
    }
    return *only;
  }
  for (const auto& c : s.controllers) {
    if (c.name != wanted) continue;
    if (c.law != config::ControllerLaw::Dobc) {
      throw BadInput("controller '" + c.name + "' of scenario '" + s.name + "' runs " + c.kind_name() +
                     ", not dobc: only the paper's DOBC (u = −d̂ + K x with the disturbance observer (13)) is exported");
    }
    return c;
  }
  throw BadInput("scenario '" + s.name + "' has no controller named '" + wanted + "' (it has: " + names + ")");
}

fmu_export::Resource make_resource(const config::Scenario& s, const config::ControllerSettings& c, bool use_u_applied) {
  const auto& o = s.observer(c.observer);
  if (o.kind != config::ObserverKind::Disturbance) {
    throw BadInput("controller '" + c.name + "' uses observer '" + o.name + "', which is " + o.kind_name() +
                   ": the FMU holds the Section 4 disturbance observer (13) only (kind: disturbance)");
  }
  if (o.values.string("discretization") != "zoh") {
    throw BadInput("observer '" + o.name + "' is discretised by forward Euler: the FMU holds the exact (zero-order hold) one");
  }
  const auto& p = s.plant.model;
  fmu_export::Resource r;
  r.sizes = {static_cast<int>(p.states()), static_cast<int>(p.inputs()), static_cast<int>(s.disturbance.W.rows()),
             static_cast<int>(p.F01.cols())};
  if (p.f01.dimension() != r.sizes.q1 && !p.f01.empty()) throw BadInput("plant: f01 does not fit F01");
  r.use_u_applied = use_u_applied;
  r.terms = p.f01.terms();
  const auto blocks = fmu_export::real_blocks(r.sizes);
  r.start.assign(fmu_export::real_count(r.sizes), 0.0);
  const auto put = [&](const std::string& name, const Eigen::MatrixXd& v) {
    const auto& b = fmu_export::block(blocks, name);
    if (v.size() != b.size()) throw BadInput(name + " has " + std::to_string(v.size()) + " entries, expected " + std::to_string(b.size()));
    for (int i = 0; i < b.rows; ++i) {
      for (int j = 0; j < b.cols; ++j) r.start[b.first_vr + static_cast<std::size_t>(i * b.cols + j)] = b.vector ? v(i, 0) : v(i, j);
    }
  };
  put("h", Eigen::MatrixXd::Constant(1, 1, s.time.step));
  put("x", s.plant.x0);
  put("K", c.K());
  put("L", o.L());
  put("w_hat0", o.values.vector("w_hat0"));
  put("A0", p.A0);
  put("B0", p.B0);
  if (r.sizes.q1 > 0) put("F01", p.F01);
  put("W", s.disturbance.W);
  put("V", s.disturbance.V);
  // A token that is a function of the contents: the same scenario gives the same FMU, byte for byte.
  r.guid.clear();
  const std::string text = fmu_export::write_resource(r);
  const std::uint64_t a = util::fnv1a(text), b = util::splitmix64(a ^ 0x646f6263ULL);
  char guid[64];
  std::snprintf(guid, sizeof guid, "{%08x-%04x-%04x-%04x-%012llx}", static_cast<unsigned>(a >> 32),
                static_cast<unsigned>((a >> 16) & 0xffff), static_cast<unsigned>(0x4000 | (a & 0x0fff)),
                static_cast<unsigned>(0x8000 | ((b >> 48) & 0x3fff)), static_cast<unsigned long long>(b & 0xffffffffffffULL));
  r.guid = guid;
  return r;
}

std::string model_description(const config::Scenario& s, const config::ControllerSettings& c, const fmu_export::Resource& r) {
  const auto blocks = fmu_export::real_blocks(r.sizes);
  std::ostringstream x;
  const std::string description =
      "The DOBC of Guo & Chen (2002), controller '" + c.name + "' of scenario '" + s.name +
      "': the disturbance observer (13), exact for a zero-order hold at the step h, and u = -d_hat + K x (7). At a "
      "communication point t_k set x = x_k, then read u_k = -d_hat_k + K x_k, d_hat_k = V w_hat_k, w_hat_k = v_k - L x_k "
      "(computed when read, from the x set: direct feedthrough); doStep(t_k, h) then advances the observer, "
      "v_{k+1} = Phi v_k + Gamma [x_k; u_k; f01(x_k, t_k)] (u_applied instead of u_k when use_u_applied), with the "
      "inputs set at t_k. v_0 = w_hat0 + L x for the x set before the first doStep. doStep takes exactly the step h. "
      "f01 is in resources/dobc.txt.";
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<fmiModelDescription\n  fmiVersion=\"2.0\"\n  modelName=\"" << xml_escape(s.name + "." + c.name) << "\"\n"
    << "  guid=\"" << r.guid << "\"\n  description=\"" << xml_escape(description) << "\"\n"
    << "  generationTool=\"dobcsim-fmu-export\"\n  variableNamingConvention=\"structured\"\n"
    << "  numberOfEventIndicators=\"0\">\n\n"
    << "  <CoSimulation modelIdentifier=\"" << fmu_export::kModelIdentifier << "\" needsExecutionTool=\"false\""
    << " canHandleVariableCommunicationStepSize=\"false\" canInterpolateInputs=\"false\" maxOutputDerivativeOrder=\"0\""
    << " canRunAsynchronuously=\"false\" canBeInstantiatedOnlyOncePerProcess=\"false\""
    << " canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"false\" canSerializeFMUstate=\"false\""
    << " providesDirectionalDerivative=\"false\"/>\n\n"
    << "  <UnitDefinitions>\n    <Unit name=\"s\">\n      <BaseUnit s=\"1\"/>\n    </Unit>\n  </UnitDefinitions>\n\n"
    << "  <LogCategories>\n"
    << "    <Category name=\"logEvents\" description=\"Instantiation (status OK; debug logging)\"/>\n"
    << "    <Category name=\"logStatusError\" description=\"Messages of calls that return fmi2Error\"/>\n"
    << "    <Category name=\"logStatusFatal\" description=\"Messages of calls that return fmi2Fatal\"/>\n"
    << "  </LogCategories>\n\n"
    << "  <DefaultExperiment startTime=\"0\" stopTime=\"" << exact(s.time.duration) << "\" stepSize=\"" << exact(s.time.step)
    << "\"/>\n\n  <ModelVariables>\n";
  int index = 0;
  std::vector<int> x_indices, outputs;
  for (const auto& b : blocks) {
    for (int i = 0; i < b.rows; ++i) {
      for (int j = 0; j < b.cols; ++j) {
        ++index;
        const auto vr = b.first_vr + static_cast<unsigned>(i * b.cols + j);
        const double start = r.start[vr];
        x << "    <!-- index " << index << " -->\n    <ScalarVariable name=\"" << b.element(i, j) << "\" valueReference=\"" << vr << "\"";
        switch (b.causality) {
          case Causality::Independent:
            x << " causality=\"independent\" variability=\"continuous\" description=\"" << xml_escape(b.description)
              << "\">\n      <Real unit=\"s\"/>\n";
            break;
          case Causality::Parameter:
            x << " causality=\"parameter\" variability=\"fixed\" initial=\"exact\" description=\"" << xml_escape(b.description)
              << "\">\n      <Real" << (b.name == "h" ? " unit=\"s\"" : "") << " start=\"" << exact(start) << "\"/>\n";
            break;
          case Causality::Input:
            x << " causality=\"input\" variability=\"continuous\" description=\"" << xml_escape(b.description)
              << "\">\n      <Real start=\"" << exact(start) << "\"/>\n";
            if (b.name == "x") x_indices.push_back(index);
            break;
          case Causality::Output:
            x << " causality=\"output\" variability=\"continuous\" initial=\"calculated\" description=\""
              << xml_escape(b.description) << "\">\n      <Real/>\n";
            outputs.push_back(index);
            break;
        }
        x << "    </ScalarVariable>\n";
      }
    }
  }
  ++index;
  x << "    <!-- index " << index << " -->\n    <ScalarVariable name=\"use_u_applied\" valueReference=\""
    << fmu_export::use_u_applied_vr(r.sizes)
    << "\" causality=\"parameter\" variability=\"fixed\" initial=\"exact\" description=\"true: the observer takes the "
       "input u_applied (the control applied over the step) instead of its own u_k\">\n      <Boolean start=\""
    << (r.use_u_applied ? "true" : "false") << "\"/>\n    </ScalarVariable>\n  </ModelVariables>\n\n";
  std::string deps;
  for (int i : x_indices) deps += (deps.empty() ? "" : " ") + std::to_string(i);
  x << "  <ModelStructure>\n    <Outputs>\n";
  for (int i : outputs) x << "      <Unknown index=\"" << i << "\" dependencies=\"" << deps << "\"/>\n";
  x << "    </Outputs>\n    <InitialUnknowns>\n";
  for (int i : outputs) x << "      <Unknown index=\"" << i << "\"/>\n";  // on all knowns: the parameters and x
  x << "    </InitialUnknowns>\n  </ModelStructure>\n\n</fmiModelDescription>\n";
  return x.str();
}

// The archive, written to a temporary file beside `out` and renamed over it: a reader never sees half an FMU.
void write_fmu(const fs::path& out, const std::string& xml, const std::string& resource) {
  const fs::path dir = out.parent_path().empty() ? fs::path(".") : out.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw std::runtime_error("no folder " + dir.string() + " to write " + out.filename().string() + " in");
  std::string tmpl = (dir / ("." + out.filename().string() + ".XXXXXX")).string();
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) throw std::runtime_error("cannot create a temporary file in " + dir.string());
  ::close(fd);
  const fs::path tmp = tmpl;
  const auto fail = [&](const std::string& what) {
    fs::remove(tmp, ec);
    throw std::runtime_error(what);
  };
  int err = 0;
  zip_t* z = zip_open(tmp.c_str(), ZIP_TRUNCATE, &err);
  if (z == nullptr) fail("cannot write " + tmp.string() + " (libzip error " + std::to_string(err) + ")");
  const auto add = [&](const char* name, const void* data, std::size_t size) {
    zip_source_t* src = zip_source_buffer(z, data, size, 0);
    if (src == nullptr) return false;
    const zip_int64_t i = zip_file_add(z, name, src, ZIP_FL_OVERWRITE | ZIP_FL_ENC_UTF_8);
    if (i < 0) {
      zip_source_free(src);
      return false;
    }
    zip_file_set_mtime(z, static_cast<zip_uint64_t>(i), 315964800, 0);  // fixed (1980-01-06): reproducible bytes
    return true;
  };
  const std::string binary = std::string("binaries/linux64/") + fmu_export::kModelIdentifier + ".so";
  const std::string res = std::string("resources/") + fmu_export::kResourceFile;
  const bool ok = add("modelDescription.xml", xml.data(), xml.size()) &&
                  add(binary.c_str(), dobcsim_dobc_fmu_so_begin,
                      static_cast<std::size_t>(dobcsim_dobc_fmu_so_end - dobcsim_dobc_fmu_so_begin)) &&
                  add(res.c_str(), resource.data(), resource.size());
  if (!ok) {
    const std::string why = zip_strerror(z);
    zip_discard(z);
    fail("cannot write " + out.string() + ": " + why);
  }
  if (zip_close(z) != 0) {
    const std::string why = zip_strerror(z);
    zip_discard(z);
    fail("cannot write " + out.string() + ": " + why);
  }
  fs::permissions(tmp, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read | fs::perms::others_read, ec);
  fs::rename(tmp, out, ec);
  if (ec) fail("cannot move the FMU to " + out.string() + ": " + ec.message());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dobcsim-fmu-export: the paper's DOBC (the disturbance observer (13) and u = −d̂ + K x) of a scenario as an "
               "FMI 2.0 co-simulation FMU, with the scenario's gains, model and step (docs/fmi.md)"};
  std::string scenario_file, controller, out_file;
  std::vector<std::string> include_dirs;
  bool use_u_applied = false;
  app.add_option("scenario", scenario_file, "Scenario file")->required()->check(CLI::ExistingFile);
  app.add_option("--controller", controller, "The dobc controller to export (default: the scenario's only dobc controller)")
      ->type_name("NAME");
  app.add_option("-o,--out", out_file, "The .fmu to write (replaced atomically)")->required()->type_name("FILE");
  app.add_option("--include-path", include_dirs, config::kIncludePathHelp)->type_name("DIR");
  app.add_flag("--use-u-applied", use_u_applied,
               "Start value of the FMU's use_u_applied: its observer takes the input u_applied, not its own u");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  std::string xml, resource;
  try {
    const auto s = config::load_scenario(scenario_file, config::IncludePath::standard(include_dirs));
    const auto& c = pick_controller(s, controller);
    const auto r = make_resource(s, c, use_u_applied);
    xml = model_description(s, c, r);
    resource = fmu_export::write_resource(r);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dobcsim-fmu-export: %s\n", e.what());
    return kExitBadInput;
  }
  try {
    write_fmu(out_file, xml, resource);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dobcsim-fmu-export: %s\n", e.what());
    return kExitSetup;
  }
  std::printf("dobcsim-fmu-export: wrote %s (FMI 2.0 co-simulation, modelIdentifier %s)\n", out_file.c_str(),
              fmu_export::kModelIdentifier);
  return kExitOk;
}
