// The option-parsing helpers the irad subcommands share (cli_args.cpp, animate.cpp): whole-string
// numbers with range checks, and a walk over argv driven by a table of options and flags.
// Nothing here exits: each returns false or a one-line reason.
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "irad/result.h"

namespace irad::cli {

// Whole-string numeric parsing with range checks: "12abc", "", "1e99" for an int all fail.
inline bool parseInteger(const std::string& text, long long lo, long long hi, long long& out) {
    if (text.empty()) return false;
    errno = 0;
    char* end = nullptr;
    long long v = std::strtoll(text.c_str(), &end, 10);
    if (errno || *end != '\0' || v < lo || v > hi) return false;
    out = v;
    return true;
}

inline bool parseFloat(const std::string& text, float& out) {
    if (text.empty()) return false;
    errno = 0;
    char* end = nullptr;
    float v = std::strtof(text.c_str(), &end);
    if (errno || *end != '\0' || !std::isfinite(v)) return false;
    out = v;
    return true;
}

using Handler = std::function<std::string(const std::string&)>;

inline std::string integerOption(const char* name, long long lo, long long hi,
                                 const std::function<void(long long)>& set, const std::string& value) {
    long long v;
    if (!parseInteger(value, lo, hi, v))
        return std::string(name) + " expects an integer in " + std::to_string(lo) + ".." + std::to_string(hi) +
               ", got '" + value + "'";
    set(v);
    return {};
}

// A named choice (--sampler, --brdf, ...): `parse` gives the value or the reason.
template <class T>
Handler choiceOption(Result<T> (*parse)(const std::string&), T& target) {
    return [parse, &target](const std::string& v) {
        auto k = parse(v);
        if (!k) return k.message();
        target = *k;
        return std::string();
    };
}

// "--width=32" as the option "--width" with the value "32"; false for anything else (a
// positional, "-o", an option without '=').
inline bool splitAttachedValue(const std::string& arg, std::string& name, std::string& value) {
    const size_t eq = arg.find('=');
    if (arg.rfind("--", 0) != 0 || eq == std::string::npos || eq < 3) return false;
    name = arg.substr(0, eq);
    value = arg.substr(eq + 1);
    return true;
}

// Walks argv: options from the table take one value each, as the next argument or attached
// with '=' (--width=32); the rest are positionals, and so is everything after "--".
inline std::string walkArgs(const std::vector<std::string>& args, const std::map<std::string, Handler>& options,
                            const std::map<std::string, std::function<void()>>& flags,
                            std::vector<std::string>& positionals, bool& help) {
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        if (a == "--") {
            positionals.insert(positionals.end(), args.begin() + long(i) + 1, args.end());
            return {};
        }
        if (std::string name, value; splitAttachedValue(a, name, value)) {
            if (flags.count(name)) return name + " takes no value, got '" + a + "'";
            auto o = options.find(name);
            if (o == options.end()) return "unknown option '" + name + "'";
            if (std::string e = o->second(value); !e.empty()) return e;
            continue;
        }
        if (a == "-h" || a == "--help") {
            help = true;
            return {};
        }
        if (auto f = flags.find(a); f != flags.end()) {
            f->second();
            continue;
        }
        if (auto o = options.find(a); o != options.end()) {
            if (i + 1 >= args.size()) return a + " needs a value";
            if (std::string e = o->second(args[++i]); !e.empty()) return e;
            continue;
        }
        if (a.size() > 1 && a[0] == '-') return "unknown option '" + a + "'";
        positionals.push_back(a);
    }
    return {};
}

}  // namespace irad::cli
