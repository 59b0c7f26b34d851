#pragma once
// A camera as the viewport draws it: view and projection matrices (glm, column vectors; eye
// space looks along −Z with +Y up, as OpenGL and OSG) and the viewport's size in pixels. Pixel
// coordinates are the pointer's: x right, y down, (0, 0) the top-left corner of the viewport,
// so the centre of pixel (i, j) is (i + 0.5, j + 0.5). Both the free camera (orbit_camera.hpp)
// and the AR camera (lumis' PinholeCamera) give one, and picking and the gizmo work on it.
#include <lumis/core/spatial/pinhole_camera.hpp>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <optional>

namespace osg {
class Matrixd;
}

namespace lumis::editor {

struct Ray {
    glm::dvec3 origin{0.0};
    glm::dvec3 direction{0.0, 0.0, -1.0}; // unit
    glm::dvec3 at(double t) const { return origin + t * direction; }
};

struct ViewCamera {
    glm::dmat4 view{1.0};       // world → eye
    glm::dmat4 projection{1.0}; // eye → clip (perspective)
    double width = 1.0, height = 1.0; // viewport, pixels

    glm::dvec3 eye() const; // the camera's position in the world
    // The pixel a world point projects to; nullopt when it is behind the camera (or on its plane).
    std::optional<glm::dvec2> project(const glm::dvec3& world) const;
    // The ray from the eye through a pixel (any pixel, also outside the viewport).
    Ray ray(const glm::dvec2& pixel) const;
    // Metres per pixel at a world point's depth (so a gizmo keeps its size on screen).
    double worldPerPixel(const glm::dvec3& world) const;
};

// The AR camera drawn into a viewport of `width` × `height` (stretched as cameraMatrices does,
// sdk/lumis/scene/render/pinhole_projection.hpp): the same matrices, as glm.
ViewCamera arViewCamera(const PinholeCamera& camera, double width, double height);

// glm's column-major dmat4 as OSG's row-vector Matrixd (the same 16 numbers in memory).
osg::Matrixd toOsgMatrix(const glm::dmat4& m);

} // namespace lumis::editor
