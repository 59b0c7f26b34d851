// Offscreen rendering through EGL surfaceless + OSG (llvmpipe on CI): the context, the FBO
// camera, 8-bit and float read-back, the row order, lifetimes, and timings at 1280x720.
#include <lumis/core/error.hpp>
#include <lumis/scene/render/detail/headless_context.hpp>
#include <lumis/scene/render/offscreen_renderer.hpp>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <osg/Geometry>
#include <osg/Group>
#include <osg/MatrixTransform>
#include <osg/Program>
#include <osg/ShapeDrawable>
#include <osg/Shader>
#include <osg/Uniform>
#include <osgViewer/Viewer>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {

// #version 120 with the gl_ built-ins: OSG rewrites them to osg_ names (aliasing is on).
const char* const kVertex120 = R"(#version 120
void main() { gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex; }
)";
const char* const kFlatColour120 = R"(#version 120
uniform vec4 colour;
void main() { gl_FragColor = colour; }
)";
// #version 330 compatibility with OSG's aliased names directly.
const char* const kVertex330 = R"(#version 330 compatibility
in vec4 osg_Vertex;
uniform mat4 osg_ModelViewProjectionMatrix;
void main() { gl_Position = osg_ModelViewProjectionMatrix * osg_Vertex; }
)";
const char* const kHdrColour330 = R"(#version 330 compatibility
out vec4 fragColour;
void main() { fragColour = vec4(2.5, 0.25, 8.0, 1.0); }
)";

// An axis-aligned rectangle in the z = 0 plane, as two triangles in a vertex buffer object.
osg::ref_ptr<osg::Geometry> rectangle(float x0, float y0, float x1, float y1) {
    osg::ref_ptr<osg::Vec3Array> corners = new osg::Vec3Array;
    corners->push_back({x0, y0, 0});
    corners->push_back({x1, y0, 0});
    corners->push_back({x0, y1, 0});
    corners->push_back({x1, y1, 0});
    osg::ref_ptr<osg::Geometry> geometry = new osg::Geometry;
    geometry->setUseDisplayList(false);
    geometry->setUseVertexBufferObjects(true);
    geometry->setVertexArray(corners.get());
    geometry->addPrimitiveSet(new osg::DrawArrays(GL_TRIANGLE_STRIP, 0, 4));
    return geometry;
}

void useProgram(osg::Node& node, const char* vertex, const char* fragment) {
    osg::ref_ptr<osg::Program> program = new osg::Program;
    program->addShader(new osg::Shader(osg::Shader::VERTEX, vertex));
    program->addShader(new osg::Shader(osg::Shader::FRAGMENT, fragment));
    node.getOrCreateStateSet()->setAttributeAndModes(program.get());
}

osg::ref_ptr<osg::Geometry> flatRectangle(float x0, float y0, float x1, float y1, const osg::Vec4& colour) {
    osg::ref_ptr<osg::Geometry> geometry = rectangle(x0, y0, x1, y1);
    useProgram(*geometry, kVertex120, kFlatColour120);
    geometry->getOrCreateStateSet()->addUniform(new osg::Uniform("colour", colour));
    return geometry;
}

// The view is the unit square: x to the right, y up, z = 0 visible.
void useUnitSquareView(lumis::OffscreenRenderer& renderer) {
    renderer.setCamera(osg::Matrixd::identity(), osg::Matrixd::ortho(0, 1, 0, 1, -1, 1));
}

// Number of pixels in `area` whose channels differ from `expected` by more than `tolerance`;
// the first one is described in `first` for the failure message.
int countDifferent(const cv::Mat& image, const cv::Rect& area, const cv::Scalar& expected,
                   double tolerance, std::string* first = nullptr) {
    int different = 0;
    for (int y = area.y; y < area.y + area.height; ++y) {
        for (int x = area.x; x < area.x + area.width; ++x) {
            cv::Scalar value;
            for (int c = 0; c < 4; ++c)
                value[c] = image.depth() == CV_8U ? image.ptr<uchar>(y)[4 * x + c]
                                                  : image.ptr<float>(y)[4 * x + c];
            bool same = true;
            for (int c = 0; c < 4; ++c) same = same && std::abs(value[c] - expected[c]) <= tolerance;
            if (!same && different++ == 0 && first) {
                char text[160];
                std::snprintf(text, sizeof text, "(%d, %d) = (%g, %g, %g, %g)", x, y, value[0],
                              value[1], value[2], value[3]);
                *first = text;
            }
        }
    }
    return different;
}

#define EXPECT_AREA(image, area, expected, tolerance)                                             \
    do {                                                                                          \
        std::string first_;                                                                       \
        EXPECT_EQ(countDifferent(image, area, expected, tolerance, &first_), 0) << "first: " << first_; \
    } while (false)

// Writes what a test rendered, for people to look at: <TempDir>/lumis_offscreen_<name>.png.
void savePng(const std::string& name, const cv::Mat& rgba) {
    cv::Mat bytes = rgba;
    if (rgba.depth() == CV_32F) rgba.convertTo(bytes, CV_8UC4, 255.0); // saturates above 1
    cv::Mat bgra;
    cv::cvtColor(bytes, bgra, cv::COLOR_RGBA2BGRA);
    cv::imwrite(::testing::TempDir() + "lumis_offscreen_" + name + ".png", bgra);
}

cv::Scalar floatsOf(const osg::Vec4& c) { return {c.r(), c.g(), c.b(), c.a()}; }
cv::Scalar bytesOf(const osg::Vec4& c) { // what an RGBA8 target stores: round(255 c)
    const cv::Scalar scaled = floatsOf(c) * 255.0;
    return {std::round(scaled[0]), std::round(scaled[1]), std::round(scaled[2]), std::round(scaled[3])};
}
cv::Scalar expectedIn(const cv::Mat& image, const osg::Vec4& c) {
    return image.depth() == CV_8U ? bytesOf(c) : floatsOf(c);
}

const osg::Vec4 kClear(0.2f, 0.4f, 0.6f, 0.8f); // 51, 102, 153, 204
const osg::Vec4 kYellow(1.0f, 0.8f, 0.0f, 1.0f); // 255, 204, 0, 255

} // namespace

TEST(HeadlessGlContext, CreatesACompatibilityContextWithARenderer) {
    lumis::HeadlessGlContext context;
    context.makeCurrent();
    const std::string renderer = context.renderer();
    const std::string version = context.version();
    EXPECT_FALSE(renderer.empty());
    EXPECT_FALSE(version.empty());
    ::testing::Test::RecordProperty("gl_renderer", renderer);
    ::testing::Test::RecordProperty("gl_version", version);
    EXPECT_EQ(version.find("Core"), std::string::npos) << version; // Mesa names core profiles
}

TEST(OffscreenRenderer, RejectsAnEmptyImageSize) {
    EXPECT_THROW(lumis::OffscreenRenderer(0, 16), lumis::Error);
    EXPECT_THROW(lumis::OffscreenRenderer(16, -1), lumis::Error);
}

TEST(OffscreenRenderer, ReportsItsSizeAndRenderer) {
    lumis::OffscreenRenderer renderer(64, 48);
    EXPECT_EQ(renderer.width(), 64);
    EXPECT_EQ(renderer.height(), 48);
    EXPECT_FALSE(renderer.glRenderer().empty());
}

TEST(OffscreenRenderer, ClearColourFillsEveryPixel) {
    lumis::OffscreenRenderer renderer(64, 48);
    renderer.setClearColor(kClear);
    const cv::Mat bytes = renderer.renderRgba8();
    ASSERT_EQ(bytes.type(), CV_8UC4);
    ASSERT_EQ(bytes.size(), cv::Size(64, 48));
    EXPECT_AREA(bytes, cv::Rect(0, 0, 64, 48), bytesOf(kClear), 0);

    const cv::Mat floats = renderer.renderRgbaFloat();
    ASSERT_EQ(floats.type(), CV_32FC4);
    ASSERT_EQ(floats.size(), cv::Size(64, 48));
    EXPECT_AREA(floats, cv::Rect(0, 0, 64, 48), floatsOf(kClear), 0);
}

TEST(OffscreenRenderer, ShadedRectangleCoversExactlyTheLeftHalf) {
    lumis::OffscreenRenderer renderer(160, 120);
    renderer.setClearColor(kClear);
    useUnitSquareView(renderer);
    renderer.setScene(flatRectangle(0.0f, 0.0f, 0.5f, 1.0f, kYellow).get());
    const cv::Mat image = renderer.renderRgba8();
    savePng("left_half", image);
    EXPECT_AREA(image, cv::Rect(0, 0, 80, 120), bytesOf(kYellow), 0);
    EXPECT_AREA(image, cv::Rect(80, 0, 80, 120), bytesOf(kClear), 0);
}

TEST(OffscreenRenderer, FirstRowIsTheTopOfTheView) {
    lumis::OffscreenRenderer renderer(160, 120);
    renderer.setClearColor(kClear);
    useUnitSquareView(renderer);
    renderer.setScene(flatRectangle(0.0f, 0.5f, 1.0f, 1.0f, kYellow).get()); // y up: the top half
    const cv::Mat image = renderer.renderRgba8();
    savePng("top_half", image);
    EXPECT_AREA(image, cv::Rect(0, 0, 160, 60), bytesOf(kYellow), 0);
    EXPECT_AREA(image, cv::Rect(0, 60, 160, 60), bytesOf(kClear), 0);

    const cv::Mat floats = renderer.renderRgbaFloat(); // the float path is flipped the same way
    EXPECT_AREA(floats, cv::Rect(0, 0, 160, 60), floatsOf(kYellow), 0);
    EXPECT_AREA(floats, cv::Rect(0, 60, 160, 60), floatsOf(kClear), 0);
}

TEST(OffscreenRenderer, FloatTargetKeepsValuesAboveOne) {
    lumis::OffscreenRenderer renderer(96, 64);
    useUnitSquareView(renderer);
    osg::ref_ptr<osg::Geometry> quad = rectangle(0.0f, 0.0f, 1.0f, 1.0f);
    useProgram(*quad, kVertex330, kHdrColour330);
    renderer.setScene(quad.get());
    const cv::Mat floats = renderer.renderRgbaFloat();
    ASSERT_EQ(floats.type(), CV_32FC4);
    EXPECT_AREA(floats, cv::Rect(0, 0, 96, 64), cv::Scalar(2.5, 0.25, 8.0, 1.0), 1e-6);
    savePng("hdr_saturated", floats);

    // The same scene into the 8-bit target clamps to [0, 1]: 255, round(0.25 * 255), 255, 255.
    const cv::Mat bytes = renderer.renderRgba8();
    EXPECT_AREA(bytes, cv::Rect(0, 0, 96, 64), cv::Scalar(255, 64, 255, 255), 0);
    // And back: switching kinds twice still reads the float buffer.
    EXPECT_AREA(renderer.renderRgbaFloat(), cv::Rect(0, 0, 96, 64), cv::Scalar(2.5, 0.25, 8.0, 1.0), 1e-6);
}

TEST(OffscreenRenderer, RenderersInSequenceShareNothingStale) {
    // One scene, drawn by a renderer that is then destroyed, then by a new one: OSG gives the
    // new context the same context ID, so stale per-context GL objects would break the second.
    osg::ref_ptr<osg::Geometry> scene = flatRectangle(0.0f, 0.0f, 0.5f, 1.0f, kYellow);
    for (int round = 0; round < 3; ++round) {
        SCOPED_TRACE("renderer " + std::to_string(round));
        lumis::OffscreenRenderer renderer(64, 32);
        renderer.setClearColor(kClear);
        useUnitSquareView(renderer);
        // Other GL objects first, so that this context hands out different names than the last.
        osg::ref_ptr<osg::Group> other = new osg::Group;
        for (int extra = 0; extra <= round; ++extra)
            other->addChild(flatRectangle(0.0f, 0.0f, 1.0f, 1.0f, kClear).get());
        renderer.setScene(other.get());
        renderer.renderRgba8();
        renderer.setScene(scene.get());
        const cv::Mat image = renderer.renderRgba8();
        EXPECT_AREA(image, cv::Rect(0, 0, 32, 32), bytesOf(kYellow), 0);
        EXPECT_AREA(image, cv::Rect(32, 0, 32, 32), bytesOf(kClear), 0);
        if (round == 1) renderer.setScene(nullptr); // dropped by setScene, not by the destructor
    }
}

TEST(OffscreenRenderer, TwoLiveRenderersInterleave) {
    lumis::OffscreenRenderer left(64, 32);
    lumis::OffscreenRenderer top(48, 48);
    for (lumis::OffscreenRenderer* renderer : {&left, &top}) {
        renderer->setClearColor(kClear);
        useUnitSquareView(*renderer);
    }
    left.setScene(flatRectangle(0.0f, 0.0f, 0.5f, 1.0f, kYellow).get());
    top.setScene(flatRectangle(0.0f, 0.5f, 1.0f, 1.0f, kYellow).get());
    for (int round = 0; round < 2; ++round) {
        const cv::Mat a = left.renderRgba8();
        const cv::Mat b = top.renderRgba8();
        EXPECT_AREA(a, cv::Rect(0, 0, 32, 32), bytesOf(kYellow), 0);
        EXPECT_AREA(a, cv::Rect(32, 0, 32, 32), bytesOf(kClear), 0);
        EXPECT_AREA(b, cv::Rect(0, 0, 48, 24), bytesOf(kYellow), 0);
        EXPECT_AREA(b, cv::Rect(0, 24, 48, 24), bytesOf(kClear), 0);
    }
}

TEST(OffscreenRenderer, FixedFunctionGeometryKeepsItsShape) {
    // No program: OSG's fixed-function path. With vertex attribute aliasing on, vertex arrays go
    // to generic attributes (0 position, 2 normal, 3 colour). Mesa aliases only attribute 0 to
    // gl_Vertex, so the shape is right but per-vertex colours and normals are lost (the current
    // colour and the default normal are used). Materials need shaders; see docs/rendering.md.
    lumis::OffscreenRenderer renderer(64, 32);
    renderer.setClearColor(kClear);
    useUnitSquareView(renderer);
    osg::ref_ptr<osg::Geometry> quad = rectangle(0.0f, 0.0f, 0.5f, 1.0f);
    osg::ref_ptr<osg::Vec4Array> red = new osg::Vec4Array;
    red->push_back({1.0f, 0.0f, 0.0f, 1.0f});
    quad->setColorArray(red.get(), osg::Array::BIND_OVERALL);
    quad->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
    renderer.setScene(quad.get());
    const cv::Mat image = renderer.renderRgba8();
    savePng("fixed_function", image);
    EXPECT_AREA(image, cv::Rect(32, 0, 32, 32), bytesOf(kClear), 0);
    EXPECT_EQ(countDifferent(image, cv::Rect(0, 0, 32, 32), bytesOf(kClear), 0), 32 * 32);
    const uchar* drawn = image.ptr<uchar>(16) + 4 * 16;
    char colour[48];
    std::snprintf(colour, sizeof colour, "%d %d %d %d", drawn[0], drawn[1], drawn[2], drawn[3]);
    ::testing::Test::RecordProperty("fixed_function_red_quad_rgba8", colour); // grey on llvmpipe
}

TEST(OffscreenRenderer, DepthBufferHidesFartherSurfaces) {
    lumis::OffscreenRenderer renderer(32, 32);
    useUnitSquareView(renderer);
    osg::ref_ptr<osg::Group> scene = new osg::Group;
    osg::ref_ptr<osg::Geometry> near_quad = flatRectangle(0.0f, 0.0f, 1.0f, 1.0f, kYellow);
    osg::ref_ptr<osg::Geometry> far_quad = flatRectangle(0.0f, 0.0f, 1.0f, 1.0f, kClear);
    osg::ref_ptr<osg::MatrixTransform> behind = new osg::MatrixTransform(osg::Matrixd::translate(0, 0, -0.5));
    behind->addChild(far_quad.get());
    behind->getOrCreateStateSet()->setRenderBinDetails(10, "RenderBin"); // drawn after the near one
    scene->addChild(near_quad.get());
    scene->addChild(behind.get());
    renderer.setScene(scene.get());
    for (const cv::Mat& image : {renderer.renderRgba8(), renderer.renderRgbaFloat()})
        EXPECT_AREA(image, cv::Rect(0, 0, 32, 32), expectedIn(image, kYellow), 0);
}

namespace {
double median(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    return values[values.size() / 2];
}

// Renders 11 frames of one kind; records and prints the medians of frames 1..10 (frame 0
// compiles shaders and builds the FBO). Returns the last image.
cv::Mat renderAndTime(lumis::OffscreenRenderer& renderer, bool use_float, const std::string& scene) {
    std::vector<double> draw;
    std::vector<double> readback;
    cv::Mat image;
    for (int frame = 0; frame < 11; ++frame) {
        image = use_float ? renderer.renderRgbaFloat() : renderer.renderRgba8();
        if (frame == 0) continue;
        draw.push_back(renderer.lastTiming().draw_ms);
        readback.push_back(renderer.lastTiming().readback_ms);
    }
    EXPECT_GT(median(draw), 0.0);
    EXPECT_GT(median(readback), 0.0);
    const std::string kind = scene + (use_float ? "_rgba_float" : "_rgba8");
    char text[2][32];
    std::snprintf(text[0], sizeof text[0], "%.2f", median(draw));
    std::snprintf(text[1], sizeof text[1], "%.2f", median(readback));
    ::testing::Test::RecordProperty("draw_ms_" + kind, text[0]);
    ::testing::Test::RecordProperty("readback_ms_" + kind, text[1]);
    std::printf("%dx%d %s: draw %s ms, readback %s ms (median of 10)\n", renderer.width(),
                renderer.height(), kind.c_str(), text[0], text[1]);
    savePng("hd_" + kind, image);
    return image;
}
} // namespace

TEST(OffscreenRenderer, RendersHdAndRecordsTimings) {
    lumis::OffscreenRenderer renderer(1280, 720);
    renderer.setClearColor(kClear);
    useUnitSquareView(renderer);
    renderer.setScene(flatRectangle(0.0f, 0.0f, 0.5f, 1.0f, kYellow).get());
    ::testing::Test::RecordProperty("gl_renderer", renderer.glRenderer());
    for (const bool use_float : {false, true}) {
        const cv::Mat image = renderAndTime(renderer, use_float, "quad");
        ASSERT_EQ(image.size(), cv::Size(1280, 720));
        EXPECT_AREA(image, cv::Rect(0, 0, 640, 720), expectedIn(image, kYellow), 0);
        EXPECT_AREA(image, cv::Rect(640, 0, 640, 720), expectedIn(image, kClear), 0);
    }
}

// A lit, finely tessellated sphere (25 600 triangles): closer to a real frame's cost.
TEST(OffscreenRenderer, RendersAShadedSphereAtHd) {
    const char* const vertex = R"(#version 120
varying vec3 normal_eye;
void main() {
    normal_eye = gl_NormalMatrix * gl_Normal;
    gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex;
})";
    const char* const fragment = R"(#version 120
varying vec3 normal_eye;
void main() {
    float lambert = max(dot(normalize(normal_eye), vec3(0.0, 0.0, 1.0)), 0.0);
    gl_FragColor = vec4(vec3(0.9, 0.6, 0.3) * lambert, 1.0);
})";
    osg::ref_ptr<osg::TessellationHints> hints = new osg::TessellationHints;
    hints->setDetailRatio(4.0f);
    osg::ref_ptr<osg::ShapeDrawable> sphere =
        new osg::ShapeDrawable(new osg::Sphere(osg::Vec3(0, 0, 0), 1.0f), hints.get());
    useProgram(*sphere, vertex, fragment);

    lumis::OffscreenRenderer renderer(1280, 720);
    renderer.setClearColor(kClear);
    renderer.setCamera(osg::Matrixd::lookAt(osg::Vec3d(0, -3, 0), osg::Vec3d(0, 0, 0), osg::Vec3d(0, 0, 1)),
                       osg::Matrixd::perspective(60.0, 1280.0 / 720.0, 0.1, 100.0));
    renderer.setScene(sphere.get());
    for (const bool use_float : {false, true}) {
        const cv::Mat image = renderAndTime(renderer, use_float, "sphere");
        // Facing the camera in the centre: the full colour; the corners: the clear colour.
        const double tolerance = image.depth() == CV_8U ? 2.55 : 0.01;
        EXPECT_AREA(image, cv::Rect(638, 358, 4, 4), expectedIn(image, osg::Vec4(0.9f, 0.6f, 0.3f, 1.0f)), tolerance);
        EXPECT_AREA(image, cv::Rect(0, 0, 8, 8), expectedIn(image, kClear), 0);
        EXPECT_AREA(image, cv::Rect(1272, 712, 8, 8), expectedIn(image, kClear), 0);
    }
}
