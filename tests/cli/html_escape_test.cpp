#include "cli/html_escape.hpp"

#include <gtest/gtest.h>

namespace aerie::cli {
namespace {

TEST(HtmlEscape, ReplacesTheFiveCharactersOfMarkup) {
  EXPECT_EQ(html_escape("a<b>&\"'"), "a&lt;b&gt;&amp;&quot;&#39;");
  EXPECT_EQ(html_escape("<script>alert('x')</script>"),
            "&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt;");
}

TEST(HtmlEscape, LeavesOtherTextAsItIs) {
  EXPECT_EQ(html_escape(""), "");
  EXPECT_EQ(html_escape("MAV 3: 12.5 m, 4 m² — ok"), "MAV 3: 12.5 m, 4 m² — ok");
  EXPECT_EQ(html_escape("&amp;"), "&amp;amp;");  // escaped again: the input is text, not HTML
}

}  // namespace
}  // namespace aerie::cli
