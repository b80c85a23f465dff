#include "io/image_io.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

namespace linea {
namespace {

namespace fs = std::filesystem;

// A fresh folder per test under the system temp directory, removed afterwards.
class ImageIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("linea_io_test_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename());
    std::sort(names.begin(), names.end());
    return names;
  }
  fs::path dir_;
};

ImageF rampF(int w, int h, int c) {
  ImageF img{w, h, c, {}};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < c; ++k)
        img.pixels.push_back(0.1f * float(x) + 1.7f * float(y) - float(k));
  return img;
}

Image8 ramp8(int w, int h, int c) {
  Image8 img{w, h, c, {}};
  for (int i = 0; i < w * h * c; ++i) img.pixels.push_back(std::uint8_t((i * 37 + 11) % 256));
  return img;
}

std::uint32_t bits(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

TEST_F(ImageIoTest, ExrRoundTripIsBitExactFloat32) {
  ImageF img = rampF(5, 3, 4);
  // Values half precision would lose: tiny, beyond half's max, many mantissa bits, denormal.
  const float special[] = {
      1e-20f, 65504.0f * 4.0f, 1.0f + 1.0f / 4096.0f, -3.14159265f, 1e-40f, 0.0f,
      -0.0f,  1e30f,           0.33333334f,           123456.789f};
  for (std::size_t i = 0; i < std::size(special); ++i) img.pixels[i * 5] = special[i];
  const std::string p = path("round.exr");
  writeExr(p, img, 4);
  const ImageF back = readImageF(p);
  ASSERT_EQ(back.width, 5);
  ASSERT_EQ(back.height, 3);
  ASSERT_EQ(back.channels, 4);
  ASSERT_EQ(back.pixels.size(), img.pixels.size());
  for (std::size_t i = 0; i < img.pixels.size(); ++i)
    EXPECT_EQ(bits(back.pixels[i]), bits(img.pixels[i])) << "value " << i << ": " << img.pixels[i];

  // The file is float32, channels R,G,B,A, zip-compressed.
  auto in = OIIO::ImageInput::open(p);
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().format, OIIO::TypeDesc::FLOAT);
  ASSERT_EQ(in->spec().channelnames.size(), 4u);
  EXPECT_EQ(in->spec().channelnames[0], "R");
  EXPECT_EQ(in->spec().channelnames[1], "G");
  EXPECT_EQ(in->spec().channelnames[2], "B");
  EXPECT_EQ(in->spec().channelnames[3], "A");
  EXPECT_EQ(in->spec().get_string_attribute("compression"), "zip");
  in->close();
  EXPECT_EQ(listing(), std::vector<std::string>{"round.exr"});
}

TEST_F(ImageIoTest, ExrWritesAChannelPrefixAndKeepsTopRowFirst) {
  const ImageF img = rampF(4, 6, 4);
  const std::string p = path("rgb.exr");
  writeExr(p, img);  // default: 3 channels
  const ImageF back = readImageF(p);
  ASSERT_EQ(back.channels, 3);
  ASSERT_EQ(back.width, 4);
  ASSERT_EQ(back.height, 6);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 4; ++x)
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(back.pixels[std::size_t((y * 4 + x) * 3 + c)],
                  img.pixels[std::size_t((y * 4 + x) * 4 + c)]);
  EXPECT_THROW(writeExr(path("bad.exr"), img, 5), ImageError);
  EXPECT_THROW(writeExr(path("bad.exr"), img, 0), ImageError);
  ImageF wrongSize = img;
  wrongSize.pixels.pop_back();
  EXPECT_THROW(writeExr(path("bad.exr"), wrongSize), ImageError);
  EXPECT_EQ(listing(), std::vector<std::string>{"rgb.exr"});
}

TEST_F(ImageIoTest, ExrReplacesAnExistingFile) {
  const std::string p = path("out.exr");
  writeExr(p, rampF(2, 2, 3));
  ImageF second = rampF(3, 1, 3);
  writeExr(p, second);
  const ImageF back = readImageF(p);
  EXPECT_EQ(back.width, 3);
  EXPECT_EQ(back.pixels, second.pixels);
  EXPECT_EQ(listing(), std::vector<std::string>{"out.exr"});
}

TEST_F(ImageIoTest, PngRoundTripRgbaAndRgb) {
  // Colour with alpha below 1 (and 0) must come back as stored: no (un)premultiplication.
  Image8 rgba = ramp8(7, 5, 4);
  rgba.pixels[3] = 0;
  rgba.pixels[7] = 128;
  writePng(path("a.png"), rgba);
  ImageF back = readImageF(path("a.png"));
  ASSERT_EQ(back.width, 7);
  ASSERT_EQ(back.height, 5);
  ASSERT_EQ(back.channels, 4);
  for (std::size_t i = 0; i < rgba.pixels.size(); ++i)
    EXPECT_EQ(std::lround(back.pixels[i] * 255.0f), rgba.pixels[i]) << "value " << i;

  const Image8 rgb = ramp8(3, 4, 3);
  writePng(path("b.png"), rgb);
  back = readImageF(path("b.png"));
  ASSERT_EQ(back.channels, 3);
  for (std::size_t i = 0; i < rgb.pixels.size(); ++i)
    EXPECT_EQ(std::lround(back.pixels[i] * 255.0f), rgb.pixels[i]) << "value " << i;

  auto in = OIIO::ImageInput::open(path("b.png"));
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().format, OIIO::TypeDesc::UINT8);
  in->close();
  EXPECT_EQ(listing(), (std::vector<std::string>{"a.png", "b.png"}));
}

TEST_F(ImageIoTest, WritingIntoAMissingFolderThrowsAndLeavesNoFile) {
  const std::string exr = path("missing/x.exr");
  const std::string png = path("missing/x.png");
  try {
    writeExr(exr, rampF(2, 2, 3));
    FAIL() << "no exception";
  } catch (const ImageError& e) {
    EXPECT_NE(std::string(e.what()).find(exr), std::string::npos) << e.what();
  }
  EXPECT_THROW(writePng(png, ramp8(2, 2, 4)), ImageError);
  EXPECT_FALSE(fs::exists(path("missing")));
  EXPECT_TRUE(listing().empty());
}

TEST_F(ImageIoTest, FailedWriteLeavesTheOldTargetIntact) {
  // The target's name is taken by a folder: the rename fails, the temporary goes away.
  fs::create_directories(path("taken.png") + "/inside");
  EXPECT_THROW(writePng(path("taken.png"), ramp8(2, 2, 4)), ImageError);
  EXPECT_TRUE(fs::is_directory(path("taken.png")));
  EXPECT_EQ(listing(), std::vector<std::string>{"taken.png"});
}

TEST_F(ImageIoTest, BatchCommitRenamesAll) {
  const ImageF f = rampF(4, 4, 3);
  const Image8 b = ramp8(4, 4, 4);
  {
    OutputBatch batch;
    batch.addExr(path("beauty.exr"), f);
    batch.addExr(path("normal.exr"), f, 3);
    batch.addPng(path("beauty.png"), b);
    EXPECT_EQ(batch.pending(), 3u);
    // Before commit only temporaries exist, none under a target's name.
    for (const std::string& n : listing()) EXPECT_NE(n.find(".tmp-"), std::string::npos) << n;
    EXPECT_EQ(listing().size(), 3u);
    batch.commit();
    EXPECT_EQ(batch.pending(), 0u);
  }
  EXPECT_EQ(listing(), (std::vector<std::string>{"beauty.exr", "beauty.png", "normal.exr"}));
  EXPECT_EQ(readImageF(path("normal.exr")).pixels, f.pixels);
}

TEST_F(ImageIoTest, BatchFailingMidwayLeavesNothing) {
  const ImageF f = rampF(4, 4, 3);
  {
    OutputBatch batch;
    batch.addExr(path("first.exr"), f);
    EXPECT_THROW(batch.addExr(path("nowhere/second.exr"), f), ImageError);
    EXPECT_THROW(batch.addPng(path("nowhere/third.png"), ramp8(1, 1, 4)), ImageError);
  }  // destroyed without commit
  EXPECT_TRUE(listing().empty());
}

TEST_F(ImageIoTest, BatchNotCommittedLeavesNothing) {
  {
    OutputBatch batch;
    batch.addPng(path("a.png"), ramp8(2, 2, 3));
    batch.addPng(path("a.png"), ramp8(3, 3, 3));  // same target: the later image wins
    EXPECT_EQ(batch.pending(), 1u);
  }
  EXPECT_TRUE(listing().empty());
  OutputBatch batch;
  batch.addPng(path("a.png"), ramp8(2, 2, 3));
  batch.addPng(path("a.png"), ramp8(3, 3, 3));
  batch.commit();
  EXPECT_EQ(readImageF(path("a.png")).width, 3);
  EXPECT_EQ(listing(), std::vector<std::string>{"a.png"});
}

TEST(ImageDiffTest, CompareKnownData) {
  ImageF a{2, 1, 3, {0.f, 1.f, 2.f, 3.f, 4.f, 5.f}};
  ImageF b{2, 1, 3, {0.f, 1.5f, 2.f, 3.f, 3.f, 5.25f}};
  const ImageDiff d = compareImages(a, b);
  EXPECT_DOUBLE_EQ(d.maxAbs, 1.0);
  EXPECT_DOUBLE_EQ(d.meanAbs, (0.5 + 1.0 + 0.25) / 6.0);
  const ImageDiff same = compareImages(a, a);
  EXPECT_EQ(same.maxAbs, 0.0);
  EXPECT_EQ(same.meanAbs, 0.0);

  ImageF n = a;
  n.pixels[2] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(std::isinf(compareImages(a, n).maxAbs));
  EXPECT_TRUE(std::isinf(compareImages(n, n).maxAbs));  // NaN never passes
  ImageF inf = a;
  inf.pixels[0] = std::numeric_limits<float>::infinity();
  EXPECT_EQ(compareImages(inf, inf).maxAbs, 0.0);

  ImageF other{3, 1, 2, std::vector<float>(6, 0.f)};
  EXPECT_THROW(compareImages(a, other), ImageError);
  ImageF rgba{2, 1, 4, std::vector<float>(8, 0.f)};
  EXPECT_THROW(compareImages(a, rgba), ImageError);
}

TEST(ImageDiffTest, DifferenceImageKnownData) {
  ImageF a{2, 1, 3, {0.f, 0.f, 0.f, 1.f, 1.f, 1.f}};
  ImageF b{2, 1, 3, {0.1f, -0.05f, 0.f, 1.f, 1.3f, 0.8f}};
  const Image8 d = differenceImage(a, b, 0.1);  // 0.1 -> 255
  ASSERT_EQ(d.width, 2);
  ASSERT_EQ(d.height, 1);
  ASSERT_EQ(d.channels, 4);
  const std::vector<std::uint8_t> expect = {255, 128, 0, 255, 0, 255, 255, 255};
  EXPECT_EQ(d.pixels, expect);

  ImageF g1{1, 2, 1, {0.f, 0.5f}};
  ImageF g2{1, 2, 1, {0.25f, 0.5f}};
  const Image8 grey = differenceImage(g1, g2, 1.0);
  EXPECT_EQ(grey.pixels, (std::vector<std::uint8_t>{64, 64, 64, 255, 0, 0, 0, 255}));

  EXPECT_THROW(differenceImage(a, b, 0.0), ImageError);
  EXPECT_THROW(differenceImage(a, g1, 1.0), ImageError);
}

TEST(ImageReadTest, MissingFileThrowsWithThePath) {
  const std::string p =
      (fs::temp_directory_path() / "linea_io_test_does_not_exist" / "nothing.exr").string();
  try {
    readImageF(p);
    FAIL() << "no exception";
  } catch (const ImageError& e) {
    EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace linea
