// Command line: the MPI team of a run started by mpirun or srun. Whether MPI is used is
// read from the launcher's environment, so a plain `decant ...` never initialises MPI and
// needs no launcher: it is a team of one, exactly as without MPI support.
#pragma once

#include <memory>

#include "planners/team.hpp"

namespace decant::cli {

// The processes of this command: the MPI world when launched by an MPI launcher (MPI is
// initialised here), else the team of one. Throws std::invalid_argument when launched as
// several tasks that MPI cannot join (srun without an MPI plugin, a build without MPI).
class CommandTeam {
 public:
  CommandTeam();
  ~CommandTeam();  // finalises MPI if it was initialised and not aborted
  CommandTeam(const CommandTeam&) = delete;
  CommandTeam& operator=(const CommandTeam&) = delete;

  planning::Team& team() { return team_ ? *team_ : planning::solo_team(); }
  bool is_root() { return team().is_root(); }
  // The command's exit code. After a failure in a team of several, MPI_Abort ends every
  // rank with that code, so none waits forever for one that stopped.
  int finish(int exit_code);

 private:
  std::unique_ptr<planning::Team> team_;
};

}  // namespace decant::cli
