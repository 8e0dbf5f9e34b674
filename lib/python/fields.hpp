#pragma once
// An options struct's Python properties from its schema (lib/src/option_fields.hpp):
// bindFields(c) defines one property per field, with the schema's Python
// name and help text, so the bindings cannot leave out a field or spell one
// differently from the JSON, and the stub's fields are written from the same
// schema (stub_fields.cpp).
#include <deque>
#include <string>
#include <type_traits>

#include "bindings.hpp"
#include "option_fields.hpp"

namespace histvs::python {

namespace fieldsdetail {

// Defines the properties while visiting a default T.
template <class T>
class Binder {
 public:
  explicit Binder(py::class_<T>& c) : c_(c) {}
  static constexpr bool reading() { return true; }
  template <class X>
  void operator()(const char* n, const X&, const char* help, fields::Range r = {}) {
    property<X>(n, help, r);
  }
  template <class X>
  void renamed(const char*, const char* p, const X&, const char* help, fields::Range r = {}) {
    property<X>(p, help, r);
  }
  void pair(const char*, const char* a, int, const char* ha, const char* b, int, const char* hb, fields::Range r = {}) {
    property<int>(a, ha, r);
    property<int>(b, hb, r);
  }
  void flag(const char*, const char* p, bool, const char*, const char*, const char* help) { property<bool>(p, help); }
  template <class X>
  void computed(const char* n, const X&, const X&, const char* help, fields::Range r = {}) {
    property<X>(n, help, r);
  }
  template <class X>
  void shown(const char*, const X&) {}
  template <class X>
  void nested(const char* n, const X&, const char* help) {
    property<X>(n, help);
  }
  template <class X>
  void base(const X& x) {
    fields::of(*this, x);
  }

 private:
  template <class X>
  void property(const char* name, const char* text, fields::Range r = {}) {
    // The docstring says what the range asks (validate() checks it).
    docs().push_back(fields::withRange(text, r, std::is_integral_v<X>));
    const char* help = docs().back().c_str();
    if constexpr (fields::HasSchema<X>::value) {
      // A nested struct is a reference into its owner: editing it edits the owner.
      c_.def_property(
          name,
          [name](py::object self) {
            return py::cast(&fields::field<X>(self.cast<T&>(), name), py::return_value_policy::reference_internal, self);
          },
          [name](T& self, const X& v) { fields::field<X>(self, name) = v; }, help);
    } else {
      c_.def_property(
          name, [name](T& self) { return fields::field<X>(self, name); },
          [name](T& self, X v) { fields::field<X>(self, name) = v; }, help);
    }
  }
  // The docstrings, kept for the module's lifetime.
  static std::deque<std::string>& docs() {
    static std::deque<std::string> d;
    return d;
  }
  py::class_<T>& c_;
};

}  // namespace fieldsdetail

// Every field of T's schema as a property of c.
template <class T>
void bindFields(py::class_<T>& c) {
  fieldsdetail::Binder<T> b(c);
  T prototype{};
  fields::of(b, prototype);
}

}  // namespace histvs::python
