// StaticFiles serves the web dashboard's built assets (web/dist) from one directory: "/" is
// index.html, other paths name files (the dashboard routes by URL fragment, so there is no
// fallback page), and nothing outside the directory is ever read ("..", hidden names and
// symlinks out of it are refused). Immutable once built; thread-safe.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "daemon/http/http_message.hpp"

namespace ala::daemon {

class StaticFiles {
 public:
  // No directory: nothing is served.
  explicit StaticFiles(std::optional<std::filesystem::path> root);

  // The response for GET `path`, or std::nullopt when no file answers it.
  std::optional<HttpResponse> serve(const std::string& path) const;
  const std::optional<std::filesystem::path>& root() const { return root_; }

 private:
  std::optional<std::filesystem::path> root_;  // canonical
};

// The dashboard directory when --web is not given: the first that exists of $ALA_WEB,
// <exe dir>/../share/ala/web and the source tree's web/dist.
std::optional<std::filesystem::path> default_web_dir();

}  // namespace ala::daemon
