/* Design module: the default design, the comma list parser, the design file reader's accepted subset and each of
 * its refusals (with the line it names), and the save/load round trip with its failure paths. */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mscr/mscr_design.h"
#include "mscr/mscr_material.h"
#include "mscr_test.h"

static char tmpdir[256];

static const char *write_file(const char *name, const char *text, size_t size)
{
  static char path[512];
  snprintf(path, sizeof path, "%s/%s", tmpdir, name);
  FILE *f = fopen(path, "wb");
  if (!f) {
    perror(path);
    exit(2);
  }
  fwrite(text, 1, size, f);
  fclose(f);
  return path;
}

static const char *write_text(const char *name, const char *text) { return write_file(name, text, strlen(text)); }

static int count_files(void) { return mscr_test_count_files(tmpdir); }

static void test_default(void)
{
  static const double paper[10] = MSCR_TEST_DEFAULT_DESIGN;
  mscr_design *d = mscr_design_alloc_default();
  CHECK_MSG(d != NULL, "alloc_default");
  CHECK_MSG(d->n_voxels == 10, "%zu voxels", d->n_voxels);
  for (int v = 0; v < 10; ++v)
    CHECK_MSG(d->phi[v] == paper[v], "voxel %d: %g", v, d->phi[v]);
  CHECK_MSG(d->elements == 100, "K = %zu", d->elements);
  CHECK_MSG(d->max_field == 0.08 && d->force_min == 0.1 && d->force_max == 0.4, "limits %g %g %g", d->max_field,
            d->force_min, d->force_max);
  CHECK_MSG(d->material.length == 0.03 && d->material.diameter == 0.003 && d->material.matrix_shear_modulus == 400e3 &&
                d->material.particle_magnetization == 640e3,
            "material");
  char why[256] = "";
  CHECK_MSG(mscr_design_check(d, why, sizeof why) == MSCR_OK, "%s", why);

  /* Each rule of the check, broken one at a time. */
  d->phi[3] = 0.5;
  CHECK_MSG(mscr_design_check(d, why, sizeof why) == MSCR_EINVAL && strstr(why, "voxel 4"), "%s", why);
  d->phi[3] = 1.0;
  d->elements = 105;
  CHECK_MSG(mscr_design_check(d, why, sizeof why) == MSCR_EINVAL && strstr(why, "105"), "%s", why);
  d->elements = 0;
  CHECK_MSG(mscr_design_check(d, why, sizeof why) == MSCR_EINVAL, "%s", why);
  d->elements = 100;
  d->material.length = -0.03;
  CHECK_MSG(mscr_design_check(d, why, sizeof why) == MSCR_EINVAL && strstr(why, "length"), "%s", why);
  d->material.length = 0.03;
  d->max_field = NAN;
  CHECK_MSG(mscr_design_check(d, why, sizeof why) == MSCR_EINVAL && strstr(why, "max_field"), "%s", why);
  d->max_field = 0.08;
  d->force_min = 0.5;
  CHECK_MSG(mscr_design_check(d, why, sizeof why) == MSCR_EINVAL && strstr(why, "force_max"), "%s", why);
  d->force_min = 0.1;
  CHECK_MSG(mscr_design_check(d, why, sizeof why) == MSCR_OK, "%s", why);
  CHECK_MSG(mscr_design_check(NULL, why, sizeof why) == MSCR_EINVAL, "NULL design");
  mscr_design_free(d);
  mscr_design_free(NULL);

  CHECK_MSG(mscr_design_alloc(0) == NULL, "zero voxels");
  d = mscr_design_alloc(7);
  CHECK_MSG(d && d->n_voxels == 7, "alloc(7)");
  for (int v = 0; d && v < 7; ++v)
    CHECK_MSG(d->phi[v] == 0.0, "voxel %d", v);
  /* K = 100 is not a multiple of 7 voxels. */
  CHECK_MSG(mscr_design_check(d, why, sizeof why) == MSCR_EINVAL, "7 voxels, K = 100");
  mscr_design_free(d);
}

static void test_parse_phi(void)
{
  char why[256];
  double *phi = NULL;
  size_t n = 0;
  CHECK_MSG(mscr_design_parse_phi("0.2,0,1,1,1,0,1,0,1,1", &phi, &n, why, sizeof why) == MSCR_OK, "%s", why);
  CHECK_MSG(n == 10 && phi[0] == 0.2 && phi[2] == 1.0 && phi[9] == 1.0, "n = %zu", n);
  free(phi);
  phi = NULL;
  CHECK_MSG(mscr_design_parse_phi(" 0.4 , 1.0,0.0e0 ", &phi, &n, why, sizeof why) == MSCR_OK, "%s", why);
  CHECK_MSG(n == 3 && phi[0] == 0.4 && phi[1] == 1.0 && phi[2] == 0.0, "n = %zu", n);
  free(phi);

  static const struct {
    const char *text;
    const char *named; /* what the reason must mention */
  } bad[] = {
      {"", "empty"},          {"0.2,,1", "item 2"},   {"0.2,", "item 2"},
      {",0.2", "item 1"},     {"abc", "abc"},         {"nan", "nan"},
      {"inf", "inf"},         {"-inf", "-inf"},       {"0x1p-2", "0x1p-2"},
      {"0.5", "0.5"},         {"-0.1", "-0.1"},       {"1.5", "1.5"},
      {"0.2x", "0.2x"},       {"0.2 0.3", "0.2 0.3"}, {"1e999", "1e999"},
      {"0.2;0.3", "0.2;0.3"}, {"0.41", "0.41"},       {"0.2,0,1,1,0.7", "voxel 5"},
  };
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
    phi = NULL;
    why[0] = '\0';
    mscr_status s = mscr_design_parse_phi(bad[k].text, &phi, &n, why, sizeof why);
    CHECK_MSG(s == MSCR_EINVAL, "'%s' gave status %d", bad[k].text, (int)s);
    CHECK_MSG(strstr(why, bad[k].named) != NULL, "'%s': reason '%s' does not name '%s'", bad[k].text, why,
              bad[k].named);
    CHECK_MSG(phi == NULL, "'%s' left an array", bad[k].text);
  }
  /* A set of allowed values names its values, not voxels. */
  phi = NULL;
  CHECK_MSG(mscr_design_parse_phi_set("0,0.2,0.7", &phi, &n, why, sizeof why) == MSCR_EINVAL &&
                strstr(why, "value 3") && !strstr(why, "voxel") && phi == NULL,
            "a bad value of a set: '%s'", why);
  CHECK_MSG(mscr_design_parse_phi_set("0,,1", &phi, &n, why, sizeof why) == MSCR_EINVAL && strstr(why, "of the set"),
            "an empty item of a set: '%s'", why);
  CHECK_MSG(mscr_design_parse_phi_set("0, 0.2 ,1", &phi, &n, why, sizeof why) == MSCR_OK && n == 3 && phi[1] == 0.2,
            "a set of three values");
  free(phi);
}

static void test_load_default_file(void)
{
  char path[1200], why[512] = "";
  snprintf(path, sizeof path, "%s/config/default.yaml", mscr_test_source_dir());
  mscr_design *d = NULL;
  CHECK_MSG(mscr_design_load(path, &d, why, sizeof why) == MSCR_OK, "%s", why);
  mscr_design *ref = mscr_design_alloc_default();
  if (d && ref) {
    CHECK_MSG(d->n_voxels == ref->n_voxels, "%zu voxels", d->n_voxels);
    for (size_t v = 0; v < ref->n_voxels && v < d->n_voxels; ++v)
      CHECK_MSG(d->phi[v] == ref->phi[v], "voxel %zu: %g", v + 1, d->phi[v]);
    CHECK_MSG(memcmp(&d->material, &ref->material, sizeof d->material) == 0, "material differs from the default");
    CHECK_MSG(d->elements == ref->elements && d->max_field == ref->max_field && d->force_min == ref->force_min &&
                  d->force_max == ref->force_max,
              "limits differ from the default");
  }
  mscr_design_free(d);
  mscr_design_free(ref);
}

static void test_load_accepted(void)
{
  char why[512] = "";
  mscr_design *d = NULL;
  /* Block list, comments, `---`, CRLF line ends, keys in any order, defaults for the keys left out. */
  const char *path = write_text("block.yaml", "---\r\n"
                                              "# a comment line\r\n"
                                              "elements: 30   # K\r\n"
                                              "\r\n"
                                              "design:\r\n"
                                              "  - 0.1\r\n"
                                              "  # a comment inside the list\r\n"
                                              "  - 1\r\n"
                                              "\r\n"
                                              "  - 0.4 # last\r\n"
                                              "length: 2.5e-2\r\n"
                                              "max_field: .05\r\n");
  CHECK_MSG(mscr_design_load(path, &d, why, sizeof why) == MSCR_OK, "%s", why);
  if (d) {
    CHECK_MSG(d->n_voxels == 3 && d->phi[0] == 0.1 && d->phi[1] == 1.0 && d->phi[2] == 0.4, "%zu voxels", d->n_voxels);
    CHECK_MSG(d->elements == 30 && d->material.length == 0.025 && d->max_field == 0.05, "values");
    CHECK_MSG(d->material.diameter == 0.003 && d->force_min == 0.1 && d->force_max == 0.4, "defaults");
  }
  mscr_design_free(d);

  /* A block list at the key's own indentation is valid YAML too. */
  d = NULL;
  path = write_text("block0.yaml", "design:\n- 0.2\n- 0\nforce_max: 0.3\n");
  CHECK_MSG(mscr_design_load(path, &d, why, sizeof why) == MSCR_OK, "%s", why);
  CHECK_MSG(d && d->n_voxels == 2 && d->force_max == 0.3, "block list at column 0");
  mscr_design_free(d);

  /* Flow list without spaces, no newline at the end of the file. */
  d = NULL;
  path = write_text("flow.yaml", "design: [0,0.2,1,0.3,0.4]\nelements: 5");
  CHECK_MSG(mscr_design_load(path, &d, why, sizeof why) == MSCR_OK, "%s", why);
  CHECK_MSG(d && d->n_voxels == 5 && d->phi[3] == 0.3 && d->elements == 5, "flow list");
  mscr_design_free(d);
}

static void test_load_refused(void)
{
  static const struct {
    const char *text;
    mscr_status status;
    const char *named; /* the reason must contain this (the line, the key, the bad value) */
  } bad[] = {
      {"design: [0.2, 0]\nlenght: 0.03\n", MSCR_EFORMAT, ":2: unknown key 'lenght'"},
      {"design: [0.2, 0]\nlength: 0.03\nlength: 0.04\n", MSCR_EFORMAT, ":3: duplicate key 'length' (first on line 2)"},
      {"design: [0.2, 0]\nlength: abc\n", MSCR_EFORMAT, ":2: length ('abc')"},
      {"design: [0.2, 0]\nlength: .nan\n", MSCR_EFORMAT, ":2: length ('.nan')"},
      {"design: [0.2, 0]\nlength: nan\n", MSCR_EFORMAT, ":2: length ('nan')"},
      {"design: [0.2, 0]\nmax_field: .inf\n", MSCR_EFORMAT, ":2: max_field ('.inf')"},
      {"design: [0.2, 0]\nmax_field: 1e999\n", MSCR_EFORMAT, ":2: max_field ('1e999')"},
      {"design: [0.2, 0]\nlength: 0.03 m\n", MSCR_EFORMAT, ":2: length ('0.03 m')"},
      {"design: [0.2, 0]\nlength: 0.03#x\n", MSCR_EFORMAT, ":2: length ('0.03#x')"},
      {"design: [0.2, 0] trailing\n", MSCR_EFORMAT, ":1: design: the list must close"},
      {"design: [0.2, 0]]\n", MSCR_EFORMAT, ":1: design item 2 ('0]')"},
      {"design: [0.2, nan]\n", MSCR_EFORMAT, ":1: design item 2 ('nan')"},
      {"design: [0.2, 0.5]\n", MSCR_EINVAL, ":1: design item 2: phi = 0.5"},
      {"design: [0.2, , 1]\n", MSCR_EFORMAT, ":1: design item 2 is empty"},
      {"design: [0.2, 1,]\n", MSCR_EFORMAT, ":1: design item 3 is empty"},
      {"design: []\n", MSCR_EINVAL, ":1: design is an empty list"},
      {"design: [0.2,\n  0]\n", MSCR_EFORMAT, ":1: design: the list must close"},
      {"design: 0.2\n", MSCR_EFORMAT, ":1: design must be a list"},
      {"design:\nlength: 0.03\n", MSCR_EFORMAT, ":1: design has no value"},
      {"design:\n", MSCR_EFORMAT, ":1: design has no value"},
      {"design:\n  - 0.2\n    - 0\n", MSCR_EFORMAT, ":3: design list items must all have the same indentation"},
      {"design:\n  - 0.2\n  - [0]\n", MSCR_EFORMAT, ":3: design item 2 ('[0]')"},
      {"design:\n  - 0.7\n", MSCR_EINVAL, ":2: design item 1: phi = 0.7"},
      {"length: 0.03\n", MSCR_EFORMAT, "missing required key 'design'"},
      {"", MSCR_EFORMAT, "missing required key 'design'"},
      {"# only a comment\n\n", MSCR_EFORMAT, "missing required key 'design'"},
      {"design: [0.2, 0]\n  length: 0.03\n", MSCR_EFORMAT, ":2: unexpected indentation"},
      {"design: [0.2, 0]\n\tlength: 0.03\n", MSCR_EFORMAT, ":2: tabs are not allowed"},
      {"design: [0.2, 0]\nlength: '0.03'\n", MSCR_EFORMAT, ":2: length: quoted values"},
      {"design: [0.2, 0]\nlength:0.03\n", MSCR_EFORMAT, ":2: expected a blank after 'length:'"},
      {"design: [0.2, 0]\nlength 0.03\n", MSCR_EFORMAT, ":2: expected 'key: value'"},
      {"design: [0.2, 0]\n- 0.1\n", MSCR_EFORMAT, ":2: a list item '-' outside the design list"},
      {"design: [0.2, 0]\nlength:\n", MSCR_EFORMAT, ":2: length has no value"},
      {"design: [0.2, 0]\nlength: [0.03]\n", MSCR_EFORMAT, ":2: length takes a number, not a list"},
      {"design: [0.2, 0]\nlength: -0.03\n", MSCR_EINVAL, ":2: length must be positive (got -0.03)"},
      {"design: [0.2, 0]\nforce_min: 0\n", MSCR_EINVAL, ":2: force_min must be positive (got 0)"},
      {"design: [0.2, 0]\nelements: 1.5\n", MSCR_EFORMAT, ":2: elements ('1.5') is not a whole number"},
      {"design: [0.2, 0]\nelements: -10\n", MSCR_EFORMAT, ":2: elements ('-10') is not a whole number"},
      {"design: [0.2, 0]\nelements: 0\n", MSCR_EINVAL, ":2: elements must be at least 1"},
      {"design: [0.2, 0]\nelements: 99999999999999999999999\n", MSCR_EFORMAT, ":2: elements"},
      {"design: [0.2, 0, 1]\nelements: 100\n", MSCR_EINVAL, "elements 100 is not a multiple of the voxel count 3"},
      {"design: [0.2, 0]\nforce_min: 0.5\nforce_max: 0.4\n", MSCR_EINVAL, "force_max"},
      {"design: [0.2, 0]\n---\n", MSCR_EFORMAT, ":2: expected 'key: value'"},
      {"design: [0.2, 0]\nmax_field: 0x10\n", MSCR_EFORMAT, ":2: max_field ('0x10')"},
  };
  char why[512];
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
    const char *path = write_text("bad.yaml", bad[k].text);
    mscr_design *d = (mscr_design *)&why; /* must be reset to NULL on failure */
    why[0] = '\0';
    mscr_status s = mscr_design_load(path, &d, why, sizeof why);
    CHECK_MSG(s == bad[k].status, "case %zu: status %d, expected %d (%s)", k, (int)s, (int)bad[k].status, why);
    CHECK_MSG(strstr(why, bad[k].named) != NULL, "case %zu: reason '%s' does not contain '%s'", k, why, bad[k].named);
    CHECK_MSG(strstr(why, "bad.yaml") != NULL, "case %zu: reason '%s' does not name the file", k, why);
    CHECK_MSG(d == NULL, "case %zu: design not NULL after failure", k);
  }

  mscr_design *d = NULL;
  char path[512];
  snprintf(path, sizeof path, "%s/does-not-exist.yaml", tmpdir);
  CHECK_MSG(mscr_design_load(path, &d, why, sizeof why) == MSCR_EIO && strstr(why, "does-not-exist.yaml"), "%s", why);
  CHECK_MSG(mscr_design_load(tmpdir, &d, why, sizeof why) == MSCR_EIO, "a directory: %s", why);
  CHECK_MSG(mscr_design_load("", &d, why, sizeof why) == MSCR_EINVAL, "empty name: %s", why);
  CHECK_MSG(mscr_design_load(NULL, &d, why, sizeof why) == MSCR_EINVAL, "NULL name: %s", why);

  static const char with_nul[] = "design: [0.2, 0]\nlength: 0.03\0\n";
  const char *p = write_file("nul.yaml", with_nul, sizeof with_nul - 1);
  CHECK_MSG(mscr_design_load(p, &d, why, sizeof why) == MSCR_EFORMAT && strstr(why, "NUL"), "%s", why);

  /* Reading must end on endless input. */
  if (access("/dev/zero", R_OK) == 0)
    CHECK_MSG(mscr_design_load("/dev/zero", &d, why, sizeof why) == MSCR_EFORMAT, "/dev/zero: %s", why);
  CHECK_MSG(d == NULL, "design not NULL after failure");
}

static void test_save(void)
{
  char why[512] = "", path[512];
  mscr_design *d = mscr_design_alloc(4);
  d->phi[0] = 0.1 + 0.2; /* 0.30000000000000004: needs all 17 digits */
  d->phi[1] = 1.0;
  d->phi[2] = 0.0;
  d->phi[3] = 0.4 / 3.0;
  d->material.length = 1.0 / 30.0;
  d->material.diameter = 1e-5;
  d->material.matrix_shear_modulus = 4e5;
  d->material.particle_magnetization = 6.4e22;
  d->elements = 40;
  d->max_field = 0.1;
  d->force_min = 5e-324; /* the smallest subnormal */
  d->force_max = 1.0;
  d->scheme = MSCR_SCHEME_SECOND_ORDER;
  snprintf(path, sizeof path, "%s/saved.yaml", tmpdir);
  const int files_before = count_files();
  CHECK_MSG(mscr_design_save(path, d, why, sizeof why) == MSCR_OK, "%s", why);
  CHECK_MSG(count_files() == files_before + 1, "save left %d files, expected %d", count_files(), files_before + 1);
  mscr_design *e = NULL;
  CHECK_MSG(mscr_design_load(path, &e, why, sizeof why) == MSCR_OK, "%s", why);
  if (e) {
    CHECK_MSG(e->n_voxels == 4, "%zu voxels", e->n_voxels);
    for (size_t v = 0; v < 4 && v < e->n_voxels; ++v)
      CHECK_MSG(e->phi[v] == d->phi[v], "voxel %zu: %.17g != %.17g", v + 1, e->phi[v], d->phi[v]);
    CHECK_MSG(memcmp(&e->material, &d->material, sizeof d->material) == 0, "material changed in the round trip");
    CHECK_MSG(e->elements == 40 && e->max_field == d->max_field && e->force_min == d->force_min &&
                  e->force_max == d->force_max && e->scheme == MSCR_SCHEME_SECOND_ORDER,
              "limits or scheme changed in the round trip");
  }
  mscr_design_free(e);

  /* Every number is written with a point, so that YAML 1.1 readers (the parameter server) take it as a float. */
  FILE *f = fopen(path, "r");
  char line[512];
  while (f && fgets(line, sizeof line, f)) {
    if (line[0] == '#' || strncmp(line, "elements:", 9) == 0 || strncmp(line, "shaft_rigid:", 12) == 0 ||
        strncmp(line, "scheme:", 7) == 0)
      continue;
    char *value = strchr(line, ':');
    CHECK_MSG(value != NULL, "line '%s'", line);
    if (!value) continue;
    char *comment = strchr(value, '#');
    if (comment) *comment = '\0';
    for (char *tok = strtok(value + 1, " [],\n"); tok; tok = strtok(NULL, " [],\n"))
      CHECK_MSG(strchr(tok, '.') != NULL, "number '%s' has no point", tok);
  }
  if (f) fclose(f);

  /* Saving over an existing file replaces it and keeps its mode. */
  chmod(path, 0640);
  d->phi[0] = 0.2;
  CHECK_MSG(mscr_design_save(path, d, why, sizeof why) == MSCR_OK, "%s", why);
  struct stat st;
  CHECK_MSG(stat(path, &st) == 0 && (st.st_mode & 0777) == 0640, "mode %o", (unsigned)(st.st_mode & 0777));
  e = NULL;
  CHECK_MSG(mscr_design_load(path, &e, why, sizeof why) == MSCR_OK && e && e->phi[0] == 0.2, "%s", why);
  mscr_design_free(e);
  CHECK_MSG(count_files() == files_before + 1, "overwrite left %d files", count_files());

  /* Failures leave nothing behind: a missing folder, an invalid design, a folder in the file's place. */
  char missing[600];
  snprintf(missing, sizeof missing, "%s/no-such-dir/design.yaml", tmpdir);
  CHECK_MSG(mscr_design_save(missing, d, why, sizeof why) == MSCR_EIO && strstr(why, "no-such-dir"), "%s", why);
  CHECK_MSG(count_files() == files_before + 1, "failed save left %d files", count_files());

  char invalid_path[600];
  snprintf(invalid_path, sizeof invalid_path, "%s/invalid.yaml", tmpdir);
  d->phi[1] = 0.7;
  CHECK_MSG(mscr_design_save(invalid_path, d, why, sizeof why) == MSCR_EINVAL && strstr(why, "voxel 2"), "%s", why);
  CHECK_MSG(access(invalid_path, F_OK) != 0, "an invalid design was written");
  d->phi[1] = 1.0;

  char dir_path[600];
  snprintf(dir_path, sizeof dir_path, "%s/a-folder", tmpdir);
  mkdir(dir_path, 0755);
  const int files_with_dir = count_files();
  CHECK_MSG(mscr_design_save(dir_path, d, why, sizeof why) == MSCR_EIO, "saving onto a folder: %s", why);
  CHECK_MSG(count_files() == files_with_dir, "failed save onto a folder left %d files", count_files());
  rmdir(dir_path);
  CHECK_MSG(mscr_design_save("", d, why, sizeof why) == MSCR_EINVAL, "empty name");
  mscr_design_free(d);
}

/* The key table and the setters that the file reader and the node share. */
static void test_keys(void)
{
  static const char *const names[] = {
      "design",    "length",    "diameter", "matrix_shear_modulus", "particle_magnetization", "elements",
      "max_field", "force_min", "force_max", "advance",  "shaft_shear_modulus", "shaft_diameter", "shaft_rigid",
      "scheme"};
  CHECK(sizeof names / sizeof names[0] == MSCR_DESIGN_KEYS);
  for (size_t k = 0; k < MSCR_DESIGN_KEYS; ++k) {
    CHECK_MSG(strcmp(mscr_design_keys[k].name, names[k]) == 0, "key %zu is '%s'", k, mscr_design_keys[k].name);
    CHECK(mscr_design_key_find(names[k], strlen(names[k])) == &mscr_design_keys[k]);
    CHECK(mscr_design_keys[k].required == (k == 0));
  }
  CHECK(mscr_design_key_find("max_field_x", 9) == &mscr_design_keys[6]);
  CHECK(mscr_design_key_find("max_fiel", 8) == NULL && mscr_design_key_find("", 0) == NULL &&
        mscr_design_key_find(NULL, 3) == NULL);
  CHECK(strcmp(mscr_design_key_find("max_field", 9)->unit, "T") == 0 &&
        mscr_design_key_find("elements", 8)->kind == MSCR_DESIGN_KEY_COUNT &&
        mscr_design_key_find("design", 6)->kind == MSCR_DESIGN_KEY_PHI_LIST);

  mscr_design *d = mscr_design_alloc(2);
  char why[256] = "";
  if (!d) return;
  /* Every number key lands in its member. */
  const double v[] = {0.031, 0.0031, 410e3, 650e3, 0.07, 0.11, 0.39};
  const char *const number_keys[] = {
      "length", "diameter", "matrix_shear_modulus", "particle_magnetization", "max_field", "force_min", "force_max"};
  for (size_t k = 0; k < 7; ++k)
    CHECK_MSG(mscr_design_set_number(d, number_keys[k], v[k], why, sizeof why) == MSCR_OK, "%s", why);
  CHECK(d->material.length == 0.031 && d->material.diameter == 0.0031 && d->material.matrix_shear_modulus == 410e3 &&
        d->material.particle_magnetization == 650e3 && d->max_field == 0.07 && d->force_min == 0.11 &&
        d->force_max == 0.39);
  CHECK(mscr_design_set_number(d, "elements", 60.0, why, sizeof why) == MSCR_OK && d->elements == 60);
  CHECK(mscr_design_set_text(d, "max_field", "3e-2", 4, why, sizeof why) == MSCR_OK && d->max_field == 0.03);
  CHECK(mscr_design_set_text(d, "elements", "40]", 2, why, sizeof why) == MSCR_OK && d->elements == 40);
  /* The scheme: by use until a file names one, then that one; never a number. */
  CHECK(d->scheme == MSCR_DESIGN_SCHEME_BY_USE && mscr_design_scheme(d, MSCR_SCHEME_NAVIGATION) == MSCR_SCHEME_NAVIGATION &&
        mscr_design_scheme(d, MSCR_SCHEME_DESIGN) == MSCR_SCHEME_DESIGN);
  CHECK(mscr_design_set_text(d, "scheme", "paper", 5, why, sizeof why) == MSCR_OK &&
        mscr_design_scheme(d, MSCR_SCHEME_NAVIGATION) == MSCR_SCHEME_PAPER);
  CHECK(mscr_design_set_text(d, "scheme", "second-order", 12, why, sizeof why) == MSCR_OK &&
        mscr_design_scheme(d, MSCR_SCHEME_DESIGN) == MSCR_SCHEME_SECOND_ORDER);
  CHECK_MSG(mscr_design_set_text(d, "scheme", "second", 6, why, sizeof why) == MSCR_EFORMAT && strstr(why, "scheme") &&
                d->scheme == MSCR_SCHEME_SECOND_ORDER,
            "%s", why);
  CHECK_MSG(mscr_design_set_number(d, "scheme", 1.0, why, sizeof why) == MSCR_EINVAL && strstr(why, "not a number"),
            "%s", why);
  d->scheme = 7;
  CHECK_MSG(mscr_design_check(d, why, sizeof why) == MSCR_EINVAL && strstr(why, "scheme"), "%s", why);
  d->scheme = MSCR_DESIGN_SCHEME_BY_USE;

  /* Refusals, each naming the key; the design keeps its values. */
  CHECK_MSG(mscr_design_set_number(d, "length", -1.0, why, sizeof why) == MSCR_EINVAL && strstr(why, "length"), "%s",
            why);
  CHECK_MSG(mscr_design_set_number(d, "length", NAN, why, sizeof why) == MSCR_EINVAL, "%s", why);
  CHECK_MSG(mscr_design_set_number(d, "diameter", INFINITY, why, sizeof why) == MSCR_EINVAL, "%s", why);
  CHECK_MSG(mscr_design_set_number(d, "max_field", 0.0, why, sizeof why) == MSCR_EINVAL, "%s", why);
  CHECK_MSG(mscr_design_set_number(d, "elements", 10.5, why, sizeof why) == MSCR_EINVAL && strstr(why, "whole"), "%s",
            why);
  CHECK_MSG(mscr_design_set_number(d, "elements", 0.0, why, sizeof why) == MSCR_EINVAL, "%s", why);
  CHECK_MSG(mscr_design_set_number(d, "elements", 1e300, why, sizeof why) == MSCR_EINVAL, "%s", why);
  CHECK_MSG(mscr_design_set_number(d, "lenght", 1.0, why, sizeof why) == MSCR_EINVAL && strstr(why, "lenght"), "%s",
            why);
  CHECK_MSG(mscr_design_set_number(d, "design", 1.0, why, sizeof why) == MSCR_EINVAL && strstr(why, "list"), "%s", why);
  CHECK_MSG(mscr_design_set_number(d, NULL, 1.0, why, sizeof why) == MSCR_EINVAL, "%s", why);
  CHECK_MSG(mscr_design_set_number(NULL, "length", 1.0, why, sizeof why) == MSCR_EINVAL, "%s", why);
  CHECK_MSG(mscr_design_set_text(d, "length", "nan", 3, why, sizeof why) == MSCR_EFORMAT && strstr(why, "length"), "%s",
            why);
  CHECK_MSG(mscr_design_set_text(d, "length", "0x10", 4, why, sizeof why) == MSCR_EFORMAT, "%s", why);
  CHECK_MSG(mscr_design_set_text(d, "length", "-0.03", 5, why, sizeof why) == MSCR_EINVAL, "%s", why);
  CHECK_MSG(mscr_design_set_text(d, "elements", "100.0", 5, why, sizeof why) == MSCR_EFORMAT && strstr(why, "whole"),
            "%s", why);
  CHECK_MSG(mscr_design_set_text(d, "elements", "0", 1, why, sizeof why) == MSCR_EINVAL, "%s", why);
  CHECK_MSG(mscr_design_set_text(d, "elements", NULL, 0, why, sizeof why) == MSCR_EINVAL, "%s", why);
  CHECK(d->material.length == 0.031 && d->material.diameter == 0.0031 && d->max_field == 0.03 && d->elements == 40);
  mscr_design_free(d);
}

/* 1 when the file at path has a line starting with key. */
static int file_has_key(const char *path, const char *key)
{
  FILE *f = fopen(path, "r");
  char line[512];
  int found = 0;
  while (f && fgets(line, sizeof line, f))
    if (strncmp(line, key, strlen(key)) == 0) found = 1;
  if (f) fclose(f);
  return found;
}

/* The advance and the shaft: defaults that resolve against the material, written only when set, read back exactly,
 * and refused out of range. */
static void test_shaft_keys(void)
{
  char why[512] = "", path[512];
  mscr_design *d = mscr_design_alloc_default();
  if (!d) return;
  mscr_shaft shaft;
  mscr_design_shaft(d, &shaft);
  CHECK(d->advance == 0.0 && shaft.shear_modulus == d->material.matrix_shear_modulus &&
        shaft.diameter == d->material.diameter && shaft.rigid == 0);
  d->material.diameter = 0.002;
  mscr_design_shaft(d, &shaft);
  CHECK_MSG(shaft.diameter == 0.002, "the default shaft diameter follows the rod's: %g", shaft.diameter);
  d->material.diameter = 0.003;

  /* At their defaults the keys are not written, so a design saved today reads as one saved before they existed. */
  static const char *const shaft_keys[] = {"advance:", "shaft_shear_modulus:", "shaft_diameter:", "shaft_rigid:"};
  snprintf(path, sizeof path, "%s/plain.yaml", tmpdir);
  CHECK_MSG(mscr_design_save(path, d, why, sizeof why) == MSCR_OK, "%s", why);
  for (size_t k = 0; k < 4; k++) CHECK_MSG(!file_has_key(path, shaft_keys[k]), "%s written at its default", shaft_keys[k]);

  d->advance = 0.1 / 3.0;
  d->shaft_shear_modulus = 2.5e5;
  d->shaft_diameter = 0.0025;
  d->shaft_rigid = 1;
  snprintf(path, sizeof path, "%s/shaft.yaml", tmpdir);
  CHECK_MSG(mscr_design_save(path, d, why, sizeof why) == MSCR_OK, "%s", why);
  for (size_t k = 0; k < 4; k++) CHECK_MSG(file_has_key(path, shaft_keys[k]), "%s not written", shaft_keys[k]);
  CHECK(file_has_key(path, "shaft_rigid: true"));
  mscr_design *e = NULL;
  CHECK_MSG(mscr_design_load(path, &e, why, sizeof why) == MSCR_OK, "%s", why);
  if (e)
    CHECK_MSG(e->advance == d->advance && e->shaft_shear_modulus == 2.5e5 && e->shaft_diameter == 0.0025 &&
                  e->shaft_rigid == 1,
              "shaft changed in the round trip: %.17g %g %g %d", e->advance, e->shaft_shear_modulus, e->shaft_diameter,
              e->shaft_rigid);
  mscr_design_free(e);

  /* The setters: an advance of 0 is valid, a negative one is not; a switch is 0 or 1, true or false. */
  CHECK_MSG(mscr_design_set_text(d, "advance", "0", 1, why, sizeof why) == MSCR_OK && d->advance == 0.0, "%s", why);
  CHECK_MSG(mscr_design_set_number(d, "advance", -1e-3, why, sizeof why) == MSCR_EINVAL && strstr(why, "advance"), "%s",
            why);
  CHECK_MSG(mscr_design_set_number(d, "advance", INFINITY, why, sizeof why) == MSCR_EINVAL, "%s", why);
  CHECK_MSG(mscr_design_set_text(d, "advance", "-0.5", 4, why, sizeof why) == MSCR_EINVAL, "%s", why);
  CHECK_MSG(mscr_design_set_number(d, "shaft_rigid", 0.0, why, sizeof why) == MSCR_OK && d->shaft_rigid == 0, "%s", why);
  CHECK_MSG(mscr_design_set_number(d, "shaft_rigid", 2.0, why, sizeof why) == MSCR_EINVAL, "%s", why);
  CHECK_MSG(mscr_design_set_text(d, "shaft_rigid", "true", 4, why, sizeof why) == MSCR_OK && d->shaft_rigid == 1, "%s",
            why);
  CHECK_MSG(mscr_design_set_text(d, "shaft_rigid", "yes", 3, why, sizeof why) == MSCR_EFORMAT, "%s", why);
  CHECK_MSG(mscr_design_set_text(d, "shaft_rigid", "1", 1, why, sizeof why) == MSCR_EFORMAT, "%s", why);
  CHECK_MSG(mscr_design_set_number(d, "shaft_shear_modulus", 0.0, why, sizeof why) == MSCR_EINVAL, "%s", why);
  CHECK_MSG(mscr_design_set_number(d, "shaft_diameter", NAN, why, sizeof why) == MSCR_EINVAL, "%s", why);

  /* The check: the advance by the rule of mscr_rod_advance (at most 100 lengths), the shaft by mscr_shaft_check. */
  d->shaft_rigid = 0;
  d->advance = 3.01;
  CHECK_MSG(mscr_design_check(d, why, sizeof why) == MSCR_EINVAL && strstr(why, "advance"), "%s", why);
  d->advance = 3.0;
  CHECK_MSG(mscr_design_check(d, why, sizeof why) == MSCR_OK, "%s", why);
  d->shaft_diameter = -1.0;
  CHECK_MSG(mscr_design_check(d, why, sizeof why) == MSCR_EINVAL && strstr(why, "shaft_diameter"), "%s", why);
  d->shaft_diameter = 0.0;
  d->shaft_rigid = 2;
  CHECK_MSG(mscr_design_check(d, why, sizeof why) == MSCR_EINVAL && strstr(why, "shaft_rigid"), "%s", why);
  mscr_design_free(d);
}

/* The file round trip of a ten-voxel design (the optimizer's output) whose values have no short decimal form: every
 * member reads back bit for bit. */
static void test_round_trip(void)
{
  const double phi[10] = {0.2, 0, 1, 1, 1, 0, 1, 0, 1, 0.1};
  mscr_design *d = mscr_design_alloc(10);
  CHECK_MSG(d != NULL, "design alloc");
  if (!d) return;
  memcpy(d->phi, phi, sizeof phi);
  d->material.length = 0.031;
  d->max_field = 0.075;
  d->force_min = 0.1 / 3.0;
  char path[600], why[256] = "";
  snprintf(path, sizeof path, "%s/round-trip.yaml", tmpdir);
  CHECK_MSG(mscr_design_save(path, d, why, sizeof why) == MSCR_OK, "save: %s", why);
  mscr_design *e = NULL;
  CHECK_MSG(mscr_design_load(path, &e, why, sizeof why) == MSCR_OK && e != NULL, "load: %s", why);
  if (e) {
    CHECK_MSG(e->n_voxels == 10 && memcmp(e->phi, d->phi, sizeof phi) == 0, "voxels round-trip");
    CHECK_MSG(memcmp(&e->material, &d->material, sizeof d->material) == 0, "material round-trips");
    CHECK_MSG(e->elements == d->elements && e->max_field == d->max_field && e->force_min == d->force_min &&
                  e->force_max == d->force_max,
              "limits round-trip (force_min %.17g vs %.17g)", e->force_min, d->force_min);
  }
  remove(path);
  mscr_design_free(e);
  mscr_design_free(d);
}

static void remove_tmpdir(void)
{
  DIR *d = opendir(tmpdir);
  char path[600];
  for (struct dirent *e; d && (e = readdir(d));) {
    if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
    snprintf(path, sizeof path, "%s/%s", tmpdir, e->d_name);
    remove(path);
  }
  if (d) closedir(d);
  rmdir(tmpdir);
}

int main(void)
{
  const char *base = getenv("TMPDIR");
  snprintf(tmpdir, sizeof tmpdir, "%s/mscr-test-design-XXXXXX", base && *base ? base : "/tmp");
  if (!mkdtemp(tmpdir)) {
    perror("mkdtemp");
    return 2;
  }
  test_default();
  test_parse_phi();
  test_load_default_file();
  test_load_accepted();
  test_load_refused();
  test_save();
  test_keys();
  test_shaft_keys();
  test_round_trip();
  remove_tmpdir();
  return mscr_test_report("test_design");
}
