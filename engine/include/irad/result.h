// Explicit results at the API boundary (vk-bootstrap style): every fallible irad call returns
// a Status or a Result<T> with an ErrorCode and a message that names the file or object and
// what is wrong. irad does
// not throw across its public API.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <utility>

namespace irad {

namespace detail {
// Reading the value of a failed Result is a bug in the caller, not an error to report: say
// which failure was ignored and stop, instead of handing out an empty optional's storage.
[[noreturn]] inline void failedResultAccessed(const std::string& message) {
    std::fprintf(stderr, "irad: the value of a failed irad::Result was read; the failure was: %s\n", message.c_str());
    std::abort();
}
}  // namespace detail

// What kind of failure a Status reports, for callers that act on it (retry on another device,
// report a bad file, fix a setting) without matching its message, which is for people.
enum class ErrorCode {
    None,               // success
    InvalidSettings,    // a setting or argument out of range, contradicting another, or naming what does not exist
    InvalidScene,       // scene data irad cannot render: malformed content, bad geometry or animation, no light
    File,               // a file that cannot be read or written, or is not what its format says
    Vulkan,             // a Vulkan call failed, or the validation layer reported errors
    UnsupportedDevice,  // no Vulkan device, or one without a feature, queue or memory type irad needs
    OutOfMemory,        // host or device memory ran out
    Numerical,          // a result came out non-finite
    Internal,           // a state irad's own calls should never reach (an Embree error, mismatched uploads)
    Other,              // a failure of the caller's own (Status::failure without a code)
};

const char* errorCodeName(ErrorCode code);  // "invalid settings", "file", ...

class Status {
public:
    Status() = default;
    static Status failure(ErrorCode code, std::string message) {
        Status s;
        s.code_ = code == ErrorCode::None ? ErrorCode::Other : code;
        s.message_ = std::move(message);
        return s;
    }
    // For code outside irad that reports through irad's types; irad itself always gives a code.
    static Status failure(std::string message) { return failure(ErrorCode::Other, std::move(message)); }
    bool ok() const { return code_ == ErrorCode::None; }
    explicit operator bool() const { return ok(); }
    ErrorCode code() const { return code_; }
    const std::string& message() const { return message_; }

private:
    ErrorCode code_ = ErrorCode::None;
    std::string message_;
};

template <class T>
class Result {
public:
    Result(T value) : value_(std::move(value)) {}
    Result(Status failure) : status_(std::move(failure)) {}
    bool ok() const { return value_.has_value(); }
    explicit operator bool() const { return ok(); }
    const std::string& message() const { return status_.message(); }
    ErrorCode code() const { return status_.code(); }
    const Status& status() const { return status_; }
    // The value; on a failed result these abort with the failure's message (check ok() first).
    T& value() { return checked(); }
    const T& value() const { return checked(); }
    T& operator*() { return checked(); }
    const T& operator*() const { return checked(); }
    T* operator->() { return &checked(); }
    const T* operator->() const { return &checked(); }

private:
    T& checked() {
        if (!value_) detail::failedResultAccessed(status_.message());
        return *value_;
    }
    const T& checked() const {
        if (!value_) detail::failedResultAccessed(status_.message());
        return *value_;
    }

    std::optional<T> value_;
    Status status_;
};

}  // namespace irad
