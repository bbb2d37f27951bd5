/* Limner runtime: C API. Opaque handles with create/destroy pairs; no exceptions cross it. */
#ifndef LIMNER_LIMNER_H
#define LIMNER_LIMNER_H

#ifdef __cplusplus
extern "C" {
#endif

/* "MAJOR.MINOR.PATCH" of the runtime library. */
const char* limner_version_string(void);

#ifdef __cplusplus
}
#endif

#endif /* LIMNER_LIMNER_H */
