#pragma once
// Errors that cross module boundaries. Library code throws fcvio::Error (never
// exits or aborts); the app catches it and decides. Messages name the file and
// line or the config key.

#include <stdexcept>
#include <string>

namespace fcvio {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace fcvio
