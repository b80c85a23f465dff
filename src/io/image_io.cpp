#include "io/image_io.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <limits>
#include <system_error>

#include <OpenImageIO/imageio.h>

namespace linea {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& path, const std::string& message) {
  throw ImageError(path + ": " + message);
}

// "<dir>/<stem>.tmp-<pid><ext>": same folder (so the rename stays on one file system) and the
// same extension (so any tool that looks at the name still sees the format).
std::string temporaryPathFor(const std::string& path) {
  const fs::path p(path);
  const std::string name =
      p.stem().string() + ".tmp-" + std::to_string(::getpid()) + p.extension().string();
  return (p.parent_path() / name).string();
}

void removeQuietly(const std::string& path) noexcept {
  std::error_code ec;
  fs::remove(path, ec);
}

std::size_t pixelCount(int width, int height, int channels, const std::string& path) {
  if (width <= 0 || height <= 0)
    fail(path, "image size " + std::to_string(width) + "x" + std::to_string(height) +
                   " is empty or negative");
  if (channels <= 0) fail(path, "image has " + std::to_string(channels) + " channels");
  return std::size_t(width) * std::size_t(height) * std::size_t(channels);
}

template <class Img>
void checkImage(const Img& img, const std::string& path) {
  const std::size_t n = pixelCount(img.width, img.height, img.channels, path);
  if (img.pixels.size() != n)
    fail(path, "image holds " + std::to_string(img.pixels.size()) + " values, expected " +
                   std::to_string(img.width) + "x" + std::to_string(img.height) + "x" +
                   std::to_string(img.channels) + " = " + std::to_string(n));
}

std::string oiioError(const OIIO::ImageOutput* out) {
  std::string e = out ? out->geterror() : std::string();
  const std::string global = OIIO::geterror();
  if (e.empty()) e = global;
  if (e.empty()) e = "unknown OpenImageIO error";
  return e;
}

// Writes one image to `temporary` with the named OIIO format. `data` holds the spec's channels
// among `stride` interleaved ones (writing a prefix of the channels). On failure removes the
// temporary and throws ImageError naming `target`.
void writeTemporary(const std::string& target, const std::string& temporary, const char* format,
                    const OIIO::ImageSpec& spec, const void* data, std::size_t pixelStride) {
  auto out = OIIO::ImageOutput::create(format);
  if (!out)
    fail(target, std::string("cannot create the ") + format + " writer: " + oiioError(nullptr));
  bool ok = out->open(temporary, spec);
  if (ok) {
    ok = out->write_image(spec.format, data, OIIO::stride_t(pixelStride));
    ok = out->close() && ok;
  }
  if (!ok) {
    const std::string message = oiioError(out.get());
    out.reset();
    removeQuietly(temporary);
    fail(target, "cannot write: " + message);
  }
}

// Renames temporary onto target (atomic replace on POSIX); on failure removes the temporary.
void commitTemporary(const std::string& target, const std::string& temporary) {
  std::error_code ec;
  fs::rename(temporary, target, ec);
  if (ec) {
    removeQuietly(temporary);
    fail(target, "cannot rename " + temporary + " onto it: " + ec.message());
  }
}

void writeExrTemporary(const std::string& path, const std::string& temporary, const ImageF& img,
                       int channelsToWrite) {
  checkImage(img, path);
  if (channelsToWrite < 1 || channelsToWrite > img.channels)
    fail(path, "cannot write " + std::to_string(channelsToWrite) + " channels of an image with " +
                   std::to_string(img.channels));
  OIIO::ImageSpec spec(img.width, img.height, channelsToWrite, OIIO::TypeDesc::FLOAT);
  static const char* const names[] = {"R", "G", "B", "A"};
  spec.channelnames.clear();
  // Built by append, not operator+: GCC 12 at -O3 warns falsely (-Wrestrict) inside
  // std::string's operator+ with a literal.
  for (int c = 0; c < channelsToWrite; ++c)
    spec.channelnames.push_back(c < 4 ? std::string(names[c])
                                      : std::string("C").append(std::to_string(c)));
  spec.alpha_channel = channelsToWrite >= 4 ? 3 : -1;
  spec.attribute("compression", "zip");
  writeTemporary(path, temporary, "openexr", spec, img.pixels.data(),
                 std::size_t(img.channels) * sizeof(float));
}

void writePngTemporary(const std::string& path, const std::string& temporary, const Image8& img) {
  checkImage(img, path);
  if (img.channels > 4)
    fail(path, "a PNG holds at most 4 channels, the image has " + std::to_string(img.channels));
  OIIO::ImageSpec spec(img.width, img.height, img.channels, OIIO::TypeDesc::UINT8);
  // OIIO treats alpha as premultiplied and would divide colour by alpha when writing PNG's
  // unassociated alpha; our bytes are already what the file should hold.
  spec.attribute("oiio:UnassociatedAlpha", 1);
  writeTemporary(path, temporary, "png", spec, img.pixels.data(), std::size_t(img.channels));
}

}  // namespace

void writeExr(const std::string& path, const ImageF& img, int channelsToWrite) {
  const std::string temporary = temporaryPathFor(path);
  writeExrTemporary(path, temporary, img, channelsToWrite);
  commitTemporary(path, temporary);
}

void writePng(const std::string& path, const Image8& img) {
  const std::string temporary = temporaryPathFor(path);
  writePngTemporary(path, temporary, img);
  commitTemporary(path, temporary);
}

ImageF readImageF(const std::string& path) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // keep PNG/TIFF colour as stored
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) fail(path, "cannot read: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  ImageF img;
  img.width = spec.width;
  img.height = spec.height;
  img.channels = spec.nchannels;
  if (img.width <= 0 || img.height <= 0 || img.channels <= 0) {
    in->geterror();
    fail(path, "image has no pixels");
  }
  img.pixels.resize(std::size_t(img.width) * std::size_t(img.height) * std::size_t(img.channels));
  const bool ok = in->read_image(0, 0, 0, img.channels, OIIO::TypeDesc::FLOAT, img.pixels.data());
  if (!ok) {
    std::string e = in->geterror();
    if (e.empty()) e = OIIO::geterror();
    fail(path, "cannot read pixels: " + e);
  }
  in->close();
  return img;
}

// ---- OutputBatch ----

OutputBatch::~OutputBatch() {
  discard();
}

void OutputBatch::discard() noexcept {
  for (const Entry& e : entries_) removeQuietly(e.temporary);
  entries_.clear();
}

void OutputBatch::add(const std::string& path, const std::string& temporary) {
  for (const Entry& e : entries_)
    if (e.target == path) return;  // same temporary, just overwritten
  entries_.push_back({path, temporary});
}

void OutputBatch::addExr(const std::string& path, const ImageF& img, int channelsToWrite) {
  const std::string temporary = temporaryPathFor(path);
  writeExrTemporary(path, temporary, img, channelsToWrite);
  add(path, temporary);
}

void OutputBatch::addPng(const std::string& path, const Image8& img) {
  const std::string temporary = temporaryPathFor(path);
  writePngTemporary(path, temporary, img);
  add(path, temporary);
}

void OutputBatch::commit() {
  while (!entries_.empty()) {
    const Entry e = entries_.front();
    entries_.erase(entries_.begin());
    try {
      commitTemporary(e.target, e.temporary);
    } catch (...) {
      discard();
      throw;
    }
  }
}

// ---- differences ----

namespace {

void checkSameShape(const ImageF& a, const ImageF& b, const char* what) {
  const auto shape = [](const ImageF& i) {
    return std::to_string(i.width) + "x" + std::to_string(i.height) + "x" +
           std::to_string(i.channels);
  };
  if (a.width != b.width || a.height != b.height || a.channels != b.channels)
    throw ImageError(std::string(what) + ": images differ in shape (" + shape(a) + " vs " +
                     shape(b) + ")");
  const std::size_t n = std::size_t(std::max(a.width, 0)) * std::size_t(std::max(a.height, 0)) *
                        std::size_t(std::max(a.channels, 0));
  if (a.pixels.size() != n || b.pixels.size() != n)
    throw ImageError(std::string(what) + ": pixel data does not match the size " + shape(a));
}

double absDifference(float x, float y) {
  if (x == y) return 0.0;  // includes equal infinities
  const double d = std::fabs(double(x) - double(y));
  return std::isfinite(d) ? d : std::numeric_limits<double>::infinity();
}

}  // namespace

ImageDiff compareImages(const ImageF& a, const ImageF& b) {
  checkSameShape(a, b, "compareImages");
  ImageDiff r;
  if (a.pixels.empty()) return r;
  double sum = 0.0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const double d = absDifference(a.pixels[i], b.pixels[i]);
    r.maxAbs = std::max(r.maxAbs, d);
    sum += d;
  }
  r.meanAbs = sum / double(a.pixels.size());
  return r;
}

Image8 differenceImage(const ImageF& a, const ImageF& b, double scale) {
  checkSameShape(a, b, "differenceImage");
  if (!(scale > 0.0) || !std::isfinite(scale))
    throw ImageError("differenceImage: scale must be positive and finite, got " +
                     std::to_string(scale));
  Image8 out;
  out.width = a.width;
  out.height = a.height;
  out.channels = 4;
  const std::size_t count = std::size_t(a.width) * std::size_t(a.height);
  out.pixels.assign(count * 4, 0);
  const int shown = std::min(a.channels, 3);
  for (std::size_t p = 0; p < count; ++p) {
    std::uint8_t* o = &out.pixels[p * 4];
    for (int c = 0; c < shown; ++c) {
      const std::size_t i = p * std::size_t(a.channels) + std::size_t(c);
      const double v = absDifference(a.pixels[i], b.pixels[i]) / scale * 255.0;
      o[c] = std::uint8_t(std::lround(std::min(v, 255.0)));  // inf -> 255
    }
    if (a.channels == 1) o[1] = o[2] = o[0];
    o[3] = 255;
  }
  return out;
}

}  // namespace linea
