#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "ridgeline/terrain/EsriAscii.hpp"

namespace ridgeline::terrain {
namespace {

std::string temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("rl_asc_" + std::to_string(::getpid()) + "_" + name)).string();
}

TEST(EsriAscii, RoundTripKeepsGeometryValuesAndNoData) {
  grid::Raster r;
  r.geometry.width = 4;
  r.geometry.height = 3;
  r.geometry.resolution_m = 0.5;
  r.geometry.origin_m = grid::Position(100.0, -20.0);
  r.values = {1.5F, 2.0F, NAN, 4.25F, 5, 6, 7, 8, -9.125F, 10, 11, 12};
  const std::string path = temp("rt.asc");
  ASSERT_TRUE(write_esri_ascii(path, r).ok());
  const auto back = read_esri_ascii(path);
  ASSERT_TRUE(back.has_value()) << back.error().message;
  EXPECT_EQ(back->geometry, r.geometry);
  for (std::size_t i = 0; i < r.values.size(); ++i) {
    if (std::isnan(r.values[i])) {
      EXPECT_TRUE(std::isnan(back->values[i]));
    } else {
      EXPECT_FLOAT_EQ(back->values[i], r.values[i]);
    }
  }
  std::filesystem::remove(path);
}

TEST(EsriAscii, FirstRowIsNorthAndCentreOriginsShift) {
  const std::string path = temp("north.asc");
  std::ofstream(path) << "ncols 2\nnrows 2\nxllcenter 0.5\nyllcenter 0.5\ncellsize 1\n1 2\n3 4\n";
  const auto r = read_esri_ascii(path);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->geometry.origin_m, grid::Position(0.0, 0.0));
  EXPECT_EQ(r->values[r->geometry.linear(grid::Index(0, 1))], 1.0F);  // top-left of the file
  EXPECT_EQ(r->values[r->geometry.linear(grid::Index(1, 0))], 4.0F);
  std::filesystem::remove(path);
}

TEST(EsriAscii, BadFilesGiveLineAndProblem) {
  struct Case {
    const char* content;
    const char* expected;
  };
  const Case cases[] = {
      {"ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n3\n", "truncated data"},
      {"ncols 2\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n", "more than ncols * nrows"},
      {"ncols 2\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 x\n", ":6: expected a number"},
      {"ncols -2\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n", ":1: ncols must be a positive"},
      {"ncols 2\nnrows 1\nxllcorner 0\ncellsize 1\n1 2\n", "incomplete header"},
      {"ncols 2\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 0\n1 2\n", "cellsize must be positive"},
      {"ncols 2\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1\nbanana 3\n1 2\n", "unknown header key 'banana'"},
  };
  for (const auto& c : cases) {
    const std::string path = temp("bad.asc");
    std::ofstream(path) << c.content;
    const auto r = read_esri_ascii(path);
    ASSERT_FALSE(r.has_value()) << c.content;
    EXPECT_NE(r.error().message.find(path), std::string::npos);
    EXPECT_NE(r.error().message.find(c.expected), std::string::npos) << r.error().message;
    std::filesystem::remove(path);
  }
  const std::string big = temp("big.asc");
  std::ofstream(big) << "ncols 100000\nnrows 100000\nxllcorner 0\nyllcorner 0\ncellsize 1\n1\n";
  const auto r = read_esri_ascii(big, 1000000);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kLimitExceeded);
  std::filesystem::remove(big);
}

}  // namespace
}  // namespace ridgeline::terrain
