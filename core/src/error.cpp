#include "breach/core/error.h"

#include <sstream>

namespace breach::core {

std::string SourceLocation::ToString() const {
  // Built with a stream: GCC 12 reports a false -Wrestrict on chained std::string operator+.
  std::ostringstream out;
  out << (file.empty() ? std::string("<input>") : file);
  if (line > 0) {
    out << ':' << line;
    if (column > 0) out << ':' << column;
  } else if (byte_offset >= 0) {
    out << ": byte " << byte_offset;
  }
  return out.str();
}

namespace {
std::string Compose(const std::string& message, const SourceLocation& where) {
  if (where.file.empty() && where.line == 0 && where.byte_offset < 0) return message;
  return where.ToString() + ": " + message;
}
}  // namespace

InputError::InputError(const std::string& message, SourceLocation where)
    : Error(Compose(message, where)), where_(std::move(where)), detail_(message) {}

}  // namespace breach::core
