// Defaults that make any loaded scene renderable (DESIGN.md section 4): a camera framing the
// bounds when the file has none, a linear light above the bounds when it has no light.
#pragma once

#include "scene/scene.h"

namespace linea {

// A perspective camera at `eye` looking at `target`, its up as close to `up` as the view allows
// (callers make sure eye != target and up is not along the view). aspectRatio 0: the image's.
Camera lookAtCamera(const glm::dvec3& eye, const glm::dvec3& target, const glm::dvec3& up,
                    float yfov);

// A perspective camera (yfov 0.8 rad) looking at the bounds' centre from the direction
// normalize(1, 0.7, 1.4), far enough that the bounding sphere fits the frustum at `aspect`
// (width / height; <= 0 means 4/3). aspectRatio is set to `aspect`. Empty bounds frame the unit
// cube centred on the origin.
Camera framingCamera(const Bounds& b, float aspect);

// A white, horizontal linear light along the longer of the X and Z extents, through the centre,
// 0.8 of that extent long, 0.5 of it above the top of the bounds; its intensity makes the
// unshadowed diffuse integral, for normal +Y at the centre of the bounds' bottom face, equal 1.
// Empty bounds are taken as the unit cube centred on the origin.
LinearLight defaultLinearLight(const Bounds& b);

// The default light for a scene: defaultLinearLight(bounds) for an open scene. A scene closed
// above (the first surface straight down through the centre of the bounds faces down, as a
// ceiling seen from outside does) gets the light inside instead, 8% of the room's height below
// that ceiling and half the extent long, so that the ceiling does not shadow it.
LinearLight defaultLinearLight(const Scene& scene);

// Adds framingCamera(bounds, 4/3) (with aspectRatio 0, i.e. the image's) when the scene has no
// camera, and defaultLinearLight(scene) when it has neither linear nor point lights; one note
// each. A scene with a camera and a light is left unchanged.
void completeScene(Scene& s);

}  // namespace linea
