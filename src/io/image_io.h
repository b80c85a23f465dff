// Image files in and out through OpenImageIO. Every write is atomic: the image goes to a
// temporary file in the target's folder, which is then renamed over the target, so a reader
// never sees a partially written file (DESIGN.md section 4: "never a partial output file").
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace linea {

// A read or write failure; the message names the file.
class ImageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Float image, interleaved channels, row-major, first row = TOP of the image.
// pixels.size() == width * height * channels.
struct ImageF {
  int width = 0;
  int height = 0;
  int channels = 4;
  std::vector<float> pixels;
};

// 8-bit image, same layout as ImageF.
struct Image8 {
  int width = 0;
  int height = 0;
  int channels = 4;
  std::vector<std::uint8_t> pixels;
};

// Writes the first `channelsToWrite` channels of img (1 <= channelsToWrite <= img.channels) as a
// float32 OpenEXR file (never half), zip compression, channels named R,G,B,A (then C4, C5, ...).
// The format is EXR whatever the path's extension. Throws ImageError; on failure the target is
// left untouched and no temporary remains.
void writeExr(const std::string& path, const ImageF& img, int channelsToWrite = 3);

// Writes an 8-bit PNG with img.channels channels (1 grey, 2 grey+alpha, 3 RGB, 4 RGBA). The
// bytes are stored as given: colour is not divided by alpha. Same atomicity as writeExr.
void writePng(const std::string& path, const Image8& img);

// Reads the first subimage of any file OpenImageIO can read, as float, with the file's channel
// count. Integer formats map to [0, 1] (255 -> 1.0); no colour conversion, no alpha
// (un)premultiplication. Throws ImageError naming the path.
ImageF readImageF(const std::string& path);

// A group of outputs committed together: addExr/addPng write each image to its temporary at
// once (and throw ImageError there on failure), commit() renames them all onto their targets,
// the destructor removes every temporary not committed. So an error while adding the 3rd of 5
// files leaves none of them. Adding the same target twice replaces the earlier image. If a
// rename fails during commit() (rare: the target is a folder, the folder vanished), the files
// already renamed stay, the rest are removed, and ImageError is thrown.
class OutputBatch {
 public:
  OutputBatch() = default;
  OutputBatch(const OutputBatch&) = delete;
  OutputBatch& operator=(const OutputBatch&) = delete;
  ~OutputBatch();

  void addExr(const std::string& path, const ImageF& img, int channelsToWrite = 3);
  void addPng(const std::string& path, const Image8& img);
  void commit();
  std::size_t pending() const { return entries_.size(); }

 private:
  struct Entry {
    std::string target;
    std::string temporary;
  };
  void add(const std::string& path, const std::string& temporary);
  void discard() noexcept;
  std::vector<Entry> entries_;
};

// Difference statistics over all pixels and channels. A pair of values that are not equal and
// whose difference is not finite (NaN on either side, +inf against a number) counts as an
// infinite difference, so NaN never passes a tolerance. Equal infinities count as 0.
struct ImageDiff {
  double maxAbs = 0;
  double meanAbs = 0;
};

// Throws ImageError if the sizes or channel counts differ.
ImageDiff compareImages(const ImageF& a, const ImageF& b);

// An RGBA visualisation of |a - b|: channel c of the difference (c < 3) goes to R, G, B
// (a one-channel image is shown grey), scaled so that `scale` maps to 255 and clamped; alpha is
// 255. Channels beyond the third are not shown (compareImages covers them). Throws ImageError if
// the images differ in size or channels, or if scale is not positive and finite.
Image8 differenceImage(const ImageF& a, const ImageF& b, double scale);

}  // namespace linea
