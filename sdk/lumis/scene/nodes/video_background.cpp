#include <lumis/scene/nodes/video_background.hpp>

#include <lumis/core/error.hpp>
#include <lumis/scene/materials/shader_interface.hpp>

#include <osg/Depth>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/Program>

#include <cstring>
#include <string>

namespace lumis {
namespace {

constexpr const char* kVertex = R"(#version 120
varying vec2 v_uv;
void main() { v_uv = gl_MultiTexCoord0.xy; gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex; }
)";
// The texture holds the frame as stored (sRGB bytes or linear floats); no re-encoding.
std::string fragmentShader(float alpha)
{
    const std::string sampler = kVideoSampler;
    return "#version 120\n"
           "uniform sampler2D " + sampler + ";\n"
           "varying vec2 v_uv;\n"
           "void main() { gl_FragColor = vec4(texture2D(" + sampler + ", v_uv).rgb, " + std::to_string(alpha) + "); }\n";
}

} // namespace

VideoBackground::VideoBackground(float alpha)
{
    setName("lumis VideoBackground");
    setRenderOrder(osg::Camera::NESTED_RENDER, -1); // before the scene
    setReferenceFrame(osg::Transform::ABSOLUTE_RF);
    setProjectionMatrixAsOrtho2D(0.0, 1.0, 0.0, 1.0);
    setViewMatrix(osg::Matrix::identity());
    setClearMask(0);
    texture_ = new osg::Texture2D;
    texture_->setFilter(osg::Texture::MIN_FILTER, osg::Texture::LINEAR);
    texture_->setFilter(osg::Texture::MAG_FILTER, osg::Texture::LINEAR);
    texture_->setResizeNonPowerOfTwoHint(false);
    texture_->setDataVariance(osg::Object::DYNAMIC);

    osg::ref_ptr<osg::Geometry> quad = osg::createTexturedQuadGeometry(osg::Vec3(0, 0, 0), osg::Vec3(1, 0, 0), osg::Vec3(0, 1, 0));
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(quad);
    osg::StateSet* state = geode->getOrCreateStateSet();
    state->setTextureAttributeAndModes(kVideoBackgroundTextureUnit, texture_.get(), osg::StateAttribute::ON);
    osg::ref_ptr<osg::Program> program = new osg::Program;
    program->addShader(new osg::Shader(osg::Shader::VERTEX, kVertex));
    program->addShader(new osg::Shader(osg::Shader::FRAGMENT, fragmentShader(alpha)));
    state->setAttributeAndModes(program);
    state->addUniform(new osg::Uniform(kVideoSampler, static_cast<int>(kVideoBackgroundTextureUnit)));
    state->setAttributeAndModes(new osg::Depth(osg::Depth::ALWAYS, 0.0, 1.0, false)); // no depth writes
    state->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
    // A nested camera's subgraph is culled into the parent's bins: its own bin, before every
    // other (the receivers' −1, the scene's 0), is what puts the frame behind everything.
    state->setRenderBinDetails(kVideoBackgroundBin, "RenderBin");
    addChild(geode);
}

void VideoBackground::update(const cv::Mat& frame)
{
    if (frame.empty() || (frame.type() != CV_8UC3 && frame.type() != CV_32FC3))
        throw Error("video background: the frame must be a non-empty 8-bit or float RGB image");
    const GLenum type = frame.type() == CV_8UC3 ? GL_UNSIGNED_BYTE : GL_FLOAT;
    if (!image_ || image_->s() != frame.cols || image_->t() != frame.rows || image_->getDataType() != type) {
        image_ = new osg::Image;
        image_->allocateImage(frame.cols, frame.rows, 1, GL_RGB, type);
        image_->setInternalTextureFormat(type == GL_FLOAT ? GL_RGB32F_ARB : GL_RGB8);
        texture_->setImage(image_);
    }
    const std::size_t row = static_cast<std::size_t>(frame.cols) * frame.elemSize();
    for (int y = 0; y < frame.rows; ++y) // OpenGL's first row is the bottom
        std::memcpy(image_->data(0, static_cast<unsigned>(frame.rows - 1 - y)), frame.ptr(y), row);
    image_->dirty();
}

} // namespace lumis
