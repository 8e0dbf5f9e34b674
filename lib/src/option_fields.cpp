// The sentences and help texts of the options' ranges (option_fields.hpp).
#include "option_fields.hpp"

#include <sstream>

namespace histvs::fields {

namespace {

std::string number(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

}  // namespace

std::string rangeText(const Range& r, bool integral) {
  const bool low = std::isfinite(r.lo), high = std::isfinite(r.hi);
  if (low && high) {
    if (integral && !r.above) return "in " + number(r.lo) + ".." + number(r.hi);
    return std::string("in ") + (r.above ? "(" : "[") + number(r.lo) + ", " + number(r.hi) + "]";
  }
  if (low && r.lo == 0) return r.above ? "positive" : "non-negative";
  if (low) return (r.above ? "above " : "at least ") + number(r.lo);
  if (high) return "at most " + number(r.hi);
  return "finite";
}

std::string withRange(const char* help, const Range& r, bool integral) {
  if (!r.bounded()) return help;
  return std::string(help) + " It must be " + rangeText(r, integral) + ".";
}

void RangeChecker::fail(const char* name, double value, const Range& r, bool integral) const {
  std::ostringstream got;
  if (integral)
    got << static_cast<long long>(value);
  else
    got << value;
  detail::fail(what_, " ", name, " must be ", rangeText(r, integral), ", got ", got.str(), ".");
}

}  // namespace histvs::fields
