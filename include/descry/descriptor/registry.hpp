// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Run-time selection of a descriptor by name, returned type-erased as an `AnyDescriptor`, for
/// command lines and scripts.
///
/// A `DescriptorRegistry` is an ordinary value (no global state): `builtin_descriptors()`
/// (registry/builtin_descriptors.hpp) returns one filled with descry's descriptors ("shvr",
/// "sph", "mds", "amrg", "srg", "extent"); `add` registers more, `register_descriptor` a
/// composed variant in one call. Each factory receives
/// `DescriptorSettings`, string key/value pairs (e.g. {"metric": "l2"}); a factory must reject
/// keys it does not know, so a typo is an error rather than silently ignored.

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/core/format.hpp"
#include "descry/descriptor/any_descriptor.hpp"
#include "descry/descriptor/completed_descriptor.hpp"

namespace descry {

/// Named settings of a descriptor, as strings (command-line style).
using DescriptorSettings = std::map<std::string, std::string>;

/// \throws InvalidArgument naming the first key of `s` not in `known`.
inline void check_settings(const std::string& descriptor, const DescriptorSettings& s,
                           const std::set<std::string>& known) {
  for (const auto& [k, v] : s)
    if (!known.count(k)) {
      std::string list;
      for (const auto& n : known) list += (list.empty() ? "" : ", ") + n;
      throw InvalidArgument("descriptor '" + descriptor + "' has no setting '" + k +
                            "' (valid: " + (list.empty() ? "none" : list) + ")");
    }
}

/// The allowed values of a numeric setting: [lo, hi] (lo excluded when `lo_open`, hi when
/// `hi_open`), integers only when `integer`. The default allows any finite number.
struct SettingRange {
  double lo = -std::numeric_limits<double>::max(), hi = std::numeric_limits<double>::max();
  bool lo_open = false, integer = false, hi_open = false;
};

/// The setting `key` of `s` as a finite number in `range` (`fallback` if absent).
/// \throws InvalidArgument if present but not a number, not finite, not an integer where one is
///         needed, or outside the range (the message names the setting and the value as typed).
inline double setting_number(const std::string& descriptor, const DescriptorSettings& s,
                             const std::string& key, double fallback, const SettingRange& range = {}) {
  const auto it = s.find(key);
  if (it == s.end()) return fallback;
  const std::string what = "descriptor '" + descriptor + "': setting " + key + "='" + it->second + "'";
  double v = 0;
  try {
    std::size_t used = 0;
    v = std::stod(it->second, &used);
    if (used != it->second.size()) throw std::invalid_argument("trailing characters");
  } catch (const std::exception&) {
    throw InvalidArgument(what + " is not a number");
  }
  if (!std::isfinite(v)) throw InvalidArgument(what + " is not a finite number");
  if (range.integer && v != std::floor(v)) throw InvalidArgument(what + " is not an integer");
  if ((range.lo_open ? !(v > range.lo) : !(v >= range.lo)) ||
      (range.hi_open ? !(v < range.hi) : !(v <= range.hi))) {
    const bool lo = range.lo > -std::numeric_limits<double>::max(),
               hi = range.hi < std::numeric_limits<double>::max();
    std::string want;
    if (lo && hi) {
      want = range.lo_open ? "in (" : "in [";
      want += format_number(range.lo) + ", " + format_number(range.hi) + (range.hi_open ? ")" : "]");
    } else if (lo) {
      want = std::string(range.lo_open ? "> " : ">= ") + format_number(range.lo);
    } else {
      want = std::string(range.hi_open ? "< " : "<= ") + format_number(range.hi);
    }
    throw InvalidArgument(what + " is out of range (must be " + want + ")");
  }
  return v;
}

/// Builds a descriptor from settings. \throws InvalidArgument for a bad or unknown setting.
using DescriptorFactory = std::function<AnyDescriptor(const DescriptorSettings&)>;

/// Name -> factory.
class DescriptorRegistry {
 public:
  /// Registers (or replaces) `name` with a one-line description.
  void add(const std::string& name, DescriptorFactory factory, std::string description = {}) {
    entries_[name] = {std::move(factory), std::move(description)};
  }
  bool contains(const std::string& name) const { return entries_.count(name) != 0; }
  /// Registered names, sorted.
  std::vector<std::string> names() const {
    std::vector<std::string> n;
    for (const auto& [k, v] : entries_) n.push_back(k);
    return n;
  }
  const std::string& description(const std::string& name) const { return find(name).description; }
  /// The descriptor called `name`.
  /// \throws InvalidArgument for an unknown name (listing the valid ones) or bad settings.
  AnyDescriptor create(const std::string& name, const DescriptorSettings& settings = {}) const {
    return find(name).factory(settings);
  }

 private:
  struct Entry {
    DescriptorFactory factory;
    std::string description;
  };
  const Entry& find(const std::string& name) const {
    const auto it = entries_.find(name);
    if (it == entries_.end()) {
      std::string list;
      for (const auto& [k, v] : entries_) list += (list.empty() ? "" : ", ") + k;
      throw InvalidArgument("unknown descriptor '" + name + "' (valid: " + list + ")");
    }
    return it->second;
  }
  std::map<std::string, Entry> entries_;
};

/// Registers a composed descriptor under `name` in one call: `factory(settings)` builds a `D`
/// (any PartialDescriptor: extract + dissimilarity), the settings are checked against `keys`
/// first (an unknown key is refused, naming the valid ones), and D is completed with derived
/// serialisation and parameters (descriptor/completed_descriptor.hpp; the derived parameters
/// string is the name and the settings, so a D with other parameters should give its own).
/// Afterwards `registry.create(name, settings)` and every command taking `--descriptor NAME`
/// use it. \throws nothing itself; the factory's InvalidArgument reaches `create`'s caller.
template <PartialDescriptor D, class Factory>
requires std::is_invocable_r_v<D, Factory, const DescriptorSettings&>
void register_descriptor(DescriptorRegistry& registry, const std::string& name, std::string description,
                         std::set<std::string> keys, Factory factory) {
  registry.add(
      name,
      [name, keys = std::move(keys), factory = std::move(factory)](const DescriptorSettings& s) {
        check_settings(name, s, keys);
        std::string params = name;
        for (const auto& [k, v] : s) params += ";" + k + "=" + v;
        return AnyDescriptor(CompletedDescriptor<D>(factory(s), name, params));
      },
      std::move(description));
}

}  // namespace descry
