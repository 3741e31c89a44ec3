#include "viewer/request_check.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>

#include <algorithm>
#include <cctype>
#include <utility>

namespace vb::viewer {

bool is_loopback(const std::string& host) {
  if (host == "localhost") return true;
  in_addr a4{};
  if (::inet_pton(AF_INET, host.c_str(), &a4) == 1) return (ntohl(a4.s_addr) >> 24) == 127;  // 127.0.0.0/8
  in6_addr a6{};
  return ::inet_pton(AF_INET6, host.c_str(), &a6) == 1 && IN6_IS_ADDR_LOOPBACK(&a6);
}

std::string request_refusal(const std::string& host_header, const std::string& origin,
                            bool has_transfer_encoding, bool allow_remote) {
  if (has_transfer_encoding)
    return "chunked (Transfer-Encoding) bodies are not accepted: send the body with a Content-Length";
  if (host_header.empty()) return "the request has no Host header";
  // The name before the port: "[::1]:8080" → "::1", "localhost:8080" → "localhost".
  std::string name = host_header;
  if (!name.empty() && name.front() == '[') {
    name = name.substr(1, name.find(']') == std::string::npos ? std::string::npos : name.find(']') - 1);
  } else if (const auto colon = name.find(':');
             colon != std::string::npos && name.find(':', colon + 1) == std::string::npos) {
    name = name.substr(0, colon);
  }
  // A page elsewhere that resolves its own name to 127.0.0.1 (DNS rebinding) still sends its name as Host.
  if (!allow_remote && !is_loopback(name))
    return "Host '" + host_header +
           "' is not this machine: the viewer answers only requests addressed to "
           "127.0.0.1, localhost or [::1] (serve with --allow-remote to accept other names)";
  // Browsers send Origin with cross-site requests: only the viewer's own page may use the API.
  if (!origin.empty() && origin != "http://" + host_header)
    return "Origin '" + origin + "' is not the viewer's own page (http://" + host_header + ")";
  return "";
}

namespace {

bool is_tchar(unsigned char c) {  // RFC 9110 token characters
  return std::isalnum(c) || std::string_view("!#$%&'*+-.^_`|~").find(char(c)) != std::string_view::npos;
}
bool iequal(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}
std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}
// Calls fn(line) for each line of the head without its terminator, the request line first, up to the blank
// line; fn returns false to stop.
template <class Fn>
void for_each_line(std::string_view head, Fn fn) {
  std::size_t s = 0;
  while (s < head.size()) {
    const std::size_t nl = head.find('\n', s);
    const std::size_t e = nl == std::string_view::npos ? head.size() : nl;
    std::string_view line = head.substr(s, e - s);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (!fn(line, nl != std::string_view::npos && e > s && head[e - 1] == '\r')) return;
    s = e + 1;
  }
}

}  // namespace

std::size_t head_end(std::string_view bytes) {
  std::size_t s = 0;
  for (;;) {
    const std::size_t nl = bytes.find('\n', s);
    if (nl == std::string_view::npos) return std::string_view::npos;
    const std::size_t len = nl - s;
    if (len == 0 || (len == 1 && bytes[s] == '\r')) return nl + 1;
    s = nl + 1;
  }
}

HeadCheck check_head(std::string_view head) {
  if (head.size() > kMaxHeadBytes)
    return {431, "the request's head is longer than " + std::to_string(kMaxHeadBytes) + " bytes"};
  HeadCheck out;
  std::size_t n = 0, hosts = 0, lengths = 0;
  bool ended = false;
  auto refuse = [&](int status, std::string why) {
    out = {status, std::move(why)};
    return false;
  };
  for_each_line(head, [&](std::string_view line, bool crlf) {
    const bool blank = line.empty();
    if (!crlf) return refuse(400, "a line of the request ends in a bare LF (lines end in CRLF)");
    for (const char ch : line) {
      const auto c = static_cast<unsigned char>(ch);
      if (c == '\r') return refuse(400, "the request holds a bare CR (CR only before LF)");
      if ((c < 0x20 && c != '\t') || c == 0x7f) return refuse(400, "the request holds a control byte");
    }
    if (n++ == 0) {
      const auto sp1 = line.find(' '), sp2 = sp1 == std::string_view::npos ? sp1 : line.find(' ', sp1 + 1);
      if (blank || sp1 == 0 || sp2 == std::string_view::npos || sp2 == sp1 + 1 || sp2 + 1 == line.size() ||
          line.find(' ', sp2 + 1) != std::string_view::npos || line.find('\t') != std::string_view::npos)
        return refuse(400, "the request line is not METHOD TARGET VERSION");
      return true;
    }
    if (blank) {  // the end of the head
      ended = true;
      return false;
    }
    if (n - 1 > kMaxHeaderLines)
      return refuse(431, "the request has more than " + std::to_string(kMaxHeaderLines) + " header lines");
    if (line.front() == ' ' || line.front() == '\t')
      return refuse(400, "a header line is folded (starts with a space or tab)");
    const auto colon = line.find(':');
    if (colon == std::string_view::npos || colon == 0 ||
        !std::all_of(line.begin(), line.begin() + static_cast<std::ptrdiff_t>(colon),
                     [](char c) { return is_tchar(static_cast<unsigned char>(c)); }))
      return refuse(400, "a header line is not NAME: VALUE");
    const std::string_view name = line.substr(0, colon);
    if (iequal(name, "Host") && ++hosts > 1) return refuse(400, "the request has two Host headers");
    if (iequal(name, "Content-Length")) {
      if (++lengths > 1) return refuse(400, "the request has two Content-Length headers");
      const std::string_view v = trim(line.substr(colon + 1));
      if (v.empty() || v.size() > 18 || v.find_first_not_of("0123456789") != std::string_view::npos)
        return refuse(400, "Content-Length is not a number of bytes");
    }
    return true;
  });
  if (out.status == 0 && !ended) return {400, "the request's head does not end in a blank line"};
  return out;
}

std::string first_header(std::string_view head, std::string_view name) {
  std::string value;
  bool first = true, found = false;
  for_each_line(head, [&](std::string_view line, bool) {
    if (std::exchange(first, false)) return true;
    if (line.empty()) return false;
    const auto colon = line.find(':');
    if (colon != std::string_view::npos && iequal(line.substr(0, colon), name)) {
      value = std::string(trim(line.substr(colon + 1)));
      found = true;
      return false;
    }
    return true;
  });
  return found ? value : std::string();
}

}  // namespace vb::viewer
