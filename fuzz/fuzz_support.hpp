#pragma once
// Shared by the libFuzzer targets: the contract every parser must keep on any
// input is "return a result, or throw fcvio::Error whose message starts with
// the source name". Anything else (another exception type, a message that
// does not say which file, a crash, a sanitizer report) aborts, which
// libFuzzer records as a finding.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fcvio/core/error.hpp"

namespace fcvio::fuzz {

/// The file name every target passes as the source of its input.
inline const std::string kSource = "fuzz_input.txt";

inline std::string asText(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

[[noreturn]] inline void violation(const std::string& what) {
  std::fprintf(stderr, "fuzz contract violated: %s\n", what.c_str());
  std::abort();
}

/// Runs `parse`; an fcvio::Error must name kSource first, other exceptions
/// escape (and abort the fuzzer, as uncaught exceptions do).
template <class Parse>
void expectResultOrNamedError(Parse&& parse) {
  try {
    parse();
  } catch (const fcvio::Error& e) {
    const std::string message = e.what();
    if (message.rfind(kSource, 0) != 0) violation("error message does not start with the file: " + message);
  }
}

/// Runs `work`, which must not throw at all (a round trip of accepted data).
template <class Work>
void expectNoError(const char* what, Work&& work) {
  try {
    work();
  } catch (const std::exception& e) { violation(std::string(what) + " threw: " + e.what()); }
}

/// A parsed number that is not finite breaks the "finite numbers only" rule.
inline void expectFinite(double v, const char* what) {
  if (!std::isfinite(v)) violation(std::string(what) + " is not finite");
}

}  // namespace fcvio::fuzz
