// Reading glTF through OSG's own plug-in mechanism, with the installed lumis plug-in
// (osgdb_gltf, and osgdb_glb for .glb): what `osgviewer model.glb` does.
// Usage: read_with_osgdb MODEL.(glb|gltf)
#include <osg/ComputeBoundsVisitor>
#include <osg/Node>
#include <osgDB/ReadFile>
#include <osgDB/Registry>

#include <cstdio>

int main(int argc, char** argv)
{
    if (argc != 2) {
        std::fprintf(stderr, "usage: read_with_osgdb MODEL.glb\n");
        return 2;
    }
    // The installed plug-in folder (LUMIS_OSG_PLUGIN_DIR from find_package(lumis)).
    osgDB::Registry::instance()->getLibraryFilePathList().push_front(LUMIS_OSG_PLUGIN_DIR);
    const osg::ref_ptr<osg::Node> model = osgDB::readRefNodeFile(argv[1]);
    if (!model) {
        std::fprintf(stderr, "read_with_osgdb: no osgDB plug-in could read '%s' (looked in %s)\n", argv[1], LUMIS_OSG_PLUGIN_DIR);
        return 1;
    }
    osg::ComputeBoundsVisitor bounds;
    model->accept(bounds);
    const osg::BoundingBox& box = bounds.getBoundingBox();
    std::printf("%s: read through osgDB, box %.3f x %.3f x %.3f\n", argv[1], box.xMax() - box.xMin(), box.yMax() - box.yMin(),
                box.zMax() - box.zMin());
    return box.valid() ? 0 : 1;
}
