#pragma once
// Makes the public-key infrastructure of a run (dds/pki.h has the layout and what each file is for) by running
// `openssl`: the orchestrator's part of DDS Security. A component only reads its files (dds::security_files).
#include "dobcsim/dds/pki.h"

#include <filesystem>
#include <string>

namespace dobcsim::dds {

/// Makes the PKI in `dir` (created; must not hold one already) by running `openssl` (found on $PATH). Throws
/// std::runtime_error naming the step that failed and its log (<dir>/openssl.log).
void make_pki(const std::filesystem::path& dir, const PkiSpec& spec);

/// What a member's signed grant (<dir>/<identity>/permissions.p7s, the document Fast DDS checks) was made for: its
/// domain and the run id of its partition ("dobcsim/<run id>"). Throws std::runtime_error if the file cannot be
/// read or holds no grant of that form.
struct PkiGrant {
  int domain = -1;
  std::string run_id;
};
PkiGrant read_grant(const std::filesystem::path& permissions_p7s);

/// A PKI given with --pki, checked against the run before anything starts: every member of `spec` has its files
/// (security_files) and a grant for spec.domain and spec.run_id (empty run_id: the run gets a new id, which no PKI
/// made ahead can be for). Throws std::invalid_argument naming the folder, what the PKI was made for and what this
/// run is, and how to make the two agree.
void check_pki(const std::filesystem::path& dir, const PkiSpec& spec);

}  // namespace dobcsim::dds
