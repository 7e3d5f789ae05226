// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The issue catalog, and the internal pieces that no well-formed stream can
// reach (the decoder guarantees indices in range) or that are easiest to test
// alone: base64, percent escapes, number formatting, JSON pointers.
#include <gtest/gtest.h>

#include <cctype>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include "issues.h"
#include "json_util.h"
#include "resources.h"
#include "rules.h"
#include "test_assets.h"

namespace splinemesh::validator {
namespace {

TEST(Catalog, CodesAreUniqueStableAndOrdered) {
  const auto& catalog = IssueCatalog();
  ASSERT_EQ(catalog.size(), size_t(IssueCode::kNumIssueCodes));
  std::set<std::string> codes;
  for (size_t i = 0; i < catalog.size(); ++i) {
    const IssueType& t = catalog[i];
    EXPECT_EQ(size_t(t.id), i) << t.code;
    EXPECT_TRUE(codes.insert(t.code).second) << "duplicate " << t.code;
    for (const char* c = t.code; *c; ++c) {
      EXPECT_TRUE(std::isupper(static_cast<unsigned char>(*c)) || std::isdigit(static_cast<unsigned char>(*c)) ||
                  *c == '_')
          << t.code;
    }
    EXPECT_NE(std::string(t.message), "") << t.code;
    EXPECT_NE(std::string(t.description), "") << t.code;
    EXPECT_EQ(FindIssueType(t.code), &t);
    // Extension rules carry the prefix; nothing else does.
    const bool ext_rule = t.id >= IssueCode::kExtUndeclaredExtension;
    EXPECT_EQ(std::string(t.code).rfind("EXT_BSPLINE_", 0) == 0, ext_rule) << t.code;
  }
  EXPECT_EQ(FindIssueType("NO_SUCH_CODE"), nullptr);
}

TEST(Catalog, MarkdownHasOneRowPerCode) {
  const std::string md = IssueCatalogMarkdown();
  EXPECT_EQ(md.rfind("| Code | Severity | Location | Message | Rule |\n|---|---|---|---|---|\n", 0), 0u) << md;
  size_t rows = 0;
  for (size_t at = md.find("\n| `"); at != std::string::npos; at = md.find("\n| `", at + 1)) ++rows;
  EXPECT_EQ(rows, IssueCatalog().size());
  EXPECT_NE(md.find("| `EXT_BSPLINE_STREAM_DECODE_FAILED` | Error | JSON pointer |"), std::string::npos);
  EXPECT_NE(md.find("| `GLB_INVALID_MAGIC` | Error | byte offset |"), std::string::npos);
  EXPECT_NE(md.find("| `EXT_BSPLINE_UNKNOWN_MODE` | Information |"), std::string::npos);
}

// The spec's issue table is the catalog's Markdown, byte for byte (after a
// catalog change: splinemesh validate --list-issues into spec/README.md).
TEST(Catalog, SpecTableIsTheCatalog) {
  std::ifstream f(std::string(SPLINEMESH_SOURCE_DIR) + "/spec/README.md");
  ASSERT_TRUE(f) << "cannot read spec/README.md";
  const std::string spec((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const std::string begin = "<!-- BEGIN GENERATED: splinemesh validate --list-issues -->\n";
  const std::string end = "<!-- END GENERATED -->";
  const size_t a = spec.find(begin), b = spec.find(end);
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  ASSERT_LT(a, b);
  EXPECT_EQ(spec.substr(a + begin.size(), b - a - begin.size()), IssueCatalogMarkdown());
}

TEST(Catalog, FormatFillsNamedPlaceholders) {
  EXPECT_EQ(FormatIssueMessage(IssueCode::kExtPositionCountMismatch, {{"count", "5"}, {"expected", "4"}}),
            "POSITION accessor count (5) does not match the decoded vertex count (4).");
  // Values are inserted verbatim, never re-expanded.
  EXPECT_EQ(FormatIssueMessage(IssueCode::kUnresolvedReference, {{"index", "{index}"}}),
            "Unresolved reference: {index}.");
}

TEST(Rules, DecodedIndexOutOfRangeIsFound) {
  Mesh mesh;
  mesh.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  mesh.indices = {0, 1, 2, 0, 2, 3};
  DecodedStream s;
  FindIndexOutOfRange(mesh, &s);
  EXPECT_TRUE(s.index_out_of_range);
  EXPECT_EQ(s.bad_index_position, 5u);
  EXPECT_EQ(s.bad_index_value, 3u);
  mesh.indices.resize(3);
  DecodedStream ok;
  FindIndexOutOfRange(mesh, &ok);
  EXPECT_FALSE(ok.index_out_of_range);
}

TEST(Rules, Base64) {
  std::vector<uint8_t> out;
  ASSERT_TRUE(DecodeBase64("xxTWFu", 2, &out));
  EXPECT_EQ(std::string(out.begin(), out.end()), "Man");
  ASSERT_TRUE(DecodeBase64("TWE=", 0, &out));
  EXPECT_EQ(std::string(out.begin(), out.end()), "Ma");
  ASSERT_TRUE(DecodeBase64("TQ==", 0, &out));
  EXPECT_EQ(std::string(out.begin(), out.end()), "M");
  ASSERT_TRUE(DecodeBase64("TQ", 0, &out));  // padding optional
  EXPECT_EQ(std::string(out.begin(), out.end()), "M");
  ASSERT_TRUE(DecodeBase64("", 0, &out));
  EXPECT_TRUE(out.empty());
  EXPECT_FALSE(DecodeBase64("T", 0, &out));
  EXPECT_FALSE(DecodeBase64("TQ=", 0, &out));
  EXPECT_FALSE(DecodeBase64("T Q=", 0, &out));
  EXPECT_FALSE(DecodeBase64("TQ==TQ==", 0, &out));
  const std::vector<uint8_t> all = [] {
    std::vector<uint8_t> v;
    for (int i = 0; i < 256; ++i) v.push_back(uint8_t(i));
    return v;
  }();
  ASSERT_TRUE(DecodeBase64(test::Base64(all), 0, &out));
  EXPECT_EQ(out, all);
}

TEST(Rules, PercentDecode) {
  std::string out;
  ASSERT_TRUE(PercentDecode("a%20b%2Fc", &out));
  EXPECT_EQ(out, "a b/c");
  EXPECT_FALSE(PercentDecode("a%2", &out));
  EXPECT_FALSE(PercentDecode("a%", &out));
  EXPECT_FALSE(PercentDecode("a%zz", &out));
}

TEST(Rules, NumberFormattingRoundTrips) {
  EXPECT_EQ(FormatDouble(0.1), "0.1");
  EXPECT_EQ(FormatDouble(-2), "-2");
  EXPECT_EQ(FormatFloat(0.1f), "0.1");
  EXPECT_EQ(FormatFloat(1.61803395f), "1.618034");
}

TEST(Rules, JsonPointersAndValues) {
  EXPECT_EQ(PointerAppend("/a", "b/c~d"), "/a/b~1c~0d");
  EXPECT_EQ(PointerAppend("", uint64_t(3)), "/3");
  EXPECT_EQ(ValueForMessage(Json::parse("[1,[2]]")), "[...]");
  EXPECT_EQ(ValueForMessage(Json("x")), "'x'");
  EXPECT_EQ(ValueForMessage(Json(1.5)), "1.5");
  EXPECT_EQ(ValueForMessage(Json(std::string(100, 'a'))), "'" + std::string(64, 'a') + "...'");
  uint64_t v = 0;
  EXPECT_TRUE(AsUint(Json(0), &v));
  EXPECT_TRUE(AsUint(Json::parse("18446744073709551615"), &v));
  EXPECT_EQ(v, 18446744073709551615ull);
  EXPECT_FALSE(AsUint(Json(-1), &v));
  EXPECT_FALSE(AsUint(Json(1.0), &v));
  EXPECT_FALSE(AsUint(Json("1"), &v));
}

}  // namespace
}  // namespace splinemesh::validator
