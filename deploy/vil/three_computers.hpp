#pragma once

// The three computers of deploy/netns/three_computers.sh, for the commands
// that run the stack on them (vil drill, vil latency): its script, which
// process runs on which namespace, and the CAN-over-UDP link between the
// twin's virtual vehicle (laptop) and the actuator unit (mabx).
#include <sys/wait.h>

#include <cstdlib>
#include <string>

namespace vil::front::three_computers {

inline const std::string kScript = std::string(VIL_DEPLOY_DIR) + "/netns/three_computers.sh";
inline const std::string kTwinCan = "udp:10.77.0.1:29990,10.77.0.3:29991";
inline const std::string kActuatorCan = "udp:10.77.0.3:29991,10.77.0.1:29990";

// The namespace of a process (the ping-pong baseline runs where the planner and the actuator unit do).
inline std::string host_of(const std::string& process) {
  if (process == "vil-planner" || process == "vil-dds-pong") return "rugged-pc";
  if (process == "vil-actuator" || process == "vil-dds-ping") return "mabx";
  return "laptop";
}

// Runs a command line through the shell; its exit code, or -1.
inline int shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// `three_computers.sh up` / `down`: true when it worked.
inline bool network_up() {
  return shell(kScript + " up") == 0;
}
inline void network_down() {
  (void)shell(kScript + " down");
}

}  // namespace vil::front::three_computers
