#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "ridgeline/raster/Image.hpp"
#include "ridgeline/terrain/OccupancyMap.hpp"

namespace ridgeline::terrain {
namespace {

namespace fs = std::filesystem;

class MapLoaders : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("rl_maps_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& n) const { return (dir_ / n).string(); }
  void write(const std::string& n, const std::string& content) const {
    std::ofstream(path(n), std::ios::binary) << content;
  }
  std::string yaml(const std::string& image, const std::string& extra = "", const std::string& negate = "0") const {
    return "image: " + image + "\nresolution: 0.1\norigin: [1.0, 2.0, 0.0]\nnegate: " + negate +
           "\noccupied_thresh: 0.65\nfree_thresh: 0.196\n" + extra;
  }
  fs::path dir_;
};

TEST_F(MapLoaders, MapServerTrinaryFromPgm) {
  // Top row: free (254), unknown (205), occupied (0); bottom row: occupied, free, free.
  write("m.pgm", "P2\n3 2\n255\n254 205 0\n0 254 254\n");
  write("m.yaml", yaml("m.pgm"));
  const auto grid = load_map_server(path("m.yaml"));
  ASSERT_TRUE(grid.has_value()) << grid.error().message;
  EXPECT_EQ(grid->geometry.width, 3);
  EXPECT_EQ(grid->geometry.height, 2);
  EXPECT_DOUBLE_EQ(grid->geometry.resolution_m, 0.1);
  EXPECT_EQ(grid->geometry.origin_m, grid::Position(1.0, 2.0));
  // The image's top row is the grid's last row.
  EXPECT_EQ(grid->at(grid::Index(0, 1)), grid::CostGrid::kFree);
  EXPECT_TRUE(grid::CostGrid::is_unknown(grid->at(grid::Index(1, 1))));
  EXPECT_TRUE(grid::CostGrid::is_lethal(grid->at(grid::Index(2, 1))));
  EXPECT_TRUE(grid::CostGrid::is_lethal(grid->at(grid::Index(0, 0))));
  EXPECT_EQ(grid->at(grid::Index(2, 0)), grid::CostGrid::kFree);
}

TEST_F(MapLoaders, MapServerNegateScaleAndRawFromPng) {
  raster::Image img(3, 1, 1);
  img.pixels = {0, 128, 255};
  ASSERT_TRUE(raster::write_png(path("g.png"), img).ok());
  write("neg.yaml", yaml("g.png", "", "1"));
  const auto neg = load_map_server(path("neg.yaml"));
  ASSERT_TRUE(neg.has_value()) << neg.error().message;
  EXPECT_EQ(neg->at(grid::Index(0, 0)), grid::CostGrid::kFree);  // negated: black is free
  EXPECT_TRUE(grid::CostGrid::is_lethal(neg->at(grid::Index(2, 0))));

  write("scale.yaml", yaml("g.png", "mode: scale\n"));
  const auto scale = load_map_server(path("scale.yaml"));
  ASSERT_TRUE(scale.has_value()) << scale.error().message;
  const float mid = scale->at(grid::Index(1, 0));
  const double occ = (255.0 - 128.0) / 255.0;
  EXPECT_NEAR(mid, (occ - 0.196) / (0.65 - 0.196), 1e-5);

  raster::Image raw(3, 1, 1);
  raw.pixels = {0, 50, 100};
  ASSERT_TRUE(raster::write_png(path("r.png"), raw).ok());
  write("raw.yaml", yaml("r.png", "mode: raw\n"));
  const auto r = load_map_server(path("raw.yaml"));
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->at(grid::Index(0, 0)), 0.0F);
  EXPECT_FLOAT_EQ(r->at(grid::Index(1, 0)), 0.5F);
  EXPECT_TRUE(grid::CostGrid::is_lethal(r->at(grid::Index(2, 0))));
}

TEST_F(MapLoaders, MapServerErrorsNameKeyAndFile) {
  write("m.pgm", "P2\n1 1\n255\n254\n");
  struct Case {
    std::string yaml;
    std::string expected;
  };
  const Case cases[] = {
      {yaml("m.pgm", "mode: fancy\n"), "unknown mode 'fancy'"},
      {"image: m.pgm\nresolution: abc\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.6\nfree_thresh: 0.2\n",
       "key 'resolution' (line 2) has a wrong type"},
      {"image: m.pgm\nresolution: 1\norigin: [0, 0]\nnegate: 0\noccupied_thresh: 0.6\nfree_thresh: 0.2\n",
       "must be a list [x, y, yaw]"},
      {"image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.1\nfree_thresh: 0.2\n",
       "thresholds"},
      {"image: m.pgm\nresolution: 1\norigin: [0, 0, 0.5]\nnegate: 0\noccupied_thresh: 0.6\nfree_thresh: 0.2\n", "yaw"},
      {"- just\n- a list\n", "expected a map_server YAML mapping"},
      {yaml("absent.png"), "absent.png"},
  };
  for (const auto& c : cases) {
    write("bad.yaml", c.yaml);
    const auto r = load_map_server(path("bad.yaml"));
    ASSERT_FALSE(r.has_value()) << c.yaml;
    EXPECT_NE(r.error().message.find("bad.yaml"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find(c.expected), std::string::npos) << r.error().message;
  }
}

TEST_F(MapLoaders, ImagesRejectGarbageAndHugeHeaders) {
  write("junk.png", "\x89PNG\r\n\x1a\n garbage that is not a png stream");
  auto r = raster::read_image(path("junk.png"));
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kParse);
  write("text.pgm", "hello");
  EXPECT_FALSE(raster::read_image(path("text.pgm")).has_value());
  write("huge.pgm", "P5\n100000 100000\n255\n");
  r = raster::read_image(path("huge.pgm"), 1u << 20);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kLimitExceeded);
  write("p5_16.pgm", std::string("P5\n2 1\n65535\n\xff\xff\x00\x00", 18));
  r = raster::read_image(path("p5_16.pgm"));
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->pixels[0], 255);
  EXPECT_EQ(r->pixels[1], 0);
}

TEST_F(MapLoaders, WritePngIsAtomicAndRoundTrips) {
  raster::Image img(5, 4, 3);
  for (std::size_t i = 0; i < img.pixels.size(); ++i) {
    img.pixels[i] = static_cast<std::uint8_t>(i * 7);
  }
  ASSERT_TRUE(raster::write_png(path("rgb.png"), img).ok());
  const auto back = raster::read_image(path("rgb.png"));
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->pixels, img.pixels);
  for (const auto& entry : fs::directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << "temporary file left behind";
  }
  EXPECT_FALSE(raster::write_png(path("missing_dir/x.png"), img).ok());
}

TEST_F(MapLoaders, MovingAiMapAndScenario) {
  write("m.map", "type octile\nheight 2\nwidth 4\nmap\n.@TG\nSWO.\n");
  const auto grid = load_movingai_map(path("m.map"));
  ASSERT_TRUE(grid.has_value()) << grid.error().message;
  // Moving AI (x, y) counts y from the top; the grid's y counts from the bottom.
  EXPECT_EQ(grid->at(movingai_to_cell(0, 0, 2)), grid::CostGrid::kFree);
  EXPECT_TRUE(grid::CostGrid::is_lethal(grid->at(movingai_to_cell(1, 0, 2))));
  EXPECT_TRUE(grid::CostGrid::is_lethal(grid->at(movingai_to_cell(2, 0, 2))));
  EXPECT_EQ(grid->at(movingai_to_cell(3, 0, 2)), grid::CostGrid::kFree);
  EXPECT_EQ(grid->at(movingai_to_cell(0, 1, 2)), grid::CostGrid::kFree);
  EXPECT_TRUE(grid::CostGrid::is_lethal(grid->at(movingai_to_cell(1, 1, 2))));
  EXPECT_TRUE((cell_to_movingai(movingai_to_cell(3, 1, 2), 2) == grid::Index(3, 1)).all());

  write("s.scen", "version 1\n3\tm.map\t4\t2\t0\t0\t3\t1\t3.41421356\n");
  const auto scen = load_movingai_scenario(path("s.scen"));
  ASSERT_TRUE(scen.has_value()) << scen.error().message;
  ASSERT_EQ(scen->size(), 1U);
  EXPECT_EQ(scen->front().bucket, 3);
  EXPECT_TRUE((scen->front().goal == grid::Index(3, 1)).all());
  EXPECT_DOUBLE_EQ(scen->front().optimal_length, 3.41421356);

  write("bad.scen", "version 1\n0\tm.map\t4\t2\t0\t0\t9\t1\t3\n");
  const auto bad = load_movingai_scenario(path("bad.scen"));
  ASSERT_FALSE(bad.has_value());
  EXPECT_NE(bad.error().message.find("line 2"), std::string::npos);
  write("nover.scen", "0\tm.map\t4\t2\t0\t0\t3\t1\t3\n");
  EXPECT_FALSE(load_movingai_scenario(path("nover.scen")).has_value());
  write("type.map", "type tile\nheight 1\nwidth 1\nmap\n.\n");
  EXPECT_FALSE(load_movingai_map(path("type.map")).has_value());
  write("extra.map", "type octile\nheight 1\nwidth 1\nmap\n.\n..\n");
  EXPECT_FALSE(load_movingai_map(path("extra.map")).has_value());
  EXPECT_EQ(load_planning_map(path("m.txt")).error().code, ErrorCode::kUnsupported);
}

}  // namespace
}  // namespace ridgeline::terrain
