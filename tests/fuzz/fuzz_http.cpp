// Fuzz target: what the viewer's server does with a request's input before and after routing, without the
// network: the Host/Origin/framing checks and the input-event parser. Any bytes give a refusal or events, and
// every message can be sent back as JSON (invalid UTF-8 replaced, never thrown). Input: the Host header line,
// the Origin header line, then the body.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

#include "core/error.hpp"
#include "viewer/input.hpp"
#include "viewer/request_check.hpp"

namespace {
std::string next_line(std::string& s) {
  const auto nl = s.find('\n');
  std::string line = s.substr(0, nl);
  s = nl == std::string::npos ? std::string() : s.substr(nl + 1);
  return line;
}
void reply(const std::string& msg) {
  (void)nlohmann::json{{"error", msg}}.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string rest(reinterpret_cast<const char*>(data), size);
  const std::string host = next_line(rest), origin = next_line(rest);
  const bool chunked = size > 0 && (data[0] & 1), remote = size > 0 && (data[0] & 2);
  reply(vb::viewer::request_refusal(host, origin, chunked, remote));
  (void)vb::viewer::is_loopback(host);
  try {
    const auto events = vb::viewer::parse_events_text(rest, 480, 360);
    if (events.size() > vb::viewer::kMaxEvents) std::abort();
    for (const auto& e : events)
      if (e.x < 0 || e.x > 479 || e.y < 0 || e.y > 359) std::abort();  // positions are clamped to the frame
  } catch (const vb::Error& e) {
    reply(e.what());
  }
  return 0;
}
