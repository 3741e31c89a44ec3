#pragma once
// Input events as the browser sends them (and as recorded sequences store them): JSON objects
//   {"type": "move"|"down"|"up", "x": px, "y": px, "button": 0|1|2}
//   {"type": "wheel", "x": px, "y": px, "dy": notches (positive: away from the user, i.e. zoom in)}
//   {"type": "key_down"|"key_up", "key": DOM KeyboardEvent.key, e.g. "ArrowLeft", "Enter", "a"}
//   {"type": "text", "text": UTF-8 characters typed}
// with optional "ctrl", "shift", "alt" booleans. Positions are in pixels of the rendered frame.
#include <cstddef>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

namespace vb::viewer {

enum class EventType { move, down, up, wheel, key_down, key_up, text };

struct InputEvent {
  EventType type = EventType::move;
  float x = 0, y = 0;  // px
  int button = 0;      // 0 left, 1 right, 2 middle
  float dy = 0;        // wheel notches
  std::string key;     // key events
  std::string text;    // text events
  bool ctrl = false, shift = false, alt = false;
};

// At most this many events per request; each text at most 64 bytes.
constexpr std::size_t kMaxEvents = 2000;

// `j` is an array of events or {"events": [...]}. Throws vb::Error naming the first bad event (index, field,
// what is allowed). Positions outside the frame are clamped to it.
std::vector<InputEvent> parse_events(const nlohmann::json& j, int width, int height);
// Parses JSON text (a request body or a recorded file).
std::vector<InputEvent> parse_events_text(const std::string& text, int width, int height);

}  // namespace vb::viewer
