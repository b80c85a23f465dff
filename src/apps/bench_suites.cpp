// The suites of `linea bench`: the paper's Tables I-III, the curves and the cafeteria frame.
// Every comparison is made within one run, on one machine; times are GPU times from timer
// queries (median of the measured frames) unless they say CPU or wall.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <thread>

#include "apps/bench.h"
#include "apps/options.h"
#include "apps/scene_setup.h"
#include "core/chebyshev.h"
#include "core/light_buffer.h"
#include "core/occluder_grid.h"
#include "core/shared_math.h"
#include "core/tile_lists.h"
#include "scene/gltf_loader.h"
#include "scene/occluders.h"
#include "scene/scene_defaults.h"
#include "scene/scene_generators.h"

namespace linea::app {

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::string fixed(double v, int digits = 2) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// Least squares y = a + b x.
void fitLine(const std::vector<double>& x, const std::vector<double>& y, double& a, double& b) {
  const double n = double(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  const double den = n * sxx - sx * sx;
  b = den != 0.0 ? (n * sxy - sx * sy) / den : 0.0;
  a = (sy - b * sx) / n;
}

gpu::Frame referenceFrame(const Scene& scene, gpu::RenderSettings rs) {
  rs.reference = true;
  rs.pointsPerLight = 0;
  gpu::Renderer r(scene, rs);
  return r.render();
}

const char* const kTable1Scenes[] = {"table1-square", "table1-cube", "table1-sphere", "table1-disk",
                                     "table1-patch"};

}  // namespace

// ---- Table I: the cost of a linear light in point lights, and what its accuracy buys ----------

void benchTable1(BenchRun& run) {
  const bool full = run.options.full;
  std::vector<int> ks;
  if (full)
    for (int k = 1; k <= 64; ++k) ks.push_back(k);
  else
    ks = {1, 2, 4, 8, 16, 32, 64};
  nlohmann::json out = nlohmann::json::array();
  std::ostringstream md;
  md << "## Table I: a linear light against k point lights\n\n"
     << "Lighting-pass GPU time (median of " << run.options.frames << " frames) at "
     << run.options.width << "x" << run.options.height << " for no light, the linear light, and "
     << "the light as k point lights (`--method points:k`, the same cell lists for their shadow "
     << "rays), k = " << (full ? "1..64" : "1, 2, 4, ..., 64")
     << ". The fit t(k) = a + b k gives the linear light's cost in point lights, (t_linear - a) "
     << "/ b. Errors are against `--reference` (adaptive quadrature, ray-sampled visibility), in "
     << "1/256 of the image's peak, over covered pixels.\n\n"
     << "| scene | shadows | no light ms | linear ms | a ms | b ms/light | linear = k points "
     << "| paper | linear max / mean err | 4 points max / mean err | smallest k with max < 1 |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  // Poulin & Amanatides, Table I, "Equivalent" columns (ray tracer, 1990).
  const char* paper[2][5] = {{"4.36", "6.00", "6.27", "4.29", "6.25"},
                             {"8.35", "8.50", "8.40", "16.28", "23.50"}};
  for (int shadows = 0; shadows < 2; ++shadows) {
    PlotData cost, error;
    cost.title = std::string("Table I: lighting time against point lights, ") +
                 (shadows ? "with shadows" : "shading only");
    cost.xlabel = "point lights k";
    cost.ylabel = "lighting pass, ms";
    error.title =
        std::string("Table I: maximum error, ") + (shadows ? "with shadows" : "shading only");
    error.xlabel = "point lights k";
    error.ylabel = "max error, 1/256 of peak";
    error.logx = error.logy = true;
    cost.columns = error.columns = {"k"};
    std::vector<std::vector<double>> costCols, errCols;
    double worstEquivalent = 0.0;
    bool linearUnder = true;
    double minFourPointErr = 1e30;
    for (int si = 0; si < 5; ++si) {
      const std::string name = kTable1Scenes[si];
      run.progress("Table I: " + name + (shadows ? ", shadows" : ", shading only"));
      const Scene scene = run.generated(name);
      gpu::RenderSettings rs = run.settings();
      rs.shadows = shadows;
      Scene dark = scene;
      dark.linearLights.clear();
      const Measured none = measureFrames(dark, rs, run.options.frames);
      const Measured linear = measureFrames(scene, rs, run.options.frames);
      const gpu::Frame ref = referenceFrame(scene, rs);
      const ImageError256 linErr = errorAgainst(linear.frame, ref);
      std::vector<double> x, y, errs;
      ImageError256 four;
      int smallestK = -1;
      for (int k : ks) {
        gpu::RenderSettings pk = rs;
        pk.pointsPerLight = k;
        const Measured m = measureFrames(scene, pk, run.options.frames);
        const ImageError256 e = errorAgainst(m.frame, ref);
        x.push_back(k);
        y.push_back(m.lighting);
        errs.push_back(e.max);
        if (k == 4) four = e;
        if (smallestK < 0 && e.max < 1.0) smallestK = k;
        run.results.add("table1", name, shadows ? "shadows" : "shading", k, "points_lighting_ms",
                        m.lighting);
        run.results.add("table1", name, shadows ? "shadows" : "shading", k, "points_max_err256",
                        e.max);
        run.results.add("table1", name, shadows ? "shadows" : "shading", k, "points_mean_err256",
                        e.mean);
      }
      double a, b;
      fitLine(x, y, a, b);
      const double equivalent = b > 0.0 ? (linear.lighting - a) / b : 0.0;
      worstEquivalent = std::max(worstEquivalent, equivalent);
      linearUnder = linearUnder && linErr.max < 1.0;
      if (four.max > 0.0) minFourPointErr = std::min(minFourPointErr, four.max);
      out.push_back({{"scene", name},
                     {"shadows", bool(shadows)},
                     {"no_light_ms", none.lighting},
                     {"linear_ms", linear.lighting},
                     {"fit_a_ms", a},
                     {"fit_b_ms_per_light", b},
                     {"linear_equals_points", equivalent},
                     {"linear_max_err256", linErr.max},
                     {"linear_mean_err256", linErr.mean},
                     {"points_k", x},
                     {"points_ms", y},
                     {"points_max_err256", errs},
                     {"smallest_k_under_1_256", smallestK}});
      for (const auto& [metric, v] :
           std::vector<std::pair<std::string, double>>{{"no_light_ms", none.lighting},
                                                       {"linear_ms", linear.lighting},
                                                       {"linear_equals_points", equivalent},
                                                       {"linear_max_err256", linErr.max},
                                                       {"linear_mean_err256", linErr.mean}})
        run.results.add("table1", name, shadows ? "shadows" : "shading", 0, metric, v);
      md << "| " << name << " | " << (shadows ? "yes" : "no") << " | " << fixed(none.lighting)
         << " | " << fixed(linear.lighting) << " | " << fixed(a) << " | " << fixed(b, 3) << " | **"
         << fixed(equivalent, 1) << "** | " << paper[shadows][si] << " | " << fixed(linErr.max, 3)
         << " / " << fixed(linErr.mean, 4) << " | " << fixed(four.max, 1) << " / "
         << fixed(four.mean, 2) << " | " << (smallestK > 0 ? std::to_string(smallestK) : "> 64")
         << " |\n";
      cost.columns.push_back(name + "-points");
      cost.columns.push_back(name + "-linear");
      costCols.push_back(y);
      costCols.push_back(std::vector<double>(y.size(), linear.lighting));
      error.columns.push_back(name + "-points");
      error.columns.push_back(name + "-linear");
      errCols.push_back(errs);
      errCols.push_back(std::vector<double>(errs.size(), std::max(linErr.max, 1e-4)));
    }
    error.columns.push_back("1/256");
    errCols.push_back(std::vector<double>(ks.size(), 1.0));
    for (std::size_t i = 0; i < ks.size(); ++i) {
      std::vector<double> cr = {double(ks[i])}, er = {double(ks[i])};
      for (const auto& c : costCols) cr.push_back(c[i]);
      for (const auto& c : errCols) er.push_back(std::max(c[i], 1e-4));
      cost.rows.push_back(cr);
      error.rows.push_back(er);
    }
    const std::string tag = shadows ? "shadows" : "shading";
    run.results.plots["table1_cost_" + tag] = cost;
    run.results.plots["table1_error_" + tag] = error;
    run.results.goals.push_back(
        {std::string("a linear light ") +
             (shadows ? "with shadows costs at most 4" : "without shadows costs at most 3") +
             " point lights on every Table I scene",
         "worst scene: " + fixed(worstEquivalent, 1) + " point lights",
         worstEquivalent <= (shadows ? 4.0 : 3.0),
         shadows ? "per fragment, a point light's shadow ray is one segment test per occluder, "
                   "while the tube's light triangle is clipped against each occluder and its "
                   "hidden interval subtracted from the visible set; both walk the same cells"
                 : "arithmetic: the tube's closed-form diffuse term and the two ends of the "
                   "Chebyshev antiderivative against one pow for a point light (llvmpipe is ALU "
                   "bound here)"});
    run.results.goals.push_back(
        {std::string("the linear light's maximum error stays under 1/256 (") + tag +
             "), while 4 point lights show banding",
         "linear under 1/256 on every scene: " + std::string(linearUnder ? "yes" : "no") +
             "; 4 point lights: at least " + fixed(minFourPointErr, 1) + "/256",
         linearUnder && minFourPointErr > 1.0, ""});
  }
  md << "\n![cost, shading](plots/table1_cost_shading.png) "
     << "![cost, shadows](plots/table1_cost_shadows.png)\n\n"
     << "![error, shading](plots/table1_error_shading.png) "
     << "![error, shadows](plots/table1_error_shadows.png)\n\n";
  run.results.json["table1"] = out;
  run.results.report.push_back(md.str());
}

// ---- Table III: the light buffer's sectors ----------------------------------------------------

void benchTable3(BenchRun& run) {
  const int sectorCounts[] = {1, 24, 36, 72, 144, 360, 720};
  nlohmann::json out = nlohmann::json::array();
  std::ostringstream md;
  md << "## Table III: sectors of the linear light buffer\n\n"
     << "Lighting-pass GPU time for S sectors, normalised by S = 1 (every occluder of the "
     << "fragment's region tested), and the mean number of occluders tested per covered pixel "
     << "(machine-independent). Same image for every S (tested in the suite). The paper's "
     << "Table III without a grid (1^3) normalised by S = 1 at S = 1, 24, 36, 72, 144, 360, 720: "
     << "sphereflake 1, 0.666, 0.629, 0.575, 0.551, 0.533, 0.528; tetrahedron 1, 0.973, 0.951, "
     << "0.943, 0.924, 0.912, 0.913 (its best, with a 25^3 or 50^3 grid as well: 0.399 and "
     << "0.0114).\n\n"
     << "The shadow part is the lighting time less the lighting time without shadows (measured in "
     << "the same run): what sectors can change. Every pixel walks its own cells here, as in "
     << "the paper (`--tile-size 0`): screen tiles' lists, linea's default at 72 sectors on a "
     << "software rasteriser, are measured in the rooms suite.\n\n"
     << "| scene | S | lighting ms | time / time(S=1) | speed-up | shadow part ms | shadow "
        "part speed-up | occluders tested | build ms | buffer bytes |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  PlotData plot;
  plot.title = "Table III: lighting time against sectors, normalised by S = 1";
  plot.xlabel = "sectors S";
  plot.ylabel = "time / time(S = 1)";
  plot.logx = plot.logy = true;
  plot.columns = {"S", "sphereflake", "tetrahedron"};
  std::vector<std::vector<double>> cols;
  for (const char* name : {"sphereflake", "tetrahedron"}) {
    const Scene scene = run.generated(name);
    std::vector<double> norm;
    double base = 0.0, speedup720 = 0.0;
    gpu::RenderSettings unshadowed = run.settings();
    unshadowed.shadows = false;
    const double shadingOnly = measureFrames(scene, unshadowed, run.options.frames).lighting;
    for (int S : sectorCounts) {
      run.progress(std::string("Table III: ") + name + ", S = " + std::to_string(S));
      gpu::RenderSettings rs = run.settings();
      rs.sectors = S;
      rs.tileSize = 0;  // the paper's method: each pixel walks its own cells
      const Measured m = measureFrames(scene, rs, run.options.frames);
      if (S == 1) base = m.lighting;
      norm.push_back(m.lighting / base);
      // The shadow part: what sectors can change (the shading itself stays).
      const double shadowPart = std::max(m.lighting - shadingOnly, 1e-3);
      const double shadowBase = std::max(base - shadingOnly, 1e-3);
      if (S == 720) speedup720 = base / m.lighting;
      out.push_back({{"scene", name},
                     {"sectors", S},
                     {"lighting_ms", m.lighting},
                     {"normalised", m.lighting / base},
                     {"occluders_tested", m.occludersTested},
                     {"shadow_part_ms", shadowPart},
                     {"shadow_part_speedup", shadowBase / shadowPart},
                     {"build_ms", m.lightBuffer.buildMs},
                     {"bytes", m.lightBuffer.bytes}});
      run.results.add("table3", name, "", S, "lighting_ms", m.lighting);
      run.results.add("table3", name, "", S, "occluders_tested", m.occludersTested);
      run.results.add("table3", name, "", S, "shadow_part_speedup", shadowBase / shadowPart);
      md << "| " << name << " | " << S << " | " << fixed(m.lighting) << " | "
         << fixed(m.lighting / base, 3) << " | " << fixed(base / m.lighting, 1) << " | "
         << fixed(shadowPart) << " | " << fixed(shadowBase / shadowPart, 1) << " | "
         << fixed(m.occludersTested, 1) << " | " << fixed(m.lightBuffer.buildMs, 2) << " | "
         << m.lightBuffer.bytes << " |\n";
    }
    cols.push_back(norm);
    const double goal = std::string(name) == "tetrahedron" ? 100.0 : 5.0;
    run.results.goals.push_back(
        {std::string("S = 720 makes the ") + name + "'s lighting pass at least " + fixed(goal, 0) +
             " times faster than S = 1",
         fixed(speedup720, 1) + " times", speedup720 >= goal,
         "the shading without shadows (" + fixed(shadingOnly) + " ms) stays whatever S is, so " +
             "no S can do better than t(S=1) / t(no shadows) = " + fixed(base / shadingOnly, 1) +
             "; at S = 720 the shadows add " + fixed(base / speedup720 - shadingOnly) + " ms"});
    md << "| " << name << " | no shadows | " << fixed(shadingOnly) << " | | | | | 0 | | |\n";
  }
  for (std::size_t i = 0; i < std::size(sectorCounts); ++i)
    plot.rows.push_back({double(sectorCounts[i]), cols[0][i], cols[1][i]});
  run.results.plots["table3_sectors"] = plot;
  md << "\n![sectors](plots/table3_sectors.png)\n\n";
  run.results.json["table3"] = out;
  run.results.report.push_back(md.str());
}

// ---- Table II: the uniform grid against the light buffer, on the CPU ---------------------------

void benchTable2(BenchRun& run) {
  const int resolutions[] = {5, 10, 15, 20, 25, 50};
  nlohmann::json out = nlohmann::json::array();
  std::ostringstream md;
  md << "## Table II: a uniform 3D grid of the occluders against the light buffer (CPU)\n\n"
     << "The paper's alternative: each fragment scan-converts its light triangle into a uniform "
     << "grid of the occluders and tests those of every voxel it touches (each once). Both "
     << "methods run on the CPU in one thread over the same fragments (the covered pixels of the "
     << "scene's camera, " << (run.options.full ? "all" : "every 4th") << "), with the same "
     << "hidden-interval code; the light buffer at S = 72 and 720. The paper's Table II gives "
     << "times normalised by no grid: for 5^3 ... 50^3 with the light triangle scan-converted, "
     << "sphereflake 1.23, 0.80, 0.97, 0.82, 0.87, 1.57 and tetrahedron 1.25, 0.52, 0.29, 0.27, "
     << "0.24, 0.37.\n\n"
     << "| scene | method | build ms | occluders tested per fragment | voxels per fragment | "
        "CPU ms per 1000 fragments |\n|---|---|---|---|---|---|\n";
  PlotData plot;
  plot.title = "Table II: occluders tested per fragment";
  plot.xlabel = "grid resolution";
  plot.ylabel = "occluders tested per fragment";
  plot.logy = true;
  plot.columns = {"resolution", "sphereflake-grid", "sphereflake-buffer-72", "tetrahedron-grid",
                  "tetrahedron-buffer-72"};
  std::vector<std::vector<double>> cols;
  for (const char* name : {"sphereflake", "tetrahedron"}) {
    run.progress(std::string("Table II: ") + name);
    const Scene scene = run.generated(name);
    gpu::RenderSettings rs = run.settings();
    rs.shadows = false;
    const Measured m = measureFrames(scene, rs, 1);
    struct Fragment {
      glm::vec3 P, N;
    };
    std::vector<Fragment> fragments;
    const int step = run.options.full ? 1 : 4;
    for (std::size_t i = 0; i < m.frame.position.size(); i += std::size_t(step))
      if (m.frame.position[i].w > 0.0f)
        fragments.push_back({glm::vec3(m.frame.position[i]), glm::vec3(m.frame.normal[i])});
    const LinearLight& light = scene.linearLights.at(0);
    const std::vector<GpuOccluder> occluders = gatherOccluders(scene);
    const double perK = 1000.0 / double(std::max<std::size_t>(fragments.size(), 1));
    std::vector<double> bufferTested;
    for (int S : {72, 720}) {
      const float endSlab = endSlabWidth(occluders, light.a, light.b);  // as the renderer's
      const auto tb = Clock::now();
      LightBuffers buffers;
      buffers.occluders = occluders;
      const int first = appendLinearLightCells(buffers, light.a, light.b, S, endSlab);
      const double buildMs = msSince(tb);
      const GpuLinearLight gl = gpuLinearLight(light.a, light.b, light.intensity, first, S,
                                               occluderScale(buffers.occluders), endSlab);
      const shared::ShadowBufferBinding bind(
          {&gl, buffers.occluders.data(), buffers.cells.data(), buffers.entries.data()});
      const ChebFit fit = fitSpecularLobe(32.0, {});
      long tested = 0;
      const auto t0 = Clock::now();
      for (const Fragment& f : fragments)
        tested += long(shared::linearLightShadowed(f.P, f.N, f.N, gl, fit, true).z);
      const double ms = msSince(t0);
      const double perFragment =
          double(tested) / double(std::max<std::size_t>(fragments.size(), 1));
      if (S == 72) bufferTested.push_back(perFragment);
      out.push_back({{"scene", name},
                     {"method", "light buffer"},
                     {"sectors", S},
                     {"build_ms", buildMs},
                     {"tested_per_fragment", perFragment},
                     {"cpu_ms_per_1000", ms * perK}});
      run.results.add("table2", name, "buffer", S, "tested_per_fragment", perFragment);
      run.results.add("table2", name, "buffer", S, "cpu_ms_per_1000", ms * perK);
      md << "| " << name << " | light buffer, S = " << S << " | " << fixed(buildMs) << " | "
         << fixed(perFragment, 1) << " | | " << fixed(ms * perK) << " |\n";
    }
    std::vector<double> gridTested;
    std::vector<int> stamp(occluders.size(), 0);
    int pass = 0;
    for (int res : resolutions) {
      const auto tb = Clock::now();
      const OccluderGrid grid = buildOccluderGrid(occluders, res);
      const double buildMs = msSince(tb);
      long tested = 0, voxels = 0;
      const auto t0 = Clock::now();
      for (const Fragment& f : fragments) {
        const GridShadow g = gridShadow(grid, occluders, f.P, f.N, light.a, light.b, stamp, ++pass);
        tested += g.tested;
        voxels += g.voxels;
      }
      const double ms = msSince(t0);
      const double n = double(std::max<std::size_t>(fragments.size(), 1));
      gridTested.push_back(double(tested) / n);
      out.push_back({{"scene", name},
                     {"method", "grid"},
                     {"resolution", res},
                     {"build_ms", buildMs},
                     {"tested_per_fragment", double(tested) / n},
                     {"voxels_per_fragment", double(voxels) / n},
                     {"cpu_ms_per_1000", ms * perK}});
      run.results.add("table2", name, "grid", res, "tested_per_fragment", double(tested) / n);
      run.results.add("table2", name, "grid", res, "cpu_ms_per_1000", ms * perK);
      md << "| " << name << " | grid " << res << "^3 | " << fixed(buildMs) << " | "
         << fixed(double(tested) / n, 1) << " | " << fixed(double(voxels) / n, 1) << " | "
         << fixed(ms * perK) << " |\n";
    }
    cols.push_back(gridTested);
    cols.push_back(std::vector<double>(gridTested.size(), bufferTested.at(0)));
  }
  for (std::size_t i = 0; i < std::size(resolutions); ++i)
    plot.rows.push_back({double(resolutions[i]), cols[0][i], cols[1][i], cols[2][i], cols[3][i]});
  run.results.plots["table2_grid"] = plot;
  md << "\n![grid](plots/table2_grid.png)\n\n";
  run.results.json["table2"] = out;
  run.results.report.push_back(md.str());
}

// ---- Curves -----------------------------------------------------------------------------------

void benchCurves(BenchRun& run) {
  const bool full = run.options.full;
  nlohmann::json out = nlohmann::json::object();
  std::ostringstream md;
  md << "## Curves\n\n";

  // Chebyshev degree and cut-off, on the Table I sphere with shadows.
  {
    run.progress("curves: Chebyshev degree and eps");
    const Scene scene = run.generated("table1-sphere");
    gpu::RenderSettings rs = run.settings();
    const gpu::Frame ref = referenceFrame(scene, rs);
    PlotData plot;
    plot.title = "Error and time against the Chebyshev degree (table1-sphere, shadows)";
    plot.xlabel = "degree";
    plot.ylabel = "max error (1/256 of peak) / lighting ms";
    plot.logy = true;
    plot.columns = {"degree", "max-error-256", "mean-error-256", "lighting-ms"};
    md << "Chebyshev fit (table1-sphere, shadows; ε = (1/256)^(D/6) unless given):\n\n"
       << "| degree | ε | max err | mean err | lighting ms |\n|---|---|---|---|---|\n";
    nlohmann::json arr = nlohmann::json::array();
    auto one = [&](int degree, double eps, bool plotIt) {
      gpu::RenderSettings r = rs;
      r.cheb.degree = degree;
      r.cheb.eps = eps;
      const Measured m = measureFrames(scene, r, run.options.frames);
      const ImageError256 e = errorAgainst(m.frame, ref);
      arr.push_back({{"degree", degree},
                     {"eps", eps},
                     {"max_err256", e.max},
                     {"mean_err256", e.mean},
                     {"lighting_ms", m.lighting}});
      run.results.add("curves", "table1-sphere", "cheb eps " + fixed(eps, 6), degree, "max_err256",
                      e.max);
      run.results.add("curves", "table1-sphere", "cheb eps " + fixed(eps, 6), degree, "lighting_ms",
                      m.lighting);
      md << "| " << degree << " | " << eps << " | " << fixed(e.max, 3) << " | " << fixed(e.mean, 4)
         << " | " << fixed(m.lighting) << " |\n";
      if (plotIt)
        plot.rows.push_back(
            {double(degree), std::max(e.max, 1e-4), std::max(e.mean, 1e-5), m.lighting});
    };
    for (int d = 2; d <= 12; d += full ? 1 : 2) one(d, chebEpsForDegree(d), true);
    for (double eps : {1.0 / 16, 1.0 / 64, 1.0 / 1024, 1.0 / 4096}) one(6, eps, false);
    out["chebyshev"] = arr;
    run.results.plots["curve_chebyshev"] = plot;
    md << "\n![chebyshev](plots/curve_chebyshev.png)\n\n";
  }

  // Cost against the number of occluders: tetrahedron levels.
  {
    PlotData plot;
    plot.title = "Lighting time against occluders (tetrahedron levels, S = 72)";
    plot.xlabel = "occluder triangles";
    plot.ylabel = "ms / occluders tested";
    plot.logx = plot.logy = true;
    plot.columns = {"triangles", "lighting-ms", "occluders-tested", "build-ms"};
    md << "Occluders (tetrahedron levels, S = 72):\n\n| level | triangles | lighting ms | "
          "occluders tested | build ms | bytes |\n|---|---|---|---|---|---|\n";
    nlohmann::json arr = nlohmann::json::array();
    for (int level = 1; level <= (full ? 7 : 6); ++level) {
      run.progress("curves: tetrahedron level " + std::to_string(level));
      const Scene scene = run.generated("tetrahedron", level);
      const Measured m = measureFrames(scene, run.settings(), run.options.frames);
      const double tris = double(m.lightBuffer.triangles);
      arr.push_back({{"level", level},
                     {"triangles", tris},
                     {"lighting_ms", m.lighting},
                     {"occluders_tested", m.occludersTested},
                     {"build_ms", m.lightBuffer.buildMs},
                     {"bytes", m.lightBuffer.bytes}});
      run.results.add("curves", "tetrahedron", "occluders", tris, "lighting_ms", m.lighting);
      md << "| " << level << " | " << tris << " | " << fixed(m.lighting) << " | "
         << fixed(m.occludersTested, 1) << " | " << fixed(m.lightBuffer.buildMs, 2) << " | "
         << m.lightBuffer.bytes << " |\n";
      plot.rows.push_back({tris, m.lighting, std::max(m.occludersTested, 1e-3),
                           std::max(m.lightBuffer.buildMs, 1e-3)});
    }
    out["occluders"] = arr;
    run.results.plots["curve_occluders"] = plot;
    md << "\n![occluders](plots/curve_occluders.png)\n\n";
  }

  // Cost against the number of lights: n parallel tubes over the Table I cube.
  {
    PlotData plot;
    plot.title = "Lighting time against the number of linear lights (table1-cube, shadows)";
    plot.xlabel = "linear lights";
    plot.ylabel = "lighting pass, ms";
    plot.logx = plot.logy = true;
    plot.columns = {"lights", "lighting-ms"};
    md << "Lights (table1-cube with n parallel tubes, shadows):\n\n| lights | lighting ms | "
          "ms per light |\n|---|---|---|\n";
    nlohmann::json arr = nlohmann::json::array();
    const Scene base = run.generated("table1-cube");
    const std::vector<int> counts =
        full ? std::vector<int>{1, 2, 4, 8, 16, 32, 64} : std::vector<int>{1, 4, 16};
    for (int n : counts) {
      run.progress("curves: " + std::to_string(n) + " lights");
      Scene scene = base;
      const LinearLight l = base.linearLights.at(0);
      scene.linearLights.clear();
      for (int i = 0; i < n; ++i) {
        LinearLight c = l;
        const float z = n > 1 ? -3.0f + 6.0f * float(i) / float(n - 1) : 0.0f;
        c.a.z += z;
        c.b.z += z;
        c.intensity = l.intensity / float(n);
        scene.linearLights.push_back(c);
      }
      const Measured m = measureFrames(scene, run.settings(), run.options.frames);
      arr.push_back({{"lights", n}, {"lighting_ms", m.lighting}});
      run.results.add("curves", "table1-cube", "lights", n, "lighting_ms", m.lighting);
      md << "| " << n << " | " << fixed(m.lighting) << " | " << fixed(m.lighting / n) << " |\n";
      plot.rows.push_back({double(n), m.lighting});
    }
    out["lights"] = arr;
    run.results.plots["curve_lights"] = plot;
    md << "\n![lights](plots/curve_lights.png)\n\n";
  }

  // Cost against the resolution.
  {
    PlotData plot;
    plot.title = "Time against resolution (table1-cube, shadows)";
    plot.xlabel = "pixels";
    plot.ylabel = "ms";
    plot.logx = plot.logy = true;
    plot.columns = {"pixels", "gbuffer-ms", "lighting-ms", "wall-ms"};
    md << "Resolution (table1-cube, shadows):\n\n| size | G-buffer ms | lighting ms | wall ms per "
          "frame | lighting ns per pixel |\n|---|---|---|---|---|\n";
    nlohmann::json arr = nlohmann::json::array();
    const Scene scene = run.generated("table1-cube");
    std::vector<std::pair<int, int>> sizes = {{160, 120}, {320, 240}, {640, 480}};
    if (full) sizes.push_back({1280, 960});
    for (auto [w, h] : sizes) {
      run.progress("curves: " + std::to_string(w) + "x" + std::to_string(h));
      gpu::RenderSettings rs = run.settings();
      rs.width = w;
      rs.height = h;
      const Measured m = measureFrames(scene, rs, run.options.frames);
      const double px = double(w) * h;
      arr.push_back({{"width", w},
                     {"height", h},
                     {"gbuffer_ms", m.gbuffer},
                     {"lighting_ms", m.lighting},
                     {"wall_ms", m.wall}});
      run.results.add("curves", "table1-cube", "resolution", px, "lighting_ms", m.lighting);
      md << "| " << w << "x" << h << " | " << fixed(m.gbuffer) << " | " << fixed(m.lighting)
         << " | " << fixed(m.wall) << " | " << fixed(1e6 * m.lighting / px, 1) << " |\n";
      plot.rows.push_back({px, std::max(m.gbuffer, 1e-3), m.lighting, m.wall});
    }
    out["resolution"] = arr;
    run.results.plots["curve_resolution"] = plot;
    md << "\n![resolution](plots/curve_resolution.png)\n\n";
  }

  // Light buffer build time and memory against occluders, up to the hotel room (CPU only).
  {
    PlotData plot;
    plot.title = "Light buffer build (one light, S = 72, CPU) against occluders";
    plot.xlabel = "occluders";
    plot.ylabel = "build ms / MiB";
    plot.logx = plot.logy = true;
    plot.columns = {"occluders", "build-ms", "MiB"};
    md << "Light buffer build (one light, S = 72, CPU, median of 5):\n\n| scene | occluders | "
          "build ms | entries | MiB |\n|---|---|---|---|---|\n";
    nlohmann::json arr = nlohmann::json::array();
    std::vector<std::pair<std::string, Scene>> scenes;
    for (int level = 2; level <= (full ? 8 : 7); ++level)
      scenes.push_back(
          {"tetrahedron level " + std::to_string(level), run.generated("tetrahedron", level)});
    scenes.push_back({"cafeteria", run.generated("cafeteria")});
    if (std::filesystem::exists(run.options.hotelRoom)) {
      try {
        Scene hotel = loadGltf(run.options.hotelRoom);
        completeScene(hotel);
        scenes.push_back({"hotel room", std::move(hotel)});
      } catch (const std::exception& e) {
        md << "(hotel room not loaded: " << e.what() << ")\n\n";
      }
    } else {
      md << "(hotel room not found at " << run.options.hotelRoom << "; `--hotel-room PATH`)\n\n";
    }
    for (auto& [label, scene] : scenes) {
      run.progress("curves: light buffer build, " + label);
      const std::vector<GpuOccluder> occluders = gatherOccluders(scene);
      const LinearLight light = scene.linearLights.empty()
                                    ? defaultLinearLight(scene, scene.cameras.at(0))
                                    : scene.linearLights[0];
      std::vector<double> times;
      LightBuffers buffers;
      // As the renderer makes them, once (not a rebuild's work).
      const float endSlab = endSlabWidth(occluders, light.a, light.b);
      for (int i = 0; i < 5; ++i) {
        buffers = LightBuffers{};
        buffers.occluders = occluders;
        const auto t0 = Clock::now();
        appendLinearLightCells(buffers, light.a, light.b, 72, endSlab);
        times.push_back(msSince(t0));
      }
      const double ms = median(times);
      const double mib = double(buffers.bytes()) / (1024.0 * 1024.0);
      arr.push_back({{"scene", label},
                     {"occluders", occluders.size()},
                     {"build_ms", ms},
                     {"entries", buffers.entries.size()},
                     {"bytes", buffers.bytes()}});
      run.results.add("curves", label, "build", double(occluders.size()), "build_ms", ms);
      run.results.add("curves", label, "build", double(occluders.size()), "bytes",
                      double(buffers.bytes()));
      md << "| " << label << " | " << occluders.size() << " | " << fixed(ms, 3) << " | "
         << buffers.entries.size() << " | " << fixed(mib, 3) << " |\n";
      plot.rows.push_back({double(occluders.size()), std::max(ms, 1e-3), std::max(mib, 1e-4)});
    }
    std::sort(plot.rows.begin(), plot.rows.end());
    out["build"] = arr;
    run.results.plots["curve_build"] = plot;
    md << "\n![build](plots/curve_build.png)\n\n";
  }
  md << "The error against the number of point lights is Table I's second plot.\n\n";
  run.results.json["curves"] = out;
  run.results.report.push_back(md.str());
}

// ---- The cafeteria frame ------------------------------------------------------------------------

void benchCafeteria(BenchRun& run) {
  run.progress("cafeteria frame");
  const Scene scene = run.generated("cafeteria");
  gpu::RenderSettings rs = run.settings();
  gpu::Renderer renderer(scene, rs);
  renderer.render();
  std::vector<double> g, l, tl, t, w, rebuild;
  for (int i = 0; i < run.options.frames; ++i) {
    const auto t0 = Clock::now();
    const gpu::Frame f = renderer.render();
    w.push_back(msSince(t0));
    g.push_back(f.times.gbuffer);
    l.push_back(f.times.lighting);
    tl.push_back(f.times.tileLists);
    t.push_back(f.times.tonemap);
  }
  // Rebuild all 12 buffers with the tubes moved a little, as an animation would.
  for (int i = 0; i < std::max(run.options.frames, 5); ++i) {
    std::vector<LinearLight> moved = scene.linearLights;
    for (LinearLight& ml : moved) {
      ml.a.x += 0.01f * float(i + 1);
      ml.b.x += 0.01f * float(i + 1);
    }
    renderer.setLinearLights(moved);
    rebuild.push_back(renderer.lightBufferInfo().buildMs);
  }
  const gpu::LightBufferInfo& info = renderer.lightBufferInfo();
  const double rebuildMs = median(rebuild);
  run.results.json["cafeteria"] = {
      {"gbuffer_ms", median(g)},     {"lighting_ms", median(l)},
      {"tile_lists_ms", median(tl)}, {"tonemap_ms", median(t)},
      {"wall_ms", median(w)},        {"rebuild_12_buffers_ms", rebuildMs},
      {"occluders", info.occluders}, {"entries", info.entries},
      {"bytes", info.bytes}};
  for (const auto& [metric, v] :
       std::vector<std::pair<std::string, double>>{{"gbuffer_ms", median(g)},
                                                   {"lighting_ms", median(l)},
                                                   {"tile_lists_ms", median(tl)},
                                                   {"tonemap_ms", median(t)},
                                                   {"wall_ms", median(w)},
                                                   {"rebuild_12_buffers_ms", rebuildMs}})
    run.results.add("cafeteria", "cafeteria", "", 0, metric, v);
  std::ostringstream md;
  md << "## The cafeteria frame\n\n12 linear lights, " << info.occluders << " occluders, "
     << run.options.width << "x" << run.options.height << ", median of " << run.options.frames
     << " frames:\n\n| G-buffer ms | tile lists ms (CPU) | lighting ms | tonemap ms | wall ms per "
     << "frame | rebuild of the 12 light buffers (CPU) ms | light buffer MiB |\n"
     << "|---|---|---|---|---|---|---|\n| " << fixed(median(g)) << " | " << fixed(median(tl))
     << " | " << fixed(median(l)) << " | " << fixed(median(t)) << " | " << fixed(median(w)) << " | "
     << fixed(rebuildMs, 3) << " | " << fixed(double(info.bytes) / (1024.0 * 1024.0), 2)
     << " |\n\n";
  run.results.goals.push_back(
      {"rebuilding the 12 cafeteria light buffers takes under 2 ms", fixed(rebuildMs, 3) + " ms",
       rebuildMs < 2.0,
       "CPU work per occluder and light (double-precision axial frame, angular extent with "
       "atan2, clipping into slabs, counting sort), " +
           fixed(1e6 * rebuildMs / double(std::max<std::size_t>(1, info.occluders * 12)), 0) +
           " ns per occluder per light on " + std::to_string(std::thread::hardware_concurrency()) +
           " threads"});
  run.results.report.push_back(md.str());
}

// ---- Rooms: the cost of exact shadows in real rooms ---------------------------------------------

// The hotel room as the README renders it: its camera and two tubes under the ceiling
// (millimetres).
std::vector<std::string> hotelRoomArguments(const std::string& path) {
  return {path,
          "--look-from",
          "12800,1700,-10700",
          "--look-at",
          "8000,600,-2000",
          "--fov",
          "75",
          "--add-light",
          "8300,2040,-3500:11700,2040,-3500:1500",
          "--add-light",
          "8300,2040,-7500:11700,2040,-7500:1500"};
}

void benchRooms(BenchRun& run) {
  struct Room {
    std::string name;
    Scene scene;
    double ratioGoal, testedGoal;  // the goals of issue 12; testedGoal 0: none set
  };
  std::vector<Room> rooms;
  // Each room's rounds fill this long at least, whatever its frames' length (measureFrames-
  // Interleaved): the desk's five rounds took 0.4 s, so that one slow stretch of a shared
  // machine carried its median.
  const double roomSeconds = run.options.full ? 8.0 : 3.0;
  std::ostringstream md;
  md << "## Rooms: the cost of exact shadows\n\n"
     << "Each room with shadows and without (`--no-shadows`), in the same run, "
     << run.options.width << "x" << run.options.height << ", in rounds of one frame of each of "
     << "the three settings (so that the machine's other load falls on all alike): at least "
     << run.options.frames << " rounds, and more until the room's rounds have taken "
     << fixed(roomSeconds, 0) << " s (at most " << kMaxRounds
     << " rounds; the rounds column), so that a room of short frames is measured over as long a "
        "stretch of the machine as one of long frames. Medians over the rounds: the lighting "
        "pass's time with shadows over its time without (the median of each round's ratio of its "
        "two frames), the occluders "
     << "tested per covered pixel and linear light, the pixels that needed more walks of their "
     << "cells than the bound (32 per light) or whose walk of a cell was cut at its bound, and the "
        "CPU rebuild of every light buffer with the "
     << "lights moved a little (as an animation would), each with the sectors linea render "
     << "chooses for it (defaultSectors, in the occluders column). With screen tiles' lists "
     << "(linea's default on a software rasteriser at up to 72 sectors, `--tile-size`) the "
     << "shadowed time is the lighting pass plus the CPU's building of the lists (positions read "
     << "back, lists built and uploaded), which the ratio counts; the column before it is the "
     << "same room with every pixel walking its light's cells (`--tile-size 0`). The hotel room "
     << "is rendered as the README shows it (its camera, two tubes added).\n\n";
  rooms.push_back({"cafeteria", run.generated("cafeteria"), 3.0, 3.0});
  if (std::filesystem::exists(run.options.hotelRoom)) {
    try {
      rooms.push_back({"hotel room",
                       prepareScene(parseRenderOptions(hotelRoomArguments(run.options.hotelRoom))),
                       4.0, 5.0});
    } catch (const std::exception& e) {
      md << "(hotel room not loaded: " << e.what() << ")\n\n";
    }
  } else {
    md << "(hotel room not found at " << run.options.hotelRoom << "; `--hotel-room PATH`)\n\n";
  }
  rooms.push_back({"desk", run.generated("desk"), 3.0, 0.0});
  // Issue 12's "other rooms of the same kind" (tables and chairs on thin legs, shelves, 10 to 20
  // tubes under the ceiling): at most 3 as the cafeteria.
  rooms.push_back({"library", run.generated("library"), 3.0, 0.0});
  md << "| room | lights | occluders | lighting ms, shadows, own cells | shadows, tile lists "
        "(+ CPU) | no shadows | shadows / no shadows | rounds | occluders tested per pixel and "
        "light | overflowed pixels | truncated pixels | rebuild ms (CPU) |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  nlohmann::json out = nlohmann::json::array();
  for (const Room& room : rooms) {
    run.progress("rooms: " + room.name);
    gpu::RenderSettings rs = run.settings();
    // As linea render lights it: the sectors it chooses for the scene.
    rs.sectors = defaultSectors(occluderCount(room.scene));
    gpu::RenderSettings none = rs;
    none.shadows = false;
    gpu::RenderSettings ownCells = rs;
    ownCells.tileSize = 0;
    // In turn, frame by frame: the ratio's two sides under the same load.
    const std::vector<Measured> m =
        measureFramesInterleaved(room.scene, {rs, ownCells, none}, run.options.frames, roomSeconds);
    const Measured& shadowed = m[0];
    const Measured& walked = m[1];
    const Measured& open = m[2];
    const double ratio = medianFrameRatio(shadowed, open);  // with the lists
    const std::size_t rounds = shadowed.lightingFrames.size();
    const std::size_t lights = std::max<std::size_t>(1, room.scene.linearLights.size());
    const double tested = shadowed.occludersTested / double(lights);
    std::vector<double> rebuild;
    {
      gpu::Renderer renderer(room.scene, rs);
      const float step = 1e-3f * glm::length(room.scene.bounds().extent());
      for (int i = 0; i < std::max(run.options.frames, 5); ++i) {
        std::vector<LinearLight> moved = room.scene.linearLights;
        for (LinearLight& ml : moved) {
          ml.a.x += step * float(i + 1);
          ml.b.x += step * float(i + 1);
        }
        renderer.setLinearLights(moved);
        rebuild.push_back(renderer.lightBufferInfo().buildMs);
      }
    }
    const double rebuildMs = median(rebuild);
    out.push_back({{"room", room.name},
                   {"linear_lights", room.scene.linearLights.size()},
                   {"occluders", shadowed.lightBuffer.occluders},
                   {"occluder_boxes", shadowed.lightBuffer.boxes},
                   {"occluder_quads", shadowed.lightBuffer.quads},
                   {"prism_chords", shadowed.lightBuffer.chords},
                   {"receiver_groups", shadowed.lightBuffer.receiverGroups},
                   {"sectors", rs.sectors},
                   {"lighting_ms", shadowed.lighting},  // the tile lists' CPU time included
                   {"tile_lists_ms", shadowed.tileLists},
                   {"tile_size", shadowed.lightBuffer.tileSize},
                   {"lighting_own_cells_ms", walked.lighting},
                   {"lighting_no_shadows_ms", open.lighting},
                   {"shadows_over_no_shadows", ratio},
                   {"rounds", rounds},
                   {"occluders_tested_per_pixel_and_light", tested},
                   {"overflowed_pixels", shadowed.overflowedPixels},
                   {"truncated_pixels", shadowed.truncatedPixels},
                   {"rebuild_ms", rebuildMs}});
    for (const auto& [metric, v] : std::vector<std::pair<std::string, double>>{
             {"shadows_over_no_shadows", ratio},
             {"occluders_tested_per_pixel_and_light", tested},
             {"overflowed_pixels", double(shadowed.overflowedPixels)},
             {"truncated_pixels", double(shadowed.truncatedPixels)},
             {"rebuild_ms", rebuildMs}})
      run.results.add("rooms", room.name, "", 0, metric, v);
    md << "| " << room.name << " | " << room.scene.linearLights.size() << " | "
       << shadowed.lightBuffer.occluders << " (" << shadowed.lightBuffer.boxes << " boxes, "
       << shadowed.lightBuffer.quads << " quads; S = " << rs.sectors << ") | "
       << fixed(walked.lighting) << " | " << fixed(shadowed.lighting - shadowed.tileLists) << " + "
       << fixed(shadowed.tileLists) << " ("
       << (shadowed.lightBuffer.tileSize > 0
               ? std::to_string(shadowed.lightBuffer.tileSize) + " px tiles"
               : "none")
       << ") | " << fixed(open.lighting) << " | " << fixed(ratio) << " | " << rounds << " | "
       << fixed(tested) << " | " << shadowed.overflowedPixels << " | " << shadowed.truncatedPixels
       << " | " << fixed(rebuildMs, 3) << " |\n";
    const std::string limit =
        "the walk of the light buffer's cells and the tests of what it lists, per pixel and "
        "light, against one closed-form shading";
    run.results.goals.push_back({"shadows cost at most " + fixed(room.ratioGoal, 0) +
                                     " times the unshadowed lighting in the " + room.name,
                                 fixed(ratio) + " times", ratio <= room.ratioGoal, limit});
    if (room.testedGoal > 0.0)
      run.results.goals.push_back({"at most " + fixed(room.testedGoal, 0) +
                                       " occluders tested per pixel and light in the " + room.name,
                                   fixed(tested), tested <= room.testedGoal,
                                   "occluders the cells list within the light triangle's cone"});
    run.results.goals.push_back({"no overflowed or truncated pixel in the " + room.name,
                                 std::to_string(shadowed.overflowedPixels) + " overflowed, " +
                                     std::to_string(shadowed.truncatedPixels) + " truncated",
                                 shadowed.overflowedPixels == 0 && shadowed.truncatedPixels == 0,
                                 "a fragment walks its cells at most 32 times, 3 visible pieces "
                                 "each, and at most 16384 entries per light (light_buffer.glsl)"});
  }
  md << "\n";
  run.results.json["rooms"] = out;
  run.results.report.push_back(md.str());
}

}  // namespace linea::app
