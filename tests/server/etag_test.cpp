// ETags and If-None-Match (daemon/http/etag.hpp): the tag is a function of the body alone, and
// a conditional GET is answered 304 exactly when one of the listed tags (weak or strong) or *
// matches.
#include "daemon/http/etag.hpp"

#include <gtest/gtest.h>

namespace ala::daemon {
namespace {

HttpRequest with_if_none_match(const std::string& value) {
  HttpRequest r;
  r.method = "GET";
  r.headers.emplace_back("If-None-Match", value);
  return r;
}

HttpResponse ok(const std::string& body) {
  HttpResponse r;
  r.body = body;
  return r;
}

TEST(Etag, IsAQuotedHashOfTheBodyAlone) {
  EXPECT_EQ(etag_of(""), "\"cbf29ce484222325\"");  // FNV-1a 64's offset basis
  EXPECT_EQ(etag_of("{\"a\":1}"), etag_of("{\"a\":1}"));
  EXPECT_NE(etag_of("{\"a\":1}"), etag_of("{\"a\":2}"));
  EXPECT_EQ(etag_of("x").size(), 18u);
}

TEST(Etag, MatchesAListWeakTagsAndStar) {
  const std::string tag = etag_of("body");
  EXPECT_TRUE(etag_matches(tag, tag));
  EXPECT_TRUE(etag_matches("W/" + tag, tag));
  EXPECT_TRUE(etag_matches("\"0000000000000000\" ,\t" + tag + " ", tag));
  EXPECT_TRUE(etag_matches("*", tag));
  EXPECT_FALSE(etag_matches("\"0000000000000000\"", tag));
  EXPECT_FALSE(etag_matches("", tag));
  EXPECT_FALSE(etag_matches(tag.substr(1, 16), tag));  // unquoted is another tag
}

TEST(Etag, A200GetsItsTagAndAMatchingConditionA304WithoutBody) {
  const HttpResponse fresh = with_etag(HttpRequest{}, ok("genome"));
  EXPECT_EQ(fresh.status, 200);
  EXPECT_EQ(fresh.body, "genome");
  ASSERT_EQ(fresh.headers.size(), 2u);
  EXPECT_EQ(fresh.headers[0], (std::pair<std::string, std::string>{"ETag", etag_of("genome")}));
  EXPECT_EQ(fresh.headers[1], (std::pair<std::string, std::string>{"Cache-Control", "no-cache"}));

  const HttpResponse kept = with_etag(with_if_none_match(etag_of("genome")), ok("genome"));
  EXPECT_EQ(kept.status, 304);
  EXPECT_EQ(kept.body, "");
  EXPECT_EQ(kept.content_type, "");
  EXPECT_EQ(kept.headers, fresh.headers);

  const HttpResponse changed = with_etag(with_if_none_match(etag_of("old")), ok("genome"));
  EXPECT_EQ(changed.status, 200);
  EXPECT_EQ(changed.body, "genome");
}

TEST(Etag, ErrorsAreLeftAlone) {
  HttpResponse missing;
  missing.status = 404;
  missing.body = "{}";
  const HttpResponse r = with_etag(with_if_none_match("*"), missing);
  EXPECT_EQ(r.status, 404);
  EXPECT_TRUE(r.headers.empty());
}

}  // namespace
}  // namespace ala::daemon
