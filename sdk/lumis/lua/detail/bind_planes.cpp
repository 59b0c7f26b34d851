// planes, mesh and camera: the real scene's surfaces and the AR camera, read-only.
#include <lumis/lua/detail/bind_raycast.hpp>
#include <lumis/lua/detail/bind_scene.hpp>
#include <lumis/lua/detail/bind_values.hpp>

#include <lumis/core/error.hpp>

#include <lua.hpp>

#include <limits>
#include <string>

namespace lumis::lua_detail {

const char* planeRoleName(PlaneRole role)
{
    switch (role) {
    case PlaneRole::Floor: return "floor";
    case PlaneRole::Ceiling: return "ceiling";
    case PlaneRole::Table: return "table";
    case PlaneRole::Wall: return "wall";
    case PlaneRole::Other: return "other";
    }
    return "other";
}

const char* planeTypeName(PlaneType type)
{
    switch (type) {
    case PlaneType::HorizontalUp: return "horizontal_up";
    case PlaneType::HorizontalDown: return "horizontal_down";
    case PlaneType::Vertical: return "vertical";
    case PlaneType::Other: return "other";
    }
    return "other";
}

void pushPlane(LuaCall& call, const TrackedPlane& tracked)
{
    const Plane& p = tracked.plane;
    call.pushTable(0, 7);
    integerField(call, "id", tracked.id);
    pushVector(call, p.normal);
    call.setField("normal");
    field(call, "offset", p.offset);
    pushVector(call, p.centre);
    call.setField("centre");
    call.pushTable(0, 2);
    field(call, "x", p.extent.x);
    field(call, "y", p.extent.y);
    call.setField("extent");
    field(call, "role", planeRoleName(p.role));
    field(call, "type", planeTypeName(p.type));
}

namespace {

// planes.nearest's filter: a role or a type name.
bool planeMatches(const Plane& p, std::string_view kind)
{
    return kind.empty() || kind == planeRoleName(p.role) || kind == planeTypeName(p.type);
}

bool knownPlaneKind(std::string_view kind)
{
    for (const char* name : {"floor", "ceiling", "table", "wall", "other", "horizontal_up", "horizontal_down", "vertical"})
        if (kind == name)
            return true;
    return false;
}

void pushHit(LuaCall& call, const RayHit& hit, bool mesh)
{
    call.pushTable(0, 5);
    pushVector(call, hit.point);
    call.setField("point");
    pushVector(call, hit.normal);
    call.setField("normal");
    field(call, "distance", hit.distance);
    if (mesh) {
        field(call, "mesh", true);
    } else {
        integerField(call, "plane", hit.plane_id);
    }
}

// raycast(origin, direction [, options]): options is a table; `infinite` (planes) is a boolean.
bool infiniteOption(const LuaCall& call, int index)
{
    if (call.isNil(index))
        return false;
    if (!call.isTable(index))
        call.argumentError(index, "an options table {infinite = true} expected");
    lua_State* L = call.state();
    lua_pushstring(L, "infinite");
    const int type = lua_rawget(L, index);
    const bool infinite = type == LUA_TBOOLEAN && lua_toboolean(L, -1) != 0;
    lua_pop(L, 1);
    if (type != LUA_TNIL && type != LUA_TBOOLEAN)
        call.argumentError(index, "option 'infinite' must be a boolean");
    return infinite;
}

const PinholeCamera& cameraOf(const BindingContext& ctx, const LuaCall& call)
{
    const PinholeCamera& camera = ctx.doc().settings().camera;
    if (!(camera.fx > 0.0) || !(camera.fy > 0.0))
        throw Error(call.functionName() + ": the scene has no AR camera (its settings give no intrinsics)");
    return camera;
}

} // namespace

void registerPlaneBindings(LuaRuntime& runtime, BindingContext& context)
{
    BindingContext* c = &context;
    runtime.registerLibrary("planes",
                            {
                                {"all",
                                 [c](LuaCall& call) {
        call.pushTable(static_cast<int>(c->planes.size()), 0);
        for (std::size_t k = 0; k < c->planes.size(); ++k) {
            pushPlane(call, c->planes[k]);
            call.setIndex(static_cast<std::int64_t>(k + 1));
        }
                                 }},
                                {"get",
                                 [c](LuaCall& call) {
        const std::int64_t id = call.integer(1);
        for (const TrackedPlane& p : c->planes)
            if (p.id == id) {
                pushPlane(call, p);
                return;
            }
        call.pushNil();
                                 }},
                            {"nearest",
                             [c](LuaCall& call) {
        const glm::dvec3 point = readVector(call, 1);
        const int filter = call.isTable(1) ? 2 : 4;
        const std::string_view kind = call.isNil(filter) ? std::string_view() : call.string(filter);
        if (!kind.empty() && !knownPlaneKind(kind))
            call.argumentError(filter, "a plane role (floor, ceiling, table, wall, other) or type "
                                       "(horizontal_up, horizontal_down, vertical) expected");
        const TrackedPlane* best = nullptr;
        double best_distance = std::numeric_limits<double>::infinity();
        for (const TrackedPlane& p : c->planes) {
            if (!planeMatches(p.plane, kind))
                continue;
            const double d = distanceToPlane(p.plane, point);
            if (d < best_distance) {
                best_distance = d;
                best = &p;
            }
        }
        if (!best) {
            call.pushNil();
            return;
        }
        pushPlane(call, *best);
        call.pushNumber(best_distance);
                             }},
                            {"raycast",
                             [c](LuaCall& call) {
        const glm::dvec3 origin = readVector(call, 1);
        const int next = call.isTable(1) ? 2 : 4;
        const glm::dvec3 direction = readVector(call, next);
        const bool infinite = infiniteOption(call, call.isTable(next) ? next + 1 : next + 3);
        if (const auto hit = raycastPlanes(origin, direction, c->planes, infinite))
            pushHit(call, *hit, false);
        else
            call.pushNil();
                             }},
        });
    runtime.registerLibrary("mesh",
                            {
                                {"available", [c](LuaCall& call) { call.pushBoolean(!c->real_mesh.empty()); }},
                                {"raycast",
                                 [c](LuaCall& call) {
        const glm::dvec3 origin = readVector(call, 1);
        const glm::dvec3 direction = readVector(call, call.isTable(1) ? 2 : 4);
        if (const auto hit = raycastMesh(origin, direction, c->real_mesh))
            pushHit(call, *hit, true);
        else
            call.pushNil();
                                 }},
    });
    runtime.registerLibrary("camera",
                            {
                                {"ray",
                                 [c](LuaCall& call) {
        const PinholeCamera& camera = cameraOf(*c, call);
        glm::dvec3 origin, direction;
        cameraRay(camera, call.number(1), call.number(2), origin, direction);
        pushVector(call, origin);
        pushVector(call, direction);
                                 }},
                                {"position",
                                 [c](LuaCall& call) {
        const PinholeCamera& camera = cameraOf(*c, call);
        pushVector(call, -(glm::transpose(camera.rotation) * camera.translation));
                                 }},
                            {"size",
                             [c](LuaCall& call) {
        const PinholeCamera& camera = cameraOf(*c, call);
        call.pushInteger(camera.width);
        call.pushInteger(camera.height);
                             }},
                            {"project",
                             [c](LuaCall& call) {
        const PinholeCamera& camera = cameraOf(*c, call);
        const glm::dvec3 p = camera.rotation * readVector(call, 1) + camera.translation;
        if (!(p.z > camera.near)) {
            call.pushNil();
            return;
        }
        call.pushNumber(camera.fx * p.x / p.z + camera.cx);
        call.pushNumber(camera.fy * p.y / p.z + camera.cy);
                             }},
        });
}

} // namespace lumis::lua_detail
