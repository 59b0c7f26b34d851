#pragma once
// The `lumis` commands: a table of name, one-line summary and the function that declares the
// command's options and returns the function that runs it. command_line.cpp builds the CLI11
// application from the table: `lumis --help` lists it, and the command named on the command
// line is the one that runs.
//
// Exit codes (every command): 0 done; 1 failure (lumis::Error: an input that cannot be read or is
// wrong, an output that cannot be written); 2 usage (a bad option, a missing argument, an output
// that would replace an input: UsageError or a parse error).
//
// CLI11 is included by command_line.cpp alone: it adds about 3.7 s of compile time (measured at
// -O3) to every file that includes it, so the command files declare their options through
// CommandOptions instead.
#include "option_values.hpp"

#include <functional>
#include <span>
#include <string>

namespace CLI {
class App;
class Option;
} // namespace CLI

namespace lumis::cli {

// Runs a command whose options were parsed; returns its exit code. Throws lumis::Error (exit 1)
// or UsageError (exit 2, outputs.hpp).
using RunCommand = std::function<int()>;

// How often an option may be given: at most once (the last one given counts), exactly once, or
// any number of times (each value is read, in order).
enum class Given { Optional, Required, Repeatable };

// A command's options, each bound to a variable of the command's that outlives the parse. A
// value that its reader refuses is a usage error: "OPTION <what the reader says>, got 'TEXT'".
class CommandOptions {
public:
    explicit CommandOptions(CLI::App& app) : app_(&app) {}

    // A positional argument; `name` is shown in the usage line ("PANO").
    void positional(const char* name, std::string& value, const std::string& help, Given given = Given::Required);
    void flag(const char* name, bool& value, const std::string& help);
    // An option with a value, kept as given; `metavar` names the value in --help ("DIR").
    void text(const char* name, std::string& value, const char* metavar, const std::string& help, Given given = Given::Optional);
    // An option whose value `read` checks and stores.
    void value(const char* name, const char* metavar, const std::string& help, ReadValue read, Given given = Given::Optional);
    // The options declared after this are listed under `title` in --help.
    void group(const char* title);
    // Notes printed after the options in --help (the exit codes follow them).
    void notes(const std::string& text);

private:
    // Sets how often the option may be given and its --help group.
    void place(CLI::Option* option, Given given) const;

    CLI::App* app_;
    std::string group_;
};

struct Command {
    const char* name;
    const char* summary; // one line, in `lumis --help`
    RunCommand (*declare)(CommandOptions& options);
};

// Every command, in the order `lumis --help` lists them.
std::span<const Command> commands();

// Parses the command line, runs the command it names and returns the exit code; every error
// becomes a message on stderr ("lumis COMMAND: ...").
int runCommandLine(int argc, char** argv);

RunCommand declareLights(CommandOptions& options);
RunCommand declareCubemap(CommandOptions& options);
RunCommand declareSh(CommandOptions& options);
RunCommand declareLive(CommandOptions& options);
RunCommand declarePlanes(CommandOptions& options);
RunCommand declareMesh(CommandOptions& options);
RunCommand declareCompare(CommandOptions& options);
RunCommand declareRender(CommandOptions& options); // with the scene layer
RunCommand declareRun(CommandOptions& options);    // with the scene layer (lumis::lua)

} // namespace lumis::cli
