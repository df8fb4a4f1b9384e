/* libFuzzer entry of the reader fuzz target (meson -Dfuzz=true, clang; docs/robustness.md).
 * RAILOPT_SOURCE_ROOT names the source tree whose problems/vehicles the inputs may name. */
#include "fuzz_readers.h"

#include <stdlib.h>

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
  (void)argc;
  (void)argv;
  if (fz_init(getenv("RAILOPT_SOURCE_ROOT")) != 0) abort();
  atexit(fz_cleanup);
  return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  if (fz_one(data, size) != 0) abort(); /* a broken contract is a finding */
  return 0;
}
