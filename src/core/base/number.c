/* Strict decimal parsing and round-trip formatting (mscr_number.h). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mscr/mscr_number.h"

/* A span up to this long is copied onto the stack to be terminated for strtod; a longer one (a number written with
 * many zeros) onto the heap. */
#define NUMBER_SPAN_STACK 128

static int is_digit(char c) { return c >= '0' && c <= '9'; }

/* The grammar's prefix over at most n characters of s. */
static size_t prefix_n(const char *s, size_t n)
{
  size_t i = 0, digits = 0;
  if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
  while (i < n && is_digit(s[i]))
    ++i, ++digits;
  if (i < n && s[i] == '.') {
    ++i;
    while (i < n && is_digit(s[i]))
      ++i, ++digits;
  }
  if (digits == 0) return 0;
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    size_t j = i + 1, exp_digits = 0;
    if (j < n && (s[j] == '+' || s[j] == '-')) ++j;
    while (j < n && is_digit(s[j]))
      ++j, ++exp_digits;
    /* "1e" or "1e+" is not a number with an exponent; the prefix stops before the 'e'. */
    if (exp_digits > 0) i = j;
  }
  return i;
}

mscr_status mscr_number_parse_span(const char *text, size_t n, double *out)
{
  if (!text || !out || n == 0 || n == SIZE_MAX || prefix_n(text, n) != n) return MSCR_EFORMAT;
  char small[NUMBER_SPAN_STACK + 1];
  char *buf = n <= NUMBER_SPAN_STACK ? small : malloc(n + 1);
  if (!buf) return MSCR_ENOMEM;
  memcpy(buf, text, n);
  buf[n] = '\0';
  char *end = NULL;
  const double x = strtod(buf, &end);
  const int ok = end == buf + n && isfinite(x);
  if (buf != small) free(buf);
  if (!ok) return MSCR_EFORMAT;
  *out = x;
  return MSCR_OK;
}

mscr_status mscr_number_parse(const char *text, double *out)
{
  if (!text) return MSCR_EFORMAT;
  return mscr_number_parse_span(text, strlen(text), out);
}

mscr_status mscr_number_parse_count_span(const char *text, size_t n, size_t *out)
{
  if (!text || !out || n == 0) return MSCR_EFORMAT;
  size_t x = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!is_digit(text[i])) return MSCR_EFORMAT;
    const size_t d = (size_t)(text[i] - '0');
    if (x > (SIZE_MAX - d) / 10) return MSCR_EFORMAT;
    x = 10 * x + d;
  }
  *out = x;
  return MSCR_OK;
}

mscr_status mscr_number_parse_count(const char *text, size_t *out)
{
  if (!text) return MSCR_EFORMAT;
  return mscr_number_parse_count_span(text, strlen(text), out);
}

/* The shortest round-trip text of a finite x into buf (MSCR_NUMBER_TEXT_MAX bytes). */
static void format_finite(char *buf, double x)
{
  /* The shortest of %.1g .. %.17g that reads back exactly; %.17g always does. */
  int digits;
  for (digits = 1; digits < 17; ++digits) {
    snprintf(buf, MSCR_NUMBER_TEXT_MAX, "%.*g", digits, x);
    if (strtod(buf, NULL) == x) break;
  }
  snprintf(buf, MSCR_NUMBER_TEXT_MAX, "%.*g", digits, x);
  /* %g writes 80 as 8e+01; below 1e17 the plain decimal with the same digits reads better and back as well. */
  if (strchr(buf, 'e') && fabs(x) >= 1e-5 && fabs(x) < 1e17) {
    char plain[MSCR_NUMBER_TEXT_MAX];
    const int decimals = digits - 1 - (int)floor(log10(fabs(x)));
    const int n = snprintf(plain, sizeof plain, "%.*f", decimals > 0 ? decimals : 0, x);
    if (n > 0 && n < (int)sizeof plain && strtod(plain, NULL) == x) memcpy(buf, plain, (size_t)n + 1);
  }
}

void mscr_number_format(char *buf, size_t size, double x)
{
  if (!buf || size == 0) return;
  char text[MSCR_NUMBER_TEXT_MAX];
  if (isnan(x))
    snprintf(text, sizeof text, "nan");
  else if (isinf(x))
    snprintf(text, sizeof text, x > 0 ? "inf" : "-inf");
  else
    format_finite(text, x);
  snprintf(buf, size, "%s", text);
}

void mscr_number_format_yaml(char *buf, size_t size, double x)
{
  if (!buf || size == 0) return;
  char text[MSCR_NUMBER_TEXT_MAX];
  mscr_number_format(text, sizeof text, x);
  /* A point is added to the mantissa of a finite number that has none; "nan" and "inf" stay as they are. */
  if (!isfinite(x) || strchr(text, '.')) {
    snprintf(buf, size, "%s", text);
    return;
  }
  char *e = strchr(text, 'e');
  if (e) {
    *e = '\0';
    snprintf(buf, size, "%s.0e%s", text, e + 1);
  } else {
    snprintf(buf, size, "%s.0", text);
  }
}
