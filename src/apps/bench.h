// `linea bench`: the suites (bench_suites.cpp) and what they share: the measurement of frames,
// the errors against the reference, and the results that bench_command.cpp writes out as
// results.json, results.csv, report.md and the data behind the plots.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gpu/renderer.h"
#include "scene/scene.h"

namespace linea::app {

struct BenchOptions {
  bool full = false;
  std::vector<std::string> suites;  // empty: all
  std::string outDir = "bench-results";
  int width = 320;
  int height = 240;
  int frames = 5;  // measured frames per configuration, after one warm-up frame
  std::string hotelRoom = "../shared/models-real/hotel-room/hotel-room.gltf";
  std::string backend;        // "": gpu::defaultBackend()
  std::optional<int> device;  // --device N: that EGL device
  bool help = false;
};

// A table for the plots: column 1 against each other column, one .dat file.
struct PlotData {
  std::string title, xlabel, ylabel;
  bool logx = false, logy = false;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};

struct BenchResults {
  nlohmann::json json = nlohmann::json::object();  // per suite
  // Long-format rows for results.csv: suite, scene, variant, parameter, metric, value.
  struct Row {
    std::string suite, scene, variant;
    double parameter;
    std::string metric;
    double value;
  };
  std::vector<Row> rows;
  std::map<std::string, PlotData> plots;  // by file name (without .dat)
  std::vector<std::string> report;        // markdown sections, in order
  struct Goal {
    std::string what;
    std::string measured;
    bool met;
    std::string limit;  // what limits it (said where it is missed)
  };
  std::vector<Goal> goals;

  void add(const std::string& suite, const std::string& scene, const std::string& variant,
           double parameter, const std::string& metric, double value) {
    rows.push_back({suite, scene, variant, parameter, metric, value});
  }
};

// Median times of `frames` frames after one warm-up frame, and the last frame itself.
struct Measured {
  double gbuffer = 0, lighting = 0, tonemap = 0, wall = 0;
  double tileLists = 0;        // CPU: the positions read back, the tile lists built and uploaded
  double occludersTested = 0;  // mean per covered pixel, all lights
  std::size_t overflowedPixels = 0;
  std::size_t truncatedPixels = 0;
  gpu::LightBufferInfo lightBuffer;
  gpu::Frame frame;
  std::vector<double> lightingFrames;  // each measured frame's lighting (with its tile lists)
};
// The median over the rounds of measureFramesInterleaved of a's frame's lighting time over b's
// (a and b measured in one call): each ratio of two frames rendered one after the other, so
// that a slow stretch of the machine that falls on one side's median does not move it.
double medianFrameRatio(const Measured& a, const Measured& b);
Measured measureFrames(const Scene& scene, const gpu::RenderSettings& settings, int frames);
// The same for several settings of one scene, their frames in turn (one of each, then the next
// of each), so that what else the machine does at the time falls on all of them alike: the
// ratios between them are then measured under the same conditions. At least `frames` rounds,
// and more until the rounds have taken minSeconds (those more stop at kMaxRounds): a scene whose
// frames are short is then measured over as long a stretch of the machine as one whose frames are
// long, so that a slow stretch of a few hundred milliseconds falls on a few of its rounds, not
// on most of them.
inline constexpr int kMaxRounds = 200;
std::vector<Measured> measureFramesInterleaved(const Scene& scene,
                                               const std::vector<gpu::RenderSettings>& settings,
                                               int frames, double minSeconds = 0.0);

// Error of `frame` against `reference` (diffuse + specular), over covered pixels, in 1/256 of
// the reference's peak.
struct ImageError256 {
  double max = 0, mean = 0;
};
ImageError256 errorAgainst(const gpu::Frame& frame, const gpu::Frame& reference);

double median(std::vector<double> v);

// Shared by the suites: the options, where scenes are written, a progress line.
struct BenchRun {
  BenchOptions options;
  std::string sceneDir;
  BenchResults results;
  Scene generated(const std::string& name, int level = 0);  // linea scene NAME, loaded
  std::set<std::string> written;                            // the scenes generated this run
  gpu::RenderSettings settings() const;                     // the run's size, defaults
  void progress(const std::string& line) const;
};

void benchTable1(BenchRun& run);
void benchTable2(BenchRun& run);
void benchTable3(BenchRun& run);
void benchCurves(BenchRun& run);
void benchCafeteria(BenchRun& run);
void benchEmission(BenchRun& run);  // bench_emission.cpp
void benchRooms(BenchRun& run);

}  // namespace linea::app
