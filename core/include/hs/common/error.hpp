// Errors by layer (STYLE.md habit 7). Programmer mistakes are always-on assertions (HS_ASSERT);
// bad files, messages and flags are `InputError`s that carry where the problem is (file, line,
// column, or a topic/flag name) and what was expected, raised at load and handled at the edge.
#pragma once

#include <source_location>
#include <stdexcept>
#include <string>
#include <vector>

namespace hs {

/// A place in an input: a file (or topic, flag, message) and optionally a 1-based line and column.
struct SourcePlace {
  std::string source;  ///< file path, topic, flag name, ...
  int line = 0;        ///< 1-based; 0 = unknown / whole input
  int column = 0;      ///< 1-based; 0 = unknown

  std::string str() const;  ///< "file:line:col", "file:line" or "file"
};

/// One problem found in an input.
struct Diagnostic {
  SourcePlace where;
  std::string message;  ///< what is wrong and what was expected

  std::string str() const;  ///< "file:line:col: message"
};

/// Bad input: one or more diagnostics. what() lists them, one per line.
class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<Diagnostic> diagnostics);
  InputError(SourcePlace where, std::string message);

  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

[[noreturn]] void assertion_failed(const char* expr, const std::string& message,
                                   std::source_location where);

}  // namespace hs

/// Always-on check for programmer mistakes (not for bad input).
#define HS_ASSERT(expr, message)                                                  \
  do {                                                                            \
    if (!(expr)) ::hs::assertion_failed(#expr, (message), std::source_location::current()); \
  } while (false)
