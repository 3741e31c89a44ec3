#include "viewer/input.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/error.hpp"

namespace vb::viewer {
namespace {

EventType type_of(const std::string& s, std::size_t i) {
  if (s == "move") return EventType::move;
  if (s == "down") return EventType::down;
  if (s == "up") return EventType::up;
  if (s == "wheel") return EventType::wheel;
  if (s == "key_down") return EventType::key_down;
  if (s == "key_up") return EventType::key_up;
  if (s == "text") return EventType::text;
  throw Error("event " + std::to_string(i) + ": unknown type \"" + s +
              "\" (move, down, up, wheel, key_down, key_up, text)");
}

float number(const nlohmann::json& e, const char* key, std::size_t i, float lo, float hi) {
  if (!e.contains(key)) throw Error("event " + std::to_string(i) + " lacks \"" + key + "\"");
  const auto& v = e[key];
  if (!v.is_number()) throw Error("event " + std::to_string(i) + ": \"" + key + "\" must be a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw Error("event " + std::to_string(i) + ": \"" + key + "\" must be finite");
  return static_cast<float>(std::clamp(d, static_cast<double>(lo), static_cast<double>(hi)));
}

std::string text_field(const nlohmann::json& e, const char* key, std::size_t i) {
  if (!e.contains(key) || !e[key].is_string())
    throw Error("event " + std::to_string(i) + ": \"" + key + "\" must be a string");
  std::string s = e[key].get<std::string>();
  if (s.empty() || s.size() > 64)
    throw Error("event " + std::to_string(i) + ": \"" + key + "\" must be 1–64 bytes");
  return s;
}

}  // namespace

std::vector<InputEvent> parse_events(const nlohmann::json& j, int width, int height) {
  const nlohmann::json* arr = &j;
  if (j.is_object()) {
    if (!j.contains("events")) throw Error("input must be an array of events or {\"events\": [...]}");
    arr = &j["events"];
  }
  if (!arr->is_array()) throw Error("input must be an array of events or {\"events\": [...]}");
  if (arr->size() > kMaxEvents)
    throw Error("too many events (" + std::to_string(arr->size()) + "); send at most " +
                std::to_string(kMaxEvents) + " at a time");
  std::vector<InputEvent> out;
  out.reserve(arr->size());
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const auto& e = (*arr)[i];
    if (!e.is_object() || !e.contains("type") || !e["type"].is_string())
      throw Error("event " + std::to_string(i) + " must be an object with a \"type\" string");
    InputEvent ev;
    ev.type = type_of(e["type"].get<std::string>(), i);
    for (const char* m : {"ctrl", "shift", "alt"})
      if (e.contains(m)) {
        if (!e[m].is_boolean())
          throw Error("event " + std::to_string(i) + ": \"" + m + "\" must be true or false");
        (m[0] == 'c' ? ev.ctrl : m[0] == 's' ? ev.shift : ev.alt) = e[m].get<bool>();
      }
    switch (ev.type) {
      case EventType::down:
      case EventType::up:
        if (e.contains("button")) {
          if (!e["button"].is_number_integer() || e["button"].get<long long>() < 0 ||
              e["button"].get<long long>() > 2)
            throw Error("event " + std::to_string(i) + ": \"button\" must be 0, 1 or 2");
          ev.button = e["button"].get<int>();
        }
        [[fallthrough]];
      case EventType::move:
        ev.x = number(e, "x", i, 0, static_cast<float>(width - 1));
        ev.y = number(e, "y", i, 0, static_cast<float>(height - 1));
        break;
      case EventType::wheel:
        ev.x = number(e, "x", i, 0, static_cast<float>(width - 1));
        ev.y = number(e, "y", i, 0, static_cast<float>(height - 1));
        ev.dy = number(e, "dy", i, -20, 20);
        break;
      case EventType::key_down:
      case EventType::key_up:
        ev.key = text_field(e, "key", i);
        break;
      case EventType::text:
        ev.text = text_field(e, "text", i);
        break;
    }
    out.push_back(std::move(ev));
  }
  return out;
}

std::vector<InputEvent> parse_events_text(const std::string& text, int width, int height) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // parse_error (syntax, invalid UTF-8) and out_of_range (a number such as 1e999 that no double holds).
    throw Error(std::string("input is not valid JSON: ") + e.what());
  }
  return parse_events(j, width, height);
}

}  // namespace vb::viewer
