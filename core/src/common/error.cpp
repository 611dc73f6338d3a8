#include "hs/common/error.hpp"

#include <cstdio>
#include <cstdlib>

namespace hs {

std::string SourcePlace::str() const {
  std::string out = source.empty() ? std::string("<input>") : source;
  if (line > 0) {
    out += ":" + std::to_string(line);
    if (column > 0) out += ":" + std::to_string(column);
  }
  return out;
}

std::string Diagnostic::str() const { return where.str() + ": " + message; }

namespace {
std::string join(const std::vector<Diagnostic>& diagnostics) {
  std::string out;
  for (const auto& d : diagnostics) {
    if (!out.empty()) out += '\n';
    out += d.str();
  }
  return out;
}
}  // namespace

InputError::InputError(std::vector<Diagnostic> diagnostics)
    : std::runtime_error(join(diagnostics)), diagnostics_(std::move(diagnostics)) {}

InputError::InputError(SourcePlace where, std::string message)
    : InputError(std::vector<Diagnostic>{Diagnostic{std::move(where), std::move(message)}}) {}

void assertion_failed(const char* expr, const std::string& message, std::source_location where) {
  std::fprintf(stderr, "%s:%u: internal error: %s (%s) in %s\n", where.file_name(), where.line(),
               message.c_str(), expr, where.function_name());
  std::abort();
}

}  // namespace hs
