#pragma once
// The reconstructed real scene (core/geometry) as a live OSG node, in one of three roles:
//   Occluder       — depth only, drawn before the virtual objects: a virtual object behind a real
//                    one is hidden, and the video shows through (nothing is drawn in colour);
//   ShadowReceiver — real geometry that virtual objects cast shadows on (kReceivesShadowMask);
//                    give it a lit material (e.g. lambert + SHADOWS) for the differential composite;
//   CameraColoured — coloured per vertex from the AR camera image, for the light the real
//                    surroundings reflect onto virtual objects (unlit, linear colours).
// setMesh() replaces the arrays in place, so the node can follow a mesh that grows frame by frame.
#include <lumis/core/spatial/pinhole_camera.hpp>
#include <lumis/core/geometry/mesh.hpp>

#include <opencv2/core/mat.hpp>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/ref_ptr>

namespace lumis {

enum class RealMeshRole { Occluder, ShadowReceiver, CameraColoured };

class RealSceneMesh : public osg::Geode {
public:
    explicit RealSceneMesh(RealMeshRole role);

    RealMeshRole role() const { return role_; }
    // Vertex normals are computed when the mesh has none. Triangles with an index outside the
    // vertices are skipped (and counted in skippedTriangles()).
    void setMesh(const Mesh& mesh);
    // CameraColoured: each vertex takes the colour of the camera pixel it projects to (bilinear;
    // `frame` CV_32FC3 linear RGB or CV_8UC3 sRGB, of the camera's size); vertices behind the camera
    // or outside the frame keep their colour. Returns how many vertices were coloured.
    int colourFromCamera(const cv::Mat& frame, const PinholeCamera& camera);

    int vertexCount() const;
    int triangleCount() const;
    long long skippedTriangles() const { return skipped_; }

private:
    RealMeshRole role_;
    osg::ref_ptr<osg::Geometry> geometry_;
    osg::ref_ptr<osg::Vec3Array> vertices_, normals_;
    osg::ref_ptr<osg::Vec4Array> colours_, tangents_;
    osg::ref_ptr<osg::Vec2Array> uvs_;
    osg::ref_ptr<osg::DrawElementsUInt> triangles_;
    long long skipped_ = 0;
};

} // namespace lumis
