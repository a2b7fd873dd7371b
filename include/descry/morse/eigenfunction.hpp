// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// `EigenFunction`: the k-th Laplace-Beltrami eigenfunction as a Morse function (k = 2, the
/// Fiedler function phi_2, by default; k = 1 is constant). The Morse function of the Spectral
/// Reeb Graph (Mohamed & Ben Hamza §2), and an isometry-invariant alternative to mu for the MRG.
///
/// The eigenvector is R-orthonormal with the sign convention of spectral/laplace_beltrami_eigs.hpp;
/// its sign is otherwise arbitrary, and the Reeb graph of -phi is that of phi with intervals
/// mirrored. Wrap it in `Normalized<EigenFunction>` for uniform cuts over [0, 1].

#include <string>

#include "descry/core/concepts.hpp"
#include "descry/core/error.hpp"
#include "descry/morse/morse_function.hpp"
#include "descry/spectral/laplace_beltrami_eigs.hpp"

namespace descry {

/// phi_k of C phi = lambda R phi, k >= 1 (1-based: k = 2 is the Fiedler function).
struct EigenFunction {
  int k = 2;
  LaplaceBeltramiOptions lb_options{};

  /// \throws InvalidArgument if k < 1 or k > #V; InvalidMeshError if the mesh has k or more
  ///         connected components (phi_k would be a component indicator: keep the largest
  ///         component first) and for the mesh defects laplace_beltrami_eigs() rejects;
  ///         ConvergenceError / NumericalError from the eigensolver.
  template <TriangleMesh M>
  VertexField values(const M& mesh) const {
    if (k < 1) throw InvalidArgument("EigenFunction: k must be >= 1");
    LaplaceBeltramiOptions o = lb_options;
    o.k = k;
    const LaplaceBeltramiSolver solver(mesh, o);
    if (k > 1 && solver.num_components() >= k)
      throw InvalidMeshError("EigenFunction: the mesh has " + std::to_string(solver.num_components()) +
                             " connected components, so phi_" + std::to_string(k) +
                             " is a component indicator (keep the largest component first)");
    const LaplaceBeltramiResult r = solver.solve(k);
    return r.eigenvectors.col(k - 1);
  }
};

static_assert(MorseFunction<EigenFunction>);

}  // namespace descry
