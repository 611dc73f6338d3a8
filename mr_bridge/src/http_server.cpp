#include "hs/mr/http_server.hpp"

#include "hs/common/error.hpp"
#include "hs/params/yaml.hpp"  // read_text_file

#include <nlohmann/json.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace hs::mr {

namespace {

std::string content_type_of(const std::filesystem::path& p) {
  const std::string ext = p.extension().string();
  if (ext == ".urdf" || ext == ".xml") return "application/xml";
  if (ext == ".stl") return "model/stl";
  if (ext == ".json") return "application/json";
  if (ext == ".dae") return "model/vnd.collada+xml";
  if (ext == ".png") return "image/png";
  // the web client: module scripts need a JavaScript type, browsers refuse them otherwise
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  return "application/octet-stream";
}

void send_all(int fd, const std::string& data) {
  std::size_t sent = 0;
  while (sent < data.size()) {
    const ssize_t n = ::send(fd, data.data() + sent, data.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) return;  // the client went away
    sent += static_cast<std::size_t>(n);
  }
}

void set_timeout(int fd, int seconds) {
  timeval tv{seconds, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
}

}  // namespace

HttpServer::HttpServer(const std::string& bind, int port) {
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
  if (listen_fd_ < 0) throw std::runtime_error(std::string("http: socket: ") + std::strerror(errno));
  const int one = 1;
  ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::inet_pton(AF_INET, bind.c_str(), &addr.sin_addr) != 1) {
    ::close(listen_fd_);
    throw std::runtime_error("http: bad bind address '" + bind + "' (expected an IPv4 address)");
  }
  if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(listen_fd_, 16) != 0) {
    const std::string err = std::strerror(errno);
    ::close(listen_fd_);
    throw std::runtime_error("http: cannot listen on " + bind + ":" + std::to_string(port) + ": " + err);
  }
  socklen_t len = sizeof addr;
  ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len);
  port_ = ntohs(addr.sin_port);
  thread_ = std::thread([this] { run(); });
}

HttpServer::~HttpServer() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  ::close(listen_fd_);
}

void HttpServer::set_document(const std::string& path, std::string content, std::string content_type) {
  auto doc = std::make_shared<const Document>(Document{std::move(content), std::move(content_type)});
  std::lock_guard lock(mutex_);
  docs_[path] = std::move(doc);
}

std::vector<AssetRef> HttpServer::add_directory(const std::string& prefix, const std::filesystem::path& dir,
                                                const std::string& base_url) {
  std::vector<AssetRef> refs;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw InputError({dir.string()}, "asset folder not found");
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    std::string content = read_text_file(f);
    const std::string rel = std::filesystem::relative(f, dir).generic_string();
    AssetRef ref{rel, base_url + rel, content_version(content), content.size()};
    set_document(prefix + rel, std::move(content), content_type_of(f));
    refs.push_back(std::move(ref));
  }
  return refs;
}

void HttpServer::set_redirect(const std::string& path, const std::string& location) {
  auto doc = std::make_shared<const Document>(Document{"moved to " + location + "\n", "text/plain", location});
  std::lock_guard lock(mutex_);
  docs_[path] = std::move(doc);
}

void HttpServer::run() {
  while (!stop_) {
    pollfd p{listen_fd_, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) continue;
    const int fd = ::accept(listen_fd_, nullptr, nullptr);
    if (fd < 0) continue;
    set_timeout(fd, 2);
    handle(fd);
    ::close(fd);
  }
}

void HttpServer::handle(int fd) {
  std::string request;
  char buf[2048];
  while (request.find("\r\n\r\n") == std::string::npos && request.size() < 8192) {
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) return;
    request.append(buf, static_cast<std::size_t>(n));
  }
  ++requests_;
  std::istringstream line(request.substr(0, request.find("\r\n")));
  std::string method, target, version;
  line >> method >> target >> version;
  auto respond = [&](int status, const char* reason, const std::string& type, const std::string& body, bool head,
                     const std::string& location = {}) {
    std::string out = "HTTP/1.0 " + std::to_string(status) + " " + reason + "\r\n";
    if (!location.empty()) out += "Location: " + location + "\r\n";
    out += "Content-Type: " + type + "\r\nContent-Length: " + std::to_string(body.size()) + "\r\n";
    out += "Access-Control-Allow-Origin: *\r\nCache-Control: no-cache\r\nConnection: close\r\n\r\n";
    if (!head) out += body;
    send_all(fd, out);
  };
  if (method != "GET" && method != "HEAD") return respond(405, "Method Not Allowed", "text/plain", "GET or HEAD only\n", false);
  const std::string path = target.substr(0, target.find('?'));
  std::shared_ptr<const Document> doc;
  {
    std::lock_guard lock(mutex_);
    if (const auto it = docs_.find(path); it != docs_.end()) doc = it->second;
  }
  if (!doc) return respond(404, "Not Found", "text/plain", "not found\n", method == "HEAD");
  if (!doc->location.empty())
    return respond(301, "Moved Permanently", doc->type, doc->content, method == "HEAD", doc->location);
  respond(200, "OK", doc->type, doc->content, method == "HEAD");
}

RobotDescription serve_robot_assets(HttpServer& server, const std::filesystem::path& urdf, const std::string& host,
                                    const std::string& robot, const std::vector<std::string>& joints) {
  if (!std::filesystem::is_regular_file(urdf)) throw InputError({urdf.string()}, "URDF not found");
  const std::string base = "http://" + host + ":" + std::to_string(server.port()) + "/robot/";
  const auto refs = server.add_directory("/robot/", urdf.parent_path(), base);
  nlohmann::json manifest = nlohmann::json::array();
  RobotDescription d;
  for (const auto& r : refs) {
    manifest.push_back({{"path", r.path}, {"url", r.url}, {"version", r.version}, {"bytes", r.bytes}});
    if (r.path == urdf.filename().string()) d.urdf = r;
  }
  const std::string text = manifest.dump(1);
  server.set_document("/robot/manifest.json", text, "application/json");
  d.robot = robot;
  d.assets_base = base;
  d.manifest_url = base + "manifest.json";
  d.manifest_version = content_version(text);
  d.asset_count = refs.size();
  d.joints = joints;
  return d;
}

namespace {

/// A listed file name: relative, forward slashes, no empty, "." or ".." parts, no backslash.
bool plain_relative(const std::string& name) {
  if (name.empty() || name.front() == '/' || name.find('\\') != std::string::npos) return false;
  std::size_t from = 0;
  while (from <= name.size()) {
    const std::size_t to = std::min(name.find('/', from), name.size());
    const std::string part = name.substr(from, to - from);
    if (part.empty() || part == "." || part == "..") return false;
    from = to + 1;
  }
  return true;
}

}  // namespace

std::size_t serve_web_client(HttpServer& server, const std::filesystem::path& dir) {
  const std::filesystem::path list = dir / "files.json";
  if (!std::filesystem::is_regular_file(list)) throw InputError({list.string()}, "web client file list not found");
  nlohmann::json files;
  try {
    files = nlohmann::json::parse(read_text_file(list));
  } catch (const nlohmann::json::exception& e) {
    throw InputError({list.string()}, std::string("not JSON: ") + e.what());
  }
  if (!files.is_object() || !files.contains("page") || !files["page"].is_array())
    throw InputError({list.string()}, "expected {\"page\": [names], \"node_modules\": [names]}");
  // everything is read first: a missing file leaves the server as it was
  std::vector<std::pair<std::string, std::filesystem::path>> served;  // URL path, file
  for (const char* group : {"page", "node_modules"}) {
    if (!files.contains(group)) continue;
    if (!files[group].is_array())
      throw InputError({list.string()}, std::string("\"") + group + "\": expected an array of file names");
    const std::filesystem::path root = std::string(group) == "page" ? dir : dir / "node_modules";
    const std::string url_root = std::string(group) == "page" ? "/client/" : "/client/node_modules/";
    for (const auto& entry : files[group]) {
      if (!entry.is_string() || !plain_relative(entry.get<std::string>()))
        throw InputError({list.string()},
                         std::string("\"") + group + "\": " + entry.dump() + " is not a plain relative file name");
      const std::string name = entry.get<std::string>();
      if (std::string(group) == "page" && name.starts_with("node_modules/"))
        throw InputError({list.string()}, "\"page\": '" + name + "': list node_modules files under \"node_modules\"");
      const std::filesystem::path f = root / name;
      if (!std::filesystem::is_regular_file(f))
        throw InputError({f.string()},
                         std::string("web client file not found") +
                             (std::string(group) == "node_modules" ? " (run `npm ci` in " + dir.string() + ")" : ""));
      served.emplace_back(url_root + name, f);
    }
  }
  std::vector<std::pair<std::string, std::string>> contents;
  for (const auto& [path, f] : served) contents.emplace_back(path, read_text_file(f));
  for (std::size_t i = 0; i < served.size(); ++i) {
    const std::string type = content_type_of(served[i].second);
    if (served[i].first == "/client/index.html") server.set_document("/client/", contents[i].second, type);
    server.set_document(contents[i].first, std::move(contents[i].second), type);
  }
  server.set_redirect("/client", "/client/");
  return served.size();
}

HttpResponse http_get(int port, const std::string& path, const std::string& method) {
  HttpResponse r;
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return r;
  set_timeout(fd, 5);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    ::close(fd);
    return r;
  }
  send_all(fd, method + " " + path + " HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n");
  std::string all;
  char buf[4096];
  for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;) all.append(buf, static_cast<std::size_t>(n));
  ::close(fd);
  const auto end = all.find("\r\n\r\n");
  if (end == std::string::npos) return r;
  r.headers = all.substr(0, end);
  r.body = all.substr(end + 4);
  if (r.headers.size() > 12) r.status = std::atoi(r.headers.c_str() + 9);
  return r;
}

}  // namespace hs::mr
