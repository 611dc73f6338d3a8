#include "hs/io/bag.hpp"

#include "hs/common/error.hpp"
#include "io/bag_open.hpp"

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <mutex>
#include <set>

namespace hs {

namespace {

// A ROS 1 bag starts with this line; anything else is not a bag (rosbag's own message for a
// foreign file is about a missing version line deep in its reader).
constexpr char kMagic[] = "#ROSBAG V";

}  // namespace

namespace {
std::mutex& bag_plugin_mutex() {
  static std::mutex m;
  return m;
}
}  // namespace

SafeBag::SafeBag() {
  const std::lock_guard lock(bag_plugin_mutex());
  bag_.emplace();
}

SafeBag::~SafeBag() {
  const std::lock_guard lock(bag_plugin_mutex());
  bag_.reset();  // closes
}

void SafeBag::open(const std::string& file, std::uint32_t mode) {
  const std::lock_guard lock(bag_plugin_mutex());
  bag_->open(file, mode);
}

void SafeBag::close() {
  const std::lock_guard lock(bag_plugin_mutex());
  bag_->close();
}

void open_bag_for_reading(SafeBag& bag, const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError({name}, "no such bag file");
  {
    std::ifstream in(path, std::ios::binary);
    std::string head(sizeof kMagic - 1, '\0');
    if (!in.read(head.data(), static_cast<std::streamsize>(head.size())) || head != kMagic)
      throw InputError({name}, "not a ROS 1 bag (it does not start with \"#ROSBAG V\")");
  }
  try {
    bag.open(name, rosbag::bagmode::Read);
  } catch (...) {
    rethrow_as_bag_error(name);
  }
}

void rethrow_as_bag_error(const std::string& name) {
  try {
    throw;
  } catch (const InputError&) {
    throw;
  } catch (const rosbag::BagUnindexedException&) {
    throw InputError({name}, "the bag has no index (it was not closed: truncated, or the recorder was killed); "
                             "`rosbag reindex` can rebuild it");
  } catch (const rosbag::BagException& e) {
    throw InputError({name}, std::string("cannot read the bag (truncated or damaged?): ") + e.what());
  } catch (const std::exception& e) {  // e.g. a chunk that does not decompress
    throw InputError({name}, std::string("cannot read the bag: ") + e.what());
  }
}

BagSummary summarize_bag(const std::filesystem::path& path) {
  const std::string name = path.string();
  BagSummary out;
  out.path = path;
  SafeBag bag;
  open_bag_for_reading(bag, path);
  std::error_code ec;
  out.bytes = std::filesystem::file_size(path, ec);
  try {
    out.version = bag->getMajorVersion() * 100 + bag->getMinorVersion();
    rosbag::View view(*bag);
    struct Acc {
      std::set<std::string> types;
      std::size_t messages = 0;
      Seconds first = 0, last = 0;
    };
    std::map<std::string, Acc> topics;
    for (const rosbag::ConnectionInfo* c : view.getConnections()) topics[c->topic].types.insert(c->datatype);
    bool any = false;
    for (const rosbag::MessageInstance& m : view) {
      const Seconds t = m.getTime().toSec();
      Acc& a = topics[m.getTopic()];
      if (a.messages == 0) a.first = t;
      a.last = std::max(a.last, t);
      ++a.messages;
      if (!any || t < out.start) out.start = t;
      if (!any || t > out.end) out.end = t;
      any = true;
      ++out.messages;
    }
    for (const auto& [topic, a] : topics) {
      BagTopic t;
      t.topic = topic;
      for (const auto& type : a.types) t.type += (t.type.empty() ? "" : ",") + type;
      t.messages = a.messages;
      t.first = a.first;
      t.last = a.last;
      if (a.types.size() > 1) out.warnings.push_back(topic + ": messages of " + std::to_string(a.types.size()) + " types");
      if (a.messages == 0) out.warnings.push_back(topic + ": a connection without messages");
      out.topics.push_back(std::move(t));
    }
    if (!any) out.warnings.push_back("the bag holds no messages");
  } catch (...) {
    rethrow_as_bag_error(name);
  }
  bag.close();
  return out;
}

}  // namespace hs
