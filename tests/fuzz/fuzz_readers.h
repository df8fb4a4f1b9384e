/* The fuzz target of the problem-file and vehicle-file readers (docs/robustness.md). */
#ifndef RAILOPT_FUZZ_READERS_H
#define RAILOPT_FUZZ_READERS_H

#include <stddef.h>
#include <stdint.h>

/** Prepare the target's scratch folder (a problems/ and a vehicles/ folder, the
 *  vehicle files of src_root/problems/vehicles copied into vehicles/ so that inputs
 *  naming ../vehicles/... reach them); 0 on success. */
int fz_init(const char *src_root);

/** Run every reader over data[0..size): write it as a file, load it as a problem file,
 *  as an element-based vehicle file (and build the model when it loads) and as a
 *  wagon2 parameter file.  0 when every reader kept its contract (a status from the
 *  allowed ones, an error message naming a file on failure); otherwise 1, with what
 *  broke on stderr. */
int fz_one(const uint8_t *data, size_t size);

/** Inputs accepted so far by the problem reader (0), the vehicle file reader (1) and
 *  the wagon2 parameter reader (2): a corpus that never loads tests only the errors. */
long fz_accepted(int reader);

/** Remove the scratch folder. */
void fz_cleanup(void);

#endif
