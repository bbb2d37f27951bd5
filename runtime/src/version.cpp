#include "limner/limner.h"

extern "C" const char* limner_version_string(void) { return LIMNER_VERSION_STRING; }
