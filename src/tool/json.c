#include "json.h"

#include <math.h>
#include <string.h>

#include "mscr/mscr_number.h"

void number_text(char *buf, size_t size, double x)
{
  if (isfinite(x))
    mscr_number_format(buf, size, x);
  else
    snprintf(buf, size, "null");
}

static void put_separator(json_writer *j)
{
  if (j->count[j->depth] > 0) fputs(", ", j->out);
  j->count[j->depth]++;
}

/* The two-character escapes of JSON; the other control characters are written as \u00XX. */
static const char *const json_escapes[128] = {
    ['"'] = "\\\"", ['\\'] = "\\\\", ['\n'] = "\\n", ['\r'] = "\\r", ['\t'] = "\\t"};

static void put_string(FILE *out, const char *s)
{
  fputc('"', out);
  for (const unsigned char *p = (const unsigned char *)s; *p; ++p) {
    const char *escape = *p < 128 ? json_escapes[*p] : NULL;
    if (escape)
      fputs(escape, out);
    else if (*p < 0x20)
      fprintf(out, "\\u%04x", *p);
    else
      fputc(*p, out);
  }
  fputc('"', out);
}

static void put_key(json_writer *j, const char *key)
{
  put_separator(j);
  if (key) {
    put_string(j->out, key);
    fputs(": ", j->out);
  }
}

static void put_number(FILE *out, double x)
{
  char buf[MSCR_NUMBER_TEXT_MAX];
  number_text(buf, sizeof buf, x);
  fputs(buf, out);
}

void json_begin(json_writer *j, FILE *out)
{
  j->out = out;
  j->depth = 0;
  memset(j->count, 0, sizeof j->count);
  fputc('{', out);
}

void json_end(json_writer *j)
{
  while (j->depth > 0)
    json_close(j);
  fputs("}\n", j->out);
  fflush(j->out);
}

void json_number(json_writer *j, const char *key, double x)
{
  put_key(j, key);
  put_number(j->out, x);
}

void json_integer(json_writer *j, const char *key, long long x)
{
  put_key(j, key);
  fprintf(j->out, "%lld", x);
}

void json_bool(json_writer *j, const char *key, int b)
{
  put_key(j, key);
  fputs(b ? "true" : "false", j->out);
}

void json_string(json_writer *j, const char *key, const char *s)
{
  put_key(j, key);
  put_string(j->out, s);
}

/* Opening a level deeper than JSON_MAX_DEPTH is a programming error of the tool: that level is then not
 * tracked (its brackets come out unbalanced) rather than overrunning count[]. */
static void open_level(json_writer *j, const char *key, char bracket)
{
  put_key(j, key);
  fputc(bracket, j->out);
  if (j->depth + 1 < JSON_MAX_DEPTH) {
    j->depth++;
    j->count[j->depth] = 0;
    j->closer[j->depth] = bracket == '[' ? ']' : '}';
  }
}

void json_open_list(json_writer *j, const char *key) { open_level(j, key, '['); }
void json_open_object(json_writer *j, const char *key) { open_level(j, key, '{'); }

void json_close(json_writer *j)
{
  if (j->depth == 0) return;
  fputc(j->closer[j->depth], j->out);
  j->depth--;
}

void json_value_number(json_writer *j, double x)
{
  put_separator(j);
  put_number(j->out, x);
}

void json_value_string(json_writer *j, const char *s)
{
  put_separator(j);
  put_string(j->out, s);
}

void json_numbers(json_writer *j, const char *key, const double *x, size_t n)
{
  put_key(j, key);
  fputc('[', j->out);
  for (size_t i = 0; i < n; ++i) {
    if (i) fputs(", ", j->out);
    put_number(j->out, x[i]);
  }
  fputc(']', j->out);
}

/* n points of dim coordinates each. */
static void put_points(json_writer *j, const char *key, const double *p, size_t n, size_t dim)
{
  put_key(j, key);
  fputc('[', j->out);
  for (size_t i = 0; i < n; ++i) {
    if (i) fputs(", ", j->out);
    fputc('[', j->out);
    for (size_t c = 0; c < dim; ++c) {
      if (c) fputs(", ", j->out);
      put_number(j->out, p[dim * i + c]);
    }
    fputc(']', j->out);
  }
  fputc(']', j->out);
}

void json_points(json_writer *j, const char *key, const double *xy, size_t n) { put_points(j, key, xy, n, 2); }

void json_points3(json_writer *j, const char *key, const double *xyz, size_t n) { put_points(j, key, xyz, n, 3); }

void json_polygons(json_writer *j, const char *key, const mscr_polygon *p, size_t n)
{
  json_open_list(j, key);
  for (size_t k = 0; k < n; k++)
    json_points(j, NULL, p[k].xy, p[k].n_points);
  json_close(j);
}
