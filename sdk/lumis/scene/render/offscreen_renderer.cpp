// How a frame is made (see docs/rendering.md, "Offscreen rendering"):
//
// 1. HeadlessGlContext makes an EGL surfaceless compatibility context current on this thread.
// 2. An osgViewer::Viewer is "embedded" in that context (GraphicsWindowEmbedded does no window
//    system calls: making it current or swapping it is a no-op), single-threaded.
// 3. The master camera renders into a framebuffer object. Its COLOR_BUFFER attachment holds
//    both a texture (the storage) and an osg::Image (where OSG reads the pixels back to); the
//    depth attachment is a 24-bit depth texture. The camera's draw/read buffers stay at
//    GL_NONE: GL_BACK, as a window would use, is invalid on an FBO and the image reads black.
// 4. At the end of the camera's draw, OSG's RenderStage glReadPixels the FBO into the attached
//    image (bottom row first); we flip it into a fresh cv::Mat (top row first).
//
// One camera, two colour targets: RGBA8 for renderRgba8 and RGBA32F for renderRgbaFloat.
// Asking for the other kind re-attaches COLOR_BUFFER and dirties the camera's attachment map,
// so OSG builds a new FBO on the next draw. The storage is a texture we keep, not the
// renderbuffer OSG would create from an image-only attachment: with renderbuffers each switch
// reallocated the 14 MB float buffer and cost 70-130 ms at 1280x720 on llvmpipe, with kept
// textures a switch costs about one frame. (Two cameras would mean slave cameras that ignore
// the master camera's state set, or two viewers whose osg::States share one GL context.)
#include <lumis/scene/render/offscreen_renderer.hpp>

#include <lumis/core/error.hpp>
#include <lumis/scene/materials/material_program.hpp>
#include <lumis/scene/render/detail/headless_context.hpp>

#include <osg/Camera>
#include <osg/GL>
#include <osg/Group>
#include <osg/Image>
#include <osg/NodeVisitor>
#include <osg/Program>
#include <osg/State>
#include <osg/Texture2D>
#include <osg/ValueObject>
#include <osg/observer_ptr>
#include <osgViewer/Viewer>

#include <opencv2/core.hpp>

#include <cctype>
#include <chrono>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#ifndef GL_RGBA32F
#define GL_RGBA32F 0x8814
#endif

namespace lumis {
namespace {

using Clock = std::chrono::steady_clock;

double millisecondsBetween(Clock::time_point start, Clock::time_point end) {
    return std::chrono::duration<double, std::milli>(end - start).count();
}

// The image OSG reads the FBO into. Overriding readPixels (called by RenderStage right after
// the camera's render bins are drawn) splits viewer.frame() into drawing and reading back:
// glFinish waits for llvmpipe's rasteriser threads, then the read itself is timed.
class TimedReadbackImage : public osg::Image {
public:
    TimedReadbackImage(int width, int height, GLenum type) {
        allocateImage(width, height, 1, GL_RGBA, type);
    }

    void readPixels(int x, int y, int width, int height, GLenum format, GLenum type,
                    int packing) override {
        glFinish();
        const auto start = Clock::now();
        osg::Image::readPixels(x, y, width, height, format, type, packing);
        read_ms = millisecondsBetween(start, Clock::now());
        ++reads;
    }

    double read_ms = 0;
    unsigned reads = 0;

protected:
    ~TimedReadbackImage() override = default;
};

// Storage for an FBO attachment, allocated by OSG on first use and kept between frames.
osg::ref_ptr<osg::Texture2D> targetTexture(int width, int height, GLint internal_format,
                                           GLenum format, GLenum type) {
    osg::ref_ptr<osg::Texture2D> texture = new osg::Texture2D;
    texture->setTextureSize(width, height);
    texture->setInternalFormat(internal_format);
    texture->setSourceFormat(format);
    texture->setSourceType(type);
    texture->setFilter(osg::Texture::MIN_FILTER, osg::Texture::NEAREST); // no mipmaps
    texture->setFilter(osg::Texture::MAG_FILTER, osg::Texture::NEAREST);
    texture->setResizeNonPowerOfTwoHint(false);
    return texture;
}

// Every osg::Program bound anywhere in a graph, hidden nodes included.
class ProgramCollector : public osg::NodeVisitor {
public:
    ProgramCollector() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) { setNodeMaskOverride(~0u); }
    void apply(osg::Node& node) override {
        if (osg::StateSet* state = node.getStateSet()) {
            if (auto* program = dynamic_cast<osg::Program*>(state->getAttribute(osg::StateAttribute::PROGRAM)))
                programs.push_back(program);
        }
        traverse(node);
    }
    std::vector<osg::Program*> programs;
};

// The compile log of each shader of `program` that failed, file names restored where the shader
// came from buildProgram.
std::string compileLogs(const osg::Program& program, osg::State& state) {
    std::string logs;
    for (unsigned i = 0; i < program.getNumShaders(); ++i) {
        const osg::Shader* shader = program.getShader(i);
        const osg::Shader::PerContextShader* compiled = shader->getPCS(state);
        std::string log;
        if (compiled == nullptr || compiled->isCompiled() || !compiled->getInfoLog(log)) continue;
        ShaderSource source;
        std::string files;
        if (shader->getUserValue(kShaderFilesUserValue, files)) {
            std::istringstream lines(files);
            for (std::string file; std::getline(lines, file);) source.files.push_back(file);
        }
        std::string stage = shader->getTypename(); // "VERTEX", "FRAGMENT", …
        for (char& c : stage) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        logs += stage + " shader does not compile:\n" + explainCompileLog(source, log);
    }
    return logs;
}

} // namespace

struct OffscreenRenderer::Impl {
    enum class Target { Rgba8, RgbaFloat };
    class UploadBackground;

    Impl(int w, int h);
    cv::Mat render(Target target);
    void attach(Target target);
    void checkPrograms();
    osg::State* state() { return viewer->getCamera()->getGraphicsContext()->getState(); }

    int width;
    int height;
    HeadlessGlContext context; // declared before the viewer: destroyed after it
    osg::ref_ptr<TimedReadbackImage> rgba8;
    osg::ref_ptr<TimedReadbackImage> rgba_float;
    osg::ref_ptr<osg::Texture2D> rgba8_storage;
    osg::ref_ptr<osg::Texture2D> rgba_float_storage;
    osg::ref_ptr<osg::Texture2D> depth_storage;
    osg::ref_ptr<osgViewer::Viewer> viewer;
    Target attached = Target::Rgba8;
    cv::Mat background; // bottom row first, as GL stores it; empty: clear
    RenderTiming timing;
    // Programs already compiled and linked here (observed: a freed one's address may come back).
    std::map<const osg::Program*, osg::observer_ptr<osg::Program>> checked_programs;
};

namespace {
int checkedSize(int size, const char* what) {
    if (size <= 0 || size > 16384)
        throw Error("OffscreenRenderer: " + std::string(what) + " must be in 1..16384, got " +
                    std::to_string(size));
    return size;
}
} // namespace

OffscreenRenderer::Impl::Impl(int w, int h)
    : width(checkedSize(w, "width")), height(checkedSize(h, "height")),
      rgba8(new TimedReadbackImage(w, h, GL_UNSIGNED_BYTE)),
      rgba_float(new TimedReadbackImage(w, h, GL_FLOAT)),
      rgba8_storage(targetTexture(w, h, GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE)),
      rgba_float_storage(targetTexture(w, h, GL_RGBA32F, GL_RGBA, GL_FLOAT)),
      depth_storage(targetTexture(w, h, GL_DEPTH_COMPONENT24, GL_DEPTH_COMPONENT, GL_UNSIGNED_INT)),
      viewer(new osgViewer::Viewer) {
    viewer->setThreadingModel(osgViewer::ViewerBase::SingleThreaded);
    viewer->setKeyEventSetsDone(0);
    viewer->setQuitEventSetsDone(false);
    osgViewer::GraphicsWindowEmbedded* window = viewer->setUpViewerAsEmbeddedInWindow(0, 0, w, h);
    if (!window) throw Error("OffscreenRenderer: OSG could not embed a viewer in the EGL context");

    // Shaders may use osg_Vertex, osg_Normal, osg_Color, osg_MultiTexCoordN and
    // osg_ModelViewProjectionMatrix & co. OSG then also rewrites gl_Vertex/gl_ModelView... in
    // shader sources to those names, and feeds vertex arrays as generic attributes.
    osg::State* gl_state = window->getState();
    gl_state->setUseModelViewAndProjectionUniforms(true);
    gl_state->setUseVertexAttributeAliasing(true);

    osg::Camera* camera = viewer->getCamera();
    camera->setRenderTargetImplementation(osg::Camera::FRAME_BUFFER_OBJECT);
    camera->attach(osg::Camera::COLOR_BUFFER, rgba8_storage.get());
    camera->attach(osg::Camera::COLOR_BUFFER, rgba8.get()); // same attachment: the read-back
    camera->attach(osg::Camera::DEPTH_BUFFER, depth_storage.get());
    camera->setClearMask(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    camera->setClearColor(osg::Vec4(0.0f, 0.0f, 0.0f, 0.0f)); // transparent: ready to composite
    // The projection given to setCamera is used as is (OSG would otherwise refit near/far).
    camera->setComputeNearFarMode(osg::CullSettings::DO_NOT_COMPUTE_NEAR_FAR);
    viewer->setSceneData(new osg::Group); // a viewer without scene data skips the frame

    viewer->realize();
    if (!viewer->isRealized())
        throw Error("OffscreenRenderer: the OSG viewer could not be realized on the EGL context");
}

// OSG compiles and links programs lazily in the draw and, when that fails, only warns and draws
// with fixed function. Every program of the scene is compiled and linked here (those the draw
// skipped too) and a failure becomes an Error naming the material and variant with the GLSL log.
void OffscreenRenderer::Impl::checkPrograms() {
    osg::Node* scene = viewer->getSceneData();
    if (scene == nullptr) return;
    ProgramCollector collector;
    scene->accept(collector);
    osg::State& gl_state = *state();
    for (osg::Program* program : collector.programs) {
        const auto known = checked_programs.find(program);
        if (known != checked_programs.end() && known->second.get() == program) continue;
        program->compileGLObjects(gl_state);
        const osg::Program::PerContextProgram* linked = program->getPCP(gl_state);
        if (linked != nullptr && !linked->isLinked()) {
            const std::string name = program->getName().empty() ? "an unnamed program" : program->getName();
            std::string log = compileLogs(*program, gl_state);
            if (log.empty()) {
                std::string link_log;
                linked->getInfoLog(link_log);
                log = "program does not link:\n" + link_log;
            }
            throw Error("OffscreenRenderer: " + name + ": " + log);
        }
        checked_programs[program] = program;
    }
}

// Copies the background into the float colour target before the scene is drawn (the camera then
// clears depth only).
class OffscreenRenderer::Impl::UploadBackground : public osg::Camera::DrawCallback {
public:
    explicit UploadBackground(Impl& impl) : impl_(impl) {}
    void operator()(osg::RenderInfo& info) const override;

private:
    Impl& impl_;
};

void OffscreenRenderer::Impl::UploadBackground::operator()(osg::RenderInfo& info) const {
    if (impl_.background.empty() || impl_.attached != Target::RgbaFloat) return;
    osg::State& state = *info.getState();
    osg::Texture2D& target = *impl_.rgba_float_storage;
    osg::Texture::TextureObject* object = target.getTextureObject(state.getContextID());
    if (object == nullptr) { // first frame: let OSG allocate the storage
        target.apply(state);
        object = target.getTextureObject(state.getContextID());
        if (object == nullptr) return;
    }
    GLint bound = 0;
    glGetIntegerv(GL_TEXTURE_BINDING_2D, &bound);
    glBindTexture(GL_TEXTURE_2D, object->id());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, impl_.width, impl_.height, GL_RGBA, GL_FLOAT, impl_.background.data);
    glBindTexture(GL_TEXTURE_2D, static_cast<GLuint>(bound)); // OSG's state tracking stays right
}

void OffscreenRenderer::Impl::attach(Target target) {
    if (target == attached) return;
    osg::Camera* camera = viewer->getCamera();
    const bool bytes = target == Target::Rgba8;
    camera->attach(osg::Camera::COLOR_BUFFER, bytes ? rgba8_storage.get() : rgba_float_storage.get());
    camera->attach(osg::Camera::COLOR_BUFFER, bytes ? rgba8.get() : rgba_float.get());
    camera->dirtyAttachmentMap(); // RenderStage rebuilds the FBO on the next draw
    attached = target;
}

cv::Mat OffscreenRenderer::Impl::render(Target target) {
    context.makeCurrent(); // another renderer on this thread may have bound its own
    attach(target);
    // A float frame over a background: the colour buffer is the background, not cleared.
    const bool keep_colour = target == Target::RgbaFloat && !background.empty();
    viewer->getCamera()->setClearMask(keep_colour ? GL_DEPTH_BUFFER_BIT : GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    TimedReadbackImage& image = target == Target::Rgba8 ? *rgba8 : *rgba_float;
    const unsigned reads_before = image.reads;

    const auto frame_start = Clock::now();
    viewer->frame();
    const double frame_ms = millisecondsBetween(frame_start, Clock::now());
    checkPrograms(); // after the frame: the draw compiled what it used, the state is set up

    if (image.reads == reads_before)
        throw Error("OffscreenRenderer: OSG drew no frame (the viewer is done or has no scene)");
    if (image.s() != width || image.t() != height)
        throw Error("OffscreenRenderer: OSG read back " + std::to_string(image.s()) + "x" +
                    std::to_string(image.t()) + " pixels, expected " + std::to_string(width) +
                    "x" + std::to_string(height));

    const auto copy_start = Clock::now();
    const int type = target == Target::Rgba8 ? CV_8UC4 : CV_32FC4;
    const cv::Mat bottom_up(height, width, type, image.data());
    cv::Mat top_down(height, width, type);
    cv::flip(bottom_up, top_down, 0);
    const double copy_ms = millisecondsBetween(copy_start, Clock::now());

    timing.draw_ms = frame_ms - image.read_ms;
    timing.readback_ms = image.read_ms + copy_ms;
    return top_down;
}

OffscreenRenderer::OffscreenRenderer(int width, int height)
    : impl_(std::make_unique<Impl>(width, height)) {}

OffscreenRenderer::~OffscreenRenderer() {
    // Destroying the viewer closes its graphics context, which releases the GL objects of the
    // scene it holds (programs, buffers, the FBO): that needs our EGL context current.
    try {
        impl_->context.makeCurrent();
    } catch (const Error&) {
        return; // nothing can be released without the context; the EGL context goes anyway
    }
    // Our textures outlive the viewer by a moment: give their GL objects back first.
    for (osg::Texture2D* texture : {impl_->rgba8_storage.get(), impl_->rgba_float_storage.get(),
                                    impl_->depth_storage.get()})
        texture->releaseGLObjects(impl_->state());
    impl_->viewer = nullptr;
}

int OffscreenRenderer::width() const { return impl_->width; }

int OffscreenRenderer::height() const { return impl_->height; }

void OffscreenRenderer::setScene(osg::Node* root) {
    osg::ref_ptr<osg::Node> previous = impl_->viewer->getSceneData();
    if (previous == root) return;
    if (previous) {
        // The caller may keep the old scene alive: free its programs and buffers in this
        // context now rather than when the renderer goes.
        impl_->context.makeCurrent();
        previous->releaseGLObjects(impl_->state());
    }
    impl_->viewer->setSceneData(root ? root : new osg::Group);
}

void OffscreenRenderer::setCamera(const osg::Matrixd& view, const osg::Matrixd& projection) {
    osg::Camera* camera = impl_->viewer->getCamera();
    camera->setViewMatrix(view);
    camera->setProjectionMatrix(projection);
}

void OffscreenRenderer::setClearColor(const osg::Vec4& rgba) {
    impl_->viewer->getCamera()->setClearColor(rgba);
}

void OffscreenRenderer::setFloatBackground(const cv::Mat& rgb, float alpha) {
    osg::Camera* camera = impl_->viewer->getCamera();
    if (rgb.empty()) {
        impl_->background.release();
        return;
    }
    if (rgb.type() != CV_32FC3 || rgb.cols != impl_->width || rgb.rows != impl_->height)
        throw Error("OffscreenRenderer: the background must be CV_32FC3 of " + std::to_string(impl_->width) + "x" +
                    std::to_string(impl_->height));
    // RGB → RGBA and top row first → bottom row first (GL's) in one pass.
    impl_->background.create(rgb.rows, rgb.cols, CV_32FC4);
    for (int y = 0; y < rgb.rows; ++y) {
        const float* in = rgb.ptr<float>(y);
        float* out = impl_->background.ptr<float>(rgb.rows - 1 - y);
        for (int x = 0; x < rgb.cols; ++x, in += 3, out += 4) {
            out[0] = in[0];
            out[1] = in[1];
            out[2] = in[2];
            out[3] = alpha;
        }
    }
    if (!camera->getPreDrawCallback()) camera->setPreDrawCallback(new Impl::UploadBackground(*impl_));
}

cv::Mat OffscreenRenderer::renderRgba8() { return impl_->render(Impl::Target::Rgba8); }

cv::Mat OffscreenRenderer::renderRgbaFloat() { return impl_->render(Impl::Target::RgbaFloat); }

const RenderTiming& OffscreenRenderer::lastTiming() const { return impl_->timing; }

osgViewer::Viewer& OffscreenRenderer::viewer() { return *impl_->viewer; }

std::string OffscreenRenderer::glRenderer() const { return impl_->context.renderer(); }

} // namespace lumis
