#pragma once
// What the viewer checks of a request before routing it, without the HTTP library (so that the fuzz target
// tests/fuzz/fuzz_http.cpp exercises the same code): the Host and Origin headers and the body's framing.
#include <string>

namespace vb::viewer {

// 127.0.0.0/8, ::1 or "localhost" (an address that merely starts with "127." is not enough).
bool is_loopback(const std::string& host);
// Why a request is refused before routing ("" when it is not): a chunked body, a missing Host, a Host that is
// not loopback (unless allow_remote), an Origin other than the page's own (http://HOST).
std::string request_refusal(const std::string& host_header, const std::string& origin,
                            bool has_transfer_encoding, bool allow_remote);

}  // namespace vb::viewer
