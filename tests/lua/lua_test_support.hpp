#pragma once
// A LuaRuntime with a `test` library whose report(...) collects values, and script files
// written to a fresh folder.
#include <lumis/lua.hpp>

#include "support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace lumis::test {

// The defaults, with a time limit no loaded CI machine reaches by accident.
inline SandboxLimits testLimits()
{
    SandboxLimits limits;
    limits.time_per_callback = std::chrono::milliseconds(20000);
    return limits;
}

// A script with one on_update that runs `body`.
inline std::string updateScript(const std::string& body)
{
    return "return { on_update = function(self, dt)\n" + body + "\nend }\n";
}

class LuaTest : public ::testing::Test {
protected:
    explicit LuaTest(const SandboxLimits& limits = testLimits()) { makeRuntime(limits); }

    void makeRuntime(const SandboxLimits& limits)
    {
        runtime_ = std::make_unique<LuaRuntime>(limits);
        // test.report(v, …): each value as text ("nil", "true", "1.5", "text").
        runtime_->registerLibrary("test", {{"report", [this](LuaCall& call) {
                                                for (int i = 1; i <= call.argumentCount(); ++i)
                                                    reported.push_back(describe(call, i));
                                            }}});
        runtime_->setLogSink([this](const std::string&, int line, const std::string& text) {
            log.push_back(std::to_string(line) + ": " + text);
        });
    }

    static std::string describe(LuaCall& call, int index)
    {
        if (call.isNil(index))
            return "nil";
        if (call.isNumber(index)) {
            const double value = call.number(index);
            if (value == static_cast<double>(static_cast<long long>(value)))
                return std::to_string(static_cast<long long>(value));
            return std::to_string(value);
        }
        if (call.isString(index))
            return std::string(call.string(index));
        try {
            return call.boolean(index) ? "true" : "false";
        } catch (const Error&) {
            return "(other)";
        }
    }

    LuaRuntime& runtime() { return *runtime_; }

    std::filesystem::path write(const std::string& name, const std::string& text)
    {
        const std::filesystem::path path = folder_ / name;
        std::ofstream(path, std::ios::binary) << text;
        return path;
    }

    ScriptId load(const std::string& name, const std::string& text) { return runtime().loadScript(write(name, text)); }

    // Loads a script that must load, and makes an instance of it.
    InstanceId instance(const std::string& name, const std::string& text)
    {
        const ScriptId script = load(name, text);
        const auto& error = runtime().scriptError(script);
        EXPECT_FALSE(error.has_value()) << (error ? error->describe() : "");
        return runtime().createInstance(script);
    }

    CallOutcome update(InstanceId id) { return runtime().call(id, ScriptCallback::Update, {}); }

    std::vector<std::string> reported;
    std::vector<std::string> log;

private:
    TempDir folder_{"lumis_lua_test_"};
    std::unique_ptr<LuaRuntime> runtime_;
};

inline bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

} // namespace lumis::test
