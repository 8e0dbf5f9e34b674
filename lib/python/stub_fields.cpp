// Writes the package's type stub: histvs/__init__.pyi.in as it is, but for
// each line "@fields@" inside a class, which becomes that options struct's
// fields, with their Python names and types, from the schema that the
// bindings and the JSON are made from (lib/src/option_fields.hpp). Every
// struct with a schema must be in the template. Run at build time:
//   histvs_stub TEMPLATE OUTPUT
// The output is written to a temporary file, then renamed.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <type_traits>

#include "option_fields.hpp"

namespace {

using namespace histvs;

template <class X>
std::string pythonType() {
  if constexpr (fields::HasSchema<X>::value)
    return fields::Schema<X>::python;
  else if constexpr (std::is_enum_v<X>)
    return "str";  // the enum's spelling (names.hpp)
  else if constexpr (std::is_same_v<X, bool>)
    return "bool";
  else if constexpr (std::is_integral_v<X>)
    return "int";
  else
    return "float";
}

class StubWriter {
 public:
  explicit StubWriter(std::ostream& out) : out_(out) {}
  static constexpr bool reading() { return true; }
  template <class X>
  void operator()(const char* n, const X&, const char*, fields::Range = {}) {
    line<X>(n);
  }
  template <class X>
  void renamed(const char*, const char* p, const X&, const char*, fields::Range = {}) {
    line<X>(p);
  }
  void pair(const char*, const char* a, int, const char*, const char* b, int, const char*, fields::Range = {}) {
    line<int>(a);
    line<int>(b);
  }
  void flag(const char*, const char* p, bool, const char*, const char*, const char*) { line<bool>(p); }
  template <class X>
  void computed(const char* n, const X&, const X&, const char*, fields::Range = {}) {
    line<X>(n);
  }
  template <class X>
  void shown(const char*, const X&) {}
  template <class X>
  void nested(const char* n, const X&, const char*) {
    line<X>(n);
  }
  template <class X>
  void base(const X& x) {
    fields::of(*this, x);
  }

 private:
  template <class X>
  void line(const char* name) {
    out_ << "    " << name << ": " << pythonType<X>() << "\n";
  }
  std::ostream& out_;
};

// Writes the fields of the struct Python calls `name`; false when no struct has that name.
bool writeFields(const std::string& name, std::ostream& out) {
  bool found = false;
  std::apply(
      [&](auto... prototypes) {
        auto one = [&](auto prototype) {
          using T = decltype(prototype);
          if (found || name != fields::Schema<T>::python) return;
          StubWriter w(out);
          fields::of(w, prototype);
          found = true;
        };
        (one(prototypes), ...);
      },
      fields::Schemas{});
  return found;
}

std::set<std::string> schemaNames() {
  std::set<std::string> names;
  std::apply([&](auto... p) { (names.insert(fields::Schema<decltype(p)>::python), ...); }, fields::Schemas{});
  return names;
}

int fail(const std::string& sentence) {
  std::cerr << "histvs_stub: " << sentence << "\n";
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) return fail("usage: histvs_stub TEMPLATE OUTPUT");
  std::ifstream in(argv[1]);
  if (!in) return fail(std::string("cannot read the template ") + argv[1] + ".");
  std::ostringstream out;
  std::set<std::string> missing = schemaNames();
  std::string line, cls;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.rfind("class ", 0) == 0) cls = line.substr(6, line.find_first_of(":(") - 6);
    if (line == "    @fields@") {
      if (!writeFields(cls, out))
        return fail(std::string(argv[1]) + ":" + std::to_string(number) + ": class " + cls +
                    " has no schema in lib/src/option_fields.hpp.");
      missing.erase(cls);
    } else {
      out << line << "\n";
    }
  }
  if (!missing.empty()) return fail("the template has no @fields@ line for " + *missing.begin() + ".");
  const std::string temporary = std::string(argv[2]) + ".tmp";
  {
    std::ofstream file(temporary);
    file << out.str();
    if (!file) return fail("cannot write " + temporary + ".");
  }
  if (std::rename(temporary.c_str(), argv[2]) != 0) return fail(std::string("cannot rename to ") + argv[2] + ".");
  return 0;
}
