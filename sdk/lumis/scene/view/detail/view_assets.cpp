#include <lumis/scene/view/detail/view_assets.hpp>

#include <lumis/scene/gltf/gltf_loader.hpp>
#include <lumis/scene/materials/material_program.hpp>
#include <lumis/scene/materials/shader_interface.hpp>

#include <osg/Uniform>

#include <algorithm>

namespace lumis::view_detail {

osg::Matrixd localMatrix(const Transform& t)
{
    const glm::dvec3 r = t.rotation_deg * (osg::PI / 180.0);
    return osg::Matrixd::scale(t.scale.x, t.scale.y, t.scale.z) *
           osg::Matrixd::rotate(r.x, osg::X_AXIS, r.y, osg::Y_AXIS, r.z, osg::Z_AXIS) *
           osg::Matrixd::translate(t.position.x, t.position.y, t.position.z);
}

std::set<std::string> drawnVariant(const MaterialDefinition& material, const std::vector<std::string>& variant,
                                   const std::map<std::string, std::string>& textures)
{
    std::set<std::string> defines(variant.begin(), variant.end());
    for (const auto& [slot, path] : textures)
        if (const MaterialTextureSlot* found = material.findTexture(slot); found && !found->define.empty())
            defines.insert(found->define);
    if (std::find(material.defines.begin(), material.defines.end(), "SHADOWS") != material.defines.end())
        defines.insert("SHADOWS");
    return defines;
}

osg::ref_ptr<osg::Node> ModelCache::acquire(const std::string& path, int& loaded)
{
    auto it = models_.find(path);
    if (it == models_.end()) {
        osg::ref_ptr<osg::Node> model = loadGltf(path);
        ++loaded;
        it = models_.emplace(path, std::make_pair(model, 0)).first;
    }
    ++it->second.second;
    return it->second.first;
}

osg::ref_ptr<osg::Node> ModelCache::reload(const std::string& path, int& loaded)
{
    osg::ref_ptr<osg::Node> model = loadGltf(path);
    ++loaded;
    auto& entry = models_[path];
    entry.first = model;
    return model;
}

void ModelCache::release(const std::string& path)
{
    const auto it = models_.find(path);
    if (it != models_.end() && --it->second.second <= 0)
        models_.erase(it);
}

osg::ref_ptr<osg::Program> ProgramCache::get(const MaterialDefinition& material, const std::set<std::string>& variant,
                                             int& built)
{
    auto key = std::make_pair(material.name, variant);
    const auto it = programs_.find(key);
    if (it != programs_.end())
        return it->second;
    osg::ref_ptr<osg::Program> program = buildProgram(material, variant);
    ++built;
    programs_.emplace(std::move(key), program);
    return program;
}

} // namespace lumis::view_detail
