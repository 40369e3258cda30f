/* Config schema: values, ranges, unknown keys, file:line in messages, overrides. */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "saren/config.h"

static void write_file(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  fputs(text, f);
  fclose(f);
}

int main(void) {
  double vol = 0.0, g = 3.7;
  int count = 800, mode = 0;
  saren_list lst = {0};
  saren_key keys[] = {
      {"bridge.volume", SAREN_KEY_DOUBLE, &vol, 0, 1e-15, NULL, "m^3", "bridge volume", 0},
      {"world.gravity", SAREN_KEY_DOUBLE, &g, 0, 100, NULL, "m/s^2", "gravity", 0},
      {"grains.count", SAREN_KEY_INT, &count, 1, 1e6, NULL, "", "grains", 0},
      {"slope.model", SAREN_KEY_ENUM, &mode, 0, 0, "dem|table", "", "model", 0},
      {"water.column", SAREN_KEY_LIST, &lst, 0, 1000, NULL, "pr-um", "table", 0},
  };
  int nk = (int)(sizeof keys / sizeof keys[0]);
  saren_error err = {0};
  const char *p = "test_config_tmp.ini";

  write_file(p, "; comment\n[bridge]\nvolume = 2e-18\n[world]\ngravity = 9.8 ; inline\n[slope]\nmodel = table\n"
                "[water]\ncolumn = 1 2 3\n  4, 5\n");
  char *ov[] = {"grains.count=100"};
  CHECK(saren_config_load(keys, nk, p, 1, ov, &err) == SAREN_OK, "valid file loads (%s)", err.msg);
  CHECK(vol == 2e-18 && g == 9.8 && count == 100 && mode == 1, "values set from file and override");
  CHECK(lst.n == 5 && lst.v[4] == 5.0, "list with continuation line has 5 entries (%d)", lst.n);

  write_file(p, "[bridge]\nvolume = -1\n");
  CHECK(saren_config_load(keys, nk, p, 0, NULL, &err) == SAREN_EINVAL && strstr(err.msg, "test_config_tmp.ini:2") &&
            strstr(err.msg, "bridge.volume"),
        "out of range names file:line and key: %s", err.msg);
  write_file(p, "[bridge]\nvolum = 1e-18\n");
  CHECK(saren_config_load(keys, nk, p, 0, NULL, &err) == SAREN_EINVAL && strstr(err.msg, "unknown key 'bridge.volum'"),
        "unknown key: %s", err.msg);
  write_file(p, "[bridge]\nvolume = nan\n");
  CHECK(saren_config_load(keys, nk, p, 0, NULL, &err) == SAREN_EINVAL && strstr(err.msg, "finite"), "NaN refused: %s",
        err.msg);
  write_file(p, "[bridge\nvolume = 1\n");
  CHECK(saren_config_load(keys, nk, p, 0, NULL, &err) == SAREN_EINVAL && strstr(err.msg, ":1:"),
        "malformed section refused: %s", err.msg);
  write_file(p, "[world]\ngravity = 3.7\ngravity = 9.8\n");
  CHECK(saren_config_load(keys, nk, p, 0, NULL, &err) == SAREN_EINVAL && strstr(err.msg, "twice"),
        "duplicate key refused: %s", err.msg);
  write_file(p, "[slope]\nmodel = fancy\n");
  CHECK(saren_config_load(keys, nk, p, 0, NULL, &err) == SAREN_EINVAL && strstr(err.msg, "dem|table"),
        "bad enum refused: %s", err.msg);
  char *bad[] = {"grains.count=12x"};
  CHECK(saren_config_load(keys, nk, NULL, 1, bad, &err) == SAREN_EINVAL && strstr(err.msg, "override 'grains.count=12x'"),
        "bad override names the override: %s", err.msg);
  CHECK(saren_config_load(keys, nk, "no/such/file.ini", 0, NULL, &err) == SAREN_EIO && strstr(err.msg, "no/such/file.ini"),
        "missing file: %s", err.msg);
  char *dump = saren_config_dump(keys, nk);
  CHECK(dump && strstr(dump, "slope.model = table"), "dump lists enum by name");
  free(dump);
  remove(p);
  return check_done();
}
