// report.html of a run directory built by hand in a temporary folder.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "ridgeline/raster/Image.hpp"
#include "ridgeline/report/Markup.hpp"
#include "ridgeline/report/RouteProfile.hpp"
#include "ridgeline/report/RunReport.hpp"
#include "ridgeline/terrain/EsriAscii.hpp"

namespace fs = std::filesystem;
using ridgeline::ErrorCode;
using ridgeline::report::build_run_report;
using ridgeline::report::read_route_profile;
using ridgeline::report::SlopeSource;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A fresh run directory per test, removed afterwards.
class RunDir {
 public:
  RunDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::path(::testing::TempDir()) /
            (std::string("ridgeline_report_") + info->test_suite_name() + "_" + info->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~RunDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  RunDir(const RunDir&) = delete;
  RunDir& operator=(const RunDir&) = delete;
  std::string str() const { return path_.string(); }
  fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

void write_text(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) {
    ++n;
  }
  return n;
}

std::string base64_decode(const std::string& text) {
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  unsigned value = 0;
  int bits = 0;
  for (const char c : text) {
    if (c == '=') {
      break;
    }
    const std::size_t d = alphabet.find(c);
    if (d == std::string::npos) {
      ADD_FAILURE() << "not a base64 character: " << c;
      return out;
    }
    value = (value << 6) | static_cast<unsigned>(d);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((value >> bits) & 0xff);
    }
  }
  return out;
}

std::vector<std::string> embedded_images(const std::string& html) {
  std::vector<std::string> images;
  const std::regex uri("src=\"data:image/png;base64,([A-Za-z0-9+/=]*)\"");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), uri); it != std::sregex_iterator(); ++it) {
    images.push_back(base64_decode((*it)[1].str()));
  }
  return images;
}

// The `points` attribute of every <polyline>, each as a list of (x, y).
std::vector<std::vector<std::pair<double, double>>> polylines(const std::string& html) {
  std::vector<std::vector<std::pair<double, double>>> lines;
  const std::regex polyline("<polyline[^>]* points=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), polyline); it != std::sregex_iterator(); ++it) {
    std::vector<std::pair<double, double>> points;
    std::istringstream in((*it)[1].str());
    std::string pair;
    while (in >> pair) {
      double x = NAN;
      double y = NAN;
      EXPECT_EQ(std::sscanf(pair.c_str(), "%lf,%lf", &x, &y), 2) << pair;
      points.emplace_back(x, y);
    }
    lines.push_back(points);
  }
  return lines;
}

// Every tag the page opens is closed in order (void HTML elements and self-closing SVG elements
// aside); the <style> text is skipped. Returns "" or what is wrong.
std::string check_balanced(const std::string& html) {
  const std::set<std::string> kVoid = {"meta", "img", "br", "hr", "link", "input"};
  std::vector<std::string> open;
  std::size_t at = 0;
  while ((at = html.find('<', at)) != std::string::npos) {
    const std::size_t end = html.find('>', at);
    if (end == std::string::npos) {
      return "unterminated tag at " + std::to_string(at);
    }
    std::string tag = html.substr(at + 1, end - at - 1);
    at = end + 1;
    if (tag.rfind("!", 0) == 0) {
      continue;
    }
    const bool closing = tag[0] == '/';
    const bool self_closing = tag.back() == '/';
    std::string name = tag.substr(closing ? 1 : 0);
    name = name.substr(0, name.find_first_of(" /\n"));
    if (closing) {
      if (open.empty() || open.back() != name) {
        return "</" + name + "> closes <" + (open.empty() ? std::string("nothing") : open.back()) + ">";
      }
      open.pop_back();
    } else if (!self_closing && kVoid.count(name) == 0) {
      open.push_back(name);
      if (name == "style") {
        at = html.find("</style>", at);
        if (at == std::string::npos) {
          return "unterminated <style>";
        }
      }
    }
  }
  return open.empty() ? "" : "<" + open.back() + "> never closed";
}

ridgeline::raster::Image test_image(std::uint8_t shade) {
  ridgeline::raster::Image image(6, 4, 3, shade);
  image.at(1, 1)[0] = 255;  // a few distinct pixels so every file differs
  image.at(2, 3)[2] = static_cast<std::uint8_t>(shade ^ 0x5a);
  return image;
}

constexpr int kRows = 50;
const double kSlopeDeg = 20.0;

// A complete run directory: run.json, trajectory.csv (kRows rows along +x over a 20 degree plane),
// events.json, grid/elevation.asc, grid/cost.png, summary.png and five frames.
void write_full_run(const RunDir& dir) {
  write_text(dir / "run.json", R"({
  "name": "ridge <script>alert(1)</script> & co",
  "status": "reached",
  "reason": "",
  "time_to_goal_s": 41.25,
  "path_length_m": 123.5,
  "astar_length_m": 120.123456789,
  "min_clearance_static_m": 0.3456789,
  "static_margin_m": 0.4,
  "min_clearance_moving_m": null,
  "replans": 2,
  "max_slope_deg": 18.75,
  "max_speed_note": "fast \"enough\"",
  "start": [1.5, 2.5],
  "vehicle": {"length_m": 1.2, "max_speed_mps": 2.5},
  "terrain": {"kind": "generator", "cell_size_m": 1.0},
  "timings": {"terrain": 1.5, "grid": 0.25, "plan": 0.125},
  "parameters": {"planner": {"algorithm": "improved_astar", "weight": 0.75},
                 "apf": {"k_att": 1.5, "gains": [1, 2, 3]},
                 "safety": {"static_margin_m": 0.4}}
})");
  std::string csv = "t,x,y,z,heading,speed,subgoal,dist_static,dist_moving,mode\n";
  for (int i = 0; i < kRows; ++i) {
    const double x = 2.0 + 0.3 * i;
    char row[256];
    std::snprintf(row, sizeof row, "%.2f,%.3f,5.000,%.4f,0,%.3f,0,1.0,2.0,tracking\n", 0.1 * i, x,
                  x * std::tan(kSlopeDeg * kPi / 180.0), 0.5 + 0.01 * i);
    csv += row;
  }
  write_text(dir / "trajectory.csv", csv);
  write_text(dir / "events.json",
             R"([{"t": 1.5, "type": "subgoal_reached", "subgoal": 1},
                 {"t": 3.25, "type": "margin_violation", "kind": "<b>static</b>", "clearance_m": 0.125},
                 {"t": 4.9, "type": "goal_reached", "distance_m": 0.2}])");
  ridgeline::grid::Raster elevation;
  elevation.geometry.width = 20;
  elevation.geometry.height = 10;
  elevation.geometry.resolution_m = 1.0;
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 20; ++x) {
      elevation.values.push_back(static_cast<float>((x + 0.5) * std::tan(kSlopeDeg * kPi / 180.0)));
    }
  }
  fs::create_directories(dir / "grid");
  fs::create_directories(dir / "frames");
  ASSERT_TRUE(ridgeline::terrain::write_esri_ascii((dir / "grid/elevation.asc").string(), elevation));
  ASSERT_TRUE(ridgeline::raster::write_png((dir / "grid/cost.png").string(), test_image(10)));
  ASSERT_TRUE(ridgeline::raster::write_png((dir / "summary.png").string(), test_image(20)));
  for (int f = 0; f < 5; ++f) {
    char name[64];
    std::snprintf(name, sizeof name, "frames/frame_%05d.png", f);
    ASSERT_TRUE(ridgeline::raster::write_png((dir / name).string(), test_image(static_cast<std::uint8_t>(100 + f))));
  }
}

std::string frame(const RunDir& dir, int f) {
  char name[64];
  std::snprintf(name, sizeof name, "frames/frame_%05d.png", f);
  return read_bytes(dir / name);
}

}  // namespace

TEST(RunReport, FullRunHasBadgeMetricsImagesPlotAndTables) {
  RunDir dir;
  write_full_run(dir);
  const auto html = build_run_report(dir.str());
  ASSERT_TRUE(html) << html.error().message;
  const std::string& page = *html;

  EXPECT_NE(page.find("<span class=\"badge ok\">reached</span>"), std::string::npos);
  EXPECT_EQ(page.find("badge fail"), std::string::npos);
  for (const char* row : {
           "<td class=\"key\">time_to_goal_s</td><td class=\"num\">41.25</td><td>s</td>",
           "<td class=\"key\">path_length_m</td><td class=\"num\">123.5</td><td>m</td>",
           "<td class=\"key\">min_clearance_moving_m</td><td>\u2014</td><td>m</td>",
           "<td class=\"key\">replans</td><td class=\"num\">2</td><td></td>",
           "<td class=\"key\">max_slope_deg</td><td class=\"num\">18.75</td><td>deg</td>",
           "<td class=\"key\">status</td><td>reached</td>",
           "<td class=\"key\">max_speed_note</td><td>fast &quot;enough&quot;</td>",
           "<td class=\"key\">start</td><td>[1.5, 2.5]</td>",
       }) {
    EXPECT_NE(page.find(row), std::string::npos) << row;
  }
  // Parameters, timings and the other objects as dotted keys.
  for (const char* row : {
           "<td class=\"key\">planner.algorithm</td><td>improved_astar</td>",
           "<td class=\"key\">planner.weight</td><td class=\"num\">0.75</td>",
           "<td class=\"key\">apf.gains</td><td>[1, 2, 3]</td>",
           "<td class=\"key\">safety.static_margin_m</td><td class=\"num\">0.4</td><td>m</td>",
           "<td class=\"key\">vehicle.max_speed_mps</td><td class=\"num\">2.5</td><td>m/s</td>",
           "<td class=\"key\">terrain</td><td class=\"num\">1.5</td><td class=\"num\">80.0 %</td>",
           "<td class=\"key\">plan</td><td class=\"num\">0.125</td><td class=\"num\">6.7 %</td>",
           "<th>total</th><td class=\"num\">1.875</td>",
       }) {
    EXPECT_NE(page.find(row), std::string::npos) << row;
  }
  EXPECT_NE(page.find("terrain: kind generator, cell_size_m 1 m"), std::string::npos);
  // The headline cards come before the images, rounded to four significant digits; a clearance
  // under its margin is marked bad, a missing one (null) has no card.
  const std::size_t headline = page.find("<div class=\"headline\">");
  ASSERT_NE(headline, std::string::npos);
  EXPECT_LT(headline, page.find("<h2>Images</h2>"));
  EXPECT_NE(page.find("<div class=\"label\">distance driven</div><div class=\"value\">123.5 m (A* 120.1 m)</div>"),
            std::string::npos);
  EXPECT_NE(page.find("<div class=\"card bad\"><div class=\"label\">closest to a static obstacle</div>"
                      "<div class=\"value\">0.3457 m (margin 0.4 m)</div>"),
            std::string::npos);
  EXPECT_EQ(page.find("closest to a moving obstacle"), std::string::npos);
  EXPECT_NE(page.find("<td class=\"key\">astar_length_m</td><td class=\"num\">120.1</td>"), std::string::npos);
  // Timings keep the file's stage order.
  EXPECT_LT(page.find("<td class=\"key\">terrain</td>"), page.find("<td class=\"key\">grid</td>"));
  EXPECT_LT(page.find("<td class=\"key\">grid</td>"), page.find("<td class=\"key\">plan</td>"));

  // Events: all three, the violation highlighted, details escaped.
  EXPECT_NE(page.find("3 events (subgoal_reached: 1, margin_violation: 1, goal_reached: 1)"), std::string::npos);
  EXPECT_NE(page.find("<tr class=\"bad\"><td class=\"num\">3.25</td><td>margin_violation</td>"
                      "<td>kind = &lt;b&gt;static&lt;/b&gt;, clearance_m = 0.125 m</td></tr>"),
            std::string::npos);

  // Images: summary, the cost figure and the first, middle and last of five frames, byte for byte.
  const std::vector<std::string> images = embedded_images(page);
  const std::multiset<std::string> got(images.begin(), images.end());
  const std::multiset<std::string> want = {read_bytes(dir / "summary.png"), read_bytes(dir / "grid/cost.png"),
                                           frame(dir, 0), frame(dir, 2), frame(dir, 4)};
  EXPECT_EQ(images.size(), 5u);
  EXPECT_TRUE(got == want);
  EXPECT_NE(page.find("width=\"6\" height=\"4\""), std::string::npos);

  // One SVG with elevation, slope and speed over every trajectory row, with axis titles.
  EXPECT_EQ(count(page, "<svg"), 1u);
  EXPECT_EQ(count(page, "</svg>"), 1u);
  const auto lines = polylines(page);
  ASSERT_EQ(lines.size(), 3u);
  for (const auto& line : lines) {
    EXPECT_EQ(line.size(), static_cast<std::size_t>(kRows));
    for (std::size_t i = 1; i < line.size(); ++i) {
      EXPECT_GT(line[i].first, line[i - 1].first);  // distance grows along the route
    }
  }
  for (const char* label : {"elevation [m]", "slope [deg]", "speed [m/s]", "distance driven along the route [m]"}) {
    EXPECT_GE(count(page, label), 1u) << label;
  }
  // The violation and the goal are marked across all three panels, in the legend too.
  EXPECT_EQ(count(page, "<title>margin violation at "), 3u);
  EXPECT_EQ(count(page, "<title>goal reached at "), 3u);
  EXPECT_EQ(count(page, ">margin violation</text>"), 1u);
  // Speed and elevation increase along the route: the curves go up (SVG y down).
  EXPECT_LT(lines[0].back().second, lines[0].front().second);
  EXPECT_LT(lines[2].back().second, lines[2].front().second);

  // Escaped text, self-contained, balanced.
  EXPECT_EQ(page.find("<script"), std::string::npos);
  EXPECT_NE(page.find("ridge &lt;script&gt;alert(1)&lt;/script&gt; &amp; co"), std::string::npos);
  EXPECT_EQ(page.find("http://"), std::string::npos);
  EXPECT_EQ(page.find("https://"), std::string::npos);
  EXPECT_EQ(check_balanced(page), "");
  EXPECT_EQ(page.find("Not in this report"), std::string::npos) << "nothing should be missing";
}

TEST(RunReport, FailedRunShowsRedBadgeWithReasonAndOmitsMissingParts) {
  RunDir full;
  write_full_run(full);
  const auto full_html = build_run_report(full.str());
  ASSERT_TRUE(full_html) << full_html.error().message;

  RunDir dir;
  write_text(dir / "run.json", R"({"status": "collision", "reason": "hit obstacle 2 at t = 3.1 s", "replans": 0})");
  const auto html = build_run_report(dir.str());
  ASSERT_TRUE(html) << html.error().message;
  const std::string& page = *html;
  EXPECT_NE(page.find("<span class=\"badge fail\">collision</span> <span class=\"reason\">hit obstacle 2 at t = 3.1 "
                      "s</span>"),
            std::string::npos);
  EXPECT_NE(page.find("<td class=\"key\">replans</td><td class=\"num\">0</td>"), std::string::npos);
  EXPECT_EQ(page.find("<svg"), std::string::npos);
  EXPECT_EQ(page.find("<img"), std::string::npos);
  EXPECT_EQ(page.find("<h2>Events</h2>"), std::string::npos);
  EXPECT_EQ(page.find("<h2>Parameters</h2>"), std::string::npos);
  EXPECT_NE(page.find("events: no events.json"), std::string::npos);
  EXPECT_EQ(check_balanced(page), "");
  EXPECT_LT(page.size(), full_html->size());
  // The title falls back to the run directory's name.
  EXPECT_NE(page.find("<title>ridgeline run: ridgeline_report_"), std::string::npos);
}

TEST(RunReport, TrajectoryWithoutGridsPlotsOnlyWhatExists) {
  RunDir dir;
  write_text(dir / "run.json", R"({"status": "timeout", "scene": "scenes/valley crossing.yaml"})");
  write_text(dir / "trajectory.csv", "t,x,y,speed\n0,0,0,1\n1,3,4,2\n2,3,4,0\n");
  const auto html = build_run_report(dir.str());
  ASSERT_TRUE(html) << html.error().message;
  const auto lines = polylines(*html);
  ASSERT_EQ(lines.size(), 1u);  // speed only: no z column and no grid
  EXPECT_EQ(lines[0].size(), 3u);
  EXPECT_NE(html->find("speed [m/s]"), std::string::npos);
  EXPECT_EQ(html->find("slope [deg]"), std::string::npos);
  EXPECT_NE(html->find("<title>ridgeline run: valley crossing</title>"), std::string::npos);
  EXPECT_NE(html->find("5 m over 3 rows"), std::string::npos);
  EXPECT_EQ(check_balanced(*html), "");
}

TEST(RunReport, PitchAndRollColumnsArePlotted) {
  RunDir dir;
  write_text(dir / "run.json", R"({"status": "reached"})");
  write_text(dir / "trajectory.csv", "t,x,y,speed,pitch,roll\n0,0,0,1,4.5,1\n1,3,4,2,-6.25,2.5\n2,6,8,2,nan,3\n");
  const auto html = build_run_report(dir.str());
  ASSERT_TRUE(html) << html.error().message;
  EXPECT_EQ(polylines(*html).size(), 3u);  // pitch, roll, speed
  EXPECT_NE(html->find("pitch [deg]"), std::string::npos);
  EXPECT_NE(html->find("roll [deg]"), std::string::npos);
  EXPECT_NE(html->find("Pitch (climbing &gt; 0) and roll are the vehicle"), std::string::npos);
  // A broken attitude value is a parse error naming the line and column, as for the other columns.
  write_text(dir / "trajectory.csv", "t,x,y,pitch,roll\n0,0,0,abc,1\n");
  const auto bad = build_run_report(dir.str());
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("trajectory.csv: line 2: column 'pitch': 'abc' is not a number"),
            std::string::npos)
      << bad.error().message;
}

TEST(RunReport, LongRoutesAreDecimatedKeepingPeaks) {
  RunDir dir;
  write_text(dir / "run.json", R"({"status": "reached"})");
  std::string csv = "t,x,y,z,speed\n";
  for (int i = 0; i < 5000; ++i) {
    csv += std::to_string(i) + "," + std::to_string(0.1 * i) + ",0," + std::to_string(std::sin(i * 0.01)) + "," +
           (i == 2345 ? "10" : "1") + "\n";
  }
  write_text(dir / "trajectory.csv", csv);
  const auto html = build_run_report(dir.str());
  ASSERT_TRUE(html) << html.error().message;
  const auto lines = polylines(*html);
  ASSERT_EQ(lines.size(), 2u);
  for (const auto& line : lines) {
    EXPECT_LE(line.size(), 1000u);
    EXPECT_GE(line.size(), 500u);
  }
  std::set<double> speed_levels;
  for (const auto& p : lines[1]) {
    speed_levels.insert(p.second);
  }
  EXPECT_EQ(speed_levels.size(), 2u) << "the single speed spike must survive decimation";
  EXPECT_LT(html->size(), 200000u);
}

TEST(RunReport, MalformedFilesAreErrorsNamingFileAndLine) {
  RunDir dir;
  write_text(dir / "run.json", "{\n  \"status\": \"reached\",\n  oops\n}\n");
  auto html = build_run_report(dir.str());
  ASSERT_FALSE(html);
  EXPECT_EQ(html.error().code, ErrorCode::kParse);
  EXPECT_NE(html.error().message.find("run.json: line 3"), std::string::npos) << html.error().message;

  write_text(dir / "run.json", "[1, 2]");
  html = build_run_report(dir.str());
  ASSERT_FALSE(html);
  EXPECT_NE(html.error().message.find("run.json: line 1: expected a JSON object"), std::string::npos);

  write_text(dir / "run.json", R"({"status": "reached"})");
  write_text(dir / "trajectory.csv", "t,x,y,z,speed\n0,0,0,0,1\n1,1,0,0,1\n2,abc,0,0,1\n");
  html = build_run_report(dir.str());
  ASSERT_FALSE(html);
  EXPECT_EQ(html.error().code, ErrorCode::kParse);
  EXPECT_NE(html.error().message.find("trajectory.csv: line 4: column 'x': 'abc' is not a number"), std::string::npos)
      << html.error().message;

  write_text(dir / "trajectory.csv", "t,y\n0,0\n");
  html = build_run_report(dir.str());
  ASSERT_FALSE(html);
  EXPECT_NE(html.error().message.find("trajectory.csv: line 1: missing column 'x'"), std::string::npos);

  write_text(dir / "trajectory.csv", "t,x,y\n0,0,0\n1,1\n");
  html = build_run_report(dir.str());
  ASSERT_FALSE(html);
  EXPECT_NE(html.error().message.find("trajectory.csv: line 3: expected 3 fields, got 2"), std::string::npos);

  fs::remove(dir / "trajectory.csv");
  write_text(dir / "events.json", "[\n{\"t\": 1,\n \"type\": }\n]");
  html = build_run_report(dir.str());
  ASSERT_FALSE(html);
  EXPECT_NE(html.error().message.find("events.json: line 3"), std::string::npos) << html.error().message;

  write_text(dir / "events.json", "{}");
  html = build_run_report(dir.str());
  ASSERT_FALSE(html);
  EXPECT_NE(html.error().message.find("events.json: line 1: expected a JSON array"), std::string::npos);
}

TEST(RunReport, MissingRunJsonOrDirectoryIsAnIoError) {
  RunDir dir;
  auto html = build_run_report(dir.str());
  ASSERT_FALSE(html);
  EXPECT_EQ(html.error().code, ErrorCode::kIo);
  EXPECT_NE(html.error().message.find("run.json"), std::string::npos);

  html = build_run_report((dir / "no_such_run").string());
  ASSERT_FALSE(html);
  EXPECT_EQ(html.error().code, ErrorCode::kIo);
  EXPECT_NE(html.error().message.find("no_such_run"), std::string::npos);
}

TEST(RunReport, NonPngAndOversizedImagesAreLeftOutWithANote) {
  RunDir dir;
  write_text(dir / "run.json", R"({"status": "reached"})");
  write_text(dir / "run.png", "GIF89a");  // under the size limit, but no PNG
  ASSERT_TRUE(ridgeline::raster::write_png((dir / "summary.png").string(), test_image(1)));
  ridgeline::report::ReportParams params;
  params.max_image_bytes = 10;
  const auto html = build_run_report(dir.str(), params);
  ASSERT_TRUE(html) << html.error().message;
  EXPECT_EQ(html->find("<img"), std::string::npos);
  EXPECT_NE(html->find("run.png is not a PNG, left out"), std::string::npos);
  EXPECT_NE(html->find("over the limit of 10 bytes"), std::string::npos);
}

TEST(RunReport, WriteRunReportWritesReportHtmlAtomically) {
  RunDir dir;
  write_full_run(dir);
  ASSERT_TRUE(ridgeline::report::write_run_report(dir.str()));
  const auto html = build_run_report(dir.str());
  ASSERT_TRUE(html);
  EXPECT_EQ(read_bytes(dir / "report.html"), *html);
  for (const auto& entry : fs::directory_iterator(dir / "")) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name.find("report.html") == std::string::npos || name == "report.html") << "left over: " << name;
  }
  write_text(dir / "run.json", "{");
  EXPECT_FALSE(ridgeline::report::write_run_report(dir.str()));
  EXPECT_EQ(read_bytes(dir / "report.html"), *html) << "a failed report must not replace the last one";
}

TEST(RouteProfile, SlopeFromElevationByCentralDifferencesReadsThePlaneSlope) {
  RunDir dir;
  write_full_run(dir);
  const auto profile = read_route_profile(dir.str());
  ASSERT_TRUE(profile) << profile.error().message;
  EXPECT_EQ(profile->slope_source, SlopeSource::kElevationGrid);
  ASSERT_EQ(profile->distance_m.size(), static_cast<std::size_t>(kRows));
  ASSERT_EQ(profile->slope_deg.size(), static_cast<std::size_t>(kRows));
  ASSERT_EQ(profile->speed_mps.size(), static_cast<std::size_t>(kRows));
  for (int i = 0; i < kRows; ++i) {
    EXPECT_NEAR(profile->distance_m[i], 0.3 * i, 1e-9);
    EXPECT_NEAR(profile->slope_deg[i], kSlopeDeg, 1e-3) << "row " << i;
    EXPECT_NEAR(profile->speed_mps[i], 0.5 + 0.01 * i, 1e-9);
    EXPECT_NEAR(profile->elevation_m[i], (2.0 + 0.3 * i) * std::tan(kSlopeDeg * kPi / 180.0), 1e-3);
  }
}

TEST(RouteProfile, SlopeGridIsPreferredAndSampledBilinearly) {
  RunDir dir;
  write_text(dir / "trajectory.csv", "t,x,y\n0,0.5,0.5\n1,1.0,0.5\n2,1.5,0.5\n3,9,9\n");
  ridgeline::grid::Raster slope;
  slope.geometry.width = 2;
  slope.geometry.height = 1;
  slope.values = {10.0f, 20.0f};
  fs::create_directories(dir / "grid");
  ASSERT_TRUE(ridgeline::terrain::write_esri_ascii((dir / "grid/slope.asc").string(), slope));
  ridgeline::grid::Raster elevation = slope;
  elevation.values = {0.0f, 100.0f};
  ASSERT_TRUE(ridgeline::terrain::write_esri_ascii((dir / "grid/elevation.asc").string(), elevation));
  const auto profile = read_route_profile(dir.str());
  ASSERT_TRUE(profile) << profile.error().message;
  EXPECT_EQ(profile->slope_source, SlopeSource::kSlopeGrid);
  ASSERT_EQ(profile->slope_deg.size(), 4u);
  EXPECT_NEAR(profile->slope_deg[0], 10.0, 1e-6);
  EXPECT_NEAR(profile->slope_deg[1], 15.0, 1e-6);  // halfway between the two cell centres
  EXPECT_NEAR(profile->slope_deg[2], 20.0, 1e-6);
  EXPECT_TRUE(std::isnan(profile->slope_deg[3]));  // off the grid
  // No z column: elevation is sampled from grid/elevation.asc.
  ASSERT_EQ(profile->elevation_m.size(), 4u);
  EXPECT_NEAR(profile->elevation_m[1], 50.0, 1e-6);
  EXPECT_TRUE(profile->speed_mps.empty());
}

TEST(RouteProfile, MissingTrajectoryGivesAnEmptyProfile) {
  RunDir dir;
  const auto profile = read_route_profile(dir.str());
  ASSERT_TRUE(profile);
  EXPECT_TRUE(profile->distance_m.empty());
  EXPECT_EQ(profile->slope_source, SlopeSource::kNone);
}

// One escaping for report.html and the JUnit XML of `check`: entities for the five specials, and
// no control character XML 1.0 forbids.
TEST(Markup, EscapesTheSpecialsAndDropsForbiddenControlCharacters) {
  EXPECT_EQ(ridgeline::report::escape_markup("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;");
  EXPECT_EQ(ridgeline::report::escape_markup(std::string("x\x01y\tz\n\r\x1f")), "xy\tz\n\r");
}
