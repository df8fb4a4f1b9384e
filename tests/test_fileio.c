/* Tests of atomic file writing, mkdir -p and output folders (fileio.h). */
#include "testkit.h"
#include "pkit.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "railopt/alloc.h"
#include "railopt/fileio.h"

static const char *dir;

static int init(void)
{
  dir = pk_tmpdir("fileio");
  return dir ? 0 : 1;
}

static int cleanup(void) { return pk_rmtree(dir) == 0 ? 0 : 1; }

/* Number of entries in a folder other than . and .. */
static int count_entries(const char *d)
{
  DIR *dp = opendir(d);
  int n = 0;
  for (struct dirent *e; dp && (e = readdir(dp));)
    n += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
  if (dp) closedir(dp);
  return n;
}

static void test_commit_and_abort(void)
{
  char sub[512], path[600];
  snprintf(sub, sizeof sub, "%s/ca", dir);
  CU_ASSERT_EQUAL_FATAL(mkdir(sub, 0777), 0);
  snprintf(path, sizeof path, "%s/out.csv", sub);
  ro_afile *f = NULL;
  ro_error err;
  CU_ASSERT_EQUAL_FATAL(ro_afile_open(path, &f, &err), RO_OK);
  fputs("first\n", f->fp);
  /* before commit: the target does not exist, the temporary file does */
  struct stat sb;
  CU_ASSERT_NOT_EQUAL(stat(path, &sb), 0);
  CU_ASSERT_EQUAL(count_entries(sub), 1);
  CU_ASSERT_EQUAL(ro_afile_commit(f, &err), RO_OK);
  char *text = pk_read(path);
  CU_ASSERT_STRING_EQUAL(text ? text : "", "first\n");
  free(text);
  CU_ASSERT_EQUAL(count_entries(sub), 1);
  /* permissions: 0666 less the umask, not mkstemp's 0600 */
  mode_t mask = umask(0);
  umask(mask);
  CU_ASSERT_EQUAL(stat(path, &sb), 0);
  CU_ASSERT_EQUAL(sb.st_mode & 0777, 0666 & ~mask);
  /* abort: the old content stays and no temporary file is left */
  CU_ASSERT_EQUAL_FATAL(ro_afile_open(path, &f, &err), RO_OK);
  fputs("second\n", f->fp);
  ro_afile_abort(f);
  text = pk_read(path);
  CU_ASSERT_STRING_EQUAL(text ? text : "", "first\n");
  free(text);
  CU_ASSERT_EQUAL(count_entries(sub), 1);
  /* replace */
  CU_ASSERT_EQUAL_FATAL(ro_afile_open(path, &f, &err), RO_OK);
  fputs("third\n", f->fp);
  CU_ASSERT_EQUAL(ro_afile_commit(f, &err), RO_OK);
  text = pk_read(path);
  CU_ASSERT_STRING_EQUAL(text ? text : "", "third\n");
  free(text);
  ro_afile_abort(NULL);
}

static void test_open_errors(void)
{
  ro_afile *f = NULL;
  ro_error err;
  char path[600];
  snprintf(path, sizeof path, "%s/no/such/folder/x.csv", dir);
  CU_ASSERT_EQUAL(ro_afile_open(path, &f, &err), RO_ERR_IO);
  CU_ASSERT_PTR_NULL(f);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "x.csv"));
  CU_ASSERT_EQUAL(ro_afile_open("", &f, &err), RO_ERR_INPUT);
  snprintf(path, sizeof path, "%s/", dir);
  CU_ASSERT_EQUAL(ro_afile_open(path, &f, &err), RO_ERR_INPUT);
  /* out of memory at each allocation */
  snprintf(path, sizeof path, "%s/nomem.csv", dir);
  for (long k = 0; k < 3; k++) {
    ro_alloc_fail_after(k);
    CU_ASSERT_EQUAL(ro_afile_open(path, &f, &err), RO_ERR_NOMEM);
    ro_alloc_fail_after(-1);
  }
}

/* A write error on the stream makes commit fail and keeps the old target. */
static void test_commit_failure(void)
{
  char path[600];
  snprintf(path, sizeof path, "%s/keep.txt", dir);
  CU_ASSERT_PTR_NOT_NULL(pk_write(dir, "keep.txt", "old\n"));
  ro_afile *f = NULL;
  ro_error err;
  CU_ASSERT_EQUAL_FATAL(ro_afile_open(path, &f, &err), RO_OK);
  fputs("new\n", f->fp);
  fgetc(f->fp); /* reading a write-only stream sets its error indicator */
  CU_ASSERT_EQUAL(ro_afile_commit(f, &err), RO_ERR_IO);
  char *text = pk_read(path);
  CU_ASSERT_STRING_EQUAL(text ? text : "", "old\n");
  free(text);
}

static void test_mkdir_p(void)
{
  char path[600];
  ro_error err;
  snprintf(path, sizeof path, "%s/a/b/c", dir);
  CU_ASSERT_EQUAL(ro_mkdir_p(path, &err), RO_OK);
  struct stat sb;
  CU_ASSERT_TRUE(stat(path, &sb) == 0 && S_ISDIR(sb.st_mode));
  CU_ASSERT_EQUAL(ro_mkdir_p(path, &err), RO_OK); /* exists: fine */
  snprintf(path, sizeof path, "%s/a/b/c/", dir);
  CU_ASSERT_EQUAL(ro_mkdir_p(path, &err), RO_OK); /* trailing slash */
  CU_ASSERT_PTR_NOT_NULL(pk_write(dir, "plain", "x"));
  snprintf(path, sizeof path, "%s/plain/sub", dir);
  CU_ASSERT_EQUAL(ro_mkdir_p(path, &err), RO_ERR_IO); /* a file in the way */
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "plain"));
  snprintf(path, sizeof path, "%s/plain", dir);
  CU_ASSERT_EQUAL(ro_mkdir_p(path, &err), RO_ERR_IO);
  CU_ASSERT_EQUAL(ro_mkdir_p("", &err), RO_ERR_INPUT);
}

/* Issue 11, 13: a new run's start removes the previous run's files, the commit marker
 * first, and the temporary files of a killed writer of those names; nothing else. */
static void test_outdir_clean(void)
{
  char sub[512], path[700];
  ro_error err;
  snprintf(sub, sizeof sub, "%s/run/d", dir);
  CU_ASSERT_EQUAL_FATAL(ro_mkdir_p(sub, &err), RO_OK);
  const char *mine[] = {"summary.json", "a.csv", ".summary.json.x1Y2z3", ".a.csv.QQQQQQ"};
  const char *kept[] = {"other.txt", ".other.txt.abcdef", ".a.csv.short", "a.csv.bak"};
  for (int k = 0; k < 4; k++) {
    CU_ASSERT_PTR_NOT_NULL(pk_write(sub, mine[k], "old\n"));
    CU_ASSERT_PTR_NOT_NULL(pk_write(sub, kept[k], "keep\n"));
  }
  snprintf(path, sizeof path, "%s/inner", sub);
  CU_ASSERT_EQUAL_FATAL(mkdir(path, 0777), 0);
  CU_ASSERT_PTR_NOT_NULL(pk_write(path, "summary.json", "old\n"));
  const char *names[] = {"summary.json", "a.csv", "missing.csv", "inner/summary.json"};
  CU_ASSERT_EQUAL(ro_outdir_clean(sub, names, 4, &err), RO_OK);
  CU_ASSERT_EQUAL(count_entries(sub), 5);   /* the four kept and inner/ */
  CU_ASSERT_EQUAL(count_entries(path), 0);
  struct stat sb;
  for (int k = 0; k < 4; k++) {
    snprintf(path, sizeof path, "%s/%s", sub, kept[k]);
    CU_ASSERT_EQUAL(stat(path, &sb), 0);
  }
  snprintf(path, sizeof path, "%s/run/new", dir);  /* created if missing */
  CU_ASSERT_EQUAL(ro_outdir_clean(path, names, 1, &err), RO_OK);
  CU_ASSERT_TRUE(stat(path, &sb) == 0 && S_ISDIR(sb.st_mode));
}

/* ro_outdir_check: creates the folder, leaves nothing in it; a file in the way is IO. */
static void test_outdir_check(void)
{
  char path[600];
  ro_error err;
  snprintf(path, sizeof path, "%s/chk/a", dir);
  CU_ASSERT_EQUAL(ro_outdir_check(path, &err), RO_OK);
  CU_ASSERT_EQUAL(count_entries(path), 0);
  CU_ASSERT_PTR_NOT_NULL(pk_write(path, "f", "x"));
  snprintf(path, sizeof path, "%s/chk/a/f/sub", dir);
  CU_ASSERT_EQUAL(ro_outdir_check(path, &err), RO_ERR_IO);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "f/sub"));
}

/* ro_outdir_lock: a second lock of the same folder is refused (flock: per open file, so
 * also within one process) naming the folder; after the unlock it is free again. */
static void test_outdir_lock(void)
{
  char path[600];
  ro_error err;
  int a = -1, b = -1;
  snprintf(path, sizeof path, "%s/locked", dir);
  CU_ASSERT_EQUAL_FATAL(ro_outdir_check(path, &err), RO_OK);
  CU_ASSERT_EQUAL(ro_outdir_lock(path, &a, &err), RO_OK);
  CU_ASSERT(a >= 0);
  CU_ASSERT_EQUAL(ro_outdir_lock(path, &b, &err), RO_ERR_IO);
  CU_ASSERT_EQUAL(b, -1);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "another railopt run is writing into this folder"));
  ro_outdir_unlock(a);
  CU_ASSERT_EQUAL(ro_outdir_lock(path, &b, &err), RO_OK);
  ro_outdir_unlock(b);
}

int main(void)
{
  static CU_TestInfo tests[] = {
      {"commit and abort", test_commit_and_abort},
      {"open errors", test_open_errors},
      {"commit failure keeps the target", test_commit_failure},
      {"mkdir -p", test_mkdir_p},
      {"a new run removes the previous run's files", test_outdir_clean},
      {"output folder checked before work", test_outdir_check},
      {"one run per output folder", test_outdir_lock},
      CU_TEST_INFO_NULL,
  };
  static CU_SuiteInfo suites[] = {
      {"fileio", init, cleanup, NULL, NULL, tests},
      CU_SUITE_INFO_NULL,
  };
  return tk_run(suites);
}
