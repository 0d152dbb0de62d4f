// SIL map tools: the loader on the shipped masks and on malformed files, the loaded map through
// the firmware CoastMap, and the k-means segmentation against the GSHHG reference mask.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "firmware/core/rng.hpp"
#include "firmware/world/coast_map.hpp"
#include "sil/maps/kmeans.hpp"
#include "sil/maps/map_loader.hpp"
#include "sil/maps/png_io.hpp"

#include <CppUTest/TestHarness.h>

namespace maps = rdv::sil::maps;

namespace {

rdv::world::CoastMap g_map;
const std::string kData = std::string(RDV_SOURCE_DIR) + "/sil/data";
const std::string kTmp = RDV_TEST_TMP_DIR;

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

void write_file(const std::string& path, const std::string& bytes) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream f(path, std::ios::binary);
  f << bytes;
}

const char* kGoodMeta =
    "name: tiny\n"
    "size: 4 x 3 pixels, 10 m/pixel, 0.04 km x 0.03 km\n"
    "projection: WGS84 UTM, 32632; grid axis-aligned\n"
    "UTM extent (outer pixel edges): E 1000.0 .. 1040.0, N 5000.0 .. 5030.0\n"
    "corner lon/lat NW 1 2; NE 3 4\n";

std::string pgm(const std::string& header, std::size_t pixels, std::uint8_t value = 255) {
  return header + std::string(pixels, static_cast<char>(value));
}

// Writes <name>.pgm and <name>.txt into the temp dir, loads, and expects a failure whose message
// names `expect_file` (the .pgm or the .txt) and contains `expect_what`.
void expect_rejected(const std::string& name, const std::string& pgm_bytes, const std::string& meta,
                     const std::string& expect_what, bool blame_txt = false) {
  const std::string p = kTmp + "/" + name + ".pgm";
  const std::string t = kTmp + "/" + name + ".txt";
  write_file(p, pgm_bytes);
  write_file(t, meta);
  auto r = maps::load_map(p);
  CHECK_FALSE(r.ok());
  const std::string& e = r.error();
  if (!contains(e, blame_txt ? t : p) || !contains(e, expect_what)) {
    FAIL(("unexpected message for " + name + ": '" + e + "' (want '" + expect_what + "')").c_str());
  }
}

}  // namespace

TEST_GROUP(MapLoaderShipped){};

TEST(MapLoaderShipped, DefaultMapDimensionsExtentAndWaterFraction) {
  auto r = maps::load_map(kData + "/maps/no_oygarden_skerries.pgm");
  if (!r.ok()) FAIL(r.error().c_str());
  const auto& m = r.value();
  LONGS_EQUAL(350, m.rows);
  LONGS_EQUAL(350, m.cols);
  DOUBLES_EQUAL(10.0, m.cell_m, 0.0);
  LONGS_EQUAL(32632, m.meta.epsg);
  LONGS_EQUAL(32, m.meta.utm_zone);
  DOUBLES_EQUAL(274215.1, m.meta.e_min_m, 1e-6);
  DOUBLES_EQUAL(277715.1, m.meta.e_max_m, 1e-6);
  DOUBLES_EQUAL(6703361.5, m.meta.n_min_m, 1e-6);
  DOUBLES_EQUAL(6706861.5, m.meta.n_max_m, 1e-6);
  DOUBLES_EQUAL(0.709, m.water_fraction(), 0.0005);
  DOUBLES_EQUAL(m.meta.water_fraction, m.water_fraction(), 0.0005);  // agrees with its .txt
  STRCMP_EQUAL("no_oygarden_skerries", m.meta.name.c_str());

  const rdv::hal::MapView v = m.view();
  DOUBLES_EQUAL(3500.0, v.origin_north_m, 0.0);
  DOUBLES_EQUAL(0.0, v.origin_east_m, 0.0);
  DOUBLES_EQUAL(274215.1, v.utm_easting0_m, 1e-6);
  DOUBLES_EQUAL(6703361.5, v.utm_northing0_m, 1e-6);
  LONGS_EQUAL(32, v.utm_zone);

  // Through the firmware: the raster class matches the field's sign at every cell centre, and
  // row 0 is north (the first PGM row is the top of the local frame).
  CHECK(g_map.init(v) == rdv::Status::Ok);
  DOUBLES_EQUAL(0.0, g_map.south_m(), 0.0);
  DOUBLES_EQUAL(3500.0, g_map.north_m(), 0.0);
  std::size_t wet = 0;
  for (std::uint16_t r0 = 0; r0 < 350; ++r0)
    for (std::uint16_t c = 0; c < 350; ++c) {
      const bool w = m.water[static_cast<std::size_t>(r0) * 350 + c] != 0;
      wet += w;
      if (w != g_map.is_water(g_map.cell_north_m(r0), g_map.cell_east_m(c))) FAIL("sign of the field != raster");
    }
  LONGS_EQUAL(wet, g_map.water_cells());
}

TEST(MapLoaderShipped, OtherShippedMaps) {
  auto a = maps::load_map(kData + "/maps/sa_portlincoln_35km.pgm");
  if (!a.ok()) FAIL(a.error().c_str());
  DOUBLES_EQUAL(100.0, a.value().cell_m, 0.0);
  LONGS_EQUAL(-53, a.value().meta.utm_zone);  // southern hemisphere: EPSG 32753
  DOUBLES_EQUAL(567612.4, a.value().meta.e_min_m, 1e-6);
  DOUBLES_EQUAL(0.572, a.value().water_fraction(), 0.0005);
  auto b = maps::load_map(kData + "/maps/sa_sjb_reevesby.pgm");
  if (!b.ok()) FAIL(b.error().c_str());
  LONGS_EQUAL(350, b.value().rows);
  DOUBLES_EQUAL(b.value().meta.water_fraction, b.value().water_fraction(), 0.0005);
  LONGS_EQUAL(-53, b.value().meta.utm_zone);
}

TEST(MapLoaderShipped, ReferenceMaskReadsAsPgm) {
  auto r = maps::read_pgm(kData + "/images/bluemarble_south_australia_gshhg_water.pgm");
  if (!r.ok()) FAIL(r.error().c_str());
  LONGS_EQUAL(67, r.value().cols);
  LONGS_EQUAL(57, r.value().rows);
}

TEST(MapLoaderShipped, WriteThenReadRoundTrip) {
  maps::GreyRaster g;
  g.rows = 3;
  g.cols = 4;
  g.pixels = {0, 255, 255, 0, 255, 255, 255, 255, 0, 0, 0, 255};
  const std::string p = kTmp + "/roundtrip.pgm";
  std::filesystem::create_directories(kTmp);
  STRCMP_EQUAL("", maps::write_pgm(p, g, "a comment").c_str());
  maps::MapMetadata meta;
  meta.name = "roundtrip";
  meta.rows = 3;
  meta.cols = 4;
  meta.cell_m = 2.5;
  meta.epsg = 32753;
  meta.e_min_m = 100.0;
  meta.e_max_m = 110.0;
  meta.n_min_m = 200.0;
  meta.n_max_m = 207.5;
  STRCMP_EQUAL("", maps::write_metadata(maps::metadata_path_for(p), meta).c_str());
  auto r = maps::load_map(p);
  if (!r.ok()) FAIL(r.error().c_str());
  LONGS_EQUAL(-53, r.value().meta.utm_zone);
  DOUBLES_EQUAL(2.5, r.value().cell_m, 0.0);
  const std::vector<std::uint8_t> want = {0, 1, 1, 0, 1, 1, 1, 1, 0, 0, 0, 1};
  CHECK(r.value().water == want);
}

TEST_GROUP(MapLoaderMalformed){};

TEST(MapLoaderMalformed, AcceptsTheGoodBaselineWithComments) {
  const std::string p = kTmp + "/good.pgm";
  write_file(p, pgm("P5\n# a comment\n4 # inline comment\n3\n255\n", 12));
  write_file(kTmp + "/good.txt", kGoodMeta);
  auto r = maps::load_map(p);
  if (!r.ok()) FAIL(r.error().c_str());
  LONGS_EQUAL(3, r.value().rows);
  LONGS_EQUAL(4, r.value().cols);
}

TEST(MapLoaderMalformed, EachDefectRejectedWithFileAndReason) {
  const std::string hdr = "P5\n4 3\n255\n";
  expect_rejected("magic_p2", pgm("P2\n4 3\n255\n", 12), kGoodMeta, "bad magic 'P2'");
  expect_rejected("magic_png", "\x89PNG\r\n\x1a\n", kGoodMeta, "bad magic");
  expect_rejected("empty", "", kGoodMeta, "bad magic");
  expect_rejected("truncated_raster", pgm(hdr, 11), kGoodMeta, "truncated raster: 11 bytes, expected 4 x 3 = 12");
  expect_rejected("trailing", pgm(hdr, 13), kGoodMeta, "1 unexpected bytes after the 4 x 3 raster");
  expect_rejected("truncated_header", "P5\n4 3", kGoodMeta, "truncated header");
  expect_rejected("no_separator", "P5\n4 3\n255", kGoodMeta, "truncated raster");
  expect_rejected("maxval_1", pgm("P5\n4 3\n1\n", 12, 1), kGoodMeta, "maxval 1 not supported");
  expect_rejected("maxval_65535", pgm("P5\n4 3\n65535\n", 24), kGoodMeta, "maxval 65535 not supported");
  expect_rejected("bad_width", pgm("P5\nx4 3\n255\n", 12), kGoodMeta, "bad width 'x4'");
  expect_rejected("zero_height", pgm("P5\n4 0\n255\n", 0), kGoodMeta, "bad height '0'");
  expect_rejected("grey_value", pgm(hdr, 11) + std::string(1, '\x80'), kGoodMeta, "pixel value 128 at row 2, column 3");
  // Metadata defects name the .txt.
  const std::string good = pgm(hdr, 12);
  expect_rejected("size_mismatch", good,
                  "size: 5 x 3 pixels, 10 m/pixel\nprojection: WGS84 UTM, 32632\n"
                  "UTM extent (outer pixel edges): E 0 .. 50, N 0 .. 30\n",
                  "size mismatch: raster is 4 x 3 pixels but");
  expect_rejected("no_size", good,
                  "projection: WGS84 UTM, 32632\nUTM extent (outer pixel edges): E 0 .. 40, N 0 .. 30\n",
                  "missing field 'size'", true);
  expect_rejected("no_projection", good,
                  "size: 4 x 3 pixels, 10 m/pixel\nUTM extent (outer pixel edges): E 0 .. 40, N 0 .. 30\n",
                  "missing field 'projection'", true);
  expect_rejected("no_extent", good, "size: 4 x 3 pixels, 10 m/pixel\nprojection: WGS84 UTM, 32632\n",
                  "missing field 'UTM extent", true);
  expect_rejected("bad_cell", good,
                  "size: 4 x 3 pixels, ten m/pixel\nprojection: WGS84 UTM, 32632\n"
                  "UTM extent (outer pixel edges): E 0 .. 40, N 0 .. 30\n",
                  "bad number 'ten'", true);
  expect_rejected("bad_extent_number", good,
                  "size: 4 x 3 pixels, 10 m/pixel\nprojection: WGS84 UTM, 32632\n"
                  "UTM extent (outer pixel edges): E 0 .. 4O, N 0 .. 30\n",
                  "bad number '4O'", true);
  expect_rejected("extent_mismatch", good,
                  "size: 4 x 3 pixels, 10 m/pixel\nprojection: WGS84 UTM, 32632\n"
                  "UTM extent (outer pixel edges): E 0 .. 45, N 0 .. 30\n",
                  "does not match size 4 x 3 pixels at 10.000 m/pixel", true);
  expect_rejected("bad_epsg", good,
                  "size: 4 x 3 pixels, 10 m/pixel\nprojection: WGS84 UTM, 4326\n"
                  "UTM extent (outer pixel edges): E 0 .. 40, N 0 .. 30\n",
                  "EPSG '4326' is not a WGS84 UTM zone", true);
  expect_rejected("bad_size_form", good,
                  "size: 4 by 3\nprojection: WGS84 UTM, 32632\nUTM extent (outer pixel edges): E 0 .. 40, N 0 .. 30\n",
                  "expected '<cols> x <rows> pixels, <cell> m/pixel'", true);
  expect_rejected("bad_water_fraction", good, std::string(kGoodMeta) + "water fraction: 1.5\n", "bad number '1.5'",
                  true);
  // A missing metadata file.
  const std::string p = kTmp + "/orphan.pgm";
  write_file(p, good);
  std::filesystem::remove(kTmp + "/orphan.txt");
  auto r = maps::load_map(p);
  CHECK_FALSE(r.ok());
  CHECK(contains(r.error(), kTmp + "/orphan.txt: cannot open"));
  // A missing PGM.
  auto q = maps::load_map(kTmp + "/does_not_exist.pgm");
  CHECK(contains(q.error(), "does_not_exist.pgm: cannot open"));
}

TEST_GROUP(MapKmeans){};

TEST(MapKmeans, BlueMarbleAgreesWithGshhgAtLeast95Percent) {
  auto img = maps::read_png(kData + "/images/bluemarble_south_australia.png");
  if (!img.ok()) FAIL(img.error().c_str());
  LONGS_EQUAL(67, img.value().width);
  LONGS_EQUAL(57, img.value().height);
  auto ref = maps::read_pgm(kData + "/images/bluemarble_south_australia_gshhg_water.pgm");
  if (!ref.ok()) FAIL(ref.error().c_str());
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    maps::KmeansOptions opt;
    opt.k = 3;
    opt.seed = seed;
    maps::KmeansResult res;
    STRCMP_EQUAL("", maps::kmeans_segment(img.value(), opt, res).c_str());
    CHECK(res.converged);
    std::size_t agree = 0;
    for (std::size_t i = 0; i < res.water.size(); ++i) agree += (res.water[i] != 0) == (ref.value().pixels[i] >= 128);
    const double f = static_cast<double>(agree) / static_cast<double>(res.water.size());
    CHECK(f >= 0.95);
  }
}

TEST(MapKmeans, DeterministicAndLloydFixedPoint) {
  // Same seed, same result; at convergence each centre is the mean of its pixels and each pixel
  // is nearest to its own centre (the two conditions of a Lloyd fixed point of Eq. 15).
  maps::RgbImage im;
  im.width = 40;
  im.height = 30;
  rdv::Pcg32 rng(3u, 4u);
  for (std::uint32_t i = 0; i < im.width * im.height; ++i) {
    const int cls = static_cast<int>(rng.bounded(3));
    const int base[3][3] = {{20, 60, 160}, {130, 110, 60}, {220, 220, 210}};
    for (int c = 0; c < 3; ++c)
      im.rgb.push_back(static_cast<std::uint8_t>(base[cls][c] + static_cast<int>(rng.bounded(21)) - 10));
  }
  maps::KmeansOptions opt;
  opt.k = 3;
  opt.seed = 9;
  maps::KmeansResult a, b;
  STRCMP_EQUAL("", maps::kmeans_segment(im, opt, a).c_str());
  STRCMP_EQUAL("", maps::kmeans_segment(im, opt, b).c_str());
  CHECK(a.label == b.label);
  CHECK(a.converged);
  for (int j = 0; j < 3; ++j) {
    double s[3] = {0, 0, 0};
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.label.size(); ++i)
      if (a.label[i] == j) {
        for (int c = 0; c < 3; ++c) s[c] += im.rgb[3 * i + c];
        ++n;
      }
    LONGS_EQUAL(a.count[j], n);
    for (int c = 0; c < 3; ++c) DOUBLES_EQUAL(s[c] / n, a.centre_rgb[3 * j + c], 1e-9);
  }
  for (std::size_t i = 0; i < a.label.size(); ++i) {
    auto d2 = [&](int j) {
      double t = 0;
      for (int c = 0; c < 3; ++c)
        t += (im.rgb[3 * i + c] - a.centre_rgb[3 * j + c]) * (im.rgb[3 * i + c] - a.centre_rgb[3 * j + c]);
      return t;
    };
    for (int j = 0; j < 3; ++j) CHECK(d2(a.label[i]) <= d2(j));
  }
  // Three well-separated colour classes: exactly one is blue-over-red (water).
  int wet = 0;
  for (int j = 0; j < 3; ++j) wet += a.cluster_is_water[j];
  LONGS_EQUAL(1, wet);
  // Bad options are refused, not crashed on.
  opt.k = 0;
  CHECK(!maps::kmeans_segment(im, opt, a).empty());
  opt.k = 3;
  maps::RgbImage empty;
  CHECK(!maps::kmeans_segment(empty, opt, a).empty());
}

TEST(MapKmeans, PngErrorsNameTheFile) {
  const std::string p = kTmp + "/not_a.png";
  write_file(p, "hello");
  auto r = maps::read_png(p);
  CHECK_FALSE(r.ok());
  CHECK(contains(r.error(), p + ": not a PNG file"));
  const std::string t = kTmp + "/truncated.png";
  std::ifstream in(kData + "/images/bluemarble_south_australia.png", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  write_file(t, bytes.substr(0, bytes.size() / 2));
  auto q = maps::read_png(t);
  CHECK_FALSE(q.ok());
  CHECK(contains(q.error(), t + ": "));
}
