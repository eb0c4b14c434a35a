// The one table from a core status to the status of a service answer. The values are the same in every service of
// the package (Reach.srv lists them), so that a navigation stack can react without parsing the message.
#ifndef MSCR_PLANNER_NODE_STATUS_TABLE_H
#define MSCR_PLANNER_NODE_STATUS_TABLE_H

#include <cstdint>

#include "mscr/mscr_status.h"

namespace mscr_planner
{

// The service status of a core status: MSCR_OK is OK; a request outside the solvers' domain (MSCR_EINVAL, and
// MSCR_ESINGULAR: a straight rod pressed along its axis) is INVALID_REQUEST; MSCR_EFIELD is FIELD_LIMIT;
// MSCR_EUNREACHABLE, MSCR_EUNATTAINABLE, MSCR_EUNSAFE and MSCR_ECURRENT are UNREACHABLE, FORCE_UNATTAINABLE,
// UNSAFE_PATH and CURRENT_LIMIT; every other status (the solvers', memory, files, a cancelled computation, a value
// outside the enum) is SOLVER_FAILED.
uint8_t serviceStatus(mscr_status st);

}  // namespace mscr_planner

#endif  // MSCR_PLANNER_NODE_STATUS_TABLE_H
