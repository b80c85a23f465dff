// Haines' Neutral File Format (the Standard Procedural Databases' output, ../shared/spd/) into a
// linea::Scene. NFF is Z-up; linea is Y-up: (x, y, z) becomes (x, z, -y), a rotation.
//
//   v / from / at / up / angle / hither / resolution   the camera (aspect from the resolution)
//   b r g b                                             background: ignored
//   l x y z [r g b]                                     point light; NFF leaves the intensity
//                                                       open, so each light gets |X - c|^2 / count
//                                                       (c the scene's centre): together about
//                                                       1 at the centre, split evenly
//   f r g b Kd Ks Shine T ior                           material: kd = Kd (r g b), ks = Ks,
//                                                       n = Shine (clamped to 10^4, 1 when
//                                                       Ks = 0), two-sided when T > 0
//   c / base x y z r / apex x y z r                     open cone or cylinder, tessellated
//   s x y z r                                           sphere: an exact sphere occluder, and
//                                                       tessellated for raster
//   p n / n vertices                                    polygon (concave allowed: ear clipping)
//   pp n / n vertices with normals                      polygonal patch
//
// `#` starts a comment. Any other keyword, a missing or non-finite number, a count out of
// range, or a degenerate primitive is an error (SceneError naming the file and line): NFF has
// no way to skip an entity it does not know, since nothing says how many numbers follow it.
#pragma once

#include <string>

#include "scene/scene.h"

namespace linea {

// What a file held, by entity (before tessellation): what the SPD's documentation counts.
struct NffCounts {
  int spheres = 0;
  int polygons = 0;  // p
  int patches = 0;   // pp
  int cones = 0;
  int lights = 0;
  int concavePolygons = 0;  // p or pp with a reflex corner (the gears' faces)
};

// Throws SceneError (file, line and problem) on anything it cannot read; `counts`, when given,
// receives the entity counts.
Scene loadNff(const std::string& path, NffCounts* counts = nullptr);

// glTF or NFF, by the file's extension (.nff) and otherwise glTF's rules.
Scene loadScene(const std::string& path);

}  // namespace linea
