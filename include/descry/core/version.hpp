// SPDX-License-Identifier: MPL-2.0
#pragma once

#define DESCRY_VERSION_MAJOR 0
#define DESCRY_VERSION_MINOR 1
#define DESCRY_VERSION_PATCH 0

namespace descry {
inline constexpr const char* version_string = "0.1.0";
}  // namespace descry
