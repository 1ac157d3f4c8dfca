// common/fields.h: the one field-splitting rule of the CSV and TSV readers.
#include "noisevsl/common/fields.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <string_view>
#include <vector>

namespace noisevsl {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(SplitQuotedFields, QuotesEscapedQuotesAndATrailingDelimiter) {
  auto f = SplitQuotedFields(R"(a,"b,c","say ""hi""",)", FieldRule{});
  ASSERT_TRUE(f.ok()) << f.status().message();
  EXPECT_THAT(*f, ElementsAre("a", "b,c", "say \"hi\"", ""));
  auto empty = SplitQuotedFields("", FieldRule{});
  ASSERT_TRUE(empty.ok());
  EXPECT_THAT(*empty, ElementsAre(""));
}

TEST(SplitQuotedFields, TrimOnlyWhenAsked) {
  FieldRule trim;
  trim.trim = true;
  trim.delimiter = ';';
  auto t = SplitQuotedFields(R"( a ; "b" ;c)", trim);
  ASSERT_TRUE(t.ok()) << t.status().message();
  EXPECT_THAT(*t, ElementsAre("a", "b", "c"));
  FieldRule keep;
  keep.delimiter = ';';
  auto k = SplitQuotedFields(" a ;c", keep);
  ASSERT_TRUE(k.ok());
  EXPECT_THAT(*k, ElementsAre(" a ", "c"));
  // Without trimming, blanks before a quote make the field unquoted; after one, an error.
  EXPECT_THAT(SplitQuotedFields("\"b\" ;c", keep).status().message(),
              HasSubstr("field 1: text after the closing quote at column 4"));
}

TEST(SplitQuotedFields, UnclosedQuoteAndTooManyFieldsAreErrors) {
  EXPECT_THAT(SplitQuotedFields("a,\"b", FieldRule{}).status().message(),
              HasSubstr("field 2: the quote at column 3 does not close"));
  FieldRule two;
  two.max_fields = 2;
  EXPECT_TRUE(SplitQuotedFields("a,b", two).ok());
  EXPECT_THAT(SplitQuotedFields("a,b,c", two).status().message(), HasSubstr("more than 2 fields"));
}

TEST(SplitPlainFields, ViewsAndTheOneFieldTooMany) {
  std::vector<std::string_view> out = {"stale"};
  SplitPlainFields("a\t\"b\"\t", '\t', &out);
  EXPECT_THAT(out, ElementsAre("a", "\"b\"", ""));
  SplitPlainFields("1;2;3;4", ';', &out, 2);
  EXPECT_EQ(out.size(), 3u);  // max_fields + 1: the caller sees the line is too wide
  EXPECT_EQ(TrimBlanks(" \t x y\r "), "x y");
}

}  // namespace
}  // namespace noisevsl
