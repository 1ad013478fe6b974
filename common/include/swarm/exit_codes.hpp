// Exit codes of every swarm executable (documented in the README): one list.
#pragma once

namespace swarm {

enum ExitCode : int {
  kExitComplete = 0,     ///< mission complete (an agent: the mission it flew finished)
  kExitFailure = 1,      ///< runtime failure (DDS, files, a peer died)
  kExitBadInput = 2,     ///< configuration or command line rejected
  kExitStepLimit = 3,    ///< mission ended at time.max_steps without completing
  kExitInterrupted = 130 ///< SIGINT/SIGTERM; the run folder is still complete
};

}  // namespace swarm
