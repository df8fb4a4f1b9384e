/* Replay and mutation driver of the reader fuzz target, built with the default compiler
 * (docs/robustness.md): every file of the corpus folders, then a fixed number of
 * deterministic mutations of them (byte and bit flips, truncations, inserted lines,
 * huge numbers, NUL bytes, deleted and repeated spans).
 *
 *   fuzz_replay [-n MUTATIONS] [-s SEED] CORPUS_DIR...
 *
 * Exit status 0 when every input kept the readers' contract (fz_one), 1 otherwise. */
#include "fuzz_readers.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define MAX_SEEDS 256
#define MAX_INPUT (1 << 16)

typedef struct buf {
  uint8_t *d;
  size_t n;
} buf;

static buf seeds[MAX_SEEDS];
static int nseeds;
static uint64_t rng = 0x9e3779b97f4a7c15u;

/* xorshift64*: the same sequence on every machine. */
static uint64_t next(void)
{
  rng ^= rng >> 12;
  rng ^= rng << 25;
  rng ^= rng >> 27;
  return rng * 0x2545f4914f6cdd1du;
}

static size_t below(size_t n) { return n ? (size_t)(next() % n) : 0; }

static int read_seed(const char *path)
{
  FILE *fp = fopen(path, "rb");
  if (!fp || nseeds == MAX_SEEDS) return fp ? (fclose(fp), 1) : 1;
  buf *b = &seeds[nseeds];
  b->d = malloc(MAX_INPUT);
  b->n = b->d ? fread(b->d, 1, MAX_INPUT, fp) : 0;
  fclose(fp);
  if (!b->d) return 1;
  nseeds++;
  return 0;
}

static int read_dir(const char *dir)
{
  DIR *d = opendir(dir);
  if (!d) return 1;
  char path[2048];
  int bad = 0;
  for (struct dirent *e; (e = readdir(d));) {
    if (e->d_name[0] == '.') continue;
    snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    bad |= read_seed(path);
  }
  closedir(d);
  return bad;
}

/* Text pieces the mutations insert: numbers at and past the limits of double and int,
 * syntax the INI reader must refuse, keys that name files. */
static const char *const pieces[] = {
    "1e308", "-1e308", "1e400", "-1e-400", "nan", "inf", "-inf", "0x1p1023",
    "99999999999999999999", "-2147483649", "2147483648", "0", "-0", "1/R", "1/0",
    "\n[vehicle]\n", "\n[body car]\n", "\n[route]\n", "\n[boundary]\n", "\n[", "]\n",
    "\n = \n", "\nfile = ../vehicles/coach4-soft.ini\n", "\nparameters = input.ini\n",
    "\nfile = input.ini\n", "\noption_file = /dev/null\n", "\nfile = /dev/zero\n",
    "\n  continued\n", "\r\n", ";", "#", "=", ",", " ", "\t", "e", "..", "%s%n",
};

static void insert(buf *b, size_t at, const void *s, size_t len)
{
  if (b->n + len > MAX_INPUT) len = MAX_INPUT - b->n;
  memmove(b->d + at + len, b->d + at, b->n - at);
  memcpy(b->d + at, s, len);
  b->n += len;
}

static void mutate_once(buf *b)
{
  size_t at = below(b->n + 1);
  switch (next() % 9) {
  case 0: if (b->n) b->d[below(b->n)] ^= (uint8_t)(1u << below(8)); break;
  case 1: if (b->n) b->d[below(b->n)] = (uint8_t)next(); break;
  case 2: b->n = at; break;                                  /* truncate */
  case 3: insert(b, at, "", 1); break;                       /* a NUL byte */
  case 4: {                                                  /* delete a span */
    size_t len = below(b->n - at + 1) % 64;
    memmove(b->d + at, b->d + at + len, b->n - at - len);
    b->n -= len;
    break;
  }
  case 5: {                                                  /* repeat a span */
    size_t len = below(b->n - at + 1) % 256;
    uint8_t tmp[256];
    memcpy(tmp, b->d + at, len);
    insert(b, at, tmp, len);
    break;
  }
  case 6: {                                                  /* an over-long line */
    static char line[5000];
    memset(line, 'x', sizeof line);
    insert(b, at, line, 4000 + below(sizeof line - 4000));
    break;
  }
  default: {                                                 /* a piece of text */
    const char *s = pieces[below(sizeof pieces / sizeof pieces[0])];
    insert(b, at, s, strlen(s));
    break;
  }
  }
}

static int run_mutations(long count, uint8_t *work)
{
  int bad = 0;
  for (long k = 0; k < count; k++) {
    const buf *s = &seeds[k % nseeds];
    buf b = {work, s->n};
    memcpy(work, s->d, s->n);
    for (int m = 1 + (int)below(4); m > 0; m--) mutate_once(&b);
    if (fz_one(b.d, b.n) != 0) {
      fprintf(stderr, "fuzz_replay: mutation %ld of seed %ld broke the contract\n", k,
              k % nseeds);
      bad = 1;
    }
  }
  return bad;
}

int main(int argc, char **argv)
{
  long count = 20000;
  int a = 1;
  for (; a + 1 < argc && argv[a][0] == '-'; a += 2) {
    if (strcmp(argv[a], "-n") == 0) count = atol(argv[a + 1]);
    else if (strcmp(argv[a], "-s") == 0) rng = strtoull(argv[a + 1], NULL, 10) | 1u;
  }
  int bad = fz_init(getenv("RAILOPT_SOURCE_ROOT"));
  for (; a < argc; a++) bad |= read_dir(argv[a]);
  if (bad || nseeds == 0) {
    fprintf(stderr, "fuzz_replay: cannot set up (corpus folders, scratch folder)\n");
    return 1;
  }
  clock_t t0 = clock();
  for (int i = 0; i < nseeds; i++) bad |= fz_one(seeds[i].d, seeds[i].n);
  uint8_t *work = malloc(MAX_INPUT);
  bad |= !work;
  if (work) bad |= run_mutations(count, work);
  printf("fuzz_replay: %d seeds, %ld mutations, %.1f s CPU; accepted as problem %ld, as "
         "vehicle file %ld, as wagon2 parameters %ld: %s\n", nseeds, count,
         (double)(clock() - t0) / CLOCKS_PER_SEC, fz_accepted(0), fz_accepted(1),
         fz_accepted(2), bad ? "FAILED" : "ok");
  free(work);
  for (int i = 0; i < nseeds; i++) free(seeds[i].d);
  fz_cleanup();
  return bad;
}
