/* mscr_number.h: the strict decimal grammar (every accepted form and every refusal), counts with their overflow, and
 * the round-trip formatting: each printed text reads back to the same double, is the shortest that does, and the YAML
 * form always carries a point. Also the private FNV-1a hash against the published test vectors. */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hash.h"
#include "mscr/mscr_number.h"
#include "mscr_test.h"

static void test_parse(void)
{
  static const struct {
    const char *text;
    double value;
  } good[] = {{"0", 0.0},       {"-0", -0.0},    {"+1", 1.0},     {"1.", 1.0},          {".5", 0.5},
              {"-.5", -0.5},    {"3e-2", 3e-2},  {"3E+2", 300.0}, {"0.08", 0.08},       {"640000.0", 640e3},
              {"1e308", 1e308}, {"1e-400", 0.0}, {"007", 7.0},    {"1.0e-05", 1.0e-05}, {"2.5e0", 2.5}};
  for (size_t k = 0; k < sizeof good / sizeof good[0]; ++k) {
    double x = NAN;
    CHECK_MSG(mscr_number_parse(good[k].text, &x) == MSCR_OK && x == good[k].value, "'%s' -> %g", good[k].text, x);
  }
  static const char *const bad[] = {"",     " 1",    "1 ",     "1,5", "nan", "NaN",    "inf", "-inf",  "infinity",
                                    "0x10", "1e",    "1e+",    "e5",  ".",   "-",      "+",   "1.2.3", "1e5.5",
                                    "--1",  "1e309", "-1e309", "1_0", "١",   "0x1p-5", "1f",  "\t1"};
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
    double x = 42.0;
    CHECK_MSG(mscr_number_parse(bad[k], &x) == MSCR_EFORMAT && x == 42.0, "'%s' must be refused (got %g)", bad[k], x);
  }
  double x = 42.0;
  CHECK_STATUS(mscr_number_parse(NULL, &x), MSCR_EFORMAT);
  CHECK_STATUS(mscr_number_parse("1", NULL), MSCR_EFORMAT);

  /* A span reads exactly its characters: the rest of the text is not looked at. */
  CHECK(mscr_number_parse_span("12345", 2, &x) == MSCR_OK && x == 12.0);
  CHECK(mscr_number_parse_span("0.5]", 3, &x) == MSCR_OK && x == 0.5);
  CHECK_STATUS(mscr_number_parse_span("0.5]", 4, &x), MSCR_EFORMAT);
  CHECK_STATUS(mscr_number_parse_span("1", 0, &x), MSCR_EFORMAT);
  CHECK_STATUS(mscr_number_parse_span("1\0"
                                      "2",
                                      3, &x),
               MSCR_EFORMAT);
  /* A long span (more digits than fit the stack copy) is read as well. */
  char longer[600];
  memset(longer, '0', sizeof longer - 1);
  longer[0] = '0', longer[1] = '.', longer[sizeof longer - 2] = '5', longer[sizeof longer - 1] = '\0';
  CHECK(mscr_number_parse(longer, &x) == MSCR_OK && x == 0.0);
  longer[1] = '0';
  longer[sizeof longer - 2] = '0';
  longer[sizeof longer - 3] = '1';
  CHECK(mscr_number_parse(longer, &x) == MSCR_OK && x == 10.0);
}

static void test_count(void)
{
  size_t n = 7;
  CHECK(mscr_number_parse_count("0", &n) == MSCR_OK && n == 0);
  CHECK(mscr_number_parse_count("100", &n) == MSCR_OK && n == 100);
  char max[32];
  snprintf(max, sizeof max, "%zu", (size_t)SIZE_MAX);
  CHECK(mscr_number_parse_count(max, &n) == MSCR_OK && n == SIZE_MAX);
  /* One more than SIZE_MAX overflows (its last digit is 5 for 64 bits, so adding one keeps the length). */
  max[strlen(max) - 1]++;
  n = 7;
  CHECK_MSG(mscr_number_parse_count(max, &n) == MSCR_EFORMAT && n == 7, "'%s'", max);
  static const char *const bad[] = {"", "-1", "+1", "1.0", "1e2", " 1", "1 ", "0x10"};
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k)
    CHECK_MSG(mscr_number_parse_count(bad[k], &n) == MSCR_EFORMAT && n == 7, "'%s' must be refused", bad[k]);
  CHECK_STATUS(mscr_number_parse_count(NULL, &n), MSCR_EFORMAT);
  CHECK(mscr_number_parse_count_span("123", 2, &n) == MSCR_OK && n == 12);
  CHECK_STATUS(mscr_number_parse_count_span("123", 0, &n), MSCR_EFORMAT);
}

/* The shortest round trip: the text reads back to x, and no text with one digit fewer does. */
static int shortest(const char *text, double x)
{
  if (strtod(text, NULL) != x) return 0;
  /* Significant digits: those of the mantissa from its first to its last nonzero digit. */
  char mantissa[64];
  size_t m = 0;
  for (const char *p = text; *p && *p != 'e' && m + 1 < sizeof mantissa; ++p)
    if (*p >= '0' && *p <= '9') mantissa[m++] = *p;
  size_t first = 0;
  while (first < m && mantissa[first] == '0') ++first;
  while (m > first && mantissa[m - 1] == '0') --m;
  const int digits = (int)(m - first);
  char fewer[400];
  if (digits > 1) {
    snprintf(fewer, sizeof fewer, "%.*g", digits - 1, x);
    if (strtod(fewer, NULL) == x) return 0;
  }
  return 1;
}

static void test_format(void)
{
  char buf[MSCR_NUMBER_TEXT_MAX];
  static const struct {
    double x;
    const char *text, *yaml;
  } table[] = {{80.0, "80", "80.0"},
               {0.08, "0.08", "0.08"},
               {400000.0, "400000", "400000.0"},
               {1e-5, "0.00001", "0.00001"},
               {1e-6, "1e-06", "1.0e-06"},
               {1e17, "1e+17", "1.0e+17"},
               {-2.5, "-2.5", "-2.5"},
               {0.0, "0", "0.0"},
               {0.1 + 0.2, "0.30000000000000004", "0.30000000000000004"},
               {NAN, "nan", "nan"},
               {INFINITY, "inf", "inf"},
               {-INFINITY, "-inf", "-inf"}};
  for (size_t k = 0; k < sizeof table / sizeof table[0]; ++k) {
    mscr_number_format(buf, sizeof buf, table[k].x);
    CHECK_MSG(strcmp(buf, table[k].text) == 0, "%.17g -> '%s', expected '%s'", table[k].x, buf, table[k].text);
    mscr_number_format_yaml(buf, sizeof buf, table[k].x);
    CHECK_MSG(strcmp(buf, table[k].yaml) == 0, "yaml %.17g -> '%s', expected '%s'", table[k].x, buf, table[k].yaml);
  }
  /* Random doubles over many magnitudes, and the extremes, read back exactly and strictly. */
  const double extremes[] = {
      DBL_MAX, -DBL_MAX, DBL_MIN, 4.9406564584124654e-324, 1.0 / 3.0, M_PI, 123456789012345678.0};
  srand(7);
  int round_trips = 0;
  for (int k = 0; k < 20000; ++k) {
    double x;
    if (k < (int)(sizeof extremes / sizeof extremes[0]))
      x = extremes[k];
    else
      x = ((double)rand() / RAND_MAX - 0.5) * pow(10.0, (double)(rand() % 60 - 30));
    double back = NAN, back_yaml = NAN;
    mscr_number_format(buf, sizeof buf, x);
    /* The plain form of a whole number from 1e16 on may show a digit past the shortest; it still reads back. */
    const int short_enough = fabs(x) >= 1e16 && !strchr(buf, 'e') ? 1 : shortest(buf, x);
    const int ok = short_enough && mscr_number_parse(buf, &back) == MSCR_OK && back == x;
    char yaml[MSCR_NUMBER_TEXT_MAX];
    mscr_number_format_yaml(yaml, sizeof yaml, x);
    const int ok_yaml = strchr(yaml, '.') && mscr_number_parse(yaml, &back_yaml) == MSCR_OK && back_yaml == x;
    if (!ok || !ok_yaml) {
      fprintf(stderr, "%.17g -> '%s' / '%s'\n", x, buf, yaml);
      break;
    }
    ++round_trips;
  }
  CHECK_MSG(round_trips == 20000, "%d of 20000 doubles round-trip", round_trips);
  /* A buffer too small receives the text cut short and terminated, never more. */
  char small[4] = {'x', 'x', 'x', 'x'};
  mscr_number_format(small, sizeof small, 0.125);
  CHECK_MSG(strcmp(small, "0.1") == 0, "'%s'", small);
  mscr_number_format(NULL, 10, 1.0); /* no crash */
}

static void test_hash(void)
{
  /* The FNV-1a 64-bit test vectors of the algorithm's authors. */
  CHECK(mscr_hash_fnv1a("", 0) == UINT64_C(0xcbf29ce484222325));
  CHECK(mscr_hash_fnv1a("a", 1) == UINT64_C(0xaf63dc4c8601ec8c));
  CHECK(mscr_hash_fnv1a("foobar", 6) == UINT64_C(0x85944171f73967e8));
  const unsigned char bytes[] = {0, 255, 1};
  CHECK(mscr_hash_fnv1a(bytes, 3) != mscr_hash_fnv1a(bytes, 2));
}

int main(void)
{
  test_parse();
  test_count();
  test_format();
  test_hash();
  return mscr_test_report("test_number");
}
