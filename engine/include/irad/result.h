// Explicit results at the API boundary (vk-bootstrap style): every fallible irad call returns
// a Status or a Result<T> whose message names the file or object and what is wrong. irad does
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

class Status {
public:
    Status() = default;
    static Status failure(std::string message) {
        Status s;
        s.failed_ = true;
        s.message_ = std::move(message);
        return s;
    }
    bool ok() const { return !failed_; }
    explicit operator bool() const { return ok(); }
    const std::string& message() const { return message_; }

private:
    bool failed_ = false;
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
