// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// The exceptions descry throws. Every public function documents which of these it may throw;
/// none of them leaves an output argument half-written.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace descry {

/// A parameter outside its documented domain (negative bin count, empty source set, ...).
class InvalidArgument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A mesh the algorithm cannot handle: NaN coordinates, out-of-range indices, non-manifold,
/// open where a closed surface is required, ... `elements()` lists offending indices where known.
class InvalidMeshError : public InvalidArgument {
 public:
  explicit InvalidMeshError(const std::string& what, std::vector<std::int64_t> elements = {})
      : InvalidArgument(what), elements_(std::move(elements)) {}
  const std::vector<std::int64_t>& elements() const noexcept { return elements_; }

 private:
  std::vector<std::int64_t> elements_;
};

/// A file that cannot be read or written. The message names the file, the line or byte offset
/// (when the problem has one) and the reason.
class IoError : public std::runtime_error {
 public:
  IoError(std::string file, const std::string& where, const std::string& reason)
      : std::runtime_error(file + (where.empty() ? "" : ":" + where) + ": " + reason),
        file_(std::move(file)) {}
  const std::string& file() const noexcept { return file_; }

 private:
  std::string file_;
};

/// A numerical method failed (factorisation not positive definite, non-finite result).
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An iterative method did not converge within its iteration bound.
class ConvergenceError : public NumericalError {
 public:
  using NumericalError::NumericalError;
};

/// A request that would need more memory (or another resource) than allowed; thrown before
/// anything is allocated.
class ResourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace descry
