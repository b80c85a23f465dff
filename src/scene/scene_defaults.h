// Defaults that make any loaded scene renderable (DESIGN.md section 4): a camera framing the
// bounds when the file has none, a linear light that lights what the camera sees when it has no
// light.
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

// The default light for a scene without lights, white, seen from `camera`. A scene closed
// above (the first surface straight down through the centre of the bounds faces down, as a
// ceiling seen from outside does) gets a horizontal light along the longer of the X and Z
// extents, 8% of the room's height below that ceiling and half the extent long, so that the
// ceiling does not shadow it; its intensity makes the unshadowed diffuse integral at the centre
// of the bounds' bottom face, normal +Y, equal 1. Any other scene gets a light above and behind
// the camera (0.3 of the distance to what it sees along the camera's up and back), along the
// camera's right axis (0.8 of the narrower of the view's width there and the seen bounds'
// diameter), so that whatever faces the camera, along any axis, faces the light too; its
// intensity makes the unshadowed diffuse integral at the centre of the seen bounds, normal
// towards the eye, equal 1. "Seen": the vertices inside the camera's frustum (all of them when
// none is). Empty bounds are taken as the unit cube centred on the origin.
LinearLight defaultLinearLight(const Scene& scene, const Camera& camera);

// Adds framingCamera(bounds, 4/3) (with aspectRatio 0, i.e. the image's) when the scene has no
// camera, and defaultLinearLight(scene, cameras[camera]) (camera 0 when `camera` is out of
// range) when it has neither linear nor point lights; one note each, the light's saying where
// it went. A scene with a camera and a light is left unchanged.
void completeScene(Scene& s, int camera = 0);

}  // namespace linea
