/* The public surface of librailopt.  Every library source is compiled with
 * -fvisibility=hidden and this file included first (-include, meson.build): the
 * declarations of the public headers, all reached through railopt.h, get default
 * visibility, so that the shared library exports exactly the functions declared in
 * include/railopt/ and nothing else (helpers of other files, model internals).  A
 * header left out of railopt.h would have its functions hidden: tools/check-exports,
 * run by the test `exports`, fails on that and on any exported symbol that no public
 * header declares.  The static library of the tests (meson.build) holds the same
 * objects, internals included. */
#pragma GCC visibility push(default)
#include "railopt/railopt.h"
#pragma GCC visibility pop
