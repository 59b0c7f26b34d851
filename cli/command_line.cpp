// The `lumis` command line on CLI11: the application built from the command table (command.hpp),
// option reading with messages that name the option, and every error mapped to its exit code.
#include "command.hpp"
#include "outputs.hpp"

#include <lumis/core/error.hpp>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

namespace lumis::cli {
namespace {

constexpr const char* kExitCodes =
    "exit codes: 0 done; 1 failure (an input that cannot be read or is wrong, an output that cannot be\n"
    "written); 2 usage (a bad or missing option or argument, an output that would replace an input)";

// --help and --version on the application and every command; --help's headings.
void setStandardFlags(CLI::App& app)
{
    app.option_defaults()->group("options"); // before the flags, which are options too
    app.set_help_flag("-h,--help", "print this help and exit");
    app.set_version_flag("--version", LUMIS_VERSION, "print the version of lumis and exit");
    app.get_formatter()->column_width(34);
    app.get_formatter()->label("SUBCOMMAND", "COMMAND");
    app.get_formatter()->label("OPTIONS", "options");
    app.get_formatter()->label("Positionals", "arguments");
    app.get_formatter()->label("REQUIRED", "(required)");
}

// Arguments no option took: "unknown option '--bogus'", "unexpected argument 'b.exr'".
std::string describeExtras(const std::vector<std::string>& extras)
{
    std::string message;
    for (const std::string& extra : extras) {
        if (!message.empty())
            message += "; ";
        message += (!extra.empty() && extra[0] == '-' ? "unknown option '" : "unexpected argument '") + extra + "'";
    }
    return message.empty() ? "unexpected arguments" : message;
}

std::string commandNames()
{
    std::string names;
    for (const Command& c : commands())
        names += (names.empty() ? "" : ", ") + std::string(c.name);
    return names;
}

// Help and --version print and exit 0; every other parse error is a usage error (exit 2).
int reportParseError(const CLI::App& app, const CLI::ParseError& e)
{
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success))
        return app.exit(e);
    const bool extras = dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr;
    const std::vector<CLI::App*> chosen = app.get_subcommands();
    if (chosen.empty()) {
        // No command was recognised: say what stood in its place.
        const std::vector<std::string> rest = app.remaining();
        std::string message = e.what();
        if (!rest.empty() && !rest[0].empty() && rest[0][0] != '-')
            message = "unknown command '" + rest[0] + "' (the commands: " + commandNames() + ")";
        else if (!rest.empty())
            message = describeExtras(rest);
        std::fprintf(stderr, "lumis: %s\nrun 'lumis --help' for the commands\n", message.c_str());
        return 2;
    }
    // An unknown option or extra argument is named first: a mistyped --size explains "--size is required".
    const CLI::App& command = *chosen.front();
    const std::vector<std::string> rest = app.remaining(true);
    const std::string message = extras || !rest.empty() ? describeExtras(rest) : std::string(e.what());
    std::fprintf(stderr, "lumis %s: %s\nrun 'lumis %s --help' for its options\n", command.get_name().c_str(), message.c_str(),
                 command.get_name().c_str());
    return 2;
}

int runParsed(const char* name, const RunCommand& run)
{
    try {
        return run();
    } catch (const UsageError& e) {
        std::fprintf(stderr, "lumis %s: %s\nrun 'lumis %s --help' for its options\n", name, e.what(), name);
        return 2;
    } catch (const Error& e) {
        std::fprintf(stderr, "lumis %s: %s\n", name, e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "lumis %s: unexpected error: %s\n", name, e.what());
        return 1;
    }
}

} // namespace

void CommandOptions::positional(const char* name, std::string& value, const std::string& help, Given given)
{
    app_->add_option(name, value, help)->type_name("")->required(given == Given::Required);
}

void CommandOptions::flag(const char* name, bool& value, const std::string& help) { place(app_->add_flag(name, value, help), Given::Optional); }

void CommandOptions::text(const char* name, std::string& value, const char* metavar, const std::string& help, Given given)
{
    place(app_->add_option(name, value, help)->type_name(metavar), given);
}

void CommandOptions::value(const char* name, const char* metavar, const std::string& help, ReadValue read, Given given)
{
    const std::string option_name = name;
    const auto callback = [option_name, read = std::move(read)](const CLI::results_t& values) {
        for (const std::string& text : values) {
            const std::string problem = read(text);
            if (!problem.empty())
                throw CLI::ValidationError(option_name + " " + problem + ", got '" + text + "'");
        }
        return true;
    };
    place(app_->add_option(name, callback, help)->type_name(metavar)->type_size(1)->expected(1), given);
}

void CommandOptions::place(CLI::Option* option, Given given) const
{
    option->required(given == Given::Required);
    option->multi_option_policy(given == Given::Repeatable ? CLI::MultiOptionPolicy::TakeAll : CLI::MultiOptionPolicy::TakeLast);
    if (!group_.empty())
        option->group(group_);
}

void CommandOptions::group(const char* title) { group_ = title; }

void CommandOptions::notes(const std::string& text) { app_->footer(text + "\n" + kExitCodes); }

int runCommandLine(int argc, char** argv)
{
    CLI::App app("lumis: the lights, environment and geometry of a real room, for AR (docs/cli.md)", "lumis");
    setStandardFlags(app);
    app.require_subcommand(1);
    app.footer(std::string("run 'lumis COMMAND --help' for a command's options\n") + kExitCodes);
    std::vector<CLI::App*> parsers;
    std::vector<RunCommand> runs; // hold the variables the options are bound to
    for (const Command& command : commands()) {
        CLI::App* parser = app.add_subcommand(command.name, command.summary)->group("commands");
        setStandardFlags(*parser);
        parser->footer(kExitCodes);
        CommandOptions options(*parser);
        runs.push_back(command.declare(options));
        parsers.push_back(parser);
    }
    if (argc < 2) {
        std::fputs(app.help().c_str(), stderr);
        return 2;
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return reportParseError(app, e);
    }
    for (std::size_t k = 0; k < parsers.size(); ++k)
        if (parsers[k]->parsed())
            return runParsed(commands()[k].name, runs[k]);
    std::fputs(app.help().c_str(), stderr); // unreachable: require_subcommand(1) refuses a line without one
    return 2;
}

} // namespace lumis::cli
