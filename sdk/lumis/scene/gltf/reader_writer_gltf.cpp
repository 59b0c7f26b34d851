// osgDB plug-in (osgdb_gltf) so that every OSG reader — osgviewer, osgconv, osgDB::readNodeFile —
// opens .gltf and .glb through lumis::loadGltf. Options (osgviewer -O "..."): "noZUp" keeps the
// asset's Y-up frame, "noTangents" skips generating missing tangents.
#include <lumis/core/error.hpp>
#include <lumis/scene/gltf/gltf_loader.hpp>

#include <osgDB/FileNameUtils>
#include <osgDB/FileUtils>
#include <osgDB/Registry>

#include <exception>
#include <sstream>

namespace {

class ReaderWriterGltf : public osgDB::ReaderWriter {
public:
    ReaderWriterGltf() {
        supportsExtension("gltf", "glTF 2.0 (JSON, with its buffers and images)");
        supportsExtension("glb", "glTF 2.0 binary");
        supportsOption("noZUp", "keep the asset's Y-up axes (default: turn Y-up into lumis' Z-up)");
        supportsOption("noTangents", "do not generate tangents that the asset lacks");
        supportsOption("allowOutsideAssetFolder", "let buffer and image URIs leave the asset's folder");
    }

    const char* className() const override { return "lumis glTF 2.0 reader"; }

    ReadResult readObject(const std::string& file, const Options* options) const override {
        return readNode(file, options);
    }

    ReadResult readNode(const std::string& file, const Options* options) const override {
        if (!acceptsExtension(osgDB::getLowerCaseFileExtension(file))) return ReadResult::FILE_NOT_HANDLED;
        const std::string path = osgDB::findDataFile(file, options);
        if (path.empty()) return ReadResult::FILE_NOT_FOUND;

        lumis::GltfLoadOptions load_options;
        if (options != nullptr) {
            std::istringstream words(options->getOptionString());
            for (std::string word; words >> word;) {
                if (word == "noZUp") load_options.z_up = false;
                if (word == "noTangents") load_options.generate_tangents = false;
                if (word == "allowOutsideAssetFolder") load_options.allow_outside_asset_folder = true;
            }
        }
        // Nothing may propagate into OSG, which does not expect exceptions; OSG prints the message.
        try {
            return ReadResult(lumis::loadGltf(path, load_options).get());
        } catch (const lumis::Error& e) {
            return ReadResult(std::string(e.what()));
        } catch (const std::exception& e) {
            return ReadResult("glTF file '" + path + "': " + e.what());
        } catch (...) {
            return ReadResult("glTF file '" + path + "': unknown error");
        }
    }
};

} // namespace

REGISTER_OSGPLUGIN(gltf, ReaderWriterGltf)
