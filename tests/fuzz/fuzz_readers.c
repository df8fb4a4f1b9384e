/* The fuzz target of the problem-file and vehicle-file readers (docs/robustness.md):
 * the same function for libFuzzer (fuzz_main.c) and the replay driver (fuzz_replay.c). */
#include "fuzz_readers.h"

#include "railopt/model.h"
#include "railopt/problem.h"
#include "railopt/vehicle.h"
#include "railopt/wagon2.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static char root[512];   /* scratch folder */
static char input[600];  /* root/problems/input.ini, the file every reader reads */
static long accepted[3]; /* inputs each reader accepted (fz_accepted) */

static int copy_file(const char *from, const char *to)
{
  FILE *in = fopen(from, "rb"), *out = in ? fopen(to, "wb") : NULL;
  char buf[4096];
  size_t n;
  while (out && (n = fread(buf, 1, sizeof buf, in)) > 0) fwrite(buf, 1, n, out);
  int ok = in && out && !ferror(in);
  if (in) fclose(in);
  if (out && fclose(out) != 0) ok = 0;
  return ok ? 0 : 1;
}

/* The vehicle files of the source tree into root/vehicles (those the corpus names). */
static int copy_vehicles(const char *src_root)
{
  char from[1024], to[1024];
  snprintf(from, sizeof from, "%s/problems/vehicles", src_root);
  DIR *d = opendir(from);
  if (!d) return 1;
  int bad = 0;
  for (struct dirent *e; (e = readdir(d));) {
    if (!strstr(e->d_name, ".ini")) continue;
    snprintf(from, sizeof from, "%s/problems/vehicles/%s", src_root, e->d_name);
    snprintf(to, sizeof to, "%s/vehicles/%s", root, e->d_name);
    bad |= copy_file(from, to);
  }
  closedir(d);
  return bad;
}

int fz_init(const char *src_root)
{
  const char *tmp = getenv("TMPDIR");
  snprintf(root, sizeof root, "%s/railopt-fuzz-XXXXXX", tmp && *tmp ? tmp : "/tmp");
  if (!mkdtemp(root)) return 1;
  char sub[600];
  snprintf(sub, sizeof sub, "%s/problems", root);
  if (mkdir(sub, 0700) != 0) return 1;
  snprintf(sub, sizeof sub, "%s/vehicles", root);
  if (mkdir(sub, 0700) != 0) return 1;
  snprintf(input, sizeof input, "%s/problems/input.ini", root);
  return copy_vehicles(src_root ? src_root : ".");
}

static int write_input(const uint8_t *data, size_t size)
{
  FILE *fp = fopen(input, "wb");
  if (!fp) return 1;
  int ok = fwrite(data, 1, size, fp) == size;
  return (fclose(fp) == 0 && ok) ? 0 : 1;
}

/* A reader's contract on any input: bad input or an I/O error (a file it names),
 * never another status; a failure names a file of the scratch folder. */
static int check(const char *reader, ro_status st, const ro_error *err)
{
  if (st == RO_OK) return 0;
  const char *why = NULL;
  if (st != RO_ERR_INPUT && st != RO_ERR_IO) why = "status other than bad input or I/O";
  else if (!memchr(err->msg, '\0', sizeof err->msg)) why = "message not terminated";
  else if (!strstr(err->msg, root)) why = "message names no file";
  if (!why) return 0;
  fprintf(stderr, "fuzz: %s: %s (status %d): %.*s\n", reader, why, (int)st,
          (int)sizeof err->msg, err->msg);
  return 1;
}

/* The vehicle-file reader, then the model built from what it accepted.  tables = 0 (an
 * input that mentions `profile`): every key is validated but the profile contact tables
 * are not built (ro_vehicle_spec_load_checks; about 1 s each, docs/contact.md 8.2), and
 * so no model either: it would cost the replay its time budget (docs/robustness.md). */
static int run_vehicle(int tables)
{
  ro_error err;
  ro_vehicle_spec *s = NULL;
  ro_status st = tables ? ro_vehicle_spec_load(input, &s, &err)
                        : ro_vehicle_spec_load_checks(input, &s, &err);
  int bad = check("vehicle file", st, &err) | ((st == RO_OK) != (s != NULL));
  accepted[1] += st == RO_OK;
  if (st == RO_OK && tables) {
    ro_model *m = NULL;
    st = ro_vehicle_create(s, 20.0, &m, &err);
    if ((st == RO_OK) != (m != NULL) || (st != RO_OK && !err.msg[0]) ||
        (st != RO_OK && st != RO_ERR_INPUT && st != RO_ERR_NUMERIC)) {
      fprintf(stderr, "fuzz: vehicle model: status %d with model %p: %s\n", (int)st,
              (void *)m, err.msg);
      bad = 1;
    }
    ro_model_free(m);
  }
  ro_vehicle_spec_free(s);
  return bad;
}

/* 1 if word occurs in data[0..size) (memmem is not POSIX). */
static int mentions(const uint8_t *data, size_t size, const char *word)
{
  size_t n = strlen(word);
  for (size_t i = 0; i + n <= size; i++)
    if (memcmp(data + i, word, n) == 0) return 1;
  return 0;
}

int fz_one(const uint8_t *data, size_t size)
{
  if (write_input(data, size) != 0) return 1;
  ro_problem p;
  ro_error err;
  ro_status st = ro_problem_load(input, &p, &err);
  int bad = check("problem file", st, &err);
  accepted[0] += st == RO_OK;
  bad |= check("problem file (Ipopt files allowed)",
               ro_problem_load_flags(input, RO_LOAD_ALLOW_IPOPT_FILES, &p, &err), &err);
  bad |= run_vehicle(!mentions(data, size, "profile"));
  ro_wagon2_params w = ro_wagon2_params_default();
  st = ro_wagon2_params_load(input, &w, &err);
  bad |= check("wagon2 parameter file", st, &err);
  accepted[2] += st == RO_OK;
  return bad;
}

long fz_accepted(int reader) { return reader >= 0 && reader < 3 ? accepted[reader] : 0; }

void fz_cleanup(void)
{
  char path[1024];
  const char *const sub[] = {"problems", "vehicles"};
  for (int i = 0; i < 2; i++) {
    snprintf(path, sizeof path, "%s/%s", root, sub[i]);
    DIR *d = opendir(path);
    for (struct dirent *e; d && (e = readdir(d));) {
      if (e->d_name[0] == '.') continue;
      snprintf(path, sizeof path, "%s/%s/%s", root, sub[i], e->d_name);
      unlink(path);
    }
    if (d) closedir(d);
    snprintf(path, sizeof path, "%s/%s", root, sub[i]);
    rmdir(path);
  }
  rmdir(root);
}
