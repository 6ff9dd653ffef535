// Per-pass GPU times of one pipeline over timed frames.
#pragma once

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "render/renderer.h"

namespace vb::app {

inline double percentile(std::vector<double> v, double q) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    double pos = q * double(v.size() - 1);
    size_t i = size_t(pos);
    double f = pos - double(i);
    return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}
inline double median(const std::vector<double>& v) { return percentile(v, 0.5); }

struct Timings {
    std::vector<std::string> order;  // pass names in submission order
    std::map<std::string, std::vector<double>> ms;
    void add(const FrameResult& f) {
        for (auto& p : f.passes) {
            if (!ms.count(p.name)) order.push_back(p.name);
            ms[p.name].push_back(p.ms);
        }
    }
    double frame() const { return ms.count("frame") ? median(ms.at("frame")) : 0.0; }
    double pass(const std::string& name) const { return ms.count(name) ? median(ms.at(name)) : 0.0; }
};

}  // namespace vb::app
