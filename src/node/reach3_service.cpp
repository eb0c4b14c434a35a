#include "reach3_service.h"

#include <cmath>
#include <memory>
#include <mutex>
#include <new>
#include <string>

#include "converter.h"
#include "format.h"
#include "mscr/mscr_scratch.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_space.h"
#include "mscr/mscr_state.h"
#include "mscr/mscr_status.h"
#include "node_core.h"
#include "state_tracker.h"
#include "status_table.h"

namespace mscr_planner {

namespace {

struct Rod3Deleter {
  void operator()(mscr_state3 *s) const { mscr_state3_free(s); }
  void operator()(mscr_rod3_work *w) const { mscr_rod3_work_free(w); }
};
using State3Ptr = std::unique_ptr<mscr_state3, Rod3Deleter>;
using Work3Ptr = std::unique_ptr<mscr_rod3_work, Rod3Deleter>;

// What the solves of one request hold: the rod at the advance, the 3-D work and states, and the planar scratch and
// state of the uniform model. Allocated per request, so that requests on several threads share nothing.
struct Solves {
  RodPtr rod;
  Work3Ptr work;
  State3Ptr state, pressed;
  ScratchPtr scratch;
  StatePtr planar;

  // The plain rod advanced by advance [m] on shaft; false with *why when the advance is refused. Throws
  // std::bad_alloc.
  bool open(const mscr_rod &plain, const mscr_shaft &shaft, double advance, std::string *why)
  {
    mscr_rod *advanced = nullptr;
    char text[256] = "";
    const mscr_status st = mscr_rod_advance(&plain, &shaft, advance, &advanced, text, sizeof text);
    rod.reset(advanced);
    if (st == MSCR_ENOMEM) throw std::bad_alloc();
    if (st != MSCR_OK || !rod) {
      *why = text[0] ? text : mscr_strerror(st);
      return false;
    }
    const size_t n = rod->n_elements, points = mscr_space_centerline_points(rod.get());
    work.reset(mscr_rod3_work_alloc(n));
    state.reset(mscr_state3_alloc(n, points));
    pressed.reset(mscr_state3_alloc(n, points));
    scratch.reset(mscr_scratch_alloc(n));
    planar.reset(mscr_state_alloc(n));
    if (!work || !state || !pressed || !scratch || !planar) throw std::bad_alloc();
    return true;
  }
};

double norm3(const double v[3]) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

double distance3(const double a[3], const double b[3])
{
  const double d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
  return norm3(d);
}

// The field of fs at the clamp (the origin of its frame), in the clamp's frame: false when it is undefined there.
bool fieldAtClamp(const mscr_field3_system &fs, double b[3])
{
  const double origin[3] = {0.0, 0.0, 0.0};
  double g[9];
  return mscr_field3_system_eval(const_cast<mscr_field3_system *>(&fs), origin, b, g) == 0;
}

CoilCurrents currentsMsg(const mscr_system &s, const double *currents)
{
  CoilCurrents out;
  const size_t n = mscr_system_coil_count(&s);
  for (size_t k = 0; k < n; ++k) {
    out.coil_names.push_back(mscr_system_coil_name(&s, k));
    out.currents.push_back(currents[k]);
  }
  return out;
}

// The largest factor of currents within the coils' current and power limits (infinite without limits): where the
// press's rise of the currents stops at the coils (mscr_rod3_press also stops it at max_field at the clamp, and short
// of both where the pinned state cannot be followed).
double coilScale(const mscr_system &s, const double *currents)
{
  double c = INFINITY, power = 0.0;
  for (size_t k = 0; k < mscr_system_coil_count(&s); ++k) {
    const double limit = mscr_system_max_current(&s, k);
    if (currents[k] != 0.0 && std::isfinite(limit)) c = std::fmin(c, limit / std::fabs(currents[k]));
    const double r = mscr_system_coil_resistance(&s, k);
    if (std::isfinite(r)) power += r * currents[k] * currents[k];
  }
  const double max_power = mscr_system_max_power(&s);
  if (std::isfinite(max_power) && power > 0.0) c = std::fmin(c, std::sqrt(max_power / power));
  return c;
}

// A press that falls short at the factor scale of currents, with field2 [T] at the clamp there: what stopped the rise
// (the coils: CURRENT_LIMIT; max_field or a pinned state that could not be followed further: FORCE_UNATTAINABLE) in
// *status and a phrase in *what.
void pressStop(const mscr_system &s, const double *currents, double scale, double field2, double max_field,
               uint8_t *status, std::string *what)
{
  const double tight = 1.0 - 1e-9;
  if (scale >= tight * coilScale(s, currents)) {
    *status = serviceStatus(MSCR_ECURRENT);
    *what = format("beyond the coils of '%s' at the clamp", mscr_system_name(&s));
  } else if (field2 >= tight * max_field) {
    *status = serviceStatus(MSCR_EUNATTAINABLE);
    *what = format("with a field above max_field %g T at the clamp", max_field);
  } else {
    *status = serviceStatus(MSCR_EUNATTAINABLE);
    *what = "with a larger rise of the currents than the pinned 3-D rod was followed to";
  }
}

// [rad] The angle of the tangent t, projected into the bending plane of azimuth, from +x (counter-clockwise).
double tipAngle(const double t[3], double azimuth)
{
  return std::atan2(t[1] * std::cos(azimuth) + t[2] * std::sin(azimuth), t[0]);
}

// The uniform model of the field b [T] at the clamp (clamp frame) on rod: the planar step-1 tip turned into its
// bending plane, in tip; false when it is not solved.
bool uniformTip(Solves &s, const mscr_params &params, const double b[3], double tip[3])
{
  double strength, angle, azimuth;
  mscr_space_field_of_vector(b, &strength, &angle, &azimuth);
  mscr_params p = params;
  // The field of the currents may lie a rounding above max_field.
  p.max_field = std::fmax(p.max_field, strength);
  if (mscr_shape_solve(s.rod.get(), strength, angle, &p, s.scratch.get(), s.planar.get()) != MSCR_OK) return false;
  mscr_space_from_plane(s.planar->tip_x, s.planar->tip_y, azimuth, tip);
  return true;
}

} // namespace

Reach3::Reach3(NodeCore &core) : core_(core) {}

void Reach3::reach(const geometry_msgs::Point &target, double press, double lo, double hi, const ClampPlacement &clamp,
                   const mscr_field_limit *limit, bool command, Reach::Response &response)
{
  response.success = false;
  response.model = "rod3";
  const mscr_system &sys = core_.system->system();
  const char *name = mscr_system_name(&sys);
  mscr_rod3_reach_spec spec;
  mscr_rod3_reach_spec_default(&spec, &core_.design->material);
  spec.system = &sys;
  for (int k = 0; k < 3; ++k)
    spec.clamp[k] = clamp.position[k];
  for (int k = 0; k < 9; ++k)
    spec.rotation[k] = clamp.rotation[k];
  spec.space.reach = core_.reach_spec;
  spec.space.reach.field_limit = limit;
  spec.space.advance_min = lo;
  spec.space.advance_max = hi;
  spec.space.shaft = core_.shaft;
  spec.space.press_force = press;
  const double xyz[3] = {target.x, target.y, target.z};
  mscr_rod3_reach_result r = {};
  char why[512] = "";
  mscr_state3 *raw = nullptr;
  const mscr_status st = mscr_rod3_reach_state(core_.rod.get(), xyz, &spec, &core_.params, &r, &raw, why, sizeof why);
  // The answer's state (the ramp from the straight rod that the answer is): its centreline and the tip's tangent.
  const State3Ptr answer(raw);
  const std::string where =
      lo == hi ? format("at the advance %g m", lo) : format("over the advances [%g, %g] m", lo, hi);
  if (st != MSCR_OK && st != MSCR_EUNREACHABLE && st != MSCR_EUNATTAINABLE && st != MSCR_ECURRENT) {
    // MSCR_EFIELD (the field undefined on the rod) among them: the status table's.
    response.status = serviceStatus(st);
    response.message = format("reach of (%g, %g, %g) m with the 3-D rod in the field of '%s' failed: %s; nothing was "
                              "commanded",
                              target.x, target.y, target.z, name, why[0] ? why : mscr_strerror(st));
    return;
  }
  // Without a single 3-D solve (the uniform model's answer already beyond the coils) the planned field is that
  // answer's, and no tip is known.
  const bool solved = r.solves > 0;
  const double *b = solved ? r.field_vector : r.uniform_field_vector;
  double strength, angle, azimuth;
  mscr_space_field_of_vector(b, &strength, &angle, &azimuth);
  response.field_strength = strength;
  response.field_angle = angle;
  response.field_azimuth = azimuth;
  response.field = vector3Msg(b);
  response.advance = r.advance;
  const double unknown[3] = {NAN, NAN, NAN};
  response.tip = pointMsg(solved ? r.tip : unknown);
  response.distance = solved ? r.distance : NAN;
  response.tip_angle = NAN;
  response.uniform_tip = pointMsg(solved ? r.uniform_tip : unknown);
  response.uniform_error = solved ? r.uniform_error : NAN;
  response.uniform_miss = solved ? r.uniform_miss : NAN;
  CoilCurrents currents;
  if (solved) currents = currentsMsg(sys, r.currents);
  response.coil_names = currents.coil_names;
  response.currents = currents.currents;
  // The press: |B| at the clamp of the risen currents, and the wall's force there.
  if (press > 0.0 && r.reachable) {
    mscr_field3_system risen;
    mscr_field3_system_set(&risen, &sys, clamp.position, clamp.rotation, r.press_currents);
    double b2[3];
    response.press_field_strength = fieldAtClamp(risen, b2) ? norm3(b2) : NAN;
    response.press_force = norm3(r.press_force);
  }
  mscr_field3_system field;
  mscr_field3_system_set(&field, &sys, clamp.position, clamp.rotation, r.currents);
  if (answer) response.tip_angle = tipAngle(answer->tip_tangent, azimuth);
  // The clamp outside the calibration's workspace: the system's warning.
  const std::string warning = core_.system->workspaceWarning(clamp);
  const std::string tail = warning.empty() ? std::string() : "; warning: " + warning;
  if (st == MSCR_EUNREACHABLE) {
    response.status = serviceStatus(st);
    response.message =
        format("target (%g, %g, %g) m is not reached by the 3-D rod in the field of '%s' %s: %s; the "
               "nearest tip is (%.6g, %.6g, %.6g) m, %.3g m away, at %.6g T at the clamp, %.6g rad, "
               "azimuth %.6g rad, advance %.6g m%s",
               target.x, target.y, target.z, name, where.c_str(), why[0] ? why : mscr_strerror(st), r.tip[0], r.tip[1],
               r.tip[2], r.distance, strength, angle, azimuth, r.advance, tail.c_str());
    return;
  }
  if (st == MSCR_ECURRENT) {
    response.status = serviceStatus(st);
    const double cap = mscr_field_cap(limit, core_.reach_spec.max_field, angle, azimuth);
    const std::string nearest =
        solved ? format("the nearest feasible tip is (%.6g, %.6g, %.6g) m, %.3g m away, at %.6g T at the clamp, %.6g "
                        "rad, azimuth %.6g rad, advance %.6g m",
                        r.tip[0], r.tip[1], r.tip[2], r.distance, strength, angle, azimuth, r.advance)
               : format("the uniform model's answer is %.6g T at the clamp, %.6g rad, azimuth %.6g rad, advance %.6g m",
                        strength, angle, azimuth, r.advance);
    response.message = format("target (%g, %g, %g) m is reached by the 3-D rod %s only by currents beyond the coils of "
                              "'%s' at the clamp (%s): %s (the largest feasible field along it is %.6g T); nothing "
                              "was commanded%s",
                              target.x, target.y, target.z, where.c_str(), name, why[0] ? why : mscr_strerror(st),
                              nearest.c_str(), cap, tail.c_str());
    return;
  }
  if (st == MSCR_EUNATTAINABLE) {
    std::string stop;
    pressStop(sys, r.currents, r.press_scale, response.press_field_strength, core_.reach_spec.max_field,
              &response.status, &stop);
    response.message =
        format("target (%g, %g, %g) m is reached by the 3-D rod %s but presses with %g N only %s: %s "
               "(at most %.6g N, with %.6g times the currents, from %.6g T at the clamp, %.6g rad, "
               "azimuth %.6g rad, advance %.6g m); nothing was commanded%s",
               target.x, target.y, target.z, where.c_str(), press, stop.c_str(), why[0] ? why : mscr_strerror(st),
               norm3(r.press_force), r.press_scale, strength, angle, azimuth, r.advance, tail.c_str());
    return;
  }
  if (!answer) throw std::bad_alloc(); // an answer has its state: only memory can be missing
  response.status = Reach::Response::OK;
  response.success = true;
  const std::string pressing =
      press > 0.0 ? format("; ~contact presses with %g N at %.6g times the currents, %.6g T at the clamp", press,
                           r.press_scale, response.press_field_strength)
                  : std::string();
  response.message = format("tip on (%.6g, %.6g, %.6g) m within %.2g m with the 3-D rod in the field of '%s' at %.6g T "
                            "at the clamp, %.6g rad, azimuth %.6g rad, advance %.6g m (%s; the uniform model's tip for "
                            "this field is %.3g mm away, and its own answer misses the target by %.3g mm)%s%s",
                            r.tip[0], r.tip[1], r.tip[2], r.distance, name, strength, angle, azimuth, r.advance,
                            where.c_str(), 1e3 * r.uniform_error, 1e3 * r.uniform_miss, pressing.c_str(), tail.c_str());
  std::lock_guard<std::mutex> lock(core_.mutex);
  if (command) {
    last_.field = field;
    last_.clamp = clamp;
    last_.advance = r.advance;
    last_.have = true;
  }
  const std_msgs::Header h = core_.header();
  core_.publishCenterline3(*answer, h, response.centerline);
  core_.markers.showTarget(h, target);
  core_.publishField(h, strength, angle, azimuth, r.advance, command, &currents, &clamp);
  response.direct_safe =
      core_.tracker.directMove(pathPoint(strength, angle, azimuth, r.advance), &response.direct_message);
}

void Reach3::contact(const Contact::Request &request, const ClampPlacement &placed, Contact::Response &response)
{
  response.success = false;
  response.model = "rod3";
  const mscr_design &design = *core_.design;
  const mscr_system &sys = core_.system->system();
  const char *name = mscr_system_name(&sys);
  const double force = request.force;
  mscr_field3_system from;
  ClampPlacement clamp = placed;
  double advance = request.advance;
  if (request.from_last_reach) {
    std::lock_guard<std::mutex> lock(core_.mutex);
    if (!last_.have) {
      response.status = Contact::Response::NO_REACH_STATE;
      response.message = "no successful reach yet: call ~reach first or give the step-1 field (from_last_reach false)";
      return;
    }
    // The step-1 state is the reach's: its currents at its clamp.
    from = last_.field;
    clamp = last_.clamp;
    advance = last_.advance;
  } else {
    const double b1 = request.field_strength;  // checked by the caller
    // The step-1 currents: the backward model's for the field given at the clamp.
    const geometry_msgs::Vector3 v = fieldVector(b1, request.field_angle, request.field_azimuth);
    const double b[3] = {v.x, v.y, v.z};
    CoilCurrents step1;
    uint8_t status = Contact::Response::OK;
    std::string why, warning;
    if (!core_.system->currents(clamp, b, &step1, &status, &why, &warning)) {
      response.status = status;
      response.message = why;
      return;
    }
    mscr_field3_system_set(&from, &sys, clamp.position, clamp.rotation, step1.currents.data());
  }
  double b1[3];
  if (!fieldAtClamp(from, b1)) {
    response.status = serviceStatus(MSCR_EFIELD);
    response.message =
        format("the field of '%s' is not defined at the clamp, (%g, %g, %g) m in '%s'; nothing was "
               "commanded",
               name, clamp.position[0], clamp.position[1], clamp.position[2], core_.system->frame().c_str());
    return;
  }
  double strength1, angle, azimuth;
  mscr_space_field_of_vector(b1, &strength1, &angle, &azimuth);
  response.step1_field_strength = strength1;
  response.field_angle = angle;
  response.field_azimuth = azimuth;
  response.advance = advance;
  Solves s;
  std::string advance_why;
  if (!s.open(*core_.rod, core_.shaft, advance, &advance_why)) {
    response.status = Contact::Response::INVALID_REQUEST;
    response.message = format("the rod at the advance %g m could not be had: %s", advance, advance_why.c_str());
    return;
  }
  // Step 1: the 3-D rod ramped to the step-1 currents, as a rising field takes it.
  const mscr_field3 f1 = {mscr_field3_system_eval, &from};
  char why[512] = "";
  mscr_status st =
      mscr_rod3_solve(s.rod.get(), &f1, nullptr, nullptr, &core_.params, s.work.get(), s.state.get(), why, sizeof why);
  if (st != MSCR_OK) {
    response.status = serviceStatus(st);
    response.message = format("no 3-D step-1 equilibrium in the field of '%s' (%.6g T at the clamp, %.6g rad): %s; "
                              "nothing was commanded",
                              name, strength1, angle, why[0] ? why : mscr_strerror(st));
    return;
  }
  response.tip = pointMsg(s.state->tip);
  double uniform[3] = {NAN, NAN, NAN};
  uniformTip(s, core_.params, b1, uniform);
  response.uniform_tip = pointMsg(uniform);
  response.uniform_error = distance3(uniform, s.state->tip);
  // Step 2: the same currents risen together until the pinned tip presses with the force.
  mscr_rod3_press_result pr = {};
  why[0] = '\0';
  st = mscr_rod3_press(s.rod.get(), &from, s.state.get(), force, &core_.params, s.work.get(), s.pressed.get(), &pr, why,
                       sizeof why);
  if (st != MSCR_OK && st != MSCR_EUNATTAINABLE) {
    response.status = serviceStatus(st);
    response.message = format("contact from %g T with the 3-D rod in the field of '%s' failed: %s", strength1, name,
                              why[0] ? why : mscr_strerror(st));
    return;
  }
  mscr_field3_system risen;
  mscr_field3_system_set(&risen, &sys, clamp.position, clamp.rotation, pr.currents);
  double b2[3] = {NAN, NAN, NAN};
  fieldAtClamp(risen, b2);
  response.field_strength = norm3(b2);
  response.field = vector3Msg(b2);
  response.contact_force = vector3Msg(pr.force);
  response.force = norm3(pr.force);
  CoilCurrents currents = currentsMsg(sys, pr.currents);
  response.coil_names = currents.coil_names;
  response.currents = currents.currents;
  const std::string warning = core_.system->workspaceWarning(clamp);
  const std::string tail = warning.empty() ? std::string() : "; warning: " + warning;
  if (st == MSCR_EUNATTAINABLE) {
    std::string stop;
    pressStop(sys, from.currents, pr.scale, response.field_strength, design.max_field, &response.status, &stop);
    response.message = format("force %g N from %g T is attainable with the 3-D rod only %s: %s (at most %.6g N, with "
                              "%.6g times the step-1 currents, %.6g T at the clamp); nothing was commanded%s",
                              force, strength1, stop.c_str(), why[0] ? why : mscr_strerror(st), response.force,
                              pr.scale, response.field_strength, tail.c_str());
    return;
  }
  response.status = Contact::Response::OK;
  response.success = true;
  response.message =
      format("%.6g N on the tip with the 3-D rod in the field of '%s' at %.6g times the step-1 currents, "
             "%.6g T at the clamp, %.6g rad, azimuth %.6g rad, advance %.6g m (from %.6g T; the uniform "
             "model's step-1 tip is %.3g mm away)%s",
             response.force, name, pr.scale, response.field_strength, angle, azimuth, advance, strength1,
             1e3 * response.uniform_error, tail.c_str());
  double strength2, angle2, azimuth2;
  mscr_space_field_of_vector(b2, &strength2, &angle2, &azimuth2);
  std::lock_guard<std::mutex> lock(core_.mutex);
  const std_msgs::Header h = core_.header();
  core_.publishCenterline3(*s.pressed, h, response.centerline);
  core_.publishField(h, strength2, angle2, azimuth2, advance, true, &currents, &clamp);
}

} // namespace mscr_planner
