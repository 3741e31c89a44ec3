#include "viewer/request_check.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>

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

}  // namespace vb::viewer
