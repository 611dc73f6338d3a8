// bag: what a ROS 1 recording holds (issue 11; replay, re-run and annotation build on the same
// reader, hs/io/bag.hpp).
#include "commands.hpp"

#include "hs/io/bag.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>

namespace hs::app {

int bag_info(const Context&, const BagInfoArgs& args) {
  const BagSummary b = summarize_bag(args.file);
  if (args.json) {
    nlohmann::json j;
    j["file"] = b.path.string();
    j["bytes"] = b.bytes;
    j["version"] = b.version;
    j["messages"] = b.messages;
    j["start_s"] = b.start;
    j["end_s"] = b.end;
    j["duration_s"] = b.duration();
    j["topics"] = nlohmann::json::array();
    for (const BagTopic& t : b.topics)
      j["topics"].push_back({{"topic", t.topic}, {"type", t.type}, {"messages", t.messages}, {"rate_hz", t.rate()}});
    j["warnings"] = b.warnings;
    std::printf("%s\n", j.dump(2).c_str());
    return kOk;
  }
  const double kb = static_cast<double>(b.bytes) / 1e3;
  std::printf("%s: ROS bag %u.%u, %.1f %s, %zu topics, %zu messages, %.2f s (%.3f .. %.3f)\n", b.path.string().c_str(),
              b.version / 100, b.version % 100, kb < 1e3 ? kb : kb / 1e3, kb < 1e3 ? "kB" : "MB", b.topics.size(),
              b.messages, b.duration(), b.start, b.end);
  std::size_t width = 5;
  for (const BagTopic& t : b.topics) width = std::max(width, t.topic.size());
  std::printf("  %-*s  %-36s %9s %10s\n", static_cast<int>(width), "topic", "type", "messages", "rate");
  for (const BagTopic& t : b.topics)
    std::printf("  %-*s  %-36s %9zu %7.1f Hz\n", static_cast<int>(width), t.topic.c_str(), t.type.c_str(), t.messages, t.rate());
  for (const std::string& w : b.warnings) std::fprintf(stderr, "bag info: warning: %s\n", w.c_str());
  return kOk;
}

}  // namespace hs::app
