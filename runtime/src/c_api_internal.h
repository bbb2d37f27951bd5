// Helpers shared by the C API translation units: the per-thread last error.
#pragma once

#include <string>

#include "limner/limner.h"
#include "limner/result.h"

namespace limner::capi {

// Records `message` as this thread's last error and returns `status`.
limner_status fail(limner_status status, const std::string& message);
inline limner_status fail(const Error& e) { return fail(limner_status(int(e.code)), e.message); }

}  // namespace limner::capi
