// The one table from a core status to a service status (no master): every status of mscr_status.h, and a value
// outside the enum.
#include <gtest/gtest.h>

#include "mscr/mscr_status.h"
#include "mscr_planner/Reach.h"
#include "status_table.h"

using mscr_planner::Reach;
using mscr_planner::serviceStatus;

TEST(StatusTable, EveryCoreStatusHasItsServiceStatus)
{
  const struct {
    mscr_status core;
    uint8_t service;
  } expected[] = {
      {MSCR_OK, Reach::Response::OK},
      {MSCR_EINVAL, Reach::Response::INVALID_REQUEST},
      {MSCR_ENOMEM, Reach::Response::SOLVER_FAILED},
      {MSCR_EMAXITER, Reach::Response::SOLVER_FAILED},
      {MSCR_EFOLD, Reach::Response::SOLVER_FAILED},
      // The field limit is FIELD_LIMIT from every service (~reach answered SOLVER_FAILED for it).
      {MSCR_EFIELD, Reach::Response::FIELD_LIMIT},
      {MSCR_EUNREACHABLE, Reach::Response::UNREACHABLE},
      {MSCR_EUNATTAINABLE, Reach::Response::FORCE_UNATTAINABLE},
      // A straight rod pressed along its axis: a request outside the domain, not a failure of the solver.
      {MSCR_ESINGULAR, Reach::Response::INVALID_REQUEST},
      {MSCR_EIO, Reach::Response::SOLVER_FAILED},
      {MSCR_EFORMAT, Reach::Response::SOLVER_FAILED},
      {MSCR_ECANCELED, Reach::Response::SOLVER_FAILED},
      {MSCR_EUNSAFE, Reach::Response::UNSAFE_PATH},
      // The navigation system's coils cannot make the field.
      {MSCR_ECURRENT, Reach::Response::CURRENT_LIMIT},
  };
  // Every status of the enum, in order, is in the list above.
  int next = MSCR_OK;
  for (const auto& row : expected) {
    EXPECT_EQ(static_cast<int>(row.core), next++);
    EXPECT_EQ(serviceStatus(row.core), row.service) << mscr_strerror(row.core);
  }
  EXPECT_EQ(next, static_cast<int>(MSCR_ECURRENT) + 1);
}

TEST(StatusTable, AValueOutsideTheEnumIsASolverFailure)
{
  EXPECT_EQ(serviceStatus(static_cast<mscr_status>(MSCR_ECURRENT + 1)), Reach::Response::SOLVER_FAILED);
  EXPECT_EQ(serviceStatus(static_cast<mscr_status>(-1)), Reach::Response::SOLVER_FAILED);
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
