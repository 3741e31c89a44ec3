// Fuzz target: the raw bytes of HTTP requests through the checks the viewer's connection gate and its
// pre-routing handler apply (viewer/request_check.hpp), the way the gate applies them: find where a head
// ends, check its framing, then its Host, Origin and Transfer-Encoding; pipelined requests follow one another
// in the input. Any bytes give an accepted head or a refusal whose message can be sent back as JSON. A head
// that is accepted really is unambiguous: every line ends in CRLF, no other CR or LF, and at most one Host
// and one Content-Length (checked here independently of check_head).
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "viewer/request_check.hpp"

namespace {
void reply(const std::string& msg) {
  (void)nlohmann::json{{"error", msg}}.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}
std::size_t count_header(std::string_view head, std::string_view name) {
  std::size_t n = 0;
  for (std::size_t s = head.find('\n'); s != std::string_view::npos && s + 1 < head.size();
       s = head.find('\n', s + 1)) {
    const std::string_view line = head.substr(s + 1, name.size() + 1);
    if (line.size() == name.size() + 1 && line.back() == ':') {
      bool same = true;
      for (std::size_t i = 0; i < name.size(); ++i)
        same = same && std::tolower(static_cast<unsigned char>(line[i])) ==
                           std::tolower(static_cast<unsigned char>(name[i]));
      n += same;
    }
  }
  return n;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace vb::viewer;
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  const bool remote = size > 0 && (data[0] & 1);
  for (int requests = 0; requests < 8 && !rest.empty(); ++requests) {
    const std::size_t end = head_end(rest);
    if (end == std::string_view::npos) {
      // Incomplete: the gate waits for more while it is short of the limit, else refuses it (431).
      if (rest.size() >= kMaxHeadBytes) reply("too long");
      break;
    }
    if (end > rest.size() || end == 0) std::abort();
    const std::string_view head = rest.substr(0, end);
    const HeadCheck chk = check_head(head);
    if (chk.status != 0) {
      if ((chk.status != 400 && chk.status != 431) || chk.why.empty()) std::abort();
      reply(chk.why);
      break;  // the gate closes the connection
    }
    for (std::size_t i = 0; i < head.size(); ++i) {
      if (head[i] == '\r' && (i + 1 == head.size() || head[i + 1] != '\n')) std::abort();  // a bare CR
      if (head[i] == '\n' && (i == 0 || head[i - 1] != '\r')) std::abort();                // a bare LF
      if (head[i] == '\0') std::abort();
    }
    if (head.size() > kMaxHeadBytes || count_header(head, "host") > 1 ||
        count_header(head, "content-length") > 1)
      std::abort();
    const std::string length = first_header(head, "Content-Length");
    if (length.find_first_not_of("0123456789") != std::string::npos || length.size() > 18) std::abort();
    const std::string host = first_header(head, "Host"), origin = first_header(head, "Origin");
    if (host.find_first_of("\r\n") != std::string::npos) std::abort();
    const bool chunked = !first_header(head, "Transfer-Encoding").empty();
    reply(request_refusal(host, origin, chunked, remote));
    (void)is_loopback(host);
    rest.remove_prefix(end);
  }
  return 0;
}
