// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Run-time polymorphism over descriptors.
///
/// - `RuntimeDescriptor`: the `Descriptor` concept with `d.name()` on an object instead of the
///   static `D::name()`. Every `Descriptor` models it; so does `AnyDescriptor`. Sequence,
///   similarity-matrix, cache and evaluation code are written against this concept, so they take
///   a concrete descriptor (no virtual call per pair) or a type-erased one alike.
/// - `AnyDescriptor`: a type-erased wrapper holding any `Descriptor` by value; its `Value` is
///   `AnyDescriptorValue`, a shared, immutable handle to the wrapped descriptor's value. Mixing
///   values of two different descriptor types throws InvalidArgument.

#include <concepts>
#include <istream>
#include <memory>
#include <ostream>
#include <string>
#include <type_traits>
#include <typeinfo>
#include <utility>

#include "descry/core/error.hpp"
#include "descry/descriptor/descriptor.hpp"
#include "descry/mesh/eigen_mesh.hpp"

namespace descry {

/// A descriptor usable at run time: like `Descriptor`, but `name()` may be a member function.
template <class D>
concept RuntimeDescriptor = requires(const D& d, const EigenMesh& m, const typename D::Value& a,
                                     std::ostream& os, std::istream& is) {
  typename D::Value;
  { d.name() } -> std::convertible_to<std::string>;
  { d.extract(m) } -> std::same_as<typename D::Value>;
  { d.dissimilarity(a, a) } -> std::convertible_to<double>;
  {d.write(os, a)};
  { d.read(is) } -> std::same_as<typename D::Value>;
  { d.parameters() } -> std::convertible_to<std::string>;
};

/// An immutable descriptor value of some concrete descriptor type, shared cheaply.
class AnyDescriptorValue {
 public:
  AnyDescriptorValue() = default;
  template <class V>
  static AnyDescriptorValue make(V v) {
    AnyDescriptorValue a;
    a.ptr_ = std::make_shared<const V>(std::move(v));
    a.type_ = &typeid(V);
    return a;
  }
  bool empty() const { return !ptr_; }
  const std::type_info& type() const { return type_ ? *type_ : typeid(void); }
  /// The held value. \throws InvalidArgument if empty or of another type.
  template <class V>
  const V& get() const {
    if (!ptr_ || *type_ != typeid(V))
      throw InvalidArgument(std::string("AnyDescriptorValue: value is ") + (ptr_ ? type_->name() : "empty") +
                            ", not " + typeid(V).name());
    return *static_cast<const V*>(ptr_.get());
  }

 private:
  std::shared_ptr<const void> ptr_;
  const std::type_info* type_ = nullptr;
};

/// Type-erased descriptor. Copies share the wrapped descriptor (it is immutable).
class AnyDescriptor {
 public:
  using Value = AnyDescriptorValue;

  template <RuntimeDescriptor D>
  requires(!std::same_as<std::remove_cvref_t<D>, AnyDescriptor>) explicit AnyDescriptor(D d)
      : impl_(std::make_shared<const Model<D>>(std::move(d))) {}

  std::string name() const { return impl_->name(); }
  std::string parameters() const { return impl_->parameters(); }
  Value extract(const EigenMesh& m) const { return impl_->extract(m); }
  /// \throws InvalidArgument if a value does not come from this descriptor type.
  double dissimilarity(const Value& a, const Value& b) const { return impl_->dissimilarity(a, b); }
  void write(std::ostream& os, const Value& a) const { impl_->write(os, a); }
  Value read(std::istream& is) const { return impl_->read(is); }

  /// The wrapped descriptor if it is a D, else nullptr (to reach a descriptor's richer API).
  template <class D>
  const D* target() const {
    auto* m = dynamic_cast<const Model<D>*>(impl_.get());
    return m ? &m->d : nullptr;
  }

 private:
  struct Concept {
    virtual ~Concept() = default;
    virtual std::string name() const = 0;
    virtual std::string parameters() const = 0;
    virtual Value extract(const EigenMesh&) const = 0;
    virtual double dissimilarity(const Value&, const Value&) const = 0;
    virtual void write(std::ostream&, const Value&) const = 0;
    virtual Value read(std::istream&) const = 0;
  };
  template <class D>
  struct Model final : Concept {
    using V = typename D::Value;
    explicit Model(D x) : d(std::move(x)) {}
    std::string name() const override { return std::string(d.name()); }
    std::string parameters() const override { return std::string(d.parameters()); }
    Value extract(const EigenMesh& m) const override { return Value::make<V>(d.extract(m)); }
    double dissimilarity(const Value& a, const Value& b) const override {
      return static_cast<double>(d.dissimilarity(a.get<V>(), b.get<V>()));
    }
    void write(std::ostream& os, const Value& a) const override { d.write(os, a.get<V>()); }
    Value read(std::istream& is) const override { return Value::make<V>(d.read(is)); }
    D d;
  };
  std::shared_ptr<const Concept> impl_;
};

static_assert(RuntimeDescriptor<AnyDescriptor>);

}  // namespace descry
