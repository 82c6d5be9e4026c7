#pragma once
// Errors as values at the engine's boundaries: a Result holds a value or an Error.

#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace marionette {

// What went wrong, where: the file, the place inside it (element, JSON path or line) and why.
struct Error {
    std::string file;   // path of the input, empty when there is none
    std::string where;  // element, JSON path or "line L, column C"; empty when the whole input
    std::string reason; // one sentence, lowercase start

    // "file: where: reason", leaving out the empty parts.
    std::string message() const
    {
        std::string text;
        if (!file.empty())
            text += file + ": ";
        if (!where.empty())
            text += where + ": ";
        return text + reason;
    }
};

// A warning has the same shape as an error but does not stop the operation.
using Warning = Error;

template <typename T>
class Result {
public:
    Result(T value) : m_state(std::move(value)) {}
    Result(Error error) : m_state(std::move(error)) {}

    bool ok() const { return std::holds_alternative<T>(m_state); }
    explicit operator bool() const { return ok(); }

    T& value() & { return std::get<T>(m_state); }
    const T& value() const& { return std::get<T>(m_state); }
    T&& value() && { return std::get<T>(std::move(m_state)); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }
    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }

    const Error& error() const { return std::get<Error>(m_state); }

private:
    std::variant<T, Error> m_state;
};

} // namespace marionette
