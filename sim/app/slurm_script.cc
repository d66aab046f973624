#include "sim/app/slurm_script.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "bridge/wire/check.h"

namespace hexsim::app {

std::string ShellQuote(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string FindOnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::istringstream folders(path != nullptr ? path : "");
  std::string folder;
  while (std::getline(folders, folder, ':')) {
    const std::string candidate = (folder.empty() ? std::string(".") : folder) + "/" + name;
    std::error_code ignored;
    if (std::filesystem::is_regular_file(candidate, ignored) && ::access(candidate.c_str(), X_OK) == 0) {
      return candidate;
    }
  }
  return "";
}

void RequireSbatchValue(const std::string& what, const std::string& text) {
  HEXSIM_REQUIRE(text.find_first_of("\"\\%\n") == std::string::npos,
                 what + " '" + text + "' holds \", \\, % or a newline, which an #SBATCH line cannot carry");
}

std::string SbatchArrayHead(const SbatchArray& job) {
  RequireSbatchValue(job.dir_what, job.dir);
  RequireSbatchValue("--partition", job.partition);
  std::ostringstream s;
  s << "#!/bin/bash\n";
  std::istringstream lines(job.comment);
  for (std::string line; std::getline(lines, line);) s << "# " << line << "\n";
  s << "#SBATCH --job-name=" << job.job_name << "\n"
    << "#SBATCH --array=0-" << (job.tasks - 1)
    << (job.max_parallel > 0 ? "%" + std::to_string(job.max_parallel) : "") << "\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=1\n"
    << "#SBATCH --chdir=\"" << job.dir << "\"\n"
    << "#SBATCH --output=\"" << job.dir << "/" << job.output_pattern << "\"\n";
  if (!job.partition.empty()) s << "#SBATCH --partition=\"" << job.partition << "\"\n";
  s << "set -euo pipefail\n";
  return s.str();
}

}  // namespace hexsim::app
