#pragma once
// An in-process transport: every endpoint connected to the bus receives every message of the topics it
// reads, in publication order per writer, with no loss. Used to run all components in one process with the
// same service code as the distributed run (and so the same recording, byte for byte).
#include "dobcsim/runtime/endpoint.h"

#include <memory>
#include <mutex>
#include <vector>

namespace dobcsim::runtime {

class InMemoryBus {
 public:
  /// The endpoint stays connected until it is destroyed. The bus must outlive its endpoints.
  std::unique_ptr<Endpoint> connect(EndpointSpec spec);

 private:
  class Port;
  friend class Port;
  void deliver(const Port& from, const Message& message);
  void disconnect(const Port* port);
  std::vector<EndpointMatch> matches_of(const Port& port) const;

  mutable std::mutex mutex_;
  std::vector<Port*> ports_;
};

}  // namespace dobcsim::runtime
