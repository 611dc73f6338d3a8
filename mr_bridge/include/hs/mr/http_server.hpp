// A small HTTP/1.0 file server on its own thread for what is too large for MQTT (BUILD_NOTES:
// WebSocket messages of 4 KB and more crawl): the URDF, its meshes, the parameter table, and the
// reference web client (mr_bridge/web_client/, the files its files.json lists). It serves
// only documents it was given (held in memory, looked up by exact path — nothing from the file
// system at request time, so no path can escape), GET and HEAD only, one request per connection,
// with `Access-Control-Allow-Origin: *` for browser clients.
#pragma once

#include "hs/mr/codec.hpp"

#include <atomic>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace hs::mr {

class HttpServer {
 public:
  /// Listens on `bind`:`port` (0: any free port); throws std::runtime_error when it cannot.
  HttpServer(const std::string& bind, int port);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  int port() const { return port_; }

  /// Serves `content` at `path` ("/params.json"), replacing what was there.
  void set_document(const std::string& path, std::string content, std::string content_type);
  /// Serves every regular file under `dir` at `prefix` + its relative path ("/robot/meshes/a.stl");
  /// returns their references (URLs built on `base_url`, which ends in `prefix`). Throws InputError
  /// when the folder cannot be read.
  std::vector<AssetRef> add_directory(const std::string& prefix, const std::filesystem::path& dir,
                                      const std::string& base_url);
  /// Answers `path` ("/client") with a 301 redirect to `location` ("/client/").
  void set_redirect(const std::string& path, const std::string& location);

  long requests() const { return requests_; }

 private:
  struct Document {
    std::string content, type;
    std::string location;  // non-empty: a redirect
  };
  void run();
  void handle(int fd);

  int listen_fd_ = -1;
  int port_ = 0;
  std::mutex mutex_;  // guards docs_
  std::map<std::string, std::shared_ptr<const Document>> docs_;
  std::atomic<bool> stop_{false};
  std::atomic<long> requests_{0};
  std::thread thread_;
};

/// Serves the robot's folder (the URDF's folder: the URDF and its meshes) at /robot/ plus a
/// manifest at /robot/manifest.json, and returns the description that announces them, with URLs on
/// `host` (the name clients reach this machine by). Throws InputError when the URDF is missing.
RobotDescription serve_robot_assets(HttpServer& server, const std::filesystem::path& urdf, const std::string& host,
                                    const std::string& robot, const std::vector<std::string>& joints);

/// Serves the reference web client at /client/ (docs/web_client.md): `dir` holds files.json,
/// `{"page":[...], "node_modules":[...]}`, the page's own files (relative to `dir`) and the files it
/// imports from `dir`/node_modules — only those, read once now, so nothing else of the folder (nor
/// of node_modules) can be fetched. /client/ is index.html. Returns the number of files; throws
/// InputError naming the file when files.json is missing or bad, or a listed file is missing or
/// not a plain relative path inside `dir` (node_modules missing: run `npm ci` there).
std::size_t serve_web_client(HttpServer& server, const std::filesystem::path& dir);

/// A minimal blocking HTTP GET on 127.0.0.1 (tests, tools): the status code and the body.
struct HttpResponse {
  int status = 0;
  std::string headers, body;
};
HttpResponse http_get(int port, const std::string& path, const std::string& method = "GET");

}  // namespace hs::mr
