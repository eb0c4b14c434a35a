/* The reader of a navigation system: its calibration (the MPEM YAML of ETH's mag_manip) and its limits file.
 *
 * Both are read strictly with libyaml's document loader: every refusal is one sentence "<file>:<line>: <reason>"
 * naming the key, and nothing of a refused system is kept. The format's own reader (yaml-cpp) takes some things that
 * this one refuses on purpose: a NaN or an empty coefficient list, a zero direction, a repeated key, a coil named
 * twice; those are errors of the file that would otherwise surface as a wrong field. docs/system.md lists the keys. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <yaml.h>

#include "mscr/mscr_file.h"
#include "mscr/mscr_number.h"
#include "system_private.h"
#include "why.h"

/* A calibration of a real system is some tens of kilobytes; anything past this is not one (and reading /dev/zero
 * must end). */
#define SYSTEM_FILE_MAX_BYTES (4u << 20)

/* Coil_List may name offsets beside the coils; a list longer than this is not a system's. */
#define SYSTEM_COIL_LIST_MAX (4 * MSCR_SYSTEM_COILS_MAX)

typedef struct {
  const char *file; /* the name used in the sentences */
  yaml_document_t *doc;
  char *why;
  size_t why_size;
} reader;

/* Write "<file>:<line>: <reason>" (the line of node, when there is one) and return status. */
static mscr_status fail(const reader *r, const yaml_node_t *node, mscr_status status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

static mscr_status fail(const reader *r, const yaml_node_t *node, mscr_status status, const char *fmt, ...)
{
  if (!r->why || r->why_size == 0) return status;
  char reason[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(reason, sizeof reason, fmt, ap);
  va_end(ap);
  if (node)
    snprintf(r->why, r->why_size, "%s:%zu: %s", r->file, (size_t)node->start_mark.line + 1, reason);
  else
    snprintf(r->why, r->why_size, "%s: %s", r->file, reason);
  return status;
}

/* ---------------------------------------------------------------------------------------------------------------- */
/* Nodes */

static yaml_node_t *node_at(const reader *r, int index) { return yaml_document_get_node(r->doc, index); }

static const char *scalar_text(const yaml_node_t *n) { return (const char *)n->data.scalar.value; }

/* YAML's null: ~, null (in its three spellings) or nothing, unquoted. */
static int is_null(const yaml_node_t *n)
{
  if (!n) return 1;
  if (n->type != YAML_SCALAR_NODE || n->data.scalar.style != YAML_PLAIN_SCALAR_STYLE) return 0;
  const char *t = scalar_text(n);
  return n->data.scalar.length == 0 || strcmp(t, "~") == 0 || strcmp(t, "null") == 0 || strcmp(t, "Null") == 0 ||
         strcmp(t, "NULL") == 0;
}

/* A key of a mapping and its value, for the sorted index of a mapping. */
typedef struct {
  const char *key;
  size_t length;
  yaml_node_t *key_node;
  yaml_node_t *value;
} entry;

typedef struct {
  entry *items;
  size_t n;
} mapping;

static int entry_compare(const void *a, const void *b)
{
  const entry *x = a, *y = b;
  size_t n = x->length < y->length ? x->length : y->length;
  int c = memcmp(x->key, y->key, n);
  if (c) return c;
  return (x->length > y->length) - (x->length < y->length);
}

/* The mapping node as a sorted index of its keys; what names the mapping (`what`) is used in the sentences. A key
 * that is not a scalar, or one that appears twice, is refused. */
static mscr_status mapping_read(const reader *r, yaml_node_t *node, const char *what, mapping *m)
{
  m->items = NULL;
  m->n = 0;
  if (!node || node->type != YAML_MAPPING_NODE)
    return fail(r, node, MSCR_EFORMAT, "%s must be a mapping of keys", what);
  const size_t n = (size_t)(node->data.mapping.pairs.top - node->data.mapping.pairs.start);
  if (n == 0) return MSCR_OK;
  m->items = calloc(n, sizeof *m->items);
  if (!m->items) return fail(r, node, MSCR_ENOMEM, "out of memory reading %s", what);
  for (size_t i = 0; i < n; i++) {
    const yaml_node_pair_t *pair = &node->data.mapping.pairs.start[i];
    yaml_node_t *key = node_at(r, pair->key);
    if (!key || key->type != YAML_SCALAR_NODE) {
      free(m->items);
      m->items = NULL;
      return fail(r, key ? key : node, MSCR_EFORMAT, "a key of %s is not a plain name", what);
    }
    m->items[i] = (entry){scalar_text(key), key->data.scalar.length, key, node_at(r, pair->value)};
  }
  m->n = n;
  qsort(m->items, n, sizeof *m->items, entry_compare);
  for (size_t i = 1; i < n; i++)
    if (entry_compare(&m->items[i - 1], &m->items[i]) == 0) {
      const entry *e = &m->items[i];
      mscr_status st = fail(r, e->key_node, MSCR_EFORMAT, "the key '%.*s' of %s is repeated", (int)e->length, e->key,
                            what);
      free(m->items);
      m->items = NULL;
      m->n = 0;
      return st;
    }
  return MSCR_OK;
}

static void mapping_free(mapping *m)
{
  free(m->items);
  m->items = NULL;
  m->n = 0;
}

/* The entry of key in m, or NULL. */
static const entry *mapping_find(const mapping *m, const char *key, size_t length)
{
  if (m->n == 0) return NULL;
  entry probe = {key, length, NULL, NULL};
  return bsearch(&probe, m->items, m->n, sizeof *m->items, entry_compare);
}

static const entry *mapping_get(const mapping *m, const char *key) { return mapping_find(m, key, strlen(key)); }

/* The scalar node as a finite number. */
static mscr_status read_number(const reader *r, const yaml_node_t *n, const char *what, double *out)
{
  if (!n || n->type != YAML_SCALAR_NODE || n->data.scalar.style != YAML_PLAIN_SCALAR_STYLE ||
      mscr_number_parse_span(scalar_text(n), n->data.scalar.length, out) != MSCR_OK)
    return fail(r, n, MSCR_EFORMAT, "%s must be a finite decimal number%s%.*s%s", what,
                n && n->type == YAML_SCALAR_NODE ? " (got '" : "",
                n && n->type == YAML_SCALAR_NODE ? (int)(n->data.scalar.length > 40 ? 40 : n->data.scalar.length) : 0,
                n && n->type == YAML_SCALAR_NODE ? scalar_text(n) : "", n && n->type == YAML_SCALAR_NODE ? "')" : "");
  return MSCR_OK;
}

/* The sequence node's items, with their count; a node that is not a sequence is refused. */
static mscr_status read_sequence(const reader *r, const yaml_node_t *n, const char *what, yaml_node_item_t **items,
                                 size_t *count)
{
  *items = NULL;
  *count = 0;
  if (!n || n->type != YAML_SEQUENCE_NODE) return fail(r, n, MSCR_EFORMAT, "%s must be a list", what);
  *items = n->data.sequence.items.start;
  *count = (size_t)(n->data.sequence.items.top - n->data.sequence.items.start);
  return MSCR_OK;
}

/* A list of exactly count finite numbers (count 0: any length of at least one, with its length in *got; out then
 * holds room for it). */
static mscr_status read_numbers(const reader *r, const yaml_node_t *n, const char *what, size_t count, double *out)
{
  yaml_node_item_t *items;
  size_t got;
  mscr_status st = read_sequence(r, n, what, &items, &got);
  if (st != MSCR_OK) return st;
  if (got != count)
    return fail(r, n, MSCR_EFORMAT, "%s must be a list of %zu numbers (got %zu)", what, count, got);
  for (size_t i = 0; i < count; i++) {
    char item[512];
    snprintf(item, sizeof item, "item %zu of %s", i + 1, what);
    if ((st = read_number(r, node_at(r, items[i]), item, &out[i])) != MSCR_OK) return st;
  }
  return MSCR_OK;
}

/* The scalar node as a name (a plain or quoted string of at least one character). */
static mscr_status read_name(const reader *r, const yaml_node_t *n, const char *what, const char **name,
                             size_t *length)
{
  *name = "";
  *length = 0;
  if (!n || n->type != YAML_SCALAR_NODE || n->data.scalar.length == 0 || is_null(n))
    return fail(r, n, MSCR_EFORMAT, "%s must be a name", what);
  /* Names go into the sentences and answers of every front end: one printable line. */
  for (size_t i = 0; i < n->data.scalar.length; i++) {
    const unsigned char ch = (unsigned char)scalar_text(n)[i];
    if (ch < 0x20 || ch == 0x7f)
      return fail(r, n, MSCR_EFORMAT, "%s contains a control character (code %u)", what, (unsigned)ch);
  }
  *name = scalar_text(n);
  *length = n->data.scalar.length;
  return MSCR_OK;
}

static char *copy_name(const char *s, size_t n)
{
  char *c = malloc(n + 1);
  if (!c) return NULL;
  memcpy(c, s, n);
  c[n] = '\0';
  return c;
}

/* ---------------------------------------------------------------------------------------------------------------- */
/* The calibration */

/* Shorten long names in sentences: a file's name for a coil is a few characters. */
#define NAME_SHOWN 64
#define SHOWN(n) (int)((n) > NAME_SHOWN ? NAME_SHOWN : (n))

static mscr_status read_source(const reader *r, const char *coil, const entry *src, mscr_system_source *out)
{
  char what[3 * NAME_SHOWN + 64];
  snprintf(what, sizeof what, "source '%.*s' of coil '%s'", SHOWN(src->length), src->key, coil);
  mapping m;
  mscr_status st = mapping_read(r, src->value, what, &m);
  if (st != MSCR_OK) return st;
  static const char *const known[] = {"A_Coeff", "B_Coeff", "Source_Direction", "Source_Position"};
  for (size_t i = 0; i < m.n; i++) {
    int found = 0;
    for (size_t k = 0; k < sizeof known / sizeof known[0]; k++)
      found |= m.items[i].length == strlen(known[k]) && memcmp(m.items[i].key, known[k], m.items[i].length) == 0;
    if (!found) {
      st = fail(r, m.items[i].key_node, MSCR_EFORMAT, "unknown key '%.*s' in %s", SHOWN(m.items[i].length),
                m.items[i].key, what);
      goto done;
    }
  }
  const entry *a = mapping_get(&m, "A_Coeff");
  const entry *b = mapping_get(&m, "B_Coeff");
  const int has_a = a && !is_null(a->value), has_b = b && !is_null(b->value);
  if (has_a && has_b) {
    st = fail(r, src->key_node, MSCR_EFORMAT, "%s has both A_Coeff and B_Coeff (exactly one must be given)", what);
    goto done;
  }
  if (!has_a && !has_b) {
    st = fail(r, src->key_node, MSCR_EFORMAT, "%s has neither A_Coeff nor B_Coeff (exactly one must be given)", what);
    goto done;
  }
  const entry *c = has_a ? a : b;
  char key[sizeof what + 16];
  snprintf(key, sizeof key, "%s of %s", has_a ? "A_Coeff" : "B_Coeff", what);
  yaml_node_item_t *items;
  size_t order;
  if ((st = read_sequence(r, c->value, key, &items, &order)) != MSCR_OK) goto done;
  if (order == 0) {
    st = fail(r, c->value, MSCR_EFORMAT, "%s is an empty list", key);
    goto done;
  }
  out->exterior = has_b;
  out->order = order;
  if (!(out->coeff = calloc(order, sizeof *out->coeff))) {
    st = fail(r, c->value, MSCR_ENOMEM, "out of memory reading %s", key);
    goto done;
  }
  for (size_t i = 0; i < order; i++) {
    char item[sizeof key + 32];
    snprintf(item, sizeof item, "item %zu of %s", i + 1, key);
    if ((st = read_number(r, node_at(r, items[i]), item, &out->coeff[i])) != MSCR_OK) goto done;
  }
  static const char *const vectors[] = {"Source_Direction", "Source_Position"};
  for (int v = 0; v < 2; v++) {
    const entry *e = mapping_get(&m, vectors[v]);
    snprintf(key, sizeof key, "%s of %s", vectors[v], what);
    if (!e) {
      st = fail(r, src->key_node, MSCR_EFORMAT, "%s is missing", key);
      goto done;
    }
    if ((st = read_numbers(r, e->value, key, 3, v == 0 ? out->direction : out->position)) != MSCR_OK) goto done;
  }
  /* Normalised as the format's reader does; a zero (or vanishing) axis has no direction to normalise. */
  const double *z = out->direction;
  const double norm = sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
  if (!(norm > 0.0) || !isfinite(norm)) {
    st = fail(r, mapping_get(&m, "Source_Direction")->value, MSCR_EFORMAT, "Source_Direction of %s is zero", what);
    goto done;
  }
  for (int i = 0; i < 3; i++) out->direction[i] /= norm;
done:
  mapping_free(&m);
  return st;
}

static mscr_status read_coil(const reader *r, const entry *block, mscr_system_coil *out)
{
  if (!(out->name = copy_name(block->key, block->length)))
    return fail(r, block->key_node, MSCR_ENOMEM, "out of memory reading coil '%.*s'", SHOWN(block->length),
                block->key);
  char what[NAME_SHOWN + 16];
  snprintf(what, sizeof what, "coil '%.*s'", SHOWN(block->length), block->key);
  mapping m;
  mscr_status st = mapping_read(r, block->value, what, &m);
  if (st != MSCR_OK) return st;
  const entry *list = mapping_get(&m, "Source_List");
  yaml_node_item_t *items = NULL;
  size_t n = 0;
  char key[sizeof what + 32];
  snprintf(key, sizeof key, "Source_List of %s", what);
  if (!list) {
    st = fail(r, block->key_node, MSCR_EFORMAT, "%s is missing", key);
    goto done;
  }
  if ((st = read_sequence(r, list->value, key, &items, &n)) != MSCR_OK) goto done;
  if (n == 0) {
    st = fail(r, list->value, MSCR_EFORMAT, "%s is empty: a coil needs at least one source", key);
    goto done;
  }
  if (!(out->sources = calloc(n, sizeof *out->sources))) {
    st = fail(r, list->value, MSCR_ENOMEM, "out of memory reading %s", key);
    goto done;
  }
  for (size_t i = 0; i < n; i++) {
    const yaml_node_t *item = node_at(r, items[i]);
    char item_what[sizeof key + 32];
    snprintf(item_what, sizeof item_what, "item %zu of %s", i + 1, key);
    const char *name;
    size_t length;
    if ((st = read_name(r, item, item_what, &name, &length)) != MSCR_OK) goto done;
    for (size_t j = 0; j < i; j++) {
      const yaml_node_t *earlier = node_at(r, items[j]);
      if (earlier->data.scalar.length == length && memcmp(scalar_text(earlier), name, length) == 0) {
        st = fail(r, item, MSCR_EFORMAT, "%s names the source '%.*s' twice", key, SHOWN(length), name);
        goto done;
      }
    }
    const entry *src = mapping_find(&m, name, length);
    if (!src || (length == strlen("Source_List") && memcmp(name, "Source_List", length) == 0)) {
      st = fail(r, item, MSCR_EFORMAT, "%s names the source '%.*s', which has no block in the coil", key,
                SHOWN(length), name);
      goto done;
    }
    out->n_sources = i + 1;
    if ((st = read_source(r, out->name, src, &out->sources[i])) != MSCR_OK) goto done;
  }
done:
  mapping_free(&m);
  return st;
}

static mscr_status read_workspace(const reader *r, const mapping *top, mscr_system *s)
{
  const entry *w = mapping_get(top, "Workspace_Dimensions");
  if (!w) return fail(r, NULL, MSCR_EFORMAT, "the key Workspace_Dimensions is missing");
  yaml_node_item_t *rows;
  size_t n;
  mscr_status st = read_sequence(r, w->value, "Workspace_Dimensions", &rows, &n);
  if (st != MSCR_OK) return st;
  if (n != 3)
    return fail(r, w->value, MSCR_EFORMAT,
                "Workspace_Dimensions must be three [min, max] pairs, for x, y and z (got %zu items)", n);
  static const char axis[3] = {'x', 'y', 'z'};
  for (int i = 0; i < 3; i++) {
    char what[64];
    snprintf(what, sizeof what, "the %c range of Workspace_Dimensions", axis[i]);
    double pair[2];
    const yaml_node_t *row = node_at(r, rows[i]);
    if ((st = read_numbers(r, row, what, 2, pair)) != MSCR_OK) return st;
    if (!(pair[0] <= pair[1]))
      return fail(r, row, MSCR_EFORMAT, "%s has its minimum %g m above its maximum %g m", what, pair[0], pair[1]);
    s->workspace_lo[i] = pair[0];
    s->workspace_hi[i] = pair[1];
  }
  return MSCR_OK;
}

static mscr_status read_calibration(const reader *r, mscr_system *s)
{
  yaml_node_t *root = yaml_document_get_root_node(r->doc);
  if (!root) return fail(r, NULL, MSCR_EFORMAT, "the file is empty: not a calibration");
  mapping top;
  mscr_status st = mapping_read(r, root, "the calibration", &top);
  if (st != MSCR_OK) return st;
  const entry *name = mapping_get(&top, "System_Name");
  const entry *list = mapping_get(&top, "Coil_List");
  const char *text;
  size_t length;
  yaml_node_item_t *items;
  size_t n = 0;
  if (!name) {
    st = fail(r, NULL, MSCR_EFORMAT, "the key System_Name is missing");
    goto done;
  }
  if ((st = read_name(r, name->value, "System_Name", &text, &length)) != MSCR_OK) goto done;
  if (!(s->name = copy_name(text, length))) {
    st = fail(r, name->value, MSCR_ENOMEM, "out of memory reading System_Name");
    goto done;
  }
  if (!list) {
    st = fail(r, NULL, MSCR_EFORMAT, "the key Coil_List is missing");
    goto done;
  }
  if ((st = read_sequence(r, list->value, "Coil_List", &items, &n)) != MSCR_OK) goto done;
  if (n > SYSTEM_COIL_LIST_MAX) {
    st = fail(r, list->value, MSCR_EFORMAT, "Coil_List names %zu coils, more than %d", n, SYSTEM_COIL_LIST_MAX);
    goto done;
  }
  size_t n_offsets = 0;
  for (size_t i = 0; i < n; i++) {
    char what[48];
    snprintf(what, sizeof what, "item %zu of Coil_List", i + 1);
    const yaml_node_t *item = node_at(r, items[i]);
    if ((st = read_name(r, item, what, &text, &length)) != MSCR_OK) goto done;
    for (size_t j = 0; j < i; j++) {
      const yaml_node_t *earlier = node_at(r, items[j]);
      if (earlier->data.scalar.length == length && memcmp(scalar_text(earlier), text, length) == 0) {
        st = fail(r, item, MSCR_EFORMAT, "Coil_List names the coil '%.*s' twice", SHOWN(length), text);
        goto done;
      }
    }
    /* The format's reader looks for "Offset" anywhere in the name (a scalar of libyaml ends with a NUL, and
     * read_name saw no other: a NUL is a control character). */
    n_offsets += strstr(text, "Offset") != NULL;
  }
  const size_t n_coils = n - n_offsets;
  if (n_coils == 0) {
    st = fail(r, list->value, MSCR_EFORMAT, "Coil_List names no coil%s", n_offsets ? " (only offsets)" : "");
    goto done;
  }
  if (n_coils > MSCR_SYSTEM_COILS_MAX) {
    st = fail(r, list->value, MSCR_EFORMAT, "Coil_List names %zu coils, more than %d", n_coils, MSCR_SYSTEM_COILS_MAX);
    goto done;
  }
  s->coils = calloc(n_coils, sizeof *s->coils);
  s->offsets = n_offsets ? calloc(n_offsets, sizeof *s->offsets) : NULL;
  if (!s->coils || (n_offsets && !s->offsets)) {
    st = fail(r, list->value, MSCR_ENOMEM, "out of memory reading Coil_List");
    goto done;
  }
  for (size_t i = 0; i < n; i++) {
    const yaml_node_t *item = node_at(r, items[i]);
    text = scalar_text(item);
    length = item->data.scalar.length;
    const entry *block = mapping_find(&top, text, length);
    static const char *const reserved[] = {"System_Name", "Coil_List", "Workspace_Dimensions"};
    int is_reserved = 0;
    for (size_t k = 0; k < 3; k++) is_reserved |= length == strlen(reserved[k]) && !memcmp(text, reserved[k], length);
    if (!block || is_reserved) {
      st = fail(r, item, MSCR_EFORMAT, "Coil_List names the coil '%.*s', which has no block in the file", SHOWN(length),
                text);
      goto done;
    }
    /* text is a scalar of the document, NUL-terminated by libyaml, without an inner NUL. */
    mscr_system_coil *c = strstr(text, "Offset") ? &s->offsets[s->n_offsets++] : &s->coils[s->n_coils++];
    if ((st = read_coil(r, block, c)) != MSCR_OK) goto done;
  }
  st = read_workspace(r, &top, s);
done:
  mapping_free(&top);
  return st;
}

/* ---------------------------------------------------------------------------------------------------------------- */
/* The limits */

static mscr_status read_limits(const reader *r, mscr_system *s)
{
  yaml_node_t *root = yaml_document_get_root_node(r->doc);
  if (!root) return fail(r, NULL, MSCR_EFORMAT, "the file is empty: not a limits file");
  mapping m;
  mscr_status st = mapping_read(r, root, "the limits file", &m);
  if (st != MSCR_OK) return st;
  static const char *const known[] = {"max_currents", "coil_resistances", "max_power", "system_name",
                                      "num_electromagnets"};
  for (size_t i = 0; i < m.n; i++) {
    int found = 0;
    for (size_t k = 0; k < sizeof known / sizeof known[0]; k++)
      found |= m.items[i].length == strlen(known[k]) && memcmp(m.items[i].key, known[k], m.items[i].length) == 0;
    if (!found) {
      st = fail(r, m.items[i].key_node, MSCR_EFORMAT, "unknown key '%.*s' in the limits file",
                SHOWN(m.items[i].length), m.items[i].key);
      goto done;
    }
  }
  const size_t n = s->n_coils;
  const entry *count = mapping_get(&m, "num_electromagnets");
  if (count) {
    double c;
    if ((st = read_number(r, count->value, "num_electromagnets", &c)) != MSCR_OK) goto done;
    if (c != (double)n) {
      st = fail(r, count->value, MSCR_EFORMAT, "num_electromagnets is %g, but the calibration has %zu coils", c, n);
      goto done;
    }
  }
  const entry *name = mapping_get(&m, "system_name");
  const char *text;
  size_t length;
  if (name && (st = read_name(r, name->value, "system_name", &text, &length)) != MSCR_OK) goto done;
  const entry *currents = mapping_get(&m, "max_currents");
  if (!currents) {
    st = fail(r, NULL, MSCR_EFORMAT, "the key max_currents is missing");
    goto done;
  }
  yaml_node_item_t *items;
  size_t got;
  if ((st = read_sequence(r, currents->value, "max_currents", &items, &got)) != MSCR_OK) goto done;
  if (got != n) {
    st = fail(r, currents->value, MSCR_EFORMAT, "max_currents has %zu values, but the calibration has %zu coils", got,
              n);
    goto done;
  }
  if ((st = read_numbers(r, currents->value, "max_currents", n, s->max_current)) != MSCR_OK) goto done;
  for (size_t k = 0; k < n; k++)
    if (!(s->max_current[k] > 0.0)) {
      st = fail(r, node_at(r, items[k]), MSCR_EFORMAT,
                "item %zu of max_currents (coil '%s') must be positive (got %g A)", k + 1, s->coils[k].name,
                s->max_current[k]);
      goto done;
    }
  const entry *resistances = mapping_get(&m, "coil_resistances");
  if (resistances) {
    if ((st = read_sequence(r, resistances->value, "coil_resistances", &items, &got)) != MSCR_OK) goto done;
    if (got != n) {
      st = fail(r, resistances->value, MSCR_EFORMAT,
                "coil_resistances has %zu values, but the calibration has %zu coils", got, n);
      goto done;
    }
    if ((st = read_numbers(r, resistances->value, "coil_resistances", n, s->resistance)) != MSCR_OK) goto done;
    for (size_t k = 0; k < n; k++)
      if (!(s->resistance[k] > 0.0)) {
        st = fail(r, node_at(r, items[k]), MSCR_EFORMAT,
                  "item %zu of coil_resistances (coil '%s') must be positive (got %g ohm)", k + 1, s->coils[k].name,
                  s->resistance[k]);
        goto done;
      }
    s->has_resistances = 1;
  }
  const entry *power = mapping_get(&m, "max_power");
  if (power) {
    if ((st = read_number(r, power->value, "max_power", &s->max_power)) != MSCR_OK) goto done;
    if (!(s->max_power > 0.0)) {
      st = fail(r, power->value, MSCR_EFORMAT, "max_power must be positive (got %g W)", s->max_power);
      goto done;
    }
    if (!resistances) {
      st = fail(r, power->value, MSCR_EFORMAT, "max_power needs coil_resistances, which are missing");
      goto done;
    }
  }
  s->has_limits = 1;
done:
  mapping_free(&m);
  return st;
}

/* ---------------------------------------------------------------------------------------------------------------- */
/* Documents */

/* Parse the text as one YAML document and read it with fn. */
static mscr_status read_document(const char *text, size_t size, const char *file,
                                 mscr_status (*fn)(const reader *, mscr_system *), mscr_system *s, char *why,
                                 size_t why_size)
{
  yaml_parser_t parser;
  yaml_document_t doc;
  reader r = {file, &doc, why, why_size};
  if (!yaml_parser_initialize(&parser)) return fail(&r, NULL, MSCR_ENOMEM, "out of memory reading the file");
  yaml_parser_set_input_string(&parser, (const unsigned char *)text, size);
  mscr_status st = MSCR_OK;
  if (!yaml_parser_load(&parser, &doc)) {
    if (parser.error == YAML_MEMORY_ERROR)
      st = fail(&r, NULL, MSCR_ENOMEM, "out of memory reading the file");
    else if (why && why_size > 0)
      snprintf(why, why_size, "%s:%zu: not YAML: %s%s%s", file, (size_t)parser.problem_mark.line + 1,
               parser.problem ? parser.problem : "malformed text", parser.context ? " " : "",
               parser.context ? parser.context : "");
    if (st == MSCR_OK) st = MSCR_EFORMAT;
    yaml_parser_delete(&parser);
    return st;
  }
  st = fn(&r, s);
  yaml_document_delete(&doc);
  if (st == MSCR_OK) {
    /* A second document would be silently ignored by a reader that takes the first. */
    yaml_document_t next;
    if (!yaml_parser_load(&parser, &next)) {
      st = MSCR_EFORMAT;
      if (why && why_size > 0)
        snprintf(why, why_size, "%s:%zu: not YAML after the first document: %s", file,
                 (size_t)parser.problem_mark.line + 1, parser.problem ? parser.problem : "malformed text");
    } else {
      yaml_node_t *root = yaml_document_get_root_node(&next);
      if (root) st = fail(&r, NULL, MSCR_EFORMAT, "the file holds more than one YAML document");
      yaml_document_delete(&next);
    }
  }
  yaml_parser_delete(&parser);
  return st;
}

mscr_status mscr_system_parse(const char *calibration, size_t calibration_size, const char *calibration_name,
                              const char *limits, size_t limits_size, const char *limits_name, mscr_system **out,
                              char *why, size_t why_size)
{
  if (!out) return mscr_why(MSCR_EINVAL, why, why_size, "no place for the system given");
  *out = NULL;
  if (!calibration) return mscr_why(MSCR_EINVAL, why, why_size, "no calibration given");
  if (!calibration_name) calibration_name = "calibration";
  if (!limits_name) limits_name = "limits";
  mscr_system *s = mscr_system_new();
  if (!s) return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory reading %s", calibration_name);
  mscr_status st = read_document(calibration, calibration_size, calibration_name, read_calibration, s, why, why_size);
  if (st == MSCR_OK && limits) st = read_document(limits, limits_size, limits_name, read_limits, s, why, why_size);
  if (st != MSCR_OK) {
    mscr_system_free(s);
    /* Names quoted from the file may hold line breaks or other controls: the sentence stays one line. */
    if (why)
      for (char *c = why; why_size > 0 && *c; c++)
        if ((unsigned char)*c < 0x20 || *c == 0x7f) *c = ' ';
    return st;
  }
  *out = s;
  return MSCR_OK;
}

/* The whole file at path, NUL-terminated, refused when larger than SYSTEM_FILE_MAX_BYTES. */
static mscr_status read_file(const char *path, char **text, size_t *size, char *why, size_t why_size)
{
  return mscr_file_read_text(path, SYSTEM_FILE_MAX_BYTES, "calibration or limits file", text, size, why, why_size);
}

mscr_status mscr_system_load(const char *calibration_path, const char *limits_path, mscr_system **out, char *why,
                             size_t why_size)
{
  if (!out) return mscr_why(MSCR_EINVAL, why, why_size, "no place for the system given");
  *out = NULL;
  if (!calibration_path) return mscr_why(MSCR_EINVAL, why, why_size, "no calibration file given");
  char *calibration = NULL, *limits = NULL;
  size_t calibration_size = 0, limits_size = 0;
  mscr_status st = read_file(calibration_path, &calibration, &calibration_size, why, why_size);
  if (st == MSCR_OK && limits_path) st = read_file(limits_path, &limits, &limits_size, why, why_size);
  if (st == MSCR_OK)
    st = mscr_system_parse(calibration, calibration_size, calibration_path, limits, limits_size, limits_path, out, why,
                           why_size);
  free(calibration);
  free(limits);
  return st;
}
