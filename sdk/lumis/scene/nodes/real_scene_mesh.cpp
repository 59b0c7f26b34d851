#include <lumis/scene/nodes/real_scene_mesh.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/image/color.hpp>
#include <lumis/scene/materials/shader_interface.hpp>
#include <lumis/scene/nodes/shadow_maps.hpp>

#include <glm/geometric.hpp>
#include <osg/ColorMask>
#include <osg/Depth>
#include <osg/Program>

#include <algorithm>
#include <cmath>

namespace lumis {
namespace {

osg::Vec3 toOsg(const glm::dvec3& v) { return {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)}; }

// Area-weighted vertex normals.
std::vector<glm::dvec3> vertexNormals(const Mesh& mesh)
{
    std::vector<glm::dvec3> n(mesh.vertices.size(), glm::dvec3(0.0));
    const auto count = static_cast<int>(mesh.vertices.size());
    for (const auto& t : mesh.triangles) {
        if (t[0] < 0 || t[1] < 0 || t[2] < 0 || t[0] >= count || t[1] >= count || t[2] >= count)
            continue;
        const glm::dvec3 face = glm::cross(mesh.vertices[static_cast<std::size_t>(t[1])] - mesh.vertices[static_cast<std::size_t>(t[0])],
                                           mesh.vertices[static_cast<std::size_t>(t[2])] - mesh.vertices[static_cast<std::size_t>(t[0])]);
        for (int k : t)
            n[static_cast<std::size_t>(k)] += face;
    }
    for (glm::dvec3& v : n) {
        const double l = glm::length(v);
        v = l > 0.0 ? v / l : glm::dvec3(0.0, 0.0, 1.0);
    }
    return n;
}

cv::Vec3f bilinear(const cv::Mat& frame, double x, double y)
{
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const auto fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
    cv::Vec3f out(0, 0, 0);
    for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
            const int xi = std::clamp(x0 + dx, 0, frame.cols - 1), yi = std::clamp(y0 + dy, 0, frame.rows - 1);
            cv::Vec3f p;
            if (frame.type() == CV_8UC3) {
                const cv::Vec3b b = frame.at<cv::Vec3b>(yi, xi);
                for (int c = 0; c < 3; ++c)
                    p[c] = color::srgbToLinear(static_cast<float>(b[c]) / 255.0f);
            } else {
                p = frame.at<cv::Vec3f>(yi, xi);
            }
            out += p * ((dx ? fx : 1.0f - fx) * (dy ? fy : 1.0f - fy));
        }
    return out;
}

// Unlit: each vertex's linear colour, as the float passes of the compositor expect.
osg::ref_ptr<osg::Program> unlitVertexColourProgram()
{
    osg::ref_ptr<osg::Program> program = new osg::Program;
    program->setName("lumis_real_scene_vertex_colour");
    // A varying of our own: OSG may alias gl_Color to an attribute, which a fragment shader cannot read.
    program->addShader(new osg::Shader(osg::Shader::VERTEX, "#version 120\n"
                                                            "varying vec3 v_colour;\n"
                                                            "void main() { v_colour = gl_Color.rgb; gl_Position = ftransform(); }\n"));
    program->addShader(new osg::Shader(osg::Shader::FRAGMENT, "#version 120\n"
                                                              "varying vec3 v_colour;\n"
                                                              "void main() { gl_FragColor = vec4(v_colour, 1.0); }\n"));
    return program;
}

} // namespace

RealSceneMesh::RealSceneMesh(RealMeshRole role)
    : role_(role), geometry_(new osg::Geometry), vertices_(new osg::Vec3Array), normals_(new osg::Vec3Array),
      colours_(new osg::Vec4Array), tangents_(new osg::Vec4Array), uvs_(new osg::Vec2Array),
      triangles_(new osg::DrawElementsUInt(GL_TRIANGLES))
{
    geometry_->setDataVariance(osg::Object::DYNAMIC);
    geometry_->setUseDisplayList(false);
    geometry_->setUseVertexBufferObjects(true);
    geometry_->setVertexArray(vertices_);
    geometry_->setNormalArray(normals_, osg::Array::BIND_PER_VERTEX);
    geometry_->setTexCoordArray(0, uvs_, osg::Array::BIND_PER_VERTEX);
    geometry_->setVertexAttribArray(kTangentAttribute, tangents_, osg::Array::BIND_PER_VERTEX);
    geometry_->addPrimitiveSet(triangles_);
    addDrawable(geometry_);
    osg::StateSet* state = getOrCreateStateSet();
    switch (role_) {
    case RealMeshRole::Occluder:
        // Depth only, before everything else: hides what is behind, draws nothing itself.
        state->setAttributeAndModes(new osg::ColorMask(false, false, false, false));
        state->setAttributeAndModes(new osg::Depth(osg::Depth::LESS, 0.0, 1.0, true));
        state->setRenderBinDetails(-1, "RenderBin");
        setNodeMask(~kCastsShadowMask); // a depth mask must not darken the shadow map
        break;
    case RealMeshRole::ShadowReceiver:
        setNodeMask(kReceivesShadowMask);
        break;
    case RealMeshRole::CameraColoured:
        geometry_->setColorArray(colours_, osg::Array::BIND_PER_VERTEX);
        state->setAttributeAndModes(unlitVertexColourProgram());
        setNodeMask(~kCastsShadowMask);
        break;
    }
}

void RealSceneMesh::setMesh(const Mesh& mesh)
{
    const std::vector<glm::dvec3> normals = mesh.normals.size() == mesh.vertices.size() ? mesh.normals : vertexNormals(mesh);
    vertices_->clear();
    normals_->clear();
    tangents_->clear();
    uvs_->clear();
    colours_->resize(mesh.vertices.size(), osg::Vec4(0.5f, 0.5f, 0.5f, 1.0f));
    for (std::size_t k = 0; k < mesh.vertices.size(); ++k) {
        vertices_->push_back(toOsg(mesh.vertices[k]));
        const glm::dvec3 n = normals[k];
        normals_->push_back(toOsg(n));
        // Any unit tangent perpendicular to the normal (real geometry has no normal map).
        const glm::dvec3 t = glm::normalize(std::abs(n.z) < 0.9 ? glm::cross(glm::dvec3(0, 0, 1), n) : glm::cross(glm::dvec3(1, 0, 0), n));
        tangents_->push_back(osg::Vec4(toOsg(t), 1.0f));
        uvs_->push_back(osg::Vec2(0.0f, 0.0f));
    }
    triangles_->clear();
    skipped_ = 0;
    const auto count = static_cast<int>(mesh.vertices.size());
    for (const auto& t : mesh.triangles) {
        if (t[0] < 0 || t[1] < 0 || t[2] < 0 || t[0] >= count || t[1] >= count || t[2] >= count) {
            ++skipped_;
            continue;
        }
        for (int k : t)
            triangles_->push_back(static_cast<unsigned>(k));
    }
    for (osg::Array* a : {static_cast<osg::Array*>(vertices_.get()), static_cast<osg::Array*>(normals_.get()),
                          static_cast<osg::Array*>(tangents_.get()), static_cast<osg::Array*>(uvs_.get()),
                          static_cast<osg::Array*>(colours_.get())})
        a->dirty();
    triangles_->dirty();
    geometry_->dirtyBound();
}

int RealSceneMesh::colourFromCamera(const cv::Mat& frame, const PinholeCamera& camera)
{
    if (frame.empty() || (frame.type() != CV_32FC3 && frame.type() != CV_8UC3))
        throw Error("RealSceneMesh::colourFromCamera: the frame must be CV_32FC3 (linear) or CV_8UC3 (sRGB)");
    if (frame.cols != camera.width || frame.rows != camera.height)
        throw Error("RealSceneMesh::colourFromCamera: the frame is " + std::to_string(frame.cols) + "x" + std::to_string(frame.rows) +
                    " but the camera is " + std::to_string(camera.width) + "x" + std::to_string(camera.height));
    int coloured = 0;
    for (std::size_t k = 0; k < vertices_->size(); ++k) {
        const osg::Vec3& v = (*vertices_)[k];
        const glm::dvec3 c = camera.rotation * glm::dvec3(v.x(), v.y(), v.z()) + camera.translation;
        if (c.z <= camera.near)
            continue;
        const double x = camera.fx * c.x / c.z + camera.cx, y = camera.fy * c.y / c.z + camera.cy;
        if (x < -0.5 || y < -0.5 || x > camera.width - 0.5 || y > camera.height - 0.5)
            continue;
        const cv::Vec3f rgb = bilinear(frame, x, y);
        (*colours_)[k] = osg::Vec4(rgb[0], rgb[1], rgb[2], 1.0f);
        ++coloured;
    }
    colours_->dirty();
    return coloured;
}

int RealSceneMesh::vertexCount() const { return static_cast<int>(vertices_->size()); }
int RealSceneMesh::triangleCount() const { return static_cast<int>(triangles_->size() / 3); }

} // namespace lumis
