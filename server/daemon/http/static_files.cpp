#include "daemon/http/static_files.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <system_error>

namespace ala::daemon {
namespace {

namespace fs = std::filesystem;

const char* mime_type(const fs::path& p) {
  const std::string ext = p.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json" || ext == ".map") return "application/json";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".ico") return "image/x-icon";
  if (ext == ".woff2") return "font/woff2";
  if (ext == ".wasm") return "application/wasm";
  if (ext == ".txt") return "text/plain; charset=utf-8";
  return "application/octet-stream";
}

// True if `p` (canonical) is `root` or lies inside it.
bool inside(const fs::path& root, const fs::path& p) {
  auto r = root.begin();
  auto q = p.begin();
  for (; r != root.end(); ++r, ++q)
    if (q == p.end() || *r != *q) return false;
  return true;
}

std::optional<HttpResponse> read_file(const fs::path& root, const fs::path& candidate) {
  std::error_code ec;
  const fs::path real = fs::canonical(candidate, ec);
  if (ec || !inside(root, real) || !fs::is_regular_file(real, ec)) return std::nullopt;
  std::ifstream in(real, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream bytes;
  bytes << in.rdbuf();
  HttpResponse r;
  r.content_type = mime_type(real);
  r.body = bytes.str();
  // Vite names its assets by content hash; index.html must always be fetched afresh.
  r.headers.emplace_back("Cache-Control",
                         real.filename() == "index.html" ? "no-cache" : "public, max-age=3600");
  r.route = "static";
  return r;
}

}  // namespace

StaticFiles::StaticFiles(std::optional<fs::path> root) {
  std::error_code ec;
  if (root && fs::is_directory(*root, ec)) root_ = fs::canonical(*root, ec);
}

std::optional<HttpResponse> StaticFiles::serve(const std::string& path) const {
  if (!root_ || path.empty() || path.front() != '/') return std::nullopt;
  if (path.find('\0') != std::string::npos || path.find('\\') != std::string::npos)
    return std::nullopt;
  fs::path relative;
  std::size_t start = 1;
  while (start <= path.size()) {
    std::size_t end = path.find('/', start);
    if (end == std::string::npos) end = path.size();
    const std::string segment = path.substr(start, end - start);
    if (!segment.empty()) {
      if (segment.front() == '.') return std::nullopt;  // "..", "." and hidden files
      relative /= segment;
    }
    start = end + 1;
  }
  if (relative.empty()) return read_file(*root_, *root_ / "index.html");
  // No fallback to index.html: the dashboard routes by URL fragment, so an unknown path gets the
  // API's 404, never a page.
  return read_file(*root_, *root_ / relative);
}

std::optional<fs::path> default_web_dir() {
  std::error_code ec;
  if (const char* env = std::getenv("ALA_WEB"); env && *env && fs::is_directory(env, ec))
    return fs::path(env);
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "ala" / "web";
    if (fs::is_directory(installed, ec)) return installed;
  }
#ifdef ALA_SOURCE_WEB_DIR
  if (fs::is_directory(ALA_SOURCE_WEB_DIR, ec)) return fs::path(ALA_SOURCE_WEB_DIR);
#endif
  return std::nullopt;
}

}  // namespace ala::daemon
