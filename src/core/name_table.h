// An enum's command-line names, listed once: the values in order, their names,
// a value's name and the value of a name (an unknown one is one error line
// listing the known names, exit status 2).
#pragma once

#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.h"

namespace vb {

template <class E>
class NameTable {
public:
    // `what` names the option in the error ("shading strategy"), `known` the list ("strategies").
    NameTable(std::initializer_list<std::pair<E, const char*>> entries, std::string what, std::string known)
        : what_(std::move(what)), known_(std::move(known)) {
        for (auto& [value, name] : entries) values_.push_back(value), names_.push_back(name);
    }
    const std::vector<E>& values() const { return values_; }
    const std::vector<std::string>& names() const { return names_; }
    std::string name(E value) const {
        for (size_t i = 0; i < values_.size(); ++i)
            if (values_[i] == value) return names_[i];
        return "?";
    }
    E parse(const std::string& name) const {
        for (size_t i = 0; i < names_.size(); ++i)
            if (names_[i] == name) return values_[i];
        throw Error(fmt::format("unknown {} '{}' ({}: {})", what_, name, known_, fmt::join(names_, ", ")));
    }

private:
    std::vector<E> values_;
    std::vector<std::string> names_;
    std::string what_, known_;
};

}  // namespace vb
