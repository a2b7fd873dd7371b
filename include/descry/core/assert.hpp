// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// DESCRY_ASSERT catches API misuse (a wrong index, a size mismatch) in debug builds only;
/// invalid *data* is reported with the exceptions of error.hpp in every build.

#include <cassert>

#ifndef DESCRY_ASSERT
#define DESCRY_ASSERT(cond) assert(cond)
#endif
