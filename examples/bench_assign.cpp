// bench_assign - time ravac_assign on square n x n problems, n = 100 and 500, two kinds:
//   uniform   costs uniform in [0,1)
//   matching  costs shaped like ravac's dense matching: n points on a unit sphere ("source
//             samples") and a noisy, shuffled copy ("target samples"); each sample is
//             described by its geodesic (great-circle) distances to 3 anchor samples on its
//             side, and cost[p][q] = mean over the anchors of |d_src(p,a_k) - d_tgt(q,b_k)|
// Seeds are fixed, so the matrices are the same on every run. Prints the median time over
// 15 (n = 100) or 5 (n = 500) calls and the optimal total cost.
//
//   --write   also write the matrices to build/bench-assign-<kind>-<n>.f32 (raw float32,
//             row-major, n x n; n and kind are in the name)
//   --scipy   --write, then run examples/bench_assign_scipy.py (with /usr/bin/python3) on
//             those files and print a combined table: ravac vs scipy linear_sum_assignment
//             time, and whether the optimal costs agree (relative 1e-4)
//
// Build and run from the repository root:
//   make build/ravac.o
//   g++ -std=c++17 -Wall -Wextra -Wpedantic -Werror -O2 -I. examples/bench_assign.cpp
//       build/ravac.o -o build/bench-assign
//   build/bench-assign --scipy
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "ravac.h"

namespace {

struct Case {
    std::string kind;
    size_t n;
    std::vector<float> cost;
    double ms = 0, total = 0;
};

// Uniform in [0,1) from the 24 high bits: the same floats on every platform.
float unit(std::mt19937 &rng) { return (float)(rng() >> 8) * (1.0f / 16777216.0f); }

struct P3 {
    double x, y, z;
};

P3 normalized(P3 p)
{
    double r = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    return {p.x / r, p.y / r, p.z / r};
}

P3 on_sphere(std::mt19937 &rng)
{
    for (;;) {
        P3 p = {2 * unit(rng) - 1.0, 2 * unit(rng) - 1.0, 2 * unit(rng) - 1.0};
        double r2 = p.x * p.x + p.y * p.y + p.z * p.z;
        if (r2 > 1e-4 && r2 <= 1) return normalized(p);
    }
}

double geodesic(P3 a, P3 b)
{
    return std::acos(std::clamp(a.x * b.x + a.y * b.y + a.z * b.z, -1.0, 1.0));
}

std::vector<float> uniform_costs(size_t n, uint32_t seed)
{
    std::mt19937 rng(seed);
    std::vector<float> c(n * n);
    for (float &x : c) x = unit(rng);
    return c;
}

std::vector<float> matching_costs(size_t n, uint32_t seed)
{
    std::mt19937 rng(seed);
    std::vector<P3> src(n), tgt(n);
    std::vector<size_t> perm(n);
    for (size_t i = 0; i < n; ++i) src[i] = on_sphere(rng), perm[i] = i;
    for (size_t i = n - 1; i > 0; --i) std::swap(perm[i], perm[rng() % (i + 1)]); // Fisher-Yates
    for (size_t i = 0; i < n; ++i) {
        P3 s = src[i];
        tgt[perm[i]] = normalized({s.x + 0.03 * (2 * unit(rng) - 1), s.y + 0.03 * (2 * unit(rng) - 1),
                                   s.z + 0.03 * (2 * unit(rng) - 1)});
    }
    const size_t anchors[3] = {0, 1, 2}; // source samples 0..2; their images on the target
    std::vector<float> c(n * n);
    for (size_t p = 0; p < n; ++p)
        for (size_t q = 0; q < n; ++q) {
            double sum = 0;
            for (size_t a : anchors)
                sum += std::fabs(geodesic(src[p], src[a]) - geodesic(tgt[q], tgt[perm[a]]));
            c[p * n + q] = (float)(sum / 3);
        }
    return c;
}

double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Times ravac_assign; false if it fails or its answer is not a permutation of that cost.
bool run(Case &c)
{
    const int reps = c.n <= 100 ? 15 : 5;
    std::vector<uint32_t> row_to_col(c.n);
    std::vector<double> times;
    for (int r = 0; r < reps; ++r) {
        auto t0 = std::chrono::steady_clock::now();
        ravac_status s = ravac_assign(c.cost.data(), c.n, c.n, nullptr, 0, nullptr,
                                      row_to_col.data(), &c.total);
        times.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        if (s != RAVAC_OK) {
            std::printf("%s-%zu: ravac_assign: %s\n", c.kind.c_str(), c.n, ravac_status_string(s));
            return false;
        }
    }
    c.ms = median(times);
    std::vector<char> used(c.n, 0);
    double sum = 0;
    for (size_t i = 0; i < c.n; ++i) {
        uint32_t j = row_to_col[i];
        if (j >= c.n || used[j]) {
            std::printf("%s-%zu: FAIL: row_to_col is not a permutation\n", c.kind.c_str(), c.n);
            return false;
        }
        used[j] = 1;
        sum += c.cost[i * c.n + j];
    }
    if (std::fabs(sum - c.total) > 1e-9 * std::max(1.0, sum)) {
        std::printf("%s-%zu: FAIL: total_cost %.9g but the chosen entries sum to %.9g\n",
                    c.kind.c_str(), c.n, c.total, sum);
        return false;
    }
    return true;
}

std::string file_name(const Case &c) { return "build/bench-assign-" + c.kind + "-" + std::to_string(c.n) + ".f32"; }

bool write_matrix(const Case &c)
{
    FILE *f = std::fopen(file_name(c).c_str(), "wb");
    if (!f) return false;
    bool ok = std::fwrite(c.cost.data(), sizeof(float), c.cost.size(), f) == c.cost.size();
    return std::fclose(f) == 0 && ok;
}

} // namespace

int main(int argc, char **argv)
{
    bool write = false, scipy = false;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--write")) write = true;
        else if (!std::strcmp(argv[i], "--scipy")) write = scipy = true;
        else {
            std::printf("usage: %s [--write] [--scipy]\n", argv[0]);
            return 2;
        }
    }
    std::vector<Case> cases;
    for (size_t n : {100, 500}) {
        cases.push_back({"uniform", n, uniform_costs(n, 1000u + (uint32_t)n)});
        cases.push_back({"matching", n, matching_costs(n, 2000u + (uint32_t)n)});
    }
    bool ok = true;
    std::printf("ravac_assign, square, median over 15 (n=100) / 5 (n=500) calls\n");
    std::printf("%-10s %5s %10s %16s\n", "case", "n", "ravac ms", "total cost");
    for (Case &c : cases) {
        if (!run(c)) ok = false;
        std::printf("%-10s %5zu %10.3f %16.8f\n", c.kind.c_str(), c.n, c.ms, c.total);
        if (write && !write_matrix(c)) {
            std::printf("cannot write %s (does build/ exist?)\n", file_name(c).c_str());
            return 1;
        }
    }
    if (!scipy) return ok ? 0 : 1;

    std::string cmd = "/usr/bin/python3 examples/bench_assign_scipy.py", out = "build/bench-assign-scipy.txt";
    for (const Case &c : cases) cmd += " " + file_name(c);
    cmd += " > " + out;
    if (std::system(cmd.c_str()) != 0) {
        std::printf("\n`%s` failed: no scipy comparison\n", cmd.c_str());
        return 1;
    }
    std::map<std::string, std::pair<double, double>> theirs; // "kind-n" -> (ms, cost)
    FILE *f = std::fopen(out.c_str(), "r");
    char line[256], kind[64];
    size_t n;
    double ms, total;
    while (f && std::fgets(line, sizeof line, f)) // "kind n ms cost"; '#' lines are comments
        if (std::sscanf(line, "%63s %zu %lf %lf", kind, &n, &ms, &total) == 4 && kind[0] != '#')
            theirs[std::string(kind) + "-" + std::to_string(n)] = {ms, total};
    if (f) std::fclose(f);

    std::printf("\nravac_assign vs scipy.optimize.linear_sum_assignment (scipy time excludes loading)\n");
    std::printf("%-10s %5s %10s %10s %8s %16s %16s  %s\n", "case", "n", "ravac ms", "scipy ms",
                "ravac/sp", "ravac cost", "scipy cost", "agree");
    for (const Case &c : cases) {
        auto it = theirs.find(c.kind + "-" + std::to_string(c.n));
        if (it == theirs.end()) {
            std::printf("%-10s %5zu  no scipy result\n", c.kind.c_str(), c.n);
            ok = false;
            continue;
        }
        auto [sms, scost] = it->second;
        bool agree = std::fabs(c.total - scost) <= 1e-4 * std::max(std::fabs(scost), 1e-12);
        ok = ok && agree;
        std::printf("%-10s %5zu %10.3f %10.3f %8.2f %16.8f %16.8f  %s\n", c.kind.c_str(), c.n, c.ms,
                    sms, c.ms / sms, c.total, scost, agree ? "yes" : "NO");
    }
    return ok ? 0 : 1;
}
