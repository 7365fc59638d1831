#include "dobcsim/record/atomic_file.h"
#include "dobcsim/sweep/executor.h"

#include <sys/stat.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <stdexcept>

namespace dobcsim::sweep {
namespace fs = std::filesystem;

namespace {
// A word for /bin/sh: single-quoted.
std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Runs a shell command line; its stdout (trimmed) and exit status.
std::pair<std::string, int> capture(const std::string& command) {
  FILE* p = ::popen(command.c_str(), "r");
  if (p == nullptr) throw std::runtime_error("cannot run: " + command);
  std::string out;
  std::array<char, 512> buf{};
  while (std::fgets(buf.data(), buf.size(), p) != nullptr) out += buf.data();
  const int status = ::pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return {out, WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status)};
}

void write_script(const fs::path& path, const std::string& text) {
  record::write_file_atomic(path, text);
  ::chmod(path.c_str(), 0755);
}
}  // namespace

SlurmSubmission submit_slurm(const SweepSpec& spec, const fs::path& self, const std::vector<std::string>& forward,
                             const LocalOptions& local, const SlurmOptions& slurm) {
  if (slurm.tasks < 1 || slurm.cpus_per_task < 1) throw std::invalid_argument("--tasks and --cpus-per-task must be ≥ 1");
  const fs::path dir = fs::absolute(local.out) / "slurm";
  fs::create_directories(dir);
  std::string common = quote(self.string()) + " " + quote(spec.source.string()) + " --out " + quote(fs::absolute(local.out).string());
  for (const auto& f : forward) common += " " + quote(f);
  std::string head = "#!/bin/sh\n#SBATCH --job-name=dobcsim-" + spec.name.substr(0, 40) + "\n#SBATCH --time=" + slurm.time + "\n";
  if (!slurm.partition.empty()) head += "#SBATCH --partition=" + slurm.partition + "\n";
  SlurmSubmission sub;
  sub.array_script = dir / "array.sh";
  sub.gather_script = dir / "gather.sh";
  // Each task runs its slice with as many local jobs as it has CPUs; its DDS domains do not overlap another task's.
  write_script(sub.array_script,
               head + "#SBATCH --array=0-" + std::to_string(slurm.tasks - 1) + "\n#SBATCH --cpus-per-task=" +
                   std::to_string(slurm.cpus_per_task) + "\n#SBATCH --output=" + (dir / "task-%a.log").string() +
                   "\nexec " + common + " --no-gather --jobs " + std::to_string(slurm.cpus_per_task) + " --slice \"$SLURM_ARRAY_TASK_ID/" +
                   std::to_string(slurm.tasks) + "\" --domain $(( (" + std::to_string(local.domain_base) + " + SLURM_ARRAY_TASK_ID * " +
                   std::to_string(slurm.cpus_per_task) + ") % 233 ))\n");
  write_script(sub.gather_script, head + "#SBATCH --cpus-per-task=1\n#SBATCH --output=" + (dir / "gather.log").string() + "\nexec " +
                                      common + " --gather\n");
  const auto [array_id, rc1] = capture(slurm.sbatch + " --parsable " + quote(sub.array_script.string()));
  if (rc1 != 0 || array_id.empty()) throw std::runtime_error("sbatch of " + sub.array_script.string() + " failed (exit " + std::to_string(rc1) + ")");
  sub.array_job = array_id.substr(0, array_id.find(';'));
  const auto [gather_id, rc2] = capture(slurm.sbatch + " --parsable" + (slurm.wait ? " --wait" : "") + " --dependency=afterany:" +
                                        sub.array_job + " " + quote(sub.gather_script.string()));
  sub.gather_job = gather_id.substr(0, gather_id.find(';'));
  if (slurm.wait) {
    sub.gather_exit = rc2;
  } else if (rc2 != 0 || gather_id.empty()) {
    throw std::runtime_error("sbatch of " + sub.gather_script.string() + " failed (exit " + std::to_string(rc2) + ")");
  }
  return sub;
}

}  // namespace dobcsim::sweep
