// The command line's vocabulary on top of CLI11 (conventions.md §4): each option is declared
// once, with its checks and its help, and a usage error is one line naming the option.
// Checks take the whole argument: "12abc", "" and "1e99" for an integer, "nan" and "inf" for a
// number are all refused.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "irad/result.h"

namespace irad::cli {

// An integer in lo..hi.
CLI::Validator integerIn(long long lo, long long hi);
// A finite number; numberAbove(0): > 0; numberAtLeast(0): >= 0; numberIn(0, 2): 0 <= x <= 2.
CLI::Validator finiteNumber();
CLI::Validator numberAbove(double lo);
CLI::Validator numberAtLeast(double lo);
CLI::Validator numberIn(double lo, double hi);
// An option whose value the library parses into `target` (a named choice, a shard); the
// parser's message, which names the option itself, is the usage error.
template <class T, class Target>
CLI::Option* addParsedOption(CLI::App& app, const std::string& name, Target& target,
                             Result<T> (*parse)(const std::string&), const std::string& help) {
    const CLI::Validator check(
        [name, parse](std::string& text) {
            auto value = parse(text);
            if (value) return std::string();
            const std::string& message = value.message();
            return message.rfind(name + " ", 0) == 0 ? message.substr(name.size() + 1) : message;
        },
        "");
    return app
        .add_option_function<std::string>(
            name, [&target, parse](const std::string& text) { target = *parse(text); }, help)
        ->check(check);
}

// A check by a predicate, with the message "expects <what>, got '<text>'".
CLI::Validator satisfying(std::function<bool(const std::string&)> accept, const std::string& what);

// A subcommand of `parent` laid out as irad's others are (last value of a repeated option wins).
CLI::App* addCommand(CLI::App& parent, const std::string& name, const std::string& description);
// The top-level app: `irad <command> [options]`.
void describeMainApp(CLI::App& app);

struct ParseOutcome {
    std::string error;    // empty: parsed
    std::string command;  // the subcommand it was parsing ("" for the top level)
    bool help = false;    // --help: print app.help() of `command`
};
ParseOutcome parseCommandLine(CLI::App& app, const std::vector<std::string>& args);

}  // namespace irad::cli
