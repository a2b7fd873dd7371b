// SPDX-License-Identifier: MPL-2.0
// Must not compile: a distance without finish() is not a HistogramDistance, so
// BasicShapeHistogram refuses it (the control build adds finish() and compiles).
#include <descry/histogram/shape_histogram_descriptor.hpp>

struct NoFinish {
  static constexpr std::string_view name() { return "nofinish"; }
  double term(double a, double b) const { return a < b ? b - a : a - b; }
#ifdef DESCRY_COMPILE_FAIL_CONTROL
  double finish(double s, double, double) const { return s; }
#endif
};

std::string use() {
  return descry::BasicShapeHistogram<descry::SphericalBinning, NoFinish>(descry::SphericalBinning{})
      .parameters();
}
