#pragma once

// The one way `vil` reads a recording's samples as messages: one pass in
// recording order, each sample of a topic with a handler decoded into the
// topic's type and handed to it. A sample that does not decode is counted,
// per topic, and left out; the caller says what that does to its figures.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "vil/dds/cdr.hpp"
#include "vil/recording/recording.hpp"

namespace vil::front {

class RecordingDecoder {
 public:
  template <class T>
  RecordingDecoder& on(std::string_view topic, std::function<void(const T&, const recording::RecordedSample&)> fn) {
    auto message = std::make_shared<T>();
    handlers_[std::string(topic)] = [message, fn = std::move(fn)](const recording::RecordedSample& s) {
      if (!dds::from_cdr(s.data, *message)) return false;
      fn(*message, s);
      return true;
    };
    return *this;
  }
  // Every sample, decoded or not, before its handler (a stream's sequence numbers).
  RecordingDecoder& on_any(std::function<void(const recording::RecordedSample&)> fn) {
    any_ = std::move(fn);
    return *this;
  }

  core::Status read(recording::RecordingReader& reader) {
    return reader.for_each("", [&](const recording::RecordedSample& s) {
      if (any_) any_(s);
      const auto it = handlers_.find(s.topic);
      if (it != handlers_.end() && !it->second(s)) ++undecodable_[s.topic];
      return true;
    });
  }

  const std::map<std::string, std::uint64_t>& undecodable() const { return undecodable_; }
  // "N on TOPIC, ..." or empty when every sample decoded.
  std::string undecodable_summary() const {
    std::string out;
    for (const auto& [topic, n] : undecodable_) out += (out.empty() ? "" : ", ") + std::to_string(n) + " on " + topic;
    return out;
  }

 private:
  std::map<std::string, std::function<bool(const recording::RecordedSample&)>> handlers_;
  std::function<void(const recording::RecordedSample&)> any_;
  std::map<std::string, std::uint64_t> undecodable_;
};

}  // namespace vil::front
