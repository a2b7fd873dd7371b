// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Umbrella header: the whole public API of descry. (tests check that every public header is
/// listed here.)

#include "descry/core/assert.hpp"
#include "descry/core/concepts.hpp"
#include "descry/core/error.hpp"
#include "descry/core/types.hpp"
#include "descry/core/up_axis.hpp"
#include "descry/core/version.hpp"
#include "descry/descriptor/descriptor.hpp"
#include "descry/geodesic/geodesic_backend.hpp"
#include "descry/mesh/adjacency.hpp"
#include "descry/mesh/check.hpp"
#include "descry/mesh/eigen_mesh.hpp"
