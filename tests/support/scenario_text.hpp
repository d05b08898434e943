#pragma once
// A valid base scenario for the scenario tests, edited by one replacement, and the message
// its parse fails with.

#include <string>

namespace zmpc::test {

/// Four steps of examples/straight.yaml's walk, N = 75: valid, without warnings.
extern const char* const kBase;

/// kBase with its first `from` replaced by `to` (a test failure when it has none).
std::string replaced(const std::string& from, const std::string& to);

/// The message of the std::invalid_argument that parsing `text` as "walk.yaml" throws, or ""
/// when it parses.
std::string error_of(const std::string& text);

}  // namespace zmpc::test
