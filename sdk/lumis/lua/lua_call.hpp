#pragma once
// Writing Lua bindings without the Lua C API: a registered C++ function receives a LuaCall, reads
// its arguments and pushes its results. Every reader checks the argument's type and throws
// lumis::Error ("bad argument #2 to 'nodes.find' (string expected, got nil)"); any exception a
// binding throws becomes a Lua error in the script that called it, raised after the binding's C++
// objects are destroyed (Lua errors are longjmps: one must never cross a C++ frame).
//
// Objects are handed to scripts as handles: a full userdata of a registered HandleType holding an
// id, which the binding looks up on every call (never a pointer), so a script that keeps a handle
// to a deleted object gets a clear error from the lookup instead of touching freed memory.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

struct lua_State;

namespace lumis {

class LuaRuntime;

// A registered handle type ("node", "material"): its methods are called as handle:method(...).
struct HandleType {
    int index = -1;
    bool operator==(const HandleType&) const = default;
};

class LuaCall {
public:
    LuaCall(lua_State* state, const std::string& function_name);
    LuaCall(const LuaCall&) = delete;
    LuaCall& operator=(const LuaCall&) = delete;

    // The name scripts call it by ("nodes.find", "node:position"), for messages.
    const std::string& functionName() const { return name_; }
    LuaRuntime& runtime() const;

    // Arguments, 1-based (a method's handle is argument 1).
    int argumentCount() const { return arguments_; }
    bool isNil(int index) const; // nil or absent
    bool isNumber(int index) const;
    bool isString(int index) const;
    bool isTable(int index) const;
    double number(int index) const;
    std::int64_t integer(int index) const;    // a number with an exact integer value
    bool boolean(int index) const;            // strictly a boolean
    std::string_view string(int index) const; // valid until the binding returns
    std::optional<double> optionalNumber(int index) const;
    // The id inside a handle of `type`.
    std::uint64_t handle(int index, HandleType type) const;
    bool isHandle(int index, HandleType type) const;
    // Raw reads of a table argument (no metamethods run): t[key], t[i], #t.
    std::optional<double> numberField(int index, std::string_view key) const;
    std::optional<double> numberAt(int index, std::int64_t position) const;
    std::size_t length(int index) const;

    // Results, in order; the binding returns as many as it pushed.
    void pushNil();
    void pushBoolean(bool value);
    void pushNumber(double value);
    void pushInteger(std::int64_t value);
    void pushString(std::string_view value);
    void pushHandle(HandleType type, std::uint64_t id);
    // A new table; then push a value and setField/setIndex store it in the table below it.
    void pushTable(int array_size = 0, int field_count = 0);
    void setField(std::string_view key);
    void setIndex(std::int64_t position);
    int resultCount() const;

    // Throws lumis::Error("bad argument #index to 'name' (what)").
    [[noreturn]] void argumentError(int index, std::string_view what) const;

    lua_State* state() const { return state_; } // for lumis' own bindings (lumis/lua/detail/)

private:
    void checkArgument(int index, int expected_type, const char* expected) const;
    void reserve(int slots) const;

    lua_State* state_;
    const std::string& name_;
    int arguments_;
};

using NativeFunction = std::function<void(LuaCall&)>;

struct LuaFunction {
    std::string name;
    NativeFunction body;
};

} // namespace lumis
