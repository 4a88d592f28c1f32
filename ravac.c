/* The one translation unit that holds the ravac implementation (tests, tools, libravac). */
#define RAVAC_IMPLEMENTATION
#include "ravac.h"
