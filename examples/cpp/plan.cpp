// Plan with chi from C++ through a small RAII wrapper over the C ABI.
//
//   c++ -std=c++17 -I crates/chi-ffi/include examples/cpp/plan.cpp -L target/release -lchi_ffi -o plan
//   ./plan examples/scenes/linked_tori.json 10
//
// Prints "class <rank> cost <cost> key ..." per class, then replans after moving an obstacle
// while keeping the class of the first path ("kept <cost> key ...").
#include <array>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "chi_plan.h"

namespace chi {

// Throws the library's one-line message.
struct Error : std::runtime_error {
    chi_status status;
    Error(chi_status s, const std::string &m) : std::runtime_error(m), status(s) {}
};

inline void check(chi_status s, chi_error *err) {
    if (s == CHI_STATUS_OK) return;
    std::string m = err ? chi_error_message(err) : "unknown error";
    chi_error_free(err);
    throw Error(s, m);
}

struct Class {
    double cost;
    std::vector<int64_t> key;
    std::vector<double> chi;
    std::vector<double> points;  // flat, dim per point
};

class Result {
    std::unique_ptr<chi_result, decltype(&chi_result_free)> r_;

  public:
    explicit Result(chi_result *r) : r_(r, &chi_result_free) {}
    size_t size() const { return chi_result_count(r_.get()); }
    size_t dim() const { return chi_result_dim(r_.get()); }
    Class operator[](size_t i) const {
        Class c;
        size_t m = chi_result_components(r_.get()), len = 0;
        c.key.resize(m);
        c.chi.resize(m);
        check(chi_result_cost(r_.get(), i, &c.cost), nullptr);
        check(chi_result_class_key(r_.get(), i, c.key.data(), m), nullptr);
        check(chi_result_chi(r_.get(), i, c.chi.data(), m), nullptr);
        check(chi_result_path_len(r_.get(), i, &len), nullptr);
        c.points.resize(len * dim());
        check(chi_result_path_points(r_.get(), i, c.points.data(), c.points.size()), nullptr);
        return c;
    }
};

class Planner {
    std::unique_ptr<chi_planner, decltype(&chi_planner_free)> p_;

  public:
    explicit Planner(const std::string &scene_json) : p_(nullptr, &chi_planner_free) {
        chi_error *err = nullptr;
        chi_planner *p = chi_planner_new_from_json(scene_json.c_str(), &err);
        if (!p) check(chi_error_status(err), err);
        p_.reset(p);
    }
    Result plan(const std::vector<double> &start, const std::vector<double> &goal, size_t k,
                const std::vector<double> *same_class_as = nullptr) {
        chi_query q = chi_query_default();
        q.k = k;
        if (same_class_as) {
            q.same_class_as = same_class_as->data();
            q.same_class_as_points = same_class_as->size() / start.size();
        }
        chi_result *r = nullptr;
        chi_error *err = nullptr;
        check(chi_plan(p_.get(), start.data(), goal.data(), &q, &r, &err), err);
        return Result(r);
    }
    void set_obstacle_pose(size_t index, const std::vector<double> &translation,
                           std::array<double, 3> rotation = {0, 0, 0}) {
        chi_error *err = nullptr;
        check(chi_planner_set_obstacle_pose(p_.get(), index, translation.data(),
                                            translation.size(), rotation.data(), &err),
              err);
    }
};

}  // namespace chi

int main(int argc, char **argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: %s SCENE.json K\n", argv[0]);
        return 2;
    }
    std::ifstream f(argv[1]);
    std::stringstream text;
    text << f.rdbuf();
    try {
        chi::Planner planner(text.str());
        std::vector<double> start{1.5, 1.5, 1.5}, goal{14.5, 14.5, 14.5};
        chi::Result result = planner.plan(start, goal, std::stoul(argv[2]));
        for (size_t i = 0; i < result.size(); i++) {
            chi::Class c = result[i];
            std::printf("class %zu cost %.17g key", i + 1, c.cost);
            for (int64_t k : c.key) std::printf(" %lld", static_cast<long long>(k));
            std::printf("\n");
        }
        // Replanning: the second torus moves a little; keep the class of the first path.
        chi::Class first = result[0];
        planner.set_obstacle_pose(1, {0.0, 0.0, 0.3});
        chi::Result kept = planner.plan(start, goal, 1, &first.points);
        chi::Class k = kept[0];
        std::printf("kept %.17g key", k.cost);
        for (int64_t x : k.key) std::printf(" %lld", static_cast<long long>(x));
        std::printf("\n");
        // Bad input is an exception with the library's message, not a crash.
        try {
            chi::Planner bad("{\"workspace\": 1}");
        } catch (const chi::Error &e) {
            std::printf("bad scene: %s\n", e.what());
        }
    } catch (const chi::Error &e) {
        std::fprintf(stderr, "chi error %d: %s\n", static_cast<int>(e.status), e.what());
        return 1;
    }
    return 0;
}
