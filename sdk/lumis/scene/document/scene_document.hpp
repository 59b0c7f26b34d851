#pragma once
// The scene document: an AR scene as data — what the editor edits, what scripts change, what is
// saved (docs/scene_document.md). Nodes with stable ids, names, a parent, a transform and
// components (model, material, script, virtual light), plus the scene-wide settings (the AR
// camera and its frame, the 360° source, the real floor and geometry, the estimate's settings).
//
// The document knows nothing of OSG, ImGui or Lua. It changes only through commands
// (document/commands.hpp): SceneDocument::apply runs one unrecorded (a script at play time), a
// CommandStack runs it with undo/redo. Every change is announced to the listeners with what it
// touched, so a view updates only that.
#include <lumis/core/composite/shadow_ratio.hpp>
#include <lumis/core/lights/light_pins.hpp>
#include <lumis/core/spatial/pinhole_camera.hpp>
#include <lumis/scene/materials/material_definition.hpp>

#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace lumis {

// Limits (docs/reliability.md): larger input — a file or a command — is refused with an Error.
inline constexpr int kMaxSceneDocumentNodes = 4096;        // nodes in one document
inline constexpr int kMaxSceneDocumentModels = 256;        // nodes with a model (each loads a glTF)
inline constexpr int kMaxSceneDocumentTreeDepth = 64;      // parent links from a node to its root
inline constexpr std::size_t kMaxSceneDocumentText = 4096; // bytes of a name, path, key or description
inline constexpr int kMaxSceneDocumentProperties = 256;    // exposed properties of one script
inline constexpr int kMaxSceneDocumentCameraSide = 8192;   // camera width and height, pixels
inline constexpr long long kMaxSceneDocumentCameraPixels = 32ll << 20; // width × height
inline constexpr int kMaxSceneDocumentLightPins = 64;      // settings.estimate.light_pins
inline constexpr int kMaxSceneDocumentTextures = 16;       // texture slots set on one material

// Stable for the life of a document and saved with it; never reused (a removed node's id stays
// retired, and undo brings the node back under it). 0 is "no node".
using NodeId = std::uint64_t;
inline constexpr NodeId kNoNode = 0;

struct Transform {
    glm::dvec3 position{0.0};     // metres, in the parent's frame (the world's for a root), Z up
    glm::dvec3 rotation_deg{0.0}; // about X, then Y, then Z (as the AR scene files)
    glm::dvec3 scale{1.0};        // each > 0
    bool operator==(const Transform&) const = default;
};

struct ModelComponent {
    std::string path; // glTF/GLB as written in the file: relative to the scene file's folder
    bool operator==(const ModelComponent&) const = default;
};

struct MaterialComponent {
    std::string name = "lambert";                          // a definition of the material library
    std::vector<std::string> variant;                      // switched-on defines, e.g. "IBL_FRESNEL"
    std::map<std::string, std::vector<double>> parameters; // set values only (the rest: the schema's defaults)
    std::map<std::string, std::string> textures;           // texture slot → image, relative to the scene file's folder
    bool operator==(const MaterialComponent&) const = default;
};

// The values a script exposes (declared in the script, edited in the document).
struct NodeRef {
    NodeId id = kNoNode;
    bool operator==(const NodeRef&) const = default;
};
struct Colour {
    glm::dvec3 rgb{1.0}; // linear RGB, each >= 0
    bool operator==(const Colour&) const = default;
};
using PropertyValue = std::variant<double, bool, Colour, NodeRef>;

struct ScriptComponent {
    std::string path;                                // .lua, relative to the scene file's folder
    std::map<std::string, PropertyValue> properties; // values set in the document (the rest: the script's defaults)
    bool operator==(const ScriptComponent&) const = default;
};

enum class VirtualLightKind { Directional, Point, Spot };

// Light the room does not have (a virtual lamp). Directional and spot lights shine along the
// node's −Z.
struct VirtualLightComponent {
    VirtualLightKind kind = VirtualLightKind::Point;
    Colour colour;                // linear RGB
    double intensity = 1.0;       // >= 0: irradiance at 1 m (point, spot) or irradiance (directional)
    double range = 10.0;          // metres, > 0 (point, spot)
    double spot_angle_deg = 30.0; // half-angle of the cone, in (0, 90] (spot)
    bool enabled = true;
    bool operator==(const VirtualLightComponent&) const = default;
};

// JSON text of keys this version does not know, by key, kept so that saving writes them back.
using UnknownKeys = std::map<std::string, std::string>;

struct Node {
    NodeId id = kNoNode;
    std::string name;
    std::string description;
    NodeId parent = kNoNode;
    std::vector<NodeId> children; // in order
    Transform transform;
    bool visible = true;
    std::optional<ModelComponent> model;
    std::optional<MaterialComponent> material;
    std::optional<ScriptComponent> script;
    std::optional<VirtualLightComponent> light;
    UnknownKeys unknown_keys; // keys of the node's object in the file (a newer component, a tool's data)
    bool operator==(const Node&) const = default;
};

struct EstimateSettings {
    bool filter_lights = true; // the temporal light filter (stable ids, smoothing, hysteresis)
    int detection_width = 0;   // light detection's working width, pixels (0: the pipeline's default)
    int cube_face_size = 0;    // environment cube face, pixels (0: the pipeline's default)
    // Light detection's thresholds (LightDetectionOptions; unset: the pipeline's default):
    std::optional<double> detection_ratio;    // a candidate pixel exceeds this × the background, in (1, 1000]
    std::optional<double> min_power_fraction; // lights delivering less of the map's irradiance are dropped, [0, 1)
    std::vector<LightPin> light_pins;         // the user's lights over the detector's (light_pins.hpp)
    bool operator==(const EstimateSettings&) const = default;
};

inline constexpr int kDefaultShadowLights = 2;
inline constexpr int kMaxShadowLights = 4; // ShadowMaps::kMaxMaps (LUMIS_MAX_SHADOWS)

struct SceneSettings {
    std::string description;
    PinholeCamera camera;        // the AR camera (OpenCV K and pose, world → camera); 0 × 0: none yet
    std::string frame;           // the AR camera's frame (an image or a video), relative to the scene's folder
    std::string panorama;        // the 360° source (an image or a video), relative to the scene's folder
    std::string panorama_calibration; // dual-fisheye calibration of the 360° source (empty: it is equirectangular)
    double catcher_z = 0.0;      // the real floor: the plane z = catcher_z (the shadow catcher)
    double catcher_size = 8.0;   // metres, > 0
    Colour catcher_albedo{glm::dvec3(0.5)};
    // How the objects' shadows go into the camera frame over the floor (shadow_ratio.hpp): ratio
    // needs no albedo and ignores an exposure mismatch; differential trusts catcher_albedo and the
    // camera's light level ("composite": "ratio" | "differential" in the file).
    CompositeForm catcher_composite = CompositeForm::Ratio;
    // How many lights cast shadows (the strongest with ≥ 5 % of the light, ShadowMaps), 0 … 4
    // ("shadow_lights" in the file).
    int catcher_shadow_lights = kDefaultShadowLights;
    std::string real_mesh;       // optional real-scene geometry (.ply/.obj/.off); empty if none
    std::string materials;       // material folder, relative to the scene's folder (empty: the default)
    // Where the 360° camera stood when it captured settings.panorama (world, metres). A light
    // pinned at a distance is placed at panorama_position + distance · direction, and an unpinned
    // light's ray to the real geometry starts here (docs/lights.md, "Positions"). Unset: the
    // world origin, FramePipelineOptions' default (kDefaultPanoramaPosition).
    std::optional<glm::dvec3> panorama_position;
    EstimateSettings estimate;
    UnknownKeys unknown_keys;    // keys of the settings object this version does not know
    bool operator==(const SceneSettings&) const; // every field, the camera's included
};

// Where the 360° camera stands when a scene does not say (SceneSettings::panorama_position).
inline constexpr glm::dvec3 kDefaultPanoramaPosition{0.0, 0.0, 0.0};
inline glm::dvec3 panoramaPositionOf(const SceneSettings& settings)
{
    return settings.panorama_position.value_or(kDefaultPanoramaPosition);
}

// What a change touched: a view updates exactly that part.
enum class ChangeKind {
    NodeAdded,   // one per node of an added subtree, parents first
    NodeRemoved, // one per node of a removed subtree, children first (the nodes are gone)
    Reparented,  // the node's parent or its place among its siblings
    Renamed,     // name or description
    Transform,
    Visibility,
    Model,       // the model component (set, changed or removed)
    Material,    // the material's name or variant, or the component set/removed (a program rebuild)
    Parameter,   // one material parameter, `key` (one uniform)
    Script,      // the script component (file set, changed or removed)
    Property,    // one exposed property, `key`
    Light,       // the virtual light component
    Settings,    // scene-wide settings (node is kNoNode)
};

struct Change {
    ChangeKind kind = ChangeKind::Settings;
    NodeId node = kNoNode;
    std::string key; // the parameter or property name for Parameter and Property
    bool operator==(const Change&) const = default;
};

using MaterialLibrary = std::map<std::string, MaterialDefinition>;

class SceneDocument;
class Command;

// The only way to change a document: what a Command's apply and undo receive. Each operation
// checks its input against the document (unknown ids, cycles, the material schema, limits) and
// throws lumis::Error naming the node and what was wrong before it changes anything; then it
// changes the document and queues the Change it made (delivered when the command is done).
class DocumentEdit {
public:
    const SceneDocument& document() const { return doc_; }
    const Node& node(NodeId id) const; // throws lumis::Error when the document has no such node

    void setTransform(NodeId id, const Transform& transform);
    void setVisible(NodeId id, bool visible);
    void rename(NodeId id, const std::string& name, const std::string& description);
    void setModel(NodeId id, const std::optional<ModelComponent>& model);
    void setMaterial(NodeId id, const std::optional<MaterialComponent>& material);
    // One parameter of the node's material; nullopt returns it to the schema's default.
    void setParameter(NodeId id, const std::string& parameter, const std::optional<std::vector<double>>& value);
    void setScript(NodeId id, const std::optional<ScriptComponent>& script);
    // One exposed property of the node's script; nullopt returns it to the script's default.
    void setProperty(NodeId id, const std::string& property, const std::optional<PropertyValue>& value);
    void setLight(NodeId id, const std::optional<VirtualLightComponent>& light);
    // A change of the materials folder reloads the library; every node's material must fit it.
    void setSettings(const SceneSettings& settings);

    // A fresh id (never handed out before in this document).
    NodeId newId();
    // Inserts a subtree: nodes[0] is its root, under `parent` at `index` among its children
    // (clamped to the end); the rest, parents before children, name their parents inside the
    // subtree and list their children. Ids must be fresh or retired by remove().
    void insert(std::vector<Node> subtree, NodeId parent, std::size_t index);
    struct Removed {
        std::vector<Node> subtree; // as insert() takes it back
        NodeId parent = kNoNode;
        std::size_t index = 0;
    };
    Removed remove(NodeId id);
    // Moves a node under `parent` (kNoNode: a root) at `index` (clamped). Refused when `parent` is
    // the node or one of its descendants. The local transform is kept.
    void reparent(NodeId id, NodeId parent, std::size_t index);

private:
    friend class SceneDocument;
    explicit DocumentEdit(SceneDocument& doc) : doc_(doc) {}
    SceneDocument& doc_;
};

class SceneDocument {
public:
    // An empty document whose materials come from `library`, loaded from `materials_folder` (the
    // default folder: a "materials" setting replaces it). An empty library is loaded from the
    // folder by the first SetSettings.
    explicit SceneDocument(MaterialLibrary library = {}, std::string materials_folder = {});
    SceneDocument(SceneDocument&&) noexcept;
    SceneDocument& operator=(SceneDocument&&) noexcept;
    SceneDocument(const SceneDocument&) = delete;
    SceneDocument& operator=(const SceneDocument&) = delete;
    ~SceneDocument();

    // ---- Reading
    const Node* node(NodeId id) const; // nullptr when there is no such node (never was, or removed)
    const Node* findByName(std::string_view name) const; // the first in depth-first order
    const std::vector<NodeId>& roots() const { return roots_; }
    const SceneSettings& settings() const { return settings_; }
    std::size_t nodeCount() const { return nodes_.size(); }
    // Depth-first, parents before children, in child order.
    void forEachNode(const std::function<void(const Node&)>& visit) const;
    // The id the next new node gets: every id below it has been handed out.
    NodeId nextId() const { return next_id_; }
    // The file it was loaded from (relative asset paths resolve against its folder); empty for
    // a new document (then they resolve against the working directory).
    const std::string& file() const { return file_; }
    // An asset path of the document (model, script, frame, …) as a path to open.
    std::string resolvePath(const std::string& asset) const;
    const MaterialLibrary& materials() const { return materials_; }
    // The folder the library comes from: the scene's "materials" setting, else the default.
    const std::string& materialsFolder() const;
    // Keys of the file's top level this version does not know, kept and written back.
    const UnknownKeys& unknownKeys() const { return unknown_keys_; }

    // ---- Listening: after each command, its changes in the order they were made.
    // Every listener gets every change. One that throws does not stop the others, nor undo the
    // command (it was applied, and CommandStack records it): its message goes to the listener
    // error handler (default: a line on stderr).
    using Listener = std::function<void(const Change&)>;
    int subscribe(Listener listener); // a handle for unsubscribe
    void unsubscribe(int handle);
    using ListenerErrorHandler = std::function<void(const std::string& message)>;
    void setListenerErrorHandler(ListenerErrorHandler handler);

    // ---- Changing
    // Applies a command without recording it for undo (a script at play time). Throws
    // lumis::Error, with the document unchanged, when the command is refused.
    void apply(Command& command);
    // Undoes a command this document applied last (CommandStack uses it).
    void revert(Command& command);

    // ---- For loaders (document_file.hpp): set before the first command.
    void setFile(std::string file);
    void setUnknownKeys(UnknownKeys keys);
    void setAssetsOutsideFolderAllowed(bool allowed); // asset paths may leave the scene's folder
    void setMaterialLibrary(MaterialLibrary library, std::string folder); // loaded from `folder`
    // Replaces the settings, the nodes (parents before children, each listing its children in
    // order; roots have parent kNoNode) and the id counter (every id below `next_id` counts as
    // handed out), announcing nothing. The loader has checked the contents; this checks the
    // tree (ids unique and below next_id, parents and children agree) and throws lumis::Error.
    void assign(SceneSettings settings, std::vector<Node> nodes, NodeId next_id);
    bool assetsOutsideFolderAllowed() const { return allow_outside_; }

private:
    friend class DocumentEdit;
    void deliver();
    void listenerFailed(const std::string& what);

    std::map<NodeId, Node> nodes_;
    std::set<NodeId> retired_; // handed out, not in the document (removed, or new): insert() may take them
    std::vector<NodeId> roots_;
    SceneSettings settings_;
    NodeId next_id_ = 1;
    std::string file_;
    MaterialLibrary materials_;
    std::string default_materials_folder_;
    std::string library_folder_; // the folder materials_ was loaded from ("" before any)
    UnknownKeys unknown_keys_;
    bool allow_outside_ = false;
    std::map<int, Listener> listeners_;
    int next_listener_ = 1;
    ListenerErrorHandler listener_error_;
    std::vector<Change> pending_;
};

} // namespace lumis
