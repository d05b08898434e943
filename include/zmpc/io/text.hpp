#pragma once
// Input quoted in messages: whatever bytes a file holds, a message stays one line of valid
// UTF-8 (the CLI's stderr, the Python bindings' str), and is shortened without cutting a
// character.

#include <cstddef>
#include <string>
#include <string_view>

namespace zmpc {

/// The length of the well-formed UTF-8 sequence at s[i] (2 to 4 bytes), 0 if there is none
/// (a stray continuation byte, a truncated sequence, an overlong form, a surrogate or a
/// value above U+10FFFF). s[i] is a byte >= 0x80.
std::size_t utf8_sequence(std::string_view s, std::size_t i);

/// Printable ASCII and well-formed UTF-8 kept; \n, \t, \r as those escapes; every other
/// byte (control characters, bytes of no well-formed sequence) as \xHH. Idempotent.
std::string printable_text(std::string_view s);

/// At most `max` (>= 4) bytes of s, "..." replacing the end when it is cut, never inside a
/// UTF-8 sequence.
std::string shortened_text(std::string_view s, std::size_t max);

}  // namespace zmpc
