// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// `ExtentDescriptor` ("extent"): a deliberately simple baseline descriptor of a body's pose,
/// invariant to translation and to rotation about the vertical axis: (height of the vertex
/// bounding box along the up axis, largest and mean horizontal distance of a vertex from the
/// vertex centroid), in metres; dissimilarity = Euclidean distance of these three numbers.
/// It costs O(#V), needs no valid topology, and gives the evaluation code (ROC, retrieval,
/// transitions) a floor any real descriptor should beat.

#include <Eigen/Core>
#include <Eigen/Geometry>  // core/up_axis.hpp uses cross() without including it
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <istream>
#include <ostream>
#include <string>

#include "descry/core/binary_io.hpp"
#include "descry/core/error.hpp"
#include "descry/core/up_axis.hpp"
#include "descry/mesh/eigen_mesh.hpp"

namespace descry {

/// Baseline descriptor: vertical extent and horizontal spread of the vertices.
class ExtentDescriptor {
 public:
  using Value = Eigen::Vector3d;

  /// \param up the vertical axis (normalised here; default +Z).
  /// \throws InvalidArgument for a zero or non-finite axis.
  explicit ExtentDescriptor(Vector3 up = default_up()) : up_(up) {
    const double n = up_.norm();
    if (!(n > 0) || !std::isfinite(n)) throw InvalidArgument("ExtentDescriptor: up axis must be non-zero");
    up_ /= n;
  }

  static std::string name() { return "extent"; }
  std::string parameters() const {
    return "extent-v1 up=" + std::to_string(up_.x()) + "," + std::to_string(up_.y()) + "," +
           std::to_string(up_.z());
  }

  /// Any TriangleMesh (copied to an EigenMesh first unless it is one).
  /// \throws InvalidMeshError for an empty mesh or non-finite coordinates.
  template <TriangleMesh Mesh>
  Value extract(const Mesh& mesh) const {
    const EigenMesh& m = to_eigen_mesh(mesh);
    if (m.V.rows() == 0) throw InvalidMeshError("ExtentDescriptor: empty mesh");
    if (!m.V.allFinite()) throw InvalidMeshError("ExtentDescriptor: non-finite vertex coordinates");
    const Eigen::RowVector3d c = m.V.colwise().mean();
    const Eigen::VectorXd h = (m.V * up_);
    double rmax = 0, rsum = 0;
    for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
      Vector3 d = (m.V.row(v) - c).transpose();
      d -= d.dot(up_) * up_;
      const double r = d.norm();
      rmax = std::max(rmax, r);
      rsum += r;
    }
    return Value(h.maxCoeff() - h.minCoeff(), rmax, rsum / static_cast<double>(m.V.rows()));
  }

  double dissimilarity(const Value& a, const Value& b) const { return (a - b).norm(); }

  /// Binary (core/binary_io.hpp, little-endian): "EXT1", then the three doubles.
  void write(std::ostream& os, const Value& a) const {
    BinaryWriter w(os, "extent");
    w.bytes("EXT1", 4);
    w.put_items(a.data(), 3);
    w.finish();
  }
  /// \throws IoError on a foreign or short stream, or values extract() cannot give.
  Value read(std::istream& is) const {
    BinaryReader rd(is, "extent");
    if (!rd.tag("EXT1", 4)) rd.fail("not an extent descriptor");
    Value a;
    for (int k = 0; k < 3; ++k) a[k] = rd.get<double>();
    // extract() gives three finite lengths >= 0; anything else would turn distances into NaN.
    if (!a.allFinite() || (a.array() < 0).any())
      rd.fail("extent descriptor values are not finite lengths >= 0");
    return a;
  }

 private:
  Vector3 up_;
};

}  // namespace descry
