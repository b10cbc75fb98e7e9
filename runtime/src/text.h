// Internal to runtime/: numbers in messages.
#pragma once

#include <sstream>
#include <string>

namespace breach::runtime::detail {

// Six significant digits, as a message shows a value.
inline std::string Num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

}  // namespace breach::runtime::detail
