#include <cmath>
#include <new>
#include <vector>

#include "converter.h"
#include "format.h"
#include "mscr/mscr_space.h"
#include "mscr/mscr_status.h"
#include "services.h"
#include "status_table.h"

namespace mscr_planner
{

namespace
{

// The workspace map runs on one thread (one core), so that the services keep the other core of a two-core machine
// while it is computed.
const unsigned kMapThreads = 1;

// With a system of coils the map is cut at their limit at the clamp, so the map's thread first waits this long for the
// clamp's transform into the system's frame (the node may start before tf has it).
const double kClampWait = 10.0;  // [s]

enum class Placed { kYes, kNo, kCanceled };

// The clamp placed in the system's frame, asked again until it is had, kClampWait has passed, or cancel is raised or
// ROS shuts down (each ask waits up to ~transform_timeout).
Placed placeClamp(const NavigationSystem& system, const volatile int* cancel, ClampPlacement* clamp)
{
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(kClampWait);
  std::string why;
  for (;;) {
    if (system.place(clamp, &why)) return Placed::kYes;
    if (__atomic_load_n(cancel, __ATOMIC_ACQUIRE) || !ros::ok()) return Placed::kCanceled;
    if (ros::WallTime::now() >= deadline) return Placed::kNo;
    ros::WallDuration(0.1).sleep();
  }
}

}  // namespace

WorkspaceService::WorkspaceService(ros::NodeHandle& nh, Registry& registry, NodeCore& core,
                                   const NodeParameters& parameters)
    : core_(core), enabled_(parameters.workspace_map), map_spec_(parameters.map), section_spec_(parameters.section)
{
  map_spec_.threads = kMapThreads;
  map_spec_.cancel = &cancel_;
  section_spec_.map = map_spec_;
  if (enabled_) {
    // The map's thread gets rods of its own, so that it shares no core object with the services.
    mscr_rod* at_min = nullptr;
    if (mscr_rod_advance(core.rod.get(), &core.shaft, core.advance_min, &at_min, nullptr, 0) != MSCR_OK)
      throw std::bad_alloc();  // the range was checked with the parameters: only memory can be missing
    map_rod_.reset(at_min);
    if (core.advance_max > core.advance_min) {
      map_base_rod_.reset(mscr_rod_clone(core.rod.get()));
      if (!map_base_rod_) throw std::bad_alloc();
    }
  }
  server_ = registry.service(nh.advertiseService("workspace", &WorkspaceService::serveWorkspace, this));
}

WorkspaceService::~WorkspaceService()
{
  __atomic_store_n(&cancel_, 1, __ATOMIC_RELEASE);
  if (thread_.joinable()) thread_.join();
}

void WorkspaceService::start()
{
  if (!enabled_) return;
  state_ = MapState::kComputing;
  started_ = ros::WallTime::now();
  thread_ = std::thread(&WorkspaceService::computeWorkspaceMap, this);
}

void WorkspaceService::computeWorkspaceMap()
{
  Workspace::Response response;
  std::shared_ptr<const mscr_workspace_map> owned;
  std::unique_ptr<mscr_space_map, CoreDeleter> solid;
  // An outline that lies below the axis is cut away whole: it leaves no section (and no marker).
  std::vector<const mscr_polygon*> reachable_sections, force_capable_sections;
  std_msgs::Header h;  // stamped when the map is finished
  try {
    response.max_field = map_spec_.max_field;
    response.force_min = map_spec_.force_min;
    response.advance_min = core_.advance_min;
    response.advance_max = core_.advance_max;
    // With coils: the planar map cut at their limit at the clamp, and no solid in space (the limit is not symmetric
    // about the clamp's axis, so the planar set swept about it is not the set in space).
    const NavigationSystem& system = *core_.system;
    const bool coils = !system.ideal();
    ClampPlacement clamp;
    FieldLimitPtr limit;
    mscr_workspace_map_spec spec = map_spec_;
    bool placed = true;
    if (coils) {
      const Placed p = placeClamp(system, &cancel_, &clamp);
      if (p == Placed::kCanceled) return;  // the node is shutting down
      placed = p == Placed::kYes;
      if (placed) {
        limit = system.limit(clamp);
        spec.field_limit = limit.get();
      }
    }
    if (!placed) {
      response.status = Workspace::Response::TRANSFORM_FAILED;
      response.message = format("the workspace map failed: the clamp cannot be placed in the navigation system, no "
                                "transform from '%s' to '%s' within %g s of the start, so the coils' limit at the "
                                "clamp is unknown",
                                core_.frame_id.c_str(), system.frame().c_str(), kClampWait);
    } else {
      const ros::WallTime start = ros::WallTime::now();
      mscr_workspace_map* map = nullptr;
      char why[512] = "";
      const mscr_status st = mscr_workspace_map_compute(map_rod_.get(), &spec, &core_.params, &map, why, sizeof why);
      if (st == MSCR_ECANCELED) return;  // the node is shutting down
      owned.reset(map, CoreDeleter());
      // The solid in space: the planar map's section for a single advance, a map over the range otherwise.
      mscr_status space_st = MSCR_OK;
      if (st == MSCR_OK && !coils) {
        mscr_space_map* sm = nullptr;
        if (map_base_rod_) {
          space_st = mscr_space_map_compute(map_base_rod_.get(), &section_spec_, &core_.params, &sm, why, sizeof why);
          if (space_st == MSCR_ECANCELED) return;
        } else {
          space_st = mscr_space_map_of_planar(map, &sm, why, sizeof why);
        }
        solid.reset(sm);
      }
      response.compute_time = (ros::WallTime::now() - start).toSec();
      if (st != MSCR_OK || space_st != MSCR_OK) {
        response.status = serviceStatus(st != MSCR_OK ? st : space_st);
        response.message = std::string(st != MSCR_OK ? "the workspace map failed: "
                                                     : "the workspace map in space failed: ") +
                           (why[0] ? why : mscr_strerror(st != MSCR_OK ? st : space_st));
      } else {
        h = core_.header();
        response.status = Workspace::Response::OK;
        response.success = true;
        response.reachable_boundary.header = h;
        response.reachable_boundary.polygon = polygonMsg(map->boundary);
        for (size_t i = 0; i < map->n_force_capable; ++i)
          response.force_capable_boundaries.push_back(polygonMsg(map->force_capable[i]));
        response.reachable_area = map->reachable_area;
        response.force_capable_area = map->force_capable_area;
        response.field_step = map->field_step;
        response.angle_step = map->angle_step;
        response.outline_accuracy = map->cell;
        response.inert = map->inert != 0;
        if (solid) {
          for (size_t i = 0; i < solid->n_reachable; ++i)
            if (solid->reachable[i].n_points >= 4) reachable_sections.push_back(&solid->reachable[i]);
          for (size_t i = 0; i < solid->n_force_capable; ++i)
            if (solid->force_capable[i].n_points >= 4) force_capable_sections.push_back(&solid->force_capable[i]);
          for (const mscr_polygon* section : reachable_sections)
            response.reachable_sections.push_back(polygonMsg(*section));
          for (const mscr_polygon* section : force_capable_sections)
            response.force_capable_sections.push_back(polygonMsg(*section));
          response.reachable_section_area = solid->reachable_area;
          response.force_capable_section_area = solid->force_capable_area;
          response.reachable_volume = solid->reachable_volume;
          response.force_capable_volume = solid->force_capable_volume;
        } else {  // not computed: no sections, and areas and volumes unknown
          response.reachable_section_area = response.force_capable_section_area = NAN;
          response.reachable_volume = response.force_capable_volume = NAN;
        }
        if (map->inert) {
          response.message = "the design cannot bend: the tip stays at the unloaded tip, a set of no area";
        } else {
          response.message = format("reachable set %.6g mm^2 (boundary of %zu points), force >= %g N on %.6g mm^2 "
                                    "(%zu outlines), grid %g mT x %g deg up to %g T, computed in %.2f s",
                                    1e6 * map->reachable_area, response.reachable_boundary.polygon.points.size(),
                                    map->spec.force_min, 1e6 * map->force_capable_area, map->n_force_capable,
                                    1e3 * map->field_step, map->angle_step * 180.0 / M_PI, map->spec.max_field,
                                    response.compute_time);
          if (solid)
            response.message += format("; in space over the advances [%g, %g] m: %.6g mm^3 reachable, %.6g mm^3 "
                                       "force-capable (sections %.6g and %.6g mm^2)",
                                       core_.advance_min, core_.advance_max, 1e9 * solid->reachable_volume,
                                       1e9 * solid->force_capable_volume, 1e6 * solid->reachable_area,
                                       1e6 * solid->force_capable_area);
        }
        if (coils) {
          size_t beyond = 0;
          for (size_t i = 0; i < map->n_fields * map->n_angles; ++i)
            if (map->samples[i].status == MSCR_ECURRENT) ++beyond;
          response.message += format("; cut at the coils' limit of '%s' at the clamp, (%g, %g, %g) m in '%s' (%zu "
                                     "samples beyond it); no solid in space with coils (their limit is not symmetric "
                                     "about the clamp's axis): no sections, their areas and the volumes NaN",
                                     mscr_system_name(&system.system()), clamp.position[0], clamp.position[1],
                                     clamp.position[2], system.frame().c_str(), beyond);
        }
      }
    }
  } catch (const std::exception& e) {  // no memory for the messages: the map is reported as failed, not lost silently
    response = Workspace::Response();
    response.status = Workspace::Response::SOLVER_FAILED;
    response.message = std::string("the workspace map failed: ") + e.what();
    owned.reset();
  }
  const bool ok = response.status == Workspace::Response::OK;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    map_ = ok ? owned : nullptr;
    response_ = response;
    state_ = ok ? MapState::kReady : MapState::kFailed;
  }
  if (!ros::ok()) return;  // shutting down: nobody to tell
  if (ok) {
    try {
      core_.markers.showWorkspace(h, *owned, reachable_sections, force_capable_sections);
    } catch (const std::exception& e) {
      ROS_ERROR("mscr_planner: the workspace markers could not be published: %s", e.what());
    }
    ROS_INFO("mscr_planner: workspace map: %s", response.message.c_str());
  } else {
    ROS_ERROR("mscr_planner: %s; ~reach keeps its built-in first guesses", response.message.c_str());
  }
}

std::shared_ptr<const mscr_workspace_map> WorkspaceService::readyMap(MapState* state)
{
  std::lock_guard<std::mutex> lock(mutex_);
  *state = state_;
  return state_ == MapState::kReady ? map_ : nullptr;
}

bool WorkspaceService::serveWorkspace(Workspace::Request&, Workspace::Response& response)
{
  return guarded("~workspace", response, [&] {
    std::lock_guard<std::mutex> lock(mutex_);
    switch (state_) {
      case MapState::kReady:
      case MapState::kFailed:
        response = response_;
        return;
      case MapState::kComputing:
        response.message = format("the workspace map is being computed (for %.2f s so far): ask again shortly",
                                  (ros::WallTime::now() - started_).toSec());
        break;
      case MapState::kOff:
        response.message = "the workspace map is off (~workspace_map is false)";
        break;
    }
    response.status = Workspace::Response::NOT_READY;
    response.success = false;
    response.max_field = map_spec_.max_field;
    response.force_min = map_spec_.force_min;
  });
}

}  // namespace mscr_planner
