// The libtraci build of sumo_backend.cpp (see there).
#include "sumo_backend.cpp"  // NOLINT(bugprone-suspicious-include)
