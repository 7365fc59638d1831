#pragma once
// Controller service: a static law evaluated at every sample (control::ControlLaw).
//
//   Inputs:  dobcsim/plant/output  x_k
//            dobcsim/estimate      d̂_k from the observer the scenario names (DOBC laws only)
//   Output:  dobcsim/control       u_k = −d̂_k + K x_k (DOBC) or u_k = K x_k (robust, state feedback),
//                                  with this controller's name and ownership strength, for k = k₀..N−1
//
// It starts at the first plant sample it receives (k₀), so it can join a running loop. For samples
// whose inputs it has, it answers in step order; it never skips a step.
#include "dobcsim/config/scenario.h"
#include "dobcsim/control/control_law.h"
#include "dobcsim/runtime/component.h"

#include <map>
#include <optional>

namespace dobcsim::services {

class ControllerService final : public runtime::Component {
 public:
  ControllerService(const config::Scenario& scenario, const std::string& name, runtime::Endpoint& endpoint,
                    runtime::ComponentOptions options);

 private:
  void handle(const runtime::Delivery& delivery) override;
  void on_run_until(std::uint64_t, const runtime::RunCommand&) override {}
  void on_resend() override;
  void drain();

  config::TimeSettings time_;
  control::ControlLaw law_;
  std::string observer_;
  std::int32_t strength_;
  std::optional<std::uint64_t> next_;
  std::map<std::uint64_t, runtime::PlantOutput> outputs_;
  std::map<std::uint64_t, runtime::Estimate> estimates_;
  runtime::ControlCommand last_;
};

}  // namespace dobcsim::services
