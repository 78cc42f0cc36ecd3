/* Prints a libconfig file's value tree in the JSON format of `raytracer parse --json`, using
 * the C library itself, for the differential tests in tests/config.rs. Usage:
 * libconfig_dump FILE. Exit 0 with the JSON on stdout, or 1 with "line: message" on stderr.
 * Includes resolve against the directory of FILE (config_set_include_dir). */

#include <libconfig.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void print_string(const char *s) {
  putchar('"');
  for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
    if (*p == '"' || *p == '\\') {
      printf("\\%c", *p);
    } else if (*p < 0x20 || *p == 0x7f) {
      printf("\\u%04x", *p);
    } else {
      putchar(*p);
    }
  }
  putchar('"');
}

static void print_setting(const config_setting_t *s) {
  const char *name = config_setting_name(s);
  int type = config_setting_type(s);
  static const char *names[] = {"none", "group", "int", "int64", "float",
                                "string", "bool", "array", "list"};
  printf("{\"name\":");
  if (name && config_setting_parent(s) &&
      config_setting_type(config_setting_parent(s)) == CONFIG_TYPE_GROUP) {
    print_string(name);
  } else {
    printf("null");
  }
  printf(",\"type\":\"%s\",\"line\":%u,", names[type], config_setting_source_line(s));
  switch (type) {
  case CONFIG_TYPE_GROUP:
  case CONFIG_TYPE_ARRAY:
  case CONFIG_TYPE_LIST: {
    printf("\"children\":[");
    int n = config_setting_length(s);
    for (int i = 0; i < n; i++) {
      if (i) putchar(',');
      print_setting(config_setting_get_elem(s, i));
    }
    putchar(']');
    break;
  }
  case CONFIG_TYPE_INT:
    printf("\"value\":%d", config_setting_get_int(s));
    break;
  case CONFIG_TYPE_INT64:
    printf("\"value\":%lld", config_setting_get_int64(s));
    break;
  case CONFIG_TYPE_FLOAT: {
    double f = config_setting_get_float(s);
    if (isfinite(f)) printf("\"value\":%.17g", f);
    else printf("\"value\":\"%s\"", isnan(f) ? "nan" : f > 0 ? "inf" : "-inf");
    break;
  }
  case CONFIG_TYPE_STRING:
    printf("\"value\":");
    print_string(config_setting_get_string(s));
    break;
  case CONFIG_TYPE_BOOL:
    printf("\"value\":%s", config_setting_get_bool(s) ? "true" : "false");
    break;
  default:
    printf("\"value\":null");
  }
  putchar('}');
}

int main(int argc, char **argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: libconfig_dump FILE\n");
    return 2;
  }
  char dir[4096];
  strncpy(dir, argv[1], sizeof dir - 1);
  dir[sizeof dir - 1] = 0;
  char *slash = strrchr(dir, '/');
  if (slash) *slash = 0; else strcpy(dir, ".");
  config_t cfg;
  config_init(&cfg);
  config_set_include_dir(&cfg, dir);
  if (!config_read_file(&cfg, argv[1])) {
    fprintf(stderr, "%d: %s\n", config_error_line(&cfg), config_error_text(&cfg));
    config_destroy(&cfg);
    return 1;
  }
  print_setting(config_root_setting(&cfg));
  putchar('\n');
  config_destroy(&cfg);
  return 0;
}
