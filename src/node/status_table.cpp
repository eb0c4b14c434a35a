#include "status_table.h"

#include "mscr_planner/Contact.h"
#include "mscr_planner/Plan.h"
#include "mscr_planner/Predict.h"
#include "mscr_planner/Reach.h"
#include "mscr_planner/Workspace.h"

namespace mscr_planner
{

namespace
{

using R = Reach::Response;

// Every service declares the same values; the table is written once, in Reach's names.
#define MSCR_SAME_STATUS(name)                                                                                      \
  static_assert(int{R::name} == int{Contact::Response::name} && int{R::name} == int{Predict::Response::name} &&   \
                    int{R::name} == int{Workspace::Response::name} && int{R::name} == int{Plan::Response::name},    \
                "the services' status " #name " differs")
MSCR_SAME_STATUS(OK);
MSCR_SAME_STATUS(INVALID_REQUEST);
MSCR_SAME_STATUS(UNREACHABLE);
MSCR_SAME_STATUS(FORCE_UNATTAINABLE);
MSCR_SAME_STATUS(FIELD_LIMIT);
MSCR_SAME_STATUS(SOLVER_FAILED);
MSCR_SAME_STATUS(UNSAFE_PATH);
MSCR_SAME_STATUS(CURRENT_LIMIT);
#undef MSCR_SAME_STATUS

const struct {
  mscr_status core;
  uint8_t service;
} kTable[] = {
    {MSCR_OK, R::OK},
    {MSCR_EINVAL, R::INVALID_REQUEST},
    {MSCR_ESINGULAR, R::INVALID_REQUEST},
    {MSCR_EFIELD, R::FIELD_LIMIT},
    {MSCR_EUNREACHABLE, R::UNREACHABLE},
    {MSCR_EUNATTAINABLE, R::FORCE_UNATTAINABLE},
    {MSCR_EUNSAFE, R::UNSAFE_PATH},
    {MSCR_ECURRENT, R::CURRENT_LIMIT},
};

}  // namespace

uint8_t serviceStatus(mscr_status st)
{
  for (const auto& row : kTable)
    if (row.core == st) return row.service;
  return R::SOLVER_FAILED;
}

}  // namespace mscr_planner
