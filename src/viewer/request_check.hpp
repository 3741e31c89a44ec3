#pragma once
// What the viewer checks of a request before routing it, without the HTTP library (so that the fuzz target
// tests/fuzz/fuzz_http.cpp exercises the same code): the raw bytes of the request's head (its framing, read
// by the connection gate before httplib parses them), then the Host and Origin headers and the body's
// framing.
#include <cstddef>
#include <string>
#include <string_view>

namespace vb::viewer {

// 127.0.0.0/8, ::1 or "localhost" (an address that merely starts with "127." is not enough).
bool is_loopback(const std::string& host);
// Why a request is refused before routing ("" when it is not): a chunked body, a missing Host, a Host that is
// not loopback (unless allow_remote), an Origin other than the page's own (http://HOST).
std::string request_refusal(const std::string& host_header, const std::string& origin,
                            bool has_transfer_encoding, bool allow_remote);

// A request's head (request line, header lines, the blank line) is at most this long and has at most this
// many header lines; a longer one is refused with 431.
constexpr std::size_t kMaxHeadBytes = 16 << 10;
constexpr std::size_t kMaxHeaderLines = 100;

// Where the head that starts `bytes` ends: just past its first blank line (CRLF, or a bare LF that
// check_head then refuses), or npos while it is incomplete. A blank first line ends it at once.
std::size_t head_end(std::string_view bytes);

struct HeadCheck {
  int status = 0;   // 0: accepted; else 400 or 431
  std::string why;  // the reason, for the reply
};
// The raw head's framing, which httplib parses leniently (it keeps the first of two Host headers, skips lines
// that end in a bare LF, keeps a bare CR inside a value): every line ends in CRLF, no other CR, LF, NUL or
// control byte (tab aside) anywhere, a request line of three words, header names that are tokens followed by
// a colon, no folded (continuation) lines, at most one Host and one Content-Length (digits only), and the
// size limits above.
HeadCheck check_head(std::string_view head);

// The value of the first header `name` (case-insensitive) in a head that check_head accepted, spaces and tabs
// around it trimmed; "" when there is none.
std::string first_header(std::string_view head, std::string_view name);

}  // namespace vb::viewer
