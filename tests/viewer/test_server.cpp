// The viewer's HTTP server on loopback: status codes for good and bad requests, long-polled frames, several
// clients at once, clients that vanish mid-request, and no way to reach files outside the run folder.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/error.hpp"
#include "io/npy.hpp"
#include "io/png.hpp"
#include "synthetic/synthetic.hpp"
#include "viewer/server.hpp"
#include "viewer/session.hpp"
#include "viewer/viewer.hpp"

using namespace vb;
using namespace vb::viewer;

namespace {

// One server for the whole binary (each test is its own process under ctest, so this is per test).
struct Fixture {
  std::string dir;
  std::unique_ptr<Session> session;
  std::unique_ptr<Server> server;
  std::thread thread;
  int port = 0;

  Fixture() {
    dir = std::string(VB_OUTPUT_DIR) + "/server_run_" + std::to_string(::getpid());
    std::filesystem::remove_all(dir);
    io::write_fields(dir, synthetic::synthetic_fields(0.9));
    ViewState v;
    v.width = 480;
    v.height = 360;
    session = std::make_unique<Session>(std::make_unique<RunDirSource>(dir), v);
    session->start();
    ServerOptions o;
    o.port = 0;
    o.max_body = 64 << 10;
    server = std::make_unique<Server>(*session, o);
    port = server->bind();
    thread = std::thread([this] { server->run(); });
  }
  ~Fixture() {
    server->stop();
    thread.join();
    session->stop();
  }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port);
    c.set_read_timeout(10);
    return c;
  }
};

Fixture& fx() {
  static Fixture f;
  return f;
}

// A connected socket to the fixture's server (-1 when the connect failed).
int connect_raw() {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(fx().port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(s);
    return -1;
  }
  return s;
}

// Sends raw bytes and returns the status line (or "" when the server closed without answering).
std::string raw(const std::string& bytes, bool close_early = false) {
  const int s = connect_raw();
  if (s < 0) return "connect failed";
  ::send(s, bytes.data(), bytes.size(), MSG_NOSIGNAL);
  std::string got;
  if (!close_early) {
    timeval tv{10, 0};
    ::setsockopt(s, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    char buf[4096];
    const ssize_t n = ::recv(s, buf, sizeof buf, 0);
    if (n > 0) got.assign(buf, static_cast<std::size_t>(n));
  }
  ::close(s);
  return got.substr(0, got.find("\r\n"));
}

// The bytes of base64 text (the alphabet of RFC 4648, '=' padding); throws on any other character.
std::vector<unsigned char> unbase64(const std::string& t) {
  static const std::string kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<unsigned char> out;
  unsigned v = 0;
  int bits = 0;
  for (char ch : t) {
    if (ch == '=') break;
    const std::size_t d = kAlphabet.find(ch);
    if (d == std::string::npos) throw std::runtime_error("not base64");
    v = (v << 6) | static_cast<unsigned>(d);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<unsigned char>((v >> bits) & 0xff));
    }
  }
  return out;
}

// The frame GET / inlined: its PNG bytes and the seq the page says it is.
std::pair<std::vector<unsigned char>, std::uint64_t> inlined_frame(const std::string& page) {
  const std::string head = "src=\"data:image/png;base64,";
  const std::size_t a = page.find(head);
  if (a == std::string::npos) return {{}, 0};
  const std::size_t b = page.find('"', a + head.size());
  const std::size_t s = page.find("data-seq=\"", b);
  if (b == std::string::npos || s == std::string::npos) return {{}, 0};
  return {unbase64(page.substr(a + head.size(), b - a - head.size())), std::stoull(page.substr(s + 10))};
}

}  // namespace

// The page carries the newest frame in its <img> (a data: URL): a browser that runs no script shows the view
// (a headless `chromium --screenshot`), not "connecting…".
TEST(Server, ThePageInlinesTheNewestFrame) {
  auto c = fx().client();
  auto page = c.Get("/");
  ASSERT_TRUE(page);
  ASSERT_EQ(page->status, 200);
  const auto [png, seq] = inlined_frame(page->body);
  ASSERT_FALSE(png.empty()) << "no frame inlined in the page";
  EXPECT_EQ(page->body.find("connecting…"), std::string::npos);
  EXPECT_NE(page->body.find("frame " + std::to_string(seq)), std::string::npos);
  const io::Image img = io::decode_png(png, "the inlined frame");
  EXPECT_EQ(img.width, 480);
  EXPECT_EQ(img.height, 360);
  // The same frame /api/frame gives for that seq (nothing changes the view in between).
  auto f = c.Get(("/api/frame?after=" + std::to_string(seq - 1) + "&wait=0").c_str());
  ASSERT_TRUE(f);
  ASSERT_EQ(f->status, 200);
  EXPECT_EQ(f->get_header_value("X-Frame-Seq"), std::to_string(seq));
  EXPECT_EQ(std::vector<unsigned char>(f->body.begin(), f->body.end()), png);
}

// An address's query sets the view before the page's frame is inlined; the state's query reproduces it, and
// a bad key is refused with its name and what is allowed.
TEST(Server, TheAddressQuerySetsTheViewAndBadKeysAreNamed) {
  auto c = fx().client();
  auto page = c.Get("/?field=dk1&slice=3&lo=-0.5&hi=0.5&plot=1");
  ASSERT_TRUE(page);
  ASSERT_EQ(page->status, 200) << page->body;
  const auto st = nlohmann::json::parse(c.Get("/api/state")->body);
  EXPECT_EQ(st["view"]["field"], "dk1");
  EXPECT_EQ(st["view"]["slice"], 3);
  EXPECT_EQ(st["view"]["auto_limits"], false);
  EXPECT_EQ(st["limits"], nlohmann::json::array({-0.5, 0.5}));
  EXPECT_EQ(st["plot_on"], true);
  const std::string q = st["query"];
  EXPECT_EQ(q.rfind("field=dk1&slice=3&", 0), 0u) << q;
  EXPECT_EQ(inlined_frame(page->body).second, st["frame"].get<std::uint64_t>()) << "the page shows that view";
  auto f = c.Get(("/api/frame?after=" + std::to_string(st["frame"].get<int>() - 1) + "&wait=0").c_str());
  ASSERT_TRUE(f);
  EXPECT_EQ(f->get_header_value("X-View-Query"), q);
  // The query the state gives, opened again, is the same view.
  ASSERT_EQ(c.Get(("/?" + q).c_str())->status, 200);
  EXPECT_EQ(nlohmann::json::parse(c.Get("/api/state")->body)["view"], st["view"]);
  for (const auto& [bad, says] : std::vector<std::pair<std::string, std::string>>{
           {"slice=abc", "slice=abc is not a finite number"},
           {"colour=1", "colour=1 is not a view key (the address may hold field, slice"},
           {"field=dn2_b9", "field=dn2_b9 is not in"},
           {"field=xyz", "is not a map name"},
           {"lo=1", "give both lo and hi"},
           {"lo=1&hi=0", "hi=0 must be above lo=1"},
           {"slice=99", "past the field's last slice 19"}}) {
    auto r = c.Get(("/?" + bad).c_str());
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 400) << bad;
    EXPECT_NE(r->body.find(says), std::string::npos) << bad << ": " << r->body;
  }
  EXPECT_EQ(nlohmann::json::parse(c.Get("/api/state")->body)["view"], st["view"])
      << "a bad query changes nothing";
}

TEST(Server, ServesThePageStateAndFrames) {
  auto c = fx().client();
  auto page = c.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("/viewer.js"), std::string::npos);
  auto js = c.Get("/viewer.js");
  ASSERT_TRUE(js);
  EXPECT_EQ(js->status, 200);
  EXPECT_NE(js->body.find("/api/input"), std::string::npos);
  auto st = c.Get("/api/state");
  ASSERT_TRUE(st);
  const auto j = nlohmann::json::parse(st->body);
  EXPECT_EQ(j["view"]["width"], 480);
  EXPECT_GE(j["frame"].get<int>(), 1);
  auto f = c.Get("/api/frame?after=0");
  ASSERT_TRUE(f);
  ASSERT_EQ(f->status, 200);
  EXPECT_EQ(f->get_header_value("Content-Type"), "image/png");
  const io::Image img = io::decode_png(std::vector<unsigned char>(f->body.begin(), f->body.end()), "frame");
  EXPECT_EQ(img.width, 480);
  EXPECT_EQ(img.height, 360);
  // Nothing newer within the wait: 204, promptly.
  const auto t0 = std::chrono::steady_clock::now();
  auto none = c.Get(("/api/frame?after=" + f->get_header_value("X-Frame-Seq") + "&wait=200").c_str());
  ASSERT_TRUE(none);
  EXPECT_EQ(none->status, 204);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(3));
}

TEST(Server, InputChangesTheViewAndTheNextFrameShowsIt) {
  auto c = fx().client();
  const auto before = nlohmann::json::parse(c.Get("/api/state")->body);
  const std::uint64_t seq = before["frame"];
  auto r = c.Post(
      "/api/input",
      R"({"events": [{"type": "key_down", "key": "ArrowRight"}, {"type": "key_up", "key": "ArrowRight"}]})",
      "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const std::uint64_t ticket = nlohmann::json::parse(r->body)["ticket"];
  auto f = c.Get(("/api/frame?after=" + std::to_string(seq) + "&wait=5000").c_str());
  ASSERT_TRUE(f);
  ASSERT_EQ(f->status, 200);
  // The frame may be one rendered just before the input arrived; the next one after it carries the ticket.
  std::uint64_t got = std::stoull(f->get_header_value("X-Input-Ticket"));
  for (int i = 0; i < 3 && got < ticket; ++i) {
    f = c.Get(("/api/frame?after=" + f->get_header_value("X-Frame-Seq") + "&wait=5000").c_str());
    ASSERT_TRUE(f);
    got = std::stoull(f->get_header_value("X-Input-Ticket"));
  }
  EXPECT_GE(got, ticket);
  const auto after = nlohmann::json::parse(c.Get("/api/state")->body);
  EXPECT_EQ(after["view"]["slice"], (before["view"]["slice"].get<int>() + 1) % 20);
}

TEST(Server, AnswersBadRequestsWithTheRightStatusAndKeepsServing) {
  auto c = fx().client();
  EXPECT_EQ(c.Get("/nope")->status, 404);
  EXPECT_EQ(c.Get("/api/frame?after=-3")->status, 400);
  EXPECT_EQ(c.Get("/api/frame?after=abc")->status, 400);
  EXPECT_EQ(c.Post("/api/state", "", "application/json")->status, 405);
  EXPECT_EQ(c.Get("/api/input")->status, 405);
  EXPECT_EQ(c.Delete("/api/save-view")->status, 405);
  auto bad = c.Post("/api/input", "{\"events\": [{\"type\": \"teleport\"}]}", "application/json");
  EXPECT_EQ(bad->status, 400);
  EXPECT_NE(bad->body.find("unknown type"), std::string::npos);
  EXPECT_EQ(c.Post("/api/input", "{not json", "application/json")->status, 400);
  EXPECT_EQ(c.Post("/api/input", std::string(200 << 10, '['), "application/json")->status, 413);
  // Malformed HTTP on a raw socket.
  EXPECT_NE(raw("GARBAGE\r\n\r\n").find(" 400"), std::string::npos);
  EXPECT_EQ(raw("GET /api/frame?after=0 HTTP/1.1\r\nHost: x\r\n", true), "");  // vanishes mid-request
  // Still serving.
  EXPECT_EQ(c.Get("/api/state")->status, 200);
}

// The probe route: what the newest frame's map shows at a frame pixel, as JSON; bad pixels are refused.
TEST(Server, ProbeAnswersTheValueUnderAPixel) {
  auto c = fx().client();
  const auto st = nlohmann::json::parse(c.Get("/api/state")->body);
  const render::Rect mr = map_rect(480, 360, panel_column(480));
  // Right of the panel, in the middle of the map.
  const auto panel = st["panel"];
  const float x = 0.5f * (panel[0].get<float>() + panel[2].get<float>() + mr.right());
  const float y = mr.y + 0.5f * mr.h;
  auto r = c.Get(("/api/probe?x=" + std::to_string(x) + "&y=" + std::to_string(y)).c_str());
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
  const auto j = nlohmann::json::parse(r->body);
  EXPECT_TRUE(j["over_map"].get<bool>()) << r->body;
  EXPECT_EQ(j["field"], st["view"]["field"]);
  EXPECT_EQ(j["slice"], st["view"]["slice"]);
  EXPECT_TRUE(j["value"].is_number() && j["error"].is_number() && j["x_mm"].is_number() &&
              j["z_mm"].is_number())
      << r->body;
  // The title line is not the map.
  EXPECT_FALSE(nlohmann::json::parse(c.Get("/api/probe?x=100&y=2")->body)["over_map"].get<bool>());
  EXPECT_EQ(c.Get("/api/probe")->status, 400);
  EXPECT_EQ(c.Get("/api/probe?x=1&y=abc")->status, 400);
  EXPECT_EQ(c.Get("/api/probe?x=1e400&y=1")->status, 400);
  EXPECT_EQ(c.Get("/api/probe?x=480&y=1")->status, 400);
  EXPECT_EQ(c.Get("/api/probe?x=-1&y=1")->status, 400);
  EXPECT_EQ(c.Post("/api/probe", "", "application/json")->status, 405);
}

TEST(Server, NoRequestReachesFilesOutsideTheRunFolder) {
  auto c = fx().client();
  for (const char* p : {"/../../../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd", "/fields/index.json",
                        "/api/../../etc/passwd", "//etc/passwd", "/viewer.js/../../scene.toml"}) {
    auto r = c.Get(p);
    ASSERT_TRUE(r) << p;
    EXPECT_EQ(r->status, 404) << p;
    EXPECT_EQ(r->body.find("root:"), std::string::npos) << p;
  }
  // Saving writes only the fixed names inside the run folder.
  auto s = c.Post("/api/save-view", "", "application/json");
  ASSERT_TRUE(s);
  ASSERT_EQ(s->status, 200) << s->body;
  const std::string path = nlohmann::json::parse(s->body)["path"];
  EXPECT_EQ(path, fx().dir + "/view.toml");
  EXPECT_TRUE(std::filesystem::exists(path));
  auto e = c.Post("/api/export", "", "application/json");
  ASSERT_EQ(e->status, 200) << e->body;
  EXPECT_EQ(nlohmann::json::parse(e->body)["path"].get<std::string>().rfind(fx().dir + "/exports/", 0), 0u);
}

TEST(Server, SeveralClientsAtOnceAndClientsThatLeave) {
  const std::uint64_t seq = nlohmann::json::parse(fx().client().Get("/api/state")->body)["frame"];
  std::atomic<int> ok{0}, polled{0};
  std::vector<std::thread> tabs;
  for (int t = 0; t < 6; ++t)
    tabs.emplace_back([&, t] {
      auto c = fx().client();
      for (int i = 0; i < 5; ++i) {
        if (t % 2 == 0) {
          auto r = c.Post(
              "/api/input",
              R"([{"type": "move", "x": 300, "y": 200}, {"type": "wheel", "x": 300, "y": 200, "dy": 0.1}])",
              "application/json");
          if (r && r->status == 200) ++ok;
        } else {
          auto r = c.Get(("/api/frame?after=" + std::to_string(seq) + "&wait=3000").c_str());
          if (r && r->status == 200) ++polled;
        }
      }
    });
  // Tabs that close while their long poll waits.
  for (int i = 0; i < 4; ++i) raw("GET /api/frame?after=999999&wait=3000 HTTP/1.1\r\nHost: x\r\n\r\n", true);
  for (auto& t : tabs) t.join();
  EXPECT_EQ(ok.load(), 15);
  EXPECT_EQ(polled.load(), 15);
  EXPECT_EQ(fx().client().Get("/api/state")->status, 200);
}

TEST(Server, RefusesToListenBeyondLoopbackWithoutTheFlag) {
  ServerOptions o;
  o.host = "0.0.0.0";
  try {
    Server s(*fx().session, o);
    FAIL() << "accepted 0.0.0.0 without allow_remote";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--allow-remote"), std::string::npos);
  }
  EXPECT_TRUE(is_loopback("127.0.0.1"));
  EXPECT_FALSE(is_loopback("192.168.1.2"));
}

// Issue 14, defect 1: a path or a body that is not UTF-8, or a number no double holds, is a 400/404 answer,
// never an abort (the reply used to build JSON from the raw bytes and throw past every handler).
TEST(Server, BytesThatAreNotUtf8NeverKillTheServer) {
  EXPECT_NE(raw("GET /%ff HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n").find(" 404"), std::string::npos);
  EXPECT_NE(raw("GET /\xff\xfe HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n").find(" 40"), std::string::npos);
  auto c = fx().client();
  auto big = c.Post("/api/input", R"([{"type": "move", "x": 1e999, "y": 0}])", "application/json");
  ASSERT_TRUE(big);
  EXPECT_EQ(big->status, 400) << big->body;
  EXPECT_NO_THROW(EXPECT_TRUE(nlohmann::json::parse(big->body).is_object()));
  auto bad = c.Post("/api/input", "[{\"type\": \"text\", \"text\": \"\xff\xfe\"}]", "application/json");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400) << bad->body;
  EXPECT_NE(nlohmann::json::parse(bad->body)["error"].get<std::string>().find("not valid JSON"),
            std::string::npos);
  EXPECT_EQ(c.Get("/api/state")->status, 200);
}

// Defect 5: chunked bodies bypassed the body limit (httplib reads them whole); they are refused before
// reading.
TEST(Server, ChunkedBodiesAreRefusedBeforeTheyAreRead) {
  const std::string r =
      raw("POST /api/input HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
          "Transfer-Encoding: chunked\r\n\r\n2\r\n[]\r\n0\r\n\r\n");
  EXPECT_NE(r.find(" 411"), std::string::npos) << r;
  EXPECT_EQ(fx().client().Get("/api/state")->status, 200);
}

// Defect 8: a page elsewhere (another Origin, or a rebound DNS name as Host) cannot use the API.
TEST(Server, RefusesForeignHostAndOrigin) {
  EXPECT_NE(raw("GET /api/state HTTP/1.1\r\nHost: evil.example\r\n\r\n").find(" 403"), std::string::npos);
  EXPECT_NE(raw("GET /api/state HTTP/1.1\r\nHost: 127.evil.example:80\r\n\r\n").find(" 403"),
            std::string::npos);
  EXPECT_NE(raw("GET /api/state HTTP/1.1\r\n\r\n").find(" 400"), std::string::npos);
  auto c = fx().client();
  auto foreign =
      c.Post("/api/save-view", httplib::Headers{{"Origin", "http://evil.example"}}, "", "application/json");
  ASSERT_TRUE(foreign);
  EXPECT_EQ(foreign->status, 403);
  EXPECT_NE(foreign->body.find("Origin"), std::string::npos);
  const std::string own = "http://127.0.0.1:" + std::to_string(fx().port);
  auto mine = c.Get("/api/state", httplib::Headers{{"Origin", own}});
  ASSERT_TRUE(mine);
  EXPECT_EQ(mine->status, 200);
  EXPECT_TRUE(is_loopback("127.0.0.2"));
  EXPECT_TRUE(is_loopback("::1"));
  EXPECT_TRUE(is_loopback("localhost"));
  EXPECT_FALSE(is_loopback("127.evil.example"));
  EXPECT_FALSE(is_loopback("127.0.0.1.example"));
  EXPECT_FALSE(is_loopback("1270.0.0.1"));
  EXPECT_EQ(request_refusal("viewer.lan:8080", "", false, true), "");
}

// Defect 8: a second viewer on a taken port is refused (no SO_REUSEPORT sharing of requests).
TEST(Server, APortIsBoundOnce) {
  ServerOptions o;
  o.port = fx().port;
  Server second(*fx().session, o);
  try {
    second.bind();
    FAIL() << "a second server bound port " << o.port;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("in use"), std::string::npos) << e.what();
  }
}

// Defect 8: what the API writes is capped (views/ and exports/ each).
TEST(Server, WritesAreCapped) {
  const std::string views = fx().dir + "/views";
  std::filesystem::create_directories(views);
  for (std::size_t i = 0; i < kMaxSaved; ++i) std::ofstream(views + "/filler_" + std::to_string(i)) << "x";
  auto c = fx().client();
  auto s = c.Post("/api/save-view", "", "application/json");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->status, 409) << s->body;
  EXPECT_NE(s->body.find("cap"), std::string::npos) << s->body;
  std::filesystem::remove_all(views);
  auto again = c.Post("/api/save-view", "", "application/json");
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 200) << again->body;
}

namespace {

// What the server sends on s within `seconds` (until it closes, or the time passes); closed tells which.
std::string read_for(int s, int seconds, bool* closed = nullptr) {
  timeval tv{seconds, 0};
  ::setsockopt(s, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  std::string got;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::recv(s, buf, sizeof buf, 0);
    if (n > 0) {
      got.append(buf, static_cast<std::size_t>(n));
      continue;
    }
    if (closed) *closed = n == 0 || (errno != EAGAIN && errno != EWOULDBLOCK);
    return got;
  }
}

}  // namespace

// Issue 27, item 16: a slowloris client (one header line every 2 s: each read well within a per-read timeout)
// held a request thread for as long as it went on; 17 of them, or 40 waiting long polls, left every other
// request waiting 13–27 s. A plain request now answers promptly under both at once. The bound is a generous
// margin on the server's responsiveness under a denial-of-service pattern (the defect never answers within
// the client's 10 s), not a measure of speed.
TEST(Server, SlowClientsAndLongPollsDoNotStarveOtherRequests) {
  const std::uint64_t seq = nlohmann::json::parse(fx().client().Get("/api/state")->body)["frame"];
  std::vector<int> slow, polls;
  for (int i = 0; i < 17; ++i) {
    const int s = connect_raw();
    ASSERT_GE(s, 0);
    ::send(s, "GET /api/state HTTP/1.1\r\n", 25, MSG_NOSIGNAL);
    slow.push_back(s);
  }
  std::atomic<bool> done{false};
  std::thread trickle([&] {
    for (int k = 0; !done; ++k) {
      for (int s : slow) ::send(s, "X-Slow: 1\r\n", 11, MSG_NOSIGNAL);
      for (int t = 0; t < 20 && !done; ++t) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });
  const std::string poll =
      "GET /api/frame?after=" + std::to_string(seq + 1000) + "&wait=5000 HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  for (int i = 0; i < 40; ++i) {
    const int s = connect_raw();
    ASSERT_GE(s, 0);
    ::send(s, poll.data(), poll.size(), MSG_NOSIGNAL);
    polls.push_back(s);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto t0 = std::chrono::steady_clock::now();
  auto r = fx().client().Get("/api/state");
  const auto took = std::chrono::steady_clock::now() - t0;
  done = true;
  trickle.join();
  ASSERT_TRUE(r) << "no answer while slow clients and long polls were open";
  EXPECT_EQ(r->status, 200);
  EXPECT_LT(took, std::chrono::seconds(5));
  // Long polls past the cap are answered at once (503, Retry-After), not left holding threads.
  int refused = 0;
  for (int s : polls) {
    timeval tv{0, 200000};
    ::setsockopt(s, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    char buf[512];
    const ssize_t n = ::recv(s, buf, sizeof buf, MSG_PEEK);
    if (n > 0 && std::string(buf, static_cast<std::size_t>(n)).find(" 503") != std::string::npos) ++refused;
  }
  EXPECT_GE(refused, 20);
  for (int s : slow) ::close(s);
  for (int s : polls) ::close(s);
}

// Item 16: the whole head has a deadline, not each read: a client sending a header line every second is cut
// off within seconds (each line well inside the per-read timeout, it used to be kept for as long as it went
// on; the test gives up after 15 s).
TEST(Server, ASlowHeadIsCutOffWhole) {
  const int s = connect_raw();
  ASSERT_GE(s, 0);
  ::send(s, "GET /api/state HTTP/1.1\r\nHost: 127.0.0.1\r\n", 42, MSG_NOSIGNAL);
  bool closed = false;
  std::string got;
  for (int i = 0; i < 15 && !closed; ++i) {
    ::send(s, "X-Slow: 1\r\n", 11, MSG_NOSIGNAL);
    got += read_for(s, 1, &closed);
  }
  ::close(s);
  EXPECT_TRUE(closed) << "a head trickled for 15 s was never cut off";
  EXPECT_TRUE(got.empty() || got.find(" 408") != std::string::npos) << got;
  EXPECT_EQ(fx().client().Get("/api/state")->status, 200);
}

// Item 16: the connections one address may hold open are capped (64); past the cap it is answered 503 at
// once. The server may accept the 70 in another order than they connected, so the refused ones are counted.
TEST(Server, ConnectionsFromOnePeerAreCapped) {
  std::vector<int> held;
  for (int i = 0; i < 70; ++i) {
    const int s = connect_raw();
    ASSERT_GE(s, 0);
    held.push_back(s);
  }
  std::vector<bool> refused(held.size(), false);
  int n_refused = 0;
  for (int round = 0; round < 100 && n_refused < 6; ++round) {
    std::vector<pollfd> p;
    for (int s : held) p.push_back(pollfd{s, POLLIN, 0});
    ::poll(p.data(), p.size(), 100);
    for (std::size_t i = 0; i < held.size(); ++i) {
      if (refused[i] || !(p[i].revents & POLLIN)) continue;
      char buf[1024];
      const ssize_t n = ::recv(held[i], buf, sizeof buf, MSG_DONTWAIT);
      const std::string got = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "";
      if (got.find(" 503") != std::string::npos && got.find("Retry-After") != std::string::npos) {
        refused[i] = true;
        ++n_refused;
      }
    }
  }
  for (int s : held) ::close(s);
  // 70 − 64 = 6 on a quiet machine. On a loaded one the gate may accept the last connections only after the
  // first have hit their 4 s head timeout (408, closed), which frees room: fewer refusals, never more, and
  // never none (the old server refused no connection at all).
  EXPECT_GE(n_refused, 1);
  EXPECT_LE(n_refused, 6);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(fx().client().Get("/api/state")->status, 200);
}

// Issue 27, item 22: heads httplib read leniently (the first of two Host headers won, a line ending in a
// bare LF was skipped, a bare CR stayed inside a value) are refused with 400.
TEST(Server, AmbiguousHeadsAreRefused) {
  const std::string get = "GET /api/state HTTP/1.1\r\n";
  EXPECT_NE(raw(get + "Host: 127.0.0.1\r\n\r\n").find(" 200"), std::string::npos);
  for (const std::string& head : {
           get + "Host: 127.0.0.1\r\nHost: evil.example\r\n\r\n",
           get + "Host: 127.0.0.1\r\nhost: 127.0.0.1\r\n\r\n",
           get + "Host: 127.0.0.1\r\nContent-Length: 0\r\nContent-Length: 5\r\n\r\n",
           get + "Host: 127.0.0.1\r\nContent-Length: 0\r\nContent-Length: 0\r\n\r\n",
           get + "Host: 127.0.0.1\r\nX-A: a\rb\r\n\r\n",
           get + "Host: 127.0.0.1\rX-Evil: 1\r\n\r\n",
           get + "Host: 127.0.0.1\r\nX-A: 1\n\r\n",
           get + "Host: 127.0.0.1\r\nX-A: a%0Db\r\n\r\n",
           get + "Host: 127.0.0.1\r\n X-Folded: 1\r\n\r\n",
           get + "Host: 127.0.0.1\r\nContent-Length: -1\r\n\r\n",
           get + "Host: 127.0.0.1\r\nContent-Length: 0, 0\r\n\r\n",
       })
    EXPECT_NE(raw(head).find(" 400"), std::string::npos) << head;
  EXPECT_EQ(fx().client().Get("/api/state")->status, 200);
}

// Item 16: the gate reads ahead of a request; what it read past one head (a pipelined request) is answered
// next, on the same connection.
TEST(Server, PipelinedRequestsAreAllAnswered) {
  const int s = connect_raw();
  ASSERT_GE(s, 0);
  const std::string two =
      "GET /api/state HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"
      "GET /nope HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n";
  ::send(s, two.data(), two.size(), MSG_NOSIGNAL);
  bool closed = false;
  const std::string got = read_for(s, 10, &closed);
  ::close(s);
  EXPECT_EQ(got.find("HTTP/1.1 200"), 0u) << got;
  EXPECT_NE(got.find("HTTP/1.1 404"), std::string::npos) << got;
  EXPECT_TRUE(closed);
}

// Item 22, the checks themselves (the fuzz target fuzz_head drives them with any bytes).
TEST(Server, HeadChecksWithoutTheNetwork) {
  EXPECT_EQ(head_end("GET / HTTP/1.1\r\nHost: a\r\n"), std::string::npos);
  EXPECT_EQ(head_end("GET / HTTP/1.1\r\nHost: a\r\n\r\nbody"), 27u);
  EXPECT_EQ(head_end("GET / HTTP/1.1\nHost: a\n\nbody"), 24u);
  EXPECT_EQ(head_end("\r\n"), 2u);
  EXPECT_EQ(check_head("GET / HTTP/1.1\r\nHost: a\r\nX: 1\r\n\r\n").status, 0);
  EXPECT_EQ(check_head("GET / HTTP/1.1\r\nHost: a\r\n").status, 400);  // no blank line
  EXPECT_EQ(check_head("\r\n").status, 400);
  EXPECT_EQ(check_head("GET  / HTTP/1.1\r\n\r\n").status, 400);
  EXPECT_EQ(check_head("GET / HTTP/1.1\r\nX\0Y: 1\r\n\r\n").status, 400);
  EXPECT_EQ(check_head("GET / HTTP/1.1\r\nBad Name: 1\r\n\r\n").status, 400);
  std::string many = "GET / HTTP/1.1\r\n";
  for (int i = 0; i < 101; ++i) many += "X-" + std::to_string(i) + ": 1\r\n";
  EXPECT_EQ(check_head(many + "\r\n").status, 431);
  EXPECT_EQ(check_head("GET / HTTP/1.1\r\nX: " + std::string(kMaxHeadBytes, 'a') + "\r\n\r\n").status, 431);
  const std::string head = "GET / HTTP/1.1\r\nhOsT:  127.0.0.1:80 \r\nOrigin: http://x\r\n\r\n";
  EXPECT_EQ(first_header(head, "Host"), "127.0.0.1:80");
  EXPECT_EQ(first_header(head, "origin"), "http://x");
  EXPECT_EQ(first_header(head, "Content-Length"), "");
}
