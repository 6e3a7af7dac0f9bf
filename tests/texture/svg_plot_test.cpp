// Tests for texture/svg_plot.h: the produced SVG is parsed back with a small XML tokenizer
// (well-formed: balanced tags, quoted attributes, only the five predefined entities) and its
// elements are checked: one polyline per series, NaN points left out, legend texts, escaping,
// log2 ticks, C-locale numbers.
#include "texture/svg_plot.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <clocale>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "src/core/error.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Element {
  std::string name;
  std::map<std::string, std::string> attrs;  // values unescaped
  std::string text;                          // unescaped character data directly inside
  std::vector<std::string> ancestors;        // names, outermost first
};

std::string Unescape(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '&') {
      out += s[i];
      continue;
    }
    const size_t semi = s.find(';', i);
    EXPECT_NE(semi, std::string::npos) << "unterminated entity in " << s;
    if (semi == std::string::npos) return out;
    const std::string entity = s.substr(i + 1, semi - i - 1);
    static const std::map<std::string, char> kEntities = {
        {"amp", '&'}, {"lt", '<'}, {"gt", '>'}, {"quot", '"'}, {"apos", '\''}};
    const auto it = kEntities.find(entity);
    EXPECT_NE(it, kEntities.end()) << "unknown entity &" << entity << ";";
    if (it != kEntities.end()) out += it->second;
    i = semi;
  }
  return out;
}

// A strict little parser for the subset of XML the writer uses; fails the test on anything else.
std::vector<Element> ParseXml(const std::string& doc) {
  std::vector<Element> elements;
  std::vector<size_t> open;  // indices into elements
  size_t i = 0;
  EXPECT_EQ(doc.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n", 0), 0u);
  i = doc.find("?>") + 2;
  bool root_closed = false;
  while (i < doc.size()) {
    const size_t lt = doc.find('<', i);
    const std::string chars = doc.substr(i, (lt == std::string::npos ? doc.size() : lt) - i);
    EXPECT_EQ(chars.find('>'), std::string::npos) << "stray '>' in text: " << chars;
    if (!open.empty()) {
      elements[open.back()].text += Unescape(chars);
    } else {
      EXPECT_EQ(chars.find_first_not_of(" \n"), std::string::npos) << "text outside the root";
    }
    if (lt == std::string::npos) break;
    const size_t gt = doc.find('>', lt);
    EXPECT_NE(gt, std::string::npos);
    if (gt == std::string::npos) break;
    std::string tag = doc.substr(lt + 1, gt - lt - 1);
    i = gt + 1;
    if (tag[0] == '/') {
      EXPECT_FALSE(open.empty()) << "closing tag without an open one: " << tag;
      if (open.empty()) break;
      EXPECT_EQ(elements[open.back()].name, tag.substr(1)) << "mismatched closing tag";
      open.pop_back();
      if (open.empty()) root_closed = true;
      continue;
    }
    EXPECT_FALSE(root_closed) << "a second root element";
    const bool self_closing = tag.back() == '/';
    if (self_closing) tag.pop_back();
    Element e;
    size_t p = tag.find_first_of(" \n");
    e.name = tag.substr(0, p);
    while (p != std::string::npos && p < tag.size()) {
      p = tag.find_first_not_of(" \n", p);
      if (p == std::string::npos) break;
      const size_t eq = tag.find('=', p);
      EXPECT_NE(eq, std::string::npos) << "attribute without value in <" << tag << ">";
      if (eq == std::string::npos) break;
      const std::string key = tag.substr(p, eq - p);
      EXPECT_EQ(tag[eq + 1], '"') << "unquoted attribute " << key;
      const size_t close = tag.find('"', eq + 2);
      EXPECT_NE(close, std::string::npos);
      if (close == std::string::npos) break;
      const std::string raw = tag.substr(eq + 2, close - eq - 2);
      EXPECT_EQ(raw.find('<'), std::string::npos);
      EXPECT_TRUE(e.attrs.emplace(key, Unescape(raw)).second) << "duplicate attribute " << key;
      p = close + 1;
    }
    for (const size_t k : open) e.ancestors.push_back(elements[k].name);
    elements.push_back(std::move(e));
    if (!self_closing) open.push_back(elements.size() - 1);
  }
  EXPECT_TRUE(open.empty()) << "unclosed elements";
  EXPECT_TRUE(root_closed);
  return elements;
}

std::vector<const Element*> Named(const std::vector<Element>& els, const std::string& name) {
  std::vector<const Element*> out;
  for (const auto& e : els) {
    if (e.name == name) out.push_back(&e);
  }
  return out;
}

size_t PointCount(const Element& polyline) {
  std::stringstream ss(polyline.attrs.at("points"));
  size_t n = 0;
  for (std::string pt; ss >> pt;) {
    const size_t comma = pt.find(',');
    EXPECT_NE(comma, std::string::npos) << pt;
    char* end = nullptr;
    const double x = std::strtod(pt.c_str(), &end);
    EXPECT_EQ(*end, ',') << pt;
    const double y = std::strtod(pt.c_str() + comma + 1, &end);
    EXPECT_EQ(*end, '\0') << pt;
    EXPECT_TRUE(std::isfinite(x) && std::isfinite(y)) << pt;
    ++n;
  }
  return n;
}

bool HasText(const std::vector<Element>& els, const std::string& text) {
  return std::any_of(els.begin(), els.end(),
                     [&](const Element& e) { return e.name == "text" && e.text == text; });
}

std::vector<Series> ThreeSeries() {
  return {{"pixels I1", {320, 640, 1280, 2560}, {0.1, 0.5, 0.9, 1.0}},
          {"analytic <I2> & \"more\"", {320, 640, 1280, 2560}, {0.8, kNaN, 0.99, 1.0}},
          {"it's empty", {1, 2}, {kNaN, kNaN}}};
}

TEST(SvgLinePlot, OnePolylinePerSeriesWithNaNPointsLeftOut) {
  PlotOptions o;
  o.title = "Convergence";
  o.x_label = "resolution (px)";
  o.y_label = "Spearman";
  o.log2_x = true;
  const std::vector<Element> els = ParseXml(SvgLinePlot(ThreeSeries(), o));
  ASSERT_FALSE(els.empty());
  EXPECT_EQ(els[0].name, "svg");
  EXPECT_EQ(els[0].attrs.at("xmlns"), "http://www.w3.org/2000/svg");
  const auto lines = Named(els, "polyline");
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(PointCount(*lines[0]), 4u);
  EXPECT_EQ(PointCount(*lines[1]), 3u);  // the NaN point is skipped
  EXPECT_EQ(PointCount(*lines[2]), 0u);  // all NaN: empty, but present
  // Distinct colours, and the legend shows each series' colour next to its name.
  std::vector<std::string> colours;
  for (const auto* l : lines) colours.push_back(l->attrs.at("stroke"));
  std::sort(colours.begin(), colours.end());
  EXPECT_EQ(std::unique(colours.begin(), colours.end()), colours.end());
  // Markers: one per drawn point (4 + 3) plus one per legend entry (3).
  EXPECT_EQ(Named(els, "circle").size(), 10u);
  for (const auto& s : ThreeSeries()) EXPECT_TRUE(HasText(els, s.name)) << s.name;
  EXPECT_TRUE(HasText(els, "Convergence"));
  EXPECT_TRUE(HasText(els, "resolution (px)"));
  EXPECT_TRUE(HasText(els, "Spearman"));
  ASSERT_EQ(Named(els, "title").size(), 1u);
  EXPECT_EQ(Named(els, "title")[0]->text, "Convergence");
}

TEST(SvgLinePlot, SpecialCharactersAreEscaped) {
  PlotOptions o;
  o.title = "a < b & c > d";
  o.y_label = "\"quoted\" 'single'";
  const std::string doc = SvgLinePlot(ThreeSeries(), o);
  EXPECT_NE(doc.find("a &lt; b &amp; c &gt; d"), std::string::npos);
  EXPECT_NE(doc.find("analytic &lt;I2&gt; &amp; &quot;more&quot;"), std::string::npos);
  EXPECT_NE(doc.find("&quot;quoted&quot; &apos;single&apos;"), std::string::npos);
  EXPECT_EQ(doc.find("a < b"), std::string::npos);
  const std::vector<Element> els = ParseXml(doc);  // and it still parses
  EXPECT_TRUE(HasText(els, "a < b & c > d"));
  EXPECT_TRUE(HasText(els, "\"quoted\" 'single'"));
}

// Tick labels of one axis group (class x-ticks or y-ticks), in document order.
std::vector<std::string> TickLabels(const std::vector<Element>& els, const std::string& group) {
  std::vector<std::string> out;
  bool in = false;
  for (const auto& e : els) {
    if (e.name == "g")
      in = e.attrs.count("class") && e.attrs.at("class") == group;
    else if (in && e.name == "text")
      out.push_back(e.text);
  }
  return out;
}

TEST(SvgLinePlot, Log2AxisTicksAndExplicitTicks) {
  PlotOptions o;
  o.log2_x = true;
  std::vector<Series> s = {{"a", {300, 600, 1200, 2400, -5, 0}, {1, 2, 3, 4, 5, 6}}};
  // Automatic: the powers of two inside the (padded) data range; x <= 0 is not drawn.
  std::vector<Element> els = ParseXml(SvgLinePlot(s, o));
  EXPECT_EQ(TickLabels(els, "x-ticks"), (std::vector<std::string>{"512", "1024", "2048"}));
  EXPECT_EQ(PointCount(*Named(els, "polyline").at(0)), 4u);
  // Explicit ticks at the data values; equal ratios are equal distances on a log axis.
  o.x_ticks = {300, 600, 1200, 2400, 5000};  // 5000 is outside the range: not drawn
  els = ParseXml(SvgLinePlot(s, o));
  EXPECT_EQ(TickLabels(els, "x-ticks"), (std::vector<std::string>{"300", "600", "1200", "2400"}));
  std::vector<double> tick_x;
  bool in = false;
  for (const auto& e : els) {
    if (e.name == "g")
      in = e.attrs.count("class") && e.attrs.at("class") == "x-ticks";
    else if (in && e.name == "text")
      tick_x.push_back(std::stod(e.attrs.at("x")));
  }
  ASSERT_EQ(tick_x.size(), 4u);
  EXPECT_NEAR(tick_x[1] - tick_x[0], tick_x[2] - tick_x[1], 0.02);
  EXPECT_NEAR(tick_x[3] - tick_x[2], tick_x[2] - tick_x[1], 0.02);
}

TEST(SvgLinePlot, LinearTicksAreRoundNumbers) {
  PlotOptions o;
  std::vector<Series> s = {{"a", {0, 1}, {0.13, 0.91}}};
  const std::vector<Element> els = ParseXml(SvgLinePlot(s, o));
  // y from 0.13 to 0.91: step 0.2 (span / 5 = 0.156 → 0.2), axis widened to [0, 1].
  EXPECT_EQ(TickLabels(els, "y-ticks"),
            (std::vector<std::string>{"0", "0.2", "0.4", "0.6", "0.8", "1"}));
  o.y_min = -1;
  o.y_max = 1;
  const std::vector<Element> fixed = ParseXml(SvgLinePlot(s, o));
  EXPECT_EQ(TickLabels(fixed, "y-ticks"),
            (std::vector<std::string>{"-1", "-0.5", "0", "0.5", "1"}));
}

TEST(SvgLinePlot, NumbersIgnoreTheLocale) {
  const char* previous = std::setlocale(LC_NUMERIC, nullptr);
  const std::string saved = previous ? previous : "C";
  for (const char* name : {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8"}) {
    if (std::setlocale(LC_NUMERIC, name)) break;
  }
  PlotOptions o;
  o.title = "t";
  const std::string doc = SvgLinePlot({{"a", {0.5, 1.25}, {0.3, 0.7}}}, o);
  std::setlocale(LC_NUMERIC, saved.c_str());
  const std::vector<Element> els = ParseXml(doc);
  const auto* line = Named(els, "polyline").at(0);
  EXPECT_EQ(PointCount(*line), 2u);
  EXPECT_NE(line->attrs.at("points").find('.'), std::string::npos);
}

TEST(SvgLinePlot, ManySeriesGetDistinctColours) {
  std::vector<Series> s;
  for (int k = 0; k < 30; ++k) s.push_back({"s" + std::to_string(k), {0, 1}, {0, double(k)}});
  const std::vector<Element> els = ParseXml(SvgLinePlot(s, {}));
  std::vector<std::string> colours;
  for (const auto* l : Named(els, "polyline")) colours.push_back(l->attrs.at("stroke"));
  ASSERT_EQ(colours.size(), 30u);
  for (const auto& c : colours) EXPECT_EQ(c.size(), 7u) << c;  // #rrggbb
  std::sort(colours.begin(), colours.end());
  EXPECT_EQ(std::unique(colours.begin(), colours.end()), colours.end());
}

TEST(SvgLinePlot, EmptyPlotAndBadArguments) {
  EXPECT_EQ(Named(ParseXml(SvgLinePlot({}, {})), "polyline").size(), 0u);
  EXPECT_THROW(SvgLinePlot({{"bad", {1, 2}, {1}}}, {}), std::invalid_argument);
  PlotOptions tiny;
  tiny.width = 50;
  EXPECT_THROW(SvgLinePlot({}, tiny), std::invalid_argument);
  PlotOptions inverted;
  inverted.y_min = 1;
  inverted.y_max = 0;
  EXPECT_THROW(SvgLinePlot({}, inverted), std::invalid_argument);
  PlotOptions log_zero;
  log_zero.log2_x = true;
  log_zero.x_min = 0;
  EXPECT_THROW(SvgLinePlot({}, log_zero), std::invalid_argument);
}

TEST(WriteSvgLinePlot, WritesTheDocumentAndThrowsIoErrorOnFailure) {
  test::TempDir tmp;
  PlotOptions o;
  o.title = "x";
  WriteSvgLinePlot(tmp.File("plot.svg"), ThreeSeries(), o);
  std::ifstream in(tmp.File("plot.svg"), std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), SvgLinePlot(ThreeSeries(), o));
  EXPECT_THROW(WriteSvgLinePlot(tmp.File("missing/dir/plot.svg"), ThreeSeries(), o), IoError);
}

}  // namespace
}  // namespace terrainfo
