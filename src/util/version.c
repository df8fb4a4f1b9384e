/* The library's version (version.h, generated from meson.build's project version). */
#include "railopt/version.h"

const char *ro_version(void) { return RAILOPT_VERSION_STRING; }
