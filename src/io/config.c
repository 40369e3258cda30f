/* INI configs with a schema (see saren/config.h). Parsing of the INI syntax is
 * inih's (Debian libinih); this file maps entries onto the schema and checks
 * them. A reader wrapper counts lines so every message names file:line. */
#include "saren/config.h"

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct load_ctx {
  const saren_key *keys;
  int nkeys;
  const char *path;
  FILE *fp;
  int line;          /* line most recently read */
  int overlong;      /* a line exceeded the reader's buffer */
  int *given;        /* per key: line where it was given (0: not given) */
  int last_key;      /* key of the previous entry (for list continuation) */
  int err_line;      /* line of the first error found by on_entry */
  saren_error *err;
  saren_status status;
} load_ctx;

static int find_key(const saren_key *keys, int nkeys, const char *name) {
  for (int i = 0; i < nkeys; i++)
    if (strcmp(keys[i].name, name) == 0) return i;
  return -1;
}

static const char *skip_ws(const char *s) {
  while (*s && isspace((unsigned char)*s)) s++;
  return s;
}

static saren_status parse_double(const char *v, double *out) {
  char *end;
  errno = 0;
  double x = strtod(v, &end);
  if (end == v || *skip_ws(end) != '\0') return SAREN_EINVAL;
  if (errno == ERANGE && fabs(x) > 1.0) return SAREN_ERANGE;
  *out = x;
  return SAREN_OK;
}

static int choice_index(const char *choices, const char *v) {
  int idx = 0;
  size_t len = strlen(v);
  const char *p = choices;
  while (*p) {
    const char *bar = strchr(p, '|');
    size_t n = bar ? (size_t)(bar - p) : strlen(p);
    if (n == len && strncmp(p, v, n) == 0) return idx;
    idx++;
    if (!bar) break;
    p = bar + 1;
  }
  return -1;
}

/* Set one key from text. `where` is "file:line" or "override 'k=v'". */
static saren_status set_value(const saren_key *k, const char *value, int append,
                              const char *where, saren_error *err) {
  const char *v = skip_ws(value);
  switch (k->type) {
  case SAREN_KEY_DOUBLE: {
    double x;
    if (parse_double(v, &x) != SAREN_OK || !isfinite(x))
      return saren_fail(err, SAREN_EINVAL, "%s: key '%s': '%s' is not a finite number", where, k->name, v);
    if (x < k->min || x > k->max)
      return saren_fail(err, SAREN_EINVAL, "%s: key '%s': %g is outside the allowed range [%g, %g]%s%s",
                        where, k->name, x, k->min, k->max, k->unit && *k->unit ? " " : "",
                        k->unit ? k->unit : "");
    *(double *)k->target = x;
    return SAREN_OK;
  }
  case SAREN_KEY_INT: {
    char *end;
    errno = 0;
    long x = strtol(v, &end, 10);
    if (end == v || *skip_ws(end) != '\0' || errno == ERANGE)
      return saren_fail(err, SAREN_EINVAL, "%s: key '%s': '%s' is not an integer", where, k->name, v);
    if ((double)x < k->min || (double)x > k->max)
      return saren_fail(err, SAREN_EINVAL, "%s: key '%s': %ld is outside the allowed range [%g, %g]",
                        where, k->name, x, k->min, k->max);
    *(int *)k->target = (int)x;
    return SAREN_OK;
  }
  case SAREN_KEY_BOOL: {
    static const char *yes[] = {"true", "yes", "on", "1"}, *no[] = {"false", "no", "off", "0"};
    for (int i = 0; i < 4; i++) {
      if (strcmp(v, yes[i]) == 0) { *(int *)k->target = 1; return SAREN_OK; }
      if (strcmp(v, no[i]) == 0) { *(int *)k->target = 0; return SAREN_OK; }
    }
    return saren_fail(err, SAREN_EINVAL, "%s: key '%s': '%s' is not true/false", where, k->name, v);
  }
  case SAREN_KEY_STRING:
    if (strlen(v) >= SAREN_STR_MAX)
      return saren_fail(err, SAREN_EINVAL, "%s: key '%s': value longer than %d characters", where, k->name,
                        SAREN_STR_MAX - 1);
    strcpy((char *)k->target, v);
    return SAREN_OK;
  case SAREN_KEY_ENUM: {
    int idx = choice_index(k->choices, v);
    if (idx < 0)
      return saren_fail(err, SAREN_EINVAL, "%s: key '%s': '%s' is not one of %s", where, k->name, v, k->choices);
    *(int *)k->target = idx;
    return SAREN_OK;
  }
  case SAREN_KEY_LIST: {
    saren_list *l = (saren_list *)k->target;
    saren_list tmp = append ? *l : (saren_list){0};
    char buf[4096];
    if (strlen(v) >= sizeof buf)
      return saren_fail(err, SAREN_EINVAL, "%s: key '%s': list too long", where, k->name);
    strcpy(buf, v);
    for (char *tok = strtok(buf, " \t,;"); tok; tok = strtok(NULL, " \t,;")) {
      double x;
      if (tmp.n >= SAREN_LIST_MAX)
        return saren_fail(err, SAREN_EINVAL, "%s: key '%s': more than %d entries", where, k->name, SAREN_LIST_MAX);
      if (parse_double(tok, &x) != SAREN_OK || !isfinite(x))
        return saren_fail(err, SAREN_EINVAL, "%s: key '%s': entry '%s' is not a finite number", where, k->name, tok);
      if (x < k->min || x > k->max)
        return saren_fail(err, SAREN_EINVAL, "%s: key '%s': entry %g is outside the allowed range [%g, %g]",
                          where, k->name, x, k->min, k->max);
      tmp.v[tmp.n++] = x;
    }
    if (tmp.n == 0)
      return saren_fail(err, SAREN_EINVAL, "%s: key '%s': empty list", where, k->name);
    *l = tmp;
    return SAREN_OK;
  }
  }
  return saren_fail(err, SAREN_EINVAL, "%s: key '%s': unsupported type", where, k->name);
}

/* inih reader: fgets that counts lines and notices overlong ones. */
static char *counting_reader(char *str, int num, void *stream) {
  load_ctx *c = (load_ctx *)stream;
  char *r = fgets(str, num, c->fp);
  if (!r) return NULL;
  size_t n = strlen(r);
  if (n > 0 && r[n - 1] == '\n') {
    c->line++;
  } else if (!feof(c->fp)) {
    c->overlong = c->line + 1; /* the rest of this line follows */
    int ch;
    while ((ch = fgetc(c->fp)) != EOF && ch != '\n') {}
    c->line++;
  } else {
    c->line++;
  }
  return r;
}

static int on_entry(void *user, const char *section, const char *name, const char *value) {
  load_ctx *c = (load_ctx *)user;
  if (c->status != SAREN_OK) return 1; /* keep the first error */
  char where[SAREN_STR_MAX + 32];
  snprintf(where, sizeof where, "%s:%d", c->path, c->line);
  if (c->overlong) {
    c->status = saren_fail(c->err, SAREN_EINVAL, "%s:%d: line too long (continue a list on indented lines)",
                           c->path, c->overlong);
    return 1;
  }
  char full[2 * SAREN_STR_MAX];
  snprintf(full, sizeof full, "%s.%s", section, name);
  if (!*section) {
    c->status = saren_fail(c->err, SAREN_EINVAL, "%s: key '%s' is outside any [section]", where, name);
    c->err_line = c->line;
    return 1;
  }
  int i = find_key(c->keys, c->nkeys, full);
  if (i < 0) {
    c->status = saren_fail(c->err, SAREN_EINVAL, "%s: unknown key '%s' (see --help for the keys)", where, full);
    c->err_line = c->line;
    return 1;
  }
  int append = 0;
  if (c->given[i]) {
    /* inih passes an indented continuation line as a repeat of the same key. */
    if (c->keys[i].type == SAREN_KEY_LIST && c->last_key == i) {
      append = 1;
    } else {
      c->status = saren_fail(c->err, SAREN_EINVAL, "%s: key '%s' given twice (first on line %d)", where, full,
                             c->given[i]);
      c->err_line = c->line;
    return 1;
    }
  }
  c->status = set_value(&c->keys[i], value, append, where, c->err);
  if (c->status != SAREN_OK) c->err_line = c->line;
  if (!append) c->given[i] = c->line;
  c->last_key = i;
  return 1;
}

saren_status saren_config_set(const saren_key *keys, int nkeys, const char *name, const char *value,
                              const char *where, saren_error *err) {
  int i = find_key(keys, nkeys, name);
  if (i < 0) return saren_fail(err, SAREN_EINVAL, "%s: unknown key '%s' (see --help for the keys)", where, name);
  return set_value(&keys[i], value, 0, where, err);
}

saren_status saren_config_load(const saren_key *keys, int nkeys, const char *path, int noverrides,
                               char *const *overrides, saren_error *err) {
  int *given = calloc((size_t)nkeys + 1, sizeof *given);
  if (!given) return saren_fail(err, SAREN_ENOMEM, "out of memory reading config");
  saren_status st = SAREN_OK;
  if (path) {
    load_ctx c = {keys, nkeys, path, NULL, 0, 0, given, -1, 0, err, SAREN_OK};
    c.fp = fopen(path, "r");
    if (!c.fp) {
      st = saren_fail(err, SAREN_EIO, "%s: cannot open config file: %s", path, strerror(errno));
      goto done;
    }
    int rc = ini_parse_stream(counting_reader, &c, on_entry, &c);
    fclose(c.fp);
    if (rc > 0 && (c.status == SAREN_OK || rc < c.err_line)) {
      st = saren_fail(err, SAREN_EINVAL, "%s:%d: malformed line (expected [section] or key = value)", path, rc);
      goto done;
    }
    if (c.status != SAREN_OK) { st = c.status; goto done; }
    if (c.overlong) {
      st = saren_fail(err, SAREN_EINVAL, "%s:%d: line too long (continue a list on indented lines)", path, c.overlong);
      goto done;
    }
    if (rc > 0) {
      st = saren_fail(err, SAREN_EINVAL, "%s:%d: malformed line (expected [section] or key = value)", path, rc);
      goto done;
    }
    if (rc < 0) { st = saren_fail(err, SAREN_EIO, "%s: cannot read config file", path); goto done; }
    for (int i = 0; i < nkeys; i++)
      if (keys[i].required && !given[i]) {
        st = saren_fail(err, SAREN_EINVAL, "%s: required key '%s' is missing (%s)", path, keys[i].name,
                        keys[i].help ? keys[i].help : "");
        goto done;
      }
  } else {
    for (int i = 0; i < nkeys; i++)
      if (keys[i].required) {
        st = saren_fail(err, SAREN_EINVAL, "no config file given, and key '%s' has no default", keys[i].name);
        goto done;
      }
  }
  for (int o = 0; o < noverrides; o++) {
    const char *eq = strchr(overrides[o], '=');
    char where[SAREN_STR_MAX + 32];
    snprintf(where, sizeof where, "override '%.*s'", SAREN_STR_MAX, overrides[o]);
    if (!eq || eq == overrides[o]) {
      st = saren_fail(err, SAREN_EINVAL, "%s: expected section.key=value", where);
      goto done;
    }
    char name[SAREN_STR_MAX];
    size_t n = (size_t)(eq - overrides[o]);
    if (n >= sizeof name) { st = saren_fail(err, SAREN_EINVAL, "%s: key name too long", where); goto done; }
    memcpy(name, overrides[o], n);
    name[n] = '\0';
    st = saren_config_set(keys, nkeys, name, eq + 1, where, err);
    if (st != SAREN_OK) goto done;
  }
done:
  free(given);
  return st;
}

static void format_value(const saren_key *k, char *buf, size_t len) {
  switch (k->type) {
  case SAREN_KEY_DOUBLE: snprintf(buf, len, "%.12g", *(double *)k->target); break;
  case SAREN_KEY_INT: snprintf(buf, len, "%d", *(int *)k->target); break;
  case SAREN_KEY_BOOL: snprintf(buf, len, "%s", *(int *)k->target ? "true" : "false"); break;
  case SAREN_KEY_STRING: snprintf(buf, len, "%s", (const char *)k->target); break;
  case SAREN_KEY_ENUM: {
    int idx = *(int *)k->target, i = 0;
    const char *p = k->choices;
    while (i < idx && p && (p = strchr(p, '|'))) { p++; i++; }
    size_t n = p ? strcspn(p, "|") : 0;
    snprintf(buf, len, "%.*s", (int)n, p ? p : "");
    break;
  }
  case SAREN_KEY_LIST: {
    const saren_list *l = (const saren_list *)k->target;
    size_t off = 0;
    buf[0] = '\0';
    for (int i = 0; i < l->n && off + 24 < len; i++)
      off += (size_t)snprintf(buf + off, len - off, i ? " %.10g" : "%.10g", l->v[i]);
    break;
  }
  }
}

void saren_config_print_help(const saren_key *keys, int nkeys, void *file) {
  FILE *f = (FILE *)file;
  char val[1024];
  for (int i = 0; i < nkeys; i++) {
    const saren_key *k = &keys[i];
    format_value(k, val, sizeof val);
    fprintf(f, "  %-28s %s%s%s", k->name, k->required ? "(required)" : "= ", k->required ? "" : val,
            k->unit && *k->unit ? " " : "");
    if (k->unit && *k->unit) fprintf(f, "[%s]", k->unit);
    if (k->type == SAREN_KEY_ENUM) fprintf(f, " {%s}", k->choices);
    fprintf(f, "\n      %s\n", k->help ? k->help : "");
  }
}

char *saren_config_dump(const saren_key *keys, int nkeys) {
  size_t cap = 4096, off = 0;
  char *out = malloc(cap), val[1024];
  if (!out) return NULL;
  out[0] = '\0';
  for (int i = 0; i < nkeys; i++) {
    format_value(&keys[i], val, sizeof val);
    size_t need = strlen(keys[i].name) + strlen(val) + 8;
    if (off + need >= cap) {
      cap = 2 * cap + need;
      char *p = realloc(out, cap);
      if (!p) { free(out); return NULL; }
      out = p;
    }
    off += (size_t)snprintf(out + off, cap - off, "%s = %s\n", keys[i].name, val);
  }
  return out;
}
