#include "command_line.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>

namespace irad::cli {

namespace {

bool wholeInteger(const std::string& text, long long& out) {
    if (text.empty()) return false;
    errno = 0;
    char* end = nullptr;
    out = std::strtoll(text.c_str(), &end, 10);
    return errno == 0 && *end == '\0';
}

bool finiteWholeNumber(const std::string& text, double& out) {
    if (text.empty()) return false;
    errno = 0;
    char* end = nullptr;
    out = std::strtod(text.c_str(), &end);
    // A float option's value must also survive the cast to float.
    return errno == 0 && *end == '\0' && std::isfinite(out) && std::isfinite(float(out));
}

std::string formatted(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

// A number check whose message is "expects a number <what>, got '<text>'".
CLI::Validator numberCheck(const std::string& what, std::function<bool(double)> accept) {
    return CLI::Validator(
        [what, accept](std::string& text) {
            double v;
            if (finiteWholeNumber(text, v) && accept(v)) return std::string();
            return "expects a number" + what + ", got '" + text + "'";
        },
        "");
}

}  // namespace

CLI::Validator integerIn(long long lo, long long hi) {
    return CLI::Validator(
        [lo, hi](std::string& text) {
            long long v;
            if (wholeInteger(text, v) && v >= lo && v <= hi) return std::string();
            return "expects an integer in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got '" + text + "'";
        },
        "");
}

CLI::Validator finiteNumber() {
    return numberCheck("", [](double) { return true; });
}

CLI::Validator numberAbove(double lo) {
    return numberCheck(" > " + formatted(lo), [lo](double v) { return v > lo; });
}

CLI::Validator numberAtLeast(double lo) {
    return numberCheck(" >= " + formatted(lo), [lo](double v) { return v >= lo; });
}

CLI::Validator numberIn(double lo, double hi) {
    return numberCheck(" in " + formatted(lo) + ".." + formatted(hi), [lo, hi](double v) { return v >= lo && v <= hi; });
}

CLI::Validator satisfying(std::function<bool(const std::string&)> accept, const std::string& what) {
    return CLI::Validator(
        [accept, what](std::string& text) { return accept(text) ? std::string() : "expects " + what + ", got '" + text + "'"; },
        "");
}

CLI::App* addCommand(CLI::App& parent, const std::string& name, const std::string& description) {
    CLI::App* command = parent.add_subcommand(name, description);
    command->group("Commands");
    command->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    return command;
}

void describeMainApp(CLI::App& app) {
    app.name("irad");
    app.description("irad: instant radiosity (Keller 1997) on Vulkan");
    auto formatter = std::make_shared<CLI::Formatter>();
    formatter->label("Usage", "usage");
    formatter->label("SUBCOMMAND", "COMMAND");
    formatter->label("SUBCOMMANDS", "COMMANDS");
    formatter->column_width(26);
    app.formatter(formatter);
    app.require_subcommand(1);
    app.footer("Run 'irad <command> --help' for a command's options. Options take their value as the next\n"
               "argument or attached (--width=64); '--' ends the options.");
}

ParseOutcome parseCommandLine(CLI::App& app, const std::vector<std::string>& args) {
    ParseOutcome outcome;
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
    try {
        app.parse(reversed);
    } catch (const CLI::CallForHelp&) {
        outcome.help = true;
    } catch (const CLI::ValidationError& e) {
        // CLI11 writes "--width: expects ..."; irad's checks read as a sentence: "--width expects ...".
        outcome.error = e.what();
        if (size_t colon = outcome.error.find(": expects "); colon != std::string::npos)
            outcome.error.erase(colon, 1);
    } catch (const CLI::ParseError& e) {
        outcome.error = e.what();
    }
    if (auto commands = app.get_subcommands(); !commands.empty()) outcome.command = commands.front()->get_name();
    return outcome;
}

}  // namespace irad::cli
