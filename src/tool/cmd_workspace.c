/* mscr workspace: where the step-1 tip can go under the field limit, and where it can still press with force_min. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"
#include "commands.h"
#include "navigation.h"
#include "mscr/mscr_clock.h"
#include "mscr/mscr_file.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_space.h"
#include "mscr/mscr_workspace_map.h"
#include "svg.h"

#define M_TO_MM 1e3
#define M2_TO_MM2 1e6
#define M3_TO_MM3 1e9
/* The figure: its size [px], the most tip points drawn (a finer grid is thinned evenly), the rod's shapes shown for
 * scale (at psi = pi, at these fractions of the maximum field) and the force colour bins. */
#define WS_FIG_WIDTH 760.0
#define WS_FIG_HEIGHT 640.0
#define WS_FIG_LEFT 80.0
#define WS_FIG_TOP 40.0
#define WS_FIG_LEGEND 190.0
/* The plot frame: what the legend leaves of the width, and of the height under the title and above the labels. */
#define WS_FIG_FRAME_W (WS_FIG_WIDTH - WS_FIG_LEFT - WS_FIG_LEGEND - 24.0)
#define WS_FIG_FRAME_H (WS_FIG_HEIGHT - WS_FIG_TOP - 64.0)
#define WS_FIG_POINTS_MAX 12000
#define WS_FIG_SHAPES 5
#define WS_FIG_BINS 5

static const char *const workspace_help[] = {
    "usage: mscr workspace --design PHI,... [flags]\n"
    "\n"
    "The workspace and force map of a design: the set of step-1 tip points reachable with 0 <= B1 <= the maximum\n"
    "field over all field directions (both bending directions), its outer boundary, and the subset where the tip,\n"
    "pinned there, can press with at least the minimum force by raising the field to the maximum (step 2).\n"
    "\n",
    MODEL_HELP,
    PLAN_SYSTEM_HELP,
    "                         (the map: B1 and the step-2 field at most the largest feasible field along psi;\n"
    "                         planar maps only, whose volumes of revolution are then null: the coils' limit is\n"
    "                         not symmetric about x)\n"
    "  --force-min-N F        the force the force-capable set must offer [N] (default: the design's, 0.1)\n"
    "  --field-step-mT DB     spacing of the B1 grid [mT] (default 1)\n"
    "  --angle-step-deg DPSI  spacing of the field-angle grid [deg] (default 1);\n",
    BOUND_MAP_HELP,
    "  --threads N            threads (default: all cores; the map does not depend on it)\n"
    "  --advance-range-m MIN,MAX  map in space over the advances MIN to MAX [m] of the catheter, 0 <= MIN <= MAX:\n"
    "                         the section (x, rho >= 0) of the solids of revolution about x that the reachable\n"
    "                         and force-capable sets sweep (default: the design's advance, --advance-m S meaning\n"
    "                         the range S,S, today's planar map; not both flags);\n",
    BOUND_ELEMENTS_HELP,
    BOUND_MAP_HELP,
    BOUND_SPACE_MAP_HELP,
    "  --advances N           maps computed across the range, 2 to 64 (default 11; needs a range MIN < MAX)\n"
    "  --plot FILE.svg        draw the map: tip points coloured by the force available, the outlines, the rod\n"
    "                         (with a range: the section's outlines in (x, rho))\n"
    "  --json                 print one JSON object: reachable_boundary (closed polygon, [x, y] in m),\n"
    "                         reachable_area_mm2, force_capable_boundaries (list of closed polygons; clockwise\n"
    "                         ones are holes), force_capable_area_mm2, reachable_volume_mm3 and\n"
    "                         force_capable_volume_mm3 (the solids that the sets' parts y >= 0 sweep about x),\n"
    "                         and the grid, accuracy and solver counts. With a range MIN < MAX the planar\n"
    "                         map's members give way to the section's: advance_range_m, advances,\n"
    "                         section_reachable and section_force_capable (lists of closed polygons [x, rho] in\n"
    "                         m), section_reachable_area_mm2, section_force_capable_area_mm2 and the two volumes\n"
    "\n"
    "A design that cannot bend gives an empty map (exit 0, with a message).\n"
    "exit status: 0 the map was computed; 1 it could not be (out of memory); 2 bad input\n",
    NULL};

/* A few-stop colour ramp (dark blue to yellow) for the force bins. */
static const char *bin_colors[WS_FIG_BINS] = {"#440154", "#3b528b", "#21918c", "#5ec962", "#fde725"};

/* Bin edges as multiples of force_min: below half, below it, up to twice, up to four times, above. */
static const double bin_edges[WS_FIG_BINS - 1] = {0.5, 1.0, 2.0, 4.0};

static int force_bin(double force, double force_min)
{
  int b = 0;
  while (b < WS_FIG_BINS - 1 && force >= bin_edges[b] * force_min)
    b++;
  return b;
}

/* A filled closed polygon in data units, written straight into the document (svg.h draws open polylines only). */
static void fill_polygon(const svg_axes *a, const mscr_polygon *p, const char *fill, double opacity)
{
  if (p->n_points < 3) return;
  fputs("<path d=\"", a->svg->out);
  for (size_t i = 0; i < p->n_points; i++)
    fprintf(a->svg->out, "%c%.2f %.2f", i ? 'L' : 'M', svg_px(a, p->xy[2 * i] * M_TO_MM),
            svg_py(a, p->xy[2 * i + 1] * M_TO_MM));
  fprintf(a->svg->out, "Z\" fill=\"%s\" fill-opacity=\"%g\" fill-rule=\"evenodd\" stroke=\"none\"/>\n", fill, opacity);
}

static void outline(const svg_axes *a, const mscr_polygon *p, const char *color, double width)
{
  double *x = malloc(2 * p->n_points * sizeof *x);
  if (x) {
    double *y = x + p->n_points;
    for (size_t i = 0; i < p->n_points; i++) {
      x[i] = p->xy[2 * i] * M_TO_MM;
      y[i] = p->xy[2 * i + 1] * M_TO_MM;
    }
    svg_polyline(a, x, y, p->n_points, color, width, NULL);
  }
  free(x);
}

/* The members that close both maps' answers: the time, the figure written and the message, if any. */
static void json_finish(json_writer *j, double elapsed, const char *plot, const char *message)
{
  json_number(j, "compute_s", elapsed);
  if (plot) json_string(j, "plot", plot);
  if (message) json_string(j, "message", message);
  json_end(j);
}

/* Start a figure of the workspace on f: the canvas s, and axes a in mm over [lo_x, hi_x] x [lo_y, hi_y] padded by 5 %
 * of the rod's length L [mm], with its legend's room on the right. */
static void begin_frame(svg_canvas *s, svg_axes *a, FILE *f, double L, const double lo[2], const double hi[2],
                        const char *y_label, const char *title)
{
  svg_begin(s, f, WS_FIG_WIDTH, WS_FIG_HEIGHT);
  const double pad = 0.05 * L;
  svg_axes_draw(a, s, WS_FIG_LEFT, WS_FIG_TOP, WS_FIG_FRAME_W, WS_FIG_FRAME_H, lo[0] - pad, hi[0] + pad, lo[1] - pad,
                hi[1] + pad, 1, "x [mm]", y_label, title);
}

/* Draw the map into f. Returns 0, or -1 with why. */
typedef struct {
  const mscr_workspace_map *map;
  model *m;
  double max_force; /* [N] the largest force of the map */
} map_figure;

static int draw_map(FILE *f, const void *arg, char *why, size_t why_size)
{
  const map_figure *fig = arg;
  const mscr_workspace_map *map = fig->map;
  model *m = fig->m;
  const double max_force = fig->max_force;
  const double L = m->kit->rod->length * M_TO_MM;
  double lo_x = 0.0, hi_x = L, lo_y = -0.1 * L, hi_y = 0.1 * L;
  for (size_t i = 0; i < map->n_fields * map->n_angles; i++) {
    const mscr_workspace_map_sample *q = &map->samples[i];
    if (q->status != MSCR_OK) continue;
    lo_x = fmin(lo_x, q->tip_x * M_TO_MM);
    hi_x = fmax(hi_x, q->tip_x * M_TO_MM);
    lo_y = fmin(lo_y, q->tip_y * M_TO_MM);
    hi_y = fmax(hi_y, q->tip_y * M_TO_MM);
  }
  char title[160];
  snprintf(title, sizeof title, "Workspace up to %g mT: reachable %.1f mm2, force >= %g N %.1f mm2",
           map->spec.max_field * MT_PER_T, map->reachable_area * M2_TO_MM2, map->spec.force_min,
           map->force_capable_area * M2_TO_MM2);
  svg_canvas s;
  svg_axes a;
  begin_frame(&s, &a, f, L, (const double[2]){lo_x, lo_y}, (const double[2]){hi_x, hi_y}, "y [mm]", title);

  for (size_t k = 0; k < map->n_force_capable; k++)
    fill_polygon(&a, &map->force_capable[k], "#e8590c", 0.18);
  /* Tip points, thinned evenly to at most WS_FIG_POINTS_MAX. */
  size_t stride = 1;
  while ((map->n_fields / stride + 1) * (map->n_angles / stride + 1) > WS_FIG_POINTS_MAX)
    stride++;
  for (size_t ai = 0; ai < map->n_angles; ai += stride)
    for (size_t fi = 0; fi < map->n_fields; fi += stride) {
      const mscr_workspace_map_sample *q = mscr_workspace_map_sample_at(map, ai, fi);
      if (q->status != MSCR_OK) continue;
      const char *c = isfinite(q->force) ? bin_colors[force_bin(q->force, map->spec.force_min)] : "#bbbbbb";
      svg_marker(&a, q->tip_x * M_TO_MM, q->tip_y * M_TO_MM, 1.3, c);
    }
  /* The rod at a few fields at psi = pi, for scale (through the shaft of an advanced rod). */
  mscr_state *st = m->kit->free_state;
  double *xyz = m->centerline;
  const size_t points = mscr_space_centerline_points(m->kit->rod);
  double *x = malloc(2 * points * sizeof *x);
  if (!x) {
    snprintf(why, why_size, "out of memory drawing the map");
    return -1;
  }
  double *y = x + points;
  for (int k = 0; k < WS_FIG_SHAPES; k++) {
    const double b = map->spec.max_field * (double)k / (WS_FIG_SHAPES - 1);
    if (mscr_shape_solve(m->kit->rod, b, M_PI, &m->params, m->kit->scratch, st) != MSCR_OK) continue;
    mscr_space_centerline(m->kit->rod, st, 0.0, xyz);
    for (size_t i = 0; i < points; i++) {
      x[i] = xyz[3 * i] * M_TO_MM;
      y[i] = xyz[3 * i + 1] * M_TO_MM;
    }
    svg_polyline(&a, x, y, points, "#555555", 1.2, k == 0 ? NULL : "5,3");
  }
  free(x);
  if (map->boundary.n_points > 0) outline(&a, &map->boundary, "#000000", 1.4);
  for (size_t k = 0; k < map->n_force_capable; k++)
    outline(&a, &map->force_capable[k], "#e8590c", 1.4);
  svg_marker(&a, 0.0, 0.0, 4.0, "black");

  svg_legend_entry legend[WS_FIG_BINS + 4];
  char labels[WS_FIG_BINS][48];
  size_t n = 0;
  legend[n++] = (svg_legend_entry){"reachable boundary", "#000000", NULL, 0};
  char fc_label[48];
  snprintf(fc_label, sizeof fc_label, "force >= %g N", map->spec.force_min);
  legend[n++] = (svg_legend_entry){fc_label, "#e8590c", NULL, 0};
  legend[n++] = (svg_legend_entry){"rod at psi = 180 deg", "#555555", "5,3", 0};
  (void)max_force;
  for (int b = 0; b < WS_FIG_BINS; b++) {
    const double f = map->spec.force_min;
    if (b == 0)
      snprintf(labels[b], sizeof labels[b], "tip, R < %g N", bin_edges[0] * f);
    else if (b == WS_FIG_BINS - 1)
      snprintf(labels[b], sizeof labels[b], "tip, R >= %g N", bin_edges[b - 1] * f);
    else
      snprintf(labels[b], sizeof labels[b], "tip, R %g-%g N", bin_edges[b - 1] * f, bin_edges[b] * f);
    legend[n++] = (svg_legend_entry){labels[b], bin_colors[b], NULL, 1};
  }
  legend[n++] = (svg_legend_entry){"tip, no step-2 answer", "#bbbbbb", NULL, 1};
  svg_legend_at(&s, WS_FIG_LEFT + WS_FIG_FRAME_W + 16.0, WS_FIG_TOP, legend, n);
  svg_end(&s);
  return 0;
}

/* Draw the section of a map in space into f: both sets filled and outlined, the unloaded rod at the least advance and
 * the clamp. */
typedef struct {
  const mscr_space_map *map;
  const mscr_space_map_spec *sm;
  double length; /* [m] of the plain rod */
} section_figure;

static int draw_section(FILE *f, const void *arg, char *why, size_t why_size)
{
  (void)why;
  (void)why_size;
  const section_figure *fig = arg;
  const mscr_space_map *map = fig->map;
  const mscr_space_map_spec *sm = fig->sm;
  const double length = fig->length;
  const double L = length * M_TO_MM;
  double lo_x = 0.0, hi_x = L + sm->advance_max * M_TO_MM, hi_y = 0.1 * L;
  for (size_t k = 0; k < map->n_reachable; k++)
    for (size_t i = 0; i < map->reachable[k].n_points; i++) {
      lo_x = fmin(lo_x, map->reachable[k].xy[2 * i] * M_TO_MM);
      hi_x = fmax(hi_x, map->reachable[k].xy[2 * i] * M_TO_MM);
      hi_y = fmax(hi_y, map->reachable[k].xy[2 * i + 1] * M_TO_MM);
    }
  char title[120];
  snprintf(title, sizeof title, "Section over the advances %g-%g mm, up to %g mT", sm->advance_min * M_TO_MM,
           sm->advance_max * M_TO_MM, sm->map.max_field * MT_PER_T);
  svg_canvas s;
  svg_axes a;
  begin_frame(&s, &a, f, L, (const double[2]){lo_x, 0.0}, (const double[2]){hi_x, hi_y}, "rho [mm]", title);
  for (size_t k = 0; k < map->n_force_capable; k++)
    fill_polygon(&a, &map->force_capable[k], "#e8590c", 0.18);
  for (size_t k = 0; k < map->n_reachable; k++)
    fill_polygon(&a, &map->reachable[k], "#1c7ed6", 0.08);
  /* The unloaded rod at the least advance, for scale. */
  const double rod_x[2] = {0.0, L + sm->advance_min * M_TO_MM}, rod_y[2] = {0.0, 0.0};
  svg_polyline(&a, rod_x, rod_y, 2, "#555555", 2.0, NULL);
  for (size_t k = 0; k < map->n_reachable; k++)
    outline(&a, &map->reachable[k], "#000000", 1.4);
  for (size_t k = 0; k < map->n_force_capable; k++)
    outline(&a, &map->force_capable[k], "#e8590c", 1.4);
  svg_marker(&a, 0.0, 0.0, 4.0, "black");
  char fc_label[48], least[48];
  snprintf(fc_label, sizeof fc_label, "force >= %g N", sm->map.force_min);
  snprintf(least, sizeof least, "rod, advance %g mm", sm->advance_min * M_TO_MM);
  const svg_legend_entry legend[] = {
      {"reachable section", "#000000", NULL, 0},
      {fc_label, "#e8590c", NULL, 0},
      {least, "#555555", NULL, 0},
  };
  const double legend_x = WS_FIG_LEFT + WS_FIG_FRAME_W + 16.0;
  svg_legend_at(&s, legend_x, WS_FIG_TOP, legend, sizeof legend / sizeof legend[0]);
  /* The areas and the volumes of the solids of revolution, below the legend. */
  char line[4][64];
  snprintf(line[0], sizeof line[0], "reachable:");
  snprintf(line[1], sizeof line[1], "%.1f mm2, %.0f mm3", map->reachable_area * M2_TO_MM2,
           map->reachable_volume * M3_TO_MM3);
  snprintf(line[2], sizeof line[2], "%s:", fc_label);
  snprintf(line[3], sizeof line[3], "%.1f mm2, %.0f mm3", map->force_capable_area * M2_TO_MM2,
           map->force_capable_volume * M3_TO_MM3);
  for (int k = 0; k < 4; k++)
    svg_text(&s, legend_x, WS_FIG_TOP + 120.0 + 16.0 * k, 11.0, "start", line[k]);
  svg_end(&s);
  return 0;
}

/* The map in space over the advances [range[0], range[1]] (range[0] < range[1]) with n_advances maps (0: the default)
 * on the grid of spec: prints it and returns the exit code. */
static int workspace_space(const char *cmd, model *m, const mscr_workspace_map_spec *spec, const double range[2],
                           size_t n_advances, const char *plot, int json, const char *grid)
{
  mscr_space_map_spec sm;
  mscr_space_map_spec_default(&sm, &m->design->material);
  sm.shaft = m->shaft;
  const mscr_rod *rod = m->plain;
  sm.map = *spec;
  sm.advance_min = range[0];
  sm.advance_max = range[1];
  if (n_advances > 0) sm.n_advances = (unsigned)n_advances;
  char why[512];
  if (mscr_space_map_spec_check(&sm, &m->params, why, sizeof why) == MSCR_OK) {
    const int code = model_check_space_map_work(cmd, &sm, rod, grid);
    if (code) return code;
  }
  mscr_space_map *map = NULL;
  const double t0 = mscr_clock_seconds();
  const mscr_status s = mscr_space_map_compute(rod, &sm, &m->params, &map, why, sizeof why);
  const double elapsed = mscr_clock_seconds() - t0;
  const int inert = mscr_rod_is_inert(rod);
  const double length = rod->length;
  const size_t elements = rod->n_elements;
  if (s != MSCR_OK) return status_error(cmd, s, "the map could not be computed", why);
  const section_figure fig = {.map = map, .sm = &sm, .length = length};
  if (plot && output_write(plot, draw_section, &fig, why, sizeof why) != 0) {
    mscr_space_map_free(map);
    return output_error(cmd, "--plot", why);
  }
  const char *message = inert ? "the design cannot bend (no flexible magnetic element): every field leaves the rod "
                                "straight, so the reachable set is a segment of the axis and has no volume"
                              : NULL;
  /* The grid as the maps use it: whole steps spanning [0, max_field] and [-pi, pi]. */
  const double n_fields = ceil(spec->max_field / spec->field_step - 1e-9) + 1.0;
  const double half_turn = ceil(M_PI / spec->angle_step - 1e-9);
  if (json) {
    json_writer j;
    json_begin(&j, stdout);
    json_numbers(&j, "design", m->design->phi, m->design->n_voxels);
    json_number(&j, "max_field_mT", spec->max_field * MT_PER_T);
    json_number(&j, "force_min_N", spec->force_min);
    json_number(&j, "field_step_mT", spec->max_field / (n_fields - 1.0) * MT_PER_T);
    json_number(&j, "angle_step_deg", 180.0 / half_turn);
    json_integer(&j, "fields", (long long)n_fields);
    json_integer(&j, "angles", (long long)(2.0 * half_turn + 1.0));
    json_integer(&j, "elements", (long long)elements);
    json_string(&j, "scheme", mscr_scheme_name(m->plain->scheme));
    json_bool(&j, "inert", inert);
    json_numbers(&j, "advance_range_m", range, 2);
    json_integer(&j, "advances", (long long)map->n_advances);
    json_polygons(&j, "section_reachable", map->reachable, map->n_reachable);
    json_number(&j, "section_reachable_area_mm2", map->reachable_area * M2_TO_MM2);
    json_polygons(&j, "section_force_capable", map->force_capable, map->n_force_capable);
    json_number(&j, "section_force_capable_area_mm2", map->force_capable_area * M2_TO_MM2);
    json_number(&j, "reachable_volume_mm3", map->reachable_volume * M3_TO_MM3);
    json_number(&j, "force_capable_volume_mm3", map->force_capable_volume * M3_TO_MM3);
    json_number(&j, "outline_accuracy_m", map->cell);
    json_integer(&j, "failures", (long long)map->step1_failures);
    json_finish(&j, elapsed, plot, message);
  } else {
    printf("workspace of ");
    print_phi(m->design->phi, m->design->n_voxels);
    printf(" up to %g mT (K = %zu, %s) over the advances %g to %g m (%zu maps), grid %g mT x %g deg\n",
           spec->max_field * MT_PER_T, elements, mscr_scheme_name(m->plain->scheme), range[0], range[1],
           map->n_advances,
           spec->max_field / (n_fields - 1.0) * MT_PER_T, 180.0 / half_turn);
    if (message) printf("  %s\n", message);
    printf("  reachable        section %.2f mm^2 (%zu outline%s), solid of revolution %.1f mm^3\n",
           map->reachable_area * M2_TO_MM2, map->n_reachable, map->n_reachable == 1 ? "" : "s",
           map->reachable_volume * M3_TO_MM3);
    printf("  force >= %g N   section %.2f mm^2 (%zu outline%s), solid of revolution %.1f mm^3\n", spec->force_min,
           map->force_capable_area * M2_TO_MM2, map->n_force_capable, map->n_force_capable == 1 ? "" : "s",
           map->force_capable_volume * M3_TO_MM3);
    printf("  outlines         accurate to %.3g mm (raster node spacing)\n", map->cell * M_TO_MM);
    printf("  solver           %zu failures\n", map->step1_failures);
    printf("  time             %.2f s\n", elapsed);
    if (plot) printf("wrote %s\n", plot);
  }
  mscr_space_map_free(map);
  return EXIT_OK;
}

int cmd_workspace(const char *cmd, int argc, char **argv)
{
  model_args margs = {0};
  plan_system_args sargs = {0};
  mscr_workspace_map_spec spec;
  mscr_workspace_map_spec_default(&spec);
  double force_min = 0.0, field_step_mT = spec.field_step * MT_PER_T, angle_step_deg = 1.0;
  size_t threads = 0;
  const char *plot = NULL, *range_text = NULL;
  size_t n_advances = 0;
  int json = 0;
  option options[] = {
      MODEL_OPTIONS(&margs),
      flag(FLAG_ADVANCE_RANGE_M, &range_text),
      {.name = "--advances", .kind = COUNT, .value = &n_advances, .min = 2, .max = 64},
      flag(FLAG_FORCE_MIN_N, &force_min),
      {.name = "--field-step-mT", .kind = NUMBER, .value = &field_step_mT, .min = 1e-9, .max = FIELD_LIMIT_MT},
      {.name = "--angle-step-deg", .kind = NUMBER, .value = &angle_step_deg, .min = 1e-9, .max = 90.0},
      flag(FLAG_THREADS, &threads),
      flag(FLAG_PLOT, &plot),
      PLAN_SYSTEM_OPTIONS(&sargs),
      flag(FLAG_JSON, &json),
  };
  command c = {.name = cmd, .help = workspace_help, .options = options, .n_options = N_OPTIONS(options)};
  int code;
  if (options_parse(&c, argc, argv, &code)) return code;
  double range[2] = {0.0, 0.0};
  if (range_text && (code = advance_range_parse(cmd, range_text, &margs, range)) != 0) return code;
  const int in_space = range_text && range[1] > range[0];
  if (n_advances > 0 && !in_space)
    return cli_error(cmd, "--advances needs a range of advances, --advance-range-m MIN,MAX with MIN < MAX");
  /* A single advance is --advance-m: today's planar map of the advanced rod. */
  char advance_text[32];
  if (in_space) {
    margs.advance_max = range[1];
    margs.advance_max_flag = "--advance-range-m";
  }
  if (range_text && !in_space) {
    snprintf(advance_text, sizeof advance_text, "%.17g", range[0]);
    margs.advance_m = advance_text;
  }
  char why[512];
  if (plot && check_writable(plot, why, sizeof why) != 0) return cli_error(cmd, "--plot: %s", why);
  if (in_space && sargs.system)
    return cli_error(cmd, "--system takes a planar map only (not --advance-range-m MIN,MAX with MIN < MAX): the "
                          "coils' limit is not symmetric about the clamp's axis");
  plan_system ps;
  if ((code = plan_system_open(cmd, &sargs, &ps)) != 0) return code;
  spec.field_limit = ps.limit;

  model m;
  if ((code = model_open(cmd, &margs, &m)) != 0) {
    plan_system_close(&ps);
    return code;
  }
  spec.max_field = m.params.max_field;
  spec.force_min = option_given(&c, "--force-min-N") ? force_min : m.design->force_min;
  spec.field_step = field_step_mT / MT_PER_T;
  spec.angle_step = radians(angle_step_deg);
  spec.threads = (unsigned)threads;
  /* The grid limits, in the flags' own words. */
  if (spec.field_step > spec.max_field) {
    plan_system_close(&ps);
    model_close(&m);
    return cli_error(cmd, "--field-step-mT %g is larger than the maximum field %g mT", field_step_mT,
                     spec.max_field * MT_PER_T);
  }
  const double n_fields = ceil(spec.max_field / spec.field_step - 1e-9) + 1.0;
  const double n_angles = 2.0 * ceil(180.0 / angle_step_deg - 1e-9) + 1.0;
  if (n_fields * n_angles > MSCR_WORKSPACE_MAP_SAMPLES_MAX) {
    plan_system_close(&ps);
    model_close(&m);
    return cli_error(cmd,
                     "--field-step-mT %g and --angle-step-deg %g give %.0f x %.0f samples, above the limit of %d "
                     "(e.g. 0.1 mT x 0.5 deg over 80 mT is 801 x 721)",
                     field_step_mT, angle_step_deg, n_fields, n_angles, MSCR_WORKSPACE_MAP_SAMPLES_MAX);
  }
  if (mscr_workspace_map_spec_check(&spec, &m.params, why, sizeof why) != MSCR_OK) {
    plan_system_close(&ps);
    model_close(&m);
    return cli_error(cmd, "%s", why);
  }
  /* The grid in the flags' words, for a map whose work is refused (that of the longest rod of a range). */
  char grid[96];
  snprintf(grid, sizeof grid, "--field-step-mT %g x --angle-step-deg %g", field_step_mT, angle_step_deg);
  if (!in_space && (code = model_check_map_work(cmd, &spec, m.kit->rod->n_elements, grid)) != 0) {
    plan_system_close(&ps);
    model_close(&m);
    return code;
  }

  if (in_space) {
    code = workspace_space(cmd, &m, &spec, range, n_advances, plot, json, grid);
    plan_system_close(&ps);
    model_close(&m);
    return code;
  }

  mscr_workspace_map *map = NULL;
  const double t0 = mscr_clock_seconds();
  mscr_status s = mscr_workspace_map_compute(m.kit->rod, &spec, &m.params, &map, why, sizeof why);
  const double elapsed = mscr_clock_seconds() - t0;
  if (s != MSCR_OK) {
    plan_system_close(&ps);
    model_close(&m);
    return status_error(cmd, s, "the map could not be computed", why);
  }

  /* The largest force of the map and where it is. */
  const mscr_workspace_map_sample *strongest = NULL;
  for (size_t i = 0; i < map->n_fields * map->n_angles; i++)
    if (isfinite(map->samples[i].force) && (!strongest || map->samples[i].force > strongest->force))
      strongest = &map->samples[i];
  const double max_force = strongest ? strongest->force : 0.0;
  /* The solids that the sets' parts above the axis sweep about it: the sets are symmetric about the axis, and in
   * space every bending plane holds the same section. */
  double reachable_volume = mscr_space_upper_volume(map->reachable, map->n_reachable),
         force_capable_volume = mscr_space_upper_volume(map->force_capable, map->n_force_capable);
  if (isnan(reachable_volume) || isnan(force_capable_volume)) {
    mscr_workspace_map_free(map);
    plan_system_close(&ps);
    model_close(&m);
    fprintf(stderr, "mscr %s: out of memory for the volumes\n", cmd);
    return EXIT_NO_SOLUTION;
  }
  /* With coils the sets are not symmetric about x: no solids of revolution. */
  if (ps.system) reachable_volume = force_capable_volume = NAN;
  /* The samples beyond the coils' limit. */
  size_t beyond = 0;
  for (size_t i = 0; i < map->n_fields * map->n_angles; i++)
    if (map->samples[i].status == MSCR_ECURRENT) beyond++;
  const char *message = map->inert ? "the design cannot bend (no flexible magnetic element): every field leaves the "
                                     "rod straight, so the reachable set is the single point (L, 0) and has no area"
                                   : NULL;

  const map_figure fig = {.map = map, .m = &m, .max_force = max_force};
  if (plot && output_write(plot, draw_map, &fig, why, sizeof why) != 0) {
    mscr_workspace_map_free(map);
    plan_system_close(&ps);
    model_close(&m);
    return output_error(cmd, "--plot", why);
  }

  if (json) {
    json_writer j;
    json_begin(&j, stdout);
    json_numbers(&j, "design", m.design->phi, m.design->n_voxels);
    json_number(&j, "max_field_mT", spec.max_field * MT_PER_T);
    json_number(&j, "force_min_N", spec.force_min);
    json_number(&j, "field_step_mT", map->field_step * MT_PER_T);
    json_number(&j, "angle_step_deg", degrees(map->angle_step));
    json_integer(&j, "fields", (long long)map->n_fields);
    json_integer(&j, "angles", (long long)map->n_angles);
    json_integer(&j, "elements", (long long)m.kit->rod->n_elements);
    json_string(&j, "scheme", mscr_scheme_name(m.kit->rod->scheme));
    json_bool(&j, "inert", map->inert);
    json_points(&j, "reachable_boundary", map->boundary.xy, map->boundary.n_points);
    json_number(&j, "reachable_area_mm2", map->reachable_area * M2_TO_MM2);
    json_polygons(&j, "force_capable_boundaries", map->force_capable, map->n_force_capable);
    json_number(&j, "force_capable_area_mm2", map->force_capable_area * M2_TO_MM2);
    json_number(&j, "reachable_volume_mm3", reachable_volume * M3_TO_MM3);
    json_number(&j, "force_capable_volume_mm3", force_capable_volume * M3_TO_MM3);
    json_integer(&j, "reachable_outlines", (long long)map->n_reachable);
    json_number(&j, "outline_accuracy_m", map->cell);
    json_number(&j, "max_force_N", max_force);
    json_number(&j, "max_force_field_mT", strongest ? strongest->field * MT_PER_T : 0.0);
    json_number(&j, "max_force_angle_deg", strongest ? degrees(strongest->field_angle) : 0.0);
    json_integer(&j, "snaps", (long long)map->snaps);
    json_integer(&j, "force_folds", (long long)map->force_folds);
    json_integer(&j, "force_undetermined", (long long)map->force_singular);
    json_integer(&j, "failures", (long long)(map->force_failures + map->step1_failures));
    if (ps.system) {
      json_system(&j, ps.system);
      json_numbers(&j, "clamp_at_m", ps.clamp, 3);
      json_integer(&j, "samples_beyond_limits", (long long)beyond);
      if (ps.warning[0]) json_string(&j, "system_warning", ps.warning);
    }
    json_finish(&j, elapsed, plot, message);
  } else {
    printf("workspace of ");
    print_phi(m.design->phi, m.design->n_voxels);
    printf(" up to %g mT (K = %zu, %s), grid %g mT x %g deg (%zu x %zu samples)\n", spec.max_field * MT_PER_T,
           m.kit->rod->n_elements, mscr_scheme_name(m.kit->rod->scheme), map->field_step * MT_PER_T, degrees(map->angle_step), map->n_fields, map->n_angles);
    if (message) printf("  %s\n", message);
    printf("  reachable        %.2f mm^2 (%zu outline%s, boundary of %zu points)\n", map->reachable_area * M2_TO_MM2,
           map->n_reachable, map->n_reachable == 1 ? "" : "s", map->boundary.n_points);
    printf("  force >= %g N   %.2f mm^2 (%zu outline%s)\n", spec.force_min, map->force_capable_area * M2_TO_MM2,
           map->n_force_capable, map->n_force_capable == 1 ? "" : "s");
    printf("  in space         solids of revolution about x: reachable %.1f mm^3, force >= %g N %.1f mm^3\n",
           reachable_volume * M3_TO_MM3, spec.force_min, force_capable_volume * M3_TO_MM3);
    if (strongest)
      printf("  largest force    %.4g N at B1 = %g mT, psi = %.0f deg\n", max_force, strongest->field * MT_PER_T,
             degrees(strongest->field_angle));
    printf("  outlines         accurate to %.3g mm (raster node spacing)\n", map->cell * M_TO_MM);
    printf("  solver           %zu snaps, %zu step-2 folds, %zu samples without a step-2 answer, %zu failures\n",
           map->snaps, map->force_folds, map->force_singular, map->force_failures + map->step1_failures);
    if (ps.system)
      printf("  coils            '%s' at the clamp (%g, %g, %g) m: %zu samples beyond their limits\n",
             mscr_system_name(ps.system), ps.clamp[0], ps.clamp[1], ps.clamp[2], beyond);
    printf("  time             %.2f s\n", elapsed);
    if (plot) printf("wrote %s\n", plot);
  }
  mscr_workspace_map_free(map);
  plan_system_close(&ps);
  model_close(&m);
  return EXIT_OK;
}
