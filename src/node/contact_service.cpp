#include <cmath>

#include "converter.h"
#include "format.h"
#include "mscr/mscr_force.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_space.h"
#include "mscr/mscr_status.h"
#include "services.h"
#include "status_table.h"

namespace mscr_planner
{

bool EquilibriumServices::serveContact(Contact::Request& request, Contact::Response& response)
{
  return guarded("~contact", response, [&] {
    const mscr_design& design = *core_.design;
    const double force = request.force;
    // The step-1 field is not used, and so not checked, when the contact starts from the last reach.
    const bool own = !request.from_last_reach;
    const double b1 = own ? request.field_strength : 0.0;
    const double psi = own ? request.field_angle : 0.0;
    const double alpha = own ? request.field_azimuth : 0.0;
    const double advance = own ? request.advance : core_.advance_min;
    response.success = false;
    response.model = core_.rod3 ? "rod3" : "uniform";
    if (!std::isfinite(force) || !std::isfinite(b1) || !std::isfinite(psi) || !std::isfinite(alpha)) {
      response.status = Contact::Response::INVALID_REQUEST;
      response.message = format("force, field_strength, field_angle and field_azimuth must be finite (got %g N, %g T, "
                                "%g rad, %g rad)",
                                force, b1, psi, alpha);
      return;
    }
    if (!(force >= design.force_min && force <= design.force_max)) {
      response.status = Contact::Response::FORCE_OUT_OF_BAND;
      response.message = format("force %g N is outside the safety band [%g, %g] N (perforation above, no lesion below)",
                                force, design.force_min, design.force_max);
      return;
    }
    const std::string bad_advance = core_.checkAdvance("advance", advance);
    if (own && !bad_advance.empty()) {
      response.status = Contact::Response::INVALID_REQUEST;
      response.message = bad_advance;
      return;
    }
    if (own && b1 < 0.0) {
      response.status = Contact::Response::INVALID_REQUEST;
      response.message = format("field_strength must not be negative (got %g T): turn field_angle by pi instead", b1);
      return;
    }
    if (own && b1 > design.max_field) {
      response.status = Contact::Response::FIELD_LIMIT;
      response.message = format("field_strength %g T is above max_field %g T", b1, design.max_field);
      return;
    }
    // The commanded field needs its coil currents at the clamp: placed before the solve, outside the mutex.
    ClampPlacement clamp;
    if (!core_.system->place(&clamp, &response.message)) {
      response.status = Contact::Response::TRANSFORM_FAILED;
      return;
    }
    // With a system of coils, the 3-D rod in their field (reach3_service.h).
    if (core_.rod3) {
      core_.rod3->contact(request, clamp, response);
      return;
    }
    const FieldLimitPtr limit = core_.system->limit(clamp);
    std::lock_guard<std::mutex> lock(core_.mutex);
    mscr_catheter& kit = *core_.kit;
    const mscr_state* start = nullptr;
    double azimuth = alpha;
    if (request.from_last_reach) {
      if (!core_.last_reach.have) {
        response.status = Contact::Response::NO_REACH_STATE;
        response.message = "no successful reach yet: call ~reach first or give the step-1 field (from_last_reach false)";
        return;
      }
      const mscr_status st = core_.moveKit(core_.last_reach.advance);
      if (st != MSCR_OK) {
        response.status = serviceStatus(st);
        response.message = format("the rod of the last reach could not be had: %s", mscr_strerror(st));
        return;
      }
      start = core_.last_reach.state.get();
      azimuth = core_.last_reach.azimuth;
    } else {
      mscr_status st = core_.moveKit(advance);
      if (st == MSCR_OK) st = mscr_shape_solve(kit.rod, b1, psi, &core_.params, kit.scratch, kit.free_state);
      if (st != MSCR_OK) {
        response.status = serviceStatus(st);
        response.message = format("no step-1 equilibrium at %g T, %g rad: %s", b1, psi, mscr_strerror(st));
        return;
      }
      start = kit.free_state;
    }
    response.step1_field_strength = start->field;
    response.field_angle = start->field_angle;
    response.field_azimuth = azimuth;
    response.advance = kit.advance;
    mscr_force_result r;
    const mscr_status st = mscr_force_within(kit.rod, start, force, design.max_field, limit.get(), azimuth,
                                             &core_.params, kit.scratch, &r, kit.pinned_state);
    if (st != MSCR_OK && st != MSCR_EUNATTAINABLE && st != MSCR_ECURRENT) {
      // A straight step-1 rod (no field, or a field along the rod) cannot be pressed sideways (MSCR_ESINGULAR): a
      // request outside the domain of ~contact, not a failure of the solver.
      response.status = serviceStatus(st);
      response.message =
          format("contact from %g T, %g rad failed: %s", start->field, start->field_angle, mscr_strerror(st));
      return;
    }
    response.field_strength = r.field2;
    response.field = fieldVector(r.field2, start->field_angle, azimuth);
    double f[3], tip[3];
    mscr_space_from_plane(r.force_x, r.force_y, azimuth, f);
    mscr_space_from_plane(start->tip_x, start->tip_y, azimuth, tip);
    response.contact_force = vector3Msg(f);
    response.force = r.force;
    response.tip = pointMsg(tip);
    response.uniform_tip = response.tip;
    // The currents of B2 (of the largest force within the coils when they fall short).
    CoilCurrents currents;
    std::string warning;
    uint8_t currents_status = Contact::Response::OK;
    std::string currents_why;
    const bool have_currents = core_.fieldCurrents(clamp, r.field2, start->field_angle, azimuth, &currents,
                                                   &currents_status, &currents_why, &warning);
    response.coil_names = currents.coil_names;
    response.currents = currents.currents;
    if (st == MSCR_ECURRENT) {
      response.status = serviceStatus(st);
      const double cap = mscr_field_cap(limit.get(), design.max_field, start->field_angle, azimuth);
      response.message = format("force %g N from %g T is attainable only beyond the coils of '%s' at the clamp: the "
                                "largest feasible field along it is %.6g T, where the force is %.6g N; nothing was "
                                "commanded",
                                force, start->field, mscr_system_name(&core_.system->system()), cap, r.force);
      return;
    }
    if (st == MSCR_EUNATTAINABLE) {
      response.status = serviceStatus(st);
      response.message = format("force %g N is not attainable from %g T up to max_field %g T: the largest available "
                                "is %.6g N at %.6g T",
                                force, start->field, design.max_field, r.force, r.field2);
      return;
    }
    if (!have_currents) {
      response.status = currents_status;
      response.message = currents_why;
      return;
    }
    response.status = Contact::Response::OK;
    response.success = true;
    if (azimuth == 0.0 && kit.advance == 0.0)
      response.message = format("%.6g N on the tip at %.6g T, %.6g rad (from %.6g T)", r.force, r.field2,
                                start->field_angle, start->field);
    else
      response.message = format("%.6g N on the tip at %.6g T, %.6g rad, azimuth %.6g rad, advance %.6g m (from %.6g "
                                "T)",
                                r.force, r.field2, start->field_angle, azimuth, kit.advance, start->field);
    if (!warning.empty()) response.message += "; warning: " + warning;
    const std_msgs::Header h = core_.header();
    core_.publishCenterline(*kit.rod, *kit.pinned_state, azimuth, h, response.centerline);
    core_.publishField(h, r.field2, start->field_angle, azimuth, kit.advance, true, &currents, &clamp);
  });
}

}  // namespace mscr_planner
