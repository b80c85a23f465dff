// `linea bench`: runs the suites (bench_suites.cpp) in one process on one context, then writes
// results.json, results.csv, report.md and plots/*.dat, and draws plots/*.png with
// tools/plot-bench.sh (gnuplot) when gnuplot is installed.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include "apps/bench.h"
#include "apps/commands.h"
#include "apps/options.h"
#include "gpu/context.h"
#include "scene/gltf_loader.h"
#include "scene/scene_generators.h"

namespace linea::app {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<Measured> measureFramesInterleaved(const Scene& scene,
                                               const std::vector<gpu::RenderSettings>& settings,
                                               int frames, double minSeconds) {
  std::vector<std::unique_ptr<gpu::Renderer>> renderers;
  for (const gpu::RenderSettings& s : settings) {
    renderers.push_back(std::make_unique<gpu::Renderer>(scene, s));
    renderers.back()->render();  // warm-up: caches, first-use allocations
  }
  struct Samples {
    std::vector<double> g, l, t, w, tiles;
  };
  std::vector<Samples> samples(settings.size());
  std::vector<Measured> out(settings.size());
  const auto start = Clock::now();
  auto seconds = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  for (int i = 0; i < std::max(frames, 1) || (i < kMaxRounds && seconds() < minSeconds); ++i) {
    for (std::size_t k = 0; k < renderers.size(); ++k) {
      Samples& s = samples[k];
      Measured& m = out[k];
      const auto t0 = Clock::now();
      gpu::Frame f = renderers[k]->render();
      s.w.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      s.g.push_back(f.times.gbuffer);
      s.l.push_back(f.times.lighting);
      s.t.push_back(f.times.tonemap);
      s.tiles.push_back(f.times.tileLists);
      m.occludersTested = f.meanOccludersTested;
      m.overflowedPixels = f.overflowedPixels;
      m.truncatedPixels = f.truncatedPixels;
      m.frame = std::move(f);
    }
  }
  for (std::size_t k = 0; k < renderers.size(); ++k) {
    const Samples& s = samples[k];
    Measured& m = out[k];
    m.gbuffer = median(s.g);
    // The lighting's cost includes building its tile lists (CPU), in every suite: on a software
    // rasteriser the CPU is what runs the pass.
    m.lighting = median(s.l) + median(s.tiles);
    m.tonemap = median(s.t);
    m.tileLists = median(s.tiles);
    m.wall = median(s.w);
    m.lightBuffer = renderers[k]->lightBufferInfo();
    for (std::size_t i = 0; i < s.l.size(); ++i) m.lightingFrames.push_back(s.l[i] + s.tiles[i]);
  }
  return out;
}

double medianFrameRatio(const Measured& a, const Measured& b) {
  std::vector<double> ratios;
  for (std::size_t i = 0; i < std::min(a.lightingFrames.size(), b.lightingFrames.size()); ++i)
    ratios.push_back(a.lightingFrames[i] / std::max(b.lightingFrames[i], 1e-6));
  return median(ratios);
}

Measured measureFrames(const Scene& scene, const gpu::RenderSettings& settings, int frames) {
  return std::move(measureFramesInterleaved(scene, {settings}, frames).front());
}

ImageError256 errorAgainst(const gpu::Frame& frame, const gpu::Frame& reference) {
  ImageError256 e;
  const std::size_t n = std::min(frame.diffuse.size(), reference.diffuse.size());
  double peak = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(reference.position[i].w > 0.0f)) continue;
    const glm::dvec3 r = glm::dvec3(reference.diffuse[i]) + glm::dvec3(reference.specular[i]);
    peak = std::max({peak, r.x, r.y, r.z});
  }
  if (!(peak > 0.0)) return e;
  double sum = 0.0;
  std::size_t covered = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(reference.position[i].w > 0.0f)) continue;
    const glm::dvec3 a = glm::dvec3(frame.diffuse[i]) + glm::dvec3(frame.specular[i]);
    const glm::dvec3 r = glm::dvec3(reference.diffuse[i]) + glm::dvec3(reference.specular[i]);
    const glm::dvec3 d = glm::abs(a - r);
    const double err = 256.0 * std::max({d.x, d.y, d.z}) / peak;
    e.max = std::max(e.max, std::isfinite(err) ? err : 1e30);
    sum += std::isfinite(err) ? err : 1e30;
    ++covered;
  }
  e.mean = covered ? sum / double(covered) : 0.0;
  return e;
}

Scene BenchRun::generated(const std::string& name, int level) {
  const std::string path =
      (fs::path(sceneDir) / (name + (level ? "-" + std::to_string(level) : "") + ".gltf")).string();
  // Written afresh once in every run: a file left by an earlier run holds what the generator
  // made then (a scene generated before a change was measured as if after it).
  if (written.insert(path).second) generateScene(name, level)->write(path);
  return loadGltf(path);
}

gpu::RenderSettings BenchRun::settings() const {
  gpu::RenderSettings rs;
  rs.width = options.width;
  rs.height = options.height;
  rs.exposure = 1.0f;  // no auto-exposure pass of its own in the timings
  return rs;
}

void BenchRun::progress(const std::string& line) const {
  std::fprintf(stderr, "linea bench: %s\n", line.c_str());
}

namespace {

const char* const kSuites[] = {"table1",    "table2",   "table3", "curves",
                               "cafeteria", "emission", "rooms"};

std::string benchUsage() {
  return R"(usage: linea bench [options]

Measures the speed/accuracy trade on this machine, in one run: the paper's Tables I-III, the
curves of error and cost, the cafeteria frame, the cost of shadows in real rooms. Writes DIR/results.json, DIR/results.csv,
DIR/report.md and DIR/plots/ (PNGs drawn with gnuplot through tools/plot-bench.sh when gnuplot
is installed; the .dat files always).

options:
  --quick              the quick mode (default): k = 1, 2, 4, ..., 64 point lights, fewer
                       curve points; under 2 minutes at 320x240 on 2 cores (llvmpipe)
  --full               every k = 1..64, every degree, larger levels and sizes
  --suites LIST        comma-separated, from: table1, table2, table3, curves, cafeteria,
                       emission, rooms (default: all)
  -o, --output DIR     where the results go (default bench-results)
  --size WxH           image size (default 320x240)
  --frames N           measured frames per configuration after one warm-up (default 5, >= 5
                       recommended; the median is reported); the rooms suite measures
                       more rounds, until each room's have taken 3 s (8 s with --full)
  --backend B          osmesa (default; $LINEA_BACKEND where set, egl without OSMesa) or egl
                       (headless EGL: the GPU where there is one)
  --device N           EGL device N (implies --backend egl; linea render --list-devices)
  --hotel-room PATH    the hotel room glTF for the build-time curve and rooms (default
                       ../shared/models-real/hotel-room/hotel-room.gltf)
  -h, --help           show this help

Times are GPU times from GL timer queries unless marked CPU or wall.
exit status: 0 success, 2 usage error, 1 other failure.
)";
}

BenchOptions parseBenchOptions(const std::vector<std::string>& rawArgs) {
  const std::vector<std::string> args = splitLongOptions(rawArgs);
  BenchOptions o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError(a + ": missing value");
      return args[++i];
    };
    if (a == "-h" || a == "--help") {
      o.help = true;
    } else if (a == "--quick") {
      o.full = false;
    } else if (a == "--full") {
      o.full = true;
    } else if (a == "--suites") {
      std::stringstream ss(value());
      for (std::string s; std::getline(ss, s, ',');) {
        if (std::find(std::begin(kSuites), std::end(kSuites), s) == std::end(kSuites))
          throw UsageError("--suites: unknown suite '" + s +
                           "' (table1, table2, table3, curves, cafeteria, emission)");
        o.suites.push_back(s);
      }
    } else if (a == "-o" || a == "--output") {
      o.outDir = value();
    } else if (a == "--size") {
      parseSize(value(), o.width, o.height);
    } else if (a == "--frames") {
      o.frames = parseInt("--frames", value(), 1, 1000);
    } else if (a == "--backend") {
      o.backend = parseBackend(value());
    } else if (a == "--device") {
      o.device = parseInt("--device", value(), 0, 1023);
    } else if (a == "--hotel-room") {
      o.hotelRoom = value();
    } else {
      throw UsageError("unknown argument '" + a + "' (see linea bench --help)");
    }
  }
  if (o.device && o.backend == "osmesa")
    throw UsageError("--device: chooses an EGL device, not with --backend osmesa");
  return o;
}

std::string firstLineWith(const std::string& file, const std::string& key) {
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key, 0) == 0) {
      const auto colon = line.find(':');
      std::string v = colon == std::string::npos ? line : line.substr(colon + 1);
      v.erase(0, v.find_first_not_of(" \t"));
      return v;
    }
  return "unknown";
}

nlohmann::json machineJson(const gpu::Context& ctx, const BenchOptions& o) {
  const std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return {{"cpu", firstLineWith("/proc/cpuinfo", "model name")},
          {"cores", std::thread::hardware_concurrency()},
          {"memory", firstLineWith("/proc/meminfo", "MemTotal")},
          {"gl_platform", ctx.platform()},
          {"gl_renderer", ctx.renderer()},
          {"gl_version", ctx.glVersion()},
          {"gl_reset_notification", ctx.resetNotification()},
          {"resolution", std::to_string(o.width) + "x" + std::to_string(o.height)},
          {"frames_per_configuration", o.frames},
          {"mode", o.full ? "full" : "quick"},
          {"date", date}};
}

void writeFile(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error(path.string() + ": cannot write");
  }
  fs::rename(tmp, path);
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// tools/plot-bench.sh of the source tree this binary was built from.
fs::path plotScript() {
  return fs::path(LINEA_SOURCE_DIR) / "tools" / "plot-bench.sh";
}

}  // namespace

int benchCommand(const std::vector<std::string>& args) {
  BenchOptions o;
  try {
    o = parseBenchOptions(args);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "linea: error: %s\n", e.what());
    return 2;
  }
  if (o.help) {
    std::fputs(benchUsage().c_str(), stdout);
    return 0;
  }
  if (o.suites.empty()) o.suites.assign(std::begin(kSuites), std::end(kSuites));
  const auto t0 = Clock::now();
  BenchRun run;
  run.options = o;
  try {
    fs::create_directories(fs::path(o.outDir) / "plots");
    run.sceneDir = (fs::path(o.outDir) / "scenes").string();
    fs::create_directories(run.sceneDir);
    auto ctx = gpu::createHeadlessContext(o.backend, o.device);
    const nlohmann::json machine = machineJson(*ctx, o);
    std::fprintf(stderr, "linea bench: %s mode, %dx%d, %s\n", o.full ? "full" : "quick", o.width,
                 o.height, ctx->description().c_str());
    // Settle the machine first (driver caches, clocks), so the first configuration measured is
    // not the odd one out.
    {
      gpu::RenderSettings rs = run.settings();
      measureFrames(run.generated("table1-cube"), rs, 10);
    }
    for (const std::string& s : o.suites) {
      if (s == "table1") benchTable1(run);
      if (s == "table2") benchTable2(run);
      if (s == "table3") benchTable3(run);
      if (s == "curves") benchCurves(run);
      if (s == "cafeteria") benchCafeteria(run);
      if (s == "emission") benchEmission(run);
      if (s == "rooms") benchRooms(run);
    }
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    BenchResults& r = run.results;

    // Data for the plots, then the plots.
    for (const auto& [name, p] : r.plots) {
      std::ostringstream dat;
      dat << "# " << p.title << "\n# xlabel: " << p.xlabel << "\n# ylabel: " << p.ylabel
          << "\n# log: " << (p.logx ? "x" : "") << (p.logy ? "y" : "") << "\n";
      for (std::size_t c = 0; c < p.columns.size(); ++c) dat << (c ? " " : "") << p.columns[c];
      dat << "\n";
      for (const auto& row : p.rows) {
        for (std::size_t c = 0; c < row.size(); ++c) dat << (c ? " " : "") << row[c];
        dat << "\n";
      }
      writeFile(fs::path(o.outDir) / "plots" / (name + ".dat"), dat.str());
    }
    std::string plotNote;
    const bool haveGnuplot = std::system("command -v gnuplot >/dev/null 2>&1") == 0;
    if (haveGnuplot && fs::exists(plotScript())) {
      const std::string cmd =
          "bash '" + plotScript().string() + "' '" + (fs::path(o.outDir) / "plots").string() + "'";
      if (std::system(cmd.c_str()) != 0) plotNote = "tools/plot-bench.sh failed; see stderr.";
    } else {
      plotNote =
          "gnuplot is not installed (apt-get install gnuplot-nox), so plots/*.png are "
          "missing; the data is in plots/*.dat (draw with tools/plot-bench.sh).";
    }

    nlohmann::json results = r.json;
    results["machine"] = machine;
    results["seconds"] = seconds;
    nlohmann::json goals = nlohmann::json::array();
    for (const auto& g : r.goals)
      goals.push_back(
          {{"goal", g.what}, {"measured", g.measured}, {"met", g.met}, {"limit", g.limit}});
    results["goals"] = goals;
    writeFile(fs::path(o.outDir) / "results.json", results.dump(2) + "\n");

    std::ostringstream csv;
    csv << "suite,scene,variant,parameter,metric,value\n";
    for (const auto& row : r.rows)
      csv << csvField(row.suite) << "," << csvField(row.scene) << "," << csvField(row.variant)
          << "," << row.parameter << "," << csvField(row.metric) << "," << row.value << "\n";
    writeFile(fs::path(o.outDir) / "results.csv", csv.str());

    std::ostringstream md;
    md << "# linea bench\n\n"
       << "| | |\n|---|---|\n"
       << "| CPU | " << machine["cpu"].get<std::string>() << ", " << machine["cores"] << " cores, "
       << machine["memory"].get<std::string>() << " |\n"
       << "| GL | " << machine["gl_platform"].get<std::string>() << ": "
       << machine["gl_renderer"].get<std::string>() << ", "
       << machine["gl_version"].get<std::string>() << " |\n"
       << "| resolution | " << o.width << "x" << o.height << " |\n"
       << "| mode | " << (o.full ? "full" : "quick") << ", " << o.frames
       << " measured frames per configuration (median) after one warm-up |\n"
       << "| date | " << machine["date"].get<std::string>() << " |\n"
       << "| run time | " << seconds << " s |\n\n";
    if (!plotNote.empty()) md << "*" << plotNote << "*\n\n";
    if (!r.goals.empty()) {
      md << "## Goals\n\n| goal | measured | met | what limits it |\n|---|---|---|---|\n";
      for (const auto& g : r.goals)
        md << "| " << g.what << " | " << g.measured << " | " << (g.met ? "yes" : "**no**") << " | "
           << (g.met ? "" : g.limit) << " |\n";
      md << "\n";
    }
    for (const std::string& section : r.report) md << section;
    writeFile(fs::path(o.outDir) / "report.md", md.str());
    std::fprintf(stderr, "linea bench: wrote %s/report.md, results.json, results.csv (%.0f s)\n",
                 o.outDir.c_str(), seconds);
  } catch (const SceneError& e) {
    std::fprintf(stderr, "linea: error: %s\n", e.what());
    return 2;
  } catch (const gpu::BackendChoiceError& e) {
    std::fprintf(stderr, "linea: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "linea: error: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace linea::app
