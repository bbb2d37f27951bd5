/* The version macros and functions agree with each other and with the CMake project version
 * (EXPECTED_VERSION, passed by tests/install/CMakeLists.txt). Plain C: limner.h must be C-clean. */
#include <stdio.h>
#include <string.h>

#include "limner/limner.h"

int main(void) {
  char macros[64];
  snprintf(macros, sizeof macros, "%d.%d.%d", LIMNER_VERSION_MAJOR, LIMNER_VERSION_MINOR, LIMNER_VERSION_PATCH);
  const unsigned number = LIMNER_VERSION_MAJOR * 10000u + LIMNER_VERSION_MINOR * 100u + LIMNER_VERSION_PATCH;
  int bad = 0;
  if (strcmp(macros, EXPECTED_VERSION) != 0) bad = fprintf(stderr, "LIMNER_VERSION_* %s != project %s\n", macros, EXPECTED_VERSION);
  if (strcmp(LIMNER_VERSION_STRING, EXPECTED_VERSION) != 0)
    bad = fprintf(stderr, "LIMNER_VERSION_STRING %s != project %s\n", LIMNER_VERSION_STRING, EXPECTED_VERSION);
  if (strcmp(limner_version(), EXPECTED_VERSION) != 0)
    bad = fprintf(stderr, "limner_version() %s != project %s\n", limner_version(), EXPECTED_VERSION);
  if (LIMNER_VERSION_NUMBER != number) bad = fprintf(stderr, "LIMNER_VERSION_NUMBER %d != %u\n", LIMNER_VERSION_NUMBER, number);
  if (limner_version_number() != number) bad = fprintf(stderr, "limner_version_number() %u != %u\n", limner_version_number(), number);
  if (bad) return 1;
  printf("limner %s (%u)\n", limner_version(), limner_version_number());
  return 0;
}
