/* The one allocator (alloc.h), with a failure-injection counter for tests. */
#include "railopt/alloc.h"

#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* Atomic: the CLI's watchdog allocates beside a running solve (docs/collocation.md 9.2). */
static atomic_long fail_at = -1;  /* allocation index that starts failing, -1 = never */
static atomic_long n_alloc = 0;   /* allocations since the last ro_alloc_fail_after() */

static int injected_failure(void)
{
  long k = atomic_fetch_add(&n_alloc, 1);
  long f = atomic_load(&fail_at);
  return f >= 0 && k >= f;
}

void *ro_malloc(size_t n)
{
  if (injected_failure()) return NULL;
  return malloc(n ? n : 1);
}

void *ro_calloc(size_t count, size_t size)
{
  if (size && count > SIZE_MAX / size) return NULL;
  if (injected_failure()) return NULL;
  return calloc(count ? count : 1, size ? size : 1);
}

void *ro_realloc(void *p, size_t n)
{
  if (injected_failure()) return NULL;
  return realloc(p, n ? n : 1);
}

void ro_free(void *p) { free(p); }

char *ro_strdup(const char *s)
{
  if (!s) return NULL;
  size_t n = strlen(s) + 1;
  char *d = ro_malloc(n);
  if (d) memcpy(d, s, n);
  return d;
}

void ro_alloc_fail_after(long n)
{
  fail_at = n;
  n_alloc = 0;
}

long ro_alloc_count(void) { return n_alloc; }
