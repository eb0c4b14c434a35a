/* The tool's JSON writer. */
#ifndef TOOL_JSON_H
#define TOOL_JSON_H

#include <stddef.h>
#include <stdio.h>

#include "mscr/mscr_outline.h"

/* ----------------------------------------------------------------------------------------------------------------
 * JSON output: one object per call sequence, printed on one line, numbers with round-trip precision (non-finite
 * numbers become null).
 * ---------------------------------------------------------------------------------------------------------------- */

#define JSON_MAX_DEPTH 8

typedef struct {
  FILE *out;
  int depth;
  int count[JSON_MAX_DEPTH];   /* members written so far at each open level */
  char closer[JSON_MAX_DEPTH]; /* the bracket that closes each open level */
} json_writer;

/* Start an object on out: prints `{`. */
void json_begin(json_writer *j, FILE *out);
/* Close every open level and end the line: prints `}` and a newline. */
void json_end(json_writer *j);

void json_number(json_writer *j, const char *key, double x);
void json_integer(json_writer *j, const char *key, long long x);
void json_bool(json_writer *j, const char *key, int b);
void json_string(json_writer *j, const char *key, const char *s);
/* A list of n numbers. */
void json_numbers(json_writer *j, const char *key, const double *x, size_t n);
/* A list of n points [x, y] from xy (x then y for each point). */
void json_points(json_writer *j, const char *key, const double *xy, size_t n);
/* A list of n points [x, y, z] from xyz (x, y, z for each point). */
void json_points3(json_writer *j, const char *key, const double *xyz, size_t n);

/* A list of n closed polygons, each a list of points [x, y]. */
void json_polygons(json_writer *j, const char *key, const mscr_polygon *p, size_t n);

/* Lower-level: open a nested list or object under key (key NULL inside a list), add bare values inside a list,
 * and close the innermost level. */
void json_open_list(json_writer *j, const char *key);
void json_open_object(json_writer *j, const char *key);
void json_value_number(json_writer *j, double x);
void json_value_string(json_writer *j, const char *s);
void json_close(json_writer *j);

/* x as mscr_number_format writes it, and non-finite x as JSON's null. buf needs MSCR_NUMBER_TEXT_MAX bytes. */
void number_text(char *buf, size_t size, double x);

#endif /* TOOL_JSON_H */
